/* The twin-multipole recurrences reproduce the exact series coefficients f_k(lambda).
 * References: seed App. A.3 (coefficients C_k, which are Jeffrey & Onishi 1984 Table 1 /
 * Jeffrey 1992 Table 1 written out; the seed's Y^B and Y^G carry a factor 2/3 outside),
 * checked at lambda = 1/2 and 3 as exact rationals. Known seed typos (METHOD.md sec. 4) are
 * used in their corrected form and marked. */
#include <math.h>

#include "resistance_test.h"
#include "susp_test.h"

/* the shared fixture (tests/support/resistance_test.h) with 24 terms */
static const fixture *get(void **state) {
  return res_fixture_get(state, 24);
}

/* polynomial sum_i c[i] l^(i + e) */
static double poly(const double *c, int n, int e, double l) {
  double s = 0.0;
  for (int i = n - 1; i >= 0; i--)
    s = s * l + c[i];
  return s * pow(l, e);
}

static void check(const fixture *f, susp_res_family fam, int member, int k, const double *c, int n,
                  int e, double div) {
  const double ls[2] = {0.5, 3.0};
  for (int i = 0; i < 2; i++) {
    double want = poly(c, n, e, ls[i]) / div;
    double got = susp_res_twin_fk(f->tw, fam, member, k, ls[i]);
    if (!(fabs(got - want) <= 1e-12 * (fabs(want) + 1.0)))
      fail_msg("%s member %d f_%d(%g) = %.15g, want %.15g", susp_res_family_name(fam), member, k,
               ls[i], got, want);
  }
}

static void test_xa(void **state) {
  const fixture *f = get(state);
  /* seed App. A.3 X_A: C_4, C_10, C_5, C_11 */
  check(f, SUSP_RES_XA, SUSP_RES_11, 4, (double[]){-24, 81, 36}, 3, 1, 1);
  check(f, SUSP_RES_XA, SUSP_RES_11, 10,
        (double[]){2304, 20736, 42804, 115849, 76176, 39264, 20736, 2304}, 8, 2, 1);
  check(f, SUSP_RES_XA, SUSP_RES_12, 5, (double[]){72, 243, 72}, 3, 2, 1);
  check(f, SUSP_RES_XA, SUSP_RES_12, 11,
        (double[]){4608, 46656, 108912, 269100, 319899, 269100, 108912, 46656, 4608}, 9, 2, 1);
}

static void test_ya_yb(void **state) {
  const fixture *f = get(state);
  /* seed App. A.3 Y_A C_8, C_9 */
  check(f, SUSP_RES_YA, SUSP_RES_11, 8, (double[]){71424, 136352, 126369, -3744, 165888, 73728}, 6,
        2, 256);
  check(f, SUSP_RES_YA, SUSP_RES_12, 9,
        (double[]){294912, 580608, 967088, 766179, 967088, 580608, 294912}, 7, 2, 512);
  /* seed App. A.3 Y_B C_10, C_9 (the seed's 2/3 outside the bracket excluded) */
  check(f, SUSP_RES_YB, SUSP_RES_12, 10,
        (double[]){-221184, -497664, -1905696, -1125603, -2816256, -373248, -147456}, 7, 2, 128);
  check(f, SUSP_RES_YB, SUSP_RES_11, 9,
        (double[]){-55296, -50544, -283041, -488400, -103680, -36864}, 6, 2, 64);
  /* C_11 with METHOD.md sec. 4's correction: last term -589824 lambda^7 (seed: lambda^6) */
  check(f, SUSP_RES_YB, SUSP_RES_11, 11,
        (double[]){-884736, -1741824, -9831696, -4579497, -8586864, -18941184, -2322432, -589824},
        8, 2, 256);
}

