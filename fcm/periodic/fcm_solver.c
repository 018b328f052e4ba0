/* The FCM solver object: grid choice, whole-grid passes (spread, solve, integrate, reduce),
 * the grand mobility product and the mobility problem with the rigidity constraint. */
#include <math.h>
#include <string.h>

#include "periodic_impl.h"

int fcm_solver_create(susp_ctx *ctx, fcm_solver **out) {
  fcm_solver *s = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *s, &s));
  s->ctx = ctx;
  fcm_params_default(&s->par);
  *out = s;
  return SUSP_OK;
}

static int check_params(susp_ctx *ctx, const fcm_params *p, const susp_domain *dom, double mu,
                        double amin) {
  SUSP_CHECK(
      ctx, dom->kind == SUSP_DOMAIN_PERIODIC, SUSP_ERR_INPUT,
      "the periodic FCM solver handles triply periodic boxes only (fcm/channel/ solves channels)");
  SUSP_CHECK(ctx, mu > 0.0 && isfinite(mu), SUSP_ERR_INPUT, "viscosity %g must be positive", mu);
  SUSP_CHECK(ctx, amin > 0.0 && isfinite(amin), SUSP_ERR_INPUT,
             "smallest radius %g must be positive", amin);
  SUSP_CHECK(ctx, p->grid_spacing >= 0.0 && (p->grid_spacing > 0.0 || p->points_per_radius > 0.0),
             SUSP_ERR_INPUT, "fcm.grid_spacing (%g) or fcm.points_per_radius (%g) must be positive",
             p->grid_spacing, p->points_per_radius);
  SUSP_CHECK(ctx, p->envelope_tol > 0.0 && p->envelope_tol < 1.0, SUSP_ERR_INPUT,
             "fcm.envelope_tol = %g must lie in (0, 1)", p->envelope_tol);
  SUSP_CHECK(ctx, p->stresslet_tol > 0.0 && p->stresslet_max_iterations >= 1, SUSP_ERR_INPUT,
             "fcm.stresslet_tol (%g) and fcm.stresslet_max_iterations (%d) must be positive",
             p->stresslet_tol, p->stresslet_max_iterations);
  return SUSP_OK;
}

int fcm_solver_setup(fcm_solver *s, const fcm_params *p, const susp_domain *dom, double viscosity,
                     double min_radius) {
  susp_ctx *ctx = s->ctx;
  SUSP_CHECK(ctx, !s->set_up, SUSP_ERR_INTERNAL, "fcm_solver_setup called twice");
  SUSP_CALL(ctx, check_params(ctx, p, dom, viscosity, min_radius));
  s->par = *p;
  s->dom = *dom;
  s->mu = viscosity;
  const double h = p->grid_spacing > 0.0 ? p->grid_spacing : min_radius / p->points_per_radius;
  for (int d = 0; d < 3; d++) {
    const double target = ceil(dom->length[d] / h - 1e-9);
    SUSP_CHECK(ctx, target < 1 << 15, SUSP_ERR_INPUT,
               "grid of %.0f points along %c is too large (L = %g, h = %g)", target, "xyz"[d],
               dom -> length[d], h);
    s->n[d] = fcm_fft_good_size((int)target);
    s->h[d] = dom->length[d] / s->n[d];
  }
  SUSP_CALL(ctx, fcm_stokes_plan(s));
  int cap = s->n[0] > s->n[1] ? s->n[0] : s->n[1];
  cap = cap > s->n[2] ? cap : s->n[2];
  s->axis_cap = cap;
  s->set_up = 1;
  susp_log_debug(ctx, "fcm: grid %d x %d x %d, h = (%g, %g, %g), support %d points (a = %g)",
                 s->n[0], s->n[1], s->n[2], s->h[0], s->h[1], s->h[2],
                 fcm_support_points(s, min_radius, 0), min_radius);
  return SUSP_OK;
}

void fcm_solver_grid(const fcm_solver *s, int n[3], double h[3]) {
  for (int d = 0; d < 3; d++) {
    if (n) n[d] = s->n[d];
    if (h) h[d] = s->h[d];
  }
}

int fcm_solver_reserve(fcm_solver *s, int n) {
  susp_ctx *ctx = s->ctx;
  SUSP_CALL(ctx, fcm_stresslet_ws_reserve(ctx, &s->sw, n));
  if (n <= s->cap) return SUSP_OK;
  susp_free(&s->moments);
  SUSP_CALL(ctx, susp_calloc(ctx, 12 * (size_t)n, sizeof(double), &s->moments));
  s->cap = n;
  return SUSP_OK;
}

