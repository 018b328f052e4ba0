/* GMLS: every operator reproduces polynomials of the degree of its basis to round-off
 * (Compadre's tests use 1e-9, and 9e-8 for staggered operators: DEPENDENCIES.md). The error is
 * measured relative to max(1, |exact|) on a cloud of spacing 0.1, so the scale of a k-th
 * derivative stencil (1/h^k) is part of what is tested. */
#include "gmls_test_util.h"

enum { NTGT = 24 };

typedef struct repro {
  susp_ctx *ctx;
  gmls_cloud cl;
  int dim;
  int tidx[NTGT];
  double tx[NTGT * 3];
} repro;

static void setup_cloud(repro *r, int dim, double jitter) {
  r->ctx = susp_test_ctx();
  r->dim = dim;
  const int np[3] = {10, 10, 10};
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  assert_int_equal(gmls_cloud_jittered(r->ctx, dim, np, lo, hi, jitter, 7, &r->cl), 0);
  const double c[3] = {0.5, 0.5, 0.5};
  /* targets anywhere, corners included (one-sided neighbourhoods reproduce too) */
  tu_pick_targets(&r->cl, NTGT - 1, c, 0.7, 11, r->tidx, r->tx);
  r->tidx[NTGT - 1] = 0; /* the corner point */
  for (int k = 0; k < dim; k++)
    r->tx[(NTGT - 1) * dim + k] = r->cl.x[k];
}

static void teardown_cloud(repro *r) {
  gmls_cloud_free(&r->cl);
  susp_ctx_destroy(&r->ctx);
}

/* Exact d_k u_l for vector polynomial u (comp l), k = -1: value. */
static double exact_d(const tpoly *u, int l, int k, const double *x, int dim) {
  int e[3] = {0, 0, 0};
  if (k >= 0) e[k] = 1;
  return tpoly_deriv(&u[l], e, x, dim);
}

static double exact_lap(const tpoly *u, int l, const double *x, int dim) {
  double s = 0.0;
  for (int k = 0; k < dim; k++) {
    int e[3] = {0, 0, 0};
    e[k] = 2;
    s += tpoly_deriv(&u[l], e, x, dim);
  }
  return s;
}

/* exact output o of operator op at target point x for data u (nd components) */
static double exact_op(gmls_op op, int o, const tpoly *u, int nd, const double *x, int dim) {
  switch (op) {
  case GMLS_OP_VALUE:
    return exact_d(u, o, -1, x, dim);
  case GMLS_OP_GRAD:
    return nd == 1 ? exact_d(u, 0, o, x, dim) : exact_d(u, o / dim, o % dim, x, dim);
  case GMLS_OP_DIV: {
    double s = 0.0;
    for (int k = 0; k < dim; k++)
      s += exact_d(u, k, k, x, dim);
    return s;
  }
  case GMLS_OP_CURL: {
    const int a = dim == 3 ? (o + 1) % 3 : 0, b = dim == 3 ? (o + 2) % 3 : 1;
    return exact_d(u, b, a, x, dim) - exact_d(u, a, b, x, dim);
  }
  case GMLS_OP_LAPLACIAN:
  case GMLS_OP_STAG_LAPLACIAN:
    return exact_lap(u, o, x, dim);
  case GMLS_OP_CURLCURL: { /* grad div u - lap u */
    double s = -exact_lap(u, o, x, dim);
    for (int k = 0; k < dim; k++) {
      int e[3] = {0, 0, 0};
      e[o]++;
      e[k]++;
      s += tpoly_deriv(&u[k], e, x, dim);
    }
    return s;
  }
  default:
    return NAN;
  }
}

/* Divergence-free polynomial field of degree m: u = curl A (3D) or (d_y psi, -d_x psi) (2D)
 * with random potentials of degree m + 1, written out as polynomials. */
static void divfree_field(int dim, int m, uint64_t *st, tpoly *u) {
  tpoly a[3];
  for (int c = 0; c < (dim == 3 ? 3 : 1); c++)
    tpoly_random(dim, m + 1, st, &a[c]);
  /* derivative of a polynomial as a polynomial: d_k of sum c x^e */
  for (int l = 0; l < dim; l++) {
    u[l].n = 0;
    const int terms = dim == 3 ? 2 : 1;
    for (int s = 0; s < terms; s++) {
      /* 3D: u_l = d_{l+1} A_{l+2} - d_{l+2} A_{l+1}; 2D: u_0 = d_1 psi, u_1 = -d_0 psi */
      const int k = dim == 3 ? (s == 0 ? (l + 1) % 3 : (l + 2) % 3) : (l == 0 ? 1 : 0);
      const int comp = dim == 3 ? (s == 0 ? (l + 2) % 3 : (l + 1) % 3) : 0;
      const double sign = dim == 3 ? (s == 0 ? 1.0 : -1.0) : (l == 0 ? 1.0 : -1.0);
      for (int q = 0; q < a[comp].n; q++) {
        if (a[comp].e[q][k] == 0) continue;
        tpoly *p = &u[l];
        memcpy(p->e[p->n], a[comp].e[q], sizeof(p->e[0]));
        p->c[p->n] = sign * a[comp].c[q] * p->e[p->n][k];
        p->e[p->n][k]--;
        p->n++;
      }
    }
  }
}

