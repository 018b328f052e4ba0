/* The GMLS Stokes system solved through the Trilinos bridge (gmls.stokes_solver = iterative):
 * a gmls_linsolve_fn for gmls_stokes_set_solver. The env is created once per program
 * (Kokkos initialises once), the matrix and preconditioner once per solve. */
#ifndef SUSP_GMLS_STOKES_TRILINOS_H
#define SUSP_GMLS_STOKES_TRILINOS_H

#include "gmls_stokes.h"

#ifdef SUSP_HAVE_TRILINOS
#include "trilinos_bridge.h"

typedef struct gmls_trilinos_solver {
  susp_tri_env *env;             /* borrowed */
  susp_tri_solver_params params; /* gmls.solver.* */
} gmls_trilinos_solver;

/* Solve sys (x: [nlocal], started from 0); user is a gmls_trilinos_solver. The outcome
 * (converged or not, iterations, residual) is in stats; only a failure to run is an error. */
int gmls_linsolve_trilinos(susp_ctx *ctx, const gmls_linsys *sys, double *x, void *user,
                           gmls_solve_stats *stats);
#endif

#endif
