/* The enriched GMLS Stokes system (gmls_stokes_opts.enrich = stokes) solved by GMRES with the
 * Ifpack2 overlapping additive Schwarz preconditioner (gmls.solver.preconditioner = schwarz,
 * its defaults: one subdomain per rank grown by one level of the matrix graph, RILU(0) with the
 * enriched systems' diagonal perturbation rho = GMLS_ENRICHED_ILU_RTHRESH on each, restricted
 * combine), on 1 and 2 ranks (ctest unit.test_trilinos_gmls_stokes_schwarz.np1/np2, labels unit
 * and mpi). docs/gmls_solvers.md, "Overlapping Schwarz (2026-12-18)".
 *
 * Scene: the wall case of stability.test_gmls_stokes_near_contact (walled unit box [-1/2, 1/2]^3,
 * free sphere a = 1/4 with its surface 0.05 a from the wall y = -1/2, pushed towards it by
 * F = 6 pi mu a), h = 1/8, m = 2, enriched. Asserted on each run (np = 1 and 2), against UMFPACK
 * on the same assembled rows (the direct solve is the same on 1 and 2 ranks to 1e-10:
 * mpi.test_gmls_stokes_mpi, test_ranks_agree):
 *  - the Schwarz solve converges (reason CONVERGED at the tolerance 1e-8) within 400 iterations
 *    (measured 2026-12-18: 45 on one rank, where it is RILU(0) on the whole matrix; 178 on 2)
 *  - its true relative residual ||b - A x|| / ||b|| is below 1e-7 (the tolerance with a factor 10
 *    for the difference between Belos' implicit and the true residual, as the other GMLS
 *    iterative tests; measured 5.1e-9 / 9.3e-9 on 1 / 2 ranks);
 *  - V and Omega agree with the direct solve to 1e-6 relative to max |V, Omega| (the bound of
 *    cli.gmls_stokes_iterative and stability.test_gmls_stokes_near_contact; measured 1.4e-11
 * / 1.7e-11). Plain ILUT (block Jacobi between the ranks) on the same system is run and printed on
 * 2 ranks for comparison (not asserted; measured 190 iterations, 4.8e-11). What this does not show:
 * that the overlap fixes the 2-rank failure of the m = 3 CLI scene (it does not:
 * docs/gmls_solvers.md). */
#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "gmls_stokes.h"
#include "gmls_stokes_testing.h"
#include "gmls_stokes_trilinos.h"
#include "susp_test.h"

#include "gmls_trilinos_scene.h"

static void test_enriched_schwarz_matches_direct(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  susp_tri_env *env = NULL;
  assert_int_equal(susp_tri_env_create(ctx, &env), 0);
  tri_run_out d, s;
  tri_solve_scene(ctx, 1, NULL, &d);
  gmls_trilinos_solver t;
  tri_solver_params(&t, env, SUSP_TRI_PREC_SCHWARZ);
  assert_int_equal(t.params.schwarz_overlap, 1); /* the gmls.solver.* defaults */
  assert_int_equal(t.params.schwarz_inner, SUSP_TRI_SCHWARZ_RILUK);
  assert_int_equal(t.params.schwarz_combine, SUSP_TRI_SCHWARZ_ZERO);
  tri_solve_scene(ctx, 1, &t, &s);
  const double diff = tri_body_rel_diff(&s.r, &d.r);
  if (rank == 0)
    printf("np %d, %lld unknowns: Schwarz(1) + RILU(0): %s, %d iterations, true residual %.2e, "
           "set-up %.2f s, solve %.2f s; V_y %.10f (direct %.10f), V, Omega vs direct %.2e "
           "relative\n",
           size, s.unknowns, susp_solver_reason_name(s.stats.reason), s.stats.iterations,
           s.stats.residual, s.stats.t_setup, s.stats.t_solve, s.r.v[1], d.r.v[1], diff);
  assert_int_equal(s.stats.reason, SUSP_SOLVER_CONVERGED);
  assert_true(s.stats.iterations > 0 && s.stats.iterations <= 400);
  assert_true(s.stats.residual < 1e-7);
  assert_true(diff < 1e-6);
  if (size > 1) { /* plain ILUT (block Jacobi between the ranks), for the record */
    tri_run_out b;
    tri_solver_params(&t, env, SUSP_TRI_PREC_ILUT);
    tri_solve_scene(ctx, 1, &t, &b);
    if (rank == 0)
      printf("np %d: plain ILUT: %s, %d iterations, true residual %.2e, V, Omega vs direct %.2e\n",
             size, susp_solver_reason_name(b.stats.reason), b.stats.iterations, b.stats.residual,
             tri_body_rel_diff(&b.r, &d.r));
  }
  susp_tri_env_destroy(&env);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_enriched_schwarz_matches_direct),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
