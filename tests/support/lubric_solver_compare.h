/* One lubricated mobility solve of a small test scene through its FCM backend (periodic or
 * channel, from sc->domain), for the tests that compare lubrication solvers and routes against
 * the dense reference (test_lubric_dense.c, test_lubric_saddle.c): every solve to 1e-10
 * (fcm.stresslet_tol, fcm.lubrication_tol), 60 twin-multipole terms (a solver test, not an
 * accuracy one: set-up 1/100 of the default's), then the caller's settings (NULL-terminated
 * key, value pairs). Records the motion, the GMRES iterations and the Stokes solves of the call
 * (the solver's timer count: fcm.solve or fcm.channel.solve). */
#ifndef SUSP_TEST_LUBRIC_SOLVER_COMPARE_H
#define SUSP_TEST_LUBRIC_SOLVER_COMPARE_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fcm.h"
#include "flow.h"
#include "susp_test.h"

enum { LUBRIC_NMAX = 20 };

typedef struct lubric_result {
  double vel[3 * LUBRIC_NMAX], om[3 * LUBRIC_NMAX], S[5 * LUBRIC_NMAX];
  int iterations;
  long stokes; /* Stokes solves of the mobility call */
} lubric_result;

static inline long lubric_timer_count(const susp_ctx *ctx, const char *name) {
  for (int i = 0; i < susp_timer_count(ctx); i++) {
    const susp_timer_entry e = susp_timer_get(ctx, i);
    if (strcmp(e.phase, name) == 0) return e.count;
  }
  return 0;
}

static inline void lubric_solve(susp_ctx *ctx, susp_scene *sc, const char *const *settings, int n,
                                const double *pos, const double *rad, const double *F,
                                const double *T, lubric_result *r) {
  assert_true(n <= LUBRIC_NMAX);
  const susp_opt_table *tables[1] = {fcm_option_table()};
  susp_options *opts = NULL;
  assert_int_equal(susp_options_create(ctx, tables, 1, &opts), 0);
  assert_int_equal(susp_options_set(opts, "fcm.stresslet_tol", "1e-10", NULL, 0), 0);
  assert_int_equal(susp_options_set(opts, "fcm.lubrication_tol", "1e-10", NULL, 0), 0);
  assert_int_equal(susp_options_set(opts, "fcm.lubrication_series_terms", "60", NULL, 0), 0);
  for (int k = 0; settings && settings[k]; k += 2)
    assert_int_equal(susp_options_set(opts, settings[k], settings[k + 1], NULL, 0), 0);
  const int channel = sc->domain.kind == SUSP_DOMAIN_CHANNEL;
  const susp_backend_ops *ops = channel ? fcm_backend_channel() : fcm_backend_periodic();
  void *data = NULL;
  assert_int_equal(ops->setup(ctx, sc, opts, &data), 0);
  const susp_state st = {n, 0.0, pos, NULL, rad};
  const susp_loads ld = {F, T};
  susp_motion out = {r->vel, r->om, r->S, {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
  const char *timer = channel ? "fcm.channel.solve" : "fcm.solve";
  const long before = lubric_timer_count(ctx, timer);
  assert_int_equal(ops->mobility(data, &st, &ld, &out), 0);
  r->stokes = lubric_timer_count(ctx, timer) - before;
  assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
  r->iterations = out.stats.iterations;
  ops->destroy(&data);
  susp_options_destroy(&opts);
}

/* max_k |a_k - b_k| / max_k |b_k| */
/* The sheared periodic box of the solver-comparison tests: side L [3], mu = 1, simple shear
 * u_z = 0.7 y, rotation + stresslet + lubrication, n spheres of radii rad [n] (positions left
 * to the caller). */
static inline void lubric_sheared_box(susp_ctx *ctx, const double L[3], int n, const double *rad,
                                      susp_scene *sc) {
  memset(sc, 0, sizeof *sc);
  snprintf(sc->backend, sizeof sc->backend, "fcm");
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &sc->domain), 0);
  sc->viscosity = 1.0;
  sc->flow.kind = SUSP_FLOW_LINEAR;
  sc->flow.schedule = SUSP_SCHEDULE_STEADY;
  sc->flow.gradient[7] = 0.7;
  sc->effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION;
  assert_int_equal(susp_particles_create(ctx, n, &sc->particles), 0);
  memcpy(sc->particles->radius, rad, sizeof(double) * (size_t)n);
}

static inline double lubric_max_rel(const double *a, const double *b, int m) {
  double d = 0.0, s = 0.0;
  for (int k = 0; k < m; k++) {
    d = fmax(d, fabs(a[k] - b[k]));
    s = fmax(s, fabs(b[k]));
  }
  return d / s;
}

#endif
