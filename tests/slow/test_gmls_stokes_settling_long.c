/* GMLS Stokes, sphere settling in a closed box (seed §7.1.3.2; label slow, 12 .. 27 min): radius
 * a = 0.25 at the centre of [-1/2, 1/2]^3 (side 1), F = (0, -6 pi mu a U0, 0), U0 = 1, m = 2,
 * N = 8, 12, 16, 24, 32, direct solve, with the Stokes-singularity enrichment (gmls.enrich =
 * stokes, band 3 h). Printed: the wall-correction factor K = U0 / |V_y|, its change between levels,
 * a Richardson estimate from the last three levels where one exists, and the momentum balance of
 * the fluid (the force of the fluid on the walls equals the applied load for the exact
 * solution: wall_force_y = -6 pi a; the body loads come from the control spheres of
 * gmls/stokes.c, the wall force from the one-sided wall traction).
 * No published value for a sphere at the centre of a cube was found (the seed gives none either:
 * it reports only that N = 48 was needed); the concentric spherical container of radius R = 1/2
 * (the cube's inscribed sphere, a/R = 0.5) has K = (1 - l^5) / (1 - 9/4 l + 5/2 l^3 - 9/4 l^5 +
 * l^6) = 7.29 at l = a/R (concentric spheres, Cunningham 1910 / Williams 1915, in Happel &
 * Brenner 1965 §4-21), an upper bound for the cube, which holds that sphere and more fluid (the
 * drag decreases as the container grows: Helmholtz minimum dissipation).
 * Measured (2026-12-18, loaded 2-core machine): K = 3.822, 3.909, 4.122, 4.440, 4.577 at
 * N = 8, 12, 16, 24, 32 (changes 0.087, 0.213, 0.318, 0.137: the first decrease at N = 32),
 * wall force 1.003, 0.998, 0.999, 0.998, 0.998 x 6 pi a (unenriched: K = 0.975, 2.134, 2.622,
 * 3.307 at N = 8 .. 24 and wall force 0.87 .. 1.25); Richardson on N = 16, 24, 32: order 1.43,
 * K_inf = 4.85 (12, 16, 24 admit no order p > 0); N = 32 takes 507 s and 9.4 GB peak RSS.
 * Not converged at N <= 24; from a single shrinking change the limit 4.85 is an estimate.
 * Asserted (default run): free-body rows at the solver tolerance, V along -y (|V_x|, |V_z| <
 * 1e-2 |V_y|), 1 < K < 7.29 at every N, K growing with N (the approach from below), the
 * momentum balance |wall force / (6 pi a) - 1| < 1e-2 at every N (measured at most 3.2e-3), and
 * with the whole table (N = 32 included): the last change smaller than the one before, a
 * Richardson order p > 0 and K(32) < K_inf < 7.29.
 * Environment (studies, printed only): SUSP_GMLS_SETTLE_M (degree), SUSP_GMLS_SETTLE_ENRICH
 * (0 none, 2 stokes), SUSP_GMLS_SETTLE_NMAX (last N; 24 skips N = 32 and the convergence
 * checks), SUSP_GMLS_SETTLE_N (one N: 8, 12, 16, 24
 * or 32), SUSP_GMLS_SETTLE_BAND (the band as a length: enrich_band = band N). */
#include <stdlib.h>

#include "gmls_stokes_testing.h"

static int env_int(const char *k, int def) {
  const char *s = getenv(k);
  return s ? atoi(s) : def;
}

