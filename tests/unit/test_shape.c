/* Shapes (common/shape.h): the sphere's signed distance and surface quadrature. References:
 * exact area 4 pi a^2, int n dS = 0, int x n^T dS = V I (divergence theorem). */
#include <math.h>
#include <stdlib.h>

#include "shape.h"
#include "susp_test.h"

static void test_sphere_distance(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_shape s;
  assert_int_equal(susp_shape_sphere(ctx, 2.0, &s), 0);
  const double in[3] = {0.5, 0, 0}, out[3] = {0, 3, 4};
  assert_close(susp_shape_signed_distance(&s, in), -1.5, 1e-15);
  assert_close(susp_shape_signed_distance(&s, out), 3.0, 1e-15);
  assert_int_equal(susp_shape_sphere(ctx, -1.0, &s), SUSP_ERR_INPUT);
  susp_ctx_destroy(&ctx);
}

/* Errors of the three moments for n points: area exact by construction; int n and
 * int x n - V I must shrink as n grows (observed rate reported). */
static void moments(const susp_shape *s, int n, double *err_n, double *err_xn) {
  double *p = malloc(sizeof(double) * 3 * n), *nr = malloc(sizeof(double) * 3 * n),
         *w = malloc(sizeof(double) * n);
  assert_int_equal(susp_shape_sample_surface(s, n, p, nr, w), 0);
  double area = 0, in[3] = {0}, xn[9] = {0};
  for (int k = 0; k < n; k++) {
    area += w[k];
    for (int i = 0; i < 3; i++) {
      in[i] += w[k] * nr[3 * k + i];
      for (int j = 0; j < 3; j++)
        xn[3 * i + j] += w[k] * p[3 * k + i] * nr[3 * k + j];
    }
  }
  assert_rel_close(area, susp_shape_area(s), 1e-12);
  const double V = susp_shape_volume(s);
  *err_n = 0;
  *err_xn = 0;
  for (int i = 0; i < 3; i++) {
    *err_n = fmax(*err_n, fabs(in[i]) / susp_shape_area(s));
    for (int j = 0; j < 3; j++)
      *err_xn = fmax(*err_xn, fabs(xn[3 * i + j] - (i == j) * V) / V);
  }
  free(p), free(nr), free(w);
}

static void test_sphere_quadrature(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_shape s;
  assert_int_equal(susp_shape_sphere(ctx, 0.7, &s), 0);
  double en_prev = 0, ex_prev = 0;
  const int ns[4] = {100, 400, 1600, 6400};
  for (int k = 0; k < 4; k++) {
    double en, ex;
    moments(&s, ns[k], &en, &ex);
    if (k > 0)
      print_message("n = %5d  |int n|/A = %.2e (rate %.2f)  |int x n - V I|/V = %.2e (rate %.2f)\n",
                    ns[k], en, log(en_prev / en) / log(4.0), ex, log(ex_prev / ex) / log(4.0));
    en_prev = en;
    ex_prev = ex;
  }
  /* spiral points are not a high-order rule: the moments converge irregularly, observed
   * 1.5e-6 and 4.5e-7 at 6400 points; require 1e-5 there */
  assert_true(en_prev < 1e-5 && ex_prev < 1e-5);
  susp_ctx_destroy(&ctx);
}

static const struct CMUnitTest tests[] = {cmocka_unit_test(test_sphere_distance),
                                          cmocka_unit_test(test_sphere_quadrature)};
SUSP_TEST_MAIN(tests)