static int check_particles(fcm_solver *s, int n, const double *pos, const double *radius) {
  susp_ctx *ctx = s->ctx;
  SUSP_CHECK(ctx, s->set_up, SUSP_ERR_INTERNAL, "FCM solver used before setup");
  SUSP_CHECK(ctx, n >= 0 && (n == 0 || (pos && radius)), SUSP_ERR_INTERNAL,
             "FCM solve with %d particles and missing positions or radii", n);
  for (int i = 0; i < n; i++) {
    SUSP_CHECK(ctx, radius[i] > 0.0 && isfinite(radius[i]), SUSP_ERR_INPUT,
               "particle %d has radius %g", i, radius[i]);
    SUSP_CHECK(ctx, isfinite(pos[3 * i]) && isfinite(pos[3 * i + 1]) && isfinite(pos[3 * i + 2]),
               SUSP_ERR_NONFINITE, "particle %d has a non-finite position", i);
  }
  return SUSP_OK;
}

/* Particles in the support cache's cell order (locality; the order is deterministic and the
 * same on every rank, so each grid point sums its contributions in the same order). */
static void spread_all(fcm_solver *s, int n, const double *radius, const double *force,
                       const double *torque, const double *stresslet) {
  susp_timer_start(s->ctx, "fcm.spread");
  memset(s->fft.grid, 0,
         sizeof(double) * 2 * (size_t)(s->fft.alloc_local > 0 ? s->fft.alloc_local : 1));
  for (int o = 0; o < n; o++) {
    const int i = s->sup.order[o];
    const double *F = force ? force + 3 * i : NULL;
    const double *T = torque ? torque + 3 * i : NULL, *S = stresslet ? stresslet + 5 * i : NULL;
    if (!F && !T && !S) continue;
    const fcm_axis *ax = fcm_supports_axes(s, i, F ? FCM_MONO : FCM_DIP);
    if (ax[0].m == 0) continue;
    double G[9];
    fcm_dipole_tensor(T, S, G);
    fcm_spread_particle(s, ax, F, (T || S) ? G : NULL, fcm_sigma_dipole(radius[i]));
  }
  susp_timer_stop(s->ctx, "fcm.spread");
}

/* pos and radius must be those the support cache was prepared with (fcm_supports_prepare);
 * they are passed for the checks and the envelope widths. */
int fcm_solver_pass(fcm_solver *s, int n, const double *pos, const double *radius,
                    const double *force, const double *torque, const double *stresslet,
                    unsigned what) {
  susp_ctx *ctx = s->ctx;
  SUSP_CHECK(ctx, s->sup.n == n && (n == 0 || pos), SUSP_ERR_INTERNAL,
             "FCM pass over %d particles with %d prepared supports", n, s->sup.n);
  SUSP_CALL(ctx, fcm_solver_reserve(s, n));
  spread_all(s, n, radius, force, torque, stresslet);
  fcm_stokes_solve(s);
  susp_timer_start(ctx, "fcm.interpolate");
  memset(s->moments, 0, sizeof(double) * 12 * (size_t)(n > 0 ? n : 1));
  for (int o = 0; o < n; o++) {
    const int i = s->sup.order[o];
    const fcm_axis *ax = fcm_supports_axes(s, i, what);
    if (ax[0].m == 0) continue;
    fcm_interp_particle(s, ax, what, s->moments + 12 * i);
  }
  /* The one reduction of the solve: each rank integrated over its own slab. */
  const int rc = n > 0 ? MPI_Allreduce(MPI_IN_PLACE, s->moments, 12 * n, MPI_DOUBLE, MPI_SUM,
                                       susp_ctx_comm(ctx))
                       : MPI_SUCCESS;
  susp_timer_stop(ctx, "fcm.interpolate");
  SUSP_CALL_MPI(ctx, rc);
  return SUSP_OK;
}

/* Quadrature weight h^3 applied; with M_cj = int u_c r_j Delta_D:
 * Omega_i = (1/2) eps_ijk int d_j u_k Delta_D = eps_ijk M_kj / (2 sigma_D^2),
 * E_ij = (M_ij + M_ji) / (2 sigma_D^2)   (integration by parts, d_j Delta = -r_j Delta / s^2). */
