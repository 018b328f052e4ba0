#include "stresslet_pcg.h"

#include <math.h>
#include <string.h>

static double pcg_dot(const double *a, const double *b, size_t m) {
  double s = 0.0;
  for (size_t k = 0; k < m; k++)
    s += a[k] * b[k];
  return s;
}

double fcm_pcg_residual_max(const double *r, int n) {
  double m = 0.0;
  for (int i = 0; i < n; i++)
    m = fmax(m, pcg_dot(r + 5 * i, r + 5 * i, 5));
  return sqrt(m);
}

/* z = P r, P = (20/3) pi mu a^3 per particle (the inverse unbounded self block). */
static void pcg_precondition(const fcm_pcg_problem *pb, const double *r, double *z) {
  for (int i = 0; i < pb->n; i++) {
    const double a = pb->radius[i], c = 20.0 / 3.0 * M_PI * pb->mu * a * a * a;
    for (int k = 0; k < 5; k++)
      z[5 * i + k] = c * r[5 * i + k];
  }
}

int fcm_pcg_solve(susp_ctx *ctx, const fcm_pcg_problem *pb, double *x, double *r,
                  susp_solver_stats *st) {
  const size_t m = 5 * (size_t)pb->n;
  double *z = pb->work, *p = pb->work + m, *q = pb->work + 2 * m;
  st->residual = fcm_pcg_residual_max(r, pb->n);
  st->reason = SUSP_SOLVER_CONVERGED;
  if (st->residual <= pb->target) return SUSP_OK;
  pcg_precondition(pb, r, z);
  memcpy(p, z, m * sizeof(double));
  double rz = pcg_dot(r, z, m);
  st->reason = SUSP_SOLVER_MAX_ITERATIONS;
  for (int it = 1; it <= pb->max_iterations; it++) {
    SUSP_CALL(ctx, pb->apply(pb->user, p, q));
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
    st->residual = fcm_pcg_residual_max(r, pb->n);
    if (!isfinite(st->residual)) {
      st->reason = SUSP_SOLVER_DIVERGED;
      return SUSP_OK;
    }
    if (st->residual <= pb->target) {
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
