/* Independent check of the FCM two-body resistance for unequal spheres: the 22 x 22 pair
 * mobility (F, T, S) -> (V, Omega, -E) from the periodic FCM solver (fcm_solver_apply, the
 * grid/FFT code, no closed forms) in a large box, with the periodic images corrected, is
 * inverted and read out as the closed forms are (susp_res_fcm), then compared with them and
 * with the seed's fits (Table A.6, lambda = 0.5).
 * Periodic images: with zero mean flow (k = 0 mode removed) the periodic Green's function is
 * the unbounded one plus its regular part, -2.837297/(6 pi mu L) I at the pair's scale
 * (Hasimoto 1959) plus O(r^2/L^3); the constant acts only on the force-velocity blocks (the
 * dipole couplings see its derivatives, zero). It is added back exactly, which leaves O(L^-3):
 * two boxes (L = 12, 24 in units of the large radius) measure that remainder.
 * Seed fits: their gap variable is h / a_large (h = r - a1 - a2), not ours 2h/(a1 + a2): with
 * it they agree; with ours they are off by 10-30% at lambda = 0.5.
 * References: Hasimoto (1959) constant 2.837297; seed Table A.6 (5-coefficient fits in xi,
 * lambda = 0.5, C_0..C_4); the closed forms are the quantity under test. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <lapacke.h>

#include "fcm_periodic.h"
#include "resistance.h"
#include "susp_test.h"
#include "fcm_testing.h"

enum { N = SUSP_RES_MAT_N };

/* Orthonormal strain basis of resistance.h as (11, 12, 13, 22, 23) components. */
static void basis5(int a, double c[5]) {
  const double h = M_SQRT1_2, s6 = 1.0 / sqrt(6.0);
  static const int off[3] = {1, 2, 4}; /* xy, xz, yz */
  memset(c, 0, 5 * sizeof(double));
  if (a < 3)
    c[off[a]] = h;
  else if (a == 3)
    c[0] = h, c[3] = -h;
  else
    c[0] = c[3] = -s6; /* zz = 2/sqrt6 = -(xx + yy) */
}

/* t_b : E for E given as (11, 12, 13, 22, 23) components. */
static double contract5(int b, const double e[5]) {
  double t[5], e33 = -(e[0] + e[3]);
  basis5(b, t);
  double t33 = -(t[0] + t[3]);
  return t[0] * e[0] + t[3] * e[3] + t33 * e33 + 2.0 * (t[1] * e[1] + t[2] * e[2] + t[4] * e[4]);
}

/* Periodic pair mobility m [22][22] (layout of susp_res_matrix, mobility direction) with the
 * Hasimoto constant added back on the F-V blocks. */
static void periodic_mobility(susp_ctx *ctx, double lambda, double xi, double L, double *m) {
  const double Ls[3] = {L, L, L}, r = (1.0 + lambda) * (1.0 + 0.5 * xi);
  fcm_solver *s = fcm_test_solver(ctx, Ls, lambda, 4.0, 1e-14);
  const double pos[6] = {0.5 * L, 0.5 * L, 0.5 * L - 0.5 * r, 0.5 * L, 0.5 * L, 0.5 * L + 0.5 * r};
  const double rad[2] = {1.0, lambda};
  for (int col = 0; col < N; col++) {
    int q = col / 11, k = col % 11;
    double F[6] = {0}, T[6] = {0}, S[10] = {0}, V[6], W[6], E[10];
    if (k < 3)
      F[3 * q + k] = 1.0;
    else if (k < 6)
      T[3 * q + k - 3] = 1.0;
    else
      basis5(k - 6, &S[5 * q]);
    assert_int_equal(fcm_solver_apply(s, 2, pos, rad, F, T, S, V, W, E), 0);
    for (int p = 0; p < 2; p++) {
      for (int i = 0; i < 3; i++) {
        m[(p * 11 + i) * N + col] = V[3 * p + i];
        m[(p * 11 + 3 + i) * N + col] = W[3 * p + i];
      }
      for (int b = 0; b < 5; b++)
        m[(p * 11 + 6 + b) * N + col] = -contract5(b, &E[5 * p]);
    }
  }
  fcm_solver_destroy(&s);
  const double c = 2.837297 / (6.0 * M_PI * L);
  for (int p = 0; p < 2; p++)
    for (int q = 0; q < 2; q++)
      for (int i = 0; i < 3; i++)
        m[(p * 11 + i) * N + q * 11 + i] += c;
}

