/* The GMLS Stokes system solved through the Trilinos bridge (gmls.stokes_solver = iterative):
 * a gmls_linsolve_fn for gmls_stokes_set_solver. The env is created once per program
 * (Kokkos initialises once), the matrix and preconditioner once per solve. */
#ifndef SUSP_GMLS_STOKES_TRILINOS_H
#define SUSP_GMLS_STOKES_TRILINOS_H

#include "gmls_stokes.h"

#ifdef SUSP_HAVE_TRILINOS
#include "trilinos_bridge.h"

/* Equilibration of the system before the Krylov solve (gmls.solver.scaling). */
typedef enum gmls_solver_scaling {
  GMLS_SCALING_NONE = 0,  /* the assembled rows as they are */
  GMLS_SCALING_ROWCOL = 1 /* D_r A D_c, the inf-norm row and column scaling of LAPACK's DGEEQU,
                           * factors rounded to powers of 2 (exact in floating point) */
} gmls_solver_scaling;

/* How the rows are split over the ranks for the Krylov solve (gmls.solver.partition). */
typedef enum gmls_solver_partition {
  GMLS_PARTITION_INDEX = 0,      /* as assembled: rank r owns the points [n r / P, n (r+1) / P)
                                  * (fluid first, then walls, then body surfaces), the last rank
                                  * every body, multiplier and Hasimoto row */
  GMLS_PARTITION_COORDINATES = 1 /* the rows moved, for the solve, to a recursive coordinate
                                  * bisection of the points (each point's 4 rows together; each
                                  * body's 6 with most of its surface points; the global rows on
                                  * the last rank); the solution moved back. One rank: a no-op */
} gmls_solver_partition;

/* The ILU relative threshold rho (susp_tri_solver_params.ilu_rthresh: a_ii -> rho a_ii before
 * ILUT / RILU(k) factor) that the gmls backend uses for enriched systems (gmls.enrich != none)
 * unless the case sets gmls.solver.ilu_relative_threshold. Why: the pressure block of the GMLS
 * Stokes system is singular (the constant; the multiplier row fixes it and comes last), so the
 * last pressure pivot of an incomplete factorisation in the natural order is round-off and
 * dropping noise; with the enrichment that noise made GMRES + ILUT stagnate at residual 1 (sphere
 * in shear, N = 8, m = 3) or lose accuracy (sphere 0.05 a from a wall). rho = 1.05 is inside the
 * measured window 1.02 .. 1.15 where both converge (1.01 and 1.3 did not); unenriched systems
 * keep rho = 1 (the perturbation cost them 1-2 iterations of 17-19). docs/gmls_solvers.md, "The
 * enriched systems". */
#define GMLS_ENRICHED_ILU_RTHRESH 1.05

typedef struct gmls_trilinos_solver {
  susp_tri_env *env;             /* borrowed */
  susp_tri_solver_params params; /* gmls.solver.* */
  gmls_solver_scaling scaling;   /* gmls.solver.scaling (0, none, when zero-initialised) */
  int schur_keep_constant; /* preconditioner schur: 0 (zero-initialised, the gmls backend) moves
                            * the pressure of point 0 into the global block g, so that A has no
                            * constant-pressure null vector (needed by exact subdomain solves);
                            * 1 leaves it in A, singular, for the ILU diagonal perturbation alone
                            * (the study program's pin=0) */
  gmls_solver_partition partition; /* gmls.solver.partition (0, index, when zero-initialised) */
} gmls_trilinos_solver;

/* The Schur split of SUSP_TRI_PREC_SCHUR for local row i of sys: 1 (global block g) for the body
 * and multiplier rows and, with pin, the pressure row of point 0 (global row 3); 0 otherwise. */
int gmls_schur_global_unknown(const gmls_linsys *sys, int i, int pin);
/* The block value the bridge takes for SUSP_TRI_PREC_SCHUR (trilinos_bridge.h): 1 where
 * gmls_schur_global_unknown is 1, else 2 for a pressure row and 0 for a velocity row (the field
 * split of schur_inner = block; the other inner choices treat 0 and 2 alike). */
int gmls_schur_block(const gmls_linsys *sys, int i, int pin);

/* The rank of each point under recursive coordinate bisection onto size ranks: the points
 * xyz [n][3] are cut by a plane normal to the longest side of their bounding box into two sets
 * of n lo / size and n (size - lo) / size points (lo = size / 2 ranks on the low side), each cut
 * again the same way until one rank is left; ties along the axis are broken by the point index,
 * so every rank computes the same owner [n] without communication. 0 or SUSP_ERR_MEMORY. */
int gmls_partition_rcb(susp_ctx *ctx, int n, const double *xyz, int size, int *owner);

/* The rank that solves each row of sys under the coordinate partition on size ranks, rown
 * [nglobal]: point i's 4 rows on its gmls_partition_rcb rank, body b's 6 on the rank holding most
 * of its surface points (the lowest such rank on a tie), the global rows (multiplier, Hasimoto
 * frame) on the last rank. Needs sys->xyz (else SUSP_ERR_INPUT); no communication. */
int gmls_partition_row_owner(susp_ctx *ctx, const gmls_linsys *sys, int size, int *rown);

/* Solve sys (x: [nlocal], started from 0); user is a gmls_trilinos_solver. The outcome
 * (converged or not, iterations, residual) is in stats; only a failure to run is an error.
 * With scaling = rowcol the bridge solves A_s y = D_r b, A_s = D_r A D_c, to params.tol (its
 * residual relative to ||D_r b||) and x = D_c y; stats->residual is then the true relative
 * residual ||b - A x|| / ||b|| of the unscaled system, computed here. */
int gmls_linsolve_trilinos(susp_ctx *ctx, const gmls_linsys *sys, double *x, void *user,
                           gmls_solve_stats *stats);
#endif

#endif