void fcm_moments_to_motion(const fcm_solver *s, int i, double a, double V[3], double W[3],
                           double E[5]) {
  const double w = s->h[0] * s->h[1] * s->h[2];
  const double *mo = s->moments + 12 * i;
  const double sd = fcm_sigma_dipole(a), c = w / (2.0 * sd * sd);
  const double *M = mo + 3;
  if (V)
    for (int k = 0; k < 3; k++)
      V[k] = w * mo[k];
  if (W) {
    W[0] = c * (M[7] - M[5]);
    W[1] = c * (M[2] - M[6]);
    W[2] = c * (M[3] - M[1]);
  }
  if (E) { /* deviatoric part: the grid's trace (aliasing level) is dropped so that S : E
              pairs exactly with the traceless stresslets (keeps the operator symmetric) */
    const double tr = c * 2.0 * (M[0] + M[4] + M[8]) / 3.0;
    E[0] = c * 2.0 * M[0] - tr;
    E[1] = c * (M[1] + M[3]);
    E[2] = c * (M[2] + M[6]);
    E[3] = c * 2.0 * M[4] - tr;
    E[4] = c * (M[5] + M[7]);
  }
}

/* fcm_solver_apply on supports already prepared for these particles. */
static int apply_prepared(fcm_solver *s, int n, const double *pos, const double *radius,
                          const double *force, const double *torque, const double *stresslet,
                          double *vel, double *omega, double *strain) {
  const unsigned what = FCM_MONO | ((omega || strain) ? FCM_DIP : 0u);
  SUSP_CALL(s->ctx, fcm_solver_pass(s, n, pos, radius, force, torque, stresslet, what));
  for (int i = 0; i < n; i++)
    fcm_moments_to_motion(s, i, radius[i], vel ? vel + 3 * i : NULL, omega ? omega + 3 * i : NULL,
                          strain ? strain + 5 * i : NULL);
  return SUSP_OK;
}

int fcm_solver_apply(fcm_solver *s, int n, const double *pos, const double *radius,
                     const double *force, const double *torque, const double *stresslet,
                     double *vel, double *omega, double *strain) {
  susp_ctx *ctx = s->ctx;
  SUSP_CALL(ctx, check_particles(s, n, pos, radius));
  SUSP_CALL(ctx, fcm_supports_prepare(s, n, pos, radius));
  return apply_prepared(s, n, pos, radius, force, torque, stresslet, vel, omega, strain);
}

/* Background linear flow u_inf = A x: velocity at the centres, (1/2) vorticity, strain
 * (symmetric, traceless part of A) as components. */
static void background_parts(const double *A, double W[3], double E[5]) {
  W[0] = 0.5 * (A[7] - A[5]);
  W[1] = 0.5 * (A[2] - A[6]);
  W[2] = 0.5 * (A[3] - A[1]);
  const double tr = (A[0] + A[4] + A[8]) / 3.0;
  E[0] = A[0] - tr;
  E[1] = 0.5 * (A[1] + A[3]);
  E[2] = 0.5 * (A[2] + A[6]);
  E[3] = A[4] - tr;
  E[4] = 0.5 * (A[5] + A[7]);
}

/* The rigidity constraint (seed eq. 2.1.7; METHOD.md §1) by the shared PCG
 * (fcm/stresslet_pcg.c) with this solver's pass: K = J_S^T L J_S with the periodic Stokes
 * operator L is symmetric positive definite in the basis coordinates. Dipole-only passes use
 * the (smaller) dipole envelope's supports. */
typedef struct periodic_pass {
  fcm_solver *s;
  const fcm_problem *pb;
  const double *force, *torque;
} periodic_pass;

/* The pass of fcm_stresslet_pass_fn on the support cache prepared for pb's particles. */
static int pass(void *user, int full, const double *S, double *vel, double *omega, double *E) {
  const periodic_pass *op = user;
  fcm_solver *s = op->s;
  const fcm_problem *pb = op->pb;
  const int n = pb->n;
  SUSP_CALL(s->ctx,
            fcm_solver_pass(s, n, pb->pos, pb->radius, full ? op->force : NULL,
                            full ? op->torque : NULL, S, full ? FCM_MONO | FCM_DIP : FCM_DIP));
  for (int i = 0; i < n; i++)
    fcm_moments_to_motion(s, i, pb->radius[i], vel ? vel + 3 * i : NULL,
                          omega ? omega + 3 * i : NULL, E + 5 * i);
  return SUSP_OK;
}

