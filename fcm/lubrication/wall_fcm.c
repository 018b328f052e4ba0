/* The FCM channel's own sphere-wall resistance and the sphere-wall lubrication correction.
 *
 * One sphere in the channel (with stresslets; without: the 6 x 6 (F, T) -> (V, Omega) block
 * only): the 11 x 11 mobility (F, T, S) -> (V, Omega, E) from 11 channel
 * solves (unit loads; S and E in the channel's components 11, 12, 13, 22, 23, S_33 = -S_11 -
 * S_22), the rigidity constraint E = 0 eliminated by the Schur complement
 *   M = M_VF - M_VS M_ES^-1 M_EF   (the stresslet the solver's CG converges to),
 * and R_FCM = M^-1 (6 x 6, LAPACK dgesv). Tabulated at gaps uniform in delta on [0, delta_c]
 * from the bottom wall (the FCM response is smooth in the height: no singular part), read by
 * 4-point Lagrange interpolation. The correction for a sphere at height y is, per wall,
 *   taper(delta) [R_exact(delta, n) - R_FCM(delta)],
 * seed eq. 6.2.7 taper; for the top wall (n = -e_y) the table is reflected, y -> H - y:
 * velocities and forces pick up P = diag(1, -1, 1), angular velocities and torques -P
 * (pseudovectors), so R_top = Q R_bottom Q, Q = diag(1, -1, 1, -1, 1, -1). */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "domain.h"
#include "error.h"
#include "flow.h"
#include "resistance.h"
#include "wall.h"

struct susp_wall_fcm {
  double a, delta_c, H;
  int n;
  double *r;   /* [n][36] FCM resistance at delta_j = delta_c j / (n - 1), bottom wall; owned */
  double *phi; /* [n][2] FCM shear functions at delta_j (susp_wall_fcm_measure_shear); owned */
};

int susp_wall_fcm_measure(susp_ctx *ctx, fcm_channel *ch, double a, const double pos[3],
                          int stresslets, double *r) {
  SUSP_CHECK(ctx, ch && pos && r, SUSP_ERR_INTERNAL, "NULL argument");
  double m[11][11] = {{0}}; /* m[out][in]: out = (V 3, Omega 3, E 5), in = (F 3, T 3, S 5) */
  const int ncol = stresslets ? 11 : 6;
  for (int j = 0; j < ncol; j++) {
    double F[3] = {0, 0, 0}, T[3] = {0, 0, 0}, S[5] = {0, 0, 0, 0, 0}, V[3], W[3], E[5];
    if (j < 3)
      F[j] = 1.0;
    else if (j < 6)
      T[j - 3] = 1.0;
    else
      S[j - 6] = 1.0;
    SUSP_CALL(ctx, fcm_channel_mobility(ch, NULL, 0.0, 1, pos, &a, F, T, S, V, W, E));
    for (int i = 0; i < 3; i++) {
      m[i][j] = V[i];
      m[i + 3][j] = W[i];
    }
    for (int i = 0; i < 5; i++)
      m[i + 6][j] = E[i];
  }
  /* X = M_ES^-1 M_EF (5 x 6), column-major for dgesv (X = 0 without stresslets) */
  double es[25] = {0}, x[30] = {0};
  lapack_int piv[6], info = 0;
  for (int i = 0; i < 5 && stresslets; i++)
    for (int k = 0; k < 5; k++)
      es[k * 5 + i] = m[6 + i][6 + k];
  for (int i = 0; i < 5 && stresslets; i++)
    for (int k = 0; k < 6; k++)
      x[k * 5 + i] = m[6 + i][k];
  if (stresslets) info = LAPACKE_dgesv(LAPACK_COL_MAJOR, 5, 6, es, 5, piv, x, 5);
  SUSP_CHECK(ctx, info == 0, SUSP_ERR_INTERNAL, "FCM strain-stresslet block singular (%d)",
             (int)info);
  double mob[36], id[36];
  for (int i = 0; i < 6; i++)
    for (int k = 0; k < 6; k++) {
      double s = m[i][k];
      for (int q = 0; q < 5; q++)
        s -= m[i][6 + q] * x[k * 5 + q];
      mob[k * 6 + i] = s; /* column-major */
      id[k * 6 + i] = (i == k);
    }
  info = LAPACKE_dgesv(LAPACK_COL_MAJOR, 6, 6, mob, 6, piv, id, 6);
  SUSP_CHECK(ctx, info == 0, SUSP_ERR_INTERNAL, "FCM sphere mobility singular (%d)", (int)info);
  for (int i = 0; i < 6; i++)
    for (int k = 0; k < 6; k++)
      r[6 * i + k] = id[k * 6 + i];
  return SUSP_OK;
}

