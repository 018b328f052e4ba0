/* The superellipsoid |x/a|^p + |y/b|^p + |z/c|^p = 1 (common/shape.h). References: p = 2 is the
 * ellipsoid (volume 4/3 pi abc; area from susp_shape_ellipsoid, which matches Legendre's closed
 * form to 1e-12, docs/shapes.md); the volume of the unit l^p ball, (2 Gamma(1 + 1/p))^3 /
 * Gamma(1 + 3/p) (Dirichlet's integral); the area of the superball (a = b = c = 1) by an
 * independent quadrature in this file: 48 copies of the graph z(x, y) = (1 - x^p - y^p)^(1/p)
 * over the triangle 0 <= y <= x, x^p <= z^p (where z is the largest coordinate), nested 96-point
 * Gauss-Legendre (smooth integrand for even p; it gives 4 pi at p = 2 to 1e-13); the box limit
 * (area 24, volume 8 for the superball as p grows); the divergence theorem int x . n dA = 3 V and
 * int n dA = 0 for the sampled surface. */
#include <math.h>
#include <stdlib.h>

#include "shape.h"
#include "susp_test.h"

enum { NGL = 96 };

static void gl_nodes(double *z, double *w) { /* Gauss-Legendre on [-1, 1], Newton on P_NGL */
  for (int i = 0; i < NGL; i++) {
    double x = cos(M_PI * (i + 0.75) / (NGL + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; it++) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= NGL; k++) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = NGL * (x * p1 - p0) / (x * x - 1.0);
      x -= p1 / dp;
    }
    z[i] = x;
    w[i] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
}

/* Area of the unit superball by the graph integral described at the top. */
static double superball_area_reference(double p) {
  double z[NGL], w[NGL];
  gl_nodes(z, w);
  const double ymax = pow(3.0, -1.0 / p);
  double sum = 0.0;
  for (int i = 0; i < NGL; i++) {
    const double y = 0.5 * ymax * (z[i] + 1.0), wy = 0.5 * ymax * w[i];
    const double X = pow(0.5 * (1.0 - pow(y, p)), 1.0 / p);
    for (int j = 0; j < NGL; j++) {
      const double x = y + 0.5 * (X - y) * (z[j] + 1.0), wx = 0.5 * (X - y) * w[j];
      const double zz = pow(1.0 - pow(x, p) - pow(y, p), 1.0 / p);
      const double zx = pow(x / zz, p - 1.0), zy = pow(y / zz, p - 1.0);
      sum += wy * wx * sqrt(1.0 + zx * zx + zy * zy);
    }
  }
  return 48.0 * sum;
}

/* Sampled moments: |sum w - A| / A, |sum w n| / A, |sum w x . n / 3 - V| / V, and the largest
 * |g(x) - 1| (points on the surface) and |n . grad g / |grad g| - 1| (normals). */
static void sampled(const susp_shape *s, int n, double err[5]) {
  double *x = malloc(sizeof(double) * 3 * n), *nr = malloc(sizeof(double) * 3 * n),
         *w = malloc(sizeof(double) * n);
  assert_non_null(x);
  assert_non_null(nr);
  assert_non_null(w);
  assert_int_equal(susp_shape_sample_surface(s, n, x, nr, w), 0);
  const double *a = s->param, p = s->param[3];
  double A = 0, in[3] = {0}, xn = 0, on = 0, nn = 0;
  for (int k = 0; k < n; k++) {
    double g = 0, gr[3], gn = 0, dot = 0;
    for (int i = 0; i < 3; i++) {
      const double y = fabs(x[3 * k + i]) / a[i];
      g += pow(y, p);
      gr[i] = copysign(pow(y, p - 1.0) / a[i], x[3 * k + i]);
      gn += gr[i] * gr[i];
      dot += gr[i] * nr[3 * k + i];
      in[i] += w[k] * nr[3 * k + i];
      xn += w[k] * x[3 * k + i] * nr[3 * k + i];
    }
    A += w[k];
    on = fmax(on, fabs(g - 1.0));
    nn = fmax(nn, fabs(dot / sqrt(gn) - 1.0));
  }
  const double Aex = susp_shape_area(s), V = susp_shape_volume(s);
  err[0] = fabs(A - Aex) / Aex;
  err[1] = sqrt(in[0] * in[0] + in[1] * in[1] + in[2] * in[2]) / Aex;
  err[2] = fabs(xn / 3.0 - V) / V;
  err[3] = on;
  err[4] = nn;
  free(x), free(nr), free(w);
}

