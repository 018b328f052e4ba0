/* The FCM backend in a channel (fcm/channel.h; fcm_backend_channel in fcm/fcm.h): grid
 * choice, the mobility problem with the rigidity constraint by the shared PCG, warm start and
 * grid-field output. */
#include <math.h>
#include <string.h>

#include "channel_impl.h"
#include "error.h"
#include "lubrication.h"
#include "particles.h"

struct fcm_chan_backend {
  susp_ctx *ctx;
  fcm_channel *ch;
  fcm_params par;
  susp_domain dom;
  susp_flow flow;
  double mu;
  unsigned effects;
  int solved;          /* a full solve (with the flow) is in the grid */
  fcm_stresslet_ws sw; /* stresslet CG workspace and warm-start stresslets (kernels_impl.h) */
  fcm_lub *lub;        /* the lubrication effect (NULL without) */
  int cap;             /* particles buf holds */
  double *buf;         /* lubrication buffers, carved by fcm_lub_buffers_reserve */
};

int fcm_chan_default_points(double H, double h) {
  int N = 4;
  while (0.5 * H * sin(M_PI / N) > h && N < (1 << 15))
    N += 2;
  return N + 1;
}

/* Grid sizes {Nx, Ny, Nz} from the parameters (rule in fcm/include/channel.h). */
static int grid_sizes(susp_ctx *ctx, const fcm_params *p, const susp_domain *dom, double amin,
                      int cheb, int n[3]) {
  const double h = p->grid_spacing > 0.0 ? p->grid_spacing : amin / p->points_per_radius;
  SUSP_CHECK(ctx, h > 0.0 && isfinite(h), SUSP_ERR_INPUT, "FCM grid spacing %g", h);
  for (int d = 0; d < 3; d += 2) {
    const double target = ceil(dom->length[d] / h - 1e-9);
    SUSP_CHECK(ctx, target < 1 << 15, SUSP_ERR_INPUT,
               "grid of %.0f points along %c is too large (L = %g, h = %g)", target, "xyz"[d],
               dom -> length[d], h);
    n[d] = fcm_fft_good_size((int)target);
  }
  n[1] = cheb > 0 ? cheb : fcm_chan_default_points(dom->length[1], h);
  SUSP_CHECK(ctx, n[1] >= 5 && n[1] < 1 << 15, SUSP_ERR_INPUT,
             "fcm.chebyshev_points = %d: need at least 5 (and fewer than 32768)", n[1]);
  return SUSP_OK;
}

int fcm_chan_backend_check(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts) {
  SUSP_CHECK(ctx, scene->domain.kind == SUSP_DOMAIN_CHANNEL, SUSP_ERR_INPUT,
             "the channel FCM backend needs a channel (a periodic box takes the periodic one)");
  const susp_flow_kind fk = scene->flow.kind;
  SUSP_CHECK(ctx, fk == SUSP_FLOW_NONE || fk == SUSP_FLOW_COUETTE || fk == SUSP_FLOW_POISEUILLE,
             SUSP_ERR_INPUT, "FCM in a channel takes no flow, couette or poiseuille");
  SUSP_CHECK(ctx, scene->viscosity > 0.0, SUSP_ERR_INPUT, "viscosity %g must be positive",
             scene->viscosity);
  fcm_params p;
  SUSP_CALL(ctx, fcm_params_from_options(ctx, opts, &p));
  SUSP_CHECK(ctx, p.grid_spacing > 0.0 || p.points_per_radius > 0.0, SUSP_ERR_INPUT,
             "fcm.grid_spacing or fcm.points_per_radius must be positive");
  SUSP_CALL(ctx, fcm_params_check_lubrication(opts, &p));
  if ((scene->effects & SUSP_EFFECT_LUBRICATION) && !(scene->effects & SUSP_EFFECT_STRESSLET))
    return susp_options_error(opts, "scene.effects",
                              "FCM lubrication needs the stresslet effect (the correction "
                              "tables are of FCM with the rigidity constraint)");
  const long cheb = susp_options_get_int(opts, "fcm.chebyshev_points");
  if (cheb != 0 && cheb < 5)
    return susp_options_error(opts, "fcm.chebyshev_points",
                              "%ld Chebyshev points: give 0 (automatic) or at least 5", cheb);
  int n[3];
  SUSP_CALL(ctx, grid_sizes(ctx, &p, &scene->domain,
                            susp_particles_min_radius(scene->particles, 1.0), (int)cheb, n));
  return SUSP_OK;
}

