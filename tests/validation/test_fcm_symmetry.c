/* Properties of the discrete FCM operator (DESIGN.md practice 12).
 *
 * - Symmetry and positive definiteness of the grand mobility (F, T, S) -> (V, Omega, -E):
 *   spreading and envelope integration are exact adjoints on the grid and the Fourier Stokes
 *   multiplier is real, even and positive for k != 0, so M = J^T L J is symmetric to
 *   round-off and positive definite (exact property of the scheme).
 * - Translation invariance: shifting every particle by a fraction of a cell changes the
 *   answer only through the grid's aliasing error, which for Gaussians is of order
 *   exp(-pi^2 sigma^2 / h^2) (the spectrum of the spread-interpolate product at the Nyquist
 *   wave number pi/h): with sigma_D = 0.4547 a_min that is eps = 2.9e-4 at a_min/h = 2 and
 *   1.1e-8 at a_min/h = 3. The change between two shifted copies is bounded by the sum of
 *   their errors, 2 eps, the bound asserted below.
 */
#include <math.h>
#include <stdlib.h>

#include "susp_test.h"
#include "fcm_testing.h"

/* Deterministic pseudo-random numbers in [0, 1) (a 64-bit LCG; no global state). */
static double rnd(unsigned long long *st) {
  *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*st >> 11) * (1.0 / 9007199254740992.0);
}

/* Random non-overlapping spheres with radii in [0.8, 1.2] in a box of side L. */
static void random_config(int n, double L, unsigned long long seed, double *pos, double *rad) {
  unsigned long long st = seed;
  for (int i = 0; i < n; i++) {
    for (int tries = 0;; tries++) {
      rad[i] = 0.8 + 0.4 * rnd(&st);
      for (int k = 0; k < 3; k++)
        pos[3 * i + k] = L * rnd(&st);
      int ok = 1;
      for (int j = 0; j < i && ok; j++) {
        double d2 = 0.0;
        for (int k = 0; k < 3; k++) {
          double d = pos[3 * i + k] - pos[3 * j + k];
          d -= L * nearbyint(d / L);
          d2 += d * d;
        }
        ok = sqrt(d2) > rad[i] + rad[j] + 0.1;
      }
      if (ok || tries > 10000) break;
    }
  }
}

/* y = M x for x = (F [n][3], T [n][3], S [n][5]) packed as [11 n]; y = (V, Omega, -E). */
static void grand_apply(fcm_solver *s, int n, const double *pos, const double *rad, const double *x,
                        double *y) {
  assert_int_equal(
      fcm_solver_apply(s, n, pos, rad, x, x + 3 * n, x + 6 * n, y, y + 3 * n, y + 6 * n), 0);
  for (int k = 6 * n; k < 11 * n; k++)
    y[k] = -y[k];
}

/* x . y with the Frobenius pairing for the stresslet block (S : E over all 9 components). */
static double pairing(int n, const double *x, const double *y) {
  double s = 0.0;
  for (int k = 0; k < 6 * n; k++)
    s += x[k] * y[k];
  for (int i = 0; i < n; i++) {
    const double *a = x + 6 * n + 5 * i, *b = y + 6 * n + 5 * i;
    s += a[0] * b[0] + a[3] * b[3] + (a[0] + a[3]) * (b[0] + b[3]) +
         2.0 * (a[1] * b[1] + a[2] * b[2] + a[4] * b[4]);
  }
  return s;
}

static void test_products_symmetric(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const int n = 40;
  const double L = 14.0, Ls[3] = {L, L * 1.25, L};
  fcm_solver *s = fcm_test_solver(ctx, Ls, 0.8, 2.0, 1e-10);
  double *pos = calloc(3 * n, sizeof *pos), *rad = calloc(n, sizeof *rad);
  double *x = calloc(11 * n, sizeof *x), *y = calloc(11 * n, sizeof *y);
  double *Mx = calloc(11 * n, sizeof *Mx), *My = calloc(11 * n, sizeof *My);
  for (unsigned long long seed = 1; seed <= 3; seed++) {
    random_config(n, L, seed, pos, rad);
    unsigned long long st = 99 + seed;
    for (int k = 0; k < 11 * n; k++) {
      x[k] = 2.0 * rnd(&st) - 1.0;
      y[k] = 2.0 * rnd(&st) - 1.0;
    }
    grand_apply(s, n, pos, rad, x, Mx);
    grand_apply(s, n, pos, rad, y, My);
    const double xMy = pairing(n, x, My), yMx = pairing(n, y, Mx);
    const double xMx = pairing(n, x, Mx), yMy = pairing(n, y, My);
    print_message("seed %llu: x.My = %.15e, y.Mx = %.15e, rel asym %.2e; x.Mx = %.4e, y.My = "
                  "%.4e\n",
                  seed, xMy, yMx, fabs(xMy - yMx) / sqrt(xMx * yMy), xMx, yMy);
    assert_true(fabs(xMy - yMx) <= 1e-12 * sqrt(xMx * yMy));
    assert_true(xMx > 0.0 && yMy > 0.0);
  }
  free(pos), free(rad), free(x), free(y), free(Mx), free(My);
  fcm_solver_destroy(&s);
  susp_ctx_destroy(&ctx);
}

