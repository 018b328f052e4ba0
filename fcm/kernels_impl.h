/* Internals shared by the FCM solvers (the .c files in fcm/; fcm/periodic/ and fcm/channel/ use
 * them): FFT sizes and plans, the dipole tensor, the basis of symmetric traceless tensors, and the
 * rigidity constraint (stresslet PCG, one workspace layout for both solvers). Never included
 * from outside fcm/ (CMake puts fcm/ on the include path of the FCM objects only).
 *
 * Tensor storage: symmetric traceless components [5] = (11, 12, 13, 22, 23), 33 = -(11 + 22);
 * basis coordinates [5] in the orthonormal basis B1 = (e11 - e22)/sqrt2,
 * B2 = (e11 + e22 - 2 e33)/sqrt6, B3..B5 = (e_ij + e_ji)/sqrt2 for 12, 13, 23 (so that the
 * Euclidean product of coordinates is S : E). */
#ifndef SUSP_FCM_KERNELS_IMPL_H
#define SUSP_FCM_KERNELS_IMPL_H

#include <fftw3-mpi.h>
#include <stddef.h>

#include "fcm.h"

/* ---- FFT grid (fcm_kernels.c) ------------------------------------------------------- */
/* Smallest even m >= target (at least 4) whose prime factors are 2, 3, 5, 7 (sizes FFTW does
 * fastest); both solvers size their Fourier directions with it, so that the same options give
 * the same x, z grids in a box and in a channel. */
int fcm_fft_good_size(int target);

/* A real-to-complex FFTW-MPI transform pair over `rank` (2 or 3) Fourier dimensions n[rank]
 * with `howmany` interleaved values per point, in place, slabs along the first dimension and
 * the transposed Fourier layout (slabs along the second), so that a round trip costs one
 * transpose each way. */
typedef struct fcm_fft {
  ptrdiff_t alloc_local;        /* complex values allocated (howmany included) */
  ptrdiff_t n0_local, n0_start; /* real-space slab along dimension 0 */
  ptrdiff_t n1_local, n1_start; /* transposed Fourier slab along dimension 1 */
  int nlast_padded;             /* padded real length of the last dimension: 2 (n_last/2 + 1) */
  double *grid;                 /* [2 alloc_local] real, in place; FFTW-owned */
  fftw_plan fwd, bwd;           /* r2c (TRANSPOSED_OUT) and c2r (TRANSPOSED_IN) */
} fcm_fft;

/* Plan the pair (FFTW_MEASURE when measure, else FFTW_ESTIMATE) and allocate the grid.
 * SUSP_ERR_MEMORY / SUSP_ERR_SYSTEM on failure; what names the grid in the message.
 * Collective over the context's communicator. */
int fcm_fft_plan(susp_ctx *ctx, fcm_fft *f, int rank, const int *n, int howmany, int measure,
                 const char *what);
void fcm_fft_destroy(fcm_fft *f);

/* ---- tensors (fcm_kernels.c) -------------------------------------------------------- */
/* G = S + (1/2) eps . T, [3][3] row-major, from a torque T [3] and stresslet S [5] (either may be
 * NULL); shared by the periodic solver and the channel (seed eq. 2.1.8). */
void fcm_dipole_tensor(const double *T, const double *S, double G[9]);
/* Components <-> basis coordinates (the basis above). */
void fcm_sym_to_basis(const double comp[5], double c[5]);
void fcm_basis_to_sym(const double c[5], double comp[5]);

/* ---- rigidity constraint (stresslet_pcg.c) ------------------------------------------ */
/* Rate scale of the stopping test: the largest of g0 (the background strain rate) and the
 * rates |F| / (6 pi mu a^2), |T| / (8 pi mu a^3) the loads induce (force, torque [n][3] or
 * NULL; radius [n]). */
double fcm_rate_scale(int n, const double *radius, double mu, const double *force,
                      const double *torque, double g0);

/* The stresslet workspace of a solver, grown on demand (both solvers use this one layout). */
typedef struct fcm_stresslet_ws {
  int cap;      /* particles the buffers hold */
  double *x;    /* [cap][5] iterate S (basis coordinates) */
  double *r;    /* [cap][5] residual: the strain rate E + E_inf (basis coordinates) */
  double *pcg;  /* [3][cap][5] PCG vectors z, p, q */
  double *S;    /* [cap][5] stresslets as components, scratch of a pass */
  double *E;    /* [cap][5] strain rates as components, scratch of a pass */
  double *warm; /* [cap][5] the last solve's stresslets (components), kept on growth */
  int nwarm;    /* particles in warm (0: none) */
} fcm_stresslet_ws;

int fcm_stresslet_ws_reserve(susp_ctx *ctx, fcm_stresslet_ws *ws, int n);
/* Warm-start stresslets [n][5] (components). */
int fcm_stresslet_ws_warm_set(susp_ctx *ctx, fcm_stresslet_ws *ws, int n, const double *values);
size_t fcm_stresslet_ws_memory(const fcm_stresslet_ws *ws);
void fcm_stresslet_ws_free(fcm_stresslet_ws *ws);

/* One solver pass for the constraint: spread the stresslets S [n][5] (components) and, when
 * `full`, the loads and the background flow of the problem (full = 0: dipoles alone, fluid
 * and walls at rest); solve; read back the strain rate E [n][5] (components) and, when
 * full, the motion vel [n][3] and omega [n][3] (omega may be NULL). */
typedef int (*fcm_stresslet_pass_fn)(void *user, int full, const double *S, double *vel,
                                     double *omega, double *E);

typedef struct fcm_stresslet_problem {
  int n;
  const double *radius; /* [n] */
  double mu;
  double tol; /* stop when every particle's |E + E_inf| <= tol * rate_scale */
  int max_iterations;
  int warm_start;     /* start from ws->warm when it holds n particles */
  double rate_scale;  /* fcm_rate_scale of the problem; 0: nothing drives, S = 0 exactly */
  const double *Einf; /* [5] background strain not in the pass (components), or NULL */
  fcm_stresslet_pass_fn pass;
  void *user;
  const char *label; /* names the solver in the warning when CG does not converge */
} fcm_stresslet_problem;

/* Solve K S = e0 (E(S) + E_inf = 0, seed eq. 2.1.7) by PCG: E is affine in S, E = e0 - K S,
 * K symmetric positive definite in the basis coordinates; preconditioner: the inverse
 * unbounded self block (20/3) pi mu a^3 per particle (seed §6.2.1, so a single sphere
 * converges at once). One full pass first (warm start), dipole-only passes for K, and a last
 * full pass with the final stresslets (the motion, and the true residual). vel [n][3], omega
 * [n][3] (may be NULL) get that motion; the stresslets (components) are left in ws->warm
 * (ws->nwarm = n). st: iterations, reason and the final residual relative to the rate scale;
 * not converging is reported there, not as an error. Collective. */
int fcm_stresslet_solve(susp_ctx *ctx, const fcm_stresslet_problem *pb, fcm_stresslet_ws *ws,
                        double *vel, double *omega, susp_solver_stats *st);
/* q = K p = -coords(E(p)) for p, q [n][5] (basis coordinates): one dipole-only pass (fluid
 * and walls at rest, no loads). ws must hold pb->n particles. */
int fcm_stresslet_apply_K(const fcm_stresslet_problem *pb, fcm_stresslet_ws *ws, const double *p,
                          double *q);

#endif
