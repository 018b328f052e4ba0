/* GMLS Stokes with the Stokes-singularity enrichment (gmls_stokes_opts.enrich = stokes, set
 * here: not the default; gmls/enrich.c): a sphere of radius a = l R at the centre of a fixed
 * spherical container R = 1/2 (tst_container), mu = 1, free under F = 6 pi mu a e_x and T = 8 pi mu
 * a^3 e_z together, N = 12 points per unit length (h = 1/12), m = 2, band 3 h, seed 1.
 *
 * References: K = F / (6 pi mu a U) = (1 - l^5) / (1 - 9/4 l + 5/2 l^3 - 9/4 l^5 + l^6)
 * (Haberman & Sayre 1958; Happel & Brenner 1965 sec. 4-21; tst_container_k_exact), K(0.5) =
 * 7.2941, K(0.25) = 2.1049; rotation Omega = T (1 - l^3) / (8 pi mu a^3) (the exact rotating
 * concentric-sphere flow u_phi = (A r + B / r^2) sin theta).
 *
 * l = 0.5: the exact flow is the Stokeslet and potential dipole at the centre plus a div-free
 * field of degree 2 (psi = sin^2 theta (A/r + B r + C r^2 + D r^4)), its pressure the Stokeslet
 * pressure plus a linear one, and the rotation the rotlet plus a linear field; the band 3 h = a
 * covers the whole container at N = 12, so every local space holds the exact solution and the
 * discrete solution is exact to round-off. Measured (2026-12-17): K_h error -1.3e-15 relative,
 * Omega error 2.2e-16 (without the enrichment K_h is off by -62.5 %). Asserted: both below 1e-9
 * (round-off of the direct solve, with room for other BLAS builds).
 * l = 0.25 (sphere 1.5 h in radius): the band ends inside the container, the outer stencils are
 * polynomial only, so the result is an approximation: measured K_h error +2.04 %, Omega error
 * -1.1e-4 (without the enrichment K_h is off by -55.0 %). Asserted: |K_h / K - 1| < 3 % and
 * |Omega / Omega_exact - 1| < 5e-4 (the measured values with a margin for other clouds and
 * BLAS builds: the accuracy claimed for this resolution, docs/accuracy_cost_gmls_stokes.md,
 * "Enrichment"). */
#include "gmls_stokes_testing.h"

static void test_enriched_exact(void **state) {
  (void)state;
  double ek, ew;
  tst_container_enriched(0.5, 12, 2, &ek, &ew);
  assert_true(fabs(ek) < 1e-9);
  assert_true(fabs(ew) < 1e-9);
}

static void test_enriched_small(void **state) {
  (void)state;
  double ek, ew;
  tst_container_enriched(0.25, 12, 2, &ek, &ew);
  assert_true(fabs(ek) < 0.03);
  assert_true(fabs(ew) < 5e-4);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_enriched_exact),
      cmocka_unit_test(test_enriched_small),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