int fcm_chan_backend_setup(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                           fcm_chan_backend **out) {
  SUSP_CALL(ctx, fcm_chan_backend_check(ctx, scene, opts));
  fcm_chan_backend *b = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *b, &b));
  b->ctx = ctx;
  b->dom = scene->domain;
  b->flow = scene->flow;
  b->mu = scene->viscosity;
  b->effects = scene->effects;
  int rc = fcm_params_from_options(ctx, opts, &b->par);
  int n[3];
  const int cheb = (int)susp_options_get_int(opts, "fcm.chebyshev_points");
  if (!rc)
    rc = grid_sizes(ctx, &b->par, &b->dom, susp_particles_min_radius(scene->particles, 1.0), cheb,
                    n);
  if (!rc) rc = fcm_channel_create(ctx, &b->ch);
  if (!rc) rc = fcm_channel_setup(b->ch, &b->dom, b->mu, n, b->par.fft_measure);
  if (!rc) rc = fcm_channel_set_envelope_tol(b->ch, b->par.envelope_tol);
  if (!rc) fcm_channel_set_narrow_dipoles(b->ch, 1); /* stresslet iterations: dipole support */
  if (!rc && (scene->effects & SUSP_EFFECT_LUBRICATION)) {
    fcm_lub_params lp;
    fcm_lub_params_default(&lp);
    lp.xi_c = b->par.lub_cutoff;
    lp.xi_p = fcm_params_lub_precond_cutoff(&b->par);
    lp.wall_delta_c = b->par.lub_wall_cutoff;
    lp.tol = b->par.lub_tol;
    lp.max_iterations = b->par.lub_max_iterations;
    lp.dense = b->par.lub_dense;
    lp.saddle = b->par.lub_saddle;
    lp.warm_start = b->par.lub_warm;
    lp.hist_nodes = b->par.lub_hist_nodes;
    lp.hist_degree = b->par.lub_hist_degree;
    lp.check_every = b->par.lub_check_every;
    lp.factor_reuse = b->par.lub_factor_reuse;
    lp.check_b = b->par.lub_check_b;
    lp.hist_correct = b->par.lub_hist_correct;
    lp.hist_force = b->par.lub_hist_force;
    lp.final_pass = scene->fields_stride > 0; /* the fields are read from the last pass's grid */
    lp.table_nodes = b->par.lub_table_nodes;
    lp.twin_kmax = b->par.lub_series_terms;
    rc = fcm_lub_create(ctx, &lp, &b->dom, b->mu, &b->lub);
    /* The sphere-wall correction carries the shear coupling of a sphere near a wall
     * (Goldman, Cox & Brenner 1967b; fcm_lub_update's gwall: the wall shear rate at time t).
     * Poiseuille: the coupling is that of the linear shear at the wall rate; the profile's
     * curvature (O(a / H) of it near the wall) is not in it. */
    if (!rc && b->flow.kind == SUSP_FLOW_POISEUILLE)
      susp_log_info(ctx, "fcm channel: the sphere-wall shear coupling uses the wall shear rate of "
                         "the Poiseuille flow (the profile's curvature is not in it)");
  }
  if (rc) {
    fcm_chan_backend_destroy(&b);
    return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, "FCM channel setup");
  }
  susp_log_info(ctx, "fcm channel: grid %d x %d x %d (Fourier x Chebyshev x Fourier)", n[0], n[1],
                n[2]);
  *out = b;
  return SUSP_OK;
}

/* Zero, spread, solve (flow at t, or walls at rest with flow NULL), interpolate; timed. */
static int chan_pass(fcm_chan_backend *b, const susp_state *st, const susp_flow *flow,
                     const double *F, const double *T, const double *S, double *vel, double *omega,
                     double *strain) {
  susp_ctx *ctx = b->ctx;
  fcm_channel_zero(b->ch);
  susp_timer_start(ctx, "fcm.channel.spread");
  int rc = fcm_channel_spread(b->ch, st->n, st->pos, st->radius, F, T, S);
  susp_timer_stop(ctx, "fcm.channel.spread");
  SUSP_CALL(ctx, rc);
  susp_timer_start(ctx, "fcm.channel.solve");
  rc = fcm_channel_solve(b->ch, flow, st->time);
  susp_timer_stop(ctx, "fcm.channel.solve");
  SUSP_CALL(ctx, rc);
  b->solved = flow != NULL;
  susp_timer_start(ctx, "fcm.channel.interpolate");
  rc = fcm_channel_interp(b->ch, st->n, st->pos, st->radius, vel, omega, strain);
  susp_timer_stop(ctx, "fcm.channel.interpolate");
  SUSP_CALL(ctx, rc);
  return SUSP_OK;
}