static int solver_stresslets(fcm_solver *s, const fcm_problem *pb, const double *force,
                             const double *torque, const double Einf[5], double *vel, double *omega,
                             susp_solver_stats *st) {
  double c[5];
  fcm_sym_to_basis(Einf, c);
  double e2 = 0.0;
  for (int k = 0; k < 5; k++)
    e2 += c[k] * c[k];
  periodic_pass op = {s, pb, force, torque};
  const fcm_stresslet_problem sp = {
      pb->n,
      pb->radius,
      s->mu,
      s->par.stresslet_tol,
      s->par.stresslet_max_iterations,
      s->par.warm_start,
      fcm_rate_scale(pb->n, pb->radius, s->mu, force, torque, sqrt(e2)), /* |E_inf| */
      Einf,
      pass,
      &op,
      "fcm"};
  susp_timer_start(s->ctx, "fcm.stresslet_cg");
  const int rc = fcm_stresslet_solve(s->ctx, &sp, &s->sw, vel, omega, st);
  susp_timer_stop(s->ctx, "fcm.stresslet_cg");
  return rc;
}

int fcm_solver_mobility(fcm_solver *s, const fcm_problem *pb, susp_motion *out) {
  susp_ctx *ctx = s->ctx;
  const int n = pb->n;
  SUSP_CALL(ctx, check_particles(s, n, pb->pos, pb->radius));
  SUSP_CALL(ctx, fcm_solver_reserve(s, n));
  SUSP_CALL(ctx, fcm_supports_prepare(s, n, pb->pos, pb->radius));
  const int rot = (pb->effects & SUSP_EFFECT_ROTATION) != 0;
  const int str = (pb->effects & SUSP_EFFECT_STRESSLET) != 0;
  const double *torque = rot ? pb->torque : NULL;
  double Winf[3] = {0, 0, 0}, Einf[5] = {0, 0, 0, 0, 0};
  if (pb->grad_inf) background_parts(pb->grad_inf, Winf, Einf);
  susp_solver_stats st = out->stats;
  st.reason = SUSP_SOLVER_NOT_RUN;
  st.iterations = 0;
  st.residual = 0.0;
  if (str) {
    SUSP_CALL(ctx, solver_stresslets(s, pb, pb->force, torque, Einf, out->vel, out->omega, &st));
    st.total_iterations += st.iterations;
    st.solves++;
  } else {
    SUSP_CALL(ctx, apply_prepared(s, n, pb->pos, pb->radius, pb->force, torque, NULL, out->vel,
                                  rot ? out->omega : NULL, NULL));
    st.solves++; /* one direct Stokes solve (no iterations) */
  }
  for (int i = 0; i < n; i++) {
    const double *Y = pb->pos + 3 * i, *A = pb->grad_inf;
    for (int k = 0; k < 3 && A; k++)
      out->vel[3 * i + k] += (pb->u0_inf ? pb->u0_inf[k] : 0.0) + A[3 * k] * Y[0] +
                             A[3 * k + 1] * Y[1] + A[3 * k + 2] * Y[2];
    for (int k = 0; k < 3 && out->omega; k++)
      out->omega[3 * i + k] = rot ? out->omega[3 * i + k] + Winf[k] : 0.0;
    for (int k = 0; k < 5 && out->stresslet; k++)
      out->stresslet[5 * i + k] = str ? s->sw.warm[5 * i + k] : 0.0;
  }
  out->stats = st;
  return SUSP_OK;
}

int fcm_solver_warm_start_get(const fcm_solver *s, int *n, const double **values) {
  *n = s->sw.nwarm;
  *values = s->sw.warm;
  return SUSP_OK;
}

int fcm_solver_warm_start_set(fcm_solver *s, int n, const double *values) {
  return fcm_stresslet_ws_warm_set(s->ctx, &s->sw, n, values);
}

size_t fcm_solver_memory(const fcm_solver *s) {
  size_t bytes = sizeof *s;
  bytes += 2 * sizeof(double) * (size_t)(s->fft.alloc_local > 0 ? s->fft.alloc_local : 0);
  bytes += 12 * (size_t)s->axis_cap * sizeof(double) + fcm_supports_memory(&s->sup);
  bytes += (size_t)s->cap * sizeof(double) * 12 + fcm_stresslet_ws_memory(&s->sw);
  return bytes;
}

void fcm_solver_destroy(fcm_solver **s) {
  if (!s || !*s) return;
  fcm_solver *p = *s;
  fcm_stokes_destroy(p);
  fcm_supports_free(&p->sup);
  susp_free(&p->moments);
  fcm_stresslet_ws_free(&p->sw);
  susp_free(s);
}