static void periodic_values(susp_ctx *ctx, double lambda, double xi, double L, susp_res_values *v) {
  double m[N * N];
  lapack_int ipiv[N];
  periodic_mobility(ctx, lambda, xi, L, m);
  for (int i = 0; i < N; i++) /* symmetrise (the solver's map is symmetric to round-off) */
    for (int j = 0; j < i; j++)
      m[i * N + j] = m[j * N + i] = 0.5 * (m[i * N + j] + m[j * N + i]);
  assert_int_equal(LAPACKE_dgetrf(LAPACK_ROW_MAJOR, N, N, m, N, ipiv), 0);
  assert_int_equal(LAPACKE_dgetri(LAPACK_ROW_MAJOR, N, m, N, ipiv), 0);
  susp_res_matrix_readout(m, lambda, v);
}

/* seed Table A.6 (lambda = 0.5), the A and C rows (seed text: the block under the caption
 * of Table A.5, captions follow their tables):
 * C_0..C_4 of R = sum C_k xi^k (the A and C families need no conversion, METHOD.md sec. 4). */
static const struct {
  int fam, mem;
  double c[5];
} seed_a6[] = {
    {SUSP_RES_XA, SUSP_RES_11, {1.8203, -1.5985, 1.9721, -1.4179, 0.43426}},
    {SUSP_RES_XA, SUSP_RES_12, {-1.2116, 1.8621, -2.2338, 1.5998, -0.48906}},
    {SUSP_RES_XA, SUSP_RES_22, {2.0876, -2.2642, 2.8394, -2.0386, 0.62124}},
    {SUSP_RES_XA, SUSP_RES_21, {-1.2116, 1.8621, -2.2338, 1.5998, -0.48906}},
    {SUSP_RES_YA, SUSP_RES_11, {1.2488, -0.52566, 0.68348, -0.50867, 0.15949}},
    {SUSP_RES_YA, SUSP_RES_12, {-0.52189, 0.71072, -0.83422, 0.60794, -0.19021}},
    {SUSP_RES_YA, SUSP_RES_22, {1.3335, -0.78691, 1.0901, -0.83824, 0.26716}},
    {SUSP_RES_YA, SUSP_RES_21, {-0.52189, 0.71071, -0.83422, 0.60793, -0.1902}},
    {SUSP_RES_XC, SUSP_RES_11, {1.0102, -0.035114, 0.056286, -0.045677, 0.014833}},
    {SUSP_RES_XC, SUSP_RES_12, {-0.085619, 0.15693, -0.16199, 0.097944, -0.026266}},
    {SUSP_RES_XC, SUSP_RES_22, {1.0102, -0.035114, 0.056286, -0.045677, 0.014833}},
    {SUSP_RES_XC, SUSP_RES_21, {-0.085623, 0.15695, -0.16204, 0.097983, -0.02628}},
    {SUSP_RES_YC, SUSP_RES_11, {1.1336, -0.38738, 0.55777, -0.42264, 0.13132}},
    {SUSP_RES_YC, SUSP_RES_12, {0.057955, -0.11711, 0.12502, -0.074595, 0.019393}},
    {SUSP_RES_YC, SUSP_RES_22, {1.0591, -0.17132, 0.23628, -0.16935, 0.04996}},
    {SUSP_RES_YC, SUSP_RES_21, {0.057951, -0.11711, 0.12504, -0.07466, 0.019429}},
};

static double seed_fit(const double c[5], double xi) {
  return c[0] + xi * (c[1] + xi * (c[2] + xi * (c[3] + xi * c[4])));
}

