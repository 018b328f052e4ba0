#include "backend.h"

#include <math.h>

int susp_backend_check(susp_ctx *ctx, const susp_backend_ops *ops, const susp_scene *scene,
                       const susp_options *opts) {
  const unsigned missing = scene->effects & ~ops->supported_effects;
  if (missing) {
    char asked[256], have[256];
    susp_effects_format(missing, asked, sizeof asked);
    susp_effects_format(ops->supported_effects, have, sizeof have);
    return susp_options_error(opts, "scene.effects",
                              "the %s backend does not simulate: %s (it supports: %s)", ops->name,
                              asked, have);
  }
  if (scene->fields_stride > 0 && !ops->write_fields)
    return susp_options_error(opts, "output.fields",
                              "the %s backend has no fluid velocity field to write", ops->name);
  if (ops->check) SUSP_CALL(ctx, ops->check(ctx, scene, opts));
  return SUSP_OK;
}

/* ---- the free-draining "self" backend --------------------------------------------------------
 * No hydrodynamic interactions: each sphere moves as if alone in the background flow,
 * V = F / (6 pi mu a) + u_inf(Y) and Omega = T / (8 pi mu a^3) + (1/2) curl u_inf(Y)
 * (Faxen corrections vanish for the linear and quadratic flows used here except the
 * a^2/6 lap u term of Poiseuille flow, which is included: V += (a^2 / 6) lap u_inf). */

typedef struct self_data {
  susp_ctx *ctx;
  susp_domain domain;
  susp_flow flow;
  unsigned effects;
} self_data;

static int self_setup(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                      void **data) {
  (void)opts;
  self_data *d = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *d, &d));
  d->ctx = ctx;
  d->domain = scene->domain;
  d->flow = scene->flow;
  d->effects = scene->effects;
  *data = d;
  return SUSP_OK;
}

static int self_mobility(void *data, const susp_state *st, const susp_loads *loads,
                         susp_motion *out) {
  self_data *d = data;
  const double mu = d->flow.viscosity;
  const int rotation = (d->effects & SUSP_EFFECT_ROTATION) != 0;
  for (int i = 0; i < st->n; i++) {
    const double a = st->radius[i];
    const double *x = &st->pos[3 * i];
    double u[3], g[9];
    susp_flow_velocity(&d->flow, &d->domain, st->time, x, u);
    susp_flow_gradient(&d->flow, &d->domain, st->time, x, g);
    /* Faxen: lap u_z = -G/mu s(t) for Poiseuille (the only background flow with curvature) */
    const double lap_uz = d->flow.kind == SUSP_FLOW_POISEUILLE
                              ? -susp_flow_pressure_gradient(&d->flow, st->time) / mu
                              : 0.0;
    for (int k = 0; k < 3; k++)
      out->vel[3 * i + k] = loads->force[3 * i + k] / (6.0 * M_PI * mu * a) + u[k];
    out->vel[3 * i + 2] += a * a / 6.0 * lap_uz;
    /* (1/2) curl u: omega_x = (1/2)(du_z/dy - du_y/dz), cyclic */
    const double half_curl[3] = {0.5 * (g[3 * 2 + 1] - g[3 * 1 + 2]),
                                 0.5 * (g[3 * 0 + 2] - g[3 * 2 + 0]),
                                 0.5 * (g[3 * 1 + 0] - g[3 * 0 + 1])};
    for (int k = 0; k < 3; k++) {
      const double torque = rotation && loads->torque ? loads->torque[3 * i + k] : 0.0;
      out->omega[3 * i + k] =
          rotation ? torque / (8.0 * M_PI * mu * a * a * a) + half_curl[k] : 0.0;
    }
  }
  out->stats.reason = SUSP_SOLVER_NOT_RUN;
  out->stats.solves++;
  return SUSP_OK;
}

static void self_destroy(void **data) {
  susp_free(data);
}

static const susp_backend_ops self_ops = {
    .name = "self",
    .description = "free-draining Stokes drag, no hydrodynamic interactions",
    .supported_effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_CONTACT | SUSP_EFFECT_WALL_CONTACT |
                         SUSP_EFFECT_EXTERNAL_FORCE,
    .check = NULL,
    .setup = self_setup,
    .mobility = self_mobility,
    .write_fields = NULL,
    .warm_start_get = NULL,
    .warm_start_set = NULL,
    .destroy = self_destroy,
};

const susp_backend_ops *susp_backend_self(void) {
  return &self_ops;
}