/* The pass of fcm_stresslet_pass_fn: full passes carry the loads and the flow (its strain is
 * in the solve itself, so E_inf = 0); dipole-only passes have the walls at rest. */
typedef struct chan_op {
  fcm_chan_backend *b;
  const susp_state *st;
  const double *F, *T;
  int at_rest; /* 1: the homogeneous problem (walls at rest, no flow) */
} chan_op;

static int chan_stresslet_pass(void *user, int full, const double *S, double *vel, double *omega,
                               double *E) {
  const chan_op *op = user;
  return chan_pass(op->b, op->st, full && !op->at_rest ? &op->b->flow : NULL, full ? op->F : NULL,
                   full ? op->T : NULL, S, vel, omega, E);
}

/* The constraint problem; the rate scale's background part is the flow's strain rate
 * |E_inf| = |s(t)| gamma / sqrt2 (Couette; the wall shear rate for Poiseuille). */
static fcm_stresslet_problem chan_stresslet_problem(fcm_chan_backend *b, chan_op *op) {
  const susp_state *st = op->st;
  const double s = op->at_rest ? 0.0 : fabs(susp_flow_schedule(&b->flow, st->time));
  const double g0 = s * susp_flow_rate_scale(&b->flow, &b->dom) / M_SQRT2;
  const fcm_stresslet_problem pb = {st->n,
                                    st->radius,
                                    b->mu,
                                    b->par.stresslet_tol,
                                    b->par.stresslet_max_iterations,
                                    b->par.warm_start,
                                    fcm_rate_scale(st->n, st->radius, b->mu, op->F, op->T, g0),
                                    NULL,
                                    chan_stresslet_pass,
                                    op,
                                    "fcm channel"};
  return pb;
}

int fcm_chan_backend_apply_K(fcm_chan_backend *b, int n, const double *pos, const double *radius,
                             const double *p, double *q) {
  SUSP_CALL(b->ctx, fcm_stresslet_ws_reserve(b->ctx, &b->sw, n));
  const susp_state st = {n, 0.0, pos, NULL, radius};
  chan_op op = {b, &st, NULL, NULL, 0};
  const fcm_stresslet_problem pb = chan_stresslet_problem(b, &op);
  return fcm_stresslet_apply_K(&pb, &b->sw, p, q);
}

/* The plain mobility problem (at_rest = 1: walls at rest and no flow, the homogeneous map). */
static int chan_mobility(fcm_chan_backend *b, const susp_state *st, const susp_loads *loads,
                         int at_rest, susp_motion *out) {
  susp_ctx *ctx = b->ctx;
  const int n = st->n;
  SUSP_CALL(ctx, fcm_stresslet_ws_reserve(ctx, &b->sw, n > 0 ? n : 1));
  const int rot = (b->effects & SUSP_EFFECT_ROTATION) != 0;
  const int str = (b->effects & SUSP_EFFECT_STRESSLET) != 0;
  const double *T = rot ? loads->torque : NULL;
  susp_solver_stats ss = out->stats;
  ss.reason = SUSP_SOLVER_NOT_RUN;
  ss.iterations = 0;
  ss.residual = 0.0;
  if (str) {
    susp_timer_start(ctx, "fcm.channel.stresslet_cg");
    chan_op op = {b, st, loads->force, T, at_rest};
    const fcm_stresslet_problem pb = chan_stresslet_problem(b, &op);
    const int rc = fcm_stresslet_solve(ctx, &pb, &b->sw, out->vel, rot ? out->omega : NULL, &ss);
    susp_timer_stop(ctx, "fcm.channel.stresslet_cg");
    SUSP_CALL(ctx, rc);
    ss.total_iterations += ss.iterations;
    ss.solves++;
  } else {
    SUSP_CALL(ctx, chan_pass(b, st, at_rest ? NULL : &b->flow, loads->force, T, NULL, out->vel,
                             rot ? out->omega : NULL, NULL));
    ss.solves++; /* one direct Stokes solve (no iterations) */
  }
  for (int i = 0; i < n; i++) {
    for (int k = 0; k < 3 && out->omega && !rot; k++)
      out->omega[3 * i + k] = 0.0;
    for (int k = 0; k < 5 && out->stresslet; k++)
      out->stresslet[5 * i + k] = str ? b->sw.warm[5 * i + k] : 0.0;
  }
  out->stats = ss;
  return SUSP_OK;
}

