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

#include <stdio.h>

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
  /* lubrication effect (fcm/include/lubrication.h, docs/lubrication.md) */
  double lub_cutoff;         /* pair cut-off xi_c in gap / mean radius */
  double lub_precond_cutoff; /* pairs below this gap enter the preconditioner's factor
                                (fcm_lub_params.xi_p; fcm_params_lub_precond_cutoff) */
  double lub_wall_cutoff;    /* sphere-wall cut-off in (h - a) / a */
  double lub_tol;            /* GMRES relative residual */
  int lub_max_iterations;    /* GMRES iterations per mobility solve */
  int lub_dense;             /* 1: dense direct reference solve (small n) */
  int lub_saddle;            /* 1: one GMRES over (U, Omega, S) (saddle); 0: GMRES over stresslet
                                CGs (nested) */
  int lub_warm;              /* saddle route's start and passes: FCM_LUB_WARM_* (lubrication.h) */
  int lub_hist_correct;      /* its start: the history corrected by P^-1 r (hist_correct) */
  int lub_hist_force;        /* its start: extrapolated in K u (hist_force) */
  int lub_hist_nodes;        /* its start: solves fitted (fcm_lub_params.hist_nodes) */
  int lub_hist_degree;       /* its start: polynomial degree of the fit */
  int lub_check_every;       /* lean: a check solve at least every this many */
  int lub_factor_reuse;      /* keep K's CHOLMOD analysis while the pair list is unchanged */
  int lub_check_b;           /* lean: 1: |b| on every check solve (fcm_lub_params.check_b) */
  int lub_table_nodes;       /* nodes of each size ratio's resistance table */
  int lub_series_terms;      /* twin-multipole order of the exact functions */
} fcm_params;

/* Defaults of every parameter: the fcm.* option table's (fcm/fcm_options.c, the one place). */
void fcm_params_default(fcm_params *p);
/* The targets of the fcm.* keys in fcm_params (n returned). */
int fcm_option_targets(const susp_opt_target **targets);
/* Read the fcm.* options. */
int fcm_params_from_options(susp_ctx *ctx, const susp_options *opts, fcm_params *p);
/* The checks across lubrication keys (SUSP_ERR_INPUT with the key's file and line):
 * fcm.lubrication_precond_cutoff, when set, at most fcm.lubrication_cutoff. */
int fcm_params_check_lubrication(const susp_options *opts, const fcm_params *p);
/* The preconditioner's pair cut-off in use: min(lub_precond_cutoff, lub_cutoff). */
double fcm_params_lub_precond_cutoff(const fcm_params *p);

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

/* ---- resolution guard (fcm_resolution.c; models and their sources: docs/validation.md) -------
 * For a case's settings: the grid the solvers will use, the memory and cost they need, and the
 * predicted relative error of the particle velocities from error models fitted to the measured
 * accuracy tables (compiled in). Error terms are [2]: translational V, angular Omega (in a
 * channel the stresslet column of the channel table stands for Omega). */
#define FCM_MIN_POINTS_PER_RADIUS 1.5 /* below: meaningless velocities, an input error */

typedef struct fcm_resolution {
  int channel;      /* 0: periodic box, 1: channel (n[1] = Chebyshev points) */
  long n[3];        /* grid points N_x, N_y, N_z */
  int cheb_default; /* channel: N_y of the default rule */
  int particles;    /* n */
  double points;    /* N_x N_y N_z */
  double a_over_h;  /* smallest radius / largest uniform grid spacing (after rounding) */
  double a_over_hy; /* channel: smallest radius / Chebyshev spacing at the centre */
  double err_grid[2], err_cheb[2], err_env[2], err_str[2]; /* model terms */
  double err[2];                                           /* their sums (capped at 1) */
  double predicted;          /* err[0], or max(err) with rotation: compared with
                                fcm.max_predicted_error */
  double memory;             /* bytes, all ranks together (estimate) */
  double available;          /* bytes available on this node (MemAvailable; 0 unknown) */
  double cg_iterations;      /* stresslet CG iterations of a warm-started mobility solve (model) */
  double cg_iterations_cold; /* ... and of the first solve */
  double lub_iterations;     /* lubrication GMRES iterations of a warm-started solve (model) */
  double lub_warm_fixed_passes; /* its Stokes solves besides GMRES (3; lean: 1 + 2 / check) */
  double lub_iterations_cold;   /* ... and of the first solve */
  double mobility_per_step;     /* mobility solves per timed step (RK3 start, closing evaluation) */
  double solves_per_step;       /* Stokes solves (spread, FFTs, interpolation) per timed step */
  double setup_seconds;         /* one-time work inside the first step (lubrication tables) */
  double seconds_per_step;      /* CPU seconds on one core, averaged over the case's time.steps */
} fcm_resolution;

/* The estimate for parameters p and fcm.chebyshev_points = cheb (0: default rule). Not
 * collective; SUSP_ERR_INPUT for a non-positive spacing. */
int fcm_resolution_estimate(susp_ctx *ctx, const fcm_params *p, const susp_scene *scene, int cheb,
                            fcm_resolution *r);
/* The guard, before any work (collective): SUSP_ERR_INPUT naming the option's file:line for
 * fewer than FCM_MIN_POINTS_PER_RADIUS points per radius (also across a channel), more than
 * 4 N_default + 1 Chebyshev points, or more memory than a node has; a warning (warn != 0) when
 * the predicted error is above fcm.max_predicted_error. r receives the estimate. */
int fcm_resolution_check(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts, int warn,
                         fcm_resolution *r);
/* Four lines for `susp check`: grid, memory, predicted error, cost per step. */
void fcm_resolution_print(const fcm_resolution *r, FILE *f);

#endif
