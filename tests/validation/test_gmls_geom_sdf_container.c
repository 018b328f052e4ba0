/* Containers given by a signed distance function (gmls_box.container, docs/gmls_domains.md):
 *
 * 1. The C API route for a user SDF container: a user signed distance (susp_shape_sdf) of the
 *    sphere of radius R = 1/2 paired with a point set of its wall (gmls_box.container_surface,
 *    susp_shape_point_set of the sphere's own Fibonacci points) must give the very cloud of the
 *    analytic spherical container (the same lattice kept by the same depth test, the same wall
 *    points), and therefore the same solve: the sphere a/R = 0.25 at the centre under F and T
 *    (tests/support/gmls_geom_container.h's scene, N = 8, m = 2, enriched). Asserted: every point
 *    equal to round-off (1e-14) and V, Omega equal to 1e-10 relative (the same matrix up to the
 *    round-off of the two distance functions in the gap test).
 * 2. Bad input: a bare SDF container (no surface sampling) and a wall point set that is not on
 *    the container (radius 0.9 R) are input errors (SUSP_ERR_INPUT); so is a container leaving
 *    the box.
 * 3. The constriction vessel (susp_shape_waisted_capsule, R = 1/2, l = 1, waist w = R/2, the
 *    gmls.container = constriction shape of cases/gmls_constriction.ini): the signed distance at
 *    the centre is -w and on the axis beyond the caps |z| - (l/2 + R) (exact); at 2000 random
 *    points it is never larger in magnitude than the distance to any of 20000 sampled surface
 *    points and within their spacing of the nearest; the sampled points lie on its zero level set
 *    (1e-10); the weights sum to its area (1e-12 relative); the divergence theorem
 *    (1/3) sum w x . n gives the exact volume (4/3 pi R^3 + pi l (R^2 - R d + 3 d^2 / 8), d = R -
 *    w) to the sampling's second-order error (measured -1.56e-3 at n = 452, -3.4e-4 at
 *    n = 4 x 452: asserted < 2e-3 and falling by 3.5x or more, order > 1.8); and its cloud at
 *    N = 12 has every fluid point inside, at least gap h from the wall. */
#include "gmls_geom_container.h"

static double user_sphere_sdf(const double x[3], void *user) {
  const double R = *(const double *)user;
  return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) - R;
}

static void sdf_vs_analytic_cloud(susp_ctx *ctx, int N, gmls_stokes_cloud *an,
                                  gmls_stokes_cloud *us, tst_container *sc, susp_shape *sdf,
                                  susp_shape *surf, double *R, double **buf) {
  const double a = 0.25 * *R;
  tst_container_init(ctx, *R, a, sc);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / N;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &sc->box, &sc->body, 1, &co, an), 0);
  /* the user route: the SDF and its wall points (the count the analytic container uses) */
  const int n = an->nwall;
  *buf = malloc(sizeof(double) * 7 * (size_t)n); /* [n][3] points, [n][3] normals, [n] weights */
  assert_non_null(*buf);
  double *p = *buf, *nr = p + 3 * n, *w = nr + 3 * n;
  assert_int_equal(susp_shape_sample_surface(&sc->cont, n, p, nr, w), 0);
  assert_int_equal(susp_shape_sdf(ctx, user_sphere_sdf, R, *R, sdf), 0);
  assert_int_equal(susp_shape_point_set(ctx, n, p, nr, w, surf), 0);
  gmls_box box = sc->box;
  box.container = sdf;
  box.container_surface = surf;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &sc->body, 1, &co, us), 0);
}

