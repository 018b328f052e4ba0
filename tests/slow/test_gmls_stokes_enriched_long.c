/* GMLS Stokes with the Stokes-singularity enrichment, the finer rows of the container table
 * (label slow; docs/accuracy_cost_gmls_stokes.md, "Enrichment"; the scene, references and run
 * are those of tests/validation/test_gmls_stokes_enriched.c, tst_container_enriched). At these
 * spacings the band 3 h no longer covers the whole container, so the result is an approximation.
 * Measured (2026-12-17, force and torque together): a/R = 0.25: K_h error +0.57 % / Omega error
 * -1.3e-3 (N = 16, m = 2), +0.25 % / +7.5e-4 (N = 20, m = 2), -0.58 % / +1.2e-3 (N = 16, m = 3);
 * a/R = 0.5, N = 20, m = 2: -1.49 % / +6.6e-4 (without the enrichment K_h is off by -50.8,
 * -42.2, -49.1, -43.0 %). Asserted: |K_h / K - 1| < 1 % at a/R = 0.25 and < 2 % at a/R = 0.5,
 * |Omega / Omega_exact - 1| < 3e-3 (the measured values with a margin: an accuracy claim at these
 * spacings, not a convergence rate; the rotation error does not fall monotonically with N). */
#include "gmls_stokes_testing.h"

static void test_enriched_rows(void **state) {
  (void)state;
  const struct {
    double l;
    int N, m;
    double tk;
  } row[] = {{0.25, 16, 2, 0.01}, {0.25, 20, 2, 0.01}, {0.25, 16, 3, 0.01}, {0.5, 20, 2, 0.02}};
  double ek[4], ew[4];
  for (int i = 0; i < 4; i++) /* every row first, then the checks: the whole table is printed */
    tst_container_enriched(row[i].l, row[i].N, row[i].m, &ek[i], &ew[i]);
  for (int i = 0; i < 4; i++) {
    assert_true(fabs(ek[i]) < row[i].tk);
    assert_true(fabs(ew[i]) < 3e-3);
  }
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_enriched_rows),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
