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
 * Particles are replicated on every rank; results are identical on every rank.
 *
 * Layout (docs/architecture.md): this header is what the rest of the program sees of FCM
 * (options, the two backends); fcm_periodic.h is the periodic box solver (fcm/periodic/),
 * channel.h the channel solver (fcm/channel/), resistance.h the two-sphere resistance
 * functions (fcm/lubrication/). Shared kernels live in fcm/ itself (kernels_impl.h).
 */
#ifndef SUSP_FCM_H
#define SUSP_FCM_H

#include "backend.h"
#include "options.h"

/* Numerical parameters (options fcm.*, see fcm_option_table), shared by both solvers. */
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

/* Envelope widths (seed eqs. 2.1.5, 2.1.6). */
double fcm_sigma_monopole(double a);
double fcm_sigma_dipole(double a);

/* The FCM backends, both named "fcm" (the user writes scene.backend = fcm; the domain picks
 * the table): the triply periodic box (fcm/periodic/fcm_backend.c) and the channel
 * (fcm/channel/channel_backend.c). Each refuses the other's domain (SUSP_ERR_INPUT). */
const susp_backend_ops *fcm_backend_periodic(void);
const susp_backend_ops *fcm_backend_channel(void);
/* The option table (keys fcm.*) both backends read. */
const susp_opt_table *fcm_option_table(void);

#endif