/* p = 2 is the ellipsoid: volume exact, area against susp_shape_ellipsoid; the sampled area and
 * the divergence-theorem volume converge as n grows. */
static void test_superellipsoid_p2_is_ellipsoid(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_shape s, e;
  assert_int_equal(susp_shape_superellipsoid(ctx, 1.0, 0.7, 0.4, 2.0, &s), 0);
  assert_int_equal(susp_shape_ellipsoid(ctx, 1.0, 0.7, 0.4, &e), 0);
  assert_rel_close(susp_shape_volume(&s), 4.0 / 3.0 * M_PI * 0.28, 1e-14);
  assert_rel_close(susp_shape_area(&s), susp_shape_area(&e), 1e-12);
  assert_rel_close(susp_shape_bounding_radius(&s), 1.0, 1e-15);
  double prev[5] = {0};
  const int ns[3] = {400, 1600, 6400};
  for (int k = 0; k < 3; k++) {
    double err[5];
    sampled(&s, ns[k], err);
    print_message("p = 2  n = %4d  area %.2e  int n %.2e  volume %.2e  on-surface %.1e  "
                  "normal %.1e\n",
                  ns[k], err[0], err[1], err[2], err[3], err[4]);
    assert_true(err[3] < 1e-12 && err[4] < 1e-12);
    /* x . n dA = abc dOmega for the linear image of the sphere: the volume is exact */
    assert_true(err[2] < 1e-13);
    if (k > 0) assert_true(err[0] < prev[0]);
    for (int i = 0; i < 5; i++)
      prev[i] = err[i];
  }
  /* spiral points: the odd moment int n converges irregularly (8.2e-5, 1.0e-6, 1.2e-6 measured,
   * as for the sphere in test_shape.c); the area at about O(n^-2) (3.2e-9 at n = 6400) */
  assert_true(prev[0] < 1e-8 && prev[1] < 1e-5);
  susp_ctx_destroy(&ctx);
}

/* The superball's area against the independent graph quadrature, its volume against Dirichlet's
 * formula through the sampled surface, and the box limit. */
static void test_superball_area_volume(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  assert_rel_close(superball_area_reference(2.0), 4.0 * M_PI, 1e-13); /* the reference itself */
  const double ps[5] = {2.0, 4.0, 8.0, 16.0, 32.0};
  double a_prev = 0.0, v_prev = 0.0;
  for (int k = 0; k < 5; k++) {
    susp_shape s;
    assert_int_equal(susp_shape_superellipsoid(ctx, 1.0, 1.0, 1.0, ps[k], &s), 0);
    const double A = susp_shape_area(&s), Aref = superball_area_reference(ps[k]);
    const double V = susp_shape_volume(&s), g = 2.0 * tgamma(1.0 + 1.0 / ps[k]);
    print_message("p = %4.0f  area %.12f  reference %.12f  rel %.1e  volume %.10f  (box: 24, 8)\n",
                  ps[k], A, Aref, fabs(A - Aref) / Aref, V);
    assert_rel_close(A, Aref, 1e-12); /* measured <= 5e-14 */
    assert_rel_close(V, g * g * g / tgamma(1.0 + 3.0 / ps[k]), 1e-14);
    assert_true(A > a_prev && A < 24.0 && V > v_prev && V < 8.0); /* towards the box */
    a_prev = A;
    v_prev = V;
    /* bounding radius: the corner direction (1, 1, 1) 3^(-1/p) */
    assert_rel_close(susp_shape_bounding_radius(&s), sqrt(3.0) * pow(3.0, -1.0 / ps[k]), 1e-14);
  }
  /* p = 1000: within 1 % of the box (the edges are rounded on a scale ~ 1/p) */
  susp_shape s;
  assert_int_equal(susp_shape_superellipsoid(ctx, 1.0, 1.0, 1.0, 1000.0, &s), 0);
  print_message("p = 1000  area %.6f  volume %.6f\n", susp_shape_area(&s), susp_shape_volume(&s));
  assert_true(fabs(susp_shape_area(&s) - 24.0) < 0.01 * 24.0);
  assert_true(fabs(susp_shape_volume(&s) - 8.0) < 0.01 * 8.0);
  susp_ctx_destroy(&ctx);
}

