/* The multilevel M_A of the Schur preconditioner (gmls.solver.preconditioner = schur,
 * schur_inner = block: A split by field into [A_uu A_up; A_pu A_pp], block lower-triangular by
 * default, MueLu smoothed aggregation on A_uu and on A_pp), on 1 and 2 ranks (ctest
 * unit.test_trilinos_gmls_stokes_multilevel.np1/np2, labels unit and mpi).
 * docs/gmls_solvers.md, "Multilevel: field blocks with MueLu (2026-12-18)".
 *
 * test_block_algebra: the operator's algebra on a small matrix whose block A_up is zero (below):
 * with exact blocks (KLU2) on one rank the lower-triangular order is the exact A^-1 (and S is
 * then exact), so GMRES converges in exactly 1 iteration, while the upper order and the block
 * diagonal (the same operator here, as A_up = 0) drop A_pu != 0: K P^-1 = [I 0; A_pu A_uu^-1 I],
 * whose minimal polynomial is (z - 1)^2, so GMRES takes exactly 2 (asserted: the order is
 * applied as documented); on 2 ranks (KLU2 per rank, block Jacobi) at most 40, the same error
 * bound; bad block partitions are SUSP_ERR_INPUT before any work.
 *
 * test_shear_scenes: the sphere in shear (the CLI scene's geometry: a = 1/4 at the centre of the
 * walled unit box, walls u = (0, 0, y)), m = 2, gmls.enrich = stokes, at h = 1/8 and 1/12, with
 * the block preconditioner as the study measured it (relax_sweeps = 2), against UMFPACK on the
 * same rows, with the default coordinate partition on 2 ranks:
 *  - converged (CONVERGED at the tolerance 1e-8) within SHEAR_MAX_IT iterations;
 *  - true relative residual below 1e-7 (the tolerance with a factor 10 for Belos' implicit
 *    against the true residual, as the other GMLS iterative tests);
 *  - V and Omega within 1e-6 relative of the direct solve (the bound of
 *    cli.gmls_stokes_iterative);
 *  - the growth from N = 8 to 12: it(12) / it(8) <= SHEAR_MAX_GROWTH.
 *
 * test_cli_scene_m3: the enriched m = 3 CLI scene (h = 1/8), on which the field split stalls
 * with the default GMRES(100) (true residual 4e-5 after 600 iterations): its velocity-pressure
 * block A has one pressure mode with singular value 7.4e-6 (2.4e-4 .. 2.7e-4 for m = 2 enriched
 * and m = 3 plain), which the lower field split maps to an eigenvalue 5e-3 of K P^-1 (0.28 for
 * m = 2), so GMRES needs about 150 Krylov vectors and a restart at 100 throws them away
 * (docs/gmls_solvers.md, "Why the field split stalls on the enriched m = 3 scene"). With
 * restart CLI_RESTART the same preconditioner converges on 1 and 2 ranks with the same count
 * (the backend's ILUT: 71 and 99): converged within CLI_MAX_IT, true residual below 1e-7, V and
 * Omega within 1e-6 of UMFPACK. */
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

/* Measured 2026-12-18 (docs/gmls_solvers.md, "Multilevel"; bench_gmls_solver_study, the same
 * configuration): one rank 42 / 47 iterations at N = 8 / 12, two ranks (coordinate partition)
 * see the doc's table. SHEAR_MAX_IT = 100: about 2x the largest count measured, so a change that
 * made the multigrid blocks ineffective (one-level ILUT on 2 ranks reaches 40-49, ILUT inside
 * the blocks 53 at N = 8) is still allowed, but a broken field split or triangular order (no
 * convergence in 300) is caught. SHEAR_MAX_GROWTH = 1.5: measured 47 / 42 = 1.12 on one rank;
 * the one-level ILUT grows 33 / 24 = 1.38 over the same step, an h^-1 growth would be 1.5. */
