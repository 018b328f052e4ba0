/* Time integration of dY/dt = V (seed eq. 2.1.18) and of the orientations, with third-order
 * Adams-Bashforth (seed §2.1) started by two steps of Kutta's third-order Runge-Kutta method,
 * so the scheme is third order overall (an Euler start would leave an O(dt^2) error).
 *
 * Step acceptance (docs/time_stepping.md, the one mechanism for "time step too large" in every
 * backend). A sub-step of size dt_k = time.dt 2^-k gives a candidate state, which is accepted
 * only if
 *   (a) every position is finite and no particle left the domain (walls),
 *   (b) no pair moved relative to another, and no particle towards/away from a wall, by more
 *       than f max(g, g*) (f = time.max_gap_fraction; g the gap at the start of the step;
 *       g* = max(rho_i + rho_j - a_i - a_j, 0.01 abar) for a pair, max(rho_i - a_i, 0.01 a_i)
 *       for a wall: the contact shell, so a resting contact may still move by f of its shell),
 *   (c) the loads and velocities at the candidate (its mobility solve, which the next step needs
 *       anyway) evaluate: no overlap, no gap below time.min_gap, the solver converged, finite;
 * and every stage solve of the step converged. A rejected sub-step is retried with dt halved
 * and the multistep history dropped (RK3 start; no variable-step AB3). After time.grow_after
 * accepted sub-steps at one size, dt doubles (when the clock is on the doubled step's grid),
 * again with an RK3 start, until it is back at time.dt. A rejection at the floor
 * dt = time.dt 2^-time.max_halvings is an error (SUSP_ERR_STEP, exit 3) and the integrator
 * stays at the last accepted state, with its velocities.
 *
 * The clock: `step` counts whole case steps of time.dt (outputs, checkpoints and time.steps
 * refer to it), `substep` the part of the current case step done, in units of
 * time.dt 2^-SUSP_INTEGRATOR_TICK_BITS, so every time is exact and a restart is bit-identical.
 */
#ifndef SUSP_INTEGRATE_H
#define SUSP_INTEGRATE_H

#include "backend.h"

/* Sub-step clock resolution: 2^40 ticks per case step (time.max_halvings <= 40). */
enum { SUSP_INTEGRATOR_TICK_BITS = 40 };

/* State needed for a bit-exact continuation (checkpointed). */
typedef struct susp_integrator_state {
  int n;
  long step; /* whole case steps taken; time = time0 + (step - step0 + substep 2^-40) * dt */
  long long substep; /* ticks into the current case step, 0 <= substep < 2^40 */
  int level;         /* current sub-step dt = time.dt 2^-level, 0 <= level <= max_halvings */
  long since_change; /* sub-steps accepted since dt last changed */
  long accepted;     /* sub-steps accepted over the run (restarts included) */
  long rejected;     /* sub-steps rejected (and retried) over the run */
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
  const double *vel;           /* [n][3] */
  const double *omega;         /* [n][3] */
  const double *force;         /* [n][3] non-hydrodynamic force used */
  const double *stresslet;     /* [n][5] or NULL */
  const double *stresslet_lub; /* [n][5] the lubrication part of stresslet, or NULL */
  double contact_stress[9];    /* seed eq. 2.1.20, [3][3] */
  double contact_pressure;     /* seed eq. 2.1.21, positive for repulsion */
  int contacts;                /* pairs in contact (within rho_i + rho_j) */
  double min_gap;              /* smallest normalised pair gap seen */
  susp_solver_stats stats;
} susp_step_report;

typedef struct susp_integrator susp_integrator;

/* Create an integrator for the scene's particles with a set-up backend (borrowed; called
 * through the front end of backend.h). */
int susp_integrator_create(susp_ctx *ctx, const susp_scene *scene, susp_backend *backend,
                           susp_integrator **integ);
void susp_integrator_destroy(susp_integrator **integ);

/* Advance one whole case step of time.dt (one or more accepted sub-steps; the velocities at the
 * current state are evaluated first unless cached). On failure the state is the last accepted
 * one and its velocities are cached (susp_integrator_report). */
int susp_integrator_step(susp_integrator *integ);

/* Evaluate loads and velocities at the current state (cached until the state changes), so
 * outputs pair each configuration with its own velocities. */
int susp_integrator_evaluate(susp_integrator *integ);

double susp_integrator_time(const susp_integrator *integ);
const susp_integrator_state *susp_integrator_get_state(const susp_integrator *integ);
/* Replace the state (restart from a checkpoint); n must match. If the checkpoint was written with
 * another case step dt_saved, the clock is re-based at the saved time (step0 = step, substep 0,
 * level 0) and the multistep history dropped (the next steps restart with RK3). */
int susp_integrator_set_state(susp_integrator *integ, const susp_integrator_state *st,
                              double dt_saved);
const susp_step_report *susp_integrator_report(const susp_integrator *integ);

/* The current sub-step size time.dt 2^-level. */
double susp_integrator_dt(const susp_integrator *integ);

/* The backend warm start that the evaluation of the current state started from (for the
 * checkpoint: a restart evaluates the state again from it, as the uninterrupted run did).
 * *n = 0 when the backend has none or nothing was evaluated yet. */
void susp_integrator_warm_start(const susp_integrator *integ, int *n, const double **values);

/* Check that a state is a valid configuration of the scene: finite positions and orientations,
 * every particle inside the domain (not through a wall), no overlapping pair. SUSP_ERR_OVERLAP
 * or SUSP_ERR_NONFINITE naming the particle otherwise. Collective. */
int susp_integrator_verify(susp_integrator *integ, const susp_integrator_state *st);

#endif
