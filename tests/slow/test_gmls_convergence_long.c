/* Longer h-refinement of the GMLS rates (label slow; the default suite keeps the 5-level
 * studies of tests/validation/test_gmls_*.c): 6 levels h = 1/10 .. 1/56 on jittered clouds,
 * rates as least-squares slopes over the finest 4 (h = 1/20 .. 1/56), so that pre-asymptotic
 * coarse levels weigh less. Expected orders (METHOD.md §2): value m + 1, gradient m, Laplacian
 * m - 1, div-free curl curl m - 1, staggered Laplacian m (seed §7.1.1, DEPENDENCIES.md);
 * asserted rate >= expected - 0.3 as in the short studies. */
#include "gmls_test_util.h"

static void study(gmls_basis basis, int m, int divfree_data, const gmls_op *ops, int nops,
                  const double *expect) {
  susp_ctx *ctx = susp_test_ctx();
  tfield f;
  tfield_default(&f, divfree_data);
  tu_conv c;
  tu_conv_setup(&c, basis, m, 0.5, 6, ops, nops, &f);
  double err[TU_MAX_RES][8], emax[TU_MAX_RES][8];
  tu_convergence(ctx, &c, err, emax);
  for (int q = 0; q < nops; q++) {
    /* tu_report fits from level 1; refit over the finest 4 levels (r0 = 2) */
    const double rate = tu_fit_rate(&c, err, q, 2);
    printf("  long %-16s %-19s m=%d rms:", gmls_basis_name(basis), gmls_op_name(ops[q]), m);
    for (int r = 0; r < c.nres; r++)
      printf(" %.2e", err[r][q]);
    printf("  rate(h=1/20..1/56) %.2f (max-norm %.2f; expected %.0f)\n", rate,
           tu_fit_rate(&c, emax, q, 2), expect[q]);
    fflush(stdout);
    assert_true(rate >= expect[q] - 0.3);
  }
  susp_ctx_destroy(&ctx);
}

static void test_long_scalar(void **state) {
  (void)state;
  const gmls_op ops[] = {GMLS_OP_VALUE, GMLS_OP_GRAD, GMLS_OP_LAPLACIAN};
  for (int m = 2; m <= 4; m++) {
    const double expect[] = {m + 1, m, m - 1};
    study(GMLS_BASIS_SCALAR, m, 0, ops, 3, expect);
  }
}

static void test_long_divfree(void **state) {
  (void)state;
  const gmls_op ops[] = {GMLS_OP_VALUE, GMLS_OP_CURLCURL};
  for (int m = 2; m <= 4; m++) {
    const double expect[] = {m + 1, m - 1};
    study(GMLS_BASIS_DIVFREE, m, 1, ops, 2, expect);
    const double cc[] = {m - 1};
    study(GMLS_BASIS_VECTOR, m, 1, ops + 1, 1, cc); /* curl curl on the scalar clones */
  }
}

static void test_long_staggered(void **state) {
  (void)state;
  const gmls_op ops[] = {GMLS_OP_STAG_LAPLACIAN};
  for (int m = 2; m <= 4; m++) {
    const double expect[] = {m};
    study(GMLS_BASIS_STAGGERED, m, 0, ops, 1, expect);
  }
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_long_scalar),
      cmocka_unit_test(test_long_divfree),
      cmocka_unit_test(test_long_staggered),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
