/* Jeffery's rotation rate of a force- and torque-free prolate spheroid in simple shear, one
 * mobility solve per orientation, enriched (gmls.enrich = stokes_strain: the line singularities
 * of gmls/enrich.c; the straining part needs the stresslets and quadrupoles). Shear
 * u = (0, 0, gamma (y - 1/2)) (flow z, gradient y, vorticity x) as the background of the periodic
 * unit box (tests/support/gmls_spheroid.h), the axis p = (0, cos phi, sin phi):
 *   Omega_x = gamma (r^2 cos^2 phi + sin^2 phi) / (r^2 + 1)   (Jeffery, Proc. R. Soc. A 102
 *   (1922) 161), r = a / b = 2, gamma = 1: 0.8, 0.5, 0.2 at phi = 0, pi/4, pi/2.
 * The box's correction is O(phi) (stresslet and rotlet lattices decay as 1/L^3; phi = 0.0145).
 * Scene: a = 0.24, b = 0.12 at the box centre, N = 12 (b = 1.44 h), m = 2, seed 1, direct solver.
 * Measured (2026-12-18, Omega_x against Jeffery):
 *   phi        0        pi/4     pi/2
 *   enriched   -0.15 %  +0.61 %  +0.64 %
 *   plain      -5.83 %  -1.86 %  +24.6 %
 * (about 25 s a solve enriched, 15 s plain, on the loaded 2-core machine). Run here: phi = 0 and
 * pi/2, enriched. Asserted: |error| < 2 % (three times the largest measured, the box's O(phi)
 * floor of 1.5 % included: the assertion is about the floor, not the scheme). The plain fit is
 * not run (SUSP_SPHEROID_PLAIN=1 runs it instead, for the table). */
#include "gmls_spheroid.h"

static double jeffery_error(gmls_enrich_mode mode, int N, double phi) {
  const double a = 0.24, b = 0.12, r = a / b, G[9] = {0, 0, 0, 0, 0, 0, 0, 1, 0};
  const double p[3] = {0.0, cos(phi), sin(phi)};
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  spheroid_run run;
  spheroid_solve(N, 2, mode, a, b, p, G, &in, &run);
  const double wj = (r * r * cos(phi) * cos(phi) + sin(phi) * sin(phi)) / (r * r + 1.0);
  const double err = run.res.w[0] / wj - 1.0;
  printf("%s N = %d, phi = %.4f: Omega = (%.4f, %.1e, %.1e) (Jeffery %.4f: %+.2f %%), V = (%.1e, "
         "%.1e, %.1e); points %d, %.1f s\n",
         mode == GMLS_ENRICH_NONE ? "plain   " : "enriched", spheroid_n(N), phi, run.res.w[0],
         run.res.w[1], run.res.w[2], wj, 100.0 * err, run.res.v[0], run.res.v[1], run.res.v[2],
         run.info.npoints, run.info.time.total);
  return err;
}

static void test_spheroid_jeffery(void **state) {
  (void)state;
  const gmls_enrich_mode mode =
      getenv("SUSP_SPHEROID_PLAIN") ? GMLS_ENRICH_NONE : GMLS_ENRICH_STOKES_STRAIN;
  const double phis[2] = {0.0, 0.5 * M_PI};
  double e[2];
  for (int i = 0; i < 2; i++)
    e[i] = jeffery_error(mode, 12, phis[i]);
  if (mode == GMLS_ENRICH_NONE) return; /* the table's plain column: nothing asserted */
  for (int i = 0; i < 2; i++)
    assert_true(fabs(e[i]) < 0.02);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_spheroid_jeffery),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
