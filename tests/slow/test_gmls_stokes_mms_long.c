/* GMLS Stokes, manufactured solution (the set-up of tests/validation/test_gmls_stokes_mms.c):
 * m = 2, 3, 4 at h = 1/6, 1/8, 1/10, 1/12 (about 3 minutes); expected order m - 1 (curl curl on
 * the div-free basis), asserted observed >= expected - 0.3 for velocity and pressure. */
#include "gmls_stokes_testing.h"

static void test_mms_long(void **state) {
  (void)state;
  const double hs[] = {1.0 / 6, 1.0 / 8, 1.0 / 10, 1.0 / 12};
  for (int m = 2; m <= 4; m++)
    tst_mms_study(m, 4, hs);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mms_long),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
