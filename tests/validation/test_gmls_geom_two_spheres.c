/* Two equal spheres settling side by side, GMLS Stokes with gmls.enrich = stokes (issue 13;
 * scene, symmetric cloud, confinement removal and reference: tests/support/gmls_geom_pair.h;
 * the table over gaps and directions: slow.test_gmls_geom_two_spheres_long and
 * docs/accuracy_cost_gmls_geometry.md, "Two spheres settling").
 *
 * Box L = 2, a = 0.25, gap 1 a (centre distance 3 a), h = 1/6 (a = 1.5 h), m = 2, direct solve;
 * two solves of about 2.6k points (about 5 s of CPU each on the loaded machine).
 * Confinement removed by one reflection: the box slows each sphere of the pair by its own wall
 * reflection W00 (the lone sphere at x = +d: U_s - U0, equal at -d by the box's symmetry) and by
 * the box's reflection of the other sphere's flow at its place, W01 (the lone sphere's GMLS
 * field minus its unbounded Stokes flow, fitted at x = -d); the unbounded speed is then estimated
 * as U_p - W00 - W01. Left out: terms of order W (a / L) (a / r) (the reflected flow's gradient
 * acting through the other sphere) and beyond; W00 = -0.43, W01 = -0.33 here. The plain ratio
 * U_p / U_s does not remove the confinement: the pair's reflection is about twice the lone
 * sphere's (0.51 / 0.57 = 0.90 against the unbounded 1.27). */
#include "gmls_geom_pair.h"

/* The reference at a large gap against the far-field mobility functions of two equal spheres
 * (Batchelor 1976, J. Fluid Mech. 74, 1; lambda = 1: A11 = 1 - 15/(4 s^4), A12 = 3/(2s) - 1/s^3,
 * B11 = 1, B12 = 3/(4s) + 1/(2s^3), each to O(s^-6), s = r/a): along the line U/U0 = A11 + A12,
 * side by side B11 + B12, torque-free. At s = 22 the left-out terms are about 1e-8; asserted 1e-6.
 * Also prints the gap 1 values (the references of the scene test below). */
static void test_exact_reference(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double s = 22.0, g = s - 2.0;
  double w;
  susp_res_twin *twin = tgp_twin(ctx, 100);
  const double along = tgp_exact(ctx, twin, g, 0, &w);
  assert_true(fabs(w) < 1e-12);
  const double side = tgp_exact(ctx, twin, g, 1, &w);
  const double fa = 1.0 + 1.5 / s - 1.0 / (s * s * s) - 3.75 / (s * s * s * s);
  const double fs = 1.0 + 0.75 / s + 0.5 / (s * s * s);
  printf("s = %g: along %.9f (far field %.9f), side %.9f (far field %.9f), Omega a/U0 %.3e\n", s,
         along, fa, side, fs, w);
  assert_true(fabs(along - fa) < 1e-6);
  assert_true(fabs(side - fs) < 1e-6);
  const double a1 = tgp_exact(ctx, twin, 1.0, 0, NULL), s1 = tgp_exact(ctx, twin, 1.0, 1, &w);
  printf("gap 1 a: along %.6f, side %.6f, side Omega_z a/U0 %.6f\n", a1, s1, w);
  /* K = 100 against K = 200 (the default of the resistance tests) at the smallest gap used */
  susp_res_twin *t200 = tgp_twin(ctx, 200);
  for (int dir = 0; dir < 2; dir++) {
    const double u100 = tgp_exact(ctx, twin, 0.5, dir, NULL);
    const double u200 = tgp_exact(ctx, t200, 0.5, dir, NULL);
    printf("gap 0.5 a, %s: K = 100 %.10f, K = 200 %.10f\n", dir ? "side" : "along", u100, u200);
    assert_true(fabs(u100 - u200) < 1e-9);
  }
  susp_res_twin_destroy(&t200);
  susp_res_twin_destroy(&twin);
  susp_ctx_destroy(&ctx);
}

static void test_side_by_side_gap_one(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  tgp_case c;
  tgp_case_init(&c, 0.25, 1.0, 2.0, 1.0 / 6.0, 1);
  c.jitter = 0.3;
  tgp_out p, s;
  tgp_run(ctx, &c, &p);
  c.nb = 1;
  tgp_run(ctx, &c, &s);
  susp_res_twin *twin = tgp_twin(ctx, 100);
  const double exact = tgp_exact(ctx, twin, c.g, 1, NULL);
  susp_res_twin_destroy(&twin);
  const double w00 = s.u[0] - 1.0, w01 = s.refl, est = p.u[0] - w00 - w01;
  printf("pair: U/U0 = %.6f, %.6f (%+.2e apart), Omega_z a/U0 = %+.5f, %+.5f; %d points, %.1f s\n"
         "lone sphere: U_s/U0 = %.6f (W00 = %+.5f), reflection at the other place W01 = %+.5f, "
         "%.1f s\nunbounded estimate U_p - W00 - W01 = %.5f, exact %.5f (%+.2f %%)\n",
         p.u[0], p.u[1], p.u[0] / p.u[1] - 1.0, p.w[0], p.w[1], p.npoints, p.time, s.u[0], w00, w01,
         s.time, est, exact, 100.0 * (est / exact - 1.0));
  /* symmetric cloud: the two speeds agree to TGP_SYM_BOUND */
  assert_true(fabs(p.u[0] / p.u[1] - 1.0) < TGP_SYM_BOUND);
  assert_true(fabs(p.w[0] + p.w[1]) < TGP_SYM_BOUND);
  assert_true(fabs(est / exact - 1.0) < TGP_EST_BOUND);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_exact_reference),
      cmocka_unit_test(test_side_by_side_gap_one),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
