/* Prolate spheroids in the GMLS Stokes solver (label slow; docs/gmls_stokes_validation.md,
 * "Spheroid"): aspect ratio r = 2 and 4, semi-major axis a, translation drag along and across
 * the axis against Oberbeck's exact resistance and the rotation of a free spheroid in
 * u = (0, 0, y) against Jeffery's rate at several phi (gmls_stokes_spheroid.h).
 * Confinement (walled box of side L): translation carries a net force, its box correction is
 * O(a/L) and K(L) is extrapolated linearly in a/L; the free spheroid in shear is force- and
 * torque-free, its disturbance a stresslet whose wall reflection changes the rotation by
 * O((a/L)^3): Omega(L) is extrapolated linearly in (a/L)^3. Default: r = 2, a = 0.3, h = 1/10,
 * L = 1, 1.4 (about 3 min here); the figures are printed, and what holds at these spacings is
 * asserted (below): neither the drags nor the Jeffery rates at phi != 45 deg are converged
 * (docs/gmls_stokes_validation.md), so they are not compared with a tolerance.
 * TS_H, TS_M, TS_A (semi-major axis), TS_L (comma list), TS_R (comma list), TS_PHI (comma list,
 * degrees, shear), TS_TPHI (the same for the translations, default 0), TS_KINDS (comma list of 0
 * along, 1 across, 2 shear) override the defaults. */
#include <stdlib.h>

#include "gmls_stokes_spheroid.h"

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

static void test_spheroid_table(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double h = getenv("TS_H") ? atof(getenv("TS_H")) : 1.0 / 10;
  const int m = getenv("TS_M") ? atoi(getenv("TS_M")) : 2;
  const double a = getenv("TS_A") ? atof(getenv("TS_A")) : 0.3;
  double Ls[8], rs[4], phis[8], tphis[8], kinds[3], kref[8] = {0};
  const int nL = parse_list("TS_L", "1,1.4", Ls, 8);
  const int nr = parse_list("TS_R", "2", rs, 4); /* r = 4 needs h <= b / 3: N >= 40 */
  const int np = parse_list("TS_PHI", "45,0,90", phis, 8);
  const int nk = parse_list("TS_KINDS", "0,1,2", kinds, 3);
  const int ntp = parse_list("TS_TPHI", "0,90", tphis, 8); /* orientations of the translations */
  printf("a = %g, h = %g, m = %d\n", a, h, m);
  for (int ir = 0; ir < nr; ir++)
    for (int ik = 0; ik < nk; ik++) {
      const int kind = (int)kinds[ik];
      for (int ip = 0; ip < (kind == 2 ? np : ntp); ip++) {
        const double phi = (kind == 2 ? phis[ip] : tphis[ip]) * M_PI / 180.0;
        double x[8], v[8];
        for (int il = 0; il < nL; il++) {
          tss_out o;
          tss_run(ctx, kind, rs[ir], a, phi, Ls[il], h, m, NULL, &o);
          x[il] = kind == 2 ? pow(a / Ls[il], 3) : a / Ls[il];
          v[il] = kind == 2 ? o.omega : o.K;
          /* asserted (what holds at these spacings; docs/gmls_stokes_validation.md): at phi = 45
           * deg Omega_x = 1/2 in the box too (the y <-> z reflection), measured 5.1e-3 / 8e-5 at
           * h = 1/10, L = 1 / 1.4; a translation does not depend on which axis of the cube the
           * body axis lies along, beyond the cloud's noise (measured 2 % between y and z) */
          if (kind == 2 && fabs(phi - 0.25 * M_PI) < 1e-12) assert_close(o.omega, 0.5, 1e-2);
          if (kind < 2 && ip == 0) kref[il] = o.K;
          if (kind < 2 && ip > 0 && fabs(tphis[ip] - 90.0) < 1e-12)
            assert_rel_close(o.K, kref[il], 0.05);
          printf("r = %g, kind %d, phi = %3.0f deg, L = %4.2f: %s = %.5f (b/h = %.2f), points %d, "
                 "time %.1f s\n",
                 rs[ir], kind, phi * 180 / M_PI, Ls[il], kind == 2 ? "Omega_x" : "K", v[il],
                 a / rs[ir] / h, o.r.npoints, o.r.t_cloud + o.r.info.time.total);
          fflush(stdout);
        }
        const double exact = kind == 0   ? tss_xa(rs[ir])
                             : kind == 1 ? tss_ya(rs[ir])
                                         : tss_jeffery(rs[ir], phi);
        const double ex = nL > 1 ? tsb_extrapolate(nL, x, v, NULL) : v[0];
        printf("r = %g, kind %d, phi = %3.0f: exact %.5f, extrapolated %.5f (%+.2f %%)\n", rs[ir],
               kind, phi * 180 / M_PI, exact, ex, 100 * (ex / exact - 1));
        fflush(stdout);
      }
    }
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_spheroid_table),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