/* ---- lubrication (fcm/include/lubrication.h) ------------------------------------------- */

typedef struct lub_mob_ctx {
  fcm_chan_backend *b;
  const susp_state *st;
  int nd;
  fcm_lub_buffers v; /* [n][.] solve input and output, scratch of lub_mob */
} lub_mob_ctx;

/* Background velocity and (1/2) vorticity at Y (the channel's undisturbed flow at time t). */
static void lub_background(const fcm_chan_backend *b, double t, const double *Y, double v[3],
                           double w[3], double e[5]) {
  double A[9];
  susp_flow_velocity(&b->flow, &b->dom, t, Y, v);
  susp_flow_gradient(&b->flow, &b->dom, t, Y, A);
  w[0] = 0.5 * (A[7] - A[5]);
  w[1] = 0.5 * (A[2] - A[6]);
  w[2] = 0.5 * (A[3] - A[1]);
  if (e) {
    const double tr = (A[0] + A[4] + A[8]) / 3.0;
    e[0] = A[0] - tr;
    e[1] = 0.5 * (A[1] + A[3]);
    e[2] = 0.5 * (A[2] + A[6]);
    e[3] = A[4] - tr;
    e[4] = 0.5 * (A[5] + A[7]);
  }
}

/* The disturbance motion u [n][nd] of the velocities in c->v (background = 1: less the flow's
 * velocity and rotation at each centre). */
static void lub_disturbance(const lub_mob_ctx *c, int background, double *u) {
  const int n = c->st->n, nd = c->nd;
  for (int i = 0; i < n; i++) {
    double v[3] = {0, 0, 0}, w[3] = {0, 0, 0};
    if (background) lub_background(c->b, c->st->time, c->st->pos + 3 * i, v, w, NULL);
    for (int k = 0; k < 3; k++) {
      u[(size_t)nd * i + k] = c->v.vel[3 * i + k] - v[k];
      if (nd == 6) u[(size_t)nd * i + 3 + k] = c->v.omg[3 * i + k] - w[k];
    }
  }
}

/* The constrained FCM mobility for fcm_lub_solve (background = 0: walls at rest, no flow, the
 * physical warm start saved and restored); output: disturbance motion u [n][nd]. */
static int lub_mob(void *user, int background, const double *load, double *u, double *S,
                   susp_solver_stats *st) {
  lub_mob_ctx *c = user;
  fcm_chan_backend *b = c->b;
  const int n = c->st->n, nd = c->nd;
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) {
      c->v.force[3 * i + k] = load[(size_t)nd * i + k];
      c->v.torque[3 * i + k] = nd == 6 ? load[(size_t)nd * i + 3 + k] : 0.0;
    }
  const int save_ws = b->par.warm_start, nwarm = b->sw.nwarm;
  if (!background) {
    if (nwarm > 0) memcpy(c->v.warm, b->sw.warm, 5 * (size_t)nwarm * sizeof(double));
    b->par.warm_start = 0;
  }
  const susp_loads ld = {c->v.force, nd == 6 ? c->v.torque : NULL};
  susp_motion mo = {c->v.vel, c->v.omg, S, {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
  const int rc = chan_mobility(b, c->st, &ld, !background, &mo);
  if (!background) {
    b->par.warm_start = save_ws;
    if (nwarm > 0) memcpy(b->sw.warm, c->v.warm, 5 * (size_t)nwarm * sizeof(double));
    b->sw.nwarm = nwarm;
  }
  SUSP_CALL(b->ctx, rc);
  lub_disturbance(c, background, u);
  *st = mo.stats;
  return SUSP_OK;
}

/* The grand mobility pass for the saddle route (fcm_lub_pass_fn): one channel Stokes solve of
 * the loads and stresslets (background = 1: with the flow and moving walls, whose strain is in
 * the solve itself), disturbance motion u [n][nd] and strain E [n][5]. */
static int lub_pass(void *user, int background, const double *load, const double *S, double *u,
                    double *E) {
  lub_mob_ctx *c = user;
  fcm_chan_backend *b = c->b;
  const int n = c->st->n, nd = c->nd;
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) {
      c->v.force[3 * i + k] = load[(size_t)nd * i + k];
      c->v.torque[3 * i + k] = nd == 6 ? load[(size_t)nd * i + 3 + k] : 0.0;
    }
  SUSP_CALL(b->ctx, chan_pass(b, c->st, background ? &b->flow : NULL, c->v.force,
                              nd == 6 ? c->v.torque : NULL, S, c->v.vel, c->v.omg, E));
  lub_disturbance(c, background, u);
  return SUSP_OK;
}

