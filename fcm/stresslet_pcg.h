/* Internal to fcm/: the preconditioned CG on the stresslet coordinates shared by the periodic
 * solver (fcm_stresslet.c) and the channel backend (channel_backend.c). The operator K maps
 * stresslet coordinates [n][5] (orthonormal basis of symmetric traceless tensors) to minus the
 * envelope-averaged strain; the preconditioner is the inverse unbounded self block
 * (20/3) pi mu a^3 per particle (seed §6.2.1); the stopping test is the largest per-particle
 * Frobenius norm of the residual. */
#ifndef SUSP_FCM_STRESSLET_PCG_H
#define SUSP_FCM_STRESSLET_PCG_H

#include <stddef.h>

#include "backend.h"

/* q = K p for p, q [n][5]; user is the caller's solver. */
typedef int (*fcm_pcg_apply_fn)(void *user, const double *p, double *q);

typedef struct fcm_pcg_problem {
  int n;
  const double *radius; /* [n] */
  double mu;
  int max_iterations;
  double target; /* stop when the largest per-particle residual norm <= target */
  fcm_pcg_apply_fn apply;
  void *user;
  double *work; /* [3][n][5] scratch (z, p, q) */
} fcm_pcg_problem;

/* Largest per-particle Frobenius norm of r [n][5]. */
double fcm_pcg_residual_max(const double *r, int n);

/* PCG iterations from x with residual r (both [n][5], updated in place); the outcome is in
 * st (converged, max iterations, breakdown, diverged) — not converging is not an error. */
int fcm_pcg_solve(susp_ctx *ctx, const fcm_pcg_problem *pb, double *x, double *r,
                  susp_solver_stats *st);

#endif
