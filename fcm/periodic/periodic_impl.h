/* Periodic FCM solver internals: the solver object, the grid and the envelope kernels.
 * Private to fcm/periodic/ (only its objects have this folder on their include path). */
#ifndef SUSP_FCM_PERIODIC_IMPL_H
#define SUSP_FCM_PERIODIC_IMPL_H

#include <stddef.h>

#include "fcm_periodic.h"
#include "kernels_impl.h"

/* One axis of a particle's envelope support: the distinct (folded) grid indices the
 * truncated Gaussians touch and the 1D factors there (separable envelopes). The arrays point
 * into the solver's support cache (fcm_supports). */
typedef struct fcm_axis {
  int m;       /* number of entries */
  int *idx;    /* [m] grid index (local to the slab along x) */
  double *gm;  /* [m] monopole factor (2 pi sigma_M^2)^(-1/2) exp(-d^2 / (2 sigma_M^2)) */
  double *gd;  /* [m] dipole factor, same with sigma_D */
  double *xgd; /* [m] d * gd: the first-moment factor (d = grid point - centre) */
  int nseg;    /* contiguous runs of idx (z axis: at most 2, split at the wrap) */
  int seg_first[2], seg_len[2]; /* entry where each run starts, and its length */
} fcm_axis;

/* Every particle's supports for one mobility solve. Positions do not change inside a solve,
 * so the 1D factors (the exponentials) are computed once and reused by every pass of the
 * stresslet CG. */
typedef struct fcm_supports {
  int n;            /* particles prepared */
  int cap;          /* particles allocated */
  fcm_axis *axes;   /* [cap][2][3]: monopole (0) and dipole (1) support; axes x, y, z */
  int *order;       /* [cap] particle indices sorted by grid cell (cache locality) */
  size_t pool_cap;  /* entries allocated in the pools */
  int *idx_pool;    /* [pool_cap] */
  double *val_pool; /* [3 pool_cap]: per axis gm[P], gd[P], xgd[P] blocks */
  double *zbuf;     /* [4][3 axis_cap] z factors expanded to a grid row's layout (3
                       interleaved components), scratch of the kernels */
} fcm_supports;

/* What a kernel spreads or integrates. */
enum { FCM_MONO = 1, FCM_DIP = 2 };

struct fcm_solver {
  susp_ctx *ctx;
  fcm_params par;
  susp_domain dom;
  double mu;
  int set_up;
  int n[3];    /* grid points Nx, Ny, Nz */
  double h[3]; /* spacing L_d / N_d */
  int nzp;     /* padded z length of the real array: 2 (Nz/2 + 1) */
  /* 3D transforms, howmany = 3: real slab x in [fft.n0_start, + fft.n0_local), transposed
   * Fourier slab ky in [fft.n1_start, + fft.n1_local); fft.grid [n0_local][Ny][nzp][3] holds
   * the force, then the velocity, in place */
  fcm_fft fft;
  int axis_cap;     /* largest grid dimension: bounds every axis' entry count */
  fcm_supports sup; /* per-solve support cache */
  /* Per-particle buffers, grown on demand. */
  int cap;
  double *moments;     /* [cap][12]: V (3) and first moments M_cj (9), reduced over ranks */
  fcm_stresslet_ws sw; /* stresslet CG workspace and warm-start stresslets (kernels_impl.h) */
};

/* ---- envelope kernels (fcm_envelope.c) ---------------------------------------------- */
/* Build the support cache for n particles (pos [n][3], radius [n]): for each particle the
 * monopole and dipole supports (truncated at envelope_tol, folded onto the periodic grid, x
 * restricted to this rank's slab) and a cell ordering for locality. */
int fcm_supports_prepare(fcm_solver *s, int n, const double *pos, const double *radius);
/* The cached axes [3] of particle i; FCM_MONO in `what` selects the wider monopole support,
 * else the dipole's. axes[0].m == 0 when the particle does not touch this rank's slab. */
const fcm_axis *fcm_supports_axes(const fcm_solver *s, int i, unsigned what);
void fcm_supports_free(fcm_supports *sup);
size_t fcm_supports_memory(const fcm_supports *sup);
/* 1D support length (points) for radius a along d (monopole support). */
int fcm_support_points(const fcm_solver *s, double a, int d);
/* Add F Delta_M + G_ij d_j Delta_D to the grid over the support ax (F or G may be NULL).
 * G [3][3]. */
void fcm_spread_particle(fcm_solver *s, const fcm_axis ax[3], const double F[3], const double G[9],
                         double sigma_d);
/* Integrate, over this rank's slab and without the h^3 weight, u Delta_M (out[0..2], with
 * FCM_MONO) and u_c r_j Delta_D (out[3 + 3c + j], with FCM_DIP) over the support ax. */
void fcm_interp_particle(fcm_solver *s, const fcm_axis ax[3], unsigned what, double out[12]);

/* ---- Stokes solve (fcm_stokes.c) ---------------------------------------------------- */
int fcm_stokes_plan(fcm_solver *s);
/* Forward FFT, projection u = (I - k k / k^2) f / (mu k^2) with u(k=0) = 0, inverse FFT. */
void fcm_stokes_solve(fcm_solver *s);
void fcm_stokes_destroy(fcm_solver *s);

/* ---- whole-grid passes (fcm_solver.c) ---------------------------------------------- */
/* Zero the grid, spread every particle's loads, solve, integrate and reduce the moments
 * into s->moments. what: FCM_MONO, FCM_DIP bits of the readback; loads may be NULL. */
int fcm_solver_pass(fcm_solver *s, int n, const double *pos, const double *radius,
                    const double *force, const double *torque, const double *stresslet,
                    unsigned what);
/* Convert the reduced moments of particle i to V, Omega, E (any may be NULL). */
void fcm_moments_to_motion(const fcm_solver *s, int i, double a, double V[3], double W[3],
                           double E[5]);
int fcm_solver_reserve(fcm_solver *s, int n);

#endif
