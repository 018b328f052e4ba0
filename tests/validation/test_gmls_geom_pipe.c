/* validation.test_gmls_geom_pipe: a sphere of radius a = 0.3 R on the axis of a pipe, free under
 * a force along the axis, zero net flux, N = 12 points across the diameter (a = 1.8 h), m = 3, the
 * Stokes-singularity enrichment on (tests/support/gmls_pipe_sphere.h: the scene, the superposition
 * and the references). The row a/R = 0.3, N = 12 of slow.test_gmls_geom_pipe_sphere_long.
 *
 * Reference: the long-pipe wall-correction factor K(0.3) = 2.370 of Haberman & Sayre 1958 (as
 * quoted in Happel & Brenner 1965, ch. 7; Bohlin 1960 gives the same to 1.3e-5). Measured
 * 2026-12-18: K_h = 2.389 (+0.8 %); without the enrichment 0.658 (-72 %). Asserted: |K_h / K - 1| <
 * 2 % (the bound the slow table uses for a/R <= 0.4, set after measuring), the free body's force
 * balance to 1e-8 and solve B's flux within 10 % of Poiseuille's. */
#include "gmls_pipe_sphere.h"

static void test_pipe_sphere_k(void **state) {
  (void)state;
  pipe_sphere_run r;
  pipe_sphere(12, 3, 0.3, GMLS_ENRICH_STOKES, &r);
  print_message("a/R = 0.3, N = 12: K_h = %.4f, Haberman-Sayre %.4f, Bohlin %.4f, %.0f s\n", r.kh,
                k_haberman(0.3), k_bohlin(0.3), r.seconds);
  assert_true(r.balance < 1e-8);
  assert_true(fabs(r.cb / (0.25 * 0.25) - 1.0) < 0.1); /* g R^2 / (4 mu) = 1/16 */
  assert_true(fabs(r.kh / k_haberman(0.3) - 1.0) < 0.02);
}

static const struct CMUnitTest tests[] = {cmocka_unit_test(test_pipe_sphere_k)};

SUSP_TEST_MAIN(tests)
