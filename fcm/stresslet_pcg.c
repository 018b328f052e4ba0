/* The rigidity constraint (seed eq. 2.1.7; METHOD.md §1), shared by the periodic solver and
 * the channel (fcm/kernels_impl.h): find the stresslets S for which the envelope-averaged
 * strain rate of every particle vanishes, E(F, T, S) + E_inf = 0.
 *
 * E is affine in S: E = e0 - K S with e0 = E(F, T, 0) + E_inf and K = J_S^T L J_S (spreading
 * J_S, the solver's Stokes operator L), symmetric positive definite in the orthonormal basis
 * of symmetric traceless tensors (in the channel up to the Clenshaw-Curtis quadrature of the
 * readback: tests/validation/test_channel_backend.c). Preconditioned CG on K S = e0; the
 * residual is the current strain rate itself, r = E(S) + E_inf. */
#include <math.h>
#include <string.h>

#include "kernels_impl.h"

static double norm3(const double *v) {
  return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

double fcm_rate_scale(int n, const double *radius, double mu, const double *force,
                      const double *torque, double g0) {
  double g = g0;
  for (int i = 0; i < n; i++) {
    const double a = radius[i];
    if (force) g = fmax(g, norm3(force + 3 * i) / (6.0 * M_PI * mu * a * a));
    if (torque) g = fmax(g, norm3(torque + 3 * i) / (8.0 * M_PI * mu * a * a * a));
  }
  return g;
}

/* ---- workspace ---------------------------------------------------------------------- */
int fcm_stresslet_ws_reserve(susp_ctx *ctx, fcm_stresslet_ws *ws, int n) {
  if (n <= ws->cap) return SUSP_OK;
  const size_t m = 5 * (size_t)n;
  double *warm = NULL, *buf = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, m, sizeof(double), &warm));
  const int rc = susp_calloc(ctx, 7 * m, sizeof(double), &buf);
  if (rc) {
    susp_free(&warm);
    return rc;
  }
  const int nwarm = ws->nwarm;
  if (nwarm > 0) memcpy(warm, ws->warm, 5 * (size_t)nwarm * sizeof(double));
  fcm_stresslet_ws_free(ws);
  ws->cap = n;
  ws->nwarm = nwarm;
  ws->warm = warm;
  ws->x = buf; /* one block [7][cap][5]: x, r, z, p, q, S, E */
  ws->r = buf + m;
  ws->pcg = buf + 2 * m;
  ws->S = buf + 5 * m;
  ws->E = buf + 6 * m;
  return SUSP_OK;
}

int fcm_stresslet_ws_warm_set(susp_ctx *ctx, fcm_stresslet_ws *ws, int n, const double *values) {
  SUSP_CHECK(ctx, n >= 0, SUSP_ERR_INPUT, "warm start with %d particles", n);
  SUSP_CALL(ctx, fcm_stresslet_ws_reserve(ctx, ws, n > 0 ? n : 1));
  if (n > 0) memcpy(ws->warm, values, 5 * (size_t)n * sizeof(double));
  ws->nwarm = n;
  return SUSP_OK;
}

size_t fcm_stresslet_ws_memory(const fcm_stresslet_ws *ws) {
  return 8 * 5 * (size_t)ws->cap * sizeof(double);
}

void fcm_stresslet_ws_free(fcm_stresslet_ws *ws) {
  susp_free(&ws->x); /* the block of x, r, pcg, S, E */
  susp_free(&ws->warm);
  memset(ws, 0, sizeof *ws);
}

/* ---- PCG ---------------------------------------------------------------------------- */
static double pcg_dot(const double *a, const double *b, size_t m) {
  double s = 0.0;
  for (size_t k = 0; k < m; k++)
    s += a[k] * b[k];
  return s;
}

/* Largest per-particle Frobenius norm of r [n][5]. */
static double residual_max(const double *r, int n) {
  double m = 0.0;
  for (int i = 0; i < n; i++)
    m = fmax(m, pcg_dot(r + 5 * i, r + 5 * i, 5));
  return sqrt(m);
}

/* z = P r, P = (20/3) pi mu a^3 per particle (the inverse unbounded self block). */
static void pcg_precondition(const fcm_stresslet_problem *pb, const double *r, double *z) {
  for (int i = 0; i < pb->n; i++) {
    const double a = pb->radius[i], c = 20.0 / 3.0 * M_PI * pb->mu * a * a * a;
    for (int k = 0; k < 5; k++)
      z[5 * i + k] = c * r[5 * i + k];
  }
}

int fcm_stresslet_apply_K(const fcm_stresslet_problem *pb, fcm_stresslet_ws *ws, const double *p,
                          double *q) {
  const int n = pb->n;
  for (int i = 0; i < n; i++)
    fcm_basis_to_sym(p + 5 * i, ws->S + 5 * i);
  const int rc = pb->pass(pb->user, 0, ws->S, NULL, NULL, ws->E);
  if (rc) return rc;
  for (int i = 0; i < n; i++) {
    fcm_sym_to_basis(ws->E + 5 * i, q + 5 * i);
    for (int k = 0; k < 5; k++)
      q[5 * i + k] = -q[5 * i + k];
  }
  return SUSP_OK;
}

