/* Small helpers shared by the FCM tests: a solver on a periodic box set up directly (no scene
 * file), and vector norms. Include after susp_test.h. */
#ifndef SUSP_FCM_TESTING_H
#define SUSP_FCM_TESTING_H

#include <math.h>

#include "fcm_periodic.h"

/* Solver on a periodic box of sides L[3] with a/h = ppr for radius a_min, envelope tolerance
 * tol, FFTW_ESTIMATE planning (fast set-up for tests). */
static inline fcm_solver *fcm_test_solver(susp_ctx *ctx, const double L[3], double a_min,
                                          double ppr, double tol) {
  fcm_params p;
  fcm_params_default(&p);
  p.points_per_radius = ppr;
  p.envelope_tol = tol;
  p.fft_measure = 0;
  susp_domain dom;
  if (susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &dom)) fail_msg("domain");
  fcm_solver *s = NULL;
  if (fcm_solver_create(ctx, &s)) fail_msg("create");
  if (fcm_solver_setup(s, &p, &dom, 1.0, a_min)) {
    susp_error_print(ctx);
    fail_msg("setup");
  }
  return s;
}

static inline double fcm_test_norm(const double *v, int m) {
  double s = 0.0;
  for (int k = 0; k < m; k++)
    s += v[k] * v[k];
  return sqrt(s);
}

/* |a - b| / |b| over m entries. */
static inline double fcm_test_rel_diff(const double *a, const double *b, int m) {
  double d = 0.0, n = 0.0;
  for (int k = 0; k < m; k++) {
    d += (a[k] - b[k]) * (a[k] - b[k]);
    n += b[k] * b[k];
  }
  return sqrt(d / n);
}

#endif