/* L^-3 Richardson: f(L) = f + c L^-3 + ..., so f = f(24) + (f(24) - f(12)) / 7. */
static void test_periodic_vs_closed_form(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double ls[] = {0.5, 0.75}, xis[] = {0.1, 0.4, 0.8};
  double worst = 0.0, worst24 = 0.0, worst_seed = 0.0, worst_seed_conv = 0.0, wl = 0, wx = 0;
  char wkey[8] = "";
  for (int il = 0; il < 2; il++)
    for (int ix = 0; ix < 3; ix++) {
      const double lam = ls[il], xi = xis[ix];
      susp_res_values cf, p1, p2, cs;
      assert_int_equal(susp_res_fcm(ctx, lam, xi, 1, &cf), 0);
      /* the seed's gap is h / a_large = xi (1 + lambda) / 2 (docs/resistance.md) */
      assert_int_equal(susp_res_fcm(ctx, lam, 2.0 * xi / (1.0 + lam), 1, &cs), 0);
      periodic_values(ctx, lam, xi, 12.0, &p1);
      periodic_values(ctx, lam, xi, 24.0, &p2);
      for (int f = 0; f < SUSP_RES_NFAMILY; f++)
        for (int m = 0; m < 4; m++) {
          double sc = fmax(fabs(cf.v[f][m]), 1.0);
          double ext = p2.v[f][m] + (p2.v[f][m] - p1.v[f][m]) / 7.0;
          if (fabs(ext - cf.v[f][m]) / sc > worst) {
            worst = fabs(ext - cf.v[f][m]) / sc;
            susp_res_key((susp_res_family)f, m, wkey);
            wl = lam, wx = xi;
          }
          worst24 = fmax(worst24, fabs(p2.v[f][m] - cf.v[f][m]) / sc);
          double sd = NAN;
          if (lam == 0.5)
            for (size_t k = 0; k < sizeof seed_a6 / sizeof seed_a6[0]; k++)
              if (seed_a6[k].fam == f && seed_a6[k].mem == m) sd = seed_fit(seed_a6[k].c, xi);
          if (isfinite(sd)) {
            worst_seed = fmax(worst_seed, fabs(sd - cf.v[f][m]) / fabs(cf.v[f][m]));
            worst_seed_conv = fmax(worst_seed_conv, fabs(sd - cs.v[f][m]) / fabs(cs.v[f][m]));
          }
          if (m == SUSP_RES_11 || m == SUSP_RES_22 || f == SUSP_RES_XA) {
            char key[8];
            susp_res_key((susp_res_family)f, m, key);
            printf("lambda %.2f xi %.2f %s: closed form %.6f, solver L=12 %.6f, L=24 %.6f, "
                   "extrapolated %.6f; seed fit at xi %.5f, closed form at the seed's gap "
                   "%.5f\n",
                   lam, xi, key, cf.v[f][m], p1.v[f][m], p2.v[f][m], ext, sd, cs.v[f][m]);
          }
        }
    }
  printf("max |solver - closed form| / max(|f|,1): L = 24 %.2e, extrapolated %.2e; seed A.6 "
         "(A, C rows) vs closed form: %.3f with our gap, %.4f with the seed's h/a_large\n"
         "largest extrapolated difference: %s at lambda %.2f, xi %.2f\n",
         worst24, worst, worst_seed, worst_seed_conv, wkey, wl, wx);
  fflush(stdout);
  /* Two-level Richardson leaves the O(L^-5) image terms: ~3.4 (r/24)^5 times an O(1)
   * coefficient, 1e-5..4e-4 for r = 1.6..2.5 (the first run measured 1.3e-4 at the largest r,
   * Y12G at lambda 0.75, xi 0.8); the check decides between differences of 10-30%. */
  assert_true(worst < 5e-4);
  assert_true(worst_seed_conv < 5e-3); /* the fits' own quality at lambda = 1 (docs) */
  assert_true(worst_seed > 5e-2);      /* with our gap variable they are off */
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_periodic_vs_closed_form)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof tests / sizeof tests[0]);
}
