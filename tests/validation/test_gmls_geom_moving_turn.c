/* Local rebuild (gmls.rebuild = local, gmls/stokes_local_impl.h) of a TURNING prolate spheroid
 * enriched with its line singularities (gmls.enrich = stokes, gmls/enrich.c) against a full
 * rebuild. The enriched functions of a line centre depend on the body's centre and axis, and a
 * target takes them where the body-distance estimate of gmls/enrich.c is below the band: the
 * local path must recompute exactly the targets whose selection or functions changed
 * (enrich_guard in gmls/stokes.c: the band about the old and the new pose, measured with the
 * selection's own distance, not a ball of radius a + band: with that ball restored, the
 * pressure row of the wall point (0.5625, 0.0625, 1), 0.722 from the centre, outside the ball
 * (0.688) but picked after the turn, kept the old pose's row: |A_l - A_f| / |A| = 0.44 at N = 8
 * turned in place, 0.46 and |dV| = 1.75e-3 moved without turning, 8.5e-3 at N = 12 turned in
 * place, measured).
 *
 * Scenes (closed unit box, m = 2, ellipsoid 0.15 x 0.15 x 0.3 from (0.45, 0.55, 0.48), axis
 * turned by 0.3 rad about x, one step): N = 8 turned in place by 0.1 rad about x (the scene that
 * showed the stale row), N = 8 moved by (0.02, -0.04, 0.01) without turning, N = 12 turned and
 * moved, and N = 8 turned and moved beside a still enriched sphere (a = 0.1 at (0.75, 0.3,
 * 0.75), F = -6 pi a e_y on each body).
 * Each step: the cloud of the local path equals the full build's bit for bit, the system set up
 * with the previous step's stencils and rows has the full rebuild's pattern and its values and
 * right-hand side within 1e-14 of the largest entry, and after the last step V, Omega of the
 * direct solve agree to 1e-12 (both bounds those of tests/validation/test_gmls_geom_moving.c; the
 * systems are the same matrix, so the difference is 0 when the fix is right). The share of
 * stencil targets recomputed is asserted below a bound set from what was measured (the numbers
 * are in the scenes' comments); with the guard over the whole box (the workaround this test
 * replaced) it was 1 for the turned scenes.
 * Reference: the full rebuild (the method's own definition of the step); no physical value is
 * asserted here. */
#include "gmls_stokes_testing.h"
#include "scene.h"
#include "stokes_local_impl.h"

#include <stdlib.h>

typedef struct turn_scene {
  const char *name;
  int n;           /* lattice points per side */
  int nsteps;      /* moves after the first set-up */
  double dx[3];    /* centre move per step */
  double turn;     /* rotation about x per step, rad (from 0.3 rad) */
  double max_frac; /* bound on the share of stencil targets recomputed per step */
  int neighbour;   /* 1: an enriched sphere a = 0.1 held still at (0.75, 0.3, 0.75) beside it */
} turn_scene;

/* max |A - B| / max |A| over the local rows (same pattern asserted); *worst: its row */
static double system_diff(const gmls_linsys *a, const gmls_linsys *b, int *worst) {
  assert_int_equal(a->nlocal, b->nlocal);
  assert_true(a->nnz_local == b->nnz_local);
  for (int r = 0; r <= a->nlocal; r++)
    assert_true(a->rowptr[r] == b->rowptr[r]);
  double amax = 0.0, d = 0.0;
  *worst = -1;
  for (int r = 0; r < a->nlocal; r++) {
    for (long long q = a->rowptr[r]; q < a->rowptr[r + 1]; q++) {
      assert_true(a->col[q] == b->col[q]);
      amax = fmax(amax, fabs(a->val[q]));
      const double e = fabs(a->val[q] - b->val[q]);
      if (e > d) {
        d = e;
        *worst = r;
      }
    }
    const double e = fabs(a->rhs[r] - b->rhs[r]);
    if (e > d) {
      d = e;
      *worst = r;
    }
  }
  return d / amax;
}

static void rot_x(double t, double r[9]) {
  const double c = cos(t), s = sin(t);
  const double m[9] = {1, 0, 0, 0, c, -s, 0, s, c};
  memcpy(r, m, sizeof(m));
}

