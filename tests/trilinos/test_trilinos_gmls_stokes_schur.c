/* The enriched GMLS Stokes systems (gmls_stokes_opts.enrich = stokes) solved by GMRES with the
 * block preconditioner on the global unknowns (gmls.solver.preconditioner = schur: the body and
 * multiplier unknowns g, and the pressure of point 0, kept out of M_A; M_A ~ A^-1 on the
 * velocity-pressure rows; the dense Schur complement S = G - C M_A B LU-factored on every rank),
 * on 1 and 2 ranks (ctest unit.test_trilinos_gmls_stokes_schur.np1/np2, labels unit and mpi).
 * docs/gmls_solvers.md, "Schur complement on the global unknowns (2026-12-18)".
 *
 * Scenes (the `shear` and `wall` scenes of bench_gmls_solver_study), h = 1/8, enriched:
 *  - CLI: the failing CLI scene of docs/gmls_solvers.md ("The enriched systems"): a free sphere
 *    a = 1/4 at the centre of the walled unit box [-1/2, 1/2]^3 whose walls carry u = (0, 0, y),
 *    m = 3. On 2 ranks plain ILUT, overlapping Schwarz, and schur with ILUT, RILU(0) or block-
 *    Jacobi KLU2 for M_A do not converge (residual 0.999 after 300 iterations); schur with M_A =
 *    Schwarz, overlap 1, exact KLU2 LU per subdomain does: that is what is asserted here, with the
 *    tolerance 1e-7: the true residual this preconditioner attains is ~3e-8 on 2 ranks (2.6e-10 on
 *    one), the round-off of the subdomain LU solves (the velocity-pressure block's condition
 *    number is ~1e8 here), so at 1e-8 or 1e-10 Belos stops after 2 iterations with the implicit
 *    residual at the tolerance and the true one above it (loss of accuracy, measured), while V
 *    and Omega already agree with UMFPACK to 4e-13.
 *  - wall: the sphere 0.05 a from the wall y = -1/2 of stability.test_gmls_stokes_near_contact,
 *    pushed towards it by 6 pi mu a, m = 2, schur with its default M_A (ILUT, rho =
 *    GMLS_ENRICHED_ILU_RTHRESH), tolerance 1e-8.
 * Asserted on each run (np = 1 and 2), against UMFPACK on the same assembled rows (the direct
 * solve is the same on 1 and 2 ranks to 1e-10: mpi.test_gmls_stokes_mpi, test_ranks_agree):
 *  - the solve converges (reason CONVERGED) within CLI_MAX_IT / WALL_MAX_IT iterations;
 *  - its true relative residual ||b - A x|| / ||b|| is below 1e-7 (wall: the tolerance 1e-8 with
 *    a factor 10 for the difference between Belos' implicit and the true residual, as the other
 *    GMLS iterative tests; CLI: the tolerance itself);
 *  - V and Omega agree with the direct solve to 1e-6 relative to max |V, Omega| (the bound of
 *    cli.gmls_stokes_iterative and stability.test_gmls_stokes_near_contact).
 * And the operator's algebra on a small saddle-point matrix (test_schur_algebra, below). */
#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "gmls_stokes.h"
#include "gmls_stokes_testing.h"
#include "gmls_stokes_trilinos.h"
#include "susp_test.h"

#include "gmls_trilinos_scene.h"

/* Iteration bounds (measured 2026-12-18, docs/gmls_solvers.md): CLI scene, Schwarz(1) + KLU2,
 * tolerance 1e-7: 1 iteration on one rank (M_A is then the exact LU of A) and 1 on two (true
 * residual 1.2e-9 / 1.6e-8, V and Omega within 2.8e-13 / 5.2e-13 of UMFPACK); wall scene, ILUT:
 * 38 / 178 iterations (5.1e-9 / 9.0e-9; 1.2e-11 / 2.5e-11). The bounds leave room over the larger
 * count (plain ILUT on the wall scene: 41 / 190, the same block-Jacobi split). */
