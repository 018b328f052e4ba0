/* GMLS Stokes in a spherical container under refinement (slow; set-up and references of
 * tests/validation/test_gmls_stokes_container.c): sphere at the centre of a container R = 1/2,
 * l = a / R = 0.5 and 0.25, m = 3, N = 8, 12, 16, free under F = 6 pi mu a e_x and
 * T = 8 pi mu a^3 e_z. Exact: K = (1 - l^5) / (1 - 9/4 l + 5/2 l^3 - 9/4 l^5 + l^6) (Haberman &
 * Sayre 1958; Happel & Brenner 1965 §4.22), Omega ratio 1 - l^3.
 * Measured (2026-12-17, after the near-body cloud fix of gmls/stokes_cloud.c): l = 0.5:
 * U0 / V = 1.582, 3.302, 4.153 (K = 7.294), Omega ratio 1.320, 0.970, 0.893 (0.875); l = 0.25:
 * 0.521, 0.896, 1.071 (K = 2.105), -11.21, 1.575, 1.171 (0.984).
 * NOT converged (the sphere has a = 2 h at N = 16 for l = 0.25). Asserted: both errors shrink
 * monotonically with N for each l (the documented trend). */
#include "gmls_stokes_testing.h"

static void run(int N, double l, double *k, double *w) {
  susp_ctx *ctx = susp_test_ctx();
  const double R = 0.5, a = l * R;
  tst_container sc;
  tst_container_init(ctx, R, a, &sc);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / N;
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &sc.box, &sc.body, 1, &co, &cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = 3;
  gmls_body_input in;
  gmls_body_result r;
  gmls_stokes_info info;
  gmls_stokes *st = tst_container_solve(ctx, &sc, &cl, &o, a, &in, &r, &info);
  *k = 1.0 / r.v[0];
  *w = r.w[2];
  const double K = tst_container_k_exact(l);
  printf("l = %.2f N = %2d: U0 / V = %.4f (K %.4f), Omega ratio %.4f (%.4f), points %d, %.1f s\n",
         l, N, *k, K, *w, 1.0 - l * l * l, info.npoints, info.time.total);
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

static void test_refine(void **state) {
  (void)state;
  const double ls[2] = {0.5, 0.25};
  const int Ns[3] = {8, 12, 16};
  for (int il = 0; il < 2; il++) {
    const double l = ls[il], W = 1.0 - l * l * l;
    const double K = tst_container_k_exact(l);
    double ek[3], ew[3];
    for (int n = 0; n < 3; n++) {
      double k, w;
      run(Ns[n], l, &k, &w);
      ek[n] = fabs(k / K - 1.0);
      ew[n] = fabs(w / W - 1.0);
    }
    assert_true(ek[1] < ek[0] && ek[2] < ek[1]);
    assert_true(ew[1] < ew[0] && ew[2] < ew[1]);
  }
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_refine),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
