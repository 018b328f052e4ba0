/* FCM two-body resistance (Gaussian closed forms with the stresslet constraint), the
 * per-size-ratio tables and the eq. 6.2.7 correction.
 * References: METHOD.md sec. 1c (monopole-only X11A = 1.670 at contact; X11A = 1.4258 FCM
 * at xi = 0.8, lambda = 1), seed Table A.1 (FCM fit, lambda = 1, C_0 = contact value), the
 * exact functions (far field: FCM and exact agree to O(r^-5)). */
#include <math.h>

#include "resistance_test.h"
#include "susp_test.h"

/* the shared fixture (tests/support/resistance_test.h) with 150 terms */
static const fixture *get(void **state) {
  return res_fixture_get(state, 150);
}

static void test_fcm_values(void **state) {
  const fixture *f = get(state);
  susp_res_values v, m;
  assert_int_equal(susp_res_fcm(f->ctx, 1.0, 0.0, 0, &m), 0);
  assert_close(m.v[SUSP_RES_XA][SUSP_RES_11], 1.670, 1e-3); /* METHOD.md sec. 1c */
  assert_int_equal(susp_res_fcm(f->ctx, 1.0, 0.0, 1, &v), 0);
  assert_rel_close(v.v[SUSP_RES_XA][SUSP_RES_11], 2.3556, 5e-3);  /* seed Table A.1 C_0 */
  assert_rel_close(v.v[SUSP_RES_XA][SUSP_RES_12], -1.7151, 5e-3); /* seed Table A.1 C_0 */
  assert_int_equal(susp_res_fcm(f->ctx, 1.0, 0.8, 1, &v), 0);
  assert_close(v.v[SUSP_RES_XA][SUSP_RES_11], 1.4258, 5e-4); /* METHOD.md sec. 1c */
}

/* Far apart, FCM and exact agree (same point-multipole far field) for every function, and
 * the FCM functions obey the exact ones' symmetries (22(l) = 11(1/l), 12 = 21 for A, C, M). */
static void test_fcm_far_and_symmetry(void **state) {
  const fixture *f = get(state);
  const double ls[] = {1.0, 0.5, 0.25};
  for (int il = 0; il < 3; il++) {
    susp_res_pair *p = NULL;
    susp_res_values e, v, w;
    assert_int_equal(susp_res_pair_create(f->ctx, f->tw, ls[il], &p), 0);
    assert_int_equal(susp_res_pair_series(f->ctx, p, 4.0, 0, &e), 0);
    assert_int_equal(susp_res_fcm(f->ctx, ls[il], 4.0, 1, &v), 0);
    assert_int_equal(susp_res_fcm(f->ctx, 1.0 / ls[il], 4.0, 1, &w), 0);
    for (int fam = 0; fam < SUSP_RES_NFAMILY; fam++)
      for (int m = 0; m < 4; m++) {
        assert_close(v.v[fam][m], e.v[fam][m], 3e-3 * (1.0 + fabs(e.v[fam][m])));
        assert_close(v.v[fam][SUSP_RES_22], w.v[fam][SUSP_RES_11], 1e-12);
      }
    const int sym[] = {SUSP_RES_XA, SUSP_RES_YA, SUSP_RES_XC, SUSP_RES_YC,
                       SUSP_RES_XM, SUSP_RES_YM, SUSP_RES_ZM};
    for (int i = 0; i < 7; i++)
      assert_close(v.v[sym[i]][SUSP_RES_12], v.v[sym[i]][SUSP_RES_21], 1e-12);
    susp_res_pair_destroy(&p);
  }
}

/* Interpolation error of the table against direct evaluation at node midpoints over the
 * table range (1e-6 .. 4), relative to max(|f|, 1); correction = taper (exact - FCM). */
