/* Shapes (common/shape.h): signed distances and surface quadratures of the sphere, capsule and
 * torus. References: the exact distances (elementary geometry: the distance to a segment, to a
 * circle), the exact areas and volumes (sphere 4 pi a^2, 4/3 pi a^3; capsule 2 pi r l + 4 pi r^2,
 * pi r^2 l + 4/3 pi r^3; torus 4 pi^2 R r, 2 pi^2 R r^2: Pappus' theorems), int n dS = 0 and
 * int x n^T dS = V I (divergence theorem). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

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

static void test_capsule_torus_distance(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_shape c, t;
  assert_int_equal(susp_shape_capsule(ctx, 0.5, 2.0, &c), 0);
  const double c_pts[4][3] = {{0, 0, 2}, {1, 0, 0.3}, {0, 0, 0}, {0.3, 0.4, -1.0}};
  const double c_sd[4] = {0.5, 0.5, -0.5, 0.0}; /* segment z in [-1, 1], radius 0.5 */
  for (int k = 0; k < 4; k++)
    assert_close(susp_shape_signed_distance(&c, c_pts[k]), c_sd[k], 1e-15);
  assert_close(susp_shape_bounding_radius(&c), 1.5, 1e-15);
  assert_int_equal(susp_shape_torus(ctx, 2.0, 0.5, &t), 0);
  const double t_pts[4][3] = {{2, 0, 0}, {0, 0, 0}, {0, 3, 0}, {-2, 0, 1}};
  const double t_sd[4] = {-0.5, 1.5, 0.5, 0.5}; /* centre circle radius 2, tube 0.5 */
  for (int k = 0; k < 4; k++)
    assert_close(susp_shape_signed_distance(&t, t_pts[k]), t_sd[k], 1e-15);
  assert_close(susp_shape_bounding_radius(&t), 2.5, 1e-15);
  assert_int_equal(susp_shape_capsule(ctx, 0.0, 1.0, &c), SUSP_ERR_INPUT);
  assert_int_equal(susp_shape_torus(ctx, 1.0, 1.0, &t), SUSP_ERR_INPUT); /* a horn torus */
  susp_ctx_destroy(&ctx);
}

/* Every sample lies on the surface (signed distance 0) with the outward normal equal to the
 * distance's gradient (central differences, step 1e-6: error O(1e-12) + round-off 1e-10). */
static void check_samples_on_surface(const susp_shape *s, int n) {
  double *p = malloc(sizeof(double) * 3 * n), *nr = malloc(sizeof(double) * 3 * n),
         *w = malloc(sizeof(double) * n);
  assert_int_equal(susp_shape_sample_surface(s, n, p, nr, w), 0);
  const double h = 1e-6;
  for (int k = 0; k < n; k++) {
    assert_true(fabs(susp_shape_signed_distance(s, p + 3 * k)) < 1e-14);
    assert_true(w[k] > 0.0);
    for (int d = 0; d < 3; d++) {
      double xp[3] = {p[3 * k], p[3 * k + 1], p[3 * k + 2]}, xm[3];
      memcpy(xm, xp, sizeof xm);
      xp[d] += h;
      xm[d] -= h;
      const double g =
          (susp_shape_signed_distance(s, xp) - susp_shape_signed_distance(s, xm)) / (2.0 * h);
      assert_close(g, nr[3 * k + d], 1e-8);
    }
  }
  free(p), free(nr), free(w);
}

/* The capsule and torus quadratures: samples on the surface, area exact, int n dA = 0 to
 * round-off (each ring sums its azimuthal modes exactly), int x n^T dA - V I second order in the
 * band width, i.e. O(1/n). Measured (capsule r = 0.5, l = 2; torus R = 2, r = 0.5) at n = 400,
 * 1600, 6400 are printed; required: |int n|/A < 1e-14, the x n^T error below 2e-3 at 6400
 * points (capsule measured 7.1e-4) and falling at least like n^-0.9 (log_4 of the ratio). */
static void test_capsule_torus_quadrature(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_shape sh[2];
  assert_int_equal(susp_shape_capsule(ctx, 0.5, 2.0, &sh[0]), 0);
  assert_int_equal(susp_shape_torus(ctx, 2.0, 0.5, &sh[1]), 0);
  assert_rel_close(susp_shape_area(&sh[0]), 2.0 * M_PI * 0.5 * 2.0 + 4.0 * M_PI * 0.25, 1e-15);
  assert_rel_close(susp_shape_volume(&sh[0]), M_PI * 0.25 * 2.0 + 4.0 / 3.0 * M_PI * 0.125, 1e-15);
  assert_rel_close(susp_shape_area(&sh[1]), 4.0 * M_PI * M_PI * 2.0 * 0.5, 1e-15);
  assert_rel_close(susp_shape_volume(&sh[1]), 2.0 * M_PI * M_PI * 2.0 * 0.25, 1e-15);
  for (int q = 0; q < 2; q++) {
    check_samples_on_surface(&sh[q], 500);
    const int ns[3] = {400, 1600, 6400};
    double en = 0, ex = 0, ex_prev = 0;
    for (int k = 0; k < 3; k++) {
      moments(&sh[q], ns[k], &en, &ex);
      print_message("%s n = %5d  |int n|/A = %.2e  |int x n - V I|/V = %.2e\n", sh[q].ops->name,
                    ns[k], en, ex);
      assert_true(en < 1e-14);
      if (k > 0) assert_true(ex <= 1e-15 || log(ex_prev / ex) / log(4.0) >= 0.9);
      ex_prev = ex;
    }
    assert_true(ex < 2e-3);
  }
  susp_ctx_destroy(&ctx);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_sphere_distance), cmocka_unit_test(test_sphere_quadrature),
    cmocka_unit_test(test_capsule_torus_distance), cmocka_unit_test(test_capsule_torus_quadrature)};
SUSP_TEST_MAIN(tests)
