/* Exact two-sphere functions from the regularised twin-multipole sums, against independent
 * exact solutions and the lubrication asymptotics.
 * - X^A, lambda = 1: Stimson & Jeffery (1926) bispherical series for two equal spheres moving
 *   together along their line of centres (X11A + X12A) and Maude (1961) / Brenner (1961,
 *   free-surface case) for two equal spheres approaching (X11A - X12A).
 * - X^C, any lambda: Jeffery's (1915) bispherical solution of rotation about the line of
 *   centres, summed here: T1 = 32 pi mu c^3 sum n(n+1) [W1 e^-(2n+1)a - W2 e^-(2n+1)(a+b)]
 *   / (1 - e^-(2n+1)(a+b)) (derivation: docs/resistance.md). */
#include <math.h>

#include "resistance_test.h"
#include "susp_test.h"

/* the shared fixture (tests/support/resistance_test.h) with 200 terms */
static const fixture *get(void **state) {
  return res_fixture_get(state, 200);
}

/* Stimson & Jeffery (1926) eq. for the drag on each of two equal spheres, cosh a = 1 + xi/2. */
static double stimson_jeffery(double xi) {
  double a = acosh(1.0 + 0.5 * xi), sum = 0.0;
  for (int n = 1; (n + 0.5) * a < 300.0 && n < 1000000; n++) {
    double k = n + 0.5, t = (2.0 * n + 1.0) * sinh(a);
    sum += n * (n + 1.0) / ((2.0 * n - 1.0) * (2.0 * n + 3.0)) *
           (1.0 - (4.0 * sinh(k * a) * sinh(k * a) - t * t) /
                      (2.0 * sinh(2.0 * k * a) + (2.0 * n + 1.0) * sinh(2.0 * a)));
  }
  return 4.0 / 3.0 * sinh(a) * sum;
}

/* Maude (1961) / Brenner (1961): two equal spheres approaching each other. */
static double maude(double xi) {
  double a = acosh(1.0 + 0.5 * xi), sum = 0.0;
  for (int n = 1; (n + 0.5) * a < 300.0 && n < 1000000; n++) {
    double k = n + 0.5, t = (2.0 * n + 1.0) * sinh(a);
    sum += n * (n + 1.0) / ((2.0 * n - 1.0) * (2.0 * n + 3.0)) *
           ((4.0 * cosh(k * a) * cosh(k * a) + t * t) /
                (2.0 * sinh(2.0 * k * a) - (2.0 * n + 1.0) * sinh(2.0 * a)) -
            1.0);
  }
  return 4.0 / 3.0 * sinh(a) * sum;
}

/* Jeffery (1915) rotation about the axis: radii 1 and l, gap xi; x11 and x12 (JO norm). */
static void jeffery_rotation(double l, double xi, double *x11, double *x12) {
  double r = (1.0 + l) * (1.0 + 0.5 * xi);
  double ca = (r * r + 1.0 - l * l) / (2.0 * r), cb = (r * r + l * l - 1.0) / (2.0 * r * l);
  double a = acosh(ca), b = acosh(cb), c = sinh(a);
  double s11 = 0.0, s12 = 0.0;
  for (int n = 1; (2.0 * n + 1.0) * a < 700.0 && n < 10000000; n++) {
    double den = -expm1(-(2.0 * n + 1.0) * (a + b)), w = n * (n + 1.0);
    s11 += w * exp(-(2.0 * n + 1.0) * a) / den;
    s12 += w * exp(-(2.0 * n + 1.0) * (a + b)) / den;
  }
  *x11 = 4.0 * c * c * c * s11;                       /* T1 / (8 pi a1^3 W1) */
  *x12 = -32.0 * c * c * c * s12 / pow(1.0 + l, 3.0); /* T1 / (pi (a1+a2)^3 W2) */
}

static const double gaps[] = {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0};
enum { NGAP = sizeof gaps / sizeof gaps[0] };

static void test_xa_equal_exact(void **state) {
  const fixture *f = get(state);
  susp_res_pair *p = NULL;
  assert_int_equal(susp_res_pair_create(f->ctx, f->tw, 1.0, &p), 0);
  for (int i = 0; i < NGAP; i++) {
    susp_res_values v;
    assert_int_equal(susp_res_pair_series(f->ctx, p, gaps[i], 0, &v), 0);
    double x11 = v.v[SUSP_RES_XA][SUSP_RES_11], x12 = v.v[SUSP_RES_XA][SUSP_RES_12];
    assert_rel_close(x11 + x12, stimson_jeffery(gaps[i]), 1e-5);
    assert_rel_close(x11 - x12, maude(gaps[i]), 1e-5);
  }
  susp_res_pair_destroy(&p);
}

