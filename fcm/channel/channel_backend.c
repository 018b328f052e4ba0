/* The FCM backend in a channel (fcm/channel_backend.h): grid choice, the mobility problem
 * with the rigidity constraint by PCG, warm start and grid-field output. */
#include <math.h>
#include <string.h>

#include "channel_backend.h"
#include "stresslet_pcg.h"
#include "error.h"

struct fcm_chan_backend {
  susp_ctx *ctx;
  fcm_channel *ch;
  fcm_params par;
  susp_domain dom;
  susp_flow flow;
  double mu;
  unsigned effects;
  int solved;   /* a full solve (with the flow) is in the grid */
  int cap;      /* particles the buffers below hold */
  double *cg;   /* [6][cap][5]: x, r, z, p, q (basis coordinates), E (components) */
  double *sg;   /* [cap][5] stresslet components, scratch */
  double *warm; /* [cap][5] warm-start stresslets (components) */
  int nwarm;
};

/* Smallest even m >= target whose prime factors are 2, 3, 5, 7 (the periodic solver's rule,
 * fcm_solver.c, repeated so that the two grids agree for the same options). */
static int good_size(int target) {
  for (int m = target < 4 ? 4 : target;; m++) {
    if (m % 2) continue;
    int r = m;
    for (int f = 2; f <= 7; f++)
      while (r % f == 0)
        r /= f;
    if (r == 1) return m;
  }
}

int fcm_chan_default_points(double H, double h) {
  int N = 4;
  while (0.5 * H * sin(M_PI / N) > h && N < (1 << 15))
    N += 2;
  return N + 1;
}

static double min_radius(const susp_scene *scene) {
  const susp_particles *pp = scene->particles;
  double a = INFINITY;
  for (int i = 0; pp && i < pp->n; i++)
    a = fmin(a, pp->radius[i]);
  return isfinite(a) ? a : 1.0;
}

/* Grid sizes {Nx, Ny, Nz} from the parameters (rule in channel_backend.h). */
static int grid_sizes(susp_ctx *ctx, const fcm_params *p, const susp_domain *dom, double amin,
                      int cheb, int n[3]) {
  const double h = p->grid_spacing > 0.0 ? p->grid_spacing : amin / p->points_per_radius;
  SUSP_CHECK(ctx, h > 0.0 && isfinite(h), SUSP_ERR_INPUT, "FCM grid spacing %g", h);
  for (int d = 0; d < 3; d += 2) {
    const double target = ceil(dom->length[d] / h - 1e-9);
    SUSP_CHECK(ctx, target < 1 << 15, SUSP_ERR_INPUT,
               "grid of %.0f points along %c is too large (L = %g, h = %g)", target, "xyz"[d],
               dom -> length[d], h);
    n[d] = good_size((int)target);
  }
  n[1] = cheb > 0 ? cheb : fcm_chan_default_points(dom->length[1], h);
  SUSP_CHECK(ctx, n[1] >= 5 && n[1] < 1 << 15, SUSP_ERR_INPUT,
             "fcm.chebyshev_points = %d: need at least 5 (and fewer than 32768)", n[1]);
  return SUSP_OK;
}