static void test_settling(void **state) {
  (void)state;
  const double a = 0.25, F = 6.0 * M_PI * a;
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  in.f[1] = -F;
  const int m = env_int("SUSP_GMLS_SETTLE_M", 2), nmax = env_int("SUSP_GMLS_SETTLE_NMAX", 32);
  const int enrich = env_int("SUSP_GMLS_SETTLE_ENRICH", GMLS_ENRICH_STOKES);
  /* SUSP_GMLS_SETTLE_BAND: the band as a length (enrich_band = band N, so it covers the same
   * fluid at every N; 0: the default 3 h) */
  const char *bs = getenv("SUSP_GMLS_SETTLE_BAND");
  const double band = bs ? atof(bs) : 0.0;
  const int none = env_int("SUSP_GMLS_SETTLE_N", 0); /* one N only */
  /* the bounds hold for the default settings (m = 2, stokes, band 3 h); the convergence checks
   * need the whole table N = 8 .. 32 */
  const int study = m != 2 || enrich != GMLS_ENRICH_STOKES || band > 0.0 || none;
  int Ns[5] = {8, 12, 16, 24, 32}, nN = 0;
  for (int q = 0; q < 5; q++)
    if ((none && Ns[q] == none) || (!none && Ns[q] <= nmax)) Ns[nN++] = Ns[q];
  double K[5];
  printf("enrich %d, band %g\n| N | m | K = U0/|V_y| | change | wall force y / (6 pi a) | "
         "|V_x|, |V_z| / |V_y| | points | unknowns | time |\n",
         enrich, band);
  for (int q = 0; q < nN; q++) {
    tst_sphere_run r;
    tst_sphere_ex(Ns[q], m, a, NULL, 0, &in, (gmls_enrich_mode)enrich, band * Ns[q], 1, &r);
    K[q] = 1.0 / fabs(r.res.v[1]);
    const double wf = r.info.wall_force[1] / F;
    printf("| %d | %d | %.4f | %.2e | %.4f | %.1e, %.1e | %d | %lld | %.1f s |\n", Ns[q], m, K[q],
           q ? K[q] - K[q - 1] : 0.0, wf, fabs(r.res.v[0] / r.res.v[1]),
           fabs(r.res.v[2] / r.res.v[1]), r.info.npoints, r.info.unknowns, r.info.time.total);
    fflush(stdout);
    for (int c = 0; c < 3; c++) {
      assert_close(r.res.f[c], -in.f[c], 1e-9 * F);
      assert_close(r.res.t[c], 0.0, 1e-9 * F);
    }
    assert_true(r.res.v[1] < 0.0);
    if (study) continue; /* the bounds below hold for the default run (m = 2, stokes, band 3 h) */
    assert_true(fabs(r.res.v[0]) < 1e-2 * fabs(r.res.v[1]));
    assert_true(fabs(r.res.v[2]) < 1e-2 * fabs(r.res.v[1]));
    assert_true(K[q] > 1.0 && K[q] < 7.29);
    assert_true(fabs(wf - 1.0) < 1e-2); /* the fluid's momentum balance */
  }
  if (!study)
    for (int q = 1; q < nN; q++)
      assert_true(K[q] > K[q - 1]);
  if (nN >= 3) {
    /* Richardson on the last three levels, K(h) = K_inf + C h^p: the ratio of the successive
     * changes g(p) = (h3^p - h2^p) / (h2^p - h1^p) decreases from ln(h2/h3) / ln(h1/h2) at
     * p -> 0 to 0; solve g(p) = d2 / d1 by bisection where a p > 0 exists */
    const double h1 = 1.0 / Ns[nN - 3], h2 = 1.0 / Ns[nN - 2], h3 = 1.0 / Ns[nN - 1];
    const double d1 = K[nN - 2] - K[nN - 3], d2 = K[nN - 1] - K[nN - 2];
    const double g0 = log(h2 / h3) / log(h1 / h2);
    printf("successive changes %.4f, %.4f (ratio %.3f; a Richardson order exists below %.3f)\n", d1,
           d2, d2 / d1, g0);
    double p = -1.0, Kinf = 0.0;
    if (d1 * d2 > 0.0 && d2 / d1 < g0) {
      double lo = 1e-3, hi = 20.0;
      for (int it = 0; it < 200; it++) {
        const double q = 0.5 * (lo + hi);
        const double g = (pow(h3, q) - pow(h2, q)) / (pow(h2, q) - pow(h1, q));
        if (g > d2 / d1)
          lo = q;
        else
          hi = q;
      }
      p = 0.5 * (lo + hi);
      Kinf = K[nN - 1] - d2 / (pow(h3, p) - pow(h2, p)) * pow(h3, p);
      printf("Richardson: order %.2f, K_inf = %.4f\n", p, Kinf);
    } else {
      printf("Richardson: no order p > 0 fits (not in the asymptotic range)\n");
    }
    /* first-order extrapolation from the last two levels, K_inf = K3 + (K3 - K2) h3 / (h2 - h3) */
    printf("first-order extrapolation of the last two levels: %.4f\n",
           K[nN - 1] + d2 * h3 / (h2 - h3));
    if (!study && nN == 5) {                        /* N = 16, 24, 32 */
      assert_true(fabs(d2) < fabs(d1));             /* the last change shrinks */
      assert_true(p > 0.0);                         /* a Richardson order exists */
      assert_true(Kinf > K[nN - 1] && Kinf < 7.29); /* above the finest K, below the bound */
    }
  }
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_settling),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
