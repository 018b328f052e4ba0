/* The FCM backend in a triply periodic box behind the backend interface (common/backend.h):
 * fcm_backend_periodic (fcm/fcm.h). The channel has its own table (fcm/channel/). */
#include <math.h>
#include <string.h>

#include "flow.h"
#include "lubrication.h"
#include "particles.h"
#include "periodic_impl.h"

typedef struct fcm_backend_data {
  susp_ctx *ctx;
  fcm_solver *solver;
  unsigned effects;
  int has_flow;
  susp_flow flow; /* the scene's background flow (linear: A and its time schedule) */
  susp_domain domain;
  fcm_lub *lub; /* the lubrication effect (NULL without) */
  int cap;      /* particles the buffers below hold */
  double *buf;  /* lubrication buffers, carved by fcm_lub_buffers_reserve */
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
  SUSP_CALL(ctx, fcm_params_check_lubrication(opts, &p));
  if ((scene->effects & SUSP_EFFECT_LUBRICATION) && !(scene->effects & SUSP_EFFECT_STRESSLET))
    return susp_options_error(opts, "scene.effects",
                              "FCM lubrication needs the stresslet effect (the correction "
                              "tables are of FCM with the rigidity constraint)");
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
  fcm_lub_destroy(&b->lub);
  susp_free(&b->buf);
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
  if (!rc && (scene->effects & SUSP_EFFECT_LUBRICATION)) {
    fcm_lub_params lp;
    fcm_lub_params_default(&lp);
    lp.xi_c = p.lub_cutoff;
    lp.xi_p = fcm_params_lub_precond_cutoff(&p);
    lp.tol = p.lub_tol;
    lp.max_iterations = p.lub_max_iterations;
    lp.dense = p.lub_dense;
    lp.saddle = p.lub_saddle;
    lp.warm_start = p.lub_warm;
    lp.hist_nodes = p.lub_hist_nodes;
    lp.hist_degree = p.lub_hist_degree;
    lp.check_every = p.lub_check_every;
    lp.factor_reuse = p.lub_factor_reuse;
    lp.check_b = p.lub_check_b;
    lp.hist_correct = p.lub_hist_correct;
    lp.hist_force = p.lub_hist_force;
    lp.table_nodes = p.lub_table_nodes;
    lp.twin_kmax = p.lub_series_terms;
    rc = fcm_lub_create(ctx, &lp, &scene->domain, scene->viscosity, &b->lub);
  }
  if (rc) {
    backend_destroy(&d);
    return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, "fcm_solver_setup");
  }
  *data = b;
  return SUSP_OK;
}

/* ---- lubrication (fcm/include/lubrication.h) ------------------------------------------- */

typedef struct lub_mob_ctx {
  fcm_backend_data *b;
  const susp_state *state;
  int nd;
  const double *grad, *u0; /* the background flow (NULL: none) */
  fcm_lub_buffers v;       /* [n][.] solve input and output, scratch of lub_mob */
} lub_mob_ctx;

/* u_inf(Y) = u0 + A Y (as fcm_solver_mobility adds it). */
static void lub_uinf(const double *A, const double *u0, const double *Y, double v[3]) {
  for (int k = 0; k < 3; k++)
    v[k] =
        A ? (u0 ? u0[k] : 0.0) + A[3 * k] * Y[0] + A[3 * k + 1] * Y[1] + A[3 * k + 2] * Y[2] : 0.0;
}

/* (1/2) curl of u = A x. */
static void lub_winf(const double *A, double w[3]) {
  w[0] = A ? 0.5 * (A[7] - A[5]) : 0.0;
  w[1] = A ? 0.5 * (A[2] - A[6]) : 0.0;
  w[2] = A ? 0.5 * (A[3] - A[1]) : 0.0;
}

/* The constrained FCM mobility for fcm_lub_solve: background = 1 the case's problem (flow,
 * warm start), 0 the homogeneous map (no flow; the physical warm start saved and restored).
 * Output: disturbance motion u [n][nd]. */
