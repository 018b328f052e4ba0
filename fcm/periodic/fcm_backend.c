/* The FCM backend behind the backend interface (common/backend.h) and its options. */
#include <math.h>
#include <stdlib.h>

#include "channel_backend.h"
#include "fcm_impl.h"
#include "flow.h"

static const susp_opt_def fcm_defs[] = {
    {"fcm.grid_spacing", SUSP_OPT_REAL, "0", 0.0, 1e9, NULL, 0,
     "grid spacing h (length units); 0: smallest radius / fcm.points_per_radius"},
    {"fcm.points_per_radius", SUSP_OPT_REAL, "3", 0.5, 64.0, NULL, 0,
     "grid points per smallest radius a/h, used when fcm.grid_spacing = 0"},
    {"fcm.envelope_tol", SUSP_OPT_REAL, "1e-8", 1e-16, 0.1, NULL, 0,
     "Gaussian envelopes are cut where exp(-r^2/(2 sigma^2)) falls below this"},
    {"fcm.stresslet_tol", SUSP_OPT_REAL, "1e-6", 1e-14, 1.0, NULL, 0,
     "stresslet CG stops when each particle's mean strain rate < tol * rate scale"},
    {"fcm.stresslet_max_iterations", SUSP_OPT_INT, "200", 1, 100000, NULL, 0,
     "most CG iterations of the rigidity constraint per mobility solve"},
    {"fcm.stresslet_warm_start", SUSP_OPT_BOOL, "true", 0, 0, NULL, 0,
     "start the stresslet CG from the previous solve's stresslets"},
    {"fcm.fft_planner", SUSP_OPT_CHOICE, "measure", 0, 0, "estimate|measure", 0,
     "FFTW planning effort (measure: slower setup, faster transforms)"},
    {"fcm.chebyshev_points", SUSP_OPT_INT, "0", 0, 32767, NULL, 0,
     "channel: Chebyshev points across; 0: N + 1, N the smallest even with "
     "(H_y/2) sin(pi/N) <= grid spacing"},
    {NULL, SUSP_OPT_BOOL, NULL, 0, 0, NULL, 0, NULL}};

static const susp_opt_table fcm_table = {"fcm", fcm_defs};

const susp_opt_table *fcm_option_table(void) {
  return &fcm_table;
}

void fcm_params_default(fcm_params *p) {
  p->grid_spacing = 0.0;
  p->points_per_radius = 3.0;
  p->envelope_tol = 1e-8;
  p->stresslet_tol = 1e-6;
  p->stresslet_max_iterations = 200;
  p->warm_start = 1;
  p->fft_measure = 1;
}

int fcm_params_from_options(susp_ctx *ctx, const susp_options *opts, fcm_params *p) {
  fcm_params_default(p);
  p->grid_spacing = susp_options_get_real(opts, "fcm.grid_spacing");
  p->points_per_radius = susp_options_get_real(opts, "fcm.points_per_radius");
  p->envelope_tol = susp_options_get_real(opts, "fcm.envelope_tol");
  p->stresslet_tol = susp_options_get_real(opts, "fcm.stresslet_tol");
  p->stresslet_max_iterations = (int)susp_options_get_int(opts, "fcm.stresslet_max_iterations");
  p->warm_start = susp_options_get_bool(opts, "fcm.stresslet_warm_start");
  p->fft_measure = susp_options_get_choice(opts, "fcm.fft_planner") == 1;
  SUSP_CHECK(ctx, susp_error_code_get(ctx) == SUSP_OK, SUSP_ERR_INTERNAL,
             "the fcm option table is not registered");
  return SUSP_OK;
}

typedef struct fcm_backend_data {
  susp_ctx *ctx;
  fcm_solver *solver;
  unsigned effects;
  int has_flow;
  susp_flow flow; /* the scene's background flow (linear: A and its time schedule) */
  susp_domain domain;
  fcm_chan_backend *chan; /* channels: everything is delegated (channel_backend.c) */
} fcm_backend_data;

static int backend_check(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts) {
  if (scene->domain.kind == SUSP_DOMAIN_CHANNEL) return fcm_chan_backend_check(ctx, scene, opts);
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

static double min_radius(const susp_scene *scene) {
  const susp_particles *pp = scene->particles;
  double a = INFINITY;
  for (int i = 0; pp && i < pp->n; i++)
    a = fmin(a, pp->radius[i]);
  return isfinite(a) ? a : 1.0;
}

static void backend_destroy(void **data) {
  if (!data || !*data) return;
  fcm_backend_data *b = *data;
  fcm_solver_destroy(&b->solver);
  fcm_chan_backend_destroy(&b->chan);
  free(b);
  *data = NULL;
}

static int backend_setup(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                         void **data) {
  SUSP_CALL(ctx, backend_check(ctx, scene, opts));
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
  const int chan = scene->domain.kind == SUSP_DOMAIN_CHANNEL;
  int rc = chan ? fcm_chan_backend_setup(ctx, scene, opts, &b->chan) : SUSP_OK;
  if (!rc && !chan) rc = fcm_solver_create(ctx, &b->solver);
  if (!rc && !chan)
    rc = fcm_solver_setup(b->solver, &p, &scene->domain, scene->viscosity, min_radius(scene));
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
  if (b->chan) return fcm_chan_backend_mobility(b->chan, state, loads, out);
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
  if (b->chan)
    SUSP_CALL(b->ctx, fcm_chan_backend_warm_get(b->chan, &particles, values));
  else
    SUSP_CALL(b->ctx, fcm_solver_warm_start_get(b->solver, &particles, values));
  *n = 5 * particles;
  return SUSP_OK;
}

static int backend_warm_set(void *data, int n, const double *values) {
  fcm_backend_data *b = data;
  SUSP_CHECK(b->ctx, n % 5 == 0, SUSP_ERR_INPUT,
             "FCM warm start holds %d values, not 5 per particle", n);
  if (b->chan) return fcm_chan_backend_warm_set(b->chan, n / 5, values);
  return fcm_solver_warm_start_set(b->solver, n / 5, values);
}

static int backend_write_fields(void *data, susp_output *out, long long step, double time,
                                int stride) {
  fcm_backend_data *b = data;
  SUSP_CHECK(b->ctx, b->chan, SUSP_ERR_INTERNAL, "FCM fields in a periodic box");
  return fcm_chan_backend_write_fields(b->chan, out, step, time, stride);
}

static const susp_backend_ops fcm_ops = {
    "fcm",
    "force coupling method: Gaussian multipoles on a periodic FFT or channel grid, rigidity by CG",
    SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_CONTACT | SUSP_EFFECT_WALL_CONTACT |
        SUSP_EFFECT_EXTERNAL_FORCE,
    backend_check,
    backend_setup,
    backend_mobility,
    backend_write_fields,
    backend_warm_get,
    backend_warm_set,
    backend_destroy};

const susp_backend_ops *fcm_backend(void) {
  return &fcm_ops;
}