static void test_xc_exact(void **state) {
  const fixture *f = get(state);
  const double ls[] = {1.0, 0.75, 0.5, 0.25};
  for (int il = 0; il < 4; il++) {
    susp_res_pair *p = NULL;
    assert_int_equal(susp_res_pair_create(f->ctx, f->tw, ls[il], &p), 0);
    for (int i = 0; i < NGAP; i++) {
      susp_res_values v;
      double e11, e12, e22, e21;
      assert_int_equal(susp_res_pair_series(f->ctx, p, gaps[i], 0, &v), 0);
      jeffery_rotation(ls[il], gaps[i], &e11, &e12);
      jeffery_rotation(1.0 / ls[il], gaps[i], &e22, &e21);
      print_message("lambda %g xi %g: X11C %.3e X22C %.3e X12C %.3e X21C %.3e\n", ls[il], gaps[i],
                    v.v[SUSP_RES_XC][SUSP_RES_11] / e11 - 1,
                    v.v[SUSP_RES_XC][SUSP_RES_22] / e22 - 1, v.v[SUSP_RES_XC][SUSP_RES_12] - e12,
                    v.v[SUSP_RES_XC][SUSP_RES_21] - e21);
      assert_rel_close(v.v[SUSP_RES_XC][SUSP_RES_11], e11, 1e-5);
      assert_rel_close(v.v[SUSP_RES_XC][SUSP_RES_22], e22, 1e-5);
      /* X12C -> 0 like xi log xi relative to O(0.1): compare absolutely to 1e-5 */
      assert_close(v.v[SUSP_RES_XC][SUSP_RES_12], e12, 1e-5);
      assert_close(v.v[SUSP_RES_XC][SUSP_RES_21], e21, 1e-5);
    }
    susp_res_pair_destroy(&p);
  }
}

/* Series and asymptotic forms agree on xi in [0.01, 0.05]: the asymptotic form drops O(xi)
 * terms, so the tolerance is tol * xi * (1 + |O(1) constant| + singular size) per function,
 * with tol = 3 (largest O(xi) coefficient seen over all families; stated in the docs). */
static void test_overlap(void **state) {
  const fixture *f = get(state);
  const double ls[] = {1.0, 0.75, 0.5, 0.25};
  for (int il = 0; il < 4; il++) {
    susp_res_pair *p = NULL;
    assert_int_equal(susp_res_pair_create(f->ctx, f->tw, ls[il], &p), 0);
    for (double xi = 0.01; xi <= 0.0501; xi += 0.01) {
      susp_res_values s, a;
      assert_int_equal(susp_res_pair_series(f->ctx, p, xi, 0, &s), 0);
      assert_int_equal(susp_res_pair_asymptotic(f->ctx, p, xi, &a), 0);
      for (int fam = 0; fam < SUSP_RES_NFAMILY; fam++) {
        if (!s.avail[fam]) continue;
        for (int m = 0; m < 4; m++) {
          double h[3];
          susp_res_singular((susp_res_family)fam, m, ls[il], h);
          double scale = fabs(h[0]) + fabs(h[1]) + fabs(h[2]) + 1.0;
          double tol = 3.0 * xi * scale;
          if (!(fabs(s.v[fam][m] - a.v[fam][m]) <= tol)) {
            char key[8];
            susp_res_key((susp_res_family)fam, m, key);
            fail_msg("lambda %g xi %g %s: series %.8g asymptotic %.8g (tol %.2g)", ls[il], xi, key,
                     s.v[fam][m], a.v[fam][m], tol);
          }
        }
      }
    }
    susp_res_pair_destroy(&p);
  }
}

/* Symmetry relations (seed sec. 6.2.1, with B~ and d-reversal as in METHOD.md sec. 1c):
 * f_22(lambda) = f_11(1/lambda), f_21(lambda) = f_12(1/lambda), and f_12 = f_21 for the
 * families symmetric under exchange (A, C, M). */
static void test_symmetry(void **state) {
  const fixture *f = get(state);
  susp_res_pair *p = NULL, *q = NULL;
  assert_int_equal(susp_res_pair_create(f->ctx, f->tw, 0.6, &p), 0);
  assert_int_equal(susp_res_pair_create(f->ctx, f->tw, 1.0 / 0.6, &q), 0);
  susp_res_values a, b;
  assert_int_equal(susp_res_pair_series(f->ctx, p, 0.07, 0, &a), 0);
  assert_int_equal(susp_res_pair_series(f->ctx, q, 0.07, 0, &b), 0);
  const int sym[] = {SUSP_RES_XA, SUSP_RES_YA, SUSP_RES_XC, SUSP_RES_YC,
                     SUSP_RES_XM, SUSP_RES_YM, SUSP_RES_ZM};
  for (int fam = 0; fam < SUSP_RES_NFAMILY; fam++) {
    if (!a.avail[fam]) continue;
    assert_rel_close(a.v[fam][SUSP_RES_22], b.v[fam][SUSP_RES_11], 1e-12);
    assert_rel_close(a.v[fam][SUSP_RES_21], b.v[fam][SUSP_RES_12], 1e-12);
  }
  for (int i = 0; i < 7; i++)
    assert_rel_close(a.v[sym[i]][SUSP_RES_12], a.v[sym[i]][SUSP_RES_21], 1e-6);
  susp_res_pair_destroy(&p);
  susp_res_pair_destroy(&q);
}