static void check_basis(repro *r, gmls_basis basis, int m, const gmls_op *ops, int nops,
                        double tol) {
  const int dim = r->dim, nd = gmls_data_ncomp(dim, basis);
  gmls_params p;
  gmls_params_default(dim, basis, m, &p);
  if (dim == 2)
    p.k = (int)(1.8 * gmls_basis_size(dim, basis, m) / (basis == GMLS_BASIS_DIVFREE ? 2 : 1)) + 3;
  gmls_stencils *s = NULL;
  const int rc = gmls_stencils_compute(r->ctx, &p, &r->cl, NTGT, r->tx, ops, nops, &s);
  if (rc) susp_error_print(r->ctx);
  assert_int_equal(rc, 0);
  uint64_t st = 1234 + m;
  tpoly u[3];
  const int stag = basis == GMLS_BASIS_STAGGERED || basis == GMLS_BASIS_STAGGERED_VECTOR;
  const int mdata = stag ? m + 1 : m;
  if (basis == GMLS_BASIS_DIVFREE)
    divfree_field(dim, m, &st, u);
  else
    for (int c = 0; c < nd; c++)
      tpoly_random(dim, mdata, &st, &u[c]);
  double *data = malloc(sizeof(double) * (size_t)r->cl.n * nd);
  for (int j = 0; j < r->cl.n; j++)
    for (int c = 0; c < nd; c++)
      data[j * nd + c] = exact_d(u, c, -1, r->cl.x + j * dim, dim);
  for (int q = 0; q < nops; q++) {
    const gmls_csr *a = gmls_stencils_op(s, ops[q]);
    assert_non_null(a);
    const int nout = a->nrows / NTGT;
    double *y = malloc(sizeof(double) * (size_t)a->nrows);
    gmls_csr_apply(a, data, y);
    double worst = 0.0;
    for (int t = 0; t < NTGT; t++)
      for (int o = 0; o < nout; o++) {
        const double ex = exact_op(ops[q], o, u, nd, r->tx + t * dim, dim);
        worst = fmax(worst, fabs(y[t * nout + o] - ex) / fmax(1.0, fabs(ex)));
      }
    printf("  %dD %-9s m=%d %-20s max rel err %.2e (tol %.0e)\n", dim, gmls_basis_name(basis), m,
           gmls_op_name(ops[q]), worst, tol);
    assert_true(worst <= tol);
    free(y);
  }
  free(data);
  gmls_stencils_destroy(&s);
}

static void run_all(int dim, double jitter) {
  repro r;
  setup_cloud(&r, dim, jitter);
  const gmls_op sops[] = {GMLS_OP_VALUE, GMLS_OP_GRAD, GMLS_OP_LAPLACIAN};
  const gmls_op vops[] = {GMLS_OP_VALUE, GMLS_OP_GRAD,      GMLS_OP_DIV,
                          GMLS_OP_CURL,  GMLS_OP_LAPLACIAN, GMLS_OP_CURLCURL};
  const gmls_op dops[] = {GMLS_OP_VALUE, GMLS_OP_GRAD,      GMLS_OP_DIV,
                          GMLS_OP_CURL,  GMLS_OP_LAPLACIAN, GMLS_OP_CURLCURL};
  const gmls_op gops[] = {GMLS_OP_STAG_LAPLACIAN};
  for (int m = 1; m <= 6; m++)
    check_basis(&r, GMLS_BASIS_SCALAR, m, sops, 3, 1e-9);
  for (int m = 1; m <= 4; m++)
    check_basis(&r, GMLS_BASIS_VECTOR, m, vops, 6, 1e-9);
  for (int m = 1; m <= 4; m++)
    check_basis(&r, GMLS_BASIS_DIVFREE, m, dops, 6, 1e-9);
  for (int m = 1; m <= 4; m++)
    check_basis(&r, GMLS_BASIS_STAGGERED, m, gops, 1, 9e-8);
  for (int m = 1; m <= 4; m++)
    check_basis(&r, GMLS_BASIS_STAGGERED_VECTOR, m, gops, 1, 9e-8);
  teardown_cloud(&r);
}

static void test_reproduction_3d(void **state) {
  (void)state;
  run_all(3, 0.4);
}

