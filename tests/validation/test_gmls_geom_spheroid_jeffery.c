/* Jeffery's rotation rate of a force- and torque-free prolate spheroid in simple shear, one
 * mobility solve per orientation, enriched (gmls.enrich = stokes_strain: the line singularities
 * of gmls/enrich.c; the straining part needs the stresslets and quadrupoles). Shear
 * u = (0, 0, gamma (y - 1/2)) (flow z, gradient y, vorticity x) as the background of the periodic
 * unit box (tests/support/gmls_spheroid.h), the axis p = (0, cos phi, sin phi):
 *   Omega_x = gamma (r^2 cos^2 phi + sin^2 phi) / (r^2 + 1)   (Jeffery, Proc. R. Soc. A 102
 *   (1922) 161), r = a / b = 2, gamma = 1: 0.8, 0.5, 0.2 at phi = 0, pi/4, pi/2.
 * The box's correction is O(phi) (stresslet and rotlet lattices decay as 1/L^3; phi = 0.0145). */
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
  const double phis[3] = {0.0, 0.25 * M_PI, 0.5 * M_PI};
  double e[3];
  for (int i = 0; i < 3; i++)
    e[i] = jeffery_error(mode, 12, phis[i]);
  for (int i = 0; i < 3; i++)
    assert_true(fabs(e[i]) < 0.05);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_spheroid_jeffery),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
