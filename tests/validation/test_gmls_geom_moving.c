/* Moving bodies with local rebuild (gmls.rebuild = local, gmls/stokes_local_impl.h) against a
 * full rebuild over several steps.
 *
 * 1. System level, N = 8 (h = 0.125), m = 2, F = -6 pi a e_y, moved by (0.02, -0.04, 0.01)
 *    (0.37 h) per step: a free sphere a = 0.25 in the closed unit box (3 moves), an ellipsoid
 *    0.15 x 0.15 x 0.3 turned by 0.1 rad about x per step as it moves (3 moves, with a guard of
 *    h around the body: gmls_point_map_guard), and the sphere in the triply periodic box (the
 *    Hasimoto frame) across the faces x = 0 and z = 1 (2 moves), and the sphere of the first
 *    scene with gmls.enrich = stokes (3 moves), whose stencils near the body depend on its
 *    centre: the local path must recompute the whole enrichment band (enrich_guard in
 *    gmls/stokes.c; without it the systems differ by 0.38 relative, measured). Each step the cloud
 * of a full build and the cloud of the local path (the same builder) are compared point by point
 *    (bit-identical: the jitter of a lattice point is a function of its lattice index), then the
 *    system set up with the previous step's stencils and rows copied where valid is compared
 *    with the one computed whole: same pattern, values and right-hand side equal to 1e-14
 *    relative to the largest entry (measured: 0 in every step), and after the last move V, Omega
 *    of the direct solve equal to 1e-12 (measured 0). Share of stencil targets copied, asserted
 *    as a floor of what was measured (2026-12-17): sphere 54-56 %, ellipsoid 66-68 % (floor
 *    50 %), periodic sphere 33-34 % (floor 25 %), enriched sphere 24-26 % (floor 20 %): the box is
 * only 8 h wide and the rebuilt band is about gap h + move + eps (eps ~ 2.9 h) around the old and
 * new surfaces.
 * 2. Backend level: cases/gmls_settling.ini at N = 8, m = 2 through the gmls backend table with
 *    gmls.rebuild = local and = full, the state advanced by the local run's V (dt = 0.04):
 *    body V and Omega equal to 1e-12 over 3 steps (measured 0: both solve the same matrix).
 * Reference: the full rebuild (the method's own definition of the step); no physical value is
 * asserted here. */
#include "gmls_case_testing.h"
#include "gmls_stokes_testing.h"
#include "scene.h"
#include "stokes_local_impl.h"

#include <stdlib.h>

static void same_cloud(const gmls_stokes_cloud *a, const gmls_stokes_cloud *b) {
  assert_int_equal(a->pts.n, b->pts.n);
  assert_int_equal(a->nfluid, b->nfluid);
  assert_int_equal(a->nwall, b->nwall);
  assert_memory_equal(a->pts.x, b->pts.x, sizeof(double) * 3 * (size_t)a->pts.n);
}

/* max |A - B| / max |A| over the local rows (same pattern asserted) */
static double system_diff(const gmls_linsys *a, const gmls_linsys *b) {
  assert_int_equal(a->nlocal, b->nlocal);
  assert_true(a->nnz_local == b->nnz_local);
  double amax = 0.0, d = 0.0;
  for (int r = 0; r <= a->nlocal; r++)
    assert_true(a->rowptr[r] == b->rowptr[r]);
  for (long long q = 0; q < a->nnz_local; q++) {
    assert_true(a->col[q] == b->col[q]);
    amax = fmax(amax, fabs(a->val[q]));
    d = fmax(d, fabs(a->val[q] - b->val[q]));
  }
  for (int r = 0; r < a->nlocal; r++)
    d = fmax(d, fabs(a->rhs[r] - b->rhs[r]));
  return d / amax;
}

static void rot_x(double t, double r[9]) {
  const double c = cos(t), s = sin(t);
  const double m[9] = {1, 0, 0, 0, c, -s, 0, s, c};
  memcpy(r, m, sizeof(m));
}

/* kind 0: sphere, closed box; 1: turning ellipsoid, closed box; 2: sphere in the triply periodic
 * box (Hasimoto frame) across the faces x = 0 and z = 0 */