static int lub_mobility(fcm_chan_backend *b, const susp_state *st, const susp_loads *loads,
                        susp_motion *out) {
  susp_ctx *ctx = b->ctx;
  const int n = st->n, nd = (b->effects & SUSP_EFFECT_ROTATION) ? 6 : 3;
  lub_mob_ctx c = {.b = b, .st = st, .nd = nd};
  SUSP_CALL(ctx, fcm_lub_buffers_reserve(ctx, &b->buf, &b->cap, n > 0 ? n : 1, 1, &c.v));
  SUSP_CALL(ctx, fcm_lub_setup_walls(b->lub, b->ch, n, st->radius)); /* once per radius */
  double ub = 0.0, ut = 0.0;
  susp_flow_wall_speeds(&b->flow, &b->dom, st->time, &ub, &ut);
  for (int i = 0; i < n; i++) {
    double v[3], w[3];
    lub_background(b, st->time, st->pos + 3 * i, v, w, c.v.einf + 5 * i);
    for (int s = 0; s < 2; s++) { /* (u_inf(Y) - U_wall, Omega_inf): wall blocks act on it */
      double *dw = c.v.dwall + 12 * i + 6 * s;
      for (int k = 0; k < 3; k++) {
        dw[k] = v[k];
        dw[3 + k] = w[k];
      }
      dw[2] -= s ? ut : ub;
      /* the wall's shear vector A n at the wall point below / above the centre, at time t:
         Couette gamma s(t) e_z (bottom) and -gamma s(t) e_z (top); Poiseuille its wall shear
         rate (the flow's curvature is not in the coupling) */
      const double Yw[3] = {st->pos[3 * i], s ? b->dom.length[1] : 0.0, st->pos[3 * i + 2]};
      double A[9];
      susp_flow_gradient(&b->flow, &b->dom, st->time, Yw, A);
      const double ny = s ? -1.0 : 1.0;
      for (int k = 0; k < 3; k++)
        c.v.gwall[6 * i + 3 * s + k] = A[3 * k + 1] * ny;
    }
    for (int k = 0; k < 3; k++) {
      c.v.F[(size_t)nd * i + k] = loads->force ? loads->force[3 * i + k] : 0.0;
      if (nd == 6) c.v.F[(size_t)nd * i + 3 + k] = loads->torque ? loads->torque[3 * i + k] : 0.0;
    }
  }
  SUSP_CALL(ctx,
            fcm_lub_update(b->lub, n, nd, st->pos, st->radius, c.v.einf, c.v.dwall, c.v.gwall));
  susp_solver_stats ss = out->stats;
  long cg = 0;
  SUSP_CALL(ctx, fcm_stresslet_ws_reserve(ctx, &b->sw, n > 0 ? n : 1));
  const fcm_lub_fcm fl = {lub_mob,  lub_pass,
                          &c,       b->par.warm_start && b->sw.nwarm == n ? b->sw.warm : NULL,
                          st->time, st->pos};
  SUSP_CALL(ctx, fcm_lub_solve(b->lub, &fl, c.v.F, c.v.u, c.v.S, c.v.SL, &ss, &cg, NULL));
  /* the saddle route leaves the warm start alone: the next solve starts from these */
  const int saddle = fcm_lub_active(b->lub) && b->par.lub_saddle && !b->par.lub_dense;
  if (saddle) SUSP_CALL(ctx, fcm_stresslet_ws_warm_set(ctx, &b->sw, n, c.v.S));
  for (int i = 0; i < n; i++) {
    double v[3], w[3];
    lub_background(b, st->time, st->pos + 3 * i, v, w, NULL);
    for (int k = 0; k < 3; k++) {
      out->vel[3 * i + k] = c.v.u[(size_t)nd * i + k] + v[k];
      if (out->omega) out->omega[3 * i + k] = nd == 6 ? c.v.u[(size_t)nd * i + 3 + k] + w[k] : 0.0;
    }
    for (int k = 0; k < 5 && out->stresslet; k++)
      out->stresslet[5 * i + k] = c.v.S[5 * i + k] + c.v.SL[5 * i + k];
    for (int k = 0; k < 5 && out->stresslet_lub; k++)
      out->stresslet_lub[5 * i + k] = c.v.SL[5 * i + k];
  }
  b->solved = 1;
  /* iterations: the stresslet CGs' (nested route), the GMRES's (saddle: no CG) */
  ss.total_iterations = out->stats.total_iterations + cg + (saddle ? ss.iterations : 0);
  ss.solves = out->stats.solves + 1;
  out->stats = ss;
  return SUSP_OK;
}

