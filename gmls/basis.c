/* GMLS polynomial spaces (scalar Taylor, divergence-free, staggered gradient) and target
 * functionals. Coordinates are scaled by the support: d = (x - x_i) / eps_i, target at 0. */
#include "gmls_impl.h"

#include <string.h>

/* Dimension of scalar polynomials of degree <= m in dim variables: C(m + dim, dim). */
static int scalar_dim(int dim, int m) {
  return dim == 2 ? (m + 1) * (m + 2) / 2 : (m + 1) * (m + 2) * (m + 3) / 6;
}

int gmls_basis_size(int dim, gmls_basis basis, int m) {
  switch (basis) {
  case GMLS_BASIS_SCALAR:
  case GMLS_BASIS_VECTOR:
    return scalar_dim(dim, m);
  /* dim C(m+dim,dim) - C(m+dim-1,dim): div maps degree m onto degree m-1 (METHOD.md §2) */
  case GMLS_BASIS_DIVFREE:
    return dim * scalar_dim(dim, m) - scalar_dim(dim, m - 1);
  case GMLS_BASIS_STAGGERED:
    return scalar_dim(dim, m + 1) - 1;
  case GMLS_BASIS_STAGGERED_VECTOR:
    return dim * scalar_dim(dim, m);
  }
  return 0;
}

int gmls_data_ncomp(int dim, gmls_basis basis) {
  return (basis == GMLS_BASIS_VECTOR || basis == GMLS_BASIS_DIVFREE) ? dim : 1;
}

const char *gmls_basis_name(gmls_basis b) {
  static const char *names[] = {"scalar", "vector", "divfree", "staggered", "staggered_vector"};
  return (b >= 0 && b <= GMLS_BASIS_STAGGERED_VECTOR) ? names[b] : "?";
}

const char *gmls_op_name(gmls_op op) {
  static const char *names[] = {"value",     "gradient", "divergence", "curl",
                                "laplacian", "curlcurl", "edge_div",   "staggered_laplacian"};
  return (op >= 0 && op < GMLS_OP_COUNT) ? names[op] : "?";
}

/* Builder: append a term to basis function sp->nb (the one being built). */
typedef struct builder {
  gmls_space *sp;
  int cap;
} builder;

static void add_term(builder *bd, int comp, int a, int b, int c, double coef) {
  gmls_space *sp = bd->sp;
  gmls_term *t = &sp->terms[sp->nterm++];
  t->comp = comp;
  t->e[0] = a;
  t->e[1] = b;
  t->e[2] = c;
  t->coef = coef;
  const int mx = a > b ? (a > c ? a : c) : (b > c ? b : c);
  if (mx > sp->maxpow) sp->maxpow = mx;
}

static void end_function(builder *bd) {
  bd->sp->nb++;
  bd->sp->tptr[bd->sp->nb] = bd->sp->nterm;
}

/* Monomials of total degree k in graded order (x^a y^b z^c with a descending, then b), in
 * component comp. */
static void scalar_degree(builder *bd, int dim, int k, int comp) {
  for (int a = k; a >= 0; a--) {
    if (dim == 2) {
      add_term(bd, comp, a, k - a, 0, 1.0);
      end_function(bd);
      continue;
    }
    for (int b = k - a; b >= 0; b--) {
      add_term(bd, comp, a, b, k - a - b, 1.0);
      end_function(bd);
    }
  }
}

/* Homogeneous degree-k divergence-free fields in 3D, (k+1)(k+3) of them:
 *  A: (x^a y^b z^c, -a/(b+1) x^(a-1) y^(b+1) z^c, 0) for every monomial of degree k;
 *  B: (0, d_z psi, -d_y psi) for psi = x^a y^b z^c of degree k+1 with b + c >= 1.
 * A has independent first components; B spans the fields with u_x = 0 (x is a parameter
 * of a 2D div-free field in (y, z)), so together they are a basis. */