static void run_system(int kind) {
  susp_ctx *ctx = susp_test_ctx();
  const int ellipsoid = kind == 1;
  gmls_box box;
  tst_box(&box, 0.0, 1.0, kind != 2);
  susp_shape sh;
  if (ellipsoid)
    assert_int_equal(susp_shape_ellipsoid(ctx, 0.15, 0.15, 0.3, &sh), 0);
  else
    assert_int_equal(susp_shape_sphere(ctx, 0.25, &sh), 0);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 0.125;
  gmls_stokes_opts so;
  gmls_stokes_opts_default(&so);
  if (kind == 3) so.enrich = GMLS_ENRICH_STOKES; /* pose-dependent stencils: enrich_guard */
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  in.f[1] = -6.0 * M_PI * 0.25;
  gmls_stokes_cloud clp; /* the previous step's cloud and system (local path) */
  gmls_stokes *stp = NULL;
  double fmin_copied = 1.0, prev_c[3] = {0, 0, 0};
  const int nsteps = kind == 2 ? 2 : 3;
  for (int step = 0; step <= nsteps; step++) {
    gmls_body body;
    memset(&body, 0, sizeof(body));
    body.shape = &sh;
    const double c0[3] = {0.45, 0.55, 0.48}, c2[3] = {0.06, 0.55, 0.97},
                 dx[3] = {0.02, -0.04, 0.01};
    for (int k = 0; k < 3; k++)
      body.centre[k] = (kind == 2 ? c2[k] : c0[k]) + step * dx[k];
    if (ellipsoid) rot_x(0.3 + 0.1 * step, body.rot);
    gmls_stokes_cloud clf, cll;
    assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &body, 1, &co, &clf), 0);
    assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &body, 1, &co, &cll), 0);
    same_cloud(&clf, &cll);
    gmls_stokes *stf = NULL, *stl = NULL;
    assert_int_equal(gmls_stokes_create(ctx, &stf), 0);
    assert_int_equal(gmls_stokes_setup(stf, &clf, &body, 1, &so), 0);
    assert_int_equal(gmls_stokes_create(ctx, &stl), 0);
    gmls_point_map map;
    memset(&map, 0, sizeof(map));
    if (stp) {
      assert_int_equal(gmls_point_map_build(ctx, &clp, &cll, &map), 0);
      if (ellipsoid) { /* exercise the guard: everything within 0.3 + h of the body recomputed */
        const double rb = susp_shape_bounding_radius(&sh);
        assert_int_equal(gmls_point_map_guard(ctx, &map, prev_c, body.centre, &rb, 1, co.h), 0);
        assert_int_equal(map.nguard, 2);
      }
      gmls_stokes_set_reuse(stl, stp, &map);
    }
    assert_int_equal(gmls_stokes_setup(stl, &cll, &body, 1, &so), 0);
    gmls_stokes_set_reuse(stl, NULL, NULL);
    const double d = system_diff(gmls_stokes_system(stf), gmls_stokes_system(stl));
    gmls_body_result rf, rl;
    memset(&rf, 0, sizeof(rf));
    memset(&rl, 0, sizeof(rl));
    if (step == nsteps) { /* the same matrix gives the same solution: solved once, at the end */
      assert_int_equal(gmls_stokes_solve(stf, &in), 0);
      assert_int_equal(gmls_stokes_solve(stl, &in), 0);
      assert_int_equal(gmls_stokes_body(stf, 0, &rf), 0);
      assert_int_equal(gmls_stokes_body(stl, 0, &rl), 0);
    }
    double dv = 0.0;
    for (int c = 0; c < 3; c++)
      dv = fmax(dv, fmax(fabs(rf.v[c] - rl.v[c]), fabs(rf.w[c] - rl.w[c])));
    const double copied = stp ? (double)map.reused / (double)(map.reused + map.computed) : 0.0;
    gmls_stokes_info inf, inl;
    gmls_stokes_get_info(stf, &inf);
    gmls_stokes_get_info(stl, &inl);
    printf("%s step %d: %d points (%d new), stencils copied %.1f %% (%.3f s, full %.3f s), "
           "|A_l - A_f| / |A| = %.2e, |dV|, |dOmega| <= %.2e\n",
           kind == 1   ? "ellipsoid"
           : kind == 2 ? "periodic sphere"
           : kind == 3 ? "enriched sphere"
                       : "sphere",
           step, cll.pts.n, map.nadded, 100.0 * copied, inl.time.stencils, inf.time.stencils, d,
           dv);
    assert_true(d <= 1e-14);
    assert_true(dv <= 1e-12);
    if (stp) fmin_copied = fmin(fmin_copied, copied);
    gmls_point_map_free(&map);
    gmls_stokes_destroy(&stf);
    gmls_stokes_cloud_free(&clf);
    gmls_stokes_destroy(&stp);
    if (step > 0) gmls_stokes_cloud_free(&clp);
    stp = stl;
    clp = cll;
    memcpy(prev_c, body.centre, sizeof(prev_c));
  }
  /* measured 54 / 66 / 33 / 24 %: N = 8; the enriched sphere recomputes its whole band */
  assert_true(fmin_copied > (kind == 3 ? 0.2 : kind == 2 ? 0.25 : 0.5));
  gmls_stokes_destroy(&stp);
  gmls_stokes_cloud_free(&clp);
  susp_shape_release(&sh);
  susp_ctx_destroy(&ctx);
}

