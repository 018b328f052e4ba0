/* Chebyshev building blocks of the channel solver (fcm/channel_cheb.c).
 * References (exact derivations): T_n(eta) = cos(n acos eta); (D^2 - lam) sin(3 eta + 1/2) =
 * -(9 + lam) sin(3 eta + 1/2); Clenshaw-Curtis integrates polynomials of degree <= N exactly
 * (int_-1^1 eta^m = 2 / (m + 1) for even m) and int_-1^1 exp(eta) = e - 1/e. */
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "susp_test.h"

#include "channel.h"

static double cheb_eval(int N, const double *a, double eta) {
  const double th = acos(fmax(-1.0, fmin(1.0, eta)));
  double s = 0.0;
  for (int n = 0; n <= N; n++)
    s += a[n] * cos(n * th);
  return s;
}

/* Chebyshev coefficients of g by interpolation at the Gauss-Lobatto points (O(N^2), test only). */
static void cheb_interp(int N, double (*g)(double, void *), void *arg, double *a) {
  for (int k = 0; k <= N; k++) {
    double s = 0.0;
    for (int j = 0; j <= N; j++) {
      const double w = (j == 0 || j == N) ? 0.5 : 1.0;
      s += w * g(cos(M_PI * j / N), arg) * cos(M_PI * j * k / N);
    }
    a[k] = s * 2.0 / N / ((k == 0 || k == N) ? 2.0 : 1.0);
  }
}

static double g_sin(double eta, void *arg) {
  const double lam = *(const double *)arg;
  return -(9.0 + lam) * sin(3.0 * eta + 0.5);
}

/* Smooth solution with inhomogeneous boundary values, lam from 0 to 1e6 (k H / 2 up to 1000).
 * The unknowns are the coefficients of u'' = f + lam u, the difference of two O(lam) terms
 * when u = O(1), so the absolute error bound is eps lam |B^2| ~ eps lam / 4 on top of
 * round-off (measured: 1e-15 for lam <= 100, 1.3e-14 at 1e4, 4.8e-12 at 1e6; the channel
 * grids of the tests and benchmarks have lam <= 1e4). */
static void test_helmholtz_smooth(void **state) {
  (void)state;
  const int N = 40;
  const double lams[] = {0.0, 1.0, 100.0, 1e4, 1e6};
  double *f = calloc(N + 1, sizeof(double)), *u = calloc(N + 1, sizeof(double));
  double *w = calloc(FCM_CHEB_HELM_WORK(N), sizeof(double));
  for (size_t i = 0; i < sizeof lams / sizeof lams[0]; i++) {
    double lam = lams[i];
    cheb_interp(N, g_sin, &lam, f);
    fcm_cheb_helmholtz(N, lam, f, sin(3.5), sin(-2.5), u, w);
    double err = 0.0;
    for (int j = 0; j <= 200; j++) {
      const double eta = -1.0 + j / 100.0;
      err = fmax(err, fabs(cheb_eval(N, u, eta) - sin(3.0 * eta + 0.5)));
    }
    if (err > 1e-13 + DBL_EPSILON * lam / 4.0) fail_msg("lam = %g: max error %.3g", lam, err);
  }
  free(f);
  free(u);
  free(w);
}

/* A boundary layer: (D^2 - lam) u = 0, u(+-1) = 1 has u = cosh(sqrt(lam) eta) / cosh(sqrt(lam));
 * with sqrt(lam) = 30 and N = 96 it is resolved to round-off. */
static void test_helmholtz_boundary_layer(void **state) {
  (void)state;
  const int N = 96;
  const double q = 30.0, lam = q * q;
  double *f = calloc(N + 1, sizeof(double)), *u = calloc(N + 1, sizeof(double));
  double *w = calloc(FCM_CHEB_HELM_WORK(N), sizeof(double));
  fcm_cheb_helmholtz(N, lam, f, 1.0, 1.0, u, w);
  double err = 0.0;
  for (int j = 0; j <= 400; j++) {
    const double eta = -1.0 + j / 200.0;
    err = fmax(err, fabs(cheb_eval(N, u, eta) - cosh(q * eta) / cosh(q)));
  }
  assert_true(err < 1e-13);
  free(f);
  free(u);
  free(w);
}

