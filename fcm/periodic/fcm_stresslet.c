/* The rigidity constraint in the periodic box (seed eq. 2.1.7; METHOD.md §1): the shared PCG
 * (fcm/stresslet_pcg.c) with this solver's pass. K = J_S^T L J_S with the periodic Stokes
 * operator L is symmetric positive definite in the basis coordinates. Dipole-only passes
 * use the (smaller) dipole envelope's supports. */
#include <math.h>

#include "periodic_impl.h"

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

int fcm_solver_stresslets(fcm_solver *s, const fcm_problem *pb, const double *force,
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