/* The channel's height and a domain of its sizes (for the unit Couette flow). */
static int wall_fcm_domain(susp_ctx *ctx, fcm_channel *ch, susp_domain *dom) {
  int n[3];
  double h[3];
  fcm_channel_sizes(ch, n, h);
  const double L[3] = {n[0] * h[0], fcm_channel_nodes(ch)[n[1] - 1], n[2] * h[2]};
  return susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, L, dom);
}

int susp_wall_fcm_measure_shear(susp_ctx *ctx, fcm_channel *ch, double a, const double pos[3],
                                int stresslets, const double *r, double *load, double phi[2]) {
  SUSP_CHECK(ctx, ch && pos && r && phi, SUSP_ERR_INTERNAL, "NULL argument");
  susp_domain dom;
  SUSP_CALL(ctx, wall_fcm_domain(ctx, ch, &dom));
  susp_flow flow = {0};
  flow.kind = SUSP_FLOW_COUETTE;
  flow.viscosity = 1.0; /* Couette's velocity does not depend on it */
  flow.shear_rate = 1.0;
  flow.schedule = SUSP_SCHEDULE_STEADY;
  double V[3], W[3], E[5];
  /* the free sphere in the flow, no stresslet: (V, W, E) = u_flow + its disturbance */
  SUSP_CALL(ctx, fcm_channel_mobility(ch, &flow, 0.0, 1, pos, &a, NULL, NULL, NULL, V, W, E));
  if (stresslets) {
    /* rigidity: the stresslet S with E + M_ES S = 0, then (V, W) += M_(V,W)S S: 5 unit
       stresslet solves (walls at rest) */
    double mes[25], mvs[30], s5[5];
    for (int j = 0; j < 5; j++) {
      double S[5] = {0, 0, 0, 0, 0}, v[3], w[3], e[5];
      S[j] = 1.0;
      SUSP_CALL(ctx, fcm_channel_mobility(ch, NULL, 0.0, 1, pos, &a, NULL, NULL, S, v, w, e));
      for (int i = 0; i < 5; i++)
        mes[j * 5 + i] = e[i]; /* column-major */
      for (int i = 0; i < 3; i++) {
        mvs[j * 6 + i] = v[i];
        mvs[j * 6 + 3 + i] = w[i];
      }
    }
    lapack_int piv[5];
    for (int i = 0; i < 5; i++)
      s5[i] = -E[i];
    const lapack_int info = LAPACKE_dgesv(LAPACK_COL_MAJOR, 5, 1, mes, 5, piv, s5, 5);
    SUSP_CHECK(ctx, info == 0, SUSP_ERR_INTERNAL, "FCM strain-stresslet block singular (%d)",
               (int)info);
    for (int j = 0; j < 5; j++)
      for (int i = 0; i < 3; i++) {
        V[i] += mvs[j * 6 + i] * s5[j];
        W[i] += mvs[j * 6 + 3 + i] * s5[j];
      }
  }
  /* u_E relative to the bottom wall (u_z = y - H/2 moves it at -H/2): the held sphere's load
     of the fluid is r u_E (the free sphere's motion u_E = M (-load) + u_E' = 0 otherwise) */
  const double ue[6] = {V[0], V[1], V[2] + 0.5 * dom.length[1], W[0], W[1], W[2]};
  double ld[6];
  for (int i = 0; i < 6; i++) {
    double v = 0.0;
    for (int k = 0; k < 6; k++)
      v += r[6 * i + k] * ue[k];
    ld[i] = v;
  }
  if (load)
    for (int i = 0; i < 6; i++)
      load[i] = ld[i];
  phi[0] = ld[2] / (6.0 * M_PI * a * pos[1]);
  phi[1] = ld[3] / (4.0 * M_PI * a * a * a); /* the flow's rotation is (1/2) e_x */
  return SUSP_OK;
}