/* The mode solves' fast paths (fcm_cheb_helm_refactor, fcm_cheb_helm_solve2) do the same
 * operations as fcm_cheb_helm_factor and two fcm_cheb_helm_solve calls, so their results are
 * equal bit for bit (reference: those two functions, themselves checked above), for even and
 * odd N and a plan first factored at another lam (as the channel's one plan is reused over
 * the modes). */
static void test_helmholtz_fast_paths(void **state) {
  (void)state;
  for (int N = 40; N <= 41; N++) {
    const double lam = 37.5;
    double *plan = calloc(FCM_CHEB_HELM_PLAN(N), sizeof(double));
    double *ref = calloc(FCM_CHEB_HELM_PLAN(N), sizeof(double));
    double *f = calloc(2 * (N + 1), sizeof(double)), *u = calloc(4 * (N + 1), sizeof(double));
    double *w = calloc(2 * (N + 1), sizeof(double));
    fcm_cheb_helm_factor(N, 0.0, plan);
    fcm_cheb_helm_refactor(N, lam, plan);
    fcm_cheb_helm_factor(N, lam, ref);
    for (size_t i = 0; i < FCM_CHEB_HELM_PLAN(N); i++)
      assert_true(plan[i] == ref[i]);
    for (int k = 0; k <= N; k++) { /* two unrelated right-hand sides */
      f[k] = sin(1.0 + k) / (1.0 + k);
      f[N + 1 + k] = cos(0.3 * k) / (1.0 + k * k);
    }
    const double g0[2] = {0.25, -1.5}, g1[2] = {2.0, 0.75};
    double *u0 = u, *u1 = u + (N + 1), *v0 = u + 2 * (N + 1), *v1 = u + 3 * (N + 1);
    fcm_cheb_helm_solve2(N, plan, f, f + N + 1, g0, g1, u0, u1, w);
    fcm_cheb_helm_solve(N, ref, f, g0[0], g0[1], v0, w);
    fcm_cheb_helm_solve(N, ref, f + N + 1, g1[0], g1[1], v1, w);
    for (int k = 0; k <= N; k++) {
      assert_true(u0[k] == v0[k]);
      assert_true(u1[k] == v1[k]);
    }
    free(plan);
    free(ref);
    free(f);
    free(u);
    free(w);
  }
}

/* d/deta of T_5 = 5 U_4 = 5 (T_0 + 2 T_2 + 2 T_4) (Chebyshev identity) */
static void test_derivative(void **state) {
  (void)state;
  double a[7] = {0, 0, 0, 0, 0, 1, 0}, b[7];
  fcm_cheb_derivative(6, a, b);
  const double ref[7] = {5, 0, 10, 0, 10, 0, 0};
  for (int k = 0; k < 7; k++)
    assert_close(b[k], ref[k], 1e-14);
}

static void test_cc_weights(void **state) {
  (void)state;
  for (int N = 4; N <= 64; N *= 2) {
    double *w = calloc(N + 1, sizeof(double));
    fcm_cheb_cc_weights(N, w);
    for (int m = 0; m <= N; m += 2) {
      double s = 0.0;
      for (int j = 0; j <= N; j++)
        s += w[j] * pow(cos(M_PI * j / N), m);
      assert_close(s, 2.0 / (m + 1), 1e-14);
    }
    if (N == 64) {
      double s = 0.0;
      for (int j = 0; j <= N; j++)
        s += w[j] * exp(cos(M_PI * j / N));
      assert_close(s, exp(1.0) - exp(-1.0), 1e-14);
    }
    free(w);
  }
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_helmholtz_smooth),     cmocka_unit_test(test_helmholtz_boundary_layer),
      cmocka_unit_test(test_helmholtz_fast_paths), cmocka_unit_test(test_derivative),
      cmocka_unit_test(test_cc_weights),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
