/* A prolate spheroid at the centre of the triply periodic unit box (the Hasimoto frame of
 * tests/validation/test_gmls_stokes_periodic.c), for the tests/validation/test_gmls_geom_spheroid_*
 * tests: semi-axes a along the body z axis and b across, turned so that its axis is p (the
 * body-to-world rotation taking e_z to p), free under the given loads, with an optional
 * background linear flow u = G (x - box centre). One solve; the body's result and the run's
 * information are returned.
 *
 * Exact unbounded values, e = sqrt(1 - b^2 / a^2), L = ln((1 + e) / (1 - e)) (Chwang & Wu,
 * J. Fluid Mech. 67 (1975) 787, the closed forms of the drag of their secs. 3 (translation,
 * Oberbeck's 1876 result) and the torque of sec. 4 (rotation); checked here by their sphere
 * limits e -> 0, 6 pi mu a and 8 pi mu a^3, and by the tabulated r = 2 factors F / (6 pi mu b U) =
 * 1.204 along and 1.379 across the axis):
 *   along the axis    F = 16 pi mu a e^3 U / (-2e + (1 + e^2) L),
 *   across the axis   F = 32 pi mu a e^3 U / (2e + (3e^2 - 1) L),
 *   turning across    T = 32 pi mu a^3 e^3 (2 - e^2) Omega / (3 (-2e + (1 + e^2) L)).
 * The periodic box: the leading correction of a free body's velocity is the Stokeslet lattice's,
 * V (1 - phi) = F / R_inf - 2.8373 F / (6 pi mu L) + O(L^-3) for any shape (Hasimoto, J. Fluid
 * Mech. 5 (1959) 317: the constant 1.7601 (4 pi / 3)^(1/3) of the sphere's series); the O(L^-3)
 * rest depends on the shape (for a sphere it is phi, the volume fraction, Sangani & Acrivos
 * 1982) and is not removed: it is the floor of these comparisons, about phi = 4/3 pi a b^2. The
 * rotation has no O(1/L) correction (a rotlet lattice decays as 1/L^3, again about phi). */
#ifndef SUSP_TEST_GMLS_SPHEROID_H
#define SUSP_TEST_GMLS_SPHEROID_H

#include "gmls_stokes_testing.h"

#include <stdlib.h>

typedef struct spheroid_run {
  gmls_body_result res;
  gmls_stokes_info info;
} spheroid_run;

static inline double spheroid_L(double a, double b, double *e) {
  *e = sqrt(1.0 - b * b / (a * a));
  return log((1.0 + *e) / (1.0 - *e));
}
/* Exact resistances (mu = 1): along, across, and the torque for rotation across the axis. */
static inline double spheroid_r_axial(double a, double b) {
  double e;
  const double L = spheroid_L(a, b, &e);
  return 16.0 * M_PI * a * e * e * e / (-2.0 * e + (1.0 + e * e) * L);
}
static inline double spheroid_r_trans(double a, double b) {
  double e;
  const double L = spheroid_L(a, b, &e);
  return 32.0 * M_PI * a * e * e * e / (2.0 * e + (3.0 * e * e - 1.0) * L);
}
static inline double spheroid_r_rot(double a, double b) {
  double e;
  const double L = spheroid_L(a, b, &e);
  return 32.0 * M_PI * a * a * a * e * e * e * (2.0 - e * e) /
         (3.0 * (-2.0 * e + (1.0 + e * e) * L));
}

/* N, or SUSP_SPHEROID_N from the environment where set (studies). */
static inline int spheroid_n(int N) {
  const char *env = getenv("SUSP_SPHEROID_N");
  return env && atoi(env) > 0 ? atoi(env) : N;
}

/* N: h = 1/N; m: the degree; enrich: the mode; p: the unit axis; G: the background gradient
 * [3][3] (NULL: none). N can be overridden by the environment (SUSP_SPHEROID_N) for studies. */
static inline void spheroid_solve(int N, int m, gmls_enrich_mode enrich, double a, double b,
                                  const double p[3], const double *G, const gmls_body_input *in,
                                  spheroid_run *out) {
  N = spheroid_n(N);
  susp_ctx *ctx = susp_test_ctx();
  gmls_box box;
  tst_box(&box, 0.0, 1.0, 0);
  susp_shape sh;
  assert_int_equal(susp_shape_ellipsoid(ctx, b, b, a, &sh), 0);
  gmls_body body;
  memset(&body, 0, sizeof(body));
  body.shape = &sh;
  for (int k = 0; k < 3; k++)
    body.centre[k] = 0.5;
  /* the rotation taking e_z to p: about the axis e_z x p by the angle between them
   * (Rodrigues); p = -e_z is not needed here */
  const double c = p[2], v[3] = {-p[1], p[0], 0.0};
  const double k = 1.0 / (1.0 + c), V[9] = {0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double vv = 0.0;
      for (int q = 0; q < 3; q++)
        vv += V[3 * i + q] * V[3 * q + j];
      body.rot[3 * i + j] = (i == j) + V[3 * i + j] + k * vv;
    }
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / N;
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &body, 1, &co, &cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = m;
  o.enrich = enrich;
  if (G) tst_unit_box_background(&o, G);
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, &body, 1, &o), 0);
  assert_int_equal(gmls_stokes_solve(st, in), 0);
  assert_int_equal(gmls_stokes_body(st, 0, &out->res), 0);
  gmls_stokes_get_info(st, &out->info);
  for (int q = 0; q < 3; q++) { /* the free-body rows */
    assert_true(fabs(out->res.f[q] + in->f[q]) < 1e-9 * (1.0 + fabs(in->f[0]) + fabs(in->f[1])));
    assert_true(fabs(out->res.t[q] + in->t[q]) < 1e-9 * (1e-3 + fabs(in->t[2])));
  }
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_shape_release(&sh);
  susp_ctx_destroy(&ctx);
}

#endif