int susp_wall_fcm_create(susp_ctx *ctx, fcm_channel *ch, double a, double delta_c, int nodes,
                         const double xz[2], int stresslets, susp_wall_fcm **out) {
  SUSP_CHECK(ctx, ch && xz && out, SUSP_ERR_INTERNAL, "NULL argument");
  SUSP_CHECK(ctx, nodes >= 4 && nodes <= 10000, SUSP_ERR_INPUT, "sphere-wall FCM table nodes %d",
             nodes);
  int n[3];
  double h[3];
  fcm_channel_sizes(ch, n, h);
  const double H = fcm_channel_nodes(ch)[n[1] - 1];
  SUSP_CHECK(ctx, a > 0.0 && delta_c > 0.0 && 2.0 * a * (1.0 + delta_c) < H, SUSP_ERR_INPUT,
             "sphere-wall table: radius %g, cut-off %g do not fit the channel height %g", a,
             delta_c, H);
  susp_wall_fcm *t = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *t, &t));
  *out = t;
  t->a = a;
  t->delta_c = delta_c;
  t->H = H;
  t->n = nodes;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nodes * 36, sizeof(double), &t->r));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nodes * 2, sizeof(double), &t->phi));
  for (int j = 0; j < nodes; j++) {
    const double pos[3] = {xz[0], a * (1.0 + delta_c * j / (nodes - 1)), xz[1]};
    double *rj = t->r + (size_t)36 * j;
    SUSP_CALL(ctx, susp_wall_fcm_measure(ctx, ch, a, pos, stresslets, rj));
    SUSP_CALL(ctx,
              susp_wall_fcm_measure_shear(ctx, ch, a, pos, stresslets, rj, NULL, t->phi + 2 * j));
  }
  return SUSP_OK;
}

void susp_wall_fcm_destroy(susp_wall_fcm **t) {
  if (!t || !*t) return;
  susp_free(&(*t)->r);
  susp_free(&(*t)->phi);
  susp_free(t);
  *t = NULL;
}

/* 4-point Lagrange interpolation in delta of the per-node arrays v [n][stride] into out. */
static int wall_fcm_interp(susp_ctx *ctx, const susp_wall_fcm *t, double delta, const double *v,
                           int stride, double *out) {
  SUSP_CHECK(ctx, t && out, SUSP_ERR_INTERNAL, "NULL argument");
  SUSP_CHECK(ctx, delta >= 0.0 && delta <= t->delta_c * (1.0 + 1e-12), SUSP_ERR_INPUT,
             "sphere-wall FCM table: gap %g outside [0, %g]", delta, t->delta_c);
  const double x = delta / t->delta_c * (t->n - 1);
  int i0 = (int)floor(x) - 1;
  if (i0 < 0) i0 = 0;
  if (i0 > t->n - 4) i0 = t->n - 4;
  double w[4];
  for (int j = 0; j < 4; j++) {
    w[j] = 1.0;
    for (int m = 0; m < 4; m++)
      if (m != j) w[j] *= (x - (i0 + m)) / (double)(j - m);
  }
  for (int q = 0; q < stride; q++) {
    double s = 0.0;
    for (int j = 0; j < 4; j++)
      s += w[j] * v[(size_t)stride * (i0 + j) + q];
    out[q] = s;
  }
  return SUSP_OK;
}

int susp_wall_fcm_lookup(susp_ctx *ctx, const susp_wall_fcm *t, double delta, double *r) {
  SUSP_CHECK(ctx, t && r, SUSP_ERR_INTERNAL, "NULL argument");
  return wall_fcm_interp(ctx, t, delta, t->r, 36, r);
}

int susp_wall_fcm_lookup_shear(susp_ctx *ctx, const susp_wall_fcm *t, double delta, double phi[2]) {
  SUSP_CHECK(ctx, t && phi, SUSP_ERR_INTERNAL, "NULL argument");
  return wall_fcm_interp(ctx, t, delta, t->phi, 2, phi);
}