int fcm_chan_backend_check(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts) {
  SUSP_CHECK(ctx, scene->domain.kind == SUSP_DOMAIN_CHANNEL, SUSP_ERR_INTERNAL,
             "channel backend on a periodic box");
  const susp_flow_kind fk = scene->flow.kind;
  SUSP_CHECK(ctx, fk == SUSP_FLOW_NONE || fk == SUSP_FLOW_COUETTE || fk == SUSP_FLOW_POISEUILLE,
             SUSP_ERR_INPUT, "FCM in a channel takes no flow, couette or poiseuille");
  SUSP_CHECK(ctx, scene->viscosity > 0.0, SUSP_ERR_INPUT, "viscosity %g must be positive",
             scene->viscosity);
  fcm_params p;
  SUSP_CALL(ctx, fcm_params_from_options(ctx, opts, &p));
  SUSP_CHECK(ctx, p.grid_spacing > 0.0 || p.points_per_radius > 0.0, SUSP_ERR_INPUT,
             "fcm.grid_spacing or fcm.points_per_radius must be positive");
  const long cheb = susp_options_get_int(opts, "fcm.chebyshev_points");
  if (cheb != 0 && cheb < 5)
    return susp_options_error(opts, "fcm.chebyshev_points",
                              "%ld Chebyshev points: give 0 (automatic) or at least 5", cheb);
  int n[3];
  SUSP_CALL(ctx, grid_sizes(ctx, &p, &scene->domain, min_radius(scene), (int)cheb, n));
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
  if (!rc) rc = grid_sizes(ctx, &b->par, &b->dom, min_radius(scene), cheb, n);
  if (!rc) rc = fcm_channel_create(ctx, &b->ch);
  if (!rc) rc = fcm_channel_setup(b->ch, &b->dom, b->mu, n, b->par.fft_measure);
  if (!rc) rc = fcm_channel_set_envelope_tol(b->ch, b->par.envelope_tol);
  if (!rc) fcm_channel_set_narrow_dipoles(b->ch, 1); /* stresslet iterations: dipole support */
  if (rc) {
    fcm_chan_backend_destroy(&b);
    return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, "FCM channel setup");
  }
  susp_log_info(ctx, "fcm channel: grid %d x %d x %d (Fourier x Chebyshev x Fourier)", n[0], n[1],
                n[2]);
  *out = b;
  return SUSP_OK;
}

static int reserve(fcm_chan_backend *b, int n) {
  if (n <= b->cap) return SUSP_OK;
  susp_ctx *ctx = b->ctx;
  double *warm = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 5 * (size_t)n, sizeof(double), &warm));
  if (b->nwarm > 0) memcpy(warm, b->warm, 5 * (size_t)b->nwarm * sizeof(double));
  susp_free(&b->warm);
  b->warm = warm;
  susp_free(&b->cg);
  susp_free(&b->sg);
  SUSP_CALL(ctx, susp_calloc(ctx, 30 * (size_t)n, sizeof(double), &b->cg));
  SUSP_CALL(ctx, susp_calloc(ctx, 5 * (size_t)n, sizeof(double), &b->sg));
  b->cap = n;
  return SUSP_OK;
}

/* Orthonormal basis of symmetric traceless tensors (the same as fcm/fcm_stresslet.c):
 * B1 = (e11 - e22)/sqrt2, B2 = (e11 + e22 - 2 e33)/sqrt6, B3..B5 = (e_ij + e_ji)/sqrt2. */
static void sym_to_basis(const double t[5], double c[5]) {
  c[0] = (t[0] - t[3]) / M_SQRT2;
  c[1] = 3.0 * (t[0] + t[3]) / sqrt(6.0);
  c[2] = M_SQRT2 * t[1];
  c[3] = M_SQRT2 * t[2];
  c[4] = M_SQRT2 * t[4];
}

