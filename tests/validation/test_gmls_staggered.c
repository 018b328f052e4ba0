/* Divergence-free reconstruction and staggered operators, h-convergence (METHOD.md §2,
 * seed §7.1.1-7.1.2):
 *  - div-free basis of degree m: value of a div-free field at order m + 1, curl curl at m - 1;
 *  - staggered Laplacian div_h grad_h (eqs. 7.1.3-7.1.4, flux field p of degree m) at order m
 *    (DEPENDENCIES.md: measured O(h^m) with Compadre), m = 2, 3, 4, Cartesian and jittered;
 *    the same with the general vector basis of eq. 7.1.4 (pivoted QR), jittered;
 *  - curl curl of a div-free field on the scalar clones (order m - 1), for comparison.
 * RMS error over targets near the centre; asserts rate >= expected - 0.3. */
#include "gmls_test_util.h"

static void study(gmls_basis basis, int m, double jitter, int divfree_data, const gmls_op *ops,
                  int nops, const double *expect) {
  susp_ctx *ctx = susp_test_ctx();
  tfield f;
  tfield_default(&f, divfree_data);
  tu_conv c;
  tu_conv_setup(&c, basis, m, jitter, 5, ops, nops, &f);
  c.ntgt = 30;
  double err[TU_MAX_RES][8], emax[TU_MAX_RES][8];
  tu_convergence(ctx, &c, err, emax);
  char name[64];
  snprintf(name, sizeof(name), "3D %s %s", gmls_basis_name(basis),
           jitter > 0 ? "jittered" : "cartesian");
  tu_report(name, &c, err, emax, expect, 0.3);
  susp_ctx_destroy(&ctx);
}

static void divfree(double jitter) {
  const gmls_op ops[] = {GMLS_OP_VALUE, GMLS_OP_CURLCURL};
  for (int m = 2; m <= 4; m++) {
    const double expect[] = {m + 1, m - 1};
    study(GMLS_BASIS_DIVFREE, m, jitter, 1, ops, 2, expect);
  }
}

static void staggered(gmls_basis basis, double jitter) {
  const gmls_op ops[] = {GMLS_OP_STAG_LAPLACIAN};
  for (int m = 2; m <= 4; m++) {
    const double expect[] = {m};
    study(basis, m, jitter, 0, ops, 1, expect);
  }
}

/* Curl curl of div-free data on the scalar clones, for comparison with the div-free basis
 * (same expected order m - 1, printed next to each other). */
static void curlcurl_clones(double jitter) {
  const gmls_op ops[] = {GMLS_OP_CURLCURL};
  for (int m = 2; m <= 4; m++) {
    const double expect[] = {m - 1};
    study(GMLS_BASIS_VECTOR, m, jitter, 1, ops, 1, expect);
  }
}

static void test_divfree_cartesian(void **state) {
  (void)state;
  divfree(0.0);
}
static void test_divfree_jittered(void **state) {
  (void)state;
  divfree(0.5);
}
static void test_staggered_cartesian(void **state) {
  (void)state;
  staggered(GMLS_BASIS_STAGGERED, 0.0);
}
static void test_staggered_jittered(void **state) {
  (void)state;
  staggered(GMLS_BASIS_STAGGERED, 0.5);
}
/* The general vector form of eq. 7.1.4 (pivoted QR): the same order m */
static void test_staggered_vector_jittered(void **state) {
  (void)state;
  staggered(GMLS_BASIS_STAGGERED_VECTOR, 0.5);
}
static void test_curlcurl_clones_jittered(void **state) {
  (void)state;
  curlcurl_clones(0.5);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_divfree_cartesian),
      cmocka_unit_test(test_divfree_jittered),
      cmocka_unit_test(test_staggered_cartesian),
      cmocka_unit_test(test_staggered_jittered),
      cmocka_unit_test(test_staggered_vector_jittered),
      cmocka_unit_test(test_curlcurl_clones_jittered),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