int fcm_chan_backend_mobility(fcm_chan_backend *b, const susp_state *st, const susp_loads *loads,
                              susp_motion *out) {
  if (b->lub) return lub_mobility(b, st, loads, out);
  return chan_mobility(b, st, loads, 0, out);
}

/* Decimated indices 0, s, 2s, ... < n (and n - 1 when `last`): count, and fill idx if given. */
static int decimate(int n, int s, int last, int *idx) {
  int m = 0;
  for (int i = 0; i < n; i += s) {
    if (idx) idx[m] = i;
    m++;
  }
  if (last && (n - 1) % s != 0) {
    if (idx) idx[m] = n - 1;
    m++;
  }
  return m;
}

/* Fill values [mx][my][mz][3] (z fastest) with this rank's slab's points; zeros elsewhere. */
static void fields_fill(fcm_channel *ch, const int *ix, const int *iy, const int *iz,
                        const int m[3], double *v) {
  int nxl, x0;
  fcm_channel_slab(ch, &nxl, &x0);
  const double *g = fcm_channel_grid(ch);
  for (int a = 0; a < m[0]; a++) {
    const int il = ix[a] - x0;
    if (il < 0 || il >= nxl) continue;
    for (int j = 0; j < m[1]; j++)
      for (int k = 0; k < m[2]; k++) {
        const double *p = g + fcm_channel_index(ch, il, iy[j], iz[k]);
        double *o = v + (((size_t)a * m[1] + j) * m[2] + k) * 3;
        for (int c = 0; c < 3; c++)
          o[c] = p[c];
      }
  }
}

int fcm_chan_backend_write_fields(fcm_chan_backend *b, susp_output *out, long long step,
                                  double time, int stride) {
  susp_ctx *ctx = b->ctx;
  SUSP_CHECK(ctx, stride >= 1, SUSP_ERR_INPUT, "field stride %d must be positive", stride);
  SUSP_CHECK(ctx, b->solved, SUSP_ERR_INTERNAL, "fields asked for before a mobility solve");
  int n[3], m[3];
  double h[3];
  fcm_channel_sizes(b->ch, n, h);
  for (int d = 0; d < 3; d++)
    m[d] = decimate(n[d], stride, d == 1, NULL);
  const size_t npts = (size_t)m[0] * m[1] * m[2];
  int *idx = NULL;
  double *buf = NULL; /* coords x [mx], y [my], z [mz], then values [mx][my][mz][3] */
  int rc = susp_calloc(ctx, (size_t)(m[0] + m[1] + m[2]), sizeof(int), &idx);
  if (!rc) rc = susp_calloc(ctx, (size_t)(m[0] + m[1] + m[2]) + 3 * npts, sizeof(double), &buf);
  if (rc) {
    susp_free(&idx);
    return rc;
  }
  int *ix = idx, *iy = idx + m[0], *iz = idx + m[0] + m[1];
  decimate(n[0], stride, 0, ix);
  decimate(n[1], stride, 1, iy);
  decimate(n[2], stride, 0, iz);
  double *cx = buf, *cy = buf + m[0], *cz = cy + m[1], *v = cz + m[2];
  const double *y = fcm_channel_nodes(b->ch);
  for (int a = 0; a < m[0]; a++)
    cx[a] = ix[a] * h[0];
  for (int j = 0; j < m[1]; j++)
    cy[j] = y[iy[j]];
  for (int k = 0; k < m[2]; k++)
    cz[k] = iz[k] * h[2];
  fields_fill(b->ch, ix, iy, iz, m, v);
  /* every point lives on one rank; the others add exact zeros */
  rc = MPI_Allreduce(MPI_IN_PLACE, v, (int)(3 * npts), MPI_DOUBLE, MPI_SUM, susp_ctx_comm(ctx));
  if (rc == MPI_SUCCESS) {
    const susp_output_field f = {"velocity", 3, v};
    const susp_output_fields fs = {step, time, {m[0], m[1], m[2]}, {cx, cy, cz}, 1, &f};
    rc = susp_output_fields_write(out, &fs);
  } else {
    rc = susp_error_raise(ctx, SUSP_ERR_SYSTEM, __FILE__, __LINE__, __func__,
                          "MPI_Allreduce failed (%d)", rc);
  }
  susp_free(&idx);
  susp_free(&buf);
  return rc;
}