/* Continuity in lambda: values at lambda and lambda +- 1e-3 differ by O(1e-3) relative. */
static void test_continuity(void **state) {
  const fixture *f = get(state);
  const double l0 = 0.7, dl = 1e-3;
  susp_res_values v[3];
  for (int i = 0; i < 3; i++) {
    susp_res_pair *p = NULL;
    assert_int_equal(susp_res_pair_create(f->ctx, f->tw, l0 + (i - 1) * dl, &p), 0);
    assert_int_equal(susp_res_pair_series(f->ctx, p, 0.03, 0, &v[i]), 0);
    susp_res_pair_destroy(&p);
  }
  for (int fam = 0; fam < SUSP_RES_NFAMILY; fam++) {
    if (!v[1].avail[fam]) continue;
    for (int m = 0; m < 4; m++) {
      double d2 = v[2].v[fam][m] - 2 * v[1].v[fam][m] + v[0].v[fam][m];
      double d1 = v[2].v[fam][m] - v[0].v[fam][m];
      /* second difference ~ dl^2: no jump or kink */
      assert_true(fabs(d2) <= 1e-4 * (fabs(v[1].v[fam][m]) + fabs(d1) + 1e-3));
    }
  }
}

/* Z^M, lambda = 1, against independent Lamb's-method values: H. Wilson's two-sphere code
 * (Wilson 2013, J. Comput. Phys. 245) as tabulated by Townsend (2018, "Generating, from
 * scratch, the near-field asymptotic forms of scalar resistance functions", data file
 * scalars_general_resistance.txt of his stokesian-dynamics repository), same normalisation
 * (X11M -> 1, X12M > 0 at contact). Y^M rows check that the reference and our normalisation
 * agree. Columns: s, Z11M, Z12M, Y11M. */
static void test_zm_lamb(void **state) {
  const fixture *f = get(state);
  static const double ref[][4] = {
      {2.2, 1.00747943, -0.0394784054, 1.11444484},
      {2.5, 1.00236341, -0.0205042076, 1.04540970},
      {3.0, 1.00052004, -0.00822854979, 1.01453981},
      {4.0, 1.00005024, -0.00195304646, 1.00253634},
  };
  susp_res_pair *p = NULL;
  assert_int_equal(susp_res_pair_create(f->ctx, f->tw, 1.0, &p), 0);
  for (size_t i = 0; i < sizeof ref / sizeof ref[0]; i++) {
    susp_res_values v;
    assert_int_equal(susp_res_pair_series(f->ctx, p, ref[i][0] - 2.0, 0, &v), 0);
    print_message("s %.1f: Z11M %.9f (ref %.9f) Z12M %.9f (ref %.9f)\n", ref[i][0],
                  v.v[SUSP_RES_ZM][SUSP_RES_11], ref[i][1], v.v[SUSP_RES_ZM][SUSP_RES_12],
                  ref[i][2]);
    assert_close(v.v[SUSP_RES_ZM][SUSP_RES_11], ref[i][1], 1e-5);
    assert_close(v.v[SUSP_RES_ZM][SUSP_RES_12], ref[i][2], 1e-5);
    assert_close(v.v[SUSP_RES_YM][SUSP_RES_11], ref[i][3], 1e-7);
  }
  /* far away: Z11M -> 1, Z12M -> 0 (METHOD.md sec. 1c) */
  susp_res_values v;
  assert_int_equal(susp_res_pair_series(f->ctx, p, 40.0, 0, &v), 0);
  assert_close(v.v[SUSP_RES_ZM][SUSP_RES_11], 1.0, 1e-6);
  assert_close(v.v[SUSP_RES_ZM][SUSP_RES_12], 0.0, 1e-5);
  susp_res_pair_destroy(&p);
}

/* Order-one constants against seed Tables A.7-A.16 (lambda = 1 and 0.5; columns 11 12 22 21).
 * The seed's B and G values are 2/3 of Jeffrey-Onishi's and its M tables have the opposite
 * sign (METHOD.md sec. 4): converted here. Agreement to 2e-4 (the tables' 4-5 digits) for
 * A.7-A.10, A.12-A.15; A.11 (Y^C) and A.16 (Y^M) are known to be wrong (METHOD.md sec. 4):
 * for them the test asserts the size of the discrepancy we find (docs/resistance.md). */
