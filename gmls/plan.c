/* GMLS operator plans: how each output row of an operator combines the weights of the
 * target functionals (gmls_funcs_for_basis) on the data components. */
#include "gmls_impl.h"

#include <string.h>

static void item(gmls_rowplan *r, int comp, int func, double sign) {
  r->comp[r->nitem] = comp;
  r->func[r->nitem] = func;
  r->sign[r->nitem] = sign;
  r->nitem++;
}

/* curl rows from gradient functionals g(l, k) = d_k u_l: curl_0 = d_1 u_2 - d_2 u_1, ... */
static void curl_rows(gmls_opplan *pl, int dim, int coupled, int gbase) {
  const int cyc[3][2] = {{1, 2}, {2, 0}, {0, 1}};
  const int nrow = dim == 3 ? 3 : 1;
  pl->nout = nrow;
  for (int o = 0; o < nrow; o++) {
    const int a = dim == 3 ? cyc[o][0] : 0, b = dim == 3 ? cyc[o][1] : 1;
    /* curl_o = d_a u_b - d_b u_a */
    if (coupled) {
      item(&pl->row[o], -1, gbase + b * dim + a, 1.0);
      item(&pl->row[o], -1, gbase + a * dim + b, -1.0);
    } else {
      item(&pl->row[o], b, 1 + a, 1.0);
      item(&pl->row[o], a, 1 + b, -1.0);
    }
  }
}

/* Scalar sampling, scalar data (func 0 value, 1+k d_k, 1+dim lap). */
static int plan_scalar(gmls_opplan *pl, int dim, gmls_op op) {
  switch (op) {
  case GMLS_OP_VALUE:
    pl->nout = 1;
    item(&pl->row[0], 0, 0, 1.0);
    return 0;
  case GMLS_OP_GRAD:
    pl->nout = dim;
    for (int k = 0; k < dim; k++)
      item(&pl->row[k], 0, 1 + k, 1.0);
    return 0;
  case GMLS_OP_LAPLACIAN:
    pl->nout = 1;
    item(&pl->row[0], 0, 1 + dim, 1.0);
    return 0;
  default:
    return -1;
  }
}

/* Scalar sampling, vector data: every component with the same scalar weights. */
static int plan_vector(gmls_opplan *pl, int dim, gmls_op op) {
  switch (op) {
  case GMLS_OP_VALUE:
    pl->nout = dim;
    for (int o = 0; o < dim; o++)
      item(&pl->row[o], o, 0, 1.0);
    return 0;
  case GMLS_OP_GRAD:
    pl->nout = dim * dim;
    for (int l = 0; l < dim; l++)
      for (int k = 0; k < dim; k++)
        item(&pl->row[l * dim + k], l, 1 + k, 1.0);
    return 0;
  case GMLS_OP_DIV:
    pl->nout = 1;
    for (int k = 0; k < dim; k++)
      item(&pl->row[0], k, 1 + k, 1.0);
    return 0;
  case GMLS_OP_CURL:
    curl_rows(pl, dim, 0, 0);
    return 0;
  case GMLS_OP_LAPLACIAN:
    pl->nout = dim;
    for (int o = 0; o < dim; o++)
      item(&pl->row[o], o, 1 + dim, 1.0);
    return 0;
  case GMLS_OP_CURLCURL:
    /* (curl curl u)_o = d_o div u - lap u_o = sum_{k != o} (d_o d_k u_k - d_k d_k u_o) */
    pl->nout = dim;
    for (int o = 0; o < dim; o++)
      for (int k = 0; k < dim; k++) {
        if (k == o) continue;
        item(&pl->row[o], k, gmls_func_dd(dim, o, k), 1.0);
        item(&pl->row[o], o, gmls_func_dd(dim, k, k), -1.0);
      }
    return 0;
  default:
    return -1;
  }
}

/* Coupled (div-free) sampling: funcs value_c, grad (l,k), lap_c. */
static int plan_divfree(gmls_opplan *pl, int dim, gmls_op op) {
  const int g = dim, lap = dim + dim * dim;
  switch (op) {
  case GMLS_OP_VALUE:
    pl->nout = dim;
    for (int o = 0; o < dim; o++)
      item(&pl->row[o], -1, o, 1.0);
    return 0;
  case GMLS_OP_GRAD:
    pl->nout = dim * dim;
    for (int o = 0; o < dim * dim; o++)
      item(&pl->row[o], -1, g + o, 1.0);
    return 0;
  case GMLS_OP_DIV:
    pl->nout = 1;
    for (int k = 0; k < dim; k++)
      item(&pl->row[0], -1, g + k * dim + k, 1.0);
    return 0;
  case GMLS_OP_CURL:
    curl_rows(pl, dim, 1, g);
    return 0;
  case GMLS_OP_LAPLACIAN:
    pl->nout = dim;
    for (int o = 0; o < dim; o++)
      item(&pl->row[o], -1, lap + o, 1.0);
    return 0;
  case GMLS_OP_CURLCURL:
    /* curl curl u = grad div u - lap u = -lap u on divergence-free fields (seed eq. 7.1.5) */
    pl->nout = dim;
    for (int o = 0; o < dim; o++)
      item(&pl->row[o], -1, lap + o, -1.0);
    return 0;
  default:
    return -1;
  }
}

int gmls_opplan_make(susp_ctx *ctx, int dim, gmls_basis basis, gmls_op op, gmls_opplan *pl) {
  memset(pl, 0, sizeof(*pl));
  pl->op = op;
  int rc = -1;
  if (basis == GMLS_BASIS_SCALAR) {
    pl->kind = GMLS_PLAN_SEPARABLE;
    rc = plan_scalar(pl, dim, op);
  } else if (basis == GMLS_BASIS_VECTOR) {
    pl->kind = GMLS_PLAN_SEPARABLE;
    rc = plan_vector(pl, dim, op);
  } else if (basis == GMLS_BASIS_DIVFREE) {
    pl->kind = GMLS_PLAN_COUPLED;
    rc = plan_divfree(pl, dim, op);
  } else if (gmls_is_staggered(basis) && (op == GMLS_OP_EDGE_DIV || op == GMLS_OP_STAG_LAPLACIAN)) {
    pl->kind = op == GMLS_OP_EDGE_DIV ? GMLS_PLAN_EDGE : GMLS_PLAN_STAGLAP;
    pl->nout = 1;
    item(&pl->row[0], 0, 0, 1.0);
    rc = 0;
  }
  SUSP_CHECK(ctx, rc == 0, SUSP_ERR_INPUT, "the GMLS %s basis has no %s operator",
             gmls_basis_name(basis), gmls_op_name(op));
  return SUSP_OK;
}

int gmls_opplan_per_nbr(const gmls_opplan *pl, int o, int dim) {
  switch (pl->kind) {
  case GMLS_PLAN_SEPARABLE:
    return pl->row[o].nitem;
  case GMLS_PLAN_COUPLED:
    return dim;
  default:
    return 1;
  }
}