static void basis_to_sym(const double c[5], double t[5]) {
  const double r6 = sqrt(6.0);
  t[0] = c[0] / M_SQRT2 + c[1] / r6;
  t[3] = -c[0] / M_SQRT2 + c[1] / r6;
  t[1] = c[2] / M_SQRT2;
  t[2] = c[3] / M_SQRT2;
  t[4] = c[4] / M_SQRT2;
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

static double norm3(const double *v) {
  return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* Rate scale of the stopping test, as in fcm_stresslet.c: the background strain rate
 * |E_inf| = |s(t)| gamma / sqrt2 (Couette; the wall shear rate for Poiseuille) and the rates
 * |F| / (6 pi mu a^2), |T| / (8 pi mu a^3) the loads induce. */
static double rate_scale(const fcm_chan_backend *b, const susp_state *st, const double *F,
                         const double *T) {
  const double s = fabs(susp_flow_schedule(&b->flow, st->time));
  double g = s * susp_flow_rate_scale(&b->flow, &b->dom) / M_SQRT2;
  for (int i = 0; i < st->n; i++) {
    const double a = st->radius[i];
    if (F) g = fmax(g, norm3(F + 3 * i) / (6.0 * M_PI * b->mu * a * a));
    if (T) g = fmax(g, norm3(T + 3 * i) / (8.0 * M_PI * b->mu * a * a * a));
  }
  return g;
}

/* q = K p = -coords(E(p)) with walls at rest and no other load (dipole-only response). */
static int apply_K(fcm_chan_backend *b, const susp_state *st, const double *p, double *q) {
  const int n = st->n;
  double *E = b->cg + 25 * (size_t)b->cap;
  for (int i = 0; i < n; i++)
    basis_to_sym(p + 5 * i, b->sg + 5 * i);
  SUSP_CALL(b->ctx, chan_pass(b, st, NULL, NULL, NULL, b->sg, NULL, NULL, E));
  for (int i = 0; i < n; i++) {
    sym_to_basis(E + 5 * i, q + 5 * i);
    for (int k = 0; k < 5; k++)
      q[5 * i + k] = -q[5 * i + k];
  }
  return SUSP_OK;
}

int fcm_chan_backend_apply_K(fcm_chan_backend *b, int n, const double *pos, const double *radius,
                             const double *p, double *q) {
  SUSP_CALL(b->ctx, reserve(b, n));
  const susp_state st = {n, 0.0, pos, NULL, radius};
  return apply_K(b, &st, p, q);
}

/* Full solve with the flow and the stresslets x (coordinates): motion and residual r. */
static int full_pass(fcm_chan_backend *b, const susp_state *st, const double *F, const double *T,
                     const double *x, double *r, double *vel, double *omega) {
  const int n = st->n;
  double *E = b->cg + 25 * (size_t)b->cap;
  for (int i = 0; i < n; i++)
    basis_to_sym(x + 5 * i, b->sg + 5 * i);
  SUSP_CALL(b->ctx, chan_pass(b, st, &b->flow, F, T, b->sg, vel, omega, E));
  for (int i = 0; i < n; i++)
    sym_to_basis(E + 5 * i, r + 5 * i);
  return SUSP_OK;
}

/* K applied for the shared PCG (stresslet_pcg.c). */
typedef struct chan_op {
  fcm_chan_backend *b;
  const susp_state *st;
} chan_op;

static int chan_apply(void *user, const double *p, double *q) {
  const chan_op *op = user;
  return apply_K(op->b, op->st, p, q);
}

/* PCG on K x = e0 from x with residual r, as in the periodic solver. */
static int cg_iterate(fcm_chan_backend *b, const susp_state *st, double target, double *x,
                      double *r, susp_solver_stats *ss) {
  chan_op op = {b, st};
  const fcm_pcg_problem pcg = {st->n,  st->radius, b->mu, b->par.stresslet_max_iterations,
                               target, chan_apply, &op,   b->cg + 2 * 5 * (size_t)b->cap};
  return fcm_pcg_solve(b->ctx, &pcg, x, r, ss);
}

/* Stresslets for E = 0 (the flow's strain is in the solve itself); vel, omega from the
 * final full solve, which is also the last solve (its field is what write_fields shows). */
static int stresslet_solve(fcm_chan_backend *b, const susp_state *st, const double *F,
                           const double *T, double *vel, double *omega, susp_solver_stats *ss) {
  const int n = st->n;
  const size_t m = 5 * (size_t)n;
  double *x = b->cg, *r = b->cg + 5 * (size_t)b->cap;
  const int warm = b->par.warm_start && b->nwarm == n;
  for (int i = 0; i < n; i++) {
    if (warm)
      sym_to_basis(b->warm + 5 * i, x + 5 * i);
    else
      memset(x + 5 * i, 0, 5 * sizeof(double));
  }
  const double gamma = rate_scale(b, st, F, T);
  if (gamma == 0.0) memset(x, 0, m * sizeof(double)); /* S = 0 is exact: nothing drives */
  SUSP_CALL(b->ctx, full_pass(b, st, F, T, x, r, vel, omega));
  if (gamma > 0.0) {
    SUSP_CALL(b->ctx, cg_iterate(b, st, b->par.stresslet_tol * gamma, x, r, ss));
    if (ss->iterations > 0) {
      SUSP_CALL(b->ctx, full_pass(b, st, F, T, x, r, vel, omega));
      ss->residual = fcm_pcg_residual_max(r, n);
    }
    ss->residual /= gamma;
  } else {
    ss->reason = SUSP_SOLVER_CONVERGED;
    ss->residual = 0.0;
  }
  for (int i = 0; i < n; i++)
    basis_to_sym(x + 5 * i, b->warm + 5 * i);
  b->nwarm = n;
  if (ss->reason != SUSP_SOLVER_CONVERGED)
    susp_log_warn(b->ctx,
                  "fcm channel: stresslet CG stopped after %d iterations (reason %d), strain %.3g",
                  ss->iterations, (int)ss->reason, ss->residual);
  return SUSP_OK;
}

int fcm_chan_backend_mobility(fcm_chan_backend *b, const susp_state *st, const susp_loads *loads,
                              susp_motion *out) {
  susp_ctx *ctx = b->ctx;
  const int n = st->n;
  SUSP_CALL(ctx, reserve(b, n > 0 ? n : 1));
  const int rot = (b->effects & SUSP_EFFECT_ROTATION) != 0;
  const int str = (b->effects & SUSP_EFFECT_STRESSLET) != 0;
  const double *T = rot ? loads->torque : NULL;
  susp_solver_stats ss = out->stats;
  ss.reason = SUSP_SOLVER_NOT_RUN;
  ss.iterations = 0;
  ss.residual = 0.0;
  if (str) {
    susp_timer_start(ctx, "fcm.channel.stresslet_cg");
    const int rc = stresslet_solve(b, st, loads->force, T, out->vel, rot ? out->omega : NULL, &ss);
    susp_timer_stop(ctx, "fcm.channel.stresslet_cg");
    SUSP_CALL(ctx, rc);
    ss.total_iterations += ss.iterations;
    ss.solves++;
  } else {
    SUSP_CALL(ctx, chan_pass(b, st, &b->flow, loads->force, T, NULL, out->vel,
                             rot ? out->omega : NULL, NULL));
  }
  for (int i = 0; i < n; i++) {
    for (int k = 0; k < 3 && out->omega && !rot; k++)
      out->omega[3 * i + k] = 0.0;
    for (int k = 0; k < 5 && out->stresslet; k++)
      out->stresslet[5 * i + k] = str ? b->warm[5 * i + k] : 0.0;
  }
  out->stats = ss;
  return SUSP_OK;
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
  *n = b->nwarm;
  *values = b->warm;
  return SUSP_OK;
}

int fcm_chan_backend_warm_set(fcm_chan_backend *b, int n, const double *values) {
  SUSP_CHECK(b->ctx, n >= 0, SUSP_ERR_INPUT, "warm start with %d particles", n);
  SUSP_CALL(b->ctx, reserve(b, n > 0 ? n : 1));
  if (n > 0) memcpy(b->warm, values, 5 * (size_t)n * sizeof(double));
  b->nwarm = n;
  return SUSP_OK;
}

fcm_channel *fcm_chan_backend_channel(fcm_chan_backend *b) {
  return b->ch;
}

void fcm_chan_backend_destroy(fcm_chan_backend **bp) {
  if (!bp || !*bp) return;
  fcm_chan_backend *b = *bp;
  fcm_channel_destroy(&b->ch);
  susp_free(&b->cg);
  susp_free(&b->sg);
  susp_free(&b->warm);
  susp_free(bp);
}