static void divfree_degree_3d(builder *bd, int k) {
  for (int a = k; a >= 0; a--)
    for (int b = k - a; b >= 0; b--) {
      const int c = k - a - b;
      add_term(bd, 0, a, b, c, 1.0);
      if (a > 0) add_term(bd, 1, a - 1, b + 1, c, -(double)a / (b + 1));
      end_function(bd);
    }
  for (int a = k; a >= 0; a--)
    for (int b = k + 1 - a; b >= 0; b--) {
      const int c = k + 1 - a - b;
      if (c > 0) add_term(bd, 1, a, b, c - 1, (double)c);
      if (b > 0) add_term(bd, 2, a, b - 1, c, -(double)b);
      end_function(bd);
    }
}

/* 2D: (d_y psi, -d_x psi) for the k+2 monomials psi of degree k+1. */
static void divfree_degree_2d(builder *bd, int k) {
  for (int a = k + 1; a >= 0; a--) {
    const int b = k + 1 - a;
    if (b > 0) add_term(bd, 0, a, b - 1, 0, (double)b);
    if (a > 0) add_term(bd, 1, a - 1, b, 0, -(double)a);
    end_function(bd);
  }
}

int gmls_space_build(susp_ctx *ctx, int dim, gmls_basis basis, int m, gmls_space *sp) {
  SUSP_CHECK(ctx, dim == 2 || dim == 3, SUSP_ERR_INPUT, "GMLS dimension %d is not 2 or 3", dim);
  const int mmax = basis == GMLS_BASIS_DIVFREE ? 4 : (gmls_is_staggered(basis) ? 5 : 6);
  SUSP_CHECK(ctx, m >= 1 && m <= mmax, SUSP_ERR_INPUT,
             "GMLS degree m = %d out of range 1..%d for the %s basis", m, mmax,
             gmls_basis_name(basis));
  memset(sp, 0, sizeof(*sp));
  sp->dim = dim;
  sp->ncomp = basis == GMLS_BASIS_DIVFREE ? dim : 1;
  const int nb = gmls_basis_size(dim, basis, m);
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nb + 1, sizeof(int), &sp->tptr));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nb * 2, sizeof(gmls_term), &sp->terms));
  builder bd = {sp, 2 * nb};
  for (int k = 0; k <= m + (basis == GMLS_BASIS_STAGGERED); k++) {
    if (basis == GMLS_BASIS_DIVFREE) {
      if (dim == 3)
        divfree_degree_3d(&bd, k);
      else
        divfree_degree_2d(&bd, k);
    } else if (basis == GMLS_BASIS_STAGGERED_VECTOR) {
      /* every component of a degree-m vector field; the rank deficiency is left in */
      if (k <= m)
        for (int c = 0; c < dim; c++)
          scalar_degree(&bd, dim, k, c);
    } else if (!(basis == GMLS_BASIS_STAGGERED && k == 0)) {
      /* staggered: constants are the null space of the edge differences (eq. 7.1.3), so the
       * constant mode is removed on purpose and the local problem has full rank */
      scalar_degree(&bd, dim, k, 0);
    }
  }
  SUSP_CHECK(ctx, sp->nb == nb && sp->nterm <= bd.cap, SUSP_ERR_INTERNAL,
             "basis size %d != %d (%s, m = %d)", sp->nb, nb, gmls_basis_name(basis), m);
  return SUSP_OK;
}

void gmls_space_free(gmls_space *sp) {
  susp_free(&sp->tptr);
  susp_free(&sp->terms);
}

static double factorial(int n) {
  double f = 1.0;
  for (int i = 2; i <= n; i++)
    f *= i;
  return f;
}