static void test_reproduction_2d(void **state) {
  (void)state;
  run_all(2, 0.4);
}

/* The staggered divergence of edge fluxes (eq. 7.1.4) composed with the edge gradient
 * (eq. 7.1.3) equals the node-to-node staggered Laplacian, and reproduces lap p for p of
 * degree m + 1. */
static void test_edge_div_composition(void **state) {
  (void)state;
  repro r;
  setup_cloud(&r, 3, 0.4);
  for (int m = 1; m <= 4; m++) {
    gmls_params p;
    gmls_params_default(3, GMLS_BASIS_STAGGERED, m, &p);
    const gmls_op ops[] = {GMLS_OP_EDGE_DIV, GMLS_OP_STAG_LAPLACIAN};
    gmls_stencils *s = NULL;
    assert_int_equal(gmls_stencils_compute(r.ctx, &p, &r.cl, NTGT, r.tx, ops, 2, &s), 0);
    const gmls_csr *g = gmls_stencils_edge_grad(s), *d = gmls_stencils_op(s, GMLS_OP_EDGE_DIV);
    const gmls_csr *l = gmls_stencils_op(s, GMLS_OP_STAG_LAPLACIAN);
    uint64_t st = 99;
    tpoly u;
    tpoly_random(3, m + 1, &st, &u);
    double *pv = malloc(sizeof(double) * (size_t)r.cl.n),
           *f = malloc(sizeof(double) * (size_t)g->nrows);
    double y1[NTGT], y2[NTGT];
    for (int j = 0; j < r.cl.n; j++)
      pv[j] = exact_d(&u, 0, -1, r.cl.x + 3 * j, 3);
    gmls_csr_apply(g, pv, f);
    gmls_csr_apply(d, f, y1);
    gmls_csr_apply(l, pv, y2);
    for (int t = 0; t < NTGT; t++) {
      const double ex = exact_lap(&u, 0, r.tx + 3 * t, 3);
      assert_close(y1[t], y2[t], 1e-9 * fmax(1.0, fabs(ex)));
      assert_close(y1[t], ex, 9e-8 * fmax(1.0, fabs(ex)));
    }
    free(pv);
    free(f);
    gmls_stencils_destroy(&s);
  }
  teardown_cloud(&r);
}

/* The general vector form of eq. 7.1.4 (p in (P_m)^3, pivoted QR, rank C(m+4,3) - 1) and the
 * gradient form (p = grad q) have the same column space (q(x) = int_0^1 p(s x) . x ds has the
 * samples of p) and div p(0) lies in the row space, so their edge-divergence weights agree
 * (exact derivation in gmls/stencils.c); checked to 1e-9 relative to the largest weight. */
static void test_staggered_forms_agree(void **state) {
  (void)state;
  repro r;
  setup_cloud(&r, 3, 0.4);
  for (int m = 1; m <= 4; m++) {
    gmls_stencils *s[2] = {NULL, NULL};
    const gmls_basis b[2] = {GMLS_BASIS_STAGGERED, GMLS_BASIS_STAGGERED_VECTOR};
    const gmls_op ops[] = {GMLS_OP_EDGE_DIV};
    for (int q = 0; q < 2; q++) {
      gmls_params p;
      gmls_params_default(3, b[q], m, &p);
      assert_int_equal(gmls_stencils_compute(r.ctx, &p, &r.cl, NTGT, r.tx, ops, 1, &s[q]), 0);
    }
    const gmls_csr *a = gmls_stencils_op(s[0], GMLS_OP_EDGE_DIV);
    const gmls_csr *c = gmls_stencils_op(s[1], GMLS_OP_EDGE_DIV);
    assert_int_equal(a->rowptr[a->nrows], c->rowptr[c->nrows]);
    double wmax = 0.0, dmax = 0.0;
    for (int q = 0; q < a->rowptr[a->nrows]; q++) {
      assert_int_equal(a->col[q], c->col[q]);
      wmax = fmax(wmax, fabs(a->val[q]));
      dmax = fmax(dmax, fabs(a->val[q] - c->val[q]));
    }
    printf("  m=%d edge-div weights, gradient vs vector form: max diff / max weight %.2e "
           "(max cond %.2e / %.2e)\n",
           m, dmax / wmax, gmls_stencils_max_cond(s[0]), gmls_stencils_max_cond(s[1]));
    assert_true(dmax <= 1e-9 * wmax);
    gmls_stencils_destroy(&s[0]);
    gmls_stencils_destroy(&s[1]);
  }
  teardown_cloud(&r);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_reproduction_3d),
      cmocka_unit_test(test_reproduction_2d),
      cmocka_unit_test(test_edge_div_composition),
      cmocka_unit_test(test_staggered_forms_agree),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
