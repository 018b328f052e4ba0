/* The FCM backend in a triply periodic box behind the backend interface (common/backend.h):
 * fcm_backend_periodic (fcm/fcm.h). The channel has its own table (fcm/channel/). */
#include <math.h>

#include "flow.h"
#include "particles.h"
#include "periodic_impl.h"

typedef struct fcm_backend_data {
  susp_ctx *ctx;
  fcm_solver *solver;
  unsigned effects;
  int has_flow;
  susp_flow flow; /* the scene's background flow (linear: A and its time schedule) */
  susp_domain domain;
} fcm_backend_data;

static int backend_check_impl(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts) {
  SUSP_CHECK(ctx, scene->domain.kind == SUSP_DOMAIN_PERIODIC, SUSP_ERR_INPUT,
             "the periodic FCM backend needs a periodic box (a channel takes the channel one)");
  if (scene->fields_stride > 0)
    return susp_options_error(opts, "output.fields",
                              "FCM writes velocity fields in channels only (not yet in a box)");
  SUSP_CHECK(ctx, scene->flow.kind == SUSP_FLOW_NONE || scene->flow.kind == SUSP_FLOW_LINEAR,
             SUSP_ERR_INPUT, "FCM in a periodic box takes no flow or a linear flow");
  SUSP_CHECK(ctx, scene->viscosity > 0.0, SUSP_ERR_INPUT, "viscosity %g must be positive",
             scene->viscosity);
  fcm_params p;
  SUSP_CALL(ctx, fcm_params_from_options(ctx, opts, &p));
  return SUSP_OK;
}

/* The backend's check (before any work): the input checks, then the resolution guard
 * (fcm_resolution.c), which warns once here. */
static int backend_check(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts) {
  SUSP_CALL(ctx, backend_check_impl(ctx, scene, opts));
  fcm_resolution r;
  SUSP_CALL(ctx, fcm_resolution_check(ctx, scene, opts, 1, &r));
  return SUSP_OK;
}

static void backend_destroy(void **data) {
  if (!data || !*data) return;
  fcm_backend_data *b = *data;
  fcm_solver_destroy(&b->solver);
  susp_free(data);
}

static int backend_setup(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                         void **data) {
  SUSP_CALL(ctx, backend_check_impl(ctx, scene, opts));
  fcm_params p;
  SUSP_CALL(ctx, fcm_params_from_options(ctx, opts, &p));
  fcm_backend_data *b = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *b, &b));
  b->ctx = ctx;
  b->effects = scene->effects;
  b->has_flow = scene->flow.kind == SUSP_FLOW_LINEAR;
  b->flow = scene->flow;
  b->domain = scene->domain;
  void *d = b;
  int rc = fcm_solver_create(ctx, &b->solver);
  if (!rc)
    rc = fcm_solver_setup(b->solver, &p, &scene->domain, scene->viscosity,
                          susp_particles_min_radius(scene->particles, 1.0));
  if (rc) {
    backend_destroy(&d);
    return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, "fcm_solver_setup");
  }
  *data = b;
  return SUSP_OK;
}

/* Linear flows are instantaneous mobility problems (the scene refuses time stepping with
 * them); the gradient follows the flow's schedule at the state's time, and the background
 * velocity is the common layer's (about the box centre): u_inf = u(0, t) + A(t) x. */
static int backend_mobility(void *data, const susp_state *state, const susp_loads *loads,
                            susp_motion *out) {
  fcm_backend_data *b = data;
  const double origin[3] = {0.0, 0.0, 0.0};
  double grad[9], u0[3];
  if (b->has_flow) {
    susp_flow_gradient(&b->flow, &b->domain, state->time, origin, grad);
    susp_flow_velocity(&b->flow, &b->domain, state->time, origin, u0);
  }
  const fcm_problem pb = {state->n,      state->pos,
                          state->radius, loads->force,
                          loads->torque, b->has_flow ? grad : NULL,
                          b->effects,    b->has_flow ? u0 : NULL};
  SUSP_CALL(b->ctx, fcm_solver_mobility(b->solver, &pb, out));
  return SUSP_OK;
}

/* The backend interface counts doubles; the solver counts particles (5 stresslet values each). */
static int backend_warm_get(void *data, int *n, const double **values) {
  fcm_backend_data *b = data;
  int particles = 0;
  SUSP_CALL(b->ctx, fcm_solver_warm_start_get(b->solver, &particles, values));
  *n = 5 * particles;
  return SUSP_OK;
}

static int backend_warm_set(void *data, int n, const double *values) {
  fcm_backend_data *b = data;
  SUSP_CHECK(b->ctx, n % 5 == 0, SUSP_ERR_INPUT,
             "FCM warm start holds %d values, not 5 per particle", n);
  return fcm_solver_warm_start_set(b->solver, n / 5, values);
}

static const susp_backend_ops fcm_periodic_ops = {
    "fcm",
    "force coupling method: Gaussian multipoles on a periodic FFT grid, rigidity by CG",
    SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_CONTACT | SUSP_EFFECT_WALL_CONTACT |
        SUSP_EFFECT_EXTERNAL_FORCE,
    backend_check,
    backend_setup,
    backend_mobility,
    NULL, /* no velocity fields in a box yet */
    backend_warm_get,
    backend_warm_set,
    backend_destroy};

const susp_backend_ops *fcm_backend_periodic(void) {
  return &fcm_periodic_ops;
}
