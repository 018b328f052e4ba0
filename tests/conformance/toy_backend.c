/* The toy backend: compiled only into the test build (susp_registry_test, CMake option
 * SUSP_TEST_TOY_BACKEND), to show that a row in the registry list is all a backend needs to be
 * run by the conformance suite.
 *
 * Free-space Rotne-Prager-Yamakawa mobility (Rotne & Prager 1969; unequal radii: Zuk, Wajnryb,
 * Mizerski & Szymczak 2014, eq. 13) for non-overlapping spheres, r = |Y_i - Y_j| >= a_i + a_j:
 *   M_ii = I / (6 pi mu a_i),
 *   M_ij = [(1 + (a_i^2 + a_j^2) / (3 r^2)) I + (1 - (a_i^2 + a_j^2) / r^2) r r / r^2] / (8 pi mu
 * r), positive definite for any such configuration; rotation Omega_i = T_i / (8 pi mu a_i^3) with
 * no translation-rotation coupling. The periodic images are ignored (a toy, not a model of a box).
 * Its warm-start state is the last velocities, so that the checkpoint round trip has data. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "backend.h"

typedef struct toy_data {
  susp_ctx *ctx;
  double mu;
  int rotation;
  int nlast;
  double *last; /* [nlast] velocities of the last solve ([n][3]), owned */
} toy_data;

static int toy_setup(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                     void **data) {
  (void)opts;
  toy_data *d = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *d, &d));
  d->ctx = ctx;
  d->mu = scene->viscosity;
  d->rotation = (scene->effects & SUSP_EFFECT_ROTATION) != 0;
  *data = d;
  return SUSP_OK;
}

static int toy_keep(toy_data *d, int n, const double *v) {
  if (d->nlast != n) {
    susp_free(&d->last);
    d->nlast = 0;
    SUSP_CALL(d->ctx, susp_calloc(d->ctx, (size_t)n, sizeof(double), &d->last));
    d->nlast = n;
  }
  if (n) memcpy(d->last, v, (size_t)n * sizeof(double));
  return SUSP_OK;
}

static int toy_mobility(void *data, const susp_state *st, const susp_loads *loads,
                        susp_motion *out) {
  toy_data *d = data;
  const double mu = d->mu;
  for (int i = 0; i < st->n; i++) {
    const double ai = st->radius[i];
    double v[3];
    for (int k = 0; k < 3; k++)
      v[k] = loads->force[3 * i + k] / (6.0 * M_PI * mu * ai);
    for (int j = 0; j < st->n; j++) {
      if (j == i) continue;
      const double aj = st->radius[j];
      double r[3], r2 = 0.0;
      for (int k = 0; k < 3; k++) {
        r[k] = st->pos[3 * i + k] - st->pos[3 * j + k];
        r2 += r[k] * r[k];
      }
      const double rr = sqrt(r2);
      SUSP_CHECK(d->ctx, rr >= ai + aj, SUSP_ERR_OVERLAP, "toy: spheres %d and %d overlap", i, j);
      const double s2 = ai * ai + aj * aj, c = 1.0 / (8.0 * M_PI * mu * rr);
      const double A = c * (1.0 + s2 / (3.0 * r2)), B = c * (1.0 - s2 / r2) / r2;
      const double *F = &loads->force[3 * j];
      const double rF = r[0] * F[0] + r[1] * F[1] + r[2] * F[2];
      for (int k = 0; k < 3; k++)
        v[k] += A * F[k] + B * r[k] * rF;
    }
    for (int k = 0; k < 3; k++) {
      out->vel[3 * i + k] = v[k];
      const double T = d->rotation && loads->torque ? loads->torque[3 * i + k] : 0.0;
      out->omega[3 * i + k] = T / (8.0 * M_PI * mu * ai * ai * ai);
    }
  }
  out->stats.reason = SUSP_SOLVER_NOT_RUN;
  out->stats.solves++;
  return toy_keep(d, 3 * st->n, out->vel);
}

static int toy_warm_get(void *data, int *n, const double **values) {
  toy_data *d = data;
  *n = d->nlast;
  *values = d->last;
  return SUSP_OK;
}

static int toy_warm_set(void *data, int n, const double *values) {
  return toy_keep(data, n, values);
}

static void toy_destroy(void **data) {
  if (!data || !*data) return;
  toy_data *d = *data;
  susp_free(&d->last);
  susp_free(data);
}

static const susp_backend_ops toy_ops = {
    .name = "toy",
    .description = "test-only free-space Rotne-Prager-Yamakawa mobility",
    .supported_effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_EXTERNAL_FORCE,
    .check = NULL,
    .setup = toy_setup,
    .mobility = toy_mobility,
    .write_fields = NULL,
    .warm_start_get = toy_warm_get,
    .warm_start_set = toy_warm_set,
    .destroy = toy_destroy,
};

/* The getter named by the toy's row of the registry list (common/backend_registry.c). */
const susp_backend_ops *susp_test_toy_backend(void);
const susp_backend_ops *susp_test_toy_backend(void) {
  return &toy_ops;
}