static void test_system_sphere(void **state) {
  (void)state;
  run_system(0);
}

static void test_system_ellipsoid(void **state) {
  (void)state;
  run_system(1);
}

static void test_system_periodic(void **state) {
  (void)state;
  run_system(2);
}

static void test_system_enriched(void **state) {
  (void)state;
  run_system(3);
}

/* cases/gmls_settling.ini at N = 8, m = 2, with gmls.rebuild set */
static susp_options *settling_options(susp_ctx *ctx, const char *rebuild) {
  char kv[64];
  snprintf(kv, sizeof(kv), "gmls.rebuild=%s", rebuild);
  const char *const set[] = {"gmls.points_per_side=8", "gmls.order=2", kv, NULL};
  return tst_case_options(ctx, "gmls_settling.ini", set);
}

static void test_backend_settling(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_options *ol = settling_options(ctx, "local"), *of = settling_options(ctx, "full");
  susp_scene *sc = NULL;
  assert_int_equal(susp_scene_create(ctx, ol, &sc), 0);
  const susp_backend_ops *ops = gmls_stokes_backend();
  void *dl = NULL, *df = NULL;
  assert_int_equal(ops->setup(ctx, sc, ol, &dl), 0);
  assert_int_equal(ops->setup(ctx, sc, of, &df), 0);
  const susp_particles *p = sc->particles;
  assert_int_equal(p->n, 1);
  double pos[3], quat[4] = {1, 0, 0, 0}, radius = p->radius[0];
  memcpy(pos, p->pos, sizeof(pos));
  double force[3] = {0, -6.0 * M_PI * 0.25, 0}, torque[3] = {0, 0, 0};
  susp_loads l = {force, torque};
  const double dt = 0.04;
  for (int step = 0; step < 3; step++) {
    susp_state s = {1, step * dt, pos, quat, &radius};
    double vl[3], wl[3], vf[3], wf[3];
    susp_motion ml, mf;
    memset(&ml, 0, sizeof(ml));
    memset(&mf, 0, sizeof(mf));
    ml.vel = vl;
    ml.omega = wl;
    mf.vel = vf;
    mf.omega = wf;
    assert_int_equal(ops->mobility(dl, &s, &l, &ml), 0);
    assert_int_equal(ops->mobility(df, &s, &l, &mf), 0);
    double d = 0.0;
    for (int c = 0; c < 3; c++)
      d = fmax(d, fmax(fabs(vl[c] - vf[c]), fabs(wl[c] - wf[c])));
    printf("backend step %d: y = %.4f, V_y local %.12f full %.12f, max |d(V, Omega)| = %.2e\n",
           step, pos[1], vl[1], vf[1], d);
    assert_true(d <= 1e-12);
    for (int c = 0; c < 3; c++)
      pos[c] += dt * vl[c];
  }
  ops->destroy(&dl);
  ops->destroy(&df);
  susp_scene_destroy(&sc);
  susp_options_destroy(&ol);
  susp_options_destroy(&of);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_system_sphere),    cmocka_unit_test(test_system_ellipsoid),
      cmocka_unit_test(test_system_periodic),  cmocka_unit_test(test_system_enriched),
      cmocka_unit_test(test_backend_settling),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