static int lub_mob(void *user, int background, const double *load, double *u, double *S,
                   susp_solver_stats *st) {
  lub_mob_ctx *c = user;
  fcm_backend_data *b = c->b;
  fcm_solver *s = b->solver;
  const int n = c->state->n, nd = c->nd;
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) {
      c->v.force[3 * i + k] = load[(size_t)nd * i + k];
      c->v.torque[3 * i + k] = nd == 6 ? load[(size_t)nd * i + 3 + k] : 0.0;
    }
  const int save_ws = s->par.warm_start, nwarm = s->sw.nwarm;
  if (!background) {
    if (nwarm > 0) memcpy(c->v.warm, s->sw.warm, 5 * (size_t)nwarm * sizeof(double));
    s->par.warm_start = 0;
  }
  const double *A = background ? c->grad : NULL, *u0 = background ? c->u0 : NULL;
  const fcm_problem pb = {
      n, c->state->pos, c->state->radius, c->v.force, c->v.torque, A, b->effects, u0};
  susp_motion mo = {c->v.vel, c->v.omg, S, {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
  const int rc = fcm_solver_mobility(s, &pb, &mo);
  if (!background) {
    s->par.warm_start = save_ws;
    if (nwarm > 0) memcpy(s->sw.warm, c->v.warm, 5 * (size_t)nwarm * sizeof(double));
    s->sw.nwarm = nwarm;
  }
  SUSP_CALL(b->ctx, rc);
  double w[3];
  lub_winf(A, w);
  for (int i = 0; i < n; i++) {
    double v[3];
    lub_uinf(A, u0, c->state->pos + 3 * i, v);
    for (int k = 0; k < 3; k++) {
      u[(size_t)nd * i + k] = c->v.vel[3 * i + k] - v[k];
      if (nd == 6) u[(size_t)nd * i + 3 + k] = c->v.omg[3 * i + k] - w[k];
    }
  }
  *st = mo.stats;
  return SUSP_OK;
}

/* The grand mobility pass for the saddle route (fcm_lub_pass_fn): one Stokes solve of the
 * loads and stresslets, disturbance motion u [n][nd] and strain E [n][5], background = 1
 * adding the background strain (the periodic solve itself carries no background flow). */
static int lub_pass(void *user, int background, const double *load, const double *S, double *u,
                    double *E) {
  lub_mob_ctx *c = user;
  const int n = c->state->n, nd = c->nd;
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) {
      c->v.force[3 * i + k] = load[(size_t)nd * i + k];
      c->v.torque[3 * i + k] = nd == 6 ? load[(size_t)nd * i + 3 + k] : 0.0;
    }
  SUSP_CALL(c->b->ctx,
            fcm_solver_apply(c->b->solver, n, c->state->pos, c->state->radius, c->v.force,
                             nd == 6 ? c->v.torque : NULL, S, c->v.vel, c->v.omg, E));
  for (int i = 0; i < n; i++) {
    for (int k = 0; k < 3; k++) {
      u[(size_t)nd * i + k] = c->v.vel[3 * i + k];
      if (nd == 6) u[(size_t)nd * i + 3 + k] = c->v.omg[3 * i + k];
    }
    for (int k = 0; k < 5 && background; k++)
      E[5 * i + k] += c->v.einf[5 * i + k];
  }
  return SUSP_OK;
}

/* The mobility with lubrication: the correction for this configuration, then the coupled solve
 * (the plain FCM solve when no pair is below the cut-off). */
