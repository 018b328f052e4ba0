/* GMLS Stokes, sphere settling in a closed box with near-body refinement (seed §7.1.3.2; label
 * slow): radius a = 0.25 at the centre of [-1/2, 1/2]^3 (walls on all faces), F = (0, -6 pi mu a
 * U0, 0), U0 = 1, mu = 1, m = 3, h = 1/12, fluid spacing refine_h = h, h/2, h/3 at the sphere
 * growing back to h over 3 h; the wall-correction factor K = U0 / |V_y|.
 * Why refinement: the drag defect of the closed container (docs/accuracy_cost_gmls_stokes.md,
 * "Boundary treatments": the body Neumann datum needs one-sided second derivatives on a sphere
 * only 3 h in radius; the concentric-sphere container at a/R = 0.5 converges to -8.9 % at h/3 and
 * -2.6 % at h/4 this way). No published value for the sphere at the centre of a cube was found;
 * the inscribed concentric spherical container (R = 1/2, a/R = 0.5) has K = 7.2941 (Williams
 * 1915; Haberman & Sayre 1958; Happel & Brenner 1965 §4-21), an upper bound for the cube, which
 * holds that sphere and more fluid (the drag decreases as the container grows: Helmholtz minimum
 * dissipation).
 * Measured: the table this test prints (docs/accuracy_cost_gmls_stokes.md, "Settling with
 * refinement"). Asserted: the free-body rows, V along -y, 1 < K < 7.2941 at every level, K growing
 * (the approach from below, as in the container) and the change shrinking with the surface
 * spacing (a converging sequence; the limit is estimated in the doc, not asserted). */
#include "gmls_stokes_testing.h"

static double settle(double refine, gmls_stokes_info *info) {
  const double a = 0.25, F = 6.0 * M_PI * a, h = 1.0 / 12.0;
  susp_ctx *ctx = susp_test_ctx();
  gmls_box box;
  tst_box(&box, -0.5, 0.5, 1);
  susp_shape sph;
  assert_int_equal(susp_shape_sphere(ctx, a, &sph), 0);
  gmls_body body;
  memset(&body, 0, sizeof(body));
  body.shape = &sph;
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = h;
  if (refine < 1.0) {
    co.refine_h = refine * h;
    co.refine_width = 3.0 * h;
  }
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &body, 1, &co, &cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = 3;
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, &body, 1, &o), 0);
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  in.f[1] = -F;
  assert_int_equal(gmls_stokes_solve(st, &in), 0);
  gmls_body_result r;
  assert_int_equal(gmls_stokes_body(st, 0, &r), 0);
  gmls_stokes_get_info(st, info);
  for (int c = 0; c < 3; c++) {
    assert_close(r.f[c], -in.f[c], 1e-9 * F);
    assert_close(r.t[c], 0.0, 1e-9 * F);
  }
  assert_true(r.v[1] < 0.0);
  assert_true(fabs(r.v[0]) < 1e-2 * fabs(r.v[1]) && fabs(r.v[2]) < 1e-2 * fabs(r.v[1]));
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
  return 1.0 / fabs(r.v[1]);
}

static void test_settling_refined(void **state) {
  (void)state;
  const double refs[3] = {1.0, 0.5, 1.0 / 3.0}, F = 6.0 * M_PI * 0.25;
  double K[3];
  printf("| surface spacing | points | surface points | K = U0/|V_y| | change | wall force y / "
         "(6 pi a) | s |\n");
  for (int q = 0; q < 3; q++) {
    gmls_stokes_info info;
    K[q] = settle(refs[q], &info);
    printf("| h/%.0f | %d | %d | %.4f | %.3f | %.4f | %.1f |\n", 1.0 / refs[q], info.npoints,
           info.nsurface, K[q], q ? K[q] - K[q - 1] : 0.0, info.wall_force[1] / F, info.time.total);
    fflush(stdout);
    assert_true(K[q] > 1.0 && K[q] < 7.2941);
  }
  assert_true(K[0] < K[1] && K[1] < K[2]);
  assert_true(K[2] - K[1] < K[1] - K[0]);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_settling_refined),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
