/* Per-size-ratio tables of the exact and FCM functions, built once and interpolated:
 * nodes uniform in u = ln(xi) on [ln XI_MIN, ln XI_MAX]; the exact functions are stored
 * without their singular part pref (h1/xi + h2 log(1/xi) + h3 xi log(1/xi)), which is added
 * back in closed form at lookup; 4-point Lagrange interpolation in u (error O(du^4)). */
#include <math.h>

#include "error.h"
#include "resistance_impl.h"

#define RT_XI_MIN 1e-6
#define RT_XI_MAX 4.0

struct susp_res_table {
  double lambda, xi_c, u0, du;
  int n;
  double h[SUSP_RES_NFAMILY][SUSP_RES_NMEMBER][3]; /* singular coefficients, prefactor in */
  /* reg, fcm: [n][NFAMILY][NMEMBER] regular part of the exact functions, FCM; owned */
  double *reg, *fcm;
};

static size_t rt_at(int i, int f, int m) {
  return ((size_t)i * SUSP_RES_NFAMILY + (size_t)f) * SUSP_RES_NMEMBER + (size_t)m;
}

static double rt_singular(const double h[3], double xi) {
  double lg = log(1.0 / xi);
  return h[0] / xi + h[1] * lg + h[2] * xi * lg;
}

static int rt_fill(susp_ctx *ctx, susp_res_table *t, const susp_res_pair *pair) {
  for (int i = 0; i < t->n; i++) {
    double xi = exp(t->u0 + i * t->du);
    susp_res_values ex, fc;
    SUSP_CALL(ctx, susp_res_pair_series(ctx, pair, xi, 0, &ex));
    SUSP_CALL(ctx, susp_res_fcm(ctx, t->lambda, xi, 1, &fc));
    for (int f = 0; f < SUSP_RES_NFAMILY; f++)
      for (int m = 0; m < SUSP_RES_NMEMBER; m++) {
        t->reg[rt_at(i, f, m)] = ex.v[f][m] - rt_singular(t->h[f][m], xi);
        t->fcm[rt_at(i, f, m)] = fc.v[f][m];
      }
  }
  return SUSP_OK;
}

int susp_res_table_create(susp_ctx *ctx, const susp_res_twin *twin, double lambda, double xi_c,
                          int nodes, susp_res_table **out) {
  SUSP_CHECK(ctx, out && twin, SUSP_ERR_INTERNAL, "NULL argument");
  SUSP_CHECK(ctx, nodes >= 16 && nodes <= 100000, SUSP_ERR_INPUT, "table nodes %d", nodes);
  SUSP_CHECK(ctx, xi_c > 0.0 && xi_c < RT_XI_MAX, SUSP_ERR_INPUT,
             "lubrication cut-off xi_c = %g outside (0, %g)", xi_c, RT_XI_MAX);
  susp_res_table *t = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *t, &t));
  *out = t;
  t->lambda = lambda;
  t->xi_c = xi_c;
  t->n = nodes;
  t->u0 = log(RT_XI_MIN);
  t->du = (log(RT_XI_MAX) - t->u0) / (nodes - 1);
  for (int f = 0; f < SUSP_RES_NFAMILY; f++)
    for (int m = 0; m < SUSP_RES_NMEMBER; m++)
      susp_res_singular((susp_res_family)f, m, lambda, t->h[f][m]);
  size_t sz = (size_t)nodes * SUSP_RES_NFAMILY * SUSP_RES_NMEMBER;
  susp_res_pair *pair = NULL;
  int rc = susp_calloc(ctx, sz, sizeof(double), &t->reg);
  if (!rc) rc = susp_calloc(ctx, sz, sizeof(double), &t->fcm);
  if (!rc) rc = susp_res_pair_create(ctx, twin, lambda, &pair);
  if (!rc) rc = rt_fill(ctx, t, pair);
  susp_res_pair_destroy(&pair);
  if (rc) {
    susp_res_table_destroy(out);
    return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, "table");
  }
  return SUSP_OK;
}

void susp_res_table_destroy(susp_res_table **t) {
  if (!t || !*t) return;
  susp_free(&(*t)->reg);
  susp_free(&(*t)->fcm);
  susp_free(t);
}

double susp_res_table_lambda(const susp_res_table *t) {
  return t->lambda;
}
double susp_res_table_xi_max(const susp_res_table *t) {
  (void)t;
  return RT_XI_MAX;
}

/* Seed eq. 6.2.7: weight of the exact-minus-FCM difference, 1 below 0.9 xi_c, 0 above xi_c,
 * f = 3t^2 - 2t^3 (C1) in between. */
double susp_res_taper(double xi, double xi_c) {
  if (xi <= 0.9 * xi_c) return 1.0;
  if (xi >= xi_c) return 0.0;
  double s = (xi - 0.9 * xi_c) / (0.1 * xi_c);
  return 1.0 - s * s * (3.0 - 2.0 * s);
}

/* 4-point Lagrange weights at node offset x in [0, 1) from node i0 + 1 (nodes i0..i0+3). */
static void rt_weights(double x, double w[4]) {
  double a = x + 1.0, b = x, c = x - 1.0, d = x - 2.0;
  w[0] = -b * c * d / 6.0;
  w[1] = a * c * d / 2.0;
  w[2] = -a * b * d / 2.0;
  w[3] = a * b * c / 6.0;
}

int susp_res_table_lookup(susp_ctx *ctx, const susp_res_table *t, double xi, susp_res_values *exact,
                          susp_res_values *fcm, susp_res_values *corr) {
  SUSP_CHECK(ctx, xi > 0.0 && xi <= RT_XI_MAX, SUSP_ERR_INPUT,
             "gap xi = %g outside the table (0, %g]", xi, RT_XI_MAX);
  double x = (log(xi) - t->u0) / t->du, w[4];
  int i0 = (int)floor(x) - 1;
  if (i0 < 0) i0 = 0;
  if (i0 > t->n - 4) i0 = t->n - 4;
  rt_weights(xi < RT_XI_MIN ? -1.0 : x - (i0 + 1), w); /* below the table: first node */
  double taper = susp_res_taper(xi, t->xi_c);
  for (int f = 0; f < SUSP_RES_NFAMILY; f++)
    for (int m = 0; m < SUSP_RES_NMEMBER; m++) {
      double e = 0.0, g = 0.0;
      for (int k = 0; k < 4; k++) {
        e += w[k] * t->reg[rt_at(i0 + k, f, m)];
        g += w[k] * t->fcm[rt_at(i0 + k, f, m)];
      }
      e += rt_singular(t->h[f][m], xi);
      if (exact) exact->v[f][m] = e;
      if (fcm) fcm->v[f][m] = g;
      if (corr) corr->v[f][m] = taper * (e - g);
    }
  for (int f = 0; f < SUSP_RES_NFAMILY; f++) {
    if (exact) exact->avail[f] = 1;
    if (fcm) fcm->avail[f] = 1;
    if (corr) corr->avail[f] = 1;
  }
  return SUSP_OK;
}