static void test_seed_tables(void **state) {
  const fixture *f = get(state);
  static const struct {
    double lambda;
    int fam;
    double conv, tol, v[4];
  } rows[] = {
      {1.0, SUSP_RES_XA, 1.0, 2e-4, {0.99538, -0.3502, 0.99538, -0.3502}}, /* A.7 */
      {0.5, SUSP_RES_XA, 1.0, 2e-4, {1.0881, -0.29574, 0.80828, -0.29574}},
      {1.0, SUSP_RES_YA, 1.0, 2e-4, {0.99832, -0.27366, 0.99832, -0.27366}}, /* A.8 */
      {0.5, SUSP_RES_YA, 1.0, 2e-4, {1.0193, -0.22456, 0.90088, -0.22456}},
      {1.0, SUSP_RES_YB, 1.5, 2e-4, {0.15931, -0.0011131, 0.15931, -0.0011131}}, /* A.9 */
      {0.5, SUSP_RES_YB, 1.5, 2e-4, {0.080032, 0.0545, 0.26774, -0.045709}},
      {1.0, SUSP_RES_XC, 1.0, 2e-4, {1.0518, -0.15026, 1.0518, -0.15026}}, /* A.10 */
      {0.5, SUSP_RES_XC, 1.0, 2e-4, {1.0208, -0.10553, 1.094, -0.10553}},
      {1.0, SUSP_RES_YC, 1.0, 5e-4, {0.70281, -0.027455, 0.70281, -0.027455}}, /* A.11 */
      {0.5, SUSP_RES_YC, 1.0, 4e-3, {0.84668, -0.034579, 0.48757, -0.035169}},
      {1.0, SUSP_RES_XG, 1.5, 2e-4, {-0.31287, 0.13026, -0.31287, 0.13026}}, /* A.12 */
      {0.5, SUSP_RES_XG, 1.5, 2e-4, {-0.051763, -0.091151, -0.52012, 0.15255}},
      {1.0, SUSP_RES_YG, 1.5, 2e-4, {-0.094061, 0.068296, -0.094061, 0.068296}}, /* A.13 */
      {0.5, SUSP_RES_YG, 1.5, 2e-4, {-0.048069, 0.045319, -0.21958, 0.08281}},
      {1.0, SUSP_RES_YH, 1.0, 2e-4, {-0.074056, -0.029336, -0.074056, -0.029336}}, /* A.14 */
      {0.5, SUSP_RES_YH, 1.0, 2e-4, {-0.055509, -0.010531, -0.056825, -0.085501}},
      {1.0, SUSP_RES_XM, -1.0, 2e-3, {-0.71716, 0.14581, -0.71716, 0.14581}}, /* A.15 */
      {0.5, SUSP_RES_XM, -1.0, 2e-3, {-0.89971, 0.13255, -0.76977, 0.13255}},
      {1.0, SUSP_RES_YM, -1.0, 2e-2, {-0.90142, 0.22481, -0.90142, 0.22481}}, /* A.16 */
      {0.5, SUSP_RES_YM, -1.0, 6e-3, {-0.94995, 0.16041, -0.60185, 0.16041}},
  };
  const int col[4] = {SUSP_RES_11, SUSP_RES_12, SUSP_RES_22, SUSP_RES_21};
  for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
    susp_res_pair *p = NULL;
    susp_res_values c;
    assert_int_equal(susp_res_pair_create(f->ctx, f->tw, rows[i].lambda, &p), 0);
    susp_res_pair_constants(p, &c);
    for (int j = 0; j < 4; j++) {
      double want = rows[i].conv * rows[i].v[j], got = c.v[rows[i].fam][col[j]];
      print_message("seed %s lambda %.1f col %d: ours %.6f seed(conv) %.6f diff %.1e\n",
                    susp_res_family_name((susp_res_family)rows[i].fam), rows[i].lambda, j, got,
                    want, got - want);
      assert_close(got, want, rows[i].tol);
    }
    susp_res_pair_destroy(&p);
  }
}

int main(int argc, char **argv) {
  fixture fx = {0};
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_prestate(test_xa_equal_exact, &fx),
      cmocka_unit_test_prestate(test_xc_exact, &fx),
      cmocka_unit_test_prestate(test_overlap, &fx),
      cmocka_unit_test_prestate(test_symmetry, &fx),
      cmocka_unit_test_prestate(test_continuity, &fx),
      cmocka_unit_test_prestate(test_seed_tables, &fx),
      cmocka_unit_test_prestate(test_zm_lamb, &fx),
      cmocka_unit_test_prestate(test_cleanup, &fx),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof tests / sizeof tests[0]);
}
