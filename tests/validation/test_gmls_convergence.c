/* GMLS h-convergence of the standard operators (METHOD.md §2): a k-th derivative of a degree-m
 * fit converges at order m + 1 - k (value m + 1, gradient/div/curl m, Laplacian m - 1), on
 * Cartesian and jittered clouds, m = 2, 3, 4 (curl curl on the vector clones: m - 1). Field: Im
 * exp(z . x) (exact derivatives). Rates are least-squares slopes over h = 1/14 .. 1/40 of the RMS
 * error (targets within 0.15 of the centre, so the supports stay inside [0,1]^3); the test asserts
 * rate >= expected - 0.3. */
#include "gmls_test_util.h"

static void study(gmls_basis basis, int m, double jitter, const gmls_op *ops, int nops,
                  const double *expect) {
  susp_ctx *ctx = susp_test_ctx();
  tfield f;
  tfield_default(&f, 0);
  tu_conv c;
  tu_conv_setup(&c, basis, m, jitter, 5, ops, nops, &f);
  double err[TU_MAX_RES][8], emax[TU_MAX_RES][8];
  tu_convergence(ctx, &c, err, emax);
  char name[64];
  snprintf(name, sizeof(name), "3D %s %s", gmls_basis_name(basis),
           jitter > 0 ? "jittered" : "cartesian");
  tu_report(name, &c, err, emax, expect, 0.3);
  susp_ctx_destroy(&ctx);
}

static void scalar_ops(double jitter) {
  const gmls_op ops[] = {GMLS_OP_VALUE, GMLS_OP_GRAD, GMLS_OP_LAPLACIAN};
  for (int m = 2; m <= 4; m++) {
    const double expect[] = {m + 1, m, m - 1};
    study(GMLS_BASIS_SCALAR, m, jitter, ops, 3, expect);
  }
}

/* Curl curl on the scalar clones (grad div - lap from second derivatives, a general field):
 * a second derivative, order m - 1. */
static void vector_ops(double jitter) {
  const gmls_op ops[] = {GMLS_OP_DIV, GMLS_OP_CURL, GMLS_OP_CURLCURL};
  for (int m = 2; m <= 4; m++) {
    const double expect[] = {m, m, m - 1};
    study(GMLS_BASIS_VECTOR, m, jitter, ops, 3, expect);
  }
}

static void test_scalar_cartesian(void **state) {
  (void)state;
  scalar_ops(0.0);
}
static void test_scalar_jittered(void **state) {
  (void)state;
  scalar_ops(0.5);
}
static void test_vector_cartesian(void **state) {
  (void)state;
  vector_ops(0.0);
}
static void test_vector_jittered(void **state) {
  (void)state;
  vector_ops(0.5);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_scalar_cartesian),
      cmocka_unit_test(test_scalar_jittered),
      cmocka_unit_test(test_vector_cartesian),
      cmocka_unit_test(test_vector_jittered),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