#define SHEAR_MAX_IT 100
#define SHEAR_MAX_GROWTH 1.5
/* Measured 2026-12-18 (bench_gmls_solver_study shear 8 3 stokes prec=schur,sinner=block,
 * restart=300,sweeps=2; part=coord on 2 ranks): 153 iterations on one rank, 154 on two; exact
 * blocks (KLU2) 145, the count of the numpy GMRES with the exact lower split on the dumped matrix.
 * CLI_RESTART = 300 keeps all of them in one cycle; CLI_MAX_IT = 300 is about 2x the measured
 * count. */
#define CLI_RESTART 300
#define CLI_MAX_IT 300

typedef tri_fixture fixture;

/* K on NL rows per rank plus one multiplier row on the last rank: local row i of rank r is global
 * 2k (a "velocity" unknown u_k, block 0) for even i and 2k + 1 (a "pressure" unknown p_k, block
 * 2) for odd i, k = (NL r + i) / 2. u rows: the 1D Dirichlet Laplacian on the u chain (u_{k-1},
 * u_k, u_{k+1}) and the multiplier column; p rows: the Laplacian on the p chain plus 1/2 u_k (so
 * A_pu != 0, A_up = 0); the multiplier row: sum_k u_k. b = K x* with x*_j = sin(j + 1). */
enum { NL = 16 };
typedef struct small_sys {
  long long n, r0, rowptr[NL + 2], col[6 * NL + NL + 1];
  double val[6 * NL + NL + 1], b[NL + 1], xs[NL + 1];
  int nl, block[NL + 1];
} small_sys;

static void small_push(small_sys *s, int *nnz, long long j, double v) {
  s->col[*nnz] = j;
  s->val[(*nnz)++] = v;
}

static void small_build(small_sys *s, int rank, int size) {
  const int last = rank == size - 1;
  const long long nf = (long long)NL * size;
  s->n = nf + 1;
  s->r0 = (long long)NL * rank;
  s->nl = NL + last;
  int nnz = 0;
  s->rowptr[0] = 0;
  for (int i = 0; i < s->nl; i++) {
    const long long g = s->r0 + i;
    s->xs[i] = sin((double)(g + 1));
    if (g == nf) { /* the multiplier row */
      s->block[i] = 1;
      for (long long j = 0; j < nf; j += 2)
        small_push(s, &nnz, j, 1.0);
    } else {
      s->block[i] = g % 2 ? 2 : 0;
      for (long long j = g - 2; j <= g + 2; j += 2)
        if (j >= 0 && j < nf) small_push(s, &nnz, j, j == g ? 2.0 : -1.0);
      if (g % 2)
        small_push(s, &nnz, g - 1, 0.5); /* A_pu */
      else
        small_push(s, &nnz, nf, 1.0); /* the multiplier column */
    }
    s->rowptr[i + 1] = nnz;
  }
  for (int i = 0; i < s->nl; i++) {
    s->b[i] = 0.0;
    for (long long k = s->rowptr[i]; k < s->rowptr[i + 1]; k++)
      s->b[i] += s->val[k] * sin((double)(s->col[k] + 1));
  }
}

/* Solve with the block M_A in the given order (exact KLU2 blocks); returns the iterations and
 * sets *err = max |x - x*| / max |x*| over the ranks. */
