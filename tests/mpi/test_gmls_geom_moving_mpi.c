/* Local rebuild (gmls.rebuild = local, gmls/stokes_local_impl.h) on 1 and 2 ranks (label mpi):
 * each rank copies the stencils and rows of the points it owned in the previous step (a point
 * that moved to the other rank's block is computed again), so the system of every step must
 * equal a full rebuild on the same ranks, row for row, and the solution a full rebuild on one
 * rank (MPI_COMM_SELF) to round-off. Set-up: closed unit box, free sphere a = 0.25 from
 * (0.45, 0.55, 0.48) moved by (0.02, -0.04, 0.01) per step for 3 steps, N = 6, m = 2,
 * F = (0, -6 pi a, 0), direct solver. Asserted: the local rows equal (pattern and values, max
 * difference 0: measured 0 on 1 and 2 ranks), V and Omega of the last step equal the one-rank
 * full solve to 1e-10 (absolute, values O(1); the existing rank test's bound,
 * test_gmls_stokes_mpi.c).
 * Second scene (2026-12-18): the prolate spheroid 0.15 x 0.15 x 0.3 enriched with its line
 * singularities (gmls.enrich = stokes), turned by 0.1 rad about x per step from 0.3 rad as it
 * moves, N = 8, 1 move: the enrichment guard (gmls_point_map_guard_enrich) on each rank's block;
 * the same assertions (measured: difference 0 on 1 and 2 ranks). */
#include "gmls_stokes_testing.h"
#include "stokes_local_impl.h"

/* A scene: the body, lattice points per side, moves, turn per step about x (rad) and enrichment. */
typedef struct rank_scene {
  int spheroid; /* 0: sphere a = 0.25; 1: ellipsoid 0.15 x 0.15 x 0.3 */
  int n, nsteps;
  double turn;
  gmls_enrich_mode enrich;
} rank_scene;

static void body_at(const rank_scene *sc, int step, const susp_shape *sh, gmls_body *b) {
  memset(b, 0, sizeof(*b));
  b->shape = sh;
  const double c0[3] = {0.45, 0.55, 0.48}, dx[3] = {0.02, -0.04, 0.01};
  for (int k = 0; k < 3; k++)
    b->centre[k] = c0[k] + step * dx[k];
  if (sc->spheroid) { /* about x by 0.3 + turn step (row-major body-to-world) */
    const double t = 0.3 + sc->turn * step, c = cos(t), s = sin(t);
    const double r[9] = {1, 0, 0, 0, c, -s, 0, s, c};
    memcpy(b->rot, r, sizeof(r));
  }
}

static void full_solve(susp_ctx *ctx, const gmls_box *box, const gmls_body *b,
                       const gmls_cloud_opts *co, const gmls_stokes_opts *so,
                       const gmls_body_input *in, gmls_body_result *r) {
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, box, b, 1, co, &cl), 0);
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, b, 1, so), 0);
  assert_int_equal(gmls_stokes_solve(st, in), 0);
  assert_int_equal(gmls_stokes_body(st, 0, r), 0);
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
}

