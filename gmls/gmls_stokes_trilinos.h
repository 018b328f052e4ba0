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

typedef struct gmls_trilinos_solver {
  susp_tri_env *env;             /* borrowed */
  susp_tri_solver_params params; /* gmls.solver.* */
  gmls_solver_scaling scaling;   /* gmls.solver.scaling (0, none, when zero-initialised) */
} gmls_trilinos_solver;

/* Solve sys (x: [nlocal], started from 0); user is a gmls_trilinos_solver. The outcome
 * (converged or not, iterations, residual) is in stats; only a failure to run is an error.
 * With scaling = rowcol the bridge solves A_s y = D_r b, A_s = D_r A D_c, to params.tol (its
 * residual relative to ||D_r b||) and x = D_c y; stats->residual is then the true relative
 * residual ||b - A x|| / ||b|| of the unscaled system, computed here. */
int gmls_linsolve_trilinos(susp_ctx *ctx, const gmls_linsys *sys, double *x, void *user,
                           gmls_solve_stats *stats);
#endif

#endif