/* b[0]: the spheroid at its pose of step; b[1] (with a neighbour): the still sphere */
static void body_at(const turn_scene *sc, const susp_shape *sh, const susp_shape *sph, int step,
                    gmls_body *b) {
  memset(b, 0, 2 * sizeof(*b));
  b[1].shape = sph;
  const double c1[3] = {0.75, 0.3, 0.75};
  memcpy(b[1].centre, c1, sizeof(c1));
  b->shape = sh;
  const double c0[3] = {0.45, 0.55, 0.48};
  for (int k = 0; k < 3; k++)
    b->centre[k] = c0[k] + step * sc->dx[k];
  rot_x(0.3 + sc->turn * step, b->rot);
}

static void run_turn(const turn_scene *sc) {
  susp_ctx *ctx = susp_test_ctx();
  gmls_box box;
  tst_box(&box, 0.0, 1.0, 1);
  susp_shape sh, sph;
  assert_int_equal(susp_shape_ellipsoid(ctx, 0.15, 0.15, 0.3, &sh), 0);
  assert_int_equal(susp_shape_sphere(ctx, 0.1, &sph), 0);
  const int nb = 1 + sc->neighbour;
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / sc->n;
  gmls_stokes_opts so;
  gmls_stokes_opts_default(&so);
  so.enrich = GMLS_ENRICH_STOKES;
  gmls_body_input in[2];
  memset(in, 0, sizeof(in));
  in[0].f[1] = -6.0 * M_PI * 0.25;
  in[1].f[1] = -6.0 * M_PI * 0.1;
  gmls_stokes_cloud clp; /* the previous step's cloud and system (local path) */
  gmls_stokes *stp = NULL;
  double frac_max = 0.0;
  const int nsteps = sc->nsteps;
  for (int step = 0; step <= nsteps; step++) {
    gmls_body body[2];
    body_at(sc, &sh, &sph, step, body);
    gmls_stokes_cloud clf, cll;
    assert_int_equal(gmls_stokes_cloud_build(ctx, &box, body, nb, &co, &clf), 0);
    assert_int_equal(gmls_stokes_cloud_build(ctx, &box, body, nb, &co, &cll), 0);
    assert_int_equal(clf.pts.n, cll.pts.n);
    assert_memory_equal(clf.pts.x, cll.pts.x, sizeof(double) * 3 * (size_t)clf.pts.n);
    gmls_stokes *stf = NULL, *stl = NULL;
    assert_int_equal(gmls_stokes_create(ctx, &stf), 0);
    assert_int_equal(gmls_stokes_setup(stf, &clf, body, nb, &so), 0);
    assert_int_equal(gmls_stokes_create(ctx, &stl), 0);
    gmls_point_map map;
    memset(&map, 0, sizeof(map));
    if (stp) {
      assert_int_equal(gmls_point_map_build(ctx, &clp, &cll, &map), 0);
      gmls_stokes_set_reuse(stl, stp, &map);
    }
    assert_int_equal(gmls_stokes_setup(stl, &cll, body, nb, &so), 0);
    gmls_stokes_set_reuse(stl, NULL, NULL);
    int worst = -1;
    const double d = system_diff(gmls_stokes_system(stf), gmls_stokes_system(stl), &worst);
    double dv = 0.0;
    if (step == nsteps) { /* the same matrix gives the same solution: solved once, at the end */
      assert_int_equal(gmls_stokes_solve(stf, in), 0);
      assert_int_equal(gmls_stokes_solve(stl, in), 0);
      for (int b = 0; b < nb; b++) {
        gmls_body_result rf, rl;
        assert_int_equal(gmls_stokes_body(stf, b, &rf), 0);
        assert_int_equal(gmls_stokes_body(stl, b, &rl), 0);
        for (int c = 0; c < 3; c++)
          dv = fmax(dv, fmax(fabs(rf.v[c] - rl.v[c]), fabs(rf.w[c] - rl.w[c])));
      }
    }
    const double frac = stp ? (double)map.computed / (double)(map.reused + map.computed) : 1.0;
    gmls_stokes_info inf, inl;
    gmls_stokes_get_info(stf, &inf);
    gmls_stokes_get_info(stl, &inl);
    printf("%s step %d: %d points, %d guards, stencil targets recomputed %.1f %%, stencils %.3f s "
           "(full "
           "%.3f s), assembly %.3f s (full %.3f s), |A_l - A_f| / |A| = %.2e, |dV|, |dOmega| <= "
           "%.2e\n",
           sc->name, step, cll.pts.n, map.nguard, 100.0 * frac, inl.time.stencils,
           inf.time.stencils, inl.time.assemble, inf.time.assemble, d, dv);
    if (d > 1e-14) { /* where: the point of the worst row, its distance from the centre */
      const int i = worst / 4;
      const double *x = cll.pts.x + 3 * (size_t)i;
      printf("  worst row %d (point %d of %d fluid, %d wall; component %d) at (%.4f %.4f %.4f), "
             "%.4f from the centre\n",
             worst, i, cll.nfluid, cll.nwall, worst % 4, x[0], x[1], x[2],
             sqrt(pow(x[0] - body[0].centre[0], 2) + pow(x[1] - body[0].centre[1], 2) +
                  pow(x[2] - body[0].centre[2], 2)));
    }
    assert_true(d <= 1e-14);
    assert_true(dv <= 1e-12);
    /* guards: the spheroid's old and new pose; the still sphere's shell (its band moved: the
     * fluid point count differs between the steps of this deterministic cloud) */
    if (stp) assert_int_equal(map.nguard, 2 + sc->neighbour);
    if (stp) frac_max = fmax(frac_max, frac);
    gmls_point_map_free(&map);
    gmls_stokes_destroy(&stf);
    gmls_stokes_cloud_free(&clf);
    gmls_stokes_destroy(&stp);
    if (step > 0) gmls_stokes_cloud_free(&clp);
    stp = stl;
    clp = cll;
  }
  printf("%s: largest share recomputed %.3f (bound %.2f)\n", sc->name, frac_max, sc->max_frac);
  assert_true(frac_max < sc->max_frac);
  gmls_stokes_destroy(&stp);
  gmls_stokes_cloud_free(&clp);
  susp_shape_release(&sh);
  susp_shape_release(&sph);
  susp_ctx_destroy(&ctx);
}

