/* The scene of the lubrication MPI tests (tests/mpi/test_lubric_mpi.c, test_lubric_step_mpi.c,
 * test_lubric_precond_cutoff_mpi.c):
 * n <= LUBRIC_MPI_NP unit spheres with rotation + stresslet + lubrication, either in a periodic
 * box 6 x 6 x 14 without flow or in a channel 6 x 4 x 7 in Couette flow (shear rate 0.5), mu = 1,
 * fixed forces and torques, 60 twin-multipole terms (a solver test, not an accuracy one: set-up
 * 1/100 of the default's), and the FCM backend set up on it. Positions are the caller's; the
 * tests share the two sets below.
 * Also the comparison measure of both tests, max |a - b| / max |b|. */
#ifndef SUSP_TEST_LUBRIC_MPI_SCENE_H
#define SUSP_TEST_LUBRIC_MPI_SCENE_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fcm.h"
#include "flow.h"
#include "susp_test.h"

enum { LUBRIC_MPI_NP = 5 };

/* The periodic set: a chain of five spheres along z with gaps 1e-4, 0.022, 0.28, 0.17 (the
 * mean-radius measure), so that pairs fall below and above the precond cut-off. */
static const double LUBRIC_MPI_PERIODIC_POS[3 * LUBRIC_MPI_NP] = {
    3.0, 3.0, 1.0, 3.0, 3.0, 3.0001, 3.3, 3.2, 4.99, 3.4, 3.5, 7.25, 3.0, 2.9, 9.3};
/* The channel set: three spheres, the first 0.01 from the wall y = 0, the other two at gap 0.0041.
 */
static const double LUBRIC_MPI_CHANNEL_POS[3 * 3] = {2.0, 1.01, 2.0,  3.0,  2.4,
                                                     4.0, 3.1,  2.45, 6.001};

typedef struct lubric_mpi_scene {
  susp_options *opts;
  susp_scene sc;
  double rad[LUBRIC_MPI_NP], F[3 * LUBRIC_MPI_NP], T[3 * LUBRIC_MPI_NP];
  const susp_backend_ops *ops;
  void *data;
} lubric_mpi_scene;

/* Set up the scene; route (NULL: the default) is fcm.lubrication_route; keys (NULL: none) a
 * NULL-terminated list of further key, value pairs. */
static inline void lubric_mpi_scene_setup_keys(susp_ctx *ctx, int channel, const char *route,
                                               const char *const *keys, int n,
                                               lubric_mpi_scene *s) {
  assert_true(n <= LUBRIC_MPI_NP);
  const susp_opt_table *tables[1] = {fcm_option_table()};
  s->opts = NULL;
  assert_int_equal(susp_options_create(ctx, tables, 1, &s->opts), 0);
  assert_int_equal(susp_options_set(s->opts, "fcm.lubrication_series_terms", "60", NULL, 0), 0);
  if (route)
    assert_int_equal(susp_options_set(s->opts, "fcm.lubrication_route", route, NULL, 0), 0);
  for (int k = 0; keys && keys[k]; k += 2)
    assert_int_equal(susp_options_set(s->opts, keys[k], keys[k + 1], NULL, 0), 0);
  memset(&s->sc, 0, sizeof s->sc);
  snprintf(s->sc.backend, sizeof s->sc.backend, "fcm");
  const double Lp[3] = {6.0, 6.0, 14.0}, Lc[3] = {6.0, 4.0, 7.0};
  assert_int_equal(susp_domain_init(ctx, channel ? SUSP_DOMAIN_CHANNEL : SUSP_DOMAIN_PERIODIC,
                                    channel ? Lc : Lp, &s->sc.domain),
                   0);
  s->sc.viscosity = 1.0;
  s->sc.flow.kind = channel ? SUSP_FLOW_COUETTE : SUSP_FLOW_NONE;
  s->sc.flow.viscosity = 1.0;
  s->sc.flow.shear_rate = 0.5;
  s->sc.effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION;
  assert_int_equal(susp_particles_create(ctx, n, &s->sc.particles), 0);
  for (int i = 0; i < n; i++) {
    s->rad[i] = 1.0;
    s->sc.particles->radius[i] = 1.0;
    for (int k = 0; k < 3; k++) {
      s->F[3 * i + k] = sin(1.3 * i + 0.7 * k + 0.1);
      s->T[3 * i + k] = cos(0.9 * i - 0.4 * k);
    }
  }
  s->ops = channel ? fcm_backend_channel() : fcm_backend_periodic();
  s->data = NULL;
  assert_int_equal(s->ops->setup(ctx, &s->sc, s->opts, &s->data), 0);
}

/* Set up the scene; route (NULL: the default) is fcm.lubrication_route. */
static inline void lubric_mpi_scene_setup(susp_ctx *ctx, int channel, const char *route, int n,
                                          lubric_mpi_scene *s) {
  lubric_mpi_scene_setup_keys(ctx, channel, route, NULL, n, s);
}

static inline void lubric_mpi_scene_free(lubric_mpi_scene *s) {
  s->ops->destroy(&s->data);
  susp_particles_destroy(&s->sc.particles);
  susp_options_destroy(&s->opts);
}

static inline double lubric_mpi_max_rel(const double *a, const double *b, int m) {
  double d = 0.0, r = 0.0;
  for (int k = 0; k < m; k++) {
    d = fmax(d, fabs(a[k] - b[k]));
    r = fmax(r, fabs(b[k]));
  }
  return d / r;
}

#endif
