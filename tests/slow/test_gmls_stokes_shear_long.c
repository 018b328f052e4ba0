/* GMLS Stokes, sphere in shear (seed §7.1.3.1): convergence table with the Stokes-singularity
 * enrichment (gmls.enrich = stokes, band 3 h; label slow, 3 .. 15 min with the direct solver).
 * A free sphere of radius a = 0.25 at the centre of the closed box [-1/2, 1/2]^3, walls
 * u = (0, 0, y), exact Omega_x = 1/2 (cubic symmetry, METHOD.md §2); N = 12, 16, 24, 32 points
 * per side, m = 2, jittered cloud (0.3 h, seed 1), direct solve (UMFPACK).
 * Measured (2026-12-18): |Omega_x - 0.5| = 3.28e-4, 3.51e-4, 1.34e-5, 3.32e-5 at N = 12, 16,
 * 24, 32 (2.0, 6.1, 41.7, 138 s on the 2-core machine at load ~3, 3 min 10 s for the test; 8,
 * 23, 156, 553 s under heavy load; 148699 unknowns and 9.4 GB peak RSS at N = 32), fitted rate 3.17
 * (unenriched: 1.48e-4, 1.08e-4, 1.59e-4, 8.79e-5, rate 0.32). The rate comes from the drop between
 * N = 16 and 24; N = 12 -> 16 does not improve, and the cloud-to-cloud spread at N = 12 .. 16 is
 * 1e-5 .. 6e-4 (docs/accuracy_cost_gmls_stokes.md, "Sphere in shear and settling with enrichment
 * (2026-12-18)"). Asserted (issue 11's musts): a fitted rate (least squares of log error on log h)
 * > 1 over N = 12 .. 32 (measured 3.17) and |Omega_x - 0.5| < 1e-3 at N = 24 (measured 1.34e-5);
 * every N below 5e-4 (measured at most 3.51e-4; the seed's Table 7.1 had 6.8e-4, 3.2e-3, 1.5e-4 at
 * N = 12, 24, 32); the free-body rows at the solver tolerance.
 * Environment (studies; the assertions on the error hold only for the default run):
 * SUSP_GMLS_SHEAR_NMAX=24 skips N = 32 (the rate over 12 .. 24, 4.84, is then printed, not
 * asserted);
 * SUSP_GMLS_SHEAR_M (degree, default 2), SUSP_GMLS_SHEAR_SEED (cloud seed, default 1),
 * SUSP_GMLS_SHEAR_ENRICH (0 none, 2 stokes, default 2), SUSP_GMLS_SHEAR_N (one N only). */
#include <stdlib.h>

#include "gmls_stokes_testing.h"

static int env_int(const char *k, int def) {
  const char *s = getenv(k);
  return s ? atoi(s) : def;
}

static void test_shear_table(void **state) {
  (void)state;
  const double G[9] = {0, 0, 0, 0, 0, 0, 0, 1, 0}; /* u_z = y */
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  const int m = env_int("SUSP_GMLS_SHEAR_M", 2), seed = env_int("SUSP_GMLS_SHEAR_SEED", 1);
  const int enrich = env_int("SUSP_GMLS_SHEAR_ENRICH", GMLS_ENRICH_STOKES);
  const int nmax = env_int("SUSP_GMLS_SHEAR_NMAX", 32), none = env_int("SUSP_GMLS_SHEAR_N", 0);
  /* the error bounds hold for the default settings (m = 2, seed 1, stokes) */
  const int study = m != 2 || seed != 1 || enrich != GMLS_ENRICH_STOKES || none;
  int Ns[4] = {12, 16, 24, 32}, nN = 0;
  for (int q = 0; q < 4; q++)
    if ((none && Ns[q] == none) || (!none && Ns[q] <= nmax)) Ns[nN++] = Ns[q];
  if (none && !nN) Ns[nN++] = none;
  double hs[4], es[4], e24 = -1.0;
  printf("enrich %d, seed %d\n| N | m | |Omega_x - 0.5| | |Omega_y|, |Omega_z| | |V| | points | "
         "unknowns | nonzeros | time |\n",
         enrich, seed);
  for (int q = 0; q < nN; q++) {
    tst_sphere_run r;
    tst_sphere_ex(Ns[q], m, 0.25, G, 0, &in, (gmls_enrich_mode)enrich, 0.0, (unsigned long)seed,
                  &r);
    const double err = fabs(r.res.w[0] - 0.5);
    const double v =
        sqrt(r.res.v[0] * r.res.v[0] + r.res.v[1] * r.res.v[1] + r.res.v[2] * r.res.v[2]);
    printf("| %d | %d | %.2e | %.1e, %.1e | %.1e | %d | %lld | %lld | %.1f s |\n", Ns[q], m, err,
           fabs(r.res.w[1]), fabs(r.res.w[2]), v, r.info.npoints, r.info.unknowns, r.info.nonzeros,
           r.info.time.total);
    fflush(stdout);
    for (int c = 0; c < 3; c++) { /* the free-body rows at the solver tolerance */
      assert_close(r.res.f[c], 0.0, 1e-9);
      assert_close(r.res.t[c], 0.0, 1e-9);
    }
    hs[q] = 1.0 / Ns[q];
    es[q] = err;
    if (Ns[q] == 24) e24 = err;
    if (!study) assert_true(err < 5e-4);
  }
  if (nN > 1) {
    const double rate = tst_rate(nN, hs, es);
    printf("fitted rate over N = %d .. %d: %.2f\n", Ns[0], Ns[nN - 1], rate);
    if (!study && nN == 4) assert_true(rate > 1.0); /* issue 11's must, over N = 12 .. 32 */
  }
  if (!study) assert_true(e24 >= 0.0 && e24 < 1e-3); /* issue 11's must */
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_shear_table),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
