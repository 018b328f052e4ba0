/* A free prolate spheroid (aspect ratio r = 2) in the shear u = (0, 0, y), GMLS Stokes (label
 * validation; docs/gmls_stokes_validation.md, "Spheroid"; the table with both aspect ratios, the
 * translation drag and the box sizes is slow.test_gmls_stokes_spheroid_long).
 * Set-up: semi-axes (0.15, 0.15, 0.3), axis p = (0, cos phi, sin phi) (gmls_body.rot about +x),
 * centred in the walled unit box [-1/2, 1/2]^3, h = 1/10 (the semi-minor axis is 1.5 h), m = 2,
 * direct solve.
 * Exact references:
 *  - phi = 45 deg: Omega_x = gamma / 2 in the walled cube as well as in unbounded fluid. The
 *    reflection y <-> z maps the cube, the body (axis (0, 1, 1)/sqrt 2) and the strain part
 *    E_yz of the shear onto themselves and flips the x component of a torque, so the strain
 *    exerts no torque about x, and the rotational part turns the body with the fluid (gamma / 2);
 *    Jeffery's rate also gives 1/2 for every r at 45 deg. Measured error 5.1e-3 (commit of this
 *    test); asserted below 1e-2.
 *  - Jeffery 1922, dphi/dt = (r^2 cos^2 phi + sin^2 phi) / (r^2 + 1): 0.8 at phi = 0 (axis along
 *    the gradient), 0.2 at phi = 90 deg (along the flow) for r = 2, unbounded. Measured in this box
 *    0.7496 and 0.2502; the confinement (O((a/L)^3) for a force- and torque-free body) and the
 *    resolution (not converged: the slow table) are not removed here, so only the ordering that
 *    Jeffery's rate implies, Omega(0) > 1/2 > Omega(90 deg), with a margin of 0.1 (a quarter of
 *    the exact modulation 0.3), is asserted. */
#include "gmls_stokes_spheroid.h"

static void test_spheroid_shear(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double r = 2.0, a = 0.3, L = 1.0, h = 0.1;
  const double phis[3] = {0.25 * M_PI, 0.0, 0.5 * M_PI};
  double w[3];
  for (int i = 0; i < 3; i++) {
    tss_out o;
    tss_run(ctx, 2, r, a, phis[i], L, h, 2, NULL, &o);
    tsb_case c; /* for the printout only */
    tsb_case_init(&c, L, h, 2);
    c.nb = 1;
    tsb_print("free spheroid r = 2 in u = (0, 0, y)", &c, &o.r);
    w[i] = o.omega;
    printf("  phi = %.0f deg: Omega_x = %.5f, Jeffery (unbounded) %.5f\n", phis[i] * 180 / M_PI,
           w[i], tss_jeffery(r, phis[i]));
  }
  assert_close(w[0], 0.5, 1e-2);
  assert_true(w[1] > 0.5 + 0.1);
  assert_true(w[2] < 0.5 - 0.1);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_spheroid_shear),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