static int small_solve(susp_tri_matrix *A, const small_sys *s, susp_tri_schur_block order,
                       double *err) {
  susp_tri_solver_params p;
  susp_tri_solver_params_default(&p);
  p.precond = SUSP_TRI_PREC_SCHUR;
  p.schur_inner = SUSP_TRI_SCHUR_BLOCK;
  p.schur_block = order;
  p.schur_velocity = SUSP_TRI_BLOCK_KLU2;
  p.schur_pressure = SUSP_TRI_BLOCK_KLU2;
  p.tol = 1e-12;
  p.keep_history = 0;
  susp_tri_solver *sv = NULL;
  assert_int_equal(susp_tri_solver_create(A, &p, s->block, &sv), 0);
  double x[NL + 1];
  memset(x, 0, sizeof(x));
  susp_tri_result res;
  assert_int_equal(susp_tri_solver_solve(sv, 1, s->b, x, &res), 0);
  assert_int_equal(res.reason, SUSP_SOLVER_CONVERGED);
  double e = 0.0, xmax = 0.0;
  for (int i = 0; i < s->nl; i++) {
    e = fmax(e, fabs(x[i] - s->xs[i]));
    xmax = fmax(xmax, fabs(s->xs[i]));
  }
  MPI_Allreduce(MPI_IN_PLACE, &e, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, &xmax, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  *err = e / xmax;
  susp_tri_solver_destroy(&sv);
  return res.iterations;
}

/* See the file header. The error bound 1e-8: tolerance 1e-12 times the condition number of the
 * chains' Laplacians (~ 4 n^2 / pi^2 < 1e3 here) with room for round-off. */
static void test_block_algebra(void **state) {
  const fixture *fx = *state;
  susp_ctx *ctx = fx->ctx;
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  static small_sys s;
  small_build(&s, rank, size);
  const susp_tri_csr csr = {s.n, s.r0, s.nl, s.rowptr, s.col, s.val};
  susp_tri_matrix *A = NULL;
  assert_int_equal(susp_tri_matrix_create(fx->env, &csr, &A), 0);
  /* bad partitions: no pressure row (2) in f; a 2 given to Teko */
  susp_tri_solver_params p;
  susp_tri_solver_params_default(&p);
  p.precond = SUSP_TRI_PREC_SCHUR;
  p.schur_inner = SUSP_TRI_SCHUR_BLOCK;
  p.keep_history = 0;
  int nop[NL + 1];
  for (int i = 0; i < s.nl; i++)
    nop[i] = s.block[i] == 2 ? 0 : s.block[i];
  susp_tri_solver *sv = NULL;
  assert_int_equal(susp_tri_solver_create(A, &p, nop, &sv), SUSP_ERR_INPUT);
  assert_non_null(strstr(susp_error_message(ctx), "pressure rows"));
  susp_error_clear(ctx);
  p.precond = SUSP_TRI_PREC_TEKO;
  assert_int_equal(susp_tri_solver_create(A, &p, s.block, &sv), SUSP_ERR_INPUT);
  assert_non_null(strstr(susp_error_message(ctx), "has block 2"));
  susp_error_clear(ctx);
  assert_null(sv);
  double e_lo = 0, e_up = 0, e_dg = 0;
  const int it_lo = small_solve(A, &s, SUSP_TRI_SCHUR_LOWER, &e_lo);
  const int it_up = small_solve(A, &s, SUSP_TRI_SCHUR_UPPER, &e_up);
  const int it_dg = small_solve(A, &s, SUSP_TRI_SCHUR_DIAGONAL, &e_dg);
  if (rank == 0)
    printf("np %d: block M_A with KLU2 blocks on %lld unknowns (A_up = 0): lower %d iterations "
           "(error %.1e), upper %d (%.1e), diagonal %d (%.1e)\n",
           size, s.n, it_lo, e_lo, it_up, e_up, it_dg, e_dg);
  assert_true(e_lo < 1e-8 && e_up < 1e-8 && e_dg < 1e-8);
  if (size == 1) { /* lower = K^-1; upper = diagonal here (A_up = 0): K P^-1 = [I 0; X I] */
    assert_int_equal(it_lo, 1);
    assert_int_equal(it_up, 2);
    assert_int_equal(it_dg, 2);
  } else { /* KLU2 per rank: block Jacobi between the ranks */
    assert_true(it_lo <= 40 && it_up <= 40 && it_dg <= 40);
  }
  susp_tri_matrix_destroy(&A);
}

static void shear_run(const fixture *fx, int nside, int *iters) {
  susp_ctx *ctx = fx->ctx;
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  tri_run_out d, s;
  tri_solve_scene_mh(ctx, 0, 2, nside, NULL, &d);
  gmls_trilinos_solver t;
  tri_solver_params(&t, fx->env, SUSP_TRI_PREC_SCHUR);
  t.params.schur_inner = SUSP_TRI_SCHUR_BLOCK;
  /* the defaults of the block choice: lower order, MueLu on both blocks, 3 equations */
  assert_int_equal(t.params.schur_block, SUSP_TRI_SCHUR_LOWER);
  assert_int_equal(t.params.schur_velocity, SUSP_TRI_BLOCK_MUELU);
  assert_int_equal(t.params.schur_pressure, SUSP_TRI_BLOCK_MUELU);
  assert_int_equal(t.params.schur_velocity_equations, 3);
  t.params.relax_sweeps = 2; /* as measured */
  t.partition = GMLS_PARTITION_COORDINATES;
  tri_solve_scene_mh(ctx, 0, 2, nside, &t, &s);
  const double diff = tri_body_rel_diff(&s.r, &d.r);
  if (rank == 0)
    printf("np %d, shear N = %d, m = 2, enriched, %lld unknowns: schur + block (MueLu): %s, %d "
           "iterations, true residual %.2e, set-up %.2f s, solve %.2f s; V, Omega vs direct "
           "%.2e relative\n",
           size, nside, s.unknowns, susp_solver_reason_name(s.stats.reason), s.stats.iterations,
           s.stats.residual, s.stats.t_setup, s.stats.t_solve, diff);
  assert_int_equal(s.stats.reason, SUSP_SOLVER_CONVERGED);
  assert_true(s.stats.iterations > 0 && s.stats.iterations <= SHEAR_MAX_IT);
  assert_true(s.stats.residual < 1e-7);
  assert_true(diff < 1e-6);
  *iters = s.stats.iterations;
}

static void test_shear_scenes(void **state) {
  int it8 = 0, it12 = 0;
  shear_run(*state, 8, &it8);
  shear_run(*state, 12, &it12);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) printf("growth N = 8 -> 12: %d / %d = %.2f\n", it12, it8, (double)it12 / it8);
  assert_true(it12 <= SHEAR_MAX_GROWTH * it8);
}

