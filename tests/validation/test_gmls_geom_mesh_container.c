/* The mesh path of the spherical container against the analytic spherical container
 * (tests/support/gmls_geom_container.h: same scene, a/R = 0.25, enriched). */
#include "gmls_geom_container.h"

static void test_mesh_vs_analytic(void **state) {
  (void)state;
  tgc_run an, me;
  tgc_solve(0, 0.25, 12, 2, &an);
  tgc_solve(1, 0.25, 12, 2, &me);
  printf("difference mesh - analytic: K %+.3e, Omega %+.3e (relative)\n", me.k / an.k - 1.0,
         me.w / an.w - 1.0);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mesh_vs_analytic),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
