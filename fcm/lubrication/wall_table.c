/* Table of the exact sphere-wall functions: regular parts (exact - susp_wall_singular) at
 * nodes uniform in u = ln delta over [1e-5, 10], 4-point Lagrange interpolation in u (error
 * O(du^4), measured in docs/lubrication_wall.md). The regular parts tend to constants plus
 * O(delta ln delta) at the wall, so they are smooth in u there. */
#include <math.h>

#include "error.h"
#include "wall.h"

struct susp_wall_table {
  int n;
  double u0, du;
  double *reg; /* [n][SUSP_WALL_NFUNC] regular parts; owned */
};

int susp_wall_table_create(susp_ctx *ctx, int nodes, susp_wall_table **out) {
  SUSP_CHECK(ctx, out, SUSP_ERR_INTERNAL, "NULL argument");
  if (nodes == 0) nodes = 241;
  SUSP_CHECK(ctx, nodes >= 8 && nodes <= 100000, SUSP_ERR_INPUT, "sphere-wall table nodes %d",
             nodes);
  susp_wall_table *t = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *t, &t));
  *out = t;
  t->n = nodes;
  t->u0 = log(SUSP_WALL_TABLE_DMIN);
  t->du = (log(SUSP_WALL_TABLE_DMAX) - t->u0) / (nodes - 1);
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nodes * SUSP_WALL_NFUNC, sizeof(double), &t->reg));
  for (int i = 0; i < nodes; i++) {
    const double d = exp(t->u0 + i * t->du);
    susp_wall_values ex, sg;
    SUSP_CALL(ctx, susp_wall_exact(ctx, d, 0, &ex, NULL));
    susp_wall_singular(d, &sg);
    for (int k = 0; k < SUSP_WALL_NFUNC; k++)
      t->reg[(size_t)i * SUSP_WALL_NFUNC + k] = ex.f[k] - sg.f[k];
  }
  return SUSP_OK;
}

void susp_wall_table_destroy(susp_wall_table **t) {
  if (!t || !*t) return;
  susp_free(&(*t)->reg);
  susp_free(t);
  *t = NULL;
}

int susp_wall_table_nodes(const susp_wall_table *t) {
  return t ? t->n : 0;
}

int susp_wall_table_lookup(susp_ctx *ctx, const susp_wall_table *t, double delta,
                           susp_wall_values *out) {
  SUSP_CHECK(ctx, t && out, SUSP_ERR_INTERNAL, "NULL argument");
  SUSP_CHECK(ctx, delta > 0.0 && isfinite(delta), SUSP_ERR_INPUT,
             "sphere-wall gap delta = %g must be positive", delta);
  if (delta > SUSP_WALL_TABLE_DMAX) return susp_wall_exact(ctx, delta, 0, out, NULL);
  susp_wall_values sg;
  susp_wall_singular(delta, &sg);
  if (delta <= SUSP_WALL_TABLE_DMIN) {
    for (int k = 0; k < SUSP_WALL_NFUNC; k++)
      out->f[k] = sg.f[k] + t->reg[k];
    return SUSP_OK;
  }
  const double x = (log(delta) - t->u0) / t->du;
  int i0 = (int)floor(x) - 1; /* stencil i0 .. i0 + 3 around x */
  if (i0 < 0) i0 = 0;
  if (i0 > t->n - 4) i0 = t->n - 4;
  double w[4];
  for (int j = 0; j < 4; j++) {
    w[j] = 1.0;
    for (int m = 0; m < 4; m++)
      if (m != j) w[j] *= (x - (i0 + m)) / (double)(j - m);
  }
  for (int k = 0; k < SUSP_WALL_NFUNC; k++) {
    double v = 0.0;
    for (int j = 0; j < 4; j++)
      v += w[j] * t->reg[(size_t)(i0 + j) * SUSP_WALL_NFUNC + k];
    out->f[k] = sg.f[k] + v;
  }
  return SUSP_OK;
}