static void run_ranks(const rank_scene *sc) {
  susp_ctx *world = susp_test_ctx(), *self = NULL;
  assert_int_equal(susp_ctx_create(MPI_COMM_SELF, &self), 0);
  gmls_box box;
  tst_box(&box, 0.0, 1.0, 1);
  susp_shape sph;
  if (sc->spheroid)
    assert_int_equal(susp_shape_ellipsoid(world, 0.15, 0.15, 0.3, &sph), 0);
  else
    assert_int_equal(susp_shape_sphere(world, 0.25, &sph), 0);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / sc->n;
  gmls_stokes_opts so;
  gmls_stokes_opts_default(&so);
  so.enrich = sc->enrich;
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  in.f[1] = -6.0 * M_PI * 0.25;
  gmls_stokes_cloud clp;
  gmls_stokes *stp = NULL;
  const int nsteps = sc->nsteps;
  gmls_body b;
  for (int step = 0; step <= nsteps; step++) {
    body_at(sc, step, &sph, &b);
    gmls_stokes_cloud cl, clf;
    assert_int_equal(gmls_stokes_cloud_build(world, &box, &b, 1, &co, &cl), 0);
    assert_int_equal(gmls_stokes_cloud_build(world, &box, &b, 1, &co, &clf), 0);
    gmls_stokes *st = NULL, *stf = NULL;
    assert_int_equal(gmls_stokes_create(world, &st), 0);
    assert_int_equal(gmls_stokes_create(world, &stf), 0);
    gmls_point_map map;
    memset(&map, 0, sizeof(map));
    if (stp) {
      assert_int_equal(gmls_point_map_build(world, &clp, &cl, &map), 0);
      gmls_stokes_set_reuse(st, stp, &map);
    }
    assert_int_equal(gmls_stokes_setup(st, &cl, &b, 1, &so), 0);
    gmls_stokes_set_reuse(st, NULL, NULL);
    assert_int_equal(gmls_stokes_setup(stf, &clf, &b, 1, &so), 0);
    const gmls_linsys *sl = gmls_stokes_system(st), *sf = gmls_stokes_system(stf);
    assert_int_equal(sl->nlocal, sf->nlocal);
    assert_true(sl->nnz_local == sf->nnz_local);
    double d = 0.0;
    for (int r = 0; r <= sl->nlocal; r++)
      assert_true(sl->rowptr[r] == sf->rowptr[r]);
    for (long long q = 0; q < sl->nnz_local; q++) {
      assert_true(sl->col[q] == sf->col[q]);
      d = fmax(d, fabs(sl->val[q] - sf->val[q]));
    }
    for (int r = 0; r < sl->nlocal; r++)
      d = fmax(d, fabs(sl->rhs[r] - sf->rhs[r]));
    long long cnt[2] = {map.reused, map.computed}, tot[2];
    MPI_Allreduce(cnt, tot, 2, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    if (susp_ctx_rank(world) == 0)
      printf("step %d: local rows differ from the full rebuild by %.2e; stencil targets copied "
             "%lld, computed %lld (all ranks)\n",
             step, d, tot[0], tot[1]);
    assert_true(d == 0.0);
    if (step > 0) assert_true(tot[0] > 0);
    gmls_point_map_free(&map);
    gmls_stokes_destroy(&stf);
    gmls_stokes_cloud_free(&clf);
    if (step == nsteps) {
      gmls_body_result rl, r1;
      assert_int_equal(gmls_stokes_solve(st, &in), 0);
      assert_int_equal(gmls_stokes_body(st, 0, &rl), 0);
      full_solve(self, &box, &b, &co, &so, &in, &r1);
      for (int c = 0; c < 3; c++) {
        assert_close(rl.v[c], r1.v[c], 1e-10);
        assert_close(rl.w[c], r1.w[c], 1e-10);
      }
    }
    gmls_stokes_destroy(&stp);
    if (step > 0) gmls_stokes_cloud_free(&clp);
    stp = st;
    clp = cl;
  }
  gmls_stokes_destroy(&stp);
  gmls_stokes_cloud_free(&clp);
  susp_shape_release(&sph);
  susp_ctx_destroy(&self);
  susp_ctx_destroy(&world);
}

static void test_local_ranks(void **state) {
  (void)state;
  const rank_scene sc = {0, 6, 3, 0.0, GMLS_ENRICH_NONE};
  run_ranks(&sc);
}

static void test_local_ranks_turning_enriched_spheroid(void **state) {
  (void)state;
  const rank_scene sc = {1, 8, 1, 0.1, GMLS_ENRICH_STOKES};
  run_ranks(&sc);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_local_ranks),
      cmocka_unit_test(test_local_ranks_turning_enriched_spheroid),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