/* See the file header. */
static void test_cli_scene_m3(void **state) {
  const fixture *fx = *state;
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  tri_run_out d, s;
  tri_solve_scene(fx->ctx, 0, NULL, &d); /* the CLI scene: m = 3, enriched, h = 1/8 */
  gmls_trilinos_solver t;
  tri_solver_params(&t, fx->env, SUSP_TRI_PREC_SCHUR);
  t.params.schur_inner = SUSP_TRI_SCHUR_BLOCK;
  t.params.relax_sweeps = 2;
  t.params.restart = CLI_RESTART;
  t.params.max_iterations = 400;
  t.partition = GMLS_PARTITION_COORDINATES;
  tri_solve_scene(fx->ctx, 0, &t, &s);
  const double diff = tri_body_rel_diff(&s.r, &d.r);
  if (rank == 0)
    printf("np %d, CLI scene (m = 3, enriched), %lld unknowns: schur + block (MueLu), GMRES(%d): "
           "%s, %d iterations, true residual %.2e; V, Omega vs direct %.2e relative\n",
           size, s.unknowns, CLI_RESTART, susp_solver_reason_name(s.stats.reason),
           s.stats.iterations, s.stats.residual, diff);
  assert_int_equal(s.stats.reason, SUSP_SOLVER_CONVERGED);
  assert_true(s.stats.iterations > 0 && s.stats.iterations <= CLI_MAX_IT);
  assert_true(s.stats.residual < 1e-7);
  assert_true(diff < 1e-6);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_block_algebra),
      cmocka_unit_test(test_shear_scenes),
      cmocka_unit_test(test_cli_scene_m3),
  };
  return tri_run_group(&argc, &argv, "test_trilinos_gmls_stokes_multilevel", tests,
                       sizeof tests / sizeof tests[0]);
}
