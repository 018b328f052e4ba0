/* FCM: the force coupling method (METHOD.md §1, §1a; seed §2.1 eqs. 2.1.1-2.1.11).
 *
 * Each particle n (radius a_n, centre Y^n) acts on the fluid with the force density
 *   f(x) = F^n Delta_M(x - Y^n) + G^n_ij d/dx_j Delta_D(x - Y^n),   G = S + (1/2) eps . T
 * with Gaussian envelopes of width sigma_M = a/sqrt(pi) and sigma_D = a/(6 sqrt(pi))^(1/3)
 * (eqs. 2.1.3-2.1.6). The Stokes problem mu lap u - grad p + f = 0, div u = 0 is solved on a
 * uniform periodic grid (FFTW r2c/c2r; FFTW-MPI slabs in x under MPI; the k = 0 mode is zero:
 * no mean velocity). Motion is read back by envelope averages (eqs. 2.1.7, 2.1.9, 2.1.10 with
 * METHOD.md's factor 1/2): V = int u Delta_M, Omega = (1/2) int (curl u) Delta_D,
 * E = int e(u) Delta_D. The rigidity constraint E + E_inf = 0 is solved for the stresslets S
 * by preconditioned CG (5 unknowns per particle in an orthonormal basis of symmetric
 * traceless tensors). Sign convention: a rigid sphere in a pure strain E carries
 * S = +(20/3) pi mu a^3 E.
 *
 * Stresslet and strain components are stored as [n][5] = (11, 12, 13, 22, 23); the 33
 * component is minus the sum of 11 and 22.
 *
 * Lifecycle: fcm_solver_create -> fcm_solver_setup (grid and FFT plans) ->
 * fcm_solver_apply / fcm_solver_mobility (many) -> fcm_solver_destroy(&s).
 * Particles are replicated on every rank; results are identical on every rank.
 */
#ifndef SUSP_FCM_H
#define SUSP_FCM_H

#include "backend.h"
#include "domain.h"
#include "options.h"

/* Numerical parameters (options fcm.*, see fcm_option_table). */
typedef struct fcm_params {
  double grid_spacing;      /* target grid spacing h; 0: min radius / points_per_radius */
  double points_per_radius; /* a_min / h when grid_spacing is 0 */
  double envelope_tol;      /* Gaussians are cut where exp(-r^2 / (2 sigma^2)) < tol */
  double stresslet_tol;     /* CG stops when every particle's strain rate < tol * rate scale */
  int stresslet_max_iterations;
  int warm_start;  /* start CG from the previous solve's stresslets */
  int fft_measure; /* FFTW_MEASURE (1) or FFTW_ESTIMATE (0) planning */
} fcm_params;

/* Defaults of every parameter (the same as the option table's). */
void fcm_params_default(fcm_params *p);
/* Read the fcm.* options. */
int fcm_params_from_options(susp_ctx *ctx, const susp_options *opts, fcm_params *p);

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

/* Envelope widths (seed eqs. 2.1.5, 2.1.6). */
double fcm_sigma_monopole(double a);
double fcm_sigma_dipole(double a);

/* The FCM backend (name "fcm") and its option table (keys fcm.*). */
const susp_backend_ops *fcm_backend(void);
const susp_opt_table *fcm_option_table(void);

#endif