static void test_user_sdf_route(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  double R = 0.5, *buf = NULL;
  tst_container sc;
  susp_shape sdf, surf;
  gmls_stokes_cloud an, us;
  sdf_vs_analytic_cloud(ctx, 8, &an, &us, &sc, &sdf, &surf, &R, &buf);
  assert_int_equal(us.pts.n, an.pts.n);
  assert_int_equal(us.nfluid, an.nfluid);
  assert_int_equal(us.nwall, an.nwall);
  double dx = 0.0;
  for (int i = 0; i < 3 * an.pts.n; i++)
    dx = fmax(dx, fabs(us.pts.x[i] - an.pts.x[i]) + fabs(us.pts.normal[i] - an.pts.normal[i]));
  printf("user SDF container, N = 8: %d points (%d fluid, %d wall) as the analytic one, largest "
         "coordinate / normal difference %.1e\n",
         us.pts.n, us.nfluid, us.nwall, dx);
  assert_true(dx < 1e-14);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.enrich = GMLS_ENRICH_STOKES;
  gmls_body_input in;
  gmls_body_result ra, ru;
  gmls_stokes_info info;
  const double a = 0.25 * R;
  gmls_stokes *st = tst_container_solve(ctx, &sc, &an, &o, a, &in, &ra, &info);
  gmls_stokes_destroy(&st);
  st = tst_container_solve(ctx, &sc, &us, &o, a, &in, &ru, &info);
  gmls_stokes_destroy(&st);
  printf("  V_x analytic %.15f, user SDF %.15f; Omega_z %.15f, %.15f\n", ra.v[0], ru.v[0], ra.w[2],
         ru.w[2]);
  assert_true(fabs(ru.v[0] / ra.v[0] - 1.0) < 1e-10);
  assert_true(fabs(ru.w[2] / ra.w[2] - 1.0) < 1e-10);
  gmls_stokes_cloud_free(&an);
  gmls_stokes_cloud_free(&us);
  free(buf);
  susp_ctx_destroy(&ctx);
}

static void test_bad_containers(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  double R = 0.5;
  const double a = 0.125;
  tst_container sc;
  tst_container_init(ctx, R, a, &sc);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / 8;
  gmls_stokes_cloud cl;
  susp_shape sdf, surf, small;
  assert_int_equal(susp_shape_sdf(ctx, user_sphere_sdf, &R, R, &sdf), 0);
  gmls_box box = sc.box;
  box.container = &sdf; /* no surface sampling of its own */
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &sc.body, 1, &co, &cl), SUSP_ERR_INPUT);
  printf("bare SDF: %s\n", susp_error_message(ctx));
  susp_error_clear(ctx);
  /* wall points of a smaller sphere: not the container's wall */
  enum { NS = 200 };
  double p[3 * NS], nr[3 * NS], w[NS];
  assert_int_equal(susp_shape_sphere(ctx, 0.9 * R, &small), 0);
  assert_int_equal(susp_shape_sample_surface(&small, NS, p, nr, w), 0);
  assert_int_equal(susp_shape_point_set(ctx, NS, p, nr, w, &surf), 0);
  box.container_surface = &surf;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &sc.body, 1, &co, &cl), SUSP_ERR_INPUT);
  printf("foreign wall points: %s\n", susp_error_message(ctx));
  susp_error_clear(ctx);
  /* the analytic container moved so that it leaves the box */
  box = sc.box;
  box.container_centre[0] = 0.1;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &sc.body, 1, &co, &cl), SUSP_ERR_INPUT);
  printf("container leaving the box: %s\n", susp_error_message(ctx));
  susp_error_clear(ctx);
  susp_ctx_destroy(&ctx);
}

/* The volume of the constriction vessel by the divergence theorem on n sampled points. */
static double vessel_volume_error(const susp_shape *s, int n) {
  double *p = malloc(sizeof(double) * 7 * (size_t)n);
  assert_non_null(p);
  double *nr = p + 3 * n, *w = nr + 3 * n, v = 0.0, area = 0.0, dmax = 0.0;
  assert_int_equal(susp_shape_sample_surface(s, n, p, nr, w), 0);
  for (int q = 0; q < n; q++) {
    v += w[q] *
         (p[3 * q] * nr[3 * q] + p[3 * q + 1] * nr[3 * q + 1] + p[3 * q + 2] * nr[3 * q + 2]) / 3.0;
    area += w[q];
    dmax = fmax(dmax, fabs(susp_shape_signed_distance(s, p + 3 * q)));
    const double nn =
        nr[3 * q] * nr[3 * q] + nr[3 * q + 1] * nr[3 * q + 1] + nr[3 * q + 2] * nr[3 * q + 2];
    assert_true(fabs(nn - 1.0) < 1e-12);
  }
  free(p);
  const double ev = v / susp_shape_volume(s) - 1.0, ea = area / susp_shape_area(s) - 1.0;
  printf("vessel n = %d: volume by the divergence theorem %+.3e relative, weights vs area "
         "%+.1e, largest |sdf| on the points %.1e\n",
         n, ev, ea, dmax);
  assert_true(fabs(ea) < 1e-12);
  assert_true(dmax < 1e-10);
  return fabs(ev);
}

