/* GMLS Stokes, one body (seed §7.1.3.2 set-up, coarse): a sphere of radius a = 0.25 at the centre
 * of a closed unit box under F = (0, -6 pi mu a U0, 0), U0 = 1, N = 8, m = 2.
 *  - free body: the traction quadrature of the returned solution gives F_h = -F and T_h = 0 to
 *    the solver tolerance (asserted |F_h + F|, |T_h| < 1e-9 |F|; the direct solve's relative
 *    residual is ~1e-14), and the settling is along -y (|V_x|, |V_z| < 1e-2 |V_y|: symmetry,
 *    broken only by the cloud);
 *  - held body with the V, Omega of the free solve: the returned F_h, T_h reproduce the load
 *    (same discrete operator; asserted to 1e-8 |F|), the mobility/resistance duality;
 *  - the wall-correction factor U0 / |V_y| is printed (converged values: slow test). */
#include "gmls_stokes_testing.h"

static void test_free_held(void **state) {
  (void)state;
  const double a = 0.25, F = 6.0 * M_PI * a;
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  in.f[1] = -F;
  tst_sphere_run fr, hr;
  tst_sphere(8, 2, a, NULL, 0, &in, &fr);
  tst_print_run("free, settling", 8, 2, &fr);
  printf("  wall-correction factor U0 / |V_y| = %.4f\n", 1.0 / fabs(fr.res.v[1]));
  for (int c = 0; c < 3; c++) {
    assert_close(fr.res.f[c], -in.f[c], 1e-9 * F);
    assert_close(fr.res.t[c], 0.0, 1e-9 * F);
  }
  assert_true(fr.res.v[1] < 0.0);
  assert_true(fabs(fr.res.v[0]) < 1e-2 * fabs(fr.res.v[1]));
  assert_true(fabs(fr.res.v[2]) < 1e-2 * fabs(fr.res.v[1]));
  gmls_body_input hin;
  memset(&hin, 0, sizeof(hin));
  memcpy(hin.v, fr.res.v, sizeof(hin.v));
  memcpy(hin.w, fr.res.w, sizeof(hin.w));
  tst_sphere(8, 2, a, NULL, 1, &hin, &hr);
  tst_print_run("held", 8, 2, &hr);
  for (int c = 0; c < 3; c++) {
    assert_close(hr.res.f[c], -in.f[c], 1e-8 * F);
    assert_close(hr.res.t[c], 0.0, 1e-8 * F);
    assert_close(hr.res.v[c], fr.res.v[c], 0.0);
  }
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_free_held),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