int fcm_chan_backend_warm_get(const fcm_chan_backend *b, int *n, const double **values) {
  *n = b->sw.nwarm;
  *values = b->sw.warm;
  return SUSP_OK;
}

int fcm_chan_backend_warm_set(fcm_chan_backend *b, int n, const double *values) {
  return fcm_stresslet_ws_warm_set(b->ctx, &b->sw, n, values);
}

fcm_channel *fcm_chan_backend_channel(fcm_chan_backend *b) {
  return b->ch;
}

void fcm_chan_backend_destroy(fcm_chan_backend **bp) {
  if (!bp || !*bp) return;
  fcm_chan_backend *b = *bp;
  fcm_channel_destroy(&b->ch);
  fcm_stresslet_ws_free(&b->sw);
  fcm_lub_destroy(&b->lub);
  susp_free(&b->buf);
  susp_free(bp);
}

/* ---- the ops table (fcm_backend_channel, fcm/fcm.h) ---------------------------------- */
static int ops_setup(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                     void **data) {
  fcm_chan_backend *b = NULL;
  SUSP_CALL(ctx, fcm_chan_backend_setup(ctx, scene, opts, &b));
  *data = b;
  return SUSP_OK;
}

static int ops_mobility(void *data, const susp_state *state, const susp_loads *loads,
                        susp_motion *out) {
  return fcm_chan_backend_mobility(data, state, loads, out);
}

static int ops_write_fields(void *data, susp_output *out, long long step, double time, int stride) {
  return fcm_chan_backend_write_fields(data, out, step, time, stride);
}

/* The backend interface counts doubles; the backend counts particles (5 values each). */
static int ops_warm_get(void *data, int *n, const double **values) {
  fcm_chan_backend *b = data;
  int particles = 0;
  SUSP_CALL(b->ctx, fcm_chan_backend_warm_get(b, &particles, values));
  *n = 5 * particles;
  return SUSP_OK;
}

static int ops_warm_set(void *data, int n, const double *values) {
  fcm_chan_backend *b = data;
  SUSP_CHECK(b->ctx, n % 5 == 0, SUSP_ERR_INPUT,
             "FCM warm start holds %d values, not 5 per particle", n);
  return fcm_chan_backend_warm_set(b, n / 5, values);
}

static void ops_destroy(void **data) {
  if (!data || !*data) return;
  fcm_chan_backend *b = *data;
  fcm_chan_backend_destroy(&b);
  *data = NULL;
}

/* The table's check (before any work): the input checks, then the resolution guard
 * (fcm_resolution.c), which warns once here. */
static int ops_check(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts) {
  SUSP_CALL(ctx, fcm_chan_backend_check(ctx, scene, opts));
  fcm_resolution r;
  SUSP_CALL(ctx, fcm_resolution_check(ctx, scene, opts, 1, &r));
  return SUSP_OK;
}

static const susp_backend_ops fcm_channel_ops = {
    "fcm",
    "force coupling method: Gaussian multipoles on a Fourier-Chebyshev channel grid, rigidity "
    "by CG",
    SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION | SUSP_EFFECT_CONTACT |
        SUSP_EFFECT_WALL_CONTACT | SUSP_EFFECT_EXTERNAL_FORCE,
    ops_check,
    ops_setup,
    ops_mobility,
    ops_write_fields,
    ops_warm_get,
    ops_warm_set,
    ops_destroy,
    NULL,  /* spheres: no contact geometry */
    NULL}; /* no summary entries of its own (the shared timers and solver counts) */

const susp_backend_ops *fcm_backend_channel(void) {
  return &fcm_channel_ops;
}
