#include "backend.h"

#include <math.h>
#include <stdlib.h>

/* ---- the front end ------------------------------------------------------------------------ */

const char *susp_solver_reason_name(susp_solver_reason r) {
  switch (r) {
#define SUSP_SOLVER_REASON_NAME_(id, value, name, meaning)                                         \
  case SUSP_SOLVER_##id:                                                                           \
    return name;
    SUSP_SOLVER_REASON_LIST(SUSP_SOLVER_REASON_NAME_)
#undef SUSP_SOLVER_REASON_NAME_
  }
  return "unknown";
}

static const char *solver_reason_meaning(susp_solver_reason r) {
  switch (r) {
#define SUSP_SOLVER_REASON_MEANING_(id, value, name, meaning)                                      \
  case SUSP_SOLVER_##id:                                                                           \
    return meaning;
    SUSP_SOLVER_REASON_LIST(SUSP_SOLVER_REASON_MEANING_)
#undef SUSP_SOLVER_REASON_MEANING_
  }
  return "unknown outcome";
}

int susp_backend_check(susp_ctx *ctx, const susp_backend_ops *ops, const susp_scene *scene,
                       const susp_options *opts) {
  SUSP_CHECK(ctx, ops && scene && opts, SUSP_ERR_INTERNAL, "susp_backend_check: NULL argument");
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

int susp_backend_setup(susp_ctx *ctx, const susp_backend_ops *ops, const susp_scene *scene,
                       const susp_options *opts, susp_backend **out) {
  SUSP_CHECK(ctx, out && ops && ops->setup && ops->mobility && ops->destroy, SUSP_ERR_INTERNAL,
             "susp_backend_setup: a backend needs setup, mobility and destroy");
  *out = NULL;
  SUSP_CALL(ctx, susp_backend_check(ctx, ops, scene, opts));
  susp_backend *b = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *b, &b));
  b->ctx = ctx;
  b->name = ops->name;
  b->ops = ops;
  susp_timer_start(ctx, "backend.setup");
  const int rc = ops->setup(ctx, scene, opts, &b->data);
  susp_timer_stop(ctx, "backend.setup");
  if (rc) {
    susp_backend_destroy(&b);
    return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, "backend setup");
  }
  *out = b;
  return SUSP_OK;
}

int susp_backend_mobility(susp_backend *b, const susp_state *state, const susp_loads *loads,
                          susp_motion *out) {
  SUSP_CHECK(b ? b->ctx : NULL, b && state && loads && out, SUSP_ERR_INTERNAL,
             "susp_backend_mobility: NULL argument");
  susp_ctx *ctx = b->ctx;
  SUSP_CHECK(ctx, state->n >= 0 && (state->n == 0 || (state->pos && state->radius)),
             SUSP_ERR_INTERNAL, "susp_backend_mobility: state without positions or radii");
  SUSP_CHECK(ctx, state->n == 0 || (loads->force && out->vel && out->omega), SUSP_ERR_INTERNAL,
             "susp_backend_mobility: no force or velocity arrays");
  susp_timer_start(ctx, "backend.mobility");
  const int rc = b->ops->mobility(b->data, state, loads, out);
  susp_timer_stop(ctx, "backend.mobility");
  if (rc) return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, "backend mobility");
  const susp_solver_reason r = out->stats.reason;
  if (r != SUSP_SOLVER_CONVERGED && r != SUSP_SOLVER_NOT_RUN) {
    const int code = susp_error_raise(
        ctx, SUSP_ERR_NOT_CONVERGED, __FILE__, __LINE__, __func__,
        "the %s solver did not converge at t = %.6g (%s after %d iterations, residual %.3g)",
        b->name, state->time, solver_reason_meaning(r), out->stats.iterations, out->stats.residual);
    susp_error_hint(ctx, "raise the backend's iteration limit or tolerance, or reduce time.dt");
    return code;
  }
  return SUSP_OK;
}

int susp_backend_write_fields(susp_backend *b, susp_output *out, long long step, double time,
                              int stride) {
  SUSP_CHECK(b ? b->ctx : NULL, b && out && stride > 0, SUSP_ERR_INTERNAL,
             "susp_backend_write_fields: bad argument");
  SUSP_CHECK(b->ctx, b->ops->write_fields, SUSP_ERR_INTERNAL,
             "the %s backend writes no fields (the check should have refused output.fields)",
             b->name);
  susp_timer_start(b->ctx, "backend.write_fields");
  const int rc = b->ops->write_fields(b->data, out, step, time, stride);
  susp_timer_stop(b->ctx, "backend.write_fields");
  if (rc) return susp_error_trace(b->ctx, rc, __FILE__, __LINE__, __func__, "backend fields");
  return SUSP_OK;
}

int susp_backend_warm_start_get(susp_backend *b, int *n, const double **values) {
  SUSP_CHECK(b ? b->ctx : NULL, b && n && values, SUSP_ERR_INTERNAL,
             "susp_backend_warm_start_get: NULL argument");
  *n = 0;
  *values = NULL;
  if (!b->ops->warm_start_get) return SUSP_OK;
  susp_timer_start(b->ctx, "backend.warm_start");
  const int rc = b->ops->warm_start_get(b->data, n, values);
  susp_timer_stop(b->ctx, "backend.warm_start");
  if (rc) return susp_error_trace(b->ctx, rc, __FILE__, __LINE__, __func__, "warm start get");
  SUSP_CHECK(b->ctx, *n >= 0 && (*n == 0 || *values), SUSP_ERR_INTERNAL,
             "the %s backend returned %d warm-start values", b->name, *n);
  return SUSP_OK;
}

int susp_backend_warm_start_set(susp_backend *b, int n, const double *values) {
  SUSP_CHECK(b ? b->ctx : NULL, b && n >= 0 && (n == 0 || values), SUSP_ERR_INTERNAL,
             "susp_backend_warm_start_set: bad argument");
  if (!b->ops->warm_start_set) { /* e.g. a checkpoint of another backend: start cold */
    if (n > 0)
      susp_log_info(b->ctx, "the %s backend keeps no warm start: %d saved values not used", b->name,
                    n);
    return SUSP_OK;
  }
  susp_timer_start(b->ctx, "backend.warm_start");
  const int rc = b->ops->warm_start_set(b->data, n, values);
  susp_timer_stop(b->ctx, "backend.warm_start");
  if (rc) return susp_error_trace(b->ctx, rc, __FILE__, __LINE__, __func__, "warm start set");
  return SUSP_OK;
}

int susp_backend_contact_geometry(susp_backend *b, susp_contact_geometry *geo) {
  *geo = (susp_contact_geometry){0};
  if (!b || !b->ops || !b->ops->contact_geometry) return SUSP_OK;
  const int rc = b->ops->contact_geometry(b->data, geo);
  if (rc) return susp_error_trace(b->ctx, rc, __FILE__, __LINE__, __func__, "contact geometry");
  return SUSP_OK;
}

int susp_backend_summary(susp_backend *b, susp_summary *sm) {
  if (!b || !b->ops || !b->ops->summary) return SUSP_OK;
  const int rc = b->ops->summary(b->data, sm);
  if (rc) return susp_error_trace(b->ctx, rc, __FILE__, __LINE__, __func__, "backend summary");
  return SUSP_OK;
}

void susp_backend_destroy(susp_backend **b) {
  if (!b || !*b) return;
  if ((*b)->data && (*b)->ops && (*b)->ops->destroy) (*b)->ops->destroy(&(*b)->data);
  free(*b);
  *b = NULL;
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
