/* The FCM solver on a triply periodic box (fcm/periodic/; fcm.h for the method): uniform
 * grid, FFTW r2c/c2r (FFTW-MPI slabs in x under MPI), k = 0 mode zero (no mean velocity),
 * envelope averages for the motion and the rigidity constraint by PCG.
 *
 * Lifecycle: fcm_solver_create -> fcm_solver_setup (grid and FFT plans) ->
 * fcm_solver_apply / fcm_solver_mobility (many) -> fcm_solver_destroy(&s).
 * Particles are replicated on every rank; results are identical on every rank.
 */
#ifndef SUSP_FCM_PERIODIC_H
#define SUSP_FCM_PERIODIC_H

#include "domain.h"
#include "fcm.h"

typedef struct fcm_solver fcm_solver;

int fcm_solver_create(susp_ctx *ctx, fcm_solver **s);

/* Choose the grid (N_d = an FFT-friendly size >= L_d / h) and plan the FFTs. dom must be a
 * triply periodic box; min_radius is the smallest particle radius (sets h from
 * points_per_radius). Collective. SUSP_ERR_INPUT for a channel or bad parameters. */
int fcm_solver_setup(fcm_solver *s, const fcm_params *p, const susp_domain *dom, double viscosity,
                     double min_radius);

/* Grid points per direction and spacing after setup. */
void fcm_solver_grid(const fcm_solver *s, int n[3], double h[3]);

/* The grand mobility product, disturbance only (no background flow, no constraint):
 * given forces [n][3], torques [n][3] and stresslets [n][5] (any of them NULL = zero),
 * compute V [n][3], Omega [n][3] and the envelope-averaged strain rate E [n][5] (any output
 * may be NULL: NULL omega and strain skip the dipole integrals). pos [n][3], radius [n].
 * With the pairing <S, E> = S:E, the map (F, T, S) -> (V, Omega, -E) is symmetric and
 * positive semi-definite. Collective. */
int fcm_solver_apply(fcm_solver *s, int n, const double *pos, const double *radius,
                     const double *force, const double *torque, const double *stresslet,
                     double *vel, double *omega, double *strain);

/* A mobility problem: loads on the particles, the effects to simulate (SUSP_EFFECT_ROTATION,
 * SUSP_EFFECT_STRESSLET; other bits are ignored) and a background linear flow
 * u_inf = u0 + A x (grad_inf = A [3][3] row-major, A_ij = du_i/dx_j; NULL for none;
 * u0_inf [3] the background velocity at the origin, NULL for zero). */
typedef struct fcm_problem {
  int n;
  const double *pos;      /* [n][3] */
  const double *radius;   /* [n] */
  const double *force;    /* [n][3] force on the fluid (non-hydrodynamic force), or NULL */
  const double *torque;   /* [n][3] or NULL; used only with SUSP_EFFECT_ROTATION */
  const double *grad_inf; /* [3][3] or NULL */
  unsigned effects;
  const double *u0_inf; /* [3] or NULL (last: positional initialisers may omit it) */
} fcm_problem;

/* Solve a mobility problem: out->vel = V + u_inf(Y); out->omega = Omega + (1/2) curl u_inf
 * (zero without rotation); out->stresslet (if not NULL) = S from the rigidity constraint
 * (zero without the stresslet effect); out->stats describe the CG solve (reason
 * SUSP_SOLVER_NOT_RUN without it). Not converging is reported in stats, not as an error.
 * Collective. */
int fcm_solver_mobility(fcm_solver *s, const fcm_problem *pb, susp_motion *out);

/* Warm-start stresslets [n][5] (components as above) kept between solves. */
int fcm_solver_warm_start_get(const fcm_solver *s, int *n, const double **values);
int fcm_solver_warm_start_set(fcm_solver *s, int n, const double *values);

/* Approximate bytes held by the solver (grid and per-particle buffers). */
size_t fcm_solver_memory(const fcm_solver *s);

/* Time the bare FFTs of the solver's grid: `pairs` forward + backward transforms of the
 * three velocity components (the FFT work of one Stokes solve each). Returns seconds.
 * Collective; for benchmarks. */
double fcm_solver_time_bare_fft(fcm_solver *s, int pairs);

void fcm_solver_destroy(fcm_solver **s);

#endif
