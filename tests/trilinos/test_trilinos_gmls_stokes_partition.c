/* The coordinate partition of the iterative GMLS Stokes solve (gmls.solver.partition =
 * coordinates, gmls/stokes_trilinos.c): the assembled rows moved, for the Krylov solve, to a
 * recursive coordinate bisection of the points, on 1 and 2 ranks (ctest
 * unit.test_trilinos_gmls_stokes_partition.np1/np2, labels unit and mpi). docs/gmls_solvers.md,
 * "Spatial partitions for the iterative solve (2026-12-18)".
 *
 * test_rcb: gmls_partition_rcb on a jittered 9 x 7 x 5 lattice (its x side the longest) onto
 * 1 .. 4 ranks: every point owned by one rank in [0, size); the counts are n / size up to the
 * rounding of the recursive halving (at most 1 per level, 2 levels for size <= 4); on 2 ranks
 * exactly floor(n / 2) points on rank 0 and the cut is a plane x = const (every rank-0 point has
 * x <= every rank-1 point's: the sort along the longest side); and on 2 MPI ranks each computes
 * the same owners (the partition needs no communication).
 *
 * test_cli_scene: the enriched CLI scene (tests/support/gmls_trilinos_scene.h: sphere a = 1/4 in
 * the walled unit box in shear, h = 1/8, m = 3, gmls.enrich = stokes), GMRES + ILUT with the
 * enriched systems' rho = GMLS_ENRICHED_ILU_RTHRESH, against UMFPACK on the same rows:
 *  - one rank: the coordinate partition is a no-op: V, Omega and the iteration count are
 *    bit-identical to the index partition's;
 *  - both: the coordinate-partition solve converges (CONVERGED at the tolerance 1e-8) within
 *    150 iterations. Measured 2026-12-18: 71 on one rank, 99 on 2 ranks, where the index
 *    partition does not converge (residual 0.999 after 300: docs/gmls_solvers.md); the bound is
 *    the one-rank bound of cli.gmls_stokes_iterative on this scene, about 2x the one-rank count
 *    (the brief's goal: 2 ranks within ~1.5-2x of one);
 *  - its true relative residual is below 1e-7 (the tolerance with a factor 10 for Belos'
 *    implicit against the true residual, as the other GMLS iterative tests; measured 5.1e-9 /
 *    5.7e-9 on 1 / 2 ranks);
 *  - V and Omega within 1e-6 relative of the direct solve (the bound of cli.gmls_stokes_iterative;
 *    measured 4.0e-11 / 1.7e-11). */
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

enum { RCB_NX = 9, RCB_NY = 7, RCB_NZ = 5, RCB_N = RCB_NX * RCB_NY * RCB_NZ };

/* xyz [RCB_N][3]: the lattice of spacing 1 with a deterministic jitter of +-0.3 per direction
 * (a linear congruential sequence, the same on every rank). */
static void rcb_points(double *xyz) {
  unsigned long long s = 12345;
  int p = 0;
  for (int i = 0; i < RCB_NX; i++)
    for (int j = 0; j < RCB_NY; j++)
      for (int k = 0; k < RCB_NZ; k++, p++) {
        const int ijk[3] = {i, j, k};
        for (int d = 0; d < 3; d++) {
          s = s * 6364136223846793005ULL + 1442695040888963407ULL;
          xyz[3 * p + d] = ijk[d] + 0.6 * ((double)(s >> 11) / 9007199254740992.0 - 0.5);
        }
      }
}

static void test_rcb(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  static double xyz[3 * RCB_N];
  static int owner[RCB_N];
  rcb_points(xyz);
  for (int size = 1; size <= 4; size++) {
    assert_int_equal(gmls_partition_rcb(ctx, RCB_N, xyz, size, owner), 0);
    int cnt[4] = {0, 0, 0, 0};
    for (int i = 0; i < RCB_N; i++) {
      assert_true(owner[i] >= 0 && owner[i] < size);
      cnt[owner[i]]++;
    }
    for (int r = 0; r < size; r++)
      assert_true(fabs(cnt[r] - (double)RCB_N / size) <= 2.0);
    if (size == 2) {
      assert_int_equal(cnt[0], RCB_N / 2);
      double x0max = -INFINITY, x1min = INFINITY;
      for (int i = 0; i < RCB_N; i++) {
        if (owner[i] == 0) x0max = fmax(x0max, xyz[3 * i]);
        if (owner[i] == 1) x1min = fmin(x1min, xyz[3 * i]);
      }
      assert_true(x0max <= x1min);
    }
  }
  /* the same owners on every MPI rank (size 2 split, summed with index weights) */
  assert_int_equal(gmls_partition_rcb(ctx, RCB_N, xyz, 2, owner), 0);
  long long h = 0, lo = 0, hi = 0;
  for (int i = 0; i < RCB_N; i++)
    h += (long long)(i + 1) * owner[i];
  MPI_Allreduce(&h, &lo, 1, MPI_LONG_LONG, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&h, &hi, 1, MPI_LONG_LONG, MPI_MAX, MPI_COMM_WORLD);
  assert_true(lo == hi);
  susp_ctx_destroy(&ctx);
}

static void test_cli_scene(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  susp_tri_env *env = NULL;
  assert_int_equal(susp_tri_env_create(ctx, &env), 0);
  tri_run_out d, c;
  tri_solve_scene(ctx, 0, NULL, &d);
  gmls_trilinos_solver t;
  tri_solver_params(&t, env, SUSP_TRI_PREC_ILUT);
  t.partition = GMLS_PARTITION_COORDINATES;
  tri_solve_scene(ctx, 0, &t, &c);
  const double diff = tri_body_rel_diff(&c.r, &d.r);
  if (rank == 0)
    printf("np %d, %lld unknowns: ILUT, coordinate partition: %s, %d iterations, true residual "
           "%.2e, set-up %.2f s, solve %.2f s; V, Omega vs direct %.2e relative\n",
           size, c.unknowns, susp_solver_reason_name(c.stats.reason), c.stats.iterations,
           c.stats.residual, c.stats.t_setup, c.stats.t_solve, diff);
  assert_int_equal(c.stats.reason, SUSP_SOLVER_CONVERGED);
  assert_true(c.stats.iterations > 0 && c.stats.iterations <= 150);
  assert_true(c.stats.residual < 1e-7);
  assert_true(diff < 1e-6);
  if (size == 1) { /* a no-op on one rank: bit for bit the index partition's solve */
    tri_run_out x;
    t.partition = GMLS_PARTITION_INDEX;
    tri_solve_scene(ctx, 0, &t, &x);
    assert_int_equal(x.stats.iterations, c.stats.iterations);
    assert_memory_equal(x.r.v, c.r.v, sizeof(c.r.v));
    assert_memory_equal(x.r.w, c.r.w, sizeof(c.r.w));
  }
  susp_tri_env_destroy(&env);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rcb),
      cmocka_unit_test(test_cli_scene),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