static void test_constriction_shape(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double R = 0.5, l = 1.0, wr = 0.25;
  susp_shape s;
  assert_int_equal(susp_shape_waisted_capsule(ctx, R, l, wr, &s), 0);
  const double d = R - wr;
  const double vex = 4.0 / 3.0 * M_PI * R * R * R + M_PI * l * (R * R - R * d + 0.375 * d * d);
  assert_true(fabs(susp_shape_volume(&s) - vex) < 1e-14);
  const double o[3] = {0, 0, 0}, top[3] = {0, 0, 1.3}, bot[3] = {0, 0, -1.2};
  assert_true(fabs(susp_shape_signed_distance(&s, o) + wr) < 1e-12);
  assert_true(fabs(susp_shape_signed_distance(&s, top) - (1.3 - l / 2 - R)) < 1e-12);
  assert_true(fabs(susp_shape_signed_distance(&s, bot) - (1.2 - l / 2 - R)) < 1e-12);
  assert_int_equal(susp_shape_waisted_capsule(ctx, R, l, 1.2 * R, &s), SUSP_ERR_INPUT);
  susp_error_clear(ctx);
  assert_int_equal(susp_shape_waisted_capsule(ctx, R, l, wr, &s), 0);
  /* against the distance to a fine sampling */
  enum { NF = 20000, NX = 2000 };
  double *p = malloc(sizeof(double) * 7 * NF);
  assert_non_null(p);
  assert_int_equal(susp_shape_sample_surface(&s, NF, p, p + 3 * NF, p + 6 * NF), 0);
  const double spacing = sqrt(susp_shape_area(&s) / NF);
  uint64_t st = 12345;
  double worst = 0.0;
  for (int i = 0; i < NX; i++) {
    double x[3];
    for (int k = 0; k < 3; k++) { /* splitmix64 draws in the box [-0.7, 0.7]^2 x [-1.2, 1.2] */
      uint64_t z = (st += 0x9e3779b97f4a7c15ULL);
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      z ^= z >> 31;
      x[k] = ((double)(z >> 11) * 0x1.0p-53 - 0.5) * (k < 2 ? 1.4 : 2.4);
    }
    double best = INFINITY;
    for (int q = 0; q < NF; q++) {
      const double dx = x[0] - p[3 * q], dy = x[1] - p[3 * q + 1], dz = x[2] - p[3 * q + 2];
      best = fmin(best, dx * dx + dy * dy + dz * dz);
    }
    best = sqrt(best);
    const double sd = fabs(susp_shape_signed_distance(&s, x));
    assert_true(sd <= best + 1e-12);
    worst = fmax(worst, best - sd);
  }
  free(p);
  printf("vessel sdf vs %d sampled points (spacing %.4f): nearest point at most %.4f farther\n", NF,
         spacing, worst);
  assert_true(worst < spacing);
  const double e1 = vessel_volume_error(&s, 452), e4 = vessel_volume_error(&s, 4 * 452);
  /* measured -1.56e-3 and -3.4e-4 (ratio 4.6: second order in the spacing) */
  assert_true(e1 < 2e-3 && e4 < e1 / 3.5);
  /* its cloud: the vessel along z in the box [0, 1] x [0, 1] x [0, 2] */
  gmls_box box;
  memset(&box, 0, sizeof(box));
  box.hi[0] = box.hi[1] = 1.0;
  box.hi[2] = 2.0;
  box.container = &s;
  box.container_centre[0] = box.container_centre[1] = 0.5;
  box.container_centre[2] = 1.0;
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / 12;
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, NULL, 0, &co, &cl), 0);
  for (int i = 0; i < cl.nfluid; i++) {
    const double *x = cl.pts.x + 3 * i, y[3] = {x[0] - 0.5, x[1] - 0.5, x[2] - 1.0};
    assert_true(-susp_shape_signed_distance(&s, y) >= co.gap * co.h);
  }
  printf("vessel cloud N = 12: %d fluid, %d wall points\n", cl.nfluid, cl.nwall);
  assert_int_equal(cl.nwall, (int)ceil(susp_shape_area(&s) * 144.0));
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_user_sdf_route),
      cmocka_unit_test(test_bad_containers),
      cmocka_unit_test(test_constriction_shape),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
