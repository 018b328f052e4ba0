/* A sphere held fixed near a plane wall in a shear flow (fcm/include/wall.h): the published
 * functions F^s*, T^s* of Goldman, Cox & Brenner (1967b, Chem. Eng. Sci. 22, 653, their table
 * of the forces and couples on the fixed sphere; GCB II) at the bispherical parameters
 * alpha = 3, 2, 1.5, 1, 0.5, 0.3, 0.1, 0.08 (h/a = cosh alpha, the rows of their part I
 * tables) and at contact (O'Neill 1968, Chem. Eng. Sci. 23, 1293: 1.7005, 0.9440),
 * interpolated by a natural cubic spline in s = a/h = 1/cosh alpha through those rows and the
 * far-field limit F^s* = T^s* = 1 at s = 0. Why s: the rows are spread evenly in it over the
 * range that matters (s = 0.1 .. 1), and the far field (F^s* = 1 + (9/16) s, GCB II; T^s* =
 * 1 - O(s^3)) is smooth in it; the leave-one-out error of the spline (each row predicted by the
 * others) is 2.2e-4 .. 5.2e-4 over alpha = 0.1 .. 2 in s against 6.1e-3 / 9.8e-4 in alpha
 * (docs/lubrication_wall.md).
 * Not computed from a series here (GCB II obtain them by Brenner's quadrature of the
 * translating and rotating sphere's surface tractions, which wall_exact.c does not form). */
#include <lapacke.h>
#include <math.h>

#include "error.h"
#include "wall.h"

/* GCB II table: alpha, F^s* = F / (6 pi mu a h gamma), T^s* = T / (4 pi mu a^3 gamma) */
static const double shear_alpha[SUSP_WALL_SHEAR_NODES] = {0.0, 0.08, 0.1, 0.3, 0.5,
                                                          1.0, 1.5,  2.0, 3.0};
static const double shear_fs[SUSP_WALL_SHEAR_NODES] = {1.7005, 1.6982, 1.6969, 1.6682, 1.6160,
                                                       1.4391, 1.2780, 1.1671, 1.0587};
static const double shear_ts[SUSP_WALL_SHEAR_NODES] = {0.94399, 0.94427, 0.94442, 0.94769, 0.95374,
                                                       0.97419, 0.99010, 0.99711, 0.99981};

void susp_wall_shear_published(const double **alpha, const double **fs, const double **ts) {
  *alpha = shear_alpha;
  *fs = shear_fs;
  *ts = shear_ts;
}

/* Natural cubic spline through (x_k, y_k), k < m (4 <= m <= 10, x ascending), at `at`: second
 * derivatives
 * M_k from the tridiagonal system h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1} =
 * 6 (slope_k - slope_{k-1}), M_0 = M_{m-1} = 0 (LAPACK dgtsv). */
static int shear_spline(susp_ctx *ctx, int m, const double *x, const double *y, double at,
                        double *out) {
  double dl[9], d[9], du[9], b[9], M[10] = {0};
  const int ni = m - 2;
  for (int k = 1; k <= ni; k++) {
    const double h0 = x[k] - x[k - 1], h1 = x[k + 1] - x[k];
    d[k - 1] = 2.0 * (h0 + h1);
    if (k > 1) dl[k - 2] = h0;
    if (k < ni) du[k - 1] = h1;
    b[k - 1] = 6.0 * ((y[k + 1] - y[k]) / h1 - (y[k] - y[k - 1]) / h0);
  }
  const lapack_int info = LAPACKE_dgtsv(LAPACK_COL_MAJOR, ni, 1, dl, d, du, b, ni);
  SUSP_CHECK(ctx, info == 0, SUSP_ERR_INTERNAL, "shear spline: dgtsv info %d", (int)info);
  for (int k = 1; k <= ni; k++)
    M[k] = b[k - 1];
  int k = 0;
  while (k < m - 2 && at > x[k + 1])
    k++;
  const double h = x[k + 1] - x[k], s = (at - x[k]) / h, t = 1.0 - s;
  *out =
      t * y[k] + s * y[k + 1] + h * h / 6.0 * ((t * t * t - t) * M[k] + (s * s * s - s) * M[k + 1]);
  return SUSP_OK;
}

int susp_wall_shear_exact(susp_ctx *ctx, double delta, int skip, double *fs, double *ts) {
  SUSP_CHECK(ctx, fs && ts, SUSP_ERR_INTERNAL, "NULL argument");
  SUSP_CHECK(ctx, delta >= 0.0 && isfinite(delta), SUSP_ERR_INPUT,
             "sphere-wall gap delta = %g must be non-negative", delta);
  SUSP_CHECK(ctx, skip >= -1 && skip < SUSP_WALL_SHEAR_NODES, SUSP_ERR_INTERNAL, "skip %d", skip);
  /* nodes ascending in s: infinity (s = 0, F^s* = T^s* = 1), then the rows alpha = 3 .. 0 */
  double x[SUSP_WALL_SHEAR_NODES + 1], yf[SUSP_WALL_SHEAR_NODES + 1], yt[SUSP_WALL_SHEAR_NODES + 1];
  x[0] = 0.0;
  yf[0] = yt[0] = 1.0;
  int m = 1;
  for (int k = SUSP_WALL_SHEAR_NODES - 1; k >= 0; k--) {
    if (k == skip) continue;
    x[m] = 1.0 / cosh(shear_alpha[k]);
    yf[m] = shear_fs[k];
    yt[m] = shear_ts[k];
    m++;
  }
  const double sa = 1.0 / (1.0 + delta);
  SUSP_CALL(ctx, shear_spline(ctx, m, x, yf, sa, fs));
  SUSP_CALL(ctx, shear_spline(ctx, m, x, yt, sa, ts));
  return SUSP_OK;
}
