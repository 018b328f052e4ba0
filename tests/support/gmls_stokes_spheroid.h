/* A prolate spheroid in the GMLS Stokes solver (docs/gmls_stokes_validation.md, "Spheroid"):
 * semi-axes (b, b, a), a = r b along the body z axis, turned about +x so that its axis is
 * p = (0, cos phi, sin phi) (phi the angle from +y in the y-z plane), centred in the walled box
 * [-L/2, L/2]^3.
 * Exact references (unbounded fluid, mu = 1):
 *  - translation (Oberbeck 1876; Happel & Brenner 1965 §4.30; Chwang & Wu 1975 eqs. for the
 *    prolate spheroid; Kim & Karrila 1991 Table 3.4): with e = sqrt(1 - b^2/a^2),
 *    Le = ln((1 + e)/(1 - e)), F = -6 pi mu a U X  with
 *      along the axis   X_A = (8/3) e^3 / (-2 e + (1 + e^2) Le),
 *      across the axis  Y_A = (16/3) e^3 / (2 e + (3 e^2 - 1) Le);
 *    both -> 1 as e -> 0 (the sphere of radius a);
 *  - free spheroid in u = (0, 0, gamma y) (vorticity +x): Jeffery 1922,
 *      dphi/dt = Omega_x = gamma (r^2 cos^2 phi + sin^2 phi) / (r^2 + 1). */
#ifndef SUSP_GMLS_STOKES_SPHEROID_H
#define SUSP_GMLS_STOKES_SPHEROID_H

#include "gmls_stokes_bodies.h"
#include "susp_test.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static inline double tss_xa(double r) {
  const double e = sqrt(1.0 - 1.0 / (r * r)), Le = log((1.0 + e) / (1.0 - e));
  return (8.0 / 3.0) * e * e * e / (-2.0 * e + (1.0 + e * e) * Le);
}

static inline double tss_ya(double r) {
  const double e = sqrt(1.0 - 1.0 / (r * r)), Le = log((1.0 + e) / (1.0 - e));
  return (16.0 / 3.0) * e * e * e / (2.0 * e + (3.0 * e * e - 1.0) * Le);
}

static inline double tss_jeffery(double r, double phi) {
  const double c = cos(phi), s = sin(phi);
  return (r * r * c * c + s * s) / (r * r + 1.0);
}

typedef struct tss_out {
  double K;     /* translation: -F . e_U / (6 pi mu a U) */
  double omega; /* shear: Omega_x / gamma */
  tsb_result r;
} tss_out;

/* kind 0: held, translating with U = 1 along the axis; 1: across it (along x, perpendicular to
 * the axis for every phi); 2: free in u = (0, 0, y). a: semi-major axis. */
static inline void tss_run(susp_ctx *ctx, int kind, double ratio, double a, double phi, double L,
                           double h, int m, void *env, tss_out *o) {
  susp_shape sh;
  const double b = a / ratio;
  assert_int_equal(susp_shape_ellipsoid(ctx, b, b, a, &sh), 0);
  tsb_case c;
  tsb_case_init(&c, L, h, m);
  c.iterative = env != NULL;
  tsb_add(&c, &sh, 0.0, 0.0, 0.0, kind < 2);
  tsb_rot_x(phi - 0.5 * M_PI, c.body[0].rot); /* body z -> (0, cos phi, sin phi) */
  const double p[3] = {0.0, cos(phi), sin(phi)};
  double e[3] = {1.0, 0.0, 0.0};
  if (kind == 0) memcpy(e, p, sizeof(e));
  if (kind < 2) {
    memcpy(c.in[0].v, e, sizeof(e));
  } else {
    c.grad_u[7] = 1.0; /* du_z/dy = gamma = 1 */
  }
  assert_int_equal(tsb_run(ctx, &c, env, &o->r), 0);
  assert_true(o->r.nonfinite == 0);
  if (env) assert_int_equal(o->r.info.stats.reason, SUSP_SOLVER_CONVERGED);
  const double *f = o->r.res[0].f;
  o->K = -(f[0] * e[0] + f[1] * e[1] + f[2] * e[2]) / (6.0 * M_PI * a);
  o->omega = o->r.res[0].w[0];
}

#endif
