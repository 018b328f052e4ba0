/* GMLS Stokes, manufactured solution in a box with walls on all six faces (seed eqs.
 * 7.1.5-7.1.6, METHOD.md §2): the field of gmls_stokes_testing.h (smooth, div-free), the
 * forcing f = -lap u + grad p and its divergence given, u on the walls. Errors (RMS over all
 * points; pressure after removing the mean over the points) vs spacing h on jittered clouds
 * (jitter 0.3 h, seed 1), direct solve (UMFPACK).
 * Expected order: m - 1 for both, from the truncation order of the curl curl operator on the
 * div-free basis (docs/accuracy_cost_gmls.md: 0.97 / 2.03 / 3.01 at m = 2 / 3 / 4, jittered),
 * which enters the momentum rows and the Neumann datum. Asserted: observed >= expected - 0.3
 * (issue 11's tolerance), and the relative residual of the direct solve < 1e-10.
 * Default suite: m = 2 at h = 1/5, 1/6, 1/8 (a few seconds); m = 2, 3, 4 at h = 1/6 .. 1/12 in
 * tests/slow/test_gmls_stokes_mms_long.c. */
#include "gmls_stokes_testing.h"

static void test_mms_m2(void **state) {
  (void)state;
  const double hs[] = {1.0 / 5, 1.0 / 6, 1.0 / 8};
  tst_mms_study(2, 3, hs);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mms_m2),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
