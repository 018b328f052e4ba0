/* The rigidity constraint (seed eq. 2.1.7; METHOD.md §1): find the stresslets S for which the
 * envelope-averaged strain rate of every particle vanishes, E(F, T, S) + E_inf = 0.
 *
 * E is affine in S: E = e0 - K S with e0 = E(F, T, 0) + E_inf and K = J_S^T L J_S (spreading
 * J_S, periodic Stokes operator L), symmetric positive definite in an orthonormal basis of
 * symmetric traceless tensors. Preconditioned CG on K S = e0; the residual is the current
 * strain rate itself, r = E(S) + E_inf. Preconditioner: the inverse of K's self block in an
 * unbounded fluid, (20/3) pi mu a^3 per particle (so a single sphere converges at once). */
#include <math.h>
#include <string.h>

#include "fcm_impl.h"
#include "stresslet_pcg.h"

/* Basis B1 = (e11 - e22)/sqrt2, B2 = (e11 + e22 - 2 e33)/sqrt6, B3..B5 = (e_ij + e_ji)/sqrt2
 * for 12, 13, 23; coordinates c_a = T : B_a with T33 = -(T11 + T22). */
void fcm_sym_to_basis(const double t[5], double c[5]) {
  c[0] = (t[0] - t[3]) / M_SQRT2;
  c[1] = 3.0 * (t[0] + t[3]) / sqrt(6.0);
  c[2] = M_SQRT2 * t[1];
  c[3] = M_SQRT2 * t[2];
  c[4] = M_SQRT2 * t[4];
}

void fcm_basis_to_sym(const double c[5], double t[5]) {
  const double r6 = sqrt(6.0);
  t[0] = c[0] / M_SQRT2 + c[1] / r6;
  t[3] = -c[0] / M_SQRT2 + c[1] / r6;
  t[1] = c[2] / M_SQRT2;
  t[2] = c[3] / M_SQRT2;
  t[4] = c[4] / M_SQRT2;
}

static double norm3(const double *v) {
  return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}
static double norm5(const double *v) {
  double s = 0.0;
  for (int k = 0; k < 5; k++)
    s += v[k] * v[k];
  return s;
}

/* Rate scale for the stopping test: the largest of |E_inf|, |F| / (6 pi mu a^2) and
 * |T| / (8 pi mu a^3) over the particles (the strain rates the loads or the flow induce). */
static double rate_scale(const fcm_solver *s, const fcm_problem *pb, const double *force,
                         const double *torque, const double Einf[5]) {
  double c[5];
  fcm_sym_to_basis(Einf, c);
  double g = sqrt(norm5(c));
  for (int i = 0; i < pb->n; i++) {
    const double a = pb->radius[i];
    if (force) g = fmax(g, norm3(force + 3 * i) / (6.0 * M_PI * s->mu * a * a));
    if (torque) g = fmax(g, norm3(torque + 3 * i) / (8.0 * M_PI * s->mu * a * a * a));
  }
  return g;
}

/* One application of K to the direction p (basis coordinates): q = K p = -coords(E(p)).
 * Dipole-only pass: the supports are the (smaller) dipole envelope's. */
static int apply_K(fcm_solver *s, const fcm_problem *pb, const double *p, double *q) {
  const int n = pb->n;
  for (int i = 0; i < n; i++)
    fcm_basis_to_sym(p + 5 * i, s->stresslet_g + 5 * i);
  SUSP_CALL(s->ctx,
            fcm_solver_pass(s, n, pb->pos, pb->radius, NULL, NULL, s->stresslet_g, FCM_DIP));
  for (int i = 0; i < n; i++) {
    double E[5];
    fcm_moments_to_motion(s, i, pb->radius[i], NULL, NULL, E);
    fcm_sym_to_basis(E, q + 5 * i);
    for (int k = 0; k < 5; k++)
      q[5 * i + k] = -q[5 * i + k];
  }
  return SUSP_OK;
}

/* A full pass with the stresslets x (coordinates): motion into vel, omega (omega may be
 * NULL) and the strain residual r = E + E_inf. Used first (warm start) and last (the motion
 * with the converged stresslets, and the true final residual). */