static void test_xc_yc(void **state) {
  const fixture *f = get(state);
  /* seed App. A.3 X_C: C_8 = 768 l^5, C_11 = (6144 + 6144 l^2) l^6, C_9 = 512 l^6 */
  check(f, SUSP_RES_XC, SUSP_RES_11, 8, (double[]){768}, 1, 5, 1);
  check(f, SUSP_RES_XC, SUSP_RES_12, 9, (double[]){512}, 1, 6, 1);
  check(f, SUSP_RES_XC, SUSP_RES_12, 11, (double[]){6144, 0, 6144}, 3, 6, 1);
  /* seed App. A.3 Y_C: C_10, C_11 */
  check(f, SUSP_RES_YC, SUSP_RES_11, 10, (double[]){13824, 15552, 151179, 15552, 20736, 294912}, 6,
        2, 16);
  check(f, SUSP_RES_YC, SUSP_RES_12, 11,
        (double[]){36864, 103680, -175152, 518049, -175152, 103680, 36864}, 7, 4, 32);
}

static void test_yg_yh(void **state) {
  const fixture *f = get(state);
  /* seed App. A.3 Y_G: C_10, C_9; C_11 with 3159/2 (METHOD.md sec. 4; seed prints 3158/2) */
  check(f, SUSP_RES_YG, SUSP_RES_12, 10,
        (double[]){864, 972, 42123.0 / 16, 648, -96073.0 / 16, 4860, 6240}, 7, 2, 1);
  check(f, SUSP_RES_YG, SUSP_RES_11, 9,
        (double[]){378, 21209.0 / 8, -972, -62147.0 / 8, 2970, 3360}, 6, 2, 1);
  check(f, SUSP_RES_YG, SUSP_RES_11, 11,
        (double[]){1728, 3159.0 / 2, 103329.0 / 32, 69387, 763173.0 / 32, -166737.0 / 2, 24840,
                   17280},
        8, 2, 1);
  /* seed App. A.3 Y_H: C_10, C_9 */
  check(f, SUSP_RES_YH, SUSP_RES_11, 10,
        (double[]){432, 243.0 / 2, -1872, 46015.0 / 2, 2880, -9600}, 6, 2, 1);
  check(f, SUSP_RES_YH, SUSP_RES_12, 9, (double[]){144, 81, 5248, 405, 1200}, 5, 4, 1);
}

static void test_leading_physics(void **state) {
  const fixture *f = get(state);
  /* First reflections derived by hand (docs/resistance.md): X12G f_2 = 15 lambda (Stokeslet
   * strain at the other sphere times (20/3) pi a^3), X11G f_3 = 45 lambda; X11M, X11A -> 1. */
  assert_close(susp_res_twin_fk(f->tw, SUSP_RES_XG, SUSP_RES_12, 2, 0.7), 15 * 0.7, 1e-13);
  assert_close(susp_res_twin_fk(f->tw, SUSP_RES_XG, SUSP_RES_11, 3, 0.7), 45 * 0.7, 1e-12);
  assert_close(susp_res_twin_fk(f->tw, SUSP_RES_XM, SUSP_RES_11, 0, 0.7), 1.0, 0);
  /* Z^M (m = 2 recurrence): Z11M -> 1 far away (METHOD.md sec. 1c), no odd term at k = 1 */
  assert_close(susp_res_twin_fk(f->tw, SUSP_RES_ZM, SUSP_RES_11, 0, 0.7), 1.0, 0);
  assert_close(susp_res_twin_fk(f->tw, SUSP_RES_ZM, SUSP_RES_12, 1, 0.7), 0.0, 0);
}

int main(int argc, char **argv) {
  fixture fx = {0};
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_prestate(test_xa, &fx),
      cmocka_unit_test_prestate(test_ya_yb, &fx),
      cmocka_unit_test_prestate(test_xc_yc, &fx),
      cmocka_unit_test_prestate(test_yg_yh, &fx),
      cmocka_unit_test_prestate(test_leading_physics, &fx),
      cmocka_unit_test_prestate(test_cleanup, &fx),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof tests / sizeof tests[0]);
}
