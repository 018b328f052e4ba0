/* Two equal spheres approaching along their line of centres, GMLS Stokes (label slow;
 * docs/gmls_stokes_validation.md, "Two spheres"): held spheres a = 0.25 moving at +-U, gaps
 * g = 1, 0.5, 0.25, 0.1 a, walled boxes of side L = 1.5, 2 at h = 1/8, m = 2, direct solve.
 * Exact: F_0 = -6 pi mu a U (X11A - X12A)(xi = g) (Jeffrey & Onishi 1984,
 * fcm/include/resistance.h). Confinement: the pair carries no net force, so the first-order (a/L)
 * wall reflections of the two Stokeslets cancel at each sphere and the leading box correction is
 * O(a d / L^2) (d the centre distance): K(L) is extrapolated linearly in (a/L)^2 from the box
 * sizes; the single sphere (net force, O(a/L) correction) in the same boxes, extrapolated linearly
 * in a/L, is the calibration of the discretisation (exact 1). TS_H, TS_M, TS_L (comma list),
 * TS_GAPS (comma list) override. */
#include <stdlib.h>

#include "gmls_stokes_pair.h"

static int parse_list(const char *env, const char *dflt, double *v, int cap) {
  const char *s = getenv(env);
  if (!s) s = dflt;
  int n = 0;
  char *end = NULL;
  while (n < cap) {
    const double x = strtod(s, &end);
    if (end == s) break;
    v[n++] = x;
    s = end;
    while (*s == ',' || *s == ' ')
      s++;
  }
  return n;
}

static void test_two_spheres_table(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double a = 0.25;
  const double h = getenv("TS_H") ? atof(getenv("TS_H")) : 1.0 / 10;
  const int m = getenv("TS_M") ? atoi(getenv("TS_M")) : 2;
  double Ls[8], gaps[8];
  const int nL = parse_list("TS_L", "1.5,2", Ls, 8);
  const int ng = parse_list("TS_GAPS", "-1,1,0.5,0.25,0.1", gaps, 8);
  printf("a = %g, h = %g (a/h = %.2f), m = %d; K = -F_0x / (6 pi mu a U)\n", a, h, a / h, m);
  for (int ig = 0; ig < ng; ig++) {
    double x1[8], x2[8], K[8];
    for (int il = 0; il < nL; il++) {
      tsp_out o;
      tsp_run(ctx, a, gaps[ig], Ls[il], h, m, NULL, &o);
      x1[il] = a / Ls[il];
      x2[il] = x1[il] * x1[il];
      K[il] = 0.5 * (o.K0 + o.K1);
      /* the jittered cloud is not symmetric: equal and opposite forces to 5 % (measured <= 3.4 %)
       */
      assert_rel_close(o.K0, o.K1, 0.05);
      printf("gap %5.2f a, L = %4.2f: K0 = %.4f, K1 = %.4f, points %d, unknowns %lld, time %.1f "
             "s\n",
             gaps[ig], Ls[il], o.K0, o.K1, o.r.npoints, o.r.info.unknowns,
             o.r.t_cloud + o.r.info.time.total);
      fflush(stdout);
    }
    const double exact = gaps[ig] < 0 ? 1.0 : tsp_exact(ctx, gaps[ig]);
    if (gaps[ig] > 0 && gaps[ig] <= 0.1 + 1e-12) {
      /* the reference against an independent form: the lubrication asymptotics (Jeffrey &
       * Onishi 1984, 1/xi, log(1/xi), xi log(1/xi) terms and the O(1) constants) */
      susp_res_twin *tw = NULL;
      susp_res_pair *pr = NULL;
      assert_int_equal(susp_res_twin_create(ctx, 200, &tw), 0);
      assert_int_equal(susp_res_pair_create(ctx, tw, 1.0, &pr), 0);
      susp_res_values as;
      assert_int_equal(susp_res_pair_asymptotic(ctx, pr, gaps[ig], &as), 0);
      const double ea = as.v[SUSP_RES_XA][SUSP_RES_11] - as.v[SUSP_RES_XA][SUSP_RES_12];
      printf("gap %5.2f a: X11A - X12A series %.5f, lubrication asymptotics %.5f\n", gaps[ig],
             exact, ea);
      assert_rel_close(ea, exact, 0.02);
      susp_res_pair_destroy(&pr);
      susp_res_twin_destroy(&tw);
    }
    double s1, s2;
    const double e1 = nL > 1 ? tsb_extrapolate(nL, x1, K, &s1) : K[0];
    const double e2 = nL > 1 ? tsb_extrapolate(nL, x2, K, &s2) : K[0];
    printf("gap %5.2f a: exact %.4f; extrapolated in a/L %.4f (%+.1f %%), in (a/L)^2 %.4f (%+.1f "
           "%%)\n",
           gaps[ig], exact, e1, 100 * (e1 / exact - 1), e2, 100 * (e2 / exact - 1));
    fflush(stdout);
  }
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_two_spheres_table),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