/* A full pass with the stresslets x (coordinates): motion into vel, omega and the residual
 * r = coords(E + E_inf). */
static int full_pass(const fcm_stresslet_problem *pb, fcm_stresslet_ws *ws, double *vel,
                     double *omega) {
  const int n = pb->n;
  for (int i = 0; i < n; i++)
    fcm_basis_to_sym(ws->x + 5 * i, ws->S + 5 * i);
  const int rc = pb->pass(pb->user, 1, ws->S, vel, omega, ws->E);
  if (rc) return rc;
  for (int i = 0; i < n; i++) {
    double *E = ws->E + 5 * i;
    for (int k = 0; k < 5 && pb->Einf; k++)
      E[k] += pb->Einf[k];
    fcm_sym_to_basis(E, ws->r + 5 * i);
  }
  return SUSP_OK;
}

/* PCG iterations from x with residual r (updated in place) until every particle's residual
 * is at most target. */
static int pcg_iterate(susp_ctx *ctx, const fcm_stresslet_problem *pb, fcm_stresslet_ws *ws,
                       double target, susp_solver_stats *st) {
  const size_t m = 5 * (size_t)pb->n, cm = 5 * (size_t)ws->cap;
  double *x = ws->x, *r = ws->r, *z = ws->pcg, *p = ws->pcg + cm, *q = ws->pcg + 2 * cm;
  st->residual = residual_max(r, pb->n);
  st->reason = SUSP_SOLVER_CONVERGED;
  if (st->residual <= target) return SUSP_OK;
  pcg_precondition(pb, r, z);
  memcpy(p, z, m * sizeof(double));
  double rz = pcg_dot(r, z, m);
  st->reason = SUSP_SOLVER_MAX_ITERATIONS;
  for (int it = 1; it <= pb->max_iterations; it++) {
    SUSP_CALL(ctx, fcm_stresslet_apply_K(pb, ws, p, q));
    const double pq = pcg_dot(p, q, m);
    st->iterations = it;
    if (!(pq > 0.0) || !isfinite(pq)) {
      st->reason = SUSP_SOLVER_BREAKDOWN;
      return SUSP_OK;
    }
    const double alpha = rz / pq;
    for (size_t k = 0; k < m; k++) {
      x[k] += alpha * p[k];
      r[k] -= alpha * q[k];
    }
    st->residual = residual_max(r, pb->n);
    if (!isfinite(st->residual)) {
      st->reason = SUSP_SOLVER_DIVERGED;
      return SUSP_OK;
    }
    if (st->residual <= target) {
      st->reason = SUSP_SOLVER_CONVERGED;
      return SUSP_OK;
    }
    pcg_precondition(pb, r, z);
    const double rz_new = pcg_dot(r, z, m), beta = rz_new / rz;
    rz = rz_new;
    for (size_t k = 0; k < m; k++)
      p[k] = z[k] + beta * p[k];
  }
  return SUSP_OK;
}

int fcm_stresslet_solve(susp_ctx *ctx, const fcm_stresslet_problem *pb, fcm_stresslet_ws *ws,
                        double *vel, double *omega, susp_solver_stats *st) {
  const int n = pb->n;
  SUSP_CALL(ctx, fcm_stresslet_ws_reserve(ctx, ws, n > 0 ? n : 1));
  const int warm = pb->warm_start && ws->nwarm == n;
  for (int i = 0; i < n; i++) {
    if (warm)
      fcm_sym_to_basis(ws->warm + 5 * i, ws->x + 5 * i);
    else
      memset(ws->x + 5 * i, 0, 5 * sizeof(double));
  }
  const double gamma = pb->rate_scale;
  if (gamma == 0.0) /* no loads, no flow: S = 0 solves the constraint exactly */
    memset(ws->x, 0, 5 * (size_t)n * sizeof(double));
  SUSP_CALL(ctx, full_pass(pb, ws, vel, omega));
  if (gamma > 0.0) {
    SUSP_CALL(ctx, pcg_iterate(ctx, pb, ws, pb->tol * gamma, st));
    /* Motion with the final stresslets; the residual becomes the true one. */
    if (st->iterations > 0) {
      SUSP_CALL(ctx, full_pass(pb, ws, vel, omega));
      st->residual = residual_max(ws->r, n);
    }
    st->residual /= gamma; /* reported relative to the rate scale */
  } else {
    st->reason = SUSP_SOLVER_CONVERGED;
    st->residual = 0.0;
  }
  for (int i = 0; i < n; i++)
    fcm_basis_to_sym(ws->x + 5 * i, ws->warm + 5 * i);
  ws->nwarm = n;
  if (st->reason != SUSP_SOLVER_CONVERGED)
    susp_log_warn(ctx, "%s: stresslet CG stopped after %d iterations (reason %d), strain %.3g",
                  pb->label, st->iterations, (int)st->reason, st->residual);
  return SUSP_OK;
}