/* the scene that showed the stale row; the band (3 h) about the body covers most of the 8 h box,
 * so most stencils are recomputed: measured 58.2 %, bound 0.65 (the share's own scale: an
 * unguarded turn recomputes less, the whole-box guard 100 %) */
static void test_turn_in_place(void **state) {
  (void)state;
  const turn_scene sc = {
      .name = "turned in place, N = 8", .n = 8, .nsteps = 1, .turn = 0.1, .max_frac = 0.65};
  run_turn(&sc);
}

/* translated without turning: it had the same ball guard (its local system differed by 0.46
 * before the fix); measured 61.6 % recomputed, bound 0.7 (the band covers most of the box, as
 * above) */
static void test_move(void **state) {
  (void)state;
  const turn_scene sc = {
      .name = "moved, N = 8", .n = 8, .nsteps = 1, .dx = {0.02, -0.04, 0.01}, .max_frac = 0.7};
  run_turn(&sc);
}

/* the band is a smaller share of the 12 h box: measured 29-30 %, asserted < 0.5 */
static void test_turn_and_move(void **state) {
  (void)state;
  const turn_scene sc = {.name = "turned and moved, N = 12",
                         .n = 12,
                         .nsteps = 1,
                         .dx = {0.02, -0.04, 0.01},
                         .turn = 0.1,
                         .max_frac = 0.5};
  run_turn(&sc);
}

/* beside a still enriched sphere: its band moves with h (the fluid point count changes), so
 * the guard adds the shell between its old and new band (gmls_point_map_guard_enrich); measured
 * 63.0 % recomputed, bound 0.7 */
static void test_turn_beside_still_sphere(void **state) {
  (void)state;
  const turn_scene sc = {.name = "turned and moved beside a still sphere, N = 8",
                         .n = 8,
                         .nsteps = 1,
                         .dx = {0.02, -0.04, 0.01},
                         .turn = 0.1,
                         .max_frac = 0.7,
                         .neighbour = 1};
  run_turn(&sc);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_turn_in_place),
      cmocka_unit_test(test_move),
      cmocka_unit_test(test_turn_and_move),
      cmocka_unit_test(test_turn_beside_still_sphere),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
