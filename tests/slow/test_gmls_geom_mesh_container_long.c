/* The mesh / analytic spherical-container comparison of validation.test_gmls_geom_mesh_container
 * at finer clouds (tests/support/gmls_geom_container.h: a/R = 0.25, gmls.enrich = stokes, m = 2,
 * N = 16 and 20; about a minute in all). Reference: Haberman & Sayre 1958 / Happel & Brenner 1965
 * sec. 4-21, K(0.25) = 2.104938, Omega (1 - l^3).
 *
 * Asserted at each N: both K_h errors below 3 %, the mesh - analytic difference of K_h and of
 * Omega below the analytic path's own error (the paths agree to the discretisation error), and
 * the free-body rows and cross-stream bound of tgc_solve. The figures are in
 * docs/gmls_domains.md ("Mesh container against the analytic sphere"). */
#include "gmls_geom_container.h"

static void test_mesh_vs_analytic_fine(void **state) {
  (void)state;
  const int Ns[2] = {16, 20};
  for (int i = 0; i < 2; i++) {
    tgc_run an, me;
    tgc_solve(0, 0.25, Ns[i], 2, &an);
    tgc_solve(1, 0.25, Ns[i], 2, &me);
    const double dk = me.k / an.k - 1.0, dw = me.w / an.w - 1.0;
    printf("N = %d: difference mesh - analytic: K %+.3e, Omega %+.3e (relative)\n", Ns[i], dk, dw);
    assert_true(fabs(an.ek) < 0.03 && fabs(me.ek) < 0.03);
    assert_true(fabs(dk) < fabs(an.ek));
    assert_true(fabs(dw) < fabs(an.ew));
  }
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mesh_vs_analytic_fine),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