/* Build the whole 11n x 11n matrix for a few particles: symmetric and Cholesky-positive. */
static void test_matrix_positive_definite(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const int n = 5, m = 11 * n;
  const double L = 10.0, Ls[3] = {L, L, L};
  fcm_solver *s = fcm_test_solver(ctx, Ls, 0.8, 2.0, 1e-10);
  double pos[15], rad[5];
  random_config(n, L, 7, pos, rad);
  double *M = calloc((size_t)m * m, sizeof *M), *x = calloc(m, sizeof *x),
         *y = calloc(m, sizeof *y);
  /* Gram matrix G_ij = pairing(e_i, M e_j): symmetric and positive definite exactly when M
   * is self-adjoint and positive for the pairing. */
  for (int j = 0; j < m; j++) {
    for (int k = 0; k < m; k++)
      x[k] = (k == j);
    grand_apply(s, n, pos, rad, x, y);
    for (int i = 0; i < m; i++) {
      for (int k = 0; k < m; k++)
        x[k] = (k == i);
      M[(size_t)i * m + j] = pairing(n, x, y);
    }
  }
  double asym = 0.0, big = 0.0;
  for (int i = 0; i < m; i++)
    for (int j = 0; j < m; j++) {
      asym = fmax(asym, fabs(M[(size_t)i * m + j] - M[(size_t)j * m + i]));
      big = fmax(big, fabs(M[(size_t)i * m + j]));
    }
  /* Cholesky: every pivot positive. */
  double minpiv = INFINITY;
  for (int k = 0; k < m; k++) {
    double d = M[(size_t)k * m + k];
    for (int p = 0; p < k; p++)
      d -= M[(size_t)k * m + p] * M[(size_t)k * m + p];
    assert_true(d > 0.0);
    minpiv = fmin(minpiv, d);
    d = sqrt(d);
    M[(size_t)k * m + k] = d;
    for (int i = k + 1; i < m; i++) {
      double v = M[(size_t)i * m + k];
      for (int p = 0; p < k; p++)
        v -= M[(size_t)i * m + p] * M[(size_t)k * m + p];
      M[(size_t)i * m + k] = v / d;
    }
  }
  print_message("%d x %d grand mobility: max asymmetry / max entry = %.2e, smallest Cholesky "
                "pivot %.3e\n",
                m, m, asym / big, minpiv);
  assert_true(asym <= 1e-13 * big);
  free(M), free(x), free(y);
  fcm_solver_destroy(&s);
  susp_ctx_destroy(&ctx);
}

/* Mobility with forces, torques and the rigidity constraint, then again with every particle
 * shifted by (0.31, 0.47, 0.73) cells. */
static double translation_change(susp_ctx *ctx, double ppr) {
  const int n = 10;
  const double L = 12.0, Ls[3] = {L, L, L};
  fcm_solver *s = fcm_test_solver(ctx, Ls, 0.8, ppr, 1e-12); /* a_min = 0.8 */
  double pos[30], rad[10], F[30], T[30], V[2][30], W[2][30], S[2][50], h[3];
  random_config(n, L, 11, pos, rad);
  unsigned long long st = 5;
  for (int k = 0; k < 3 * n; k++) {
    F[k] = 2 * rnd(&st) - 1;
    T[k] = 2 * rnd(&st) - 1;
  }
  fcm_solver_grid(s, NULL, h);
  const double A[9] = {0, 1, 0, 0, 0, 0, 0, 0, 0};
  for (int t = 0; t < 2; t++) {
    if (t)
      for (int i = 0; i < n; i++)
        for (int k = 0; k < 3; k++)
          pos[3 * i + k] += (0.31 + 0.16 * k) * h[k];
    const fcm_problem pb = {n,   pos, rad, F, T, A, SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET,
                            NULL};
    susp_motion out = {V[t], W[t], S[t], {0}, NULL};
    assert_int_equal(fcm_solver_warm_start_set(s, 0, NULL), 0);
    assert_int_equal(fcm_solver_mobility(s, &pb, &out), 0);
    assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
    /* u_inf = A x moves with the particles: remove it from the comparison. */
    for (int i = 0; i < n; i++)
      V[t][3 * i] -= pos[3 * i + 1];
  }
  const double dv = fcm_test_rel_diff(V[1], V[0], 3 * n), dw = fcm_test_rel_diff(W[1], W[0], 3 * n);
  const double ds = fcm_test_rel_diff(S[1], S[0], 5 * n);
  print_message("a/h = %.1f: relative change V %.2e, Omega %.2e, S %.2e\n", ppr, dv, dw, ds);
  fcm_solver_destroy(&s);
  return fmax(dv, fmax(dw, ds));
}

static void test_translation_invariance(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double sd = 1.0 / cbrt(6.0 * sqrt(M_PI));
  for (int t = 0; t < 2; t++) {
    const double ppr = 2.0 + t, bound = 2.0 * exp(-M_PI * M_PI * sd * sd * ppr * ppr);
    const double change = translation_change(ctx, ppr);
    print_message("a/h = %.1f: bound 2 exp(-pi^2 sigma_D^2/h^2) = %.2e\n", ppr, bound);
    assert_true(change < bound);
  }
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_products_symmetric),
      cmocka_unit_test(test_matrix_positive_definite),
      cmocka_unit_test(test_translation_invariance),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof tests / sizeof tests[0]);
}
