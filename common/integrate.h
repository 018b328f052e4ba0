/* Time integration of dY/dt = V (seed eq. 2.1.18) and of the orientations, with third-order
 * Adams-Bashforth (seed §2.1) started by two steps of Kutta's third-order Runge-Kutta method,
 * so the scheme is third order overall (an Euler start would leave an O(dt^2) error).
 *
 * Each step: loads (external + contact forces) -> backend mobility -> update. A failure
 * (overlap, a particle through a wall, a non-finite value, a solver that did not converge)
 * leaves the integrator at the last good state (the start of the failed step), so the caller
 * can checkpoint it and exit with code 3.
 */
#ifndef SUSP_INTEGRATE_H
#define SUSP_INTEGRATE_H

#include "backend.h"

/* State needed for a bit-exact continuation (checkpointed). */
typedef struct susp_integrator_state {
  int n;
  long step;         /* steps taken; time = time0 + (step - step0) * dt */
  long step0;        /* step at which the current step size began (0, or a restart with a new dt) */
  double time0;      /* time at step0 */
  int nhist;         /* valid history levels (0, 1, 2) */
  double *pos;       /* [n][3] positions, owned */
  double *quat;      /* [n][4] orientations, owned */
  double *hist_vel;  /* [2][n][3] V at step-1 (level 0) and step-2 (level 1), owned */
  double *hist_qdot; /* [2][n][4] dq/dt at step-1 and step-2, owned */
} susp_integrator_state;

/* Loads and velocities at the current state (after susp_integrator_evaluate, or of the state a
 * failed step started from). */
typedef struct susp_step_report {
  const double *vel;        /* [n][3] */
  const double *omega;      /* [n][3] */
  const double *force;      /* [n][3] non-hydrodynamic force used */
  const double *stresslet;  /* [n][5] or NULL */
  double contact_stress[9]; /* seed eq. 2.1.20, [3][3] */
  double contact_pressure;  /* seed eq. 2.1.21, positive for repulsion */
  int contacts;             /* pairs in contact (within rho_i + rho_j) */
  double min_gap;           /* smallest normalised pair gap seen */
  susp_solver_stats stats;
} susp_step_report;

typedef struct susp_integrator susp_integrator;

/* Create an integrator for the scene's particles with a set-up backend (borrowed; called
 * through the front end of backend.h). */
int susp_integrator_create(susp_ctx *ctx, const susp_scene *scene, susp_backend *backend,
                           susp_integrator **integ);
void susp_integrator_destroy(susp_integrator **integ);

/* Take one step (evaluating the velocities at the current state first, unless
 * susp_integrator_evaluate already did). On failure the state is the last good one. */
int susp_integrator_step(susp_integrator *integ);

/* Evaluate loads and velocities at the current state (cached until the state changes), so
 * outputs pair each configuration with its own velocities. */
int susp_integrator_evaluate(susp_integrator *integ);

double susp_integrator_time(const susp_integrator *integ);
const susp_integrator_state *susp_integrator_get_state(const susp_integrator *integ);
/* Replace the state (restart from a checkpoint); n must match. If the checkpoint was written with
 * another step size dt_saved, the multistep history is dropped (the next steps restart with RK3)
 * and time continues from the saved time. */
int susp_integrator_set_state(susp_integrator *integ, const susp_integrator_state *st,
                              double dt_saved);
const susp_step_report *susp_integrator_report(const susp_integrator *integ);

#endif