static int full_pass(fcm_solver *s, const fcm_problem *pb, const double *force,
                     const double *torque, const double Einf[5], const double *x, double *r,
                     double *vel, double *omega) {
  const int n = pb->n;
  for (int i = 0; i < n; i++)
    fcm_basis_to_sym(x + 5 * i, s->stresslet_g + 5 * i);
  SUSP_CALL(s->ctx, fcm_solver_pass(s, n, pb->pos, pb->radius, force, torque, s->stresslet_g,
                                    FCM_MONO | FCM_DIP));
  for (int i = 0; i < n; i++) {
    double E[5];
    fcm_moments_to_motion(s, i, pb->radius[i], vel + 3 * i, omega ? omega + 3 * i : NULL, E);
    for (int k = 0; k < 5; k++)
      E[k] += Einf[k];
    fcm_sym_to_basis(E, r + 5 * i);
  }
  return SUSP_OK;
}

/* K applied for the shared PCG (stresslet_pcg.c). */
typedef struct stresslet_op {
  fcm_solver *s;
  const fcm_problem *pb;
} stresslet_op;

static int stresslet_apply(void *user, const double *p, double *q) {
  const stresslet_op *op = user;
  return apply_K(op->s, op->pb, p, q);
}

static int cg_iterate(fcm_solver *s, const fcm_problem *pb, double target, double *x, double *r,
                      susp_solver_stats *st) {
  stresslet_op op = {s, pb};
  const fcm_pcg_problem pcg = {pb->n,  pb->radius,      s->mu, s->par.stresslet_max_iterations,
                               target, stresslet_apply, &op,   s->cg + 2 * 5 * (size_t)pb->n};
  return fcm_pcg_solve(s->ctx, &pcg, x, r, st);
}

int fcm_stresslet_solve(fcm_solver *s, const fcm_problem *pb, const double *force,
                        const double *torque, const double Einf[5], double *vel, double *omega,
                        double *stresslet, susp_solver_stats *st) {
  susp_ctx *ctx = s->ctx;
  const int n = pb->n;
  const size_t m = 5 * (size_t)n;
  double *x = s->cg, *r = s->cg + m;
  susp_timer_start(ctx, "fcm.stresslet_cg");
  const int warm = s->par.warm_start && s->nwarm == n;
  for (int i = 0; i < n; i++) {
    if (warm)
      fcm_sym_to_basis(s->warm + 5 * i, x + 5 * i);
    else
      for (int k = 0; k < 5; k++)
        x[5 * i + k] = 0.0;
  }
  const double gamma = rate_scale(s, pb, force, torque, Einf);
  int rc = SUSP_OK;
  if (gamma == 0.0) { /* no loads, no flow: S = 0 solves the constraint exactly */
    memset(x, 0, sizeof(double) * m);
    memset(vel, 0, sizeof(double) * 3 * (size_t)n);
    if (omega) memset(omega, 0, sizeof(double) * 3 * (size_t)n);
    st->reason = SUSP_SOLVER_CONVERGED;
  } else {
    rc = full_pass(s, pb, force, torque, Einf, x, r, vel, omega);
    if (!rc) rc = cg_iterate(s, pb, s->par.stresslet_tol * gamma, x, r, st);
    /* Motion with the final stresslets; the residual becomes the true one. */
    if (!rc && st->iterations > 0) {
      rc = full_pass(s, pb, force, torque, Einf, x, r, vel, omega);
      st->residual = fcm_pcg_residual_max(r, n);
    }
    st->residual /= gamma; /* reported relative to the rate scale */
  }
  susp_timer_stop(ctx, "fcm.stresslet_cg");
  SUSP_CALL(ctx, rc);
  for (int i = 0; i < n; i++)
    fcm_basis_to_sym(x + 5 * i, stresslet + 5 * i);
  memcpy(s->warm, stresslet, sizeof(double) * m);
  s->nwarm = n;
  if (st->reason != SUSP_SOLVER_CONVERGED)
    susp_log_warn(ctx, "fcm: stresslet CG stopped after %d iterations (reason %d), strain %.3g",
                  st->iterations, (int)st->reason, st->residual);
  return SUSP_OK;
}
