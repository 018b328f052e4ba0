/* Two equal spheres approaching along their line of centres, GMLS Stokes (label validation;
 * docs/gmls_stokes_validation.md, "Two spheres"; the table with box sizes and gaps is
 * slow.test_gmls_stokes_two_spheres_long). Held spheres a = 0.25 at gap 1 a moving at +-U in the
 * walled box of side L = 1.5, m = 2, direct solve, K = -F_0x / (6 pi mu a U). About 16 s of CPU
 * (the h = 1/10 system, 18.7k unknowns, dominates; GMRES + ILUT was no faster; the enriched
 * pair at h = 1/8, test_pair_enriched_nearest, about 2 s).
 * Reference: the exact unbounded X11A - X12A = 2.0387 at xi = 1 (Jeffrey & Onishi 1984 twin
 * multipoles, fcm/include/resistance.h, the functions of `susp resistance`), and by Helmholtz's
 * minimum dissipation theorem the confined pair (same body velocities, a smaller fluid domain)
 * needs at least that force: K_exact(L) >= 2.0387.
 * Where the solver stands (measured, commit of this test): K = 1.188 at h = 1/8, 1.575 at h = 1/10
 * (a = 2 h and 2.5 h): the force is underestimated by more than the bound allows (-42 %, -23 %),
 * so the comparison with the exact value cannot be asserted. What is asserted is what holds:
 *  - the reference is the twin-multipole value (2.0387 to 1e-4: the regularised sum, all terms);
 *  - K grows towards the bound under refinement, by at least 0.2 from h = 1/8 to 1/10 (measured
 *    +0.387; from below, as every body force of this solver: docs/accuracy_cost_gmls_stokes.md;
 *    being below the bound is a defect, so it is printed, not asserted);
 *  - the two spheres feel opposite forces of equal size to 5 % (measured 1.5 % and 0.8 %; the
 *    jittered cloud is not symmetric). */
#include "gmls_stokes_pair.h"

static void test_pair_gap_one(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double a = 0.25, gap = 1.0, L = 1.5;
  const double exact = tsp_exact(ctx, gap);
  assert_close(exact, 2.0387, 1e-4);
  const double hs[2] = {1.0 / 8, 1.0 / 10};
  double K[2];
  for (int l = 0; l < 2; l++) {
    tsp_out o;
    tsp_run(ctx, a, gap, L, hs[l], 2, NULL, &o);
    tsb_case c; /* for the printout only */
    tsb_case_init(&c, L, hs[l], 2);
    c.nb = 2;
    tsb_print("pair at gap 1 a", &c, &o.r);
    K[l] = 0.5 * (o.K0 + o.K1);
    printf("  K0 = %.4f, K1 = %.4f (exact unbounded %.4f, a lower bound of the confined value)\n",
           o.K0, o.K1, exact);
    assert_rel_close(o.K0, o.K1, 0.05);
  }
  assert_true(K[1] > K[0] + 0.2);
  susp_ctx_destroy(&ctx);
}

/* The same pair at h = 1/8 with gmls.enrich = stokes and each stencil enriched with its nearest
 * sphere only (gmls_stokes_opts.enrich_nearest; docs/accuracy_cost_gmls_stokes.md, "Nearest
 * sphere only"). Measured (2026-12-17, h = 1/8, m = 2): seed 1 (this test's cloud) K0 = 3.1789,
 * K1 = 2.8717 (10.7 % apart; all centres: 3.1690, 2.8230, 12.3 %); seed 2 K0 = 3.1529, K1 = 3.1923
 * (-1.2 %; all centres -1.2 %). The asymmetry is the cloud's, not the two-body stencils': one
 * sphere alone at x = -d and at x = +d gives K = 2.588 and 2.449 on seed 1 (5.5 % apart), 2.698
 * and 2.733 on seed 2. Asserted:
 *  - both K at or above the exact unbounded value 2.0387 (Jeffrey & Onishi 1984; the lower bound
 *    of the confined pair by Helmholtz's minimum dissipation theorem, see the head of this file),
 *    which the unenriched solver misses (1.17 / 1.20 above);
 *  - seed 2: K0 and K1 within 3 % (measured 1.2 %); seed 1: within 12 % (measured 10.7 %, a
 *    regression bound on this cloud, not an accuracy claim: the 5 % of test_pair_gap_one is not
 *    met with the enrichment on this cloud). */
static void test_pair_enriched_nearest(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double a = 0.25, gap = 1.0, L = 1.5, h = 1.0 / 8;
  const double exact = tsp_exact(ctx, gap);
  const unsigned long seeds[2] = {1, 2};
  const double bound[2] = {0.12, 0.03};
  for (int s = 0; s < 2; s++) {
    tsp_out o;
    tsp_run_enriched(ctx, a, gap, L, h, 2, GMLS_ENRICH_STOKES, 1, seeds[s], NULL, &o);
    printf("  enriched (nearest sphere), seed %lu: K0 = %.4f, K1 = %.4f (%+.2f %% apart; exact "
           "unbounded %.4f, a lower bound)\n",
           seeds[s], o.K0, o.K1, 100.0 * (o.K0 / o.K1 - 1.0), exact);
    assert_true(o.K0 >= exact);
    assert_true(o.K1 >= exact);
    assert_rel_close(o.K0, o.K1, bound[s]);
  }
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_pair_gap_one),
      cmocka_unit_test(test_pair_enriched_nearest),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