int susp_wall_shear_correction_side(susp_ctx *ctx, const susp_wall_fcm *fcm, double y, int top,
                                    const double g[3], double *load) {
  SUSP_CHECK(ctx, fcm && g && load, SUSP_ERR_INTERNAL, "NULL argument");
  const double a = fcm->a, d = top ? (fcm->H - y - a) / a : (y - a) / a;
  SUSP_CHECK(ctx, d > 0.0, SUSP_ERR_OVERLAP,
             "sphere of radius %g at height %g touches or crosses the %s wall of the channel "
             "[0, %g]",
             a, y, top ? "top" : "bottom", fcm->H);
  for (int k = 0; k < 6; k++)
    load[k] = 0.0;
  const double w = susp_res_taper(d, fcm->delta_c);
  if (w <= 0.0) return SUSP_OK;
  double fs, ts, phi[2];
  SUSP_CALL(ctx, susp_wall_shear_exact(ctx, d, -1, &fs, &ts));
  SUSP_CALL(ctx, susp_wall_fcm_lookup_shear(ctx, fcm, d, phi));
  /* n = -+e_y; tangential shear g_t = (g_x, 0, g_z); rotation (1/2) n x g_t */
  const double ny = top ? -1.0 : 1.0, h = a * (1.0 + d);
  const double cf = w * (fs - phi[0]) * 6.0 * M_PI * a * h;
  const double ct = w * (ts - phi[1]) * 8.0 * M_PI * a * a * a * 0.5;
  load[0] = cf * g[0];
  load[2] = cf * g[2];
  load[3] = ct * ny * g[2];  /* (n x g)_x = n_y g_z */
  load[5] = -ct * ny * g[0]; /* (n x g)_z = -n_y g_x */
  return SUSP_OK;
}

/* Add taper (R_exact - R_FCM) of one wall (top: reflected) to r. */
static int wall_add(susp_ctx *ctx, const susp_wall_table *ex, const susp_wall_fcm *t, double delta,
                    int top, double *r) {
  const double w = susp_res_taper(delta, t->delta_c);
  if (w <= 0.0) return SUSP_OK;
  susp_wall_values v;
  SUSP_CALL(ctx, susp_wall_table_lookup(ctx, ex, delta, &v));
  const double nrm[3] = {0.0, top ? -1.0 : 1.0, 0.0};
  double re[36], rf[36];
  susp_wall_matrix(&v, t->a, nrm, re);
  SUSP_CALL(ctx, susp_wall_fcm_lookup(ctx, t, delta, rf));
  static const double q[6] = {1, -1, 1, -1, 1, -1};
  for (int i = 0; i < 6; i++)
    for (int k = 0; k < 6; k++) {
      const double f = top ? q[i] * q[k] * rf[6 * i + k] : rf[6 * i + k];
      r[6 * i + k] += w * (re[6 * i + k] - f);
    }
  return SUSP_OK;
}

int susp_wall_correction_side(susp_ctx *ctx, const susp_wall_table *ex, const susp_wall_fcm *fcm,
                              double y, int top, double *r) {
  SUSP_CHECK(ctx, ex && fcm && r, SUSP_ERR_INTERNAL, "NULL argument");
  const double d = top ? (fcm->H - y - fcm->a) / fcm->a : (y - fcm->a) / fcm->a;
  SUSP_CHECK(ctx, d > 0.0, SUSP_ERR_OVERLAP,
             "sphere of radius %g at height %g touches or crosses the %s wall of the channel "
             "[0, %g]",
             fcm->a, y, top ? "top" : "bottom", fcm->H);
  memset(r, 0, 36 * sizeof *r);
  return wall_add(ctx, ex, fcm, d, top, r);
}

double susp_wall_fcm_radius(const susp_wall_fcm *t) {
  return t->a;
}
double susp_wall_fcm_cutoff(const susp_wall_fcm *t) {
  return t->delta_c;
}

int susp_wall_correction(susp_ctx *ctx, const susp_wall_table *ex, const susp_wall_fcm *fcm,
                         double y, double *r) {
  SUSP_CHECK(ctx, ex && fcm && r, SUSP_ERR_INTERNAL, "NULL argument");
  const double db = (y - fcm->a) / fcm->a, dt = (fcm->H - y - fcm->a) / fcm->a;
  SUSP_CHECK(ctx, db > 0.0 && dt > 0.0, SUSP_ERR_OVERLAP,
             "sphere of radius %g at height %g touches or crosses a wall of the channel [0, %g]",
             fcm->a, y, fcm->H);
  memset(r, 0, 36 * sizeof *r);
  SUSP_CALL(ctx, wall_add(ctx, ex, fcm, db, 0, r));
  SUSP_CALL(ctx, wall_add(ctx, ex, fcm, dt, 1, r));
  return SUSP_OK;
}