#define CLI_MAX_IT 10
#define WALL_MAX_IT 250

/* One context and one Trilinos environment for all the tests (Kokkos initialises once per
 * process). */
typedef tri_fixture fixture;

/* One scene, direct then schur with inner (SUSP_TRI_SCHUR_*; with SCHWARZ: overlap 1 and KLU2
 * per subdomain), asserted as in the header with at most max_it iterations. */
static void check_scene(const fixture *fx, int wall, susp_tri_schur_inner inner, int max_it) {
  susp_ctx *ctx = fx->ctx;
  susp_tri_env *env = fx->env;
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  tri_run_out d, s;
  tri_solve_scene(ctx, wall, NULL, &d);
  gmls_trilinos_solver t;
  tri_solver_params(&t, env, SUSP_TRI_PREC_SCHUR);
  assert_int_equal(t.params.schur_inner, SUSP_TRI_SCHUR_ILUT); /* the gmls.solver.* default */
  t.params.schur_inner = inner;
  if (inner == SUSP_TRI_SCHUR_SCHWARZ) {
    t.params.schwarz_overlap = 1;
    t.params.schwarz_inner = SUSP_TRI_SCHWARZ_KLU2;
    t.params.tol = 1e-7; /* see the header: the attainable true residual is ~3e-8 */
  }
  tri_solve_scene(ctx, wall, &t, &s);
  const double diff = tri_body_rel_diff(&s.r, &d.r);
  if (rank == 0)
    printf("np %d, %s scene, %lld unknowns: schur + %s: %s, %d iterations, true residual %.2e, "
           "set-up %.2f s, solve %.2f s; V, Omega vs direct %.2e relative\n",
           size, wall ? "wall" : "CLI", s.unknowns,
           inner == SUSP_TRI_SCHUR_SCHWARZ ? "Schwarz(1) + KLU2" : "ILUT",
           susp_solver_reason_name(s.stats.reason), s.stats.iterations, s.stats.residual,
           s.stats.t_setup, s.stats.t_solve, diff);
  assert_int_equal(s.stats.reason, SUSP_SOLVER_CONVERGED);
  assert_true(s.stats.iterations > 0 && s.stats.iterations <= max_it);
  assert_true(s.stats.residual < 1e-7);
  assert_true(diff < 1e-6);
}

static void test_cli_scene_schur_schwarz_klu2(void **state) {
  check_scene(*state, 0, SUSP_TRI_SCHUR_SCHWARZ, CLI_MAX_IT);
}

static void test_wall_scene_schur_ilut(void **state) {
  check_scene(*state, 1, SUSP_TRI_SCHUR_ILUT, WALL_MAX_IT);
}

/* The algebra of the operator on K = [L e; e^T 0]: L the 1D Dirichlet Laplacian tridiag(-1, 2,
 * -1) on NL rows per rank, e = ones (a dense column and row, like the GMLS multiplier), one
 * global unknown (the last row, on the last rank); b = K x* with x*_i = sin(i + 1).
 *  - schur without the block partition, or with no row in block 1: SUSP_ERR_INPUT before any
 *    work (on every rank);
 *  - on one rank ILU(0) of the tridiagonal L is its exact LU (no fill), so S = -e^T L^-1 e is
 *    exact and the preconditioner is K^-1: GMRES converges in one iteration (asserted <= 2), the
 *    error |x - x*| below 1e-8 max |x*| (tolerance 1e-12, the condition number of L ~ 4 n^2 /
 *    pi^2 < 1e3 here); on two ranks M_A is block Jacobi and it converges in more (asserted: at
 *    most 40, the same error bound). */
