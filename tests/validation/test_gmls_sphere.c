/* Surface quadrature on the Fibonacci sphere (gmls_cloud_sphere: equal weights 4 pi R^2 / n).
 * Exact values: area 4 pi R^2 (exact by construction of the weights), int n dA = 0 and
 * int (x - c) n^T dA = V I with V = 4/3 pi R^3 (divergence theorem). The test measures the
 * least-squares convergence rate in n over n = 200 .. 51200 (the Fibonacci errors oscillate, so
 * two-point rates are meaningless) and asserts at least first order in n (h^2, h ~ n^-1/2);
 * observed: about 1.5 for int n and 1.8 for int x n. */
#include "gmls_test_util.h"

static void moments(const gmls_cloud *s, const double c[3], double *area, double *en, double *exn,
                    double R) {
  double a = 0, n[3] = {0, 0, 0}, xn[3][3] = {{0}};
  for (int i = 0; i < s->n; i++) {
    a += s->area[i];
    for (int k = 0; k < 3; k++) {
      n[k] += s->area[i] * s->normal[3 * i + k];
      for (int l = 0; l < 3; l++)
        xn[k][l] += s->area[i] * (s->x[3 * i + k] - c[k]) * s->normal[3 * i + l];
    }
  }
  const double V = 4.0 / 3.0 * M_PI * R * R * R;
  *area = fabs(a - 4 * M_PI * R * R) / (4 * M_PI * R * R);
  *en = 0;
  *exn = 0;
  for (int k = 0; k < 3; k++) {
    *en = fmax(*en, fabs(n[k]) / (4 * M_PI * R * R));
    for (int l = 0; l < 3; l++)
      *exn = fmax(*exn, fabs(xn[k][l] - (k == l) * V) / V);
  }
}

static void test_sphere_quadrature(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double c[3] = {0.3, -0.2, 0.7}, R = 0.8;
  const int ns[5] = {200, 800, 3200, 12800, 51200};
  double ea[5], en[5], ex[5];
  for (int r = 0; r < 5; r++) {
    gmls_cloud s;
    assert_int_equal(gmls_cloud_sphere(ctx, ns[r], c, R, &s), 0);
    for (int i = 0; i < s.n; i++) {
      double nn = 0, rr = 0;
      for (int k = 0; k < 3; k++) {
        nn += s.normal[3 * i + k] * s.normal[3 * i + k];
        rr += pow(s.x[3 * i + k] - c[k], 2);
      }
      assert_close(nn, 1.0, 1e-14);
      assert_close(sqrt(rr), R, 1e-14);
    }
    moments(&s, c, &ea[r], &en[r], &ex[r], R);
    printf("  n = %6d: |area err|/A %.2e  |int n|/A %.2e  |int x n - V I|/V %.2e\n", ns[r], ea[r],
           en[r], ex[r]);
    gmls_cloud_free(&s);
  }
  double sx = 0, sxx = 0, syn = 0, sxyn = 0, syx = 0, sxyx = 0;
  for (int r = 0; r < 5; r++) {
    const double x = log((double)ns[r]);
    sx += x;
    sxx += x * x;
    syn += log(en[r]);
    sxyn += x * log(en[r]);
    syx += log(ex[r]);
    sxyx += x * log(ex[r]);
  }
  const double rn = -(5 * sxyn - sx * syn) / (5 * sxx - sx * sx);
  const double rx = -(5 * sxyx - sx * syx) / (5 * sxx - sx * sx);
  printf("  least-squares rates in n: int n %.2f, int x n %.2f (relative area error %.1e: "
         "round-off)\n",
         rn, rx, ea[4]);
  assert_true(ea[4] < 1e-12);
  assert_true(rn >= 1.0 && rx >= 1.0);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_sphere_quadrature)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