/* d^e x^e' at 0 is e! if e == e' and 0 otherwise. */
void gmls_funcs_matrix(const gmls_space *sp, const gmls_funcs *fn, double *lambda) {
  for (int f = 0; f < fn->nf; f++)
    for (int b = 0; b < sp->nb; b++) {
      double s = 0.0;
      for (int q = 0; q < fn->natom[f]; q++) {
        const gmls_atom *at = &fn->atom[f][q];
        for (int t = sp->tptr[b]; t < sp->tptr[b + 1]; t++) {
          const gmls_term *tm = &sp->terms[t];
          if (tm->comp == at->comp && tm->e[0] == at->e[0] && tm->e[1] == at->e[1] &&
              tm->e[2] == at->e[2])
            s += tm->coef * at->coef * factorial(at->e[0]) * factorial(at->e[1]) *
                 factorial(at->e[2]);
        }
      }
      lambda[f * sp->nb + b] = s;
    }
}

static void add_value(gmls_funcs *fn, int comp) {
  const int f = fn->nf++;
  fn->order[f] = 0;
  fn->natom[f] = 1;
  fn->atom[f][0] = (gmls_atom){comp, {0, 0, 0}, 1.0};
}

static void add_deriv(gmls_funcs *fn, int comp, int k) {
  const int f = fn->nf++;
  fn->order[f] = 1;
  fn->natom[f] = 1;
  fn->atom[f][0] = (gmls_atom){comp, {k == 0, k == 1, k == 2}, 1.0};
}

static void add_lap(gmls_funcs *fn, int dim, int comp) {
  const int f = fn->nf++;
  fn->order[f] = 2;
  fn->natom[f] = dim;
  for (int k = 0; k < dim; k++)
    fn->atom[f][k] = (gmls_atom){comp, {2 * (k == 0), 2 * (k == 1), 2 * (k == 2)}, 1.0};
}

static void add_dd(gmls_funcs *fn, int k, int l) {
  const int f = fn->nf++;
  fn->order[f] = 2;
  fn->natom[f] = 1;
  fn->atom[f][0] =
      (gmls_atom){0, {(k == 0) + (l == 0), (k == 1) + (l == 1), (k == 2) + (l == 2)}, 1.0};
}

int gmls_func_dd(int dim, int k, int l) {
  if (k > l) {
    const int t = k;
    k = l;
    l = t;
  }
  int idx = 2 + dim;
  for (int a = 0; a < dim; a++)
    for (int b = a; b < dim; b++, idx++)
      if (a == k && b == l) return idx;
  return -1;
}

/* Scalar sampling: [value, d_0 .. d_{dim-1}, lap] (+ d_k d_l, k <= l, with second).
 * Div-free: [value_c (dim), d_k u_l at dim + l*dim + k (dim^2), lap_c at dim + dim^2 + c
 * (dim)]. Staggered: [lap] of q. Staggered vector: [div] of p (edge samples of p . t). */
void gmls_funcs_for_basis(int dim, gmls_basis basis, int second, gmls_funcs *fn) {
  memset(fn, 0, sizeof(*fn));
  if (basis == GMLS_BASIS_STAGGERED) {
    add_lap(fn, dim, 0);
    return;
  }
  if (basis == GMLS_BASIS_STAGGERED_VECTOR) {
    const int f = fn->nf++;
    fn->order[f] = 1;
    fn->natom[f] = dim;
    for (int c = 0; c < dim; c++)
      fn->atom[f][c] = (gmls_atom){c, {c == 0, c == 1, c == 2}, 1.0};
    return;
  }
  if (basis != GMLS_BASIS_DIVFREE) {
    add_value(fn, 0);
    for (int k = 0; k < dim; k++)
      add_deriv(fn, 0, k);
    add_lap(fn, dim, 0);
    for (int k = 0; second && k < dim; k++)
      for (int l = k; l < dim; l++)
        add_dd(fn, k, l);
    return;
  }
  for (int c = 0; c < dim; c++)
    add_value(fn, c);
  for (int l = 0; l < dim; l++)
    for (int k = 0; k < dim; k++)
      add_deriv(fn, l, k);
  for (int c = 0; c < dim; c++)
    add_lap(fn, dim, c);
}