static void test_table(void **state) {
  const fixture *f = get(state);
  const double lambda = 0.5, xc = 0.8;
  susp_res_table *t = NULL;
  susp_res_pair *p = NULL;
  assert_int_equal(susp_res_table_create(f->ctx, f->tw, lambda, xc, 400, &t), 0);
  assert_int_equal(susp_res_pair_create(f->ctx, f->tw, lambda, &p), 0);
  double worst_e = 0.0, worst_f = 0.0, du = (log(4.0) - log(1e-6)) / 399;
  for (int i = 1; i < 399; i += 7) {
    double xi = exp(log(1e-6) + (i + 0.5) * du);
    susp_res_values te, tf, tc, de, df;
    assert_int_equal(susp_res_table_lookup(f->ctx, t, xi, &te, &tf, &tc), 0);
    assert_int_equal(susp_res_pair_series(f->ctx, p, xi, 0, &de), 0);
    assert_int_equal(susp_res_fcm(f->ctx, lambda, xi, 1, &df), 0);
    for (int fam = 0; fam < SUSP_RES_NFAMILY; fam++)
      for (int m = 0; m < 4; m++) {
        double ee = fabs(te.v[fam][m] - de.v[fam][m]) / fmax(fabs(de.v[fam][m]), 1.0);
        double ef = fabs(tf.v[fam][m] - df.v[fam][m]) / fmax(fabs(df.v[fam][m]), 1.0);
        worst_e = fmax(worst_e, ee);
        worst_f = fmax(worst_f, ef);
        double want = susp_res_taper(xi, xc) * (te.v[fam][m] - tf.v[fam][m]);
        assert_close(tc.v[fam][m], want, 1e-14 * (1.0 + fabs(want)));
        if (xi >= xc) assert_true(tc.v[fam][m] == 0.0);
      }
  }
  print_message("table lambda 0.5, 400 nodes: max interpolation error exact %.2e fcm %.2e\n",
                worst_e, worst_f);
  assert_true(worst_e < 1e-6);
  assert_true(worst_f < 1e-6);
  assert_close(susp_res_taper(0.72, xc), 1.0, 0.0);
  assert_close(susp_res_taper(0.76, xc), 0.5, 1e-12);
  susp_res_pair_destroy(&p);
  susp_res_table_destroy(&t);
}

/* The seed's 11-term far-field series (App. A.3) at lambda = 1, xi = 0.2: METHOD.md sec. 1c
 * quotes X11A = 2.14 there (against the exact 2.64); far apart it matches the exact sum. */
static void test_far_series(void **state) {
  const fixture *f = get(state);
  assert_close(susp_res_far_series(f->tw, SUSP_RES_XA, SUSP_RES_11, 1.0, 0.2, 10), 2.14, 5e-3);
  susp_res_pair *p = NULL;
  susp_res_values e;
  assert_int_equal(susp_res_pair_create(f->ctx, f->tw, 0.5, &p), 0);
  assert_int_equal(susp_res_pair_series(f->ctx, p, 6.0, 0, &e), 0);
  for (int fam = 0; fam < SUSP_RES_NFAMILY; fam++)
    for (int m = 0; m < 4; m++) /* first omitted term ~ (a/2r)^11 ~ 1e-10 at xi = 6 */
      assert_close(susp_res_far_series(f->tw, (susp_res_family)fam, m, 0.5, 6.0, 10), e.v[fam][m],
                   1e-6);
  susp_res_pair_destroy(&p);
}

/* seed Tables A.1 (lambda = 1) and A.6 (lambda = 0.5; in the seed text each caption follows
 * its table), rows of the A and C families (no conversion needed): R = sum_k C_k xi_s^k. */