static void test_schur_algebra(void **state) {
  const fixture *fx = *state;
  susp_ctx *ctx = fx->ctx;
  susp_tri_env *env = fx->env;
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (size > 4) skip(); /* the arrays below hold the multiplier row of up to 4 ranks */
  enum { NL = 16 };
  const int last = rank == size - 1, nl = NL + last;
  const long long nf = (long long)NL * size, n = nf + 1, r0 = (long long)NL * rank;
  long long rowptr[NL + 2], col[4 * NL + NL * 4 + 1];
  double val[4 * NL + NL * 4 + 1], xs[NL + 1], b[NL + 1], x[NL + 1];
  int nnz = 0, block[NL + 1];
  rowptr[0] = 0;
  for (int i = 0; i < nl; i++) {
    const long long g = r0 + i;
    xs[i] = sin((double)(g + 1));
    block[i] = 0;
    if (g < nf) { /* L row and the multiplier column */
      for (long long j = g - 1; j <= g + 1; j++)
        if (j >= 0 && j < nf) {
          col[nnz] = j;
          val[nnz++] = j == g ? 2.0 : -1.0;
        }
      col[nnz] = nf;
      val[nnz++] = 1.0;
    } else { /* e^T x_f = 0-row over all f unknowns (the last rank's row) */
      for (long long j = 0; j < nf; j++) {
        col[nnz] = j;
        val[nnz++] = 1.0;
      }
    }
    rowptr[i + 1] = nnz;
  }
  /* b = K x*: x* is known on every rank (sin of the global index) */
  for (int i = 0; i < nl; i++) {
    b[i] = 0.0;
    for (long long k = rowptr[i]; k < rowptr[i + 1]; k++)
      b[i] += val[k] * sin((double)(col[k] + 1));
  }
  const susp_tri_csr csr = {n, r0, nl, rowptr, col, val};
  susp_tri_matrix *A = NULL;
  assert_int_equal(susp_tri_matrix_create(env, &csr, &A), 0);
  susp_tri_solver_params p;
  susp_tri_solver_params_default(&p);
  p.precond = SUSP_TRI_PREC_SCHUR;
  p.schur_inner = SUSP_TRI_SCHUR_RILUK; /* RILU(0) */
  p.tol = 1e-12;
  p.keep_history = 0;
  susp_tri_solver *s = NULL;
  assert_int_equal(susp_tri_solver_create(A, &p, NULL, &s), SUSP_ERR_INPUT);
  susp_error_clear(ctx);
  assert_int_equal(susp_tri_solver_create(A, &p, block, &s), SUSP_ERR_INPUT);
  assert_non_null(strstr(susp_error_message(ctx), "block 1"));
  susp_error_clear(ctx);
  assert_null(s);
  if (last) block[NL] = 1; /* the multiplier */
  assert_int_equal(susp_tri_solver_create(A, &p, block, &s), 0);
  memset(x, 0, sizeof(x));
  susp_tri_result res;
  assert_int_equal(susp_tri_solver_solve(s, 1, b, x, &res), 0);
  double err = 0.0, xmax = 0.0;
  for (int i = 0; i < nl; i++) {
    err = fmax(err, fabs(x[i] - xs[i]));
    xmax = fmax(xmax, fabs(xs[i]));
  }
  MPI_Allreduce(MPI_IN_PLACE, &err, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, &xmax, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  if (rank == 0)
    printf("np %d: K = [L e; e^T 0], %lld unknowns, Schur + RILU(0): %s, %d iterations, "
           "error %.2e\n",
           size, n, susp_solver_reason_name(res.reason), res.iterations, err);
  assert_int_equal(res.reason, SUSP_SOLVER_CONVERGED);
  assert_true(res.iterations <= (size == 1 ? 2 : 40));
  assert_true(err < 1e-8 * xmax);
  susp_tri_solver_destroy(&s);
  susp_tri_matrix_destroy(&A);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_schur_algebra),
      cmocka_unit_test(test_cli_scene_schur_schwarz_klu2),
      cmocka_unit_test(test_wall_scene_schur_ilut),
  };
  return tri_run_group(&argc, &argv, "test_trilinos_gmls_stokes_schur", tests,
                       sizeof tests / sizeof tests[0]);
}
