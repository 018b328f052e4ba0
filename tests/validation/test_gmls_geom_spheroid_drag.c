/* Drag and torque of a prolate spheroid, enriched (gmls.enrich = stokes_strain: the line
 * singularities of gmls/enrich.c) against plain GMLS at the same spacing, against the exact
 * unbounded values of Chwang & Wu 1975 (Oberbeck 1876 for the translation) with the periodic box's
 * leading correction removed (tests/support/gmls_spheroid.h: the formulas, the Hasimoto
 * correction and the floor it leaves, about phi). One free solve per run with F along the axis
 * (x), F across it (y) and a torque about z, the body centred (so that the three decouple by
 * symmetry, up to the cloud's jitter).
 * Scene: aspect ratio r = a / b = 2, a = 0.24, b = 0.12 (phi = 0.0145) in the unit box, N = 12
 * (b = 1.44 h), m = 2, seed 1, direct solver. Measured (2026-12-18; errors of the resistances):
 *   N    mode       along     across    rotation  s (loaded machine)
 *   12   enriched   -3.39 %   -2.11 %   +2.38 %   26
 *   12   plain     -46.96 %  -51.63 %  -58.87 %    8
 *   16   enriched   -3.28 %   -2.10 %   +2.3 %    60
 *   16   plain     -37.29 %  -45.14 %  -45 %      51
 * The enriched errors hardly move from N = 12 to 16: they are the box's O(phi) remainder (for a
 * sphere it is -phi = -1.45 % in these estimates, tests/support/gmls_spheroid.h) and not the
 * discretisation's; the plain ones are issue 11's near-body defect. Asserted (N = 12): the
 * enriched errors below 5 % (the measured 2.1-3.4 % and a margin for the floor, whose shape
 * coefficient is not known), and each below 0.15 of the plain error at the same spacing (measured
 * 0.04-0.07). Aspect ratio 4 is not run here (b = 0.06 would need N = 24 for b = 1.44 h: minutes
 * and > 4 GB with the direct solver); its line functions are checked in unit.test_gmls_enrich. */
#include "gmls_spheroid.h"

static void drag_errors(gmls_enrich_mode mode, int N, double a, double b, double err[3]) {
  const double p[3] = {1.0, 0.0, 0.0};
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  const double Ra = spheroid_r_axial(a, b), Rt = spheroid_r_trans(a, b), Rr = spheroid_r_rot(a, b);
  in.f[0] = Ra; /* unit velocities in the unbounded fluid */
  in.f[1] = Rt;
  in.t[2] = Rr;
  spheroid_run run;
  spheroid_solve(N, 2, mode, a, b, p, NULL, &in, &run);
  const double phi = 4.0 / 3.0 * M_PI * a * b * b, hc = 2.8373 / (6.0 * M_PI);
  /* R_inf estimated = F / ((1 - phi) V + 2.8373 F / (6 pi mu L)) */
  const double ra = in.f[0] / ((1.0 - phi) * run.res.v[0] + hc * in.f[0]);
  const double rt = in.f[1] / ((1.0 - phi) * run.res.v[1] + hc * in.f[1]);
  const double rr = in.t[2] / run.res.w[2];
  err[0] = ra / Ra - 1.0;
  err[1] = rt / Rt - 1.0;
  err[2] = rr / Rr - 1.0;
  N = spheroid_n(N);
  printf("%s a/b = %.0f, N = %d: R_axial %+.2f %%, R_trans %+.2f %%, R_rot %+.2f %% (phi = %.4f); "
         "V = (%.6f, %.6f, %.1e), Omega = (%.1e, %.1e, %.6f); points %d, max cond %.2e, %.1f s\n",
         mode == GMLS_ENRICH_NONE ? "plain   " : "enriched", a / b, N, 100 * err[0], 100 * err[1],
         100 * err[2], phi, run.res.v[0], run.res.v[1], run.res.v[2], run.res.w[0], run.res.w[1],
         run.res.w[2], run.info.npoints, run.info.max_cond, run.info.time.total);
}

static void test_spheroid_drag(void **state) {
  (void)state;
  double ee[3], ep[3];
  const char *sc = getenv("SUSP_SPHEROID_SCALE"); /* studies: a smaller body, the same a / b */
  const double f = sc && atof(sc) > 0.0 ? atof(sc) : 1.0;
  drag_errors(GMLS_ENRICH_STOKES_STRAIN, 12, 0.24 * f, 0.12 * f, ee);
  if (getenv("SUSP_SPHEROID_ENRICHED_ONLY")) return;
  drag_errors(GMLS_ENRICH_NONE, 12, 0.24 * f, 0.12 * f, ep);
  for (int k = 0; k < 3; k++) {
    assert_true(fabs(ee[k]) < 0.05);
    assert_true(fabs(ee[k]) < 0.15 * fabs(ep[k]));
  }
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_spheroid_drag),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
