/* The mesh path of the spherical container against the analytic spherical container (issue 13;
 * tests/support/gmls_geom_container.h: a sphere a/R = 0.25 at the centre of a container R = 1/2,
 * free under F = 6 pi mu a e_x and T = 8 pi mu a^3 e_z, gmls.enrich = stokes, m = 2, N = 12,
 * h = 1/12, seed 1, direct solve; the mesh: cases/meshes/icosphere.stl, 5120 triangles, mean edge
 * 0.0377 at R = 1/2, 452 wall points from susp_shape_mesh's clustering against 453 Fibonacci
 * points of the analytic sphere).
 *
 * Reference: Haberman & Sayre 1958 / Happel & Brenner 1965 sec. 4-21 (tst_container_k_exact),
 * K(0.25) = 2.104938; Omega exact (1 - l^3) = 0.984375.
 *
 * Cloud (test_mesh_cloud): every fluid point inside the polyhedron at least gap h from it, the wall
 * weights summing to the polyhedron's area to round-off (1e-12 relative), unit normals, every
 * wall point on the polyhedron (its signed distance below 1e-12) and within the mesh's chord
 * error of the sphere R: the vertices are on it and the largest triangle's circumradius is
 * 0.0477 R, so no point of the polyhedron lies deeper than (1 - sqrt(1 - 0.0477^2)) R = 1.14e-3 R
 * (computed from the STL file; asserted |r - R| < 1.2e-3 R, measured 1.12e-3 R).
 *
 * Solve (test_mesh_vs_analytic; measured 2026-12-18): K_h = 2.147980 analytic (+2.05 %), 2.152109
 * mesh (+2.24 %), difference +0.19 %; Omega_z error -1.08e-4 analytic, -1.55e-4 mesh, difference
 * -4.7e-5. The mesh's own geometric error is the polyhedron inscribed in the sphere: its area is
 * measured 0.12 % below 4 pi R^2. Asserted: both K_h errors below 3 % (the accuracy of the
 * enriched scheme at this resolution, validation.test_gmls_stokes_enriched) and the mesh - analytic
 * difference of K_h and of Omega smaller than the analytic path's own error against the exact
 * value (the two paths agree to the discretisation error); the finer runs are in
 * slow.test_gmls_geom_mesh_container_long. */
#include "gmls_geom_container.h"

static void test_mesh_cloud(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double R = 0.5;
  const int N = 12;
  tst_container sc;
  tst_container_init(ctx, R, 0.25 * R, &sc);
  char path[1024];
  tgc_mesh_path(path, sizeof path);
  assert_int_equal(susp_shape_mesh(ctx, path, R, &sc.cont), 0);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / N;
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &sc.box, &sc.body, 1, &co, &cl), 0);
  for (int i = 0; i < cl.nfluid; i++)
    assert_true(-susp_shape_signed_distance(&sc.cont, cl.pts.x + 3 * i) >= co.gap * co.h);
  double area = 0.0, dr = 0.0, dsdf = 0.0;
  for (int i = cl.nfluid; i < cl.nfluid + cl.nwall; i++) {
    const double *x = cl.pts.x + 3 * i, *n = cl.pts.normal + 3 * i;
    assert_true(fabs(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] - 1.0) < 1e-12);
    dr = fmax(dr, fabs(sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) - R));
    dsdf = fmax(dsdf, fabs(susp_shape_signed_distance(&sc.cont, x)));
    area += cl.pts.area[i];
  }
  const double amesh = susp_shape_area(&sc.cont);
  printf("mesh container N = %d: %d fluid, %d wall points; wall weights %.15f (mesh area %.15f, "
         "4 pi R^2 %.15f: %+.2e); largest |r - R| %.2e, |sdf| %.1e\n",
         N, cl.nfluid, cl.nwall, area, amesh, 4.0 * M_PI * R * R,
         amesh / (4.0 * M_PI * R * R) - 1.0, dr, dsdf);
  assert_true(fabs(area / amesh - 1.0) < 1e-12);
  assert_true(dsdf < 1e-12);
  assert_true(dr < 1.2e-3 * R);
  assert_int_equal(cl.nwall, (int)ceil(amesh * N * N));
  gmls_stokes_cloud_free(&cl);
  susp_shape_release(&sc.cont);
  susp_ctx_destroy(&ctx);
}

static void test_mesh_vs_analytic(void **state) {
  (void)state;
  tgc_run an, me;
  tgc_solve(0, 0.25, 12, 2, &an);
  tgc_solve(1, 0.25, 12, 2, &me);
  const double dk = me.k / an.k - 1.0, dw = me.w / an.w - 1.0;
  printf("difference mesh - analytic: K %+.3e, Omega %+.3e (relative)\n", dk, dw);
  assert_true(fabs(an.ek) < 0.03 && fabs(me.ek) < 0.03);
  assert_true(fabs(dk) < fabs(an.ek));
  assert_true(fabs(dw) < fabs(an.ew));
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mesh_cloud),
      cmocka_unit_test(test_mesh_vs_analytic),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