static int lub_mobility(fcm_backend_data *b, const susp_state *state, const susp_loads *loads,
                        const double *grad, const double *u0, susp_motion *out) {
  susp_ctx *ctx = b->ctx;
  const int n = state->n, nd = (b->effects & SUSP_EFFECT_ROTATION) ? 6 : 3;
  lub_mob_ctx c = {.b = b, .state = state, .nd = nd, .grad = grad, .u0 = u0};
  SUSP_CALL(ctx, fcm_lub_buffers_reserve(ctx, &b->buf, &b->cap, n > 0 ? n : 1, 0, &c.v));
  double e[5] = {0, 0, 0, 0, 0};
  if (grad) { /* symmetric traceless part of A, components (11, 12, 13, 22, 23) */
    const double tr = (grad[0] + grad[4] + grad[8]) / 3.0;
    e[0] = grad[0] - tr;
    e[1] = 0.5 * (grad[1] + grad[3]);
    e[2] = 0.5 * (grad[2] + grad[6]);
    e[3] = grad[4] - tr;
    e[4] = 0.5 * (grad[5] + grad[7]);
  }
  for (int i = 0; i < n; i++) {
    memcpy(c.v.einf + 5 * i, e, sizeof e);
    for (int k = 0; k < 3; k++) {
      c.v.F[(size_t)nd * i + k] = loads->force ? loads->force[3 * i + k] : 0.0;
      if (nd == 6) c.v.F[(size_t)nd * i + 3 + k] = loads->torque ? loads->torque[3 * i + k] : 0.0;
    }
  }
  SUSP_CALL(ctx, fcm_lub_update(b->lub, n, nd, state->pos, state->radius, c.v.einf, NULL, NULL));
  susp_solver_stats st = out->stats;
  long cg = 0;
  int nwarm = 0;
  const double *warm = NULL;
  SUSP_CALL(ctx, fcm_solver_warm_start_get(b->solver, &nwarm, &warm));
  const fcm_solver *s = b->solver;
  const fcm_lub_fcm fl = {lub_mob,     lub_pass,  &c, s->par.warm_start && nwarm == n ? warm : NULL,
                          state->time, state->pos};
  SUSP_CALL(ctx, fcm_lub_solve(b->lub, &fl, c.v.F, c.v.u, c.v.S, c.v.SL, &st, &cg, NULL));
  /* the saddle route leaves the solver's warm start alone: the next solve starts from these */
  const int saddle = fcm_lub_active(b->lub) && s->par.lub_saddle && !s->par.lub_dense;
  if (saddle) SUSP_CALL(ctx, fcm_solver_warm_start_set(b->solver, n, c.v.S));
  double w[3];
  lub_winf(grad, w);
  for (int i = 0; i < n; i++) {
    double v[3];
    lub_uinf(grad, u0, state->pos + 3 * i, v);
    for (int k = 0; k < 3; k++) {
      out->vel[3 * i + k] = c.v.u[(size_t)nd * i + k] + v[k];
      if (out->omega) out->omega[3 * i + k] = nd == 6 ? c.v.u[(size_t)nd * i + 3 + k] + w[k] : 0.0;
    }
    for (int k = 0; k < 5 && out->stresslet; k++)
      out->stresslet[5 * i + k] = c.v.S[5 * i + k] + c.v.SL[5 * i + k];
    for (int k = 0; k < 5 && out->stresslet_lub; k++)
      out->stresslet_lub[5 * i + k] = c.v.SL[5 * i + k];
  }
  /* iterations: the stresslet CGs' (nested route), the GMRES's (saddle: no CG) */
  st.total_iterations = out->stats.total_iterations + cg + (saddle ? st.iterations : 0);
  st.solves = out->stats.solves + 1;
  out->stats = st;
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
  if (b->lub)
    return lub_mobility(b, state, loads, b->has_flow ? grad : NULL, b->has_flow ? u0 : NULL, out);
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
    SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION | SUSP_EFFECT_CONTACT |
        SUSP_EFFECT_WALL_CONTACT | SUSP_EFFECT_EXTERNAL_FORCE,
    backend_check,
    backend_setup,
    backend_mobility,
    NULL, /* no velocity fields in a box yet */
    backend_warm_get,
    backend_warm_set,
    backend_destroy,
    NULL,  /* spheres: no contact geometry */
    NULL}; /* no summary entries of its own (the shared timers and solver counts) */

const susp_backend_ops *fcm_backend_periodic(void) {
  return &fcm_periodic_ops;
}