/* The sampled surface of a p = 4 superellipsoid: points on the surface, normals along the
 * gradient, weights converging to the area and the divergence theorem to the exact volume. */
static void test_superellipsoid_sampling_converges(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_shape s;
  assert_int_equal(susp_shape_superellipsoid(ctx, 0.5, 0.3, 0.8, 4.0, &s), 0);
  double prev[5] = {0};
  const int ns[3] = {400, 1600, 6400};
  for (int k = 0; k < 3; k++) {
    double err[5];
    sampled(&s, ns[k], err);
    print_message("p = 4  n = %4d  area %.2e  int n %.2e  volume %.2e  on-surface %.1e  "
                  "normal %.1e\n",
                  ns[k], err[0], err[1], err[2], err[3], err[4]);
    assert_true(err[3] < 1e-12 && err[4] < 1e-12);
    if (k > 0) assert_true(err[0] < prev[0] && err[2] < prev[2]);
    for (int i = 0; i < 5; i++)
      prev[i] = err[i];
  }
  assert_true(prev[0] < 1e-3 && prev[1] < 1e-3 && prev[2] < 1e-3);
  susp_ctx_destroy(&ctx);
}

/* Signed distance: exact for a sphere (p = 2, a = b = c), the right sign, and first order
 * accurate near the surface: x_s + t n is at distance t from a convex body (n the normal at x_s)
 * for t > 0. */
static void test_superellipsoid_distance(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_shape s;
  assert_int_equal(susp_shape_superellipsoid(ctx, 0.6, 0.6, 0.6, 2.0, &s), 0);
  const double x1[3] = {0.1, -0.2, 0.3}, x2[3] = {1.0, 2.0, -2.0};
  assert_close(susp_shape_signed_distance(&s, x1), sqrt(0.14) - 0.6, 1e-15);
  assert_close(susp_shape_signed_distance(&s, x2), 3.0 - 0.6, 1e-14);
  assert_int_equal(susp_shape_superellipsoid(ctx, 0.5, 0.3, 0.8, 6.0, &s), 0);
  const int n = 200;
  double x[600], nr[600], w[200], worst = 0.0;
  assert_int_equal(susp_shape_sample_surface(&s, n, x, nr, w), 0);
  const double t = 1e-3;
  for (int k = 0; k < n; k++) {
    double y[3], z[3];
    for (int i = 0; i < 3; i++) {
      y[i] = x[3 * k + i] + t * nr[3 * k + i];
      z[i] = x[3 * k + i] - t * nr[3 * k + i];
    }
    const double dy = susp_shape_signed_distance(&s, y), dz = susp_shape_signed_distance(&s, z);
    assert_true(dy > 0.0 && dz < 0.0);
    worst = fmax(worst, fabs(dy - t) / t);
  }
  print_message("p = 6: max |d(x_s + t n) - t| / t = %.2e at t = %g\n", worst, t);
  assert_true(worst < 0.05); /* O(t kappa): kappa up to ~ p / a near the rounded edges */
  const double centre[3] = {0, 0, 0};
  assert_true(susp_shape_signed_distance(&s, centre) < 0.0);
  assert_int_equal(susp_shape_superellipsoid(ctx, 1, 1, 1, 1.5, &s), SUSP_ERR_INPUT);
  assert_int_equal(susp_shape_superellipsoid(ctx, 1, 0, 1, 4, &s), SUSP_ERR_INPUT);
  susp_ctx_destroy(&ctx);
}

static const struct CMUnitTest tests[] = {cmocka_unit_test(test_superellipsoid_p2_is_ellipsoid),
                                          cmocka_unit_test(test_superball_area_volume),
                                          cmocka_unit_test(test_superellipsoid_sampling_converges),
                                          cmocka_unit_test(test_superellipsoid_distance)};

SUSP_TEST_MAIN(tests)