typedef struct {
  int fam, mem;
  double c[5];
} seed_fit_row;
static const seed_fit_row seed_a1[] = {
    {SUSP_RES_XA, SUSP_RES_11, {2.3556, -2.655, 3.3299, -2.4352, 0.75645}},
    {SUSP_RES_XA, SUSP_RES_12, {-1.7151, 2.7145, -3.3332, 2.4342, -0.75624}},
    {SUSP_RES_XA, SUSP_RES_22, {2.3556, -2.655, 3.3299, -2.4352, 0.75645}},
    {SUSP_RES_XA, SUSP_RES_21, {-1.7151, 2.7145, -3.3332, 2.4342, -0.75624}},
    {SUSP_RES_YA, SUSP_RES_11, {1.3344, -0.62106, 0.74206, -0.52562, 0.16026}},
    {SUSP_RES_YA, SUSP_RES_12, {-0.61067, 0.70759, -0.75616, 0.52256, -0.15862}},
    {SUSP_RES_YA, SUSP_RES_22, {1.3344, -0.62106, 0.74206, -0.52562, 0.16026}},
    {SUSP_RES_YA, SUSP_RES_21, {-0.61067, 0.70759, -0.75616, 0.52256, -0.15862}},
    {SUSP_RES_XC, SUSP_RES_11, {1.0151, -0.041369, 0.055947, -0.040527, 0.01225}},
    {SUSP_RES_XC, SUSP_RES_12, {-0.12408, 0.17789, -0.15103, 0.079858, -0.019737}},
    {SUSP_RES_XC, SUSP_RES_22, {1.0151, -0.041369, 0.055947, -0.040527, 0.01225}},
    {SUSP_RES_XC, SUSP_RES_21, {-0.12408, 0.17789, -0.15103, 0.079858, -0.019737}},
    {SUSP_RES_YC, SUSP_RES_11, {1.1251, -0.30608, 0.38482, -0.26563, 0.077822}},
    {SUSP_RES_YC, SUSP_RES_12, {0.096307, -0.18097, 0.19931, -0.13043, 0.037692}},
    {SUSP_RES_YC, SUSP_RES_22, {1.1251, -0.30608, 0.38482, -0.26563, 0.077822}},
    {SUSP_RES_YC, SUSP_RES_21, {0.096307, -0.18097, 0.19931, -0.13043, 0.037692}},
};
static const seed_fit_row seed_a6[] = {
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

/* Largest relative difference of the seed's fits from our closed forms over xi_s = 0..0.8,
 * evaluated at our gap xi = g xi_s (g = 1: same variable; g = 2/(1+lambda): the seed's gap
 * is h / a_large). */
static double seed_worst(susp_ctx *ctx, const seed_fit_row *rows, int n, double lambda, double g) {
  double w = 0.0;
  for (int i = 0; i <= 8; i++) {
    double xs = 0.1 * i;
    susp_res_values v;
    assert_int_equal(susp_res_fcm(ctx, lambda, g * xs, 1, &v), 0);
    for (int k = 0; k < n; k++) {
      const double *c = rows[k].c;
      double fit = c[0] + xs * (c[1] + xs * (c[2] + xs * (c[3] + xs * c[4])));
      double ours = v.v[rows[k].fam][rows[k].mem];
      w = fmax(w, fabs(fit - ours) / fabs(ours));
    }
  }
  return w;
}

/* The seed's FCM tables for lambda < 1 use the gap h / a_large (docs/resistance.md): with it
 * Table A.6 agrees with our closed forms as well as Table A.1 does at lambda = 1 (where the
 * two gap variables coincide); with our gap 2h/(a1+a2) it is off by more than 10%. */
static void test_seed_gap_convention(void **state) {
  const fixture *f = get(state);
  int n1 = (int)(sizeof seed_a1 / sizeof seed_a1[0]),
      n6 = (int)(sizeof seed_a6 / sizeof seed_a6[0]);
  double w1 = seed_worst(f->ctx, seed_a1, n1, 1.0, 1.0);
  double w6 = seed_worst(f->ctx, seed_a6, n6, 0.5, 1.0);
  double w6s = seed_worst(f->ctx, seed_a6, n6, 0.5, 2.0 / 1.5);
  print_message("seed fits vs closed form (A, C rows, xi_s 0..0.8): A.1 %.2e; A.6 with our gap "
                "%.3f, with h/a_large %.2e\n",
                w1, w6, w6s);
  assert_true(w1 < 7e-3);  /* docs/resistance.md: Table A.1 within 0.7% */
  assert_true(w6s < 7e-3); /* as good as A.1 */
  assert_true(w6 > 0.1);
}

/* Y^H in Table A.6 (lambda = 0.5), seed gap h/a_large. Two findings (docs/resistance.md):
 * (1) the seed's 12 and 21 columns of Y^H are our 21 and 12, as for Y^B, X^G, Y^G: the seed
 * tabulates the transposed blocks (H~^{ab} = H^{ba}, the torque from a strain), invisible at
 * lambda = 1 where 12 = 21. Unswapped the columns differ by 4.5% (the 4.6% "Y^H difference");
 * swapped by 0.10%, inside the 7e-3 the A and C rows meet. (2) Members 11 and 22 are small
 * (|f| <= 0.026, 22 crosses zero), so relative differences are large (11: 2.4%), but their
 * absolute difference seed - ours is the same curve as for every other function: the seed fit's
 * residual, d(x) = d(0) t(x) with t the shape of X11A's difference (-3.6e-3 at contact, then
 * oscillating). That leaves 3.6e-6 for Y11H; for Y22H it leaves 1.5e-4 growing like x^3 with
 * the printed C_3 = -0.0503, and 3.9e-6 with C_3 = -0.0500 (a misprint of C_3 by 3e-4 is
 * suspected; not proven). The coefficients' rounding (5 significant
 * digits, +-0.5 in the last) bounds |fit| errors by sum |dc_k| x^k <= 1.5e-5: rounding explains
 * neither (even C_3 = -0.0503 read as 3 digits, +-5e-5, moves the fit by <= 2.6e-5 at 0.8). */
static double seed_fit_eval(const double *c, double x) {
  return c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * c[4])));
}
static double seed_round_bound(const double *c, double x) { /* half a unit in the 5th digit */
  double b = 0.0, xk = 1.0;
  for (int k = 0; k < 5; k++, xk *= x)
    if (c[k] != 0.0) b += 0.5 * pow(10.0, floor(log10(fabs(c[k]))) - 4.0) * xk;
  return b;
}
static void test_seed_yh(void **state) {
  const fixture *f = get(state);
  /* seed Table A.6, Y^H rows in the seed's labels */
  const double y11[5] = {0.025241, -0.10161, 0.17621, -0.14795, 0.048663};
  const double y12[5] = {0.11341, -0.20931, 0.21036, -0.12116, 0.030868};
  const double y22[5] = {0.0063226, -0.032152, 0.059309, -0.0503, 0.016207};
  const double y21[5] = {0.10843, -0.19103, 0.17994, -0.09596, 0.022592};
  double y22c[5] = {0.0063226, -0.032152, 0.059309, -0.0500, 0.016207};
  const double *xa11 = seed_a6[0].c;
  const double g = 2.0 / 1.5, lam = 0.5;
  double d0[4] = {0}, dxa0 = 0.0, wsw = 0.0, wun = 0.0, rel11 = 0.0, rb = 0.0;
  double left11 = 0.0, left22 = 0.0, left22c = 0.0; /* leftover / its rounding bound */
  for (int i = 0; i <= 8; i++) {
    double xs = 0.1 * i;
    susp_res_values v;
    assert_int_equal(susp_res_fcm(f->ctx, lam, g * xs, 1, &v), 0);
    const double *yh = v.v[SUSP_RES_YH];
    double s12 = seed_fit_eval(y12, xs), s21 = seed_fit_eval(y21, xs);
    wsw = fmax(wsw, fmax(fabs(s12 - yh[SUSP_RES_21]) / fabs(yh[SUSP_RES_21]),
                         fabs(s21 - yh[SUSP_RES_12]) / fabs(yh[SUSP_RES_12])));
    wun = fmax(wun, fmax(fabs(s12 - yh[SUSP_RES_12]) / fabs(yh[SUSP_RES_12]),
                         fabs(s21 - yh[SUSP_RES_21]) / fabs(yh[SUSP_RES_21])));
    double dxa = seed_fit_eval(xa11, xs) - v.v[SUSP_RES_XA][SUSP_RES_11];
    double d11 = seed_fit_eval(y11, xs) - yh[SUSP_RES_11];
    double d22 = seed_fit_eval(y22, xs) - yh[SUSP_RES_22];
    double d22c = seed_fit_eval(y22c, xs) - yh[SUSP_RES_22];
    if (i == 0) dxa0 = dxa, d0[0] = d11, d0[3] = d22;
    double t = dxa / dxa0; /* the fit-residual shape */
    /* what the coefficients' rounding allows for d - d0 t (both rows and the template) */
    double ex = seed_round_bound(xa11, xs) + fabs(t) * seed_round_bound(xa11, 0.0);
    double e11 =
        seed_round_bound(y11, xs) + fabs(t) * seed_round_bound(y11, 0.0) + fabs(d0[0] / dxa0) * ex;
    double e22 =
        seed_round_bound(y22, xs) + fabs(t) * seed_round_bound(y22, 0.0) + fabs(d0[3] / dxa0) * ex;
    if (i > 0) {
      left11 = fmax(left11, fabs(d11 - d0[0] * t) / e11);
      left22 = fmax(left22, fabs(d22 - d0[3] * t) / e22);
      left22c = fmax(left22c, fabs(d22c - d0[3] * t) / e22);
    }
    rel11 = fmax(rel11, fabs(d11) / fabs(yh[SUSP_RES_11]));
    const double *rows[4] = {y11, y12, y22, y21};
    for (int k = 0; k < 4; k++)
      rb = fmax(rb, seed_round_bound(rows[k], xs));
  }
  print_message("seed A.6 Y^H: 12/21 swapped %.2e, unswapped %.3f; 11 rel %.3f; leftover after "
                "the fit-residual shape / rounding bound: 11 %.2f, 22 %.1f (C_3 = -0.0500: %.2f); "
                "rounding <= %.1e\n",
                wsw, wun, rel11, left11, left22, left22c, rb);
  assert_true(wsw < 7e-3);    /* swapped: as good as the A and C rows (test_seed_gap_convention) */
  assert_true(wun > 4e-2);    /* unswapped: 4.5% at contact */
  assert_true(rb < 2e-5);     /* rounding (1.5e-5) is far below the 4.2e-4 of Y11H at contact */
  assert_true(left11 <= 1.0); /* Y11H = ours + the common fit residual, within rounding */
  /* Y22H as printed: a drift ~ x^3 (1.5e-4 at 0.8) 33x the rounding bound, unexplained by the
   * fit residual; C_3 = -0.0500 cuts it 20-fold (1.7x rounding): a misprinted C_3 is suspected,
   * not proven (only this one coefficient of the 40 rows is in question). */
  assert_true(left22 > 10.0);
  assert_true(left22c < 0.1 * left22);
}

int main(int argc, char **argv) {
  fixture fx = {0};
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_prestate(test_fcm_values, &fx),
      cmocka_unit_test_prestate(test_fcm_far_and_symmetry, &fx),
      cmocka_unit_test_prestate(test_table, &fx),
      cmocka_unit_test_prestate(test_seed_gap_convention, &fx),
      cmocka_unit_test_prestate(test_seed_yh, &fx),
      cmocka_unit_test_prestate(test_far_series, &fx),
      cmocka_unit_test_prestate(test_cleanup, &fx),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof tests / sizeof tests[0]);
}
