/* GMLS core: basis sizes, neighbour search (exact vs brute force, periodic images), thread
 * independence of the weights, error reporting for bad stencils, clouds. */
#include "gmls_test_util.h"

static void test_basis_sizes(void **state) {
  (void)state;
  /* METHOD.md §2: 3 C(m+3,3) - C(m+2,3) = 26, 50, 85 at m = 2, 3, 4 */
  assert_int_equal(gmls_basis_size(3, GMLS_BASIS_DIVFREE, 2), 26);
  assert_int_equal(gmls_basis_size(3, GMLS_BASIS_DIVFREE, 3), 50);
  assert_int_equal(gmls_basis_size(3, GMLS_BASIS_DIVFREE, 4), 85);
  assert_int_equal(gmls_basis_size(3, GMLS_BASIS_SCALAR, 4), 35);
  assert_int_equal(gmls_basis_size(2, GMLS_BASIS_SCALAR, 6), 28);
  assert_int_equal(gmls_basis_size(3, GMLS_BASIS_STAGGERED, 2), 19);        /* C(6,3) - 1 */
  assert_int_equal(gmls_basis_size(3, GMLS_BASIS_STAGGERED_VECTOR, 2), 30); /* 3 C(5,3) */
}

/* Brute-force k nearest (minimum image) vs the stencil neighbour lists. */
static void check_neighbours(const susp_domain *dom) {
  susp_ctx *ctx = susp_test_ctx();
  gmls_cloud cl;
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  assert_int_equal(gmls_cloud_random(ctx, 3, 3000, lo, hi, 3, &cl), 0);
  gmls_params p;
  gmls_params_default(3, GMLS_BASIS_SCALAR, 2, &p);
  p.domain = dom;
  const int nt = 50;
  double tx[150];
  uint64_t st = 5;
  for (int q = 0; q < 150; q++)
    tx[q] = tu_uniform(&st) * 1.0; /* anywhere, edges included */
  const gmls_op ops[] = {GMLS_OP_VALUE};
  gmls_stencils *s = NULL;
  assert_int_equal(gmls_stencils_compute(ctx, &p, &cl, nt, tx, ops, 1, &s), 0);
  const int *ptr, *idx;
  const double *eps;
  gmls_stencils_neighbours(s, &ptr, &idx, &eps);
  double *d2 = malloc(sizeof(double) * cl.n);
  for (int t = 0; t < nt; t++) {
    for (int j = 0; j < cl.n; j++) {
      double d[3];
      for (int k = 0; k < 3; k++)
        d[k] = cl.x[3 * j + k] - tx[3 * t + k];
      if (dom) susp_domain_min_image(dom, d);
      d2[j] = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    }
    assert_int_equal(ptr[t + 1] - ptr[t], p.k);
    /* the k-th distance: count of strictly closer points must be < k, of <= must be >= k */
    const double dk = d2[idx[ptr[t + 1] - 1]];
    int closer = 0, within = 0;
    for (int j = 0; j < cl.n; j++) {
      closer += d2[j] < dk;
      within += d2[j] <= dk;
    }
    assert_true(closer < p.k && within >= p.k);
    for (int k = ptr[t] + 1; k < ptr[t + 1]; k++)
      assert_true(d2[idx[k]] >= d2[idx[k - 1]]);
    assert_close(eps[t], p.mult * sqrt(dk), 1e-14);
  }
  free(d2);
  gmls_stencils_destroy(&s);
  gmls_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

static void test_neighbours_open(void **state) {
  (void)state;
  check_neighbours(NULL);
}

static void test_neighbours_periodic(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_domain dom;
  const double L[3] = {1, 1, 1};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &dom), 0);
  check_neighbours(&dom);
  susp_domain ch;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, L, &ch), 0);
  check_neighbours(&ch);
  susp_ctx_destroy(&ctx);
}

/* Periodic images: gradient of sin(2 pi x) at a target on the box face is as accurate as in
 * the middle (the stencil wraps around). */
static void test_periodic_stencil(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_domain dom;
  const double L[3] = {1, 1, 1};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &dom), 0);
  const int np[3] = {16, 16, 16};
  const double lo[3] = {0, 0, 0};
  gmls_cloud cl;
  assert_int_equal(gmls_cloud_cartesian(ctx, 3, np, lo, L, &cl), 0);
  gmls_params p;
  gmls_params_default(3, GMLS_BASIS_SCALAR, 3, &p);
  p.domain = &dom;
  const double tx[6] = {cl.x[0], cl.x[1], cl.x[2], 0.5 + 1.0 / 32, 0.5 + 1.0 / 32, 0.5 + 1.0 / 32};
  const gmls_op ops[] = {GMLS_OP_GRAD};
  gmls_stencils *s = NULL;
  assert_int_equal(gmls_stencils_compute(ctx, &p, &cl, 2, tx, ops, 1, &s), 0);
  double *u = malloc(sizeof(double) * cl.n), y[6];
  for (int j = 0; j < cl.n; j++)
    u[j] = sin(2 * M_PI * cl.x[3 * j]);
  gmls_csr_apply(gmls_stencils_op(s, GMLS_OP_GRAD), u, y);
  const double e0 = fabs(y[0] - 2 * M_PI * cos(2 * M_PI * tx[0]));
  const double e1 = fabs(y[3] - 2 * M_PI * cos(2 * M_PI * tx[3]));
  printf("  periodic gradient error: face %.3e, centre %.3e\n", e0, e1);
  assert_true(e0 < 2.0 * e1 + 1e-12 && e0 < 1e-2);
  free(u);
  gmls_stencils_destroy(&s);
  gmls_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

/* Same weights, bit for bit, with 1 and 2 OpenMP threads, for every basis. */
static void test_threads_identical(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  gmls_cloud cl;
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  assert_int_equal(gmls_cloud_random(ctx, 3, 2000, lo, hi, 9, &cl), 0);
  const gmls_basis bases[5] = {GMLS_BASIS_SCALAR, GMLS_BASIS_VECTOR, GMLS_BASIS_DIVFREE,
                               GMLS_BASIS_STAGGERED, GMLS_BASIS_STAGGERED_VECTOR};
  const gmls_op opl[5][5] = {
      {GMLS_OP_VALUE, GMLS_OP_GRAD, GMLS_OP_LAPLACIAN},
      {GMLS_OP_VALUE, GMLS_OP_DIV, GMLS_OP_CURL, GMLS_OP_LAPLACIAN, GMLS_OP_CURLCURL},
      {GMLS_OP_VALUE, GMLS_OP_CURLCURL},
      {GMLS_OP_EDGE_DIV, GMLS_OP_STAG_LAPLACIAN},
      {GMLS_OP_EDGE_DIV, GMLS_OP_STAG_LAPLACIAN}};
  const int nops[5] = {3, 5, 2, 2, 2};
  for (int b = 0; b < 5; b++) {
    gmls_stencils *s[2] = {NULL, NULL};
    for (int th = 0; th < 2; th++) {
      gmls_params p;
      gmls_params_default(3, bases[b], 3, &p);
      p.nthreads = th + 1;
      p.store = GMLS_STORE_CSR | GMLS_STORE_FUNCTIONALS;
      assert_int_equal(gmls_stencils_compute(ctx, &p, &cl, cl.n, cl.x, opl[b], nops[b], &s[th]), 0);
    }
    for (int q = 0; q < nops[b]; q++) {
      const gmls_csr *a = gmls_stencils_op(s[0], opl[b][q]), *c = gmls_stencils_op(s[1], opl[b][q]);
      assert_int_equal(a->nrows, c->nrows);
      const int nnz = a->rowptr[a->nrows];
      assert_memory_equal(a->rowptr, c->rowptr, sizeof(int) * (a->nrows + 1));
      assert_memory_equal(a->col, c->col, sizeof(int) * nnz);
      assert_memory_equal(a->val, c->val, sizeof(double) * nnz);
    }
    int nf;
    const long *o0, *o1;
    const double *w0, *w1;
    gmls_stencils_functionals(s[0], &nf, &o0, &w0);
    gmls_stencils_functionals(s[1], &nf, &o1, &w1);
    assert_memory_equal(w0, w1, sizeof(double) * o0[cl.n]);
    printf("  %s: 1 and 2 threads identical (max cond %.2e)\n", gmls_basis_name(bases[b]),
           gmls_stencils_max_cond(s[0]));
    gmls_stencils_destroy(&s[0]);
    gmls_stencils_destroy(&s[1]);
  }
  gmls_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

/* A 3D stencil whose neighbours all lie in a plane has a rank-deficient local problem: an
 * error naming the target and suggesting a larger support. Too few neighbours likewise. */
static void test_bad_stencils(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const int np[3] = {12, 12, 1};
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 0.1};
  gmls_cloud cl;
  assert_int_equal(gmls_cloud_cartesian(ctx, 3, np, lo, hi, &cl), 0);
  gmls_params p;
  gmls_params_default(3, GMLS_BASIS_SCALAR, 2, &p);
  const gmls_op ops[] = {GMLS_OP_GRAD};
  gmls_stencils *s = NULL;
  assert_int_equal(gmls_stencils_compute(ctx, &p, &cl, 3, cl.x + 3 * 40, ops, 1, &s),
                   SUSP_ERR_INPUT);
  assert_null(s);
  printf("  planar cloud: %s [hint: %s]\n", susp_error_message(ctx), susp_error_hint_get(ctx));
  assert_non_null(strstr(susp_error_message(ctx), "target 0"));
  assert_non_null(strstr(susp_error_message(ctx), "badly conditioned"));
  assert_non_null(strstr(susp_error_hint_get(ctx), "larger support"));
  susp_error_clear(ctx);
  p.k = 8; /* < 10 functions at m = 2 */
  assert_int_equal(gmls_stencils_compute(ctx, &p, &cl, 3, cl.x, ops, 1, &s), SUSP_ERR_INPUT);
  assert_non_null(strstr(susp_error_hint_get(ctx), "larger support"));
  susp_error_clear(ctx);
  /* an operator the basis does not have */
  const gmls_op bad[] = {GMLS_OP_CURLCURL};
  gmls_params_default(3, GMLS_BASIS_SCALAR, 2, &p);
  assert_int_equal(gmls_stencils_compute(ctx, &p, &cl, 3, cl.x, bad, 1, &s), SUSP_ERR_INPUT);
  susp_error_clear(ctx);
  gmls_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

/* The support by spacing: eps = mult * (distance to the nearest other point). */
static void test_support_spacing(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const int np[3] = {10, 10, 10};
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  gmls_cloud cl;
  assert_int_equal(gmls_cloud_cartesian(ctx, 3, np, lo, hi, &cl), 0);
  gmls_params p;
  gmls_params_default(3, GMLS_BASIS_SCALAR, 2, &p);
  p.support = GMLS_SUPPORT_SPACING;
  p.mult = 2.2;
  const int t = 5 + 10 * (5 + 10 * 5); /* interior point */
  const gmls_op ops[] = {GMLS_OP_LAPLACIAN};
  gmls_stencils *s = NULL;
  assert_int_equal(gmls_stencils_compute(ctx, &p, &cl, 1, cl.x + 3 * t, ops, 1, &s), 0);
  const int *ptr;
  const double *eps;
  gmls_stencils_neighbours(s, &ptr, NULL, &eps);
  assert_close(eps[0], 0.22, 1e-12);
  /* lattice points with |d| < 2.2 h: 1 + 6 + 12 + 8 + 6 (|d| = 2) + 24 (sqrt 5 > 2.2? no: 2.236) */
  assert_int_equal(ptr[1], 1 + 6 + 12 + 8 + 6);
  gmls_stencils_destroy(&s);
  gmls_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

static void test_clouds(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  gmls_cloud cl;
  const double lo[3] = {0, 0, 0}, hi[3] = {2, 1, 1};
  assert_int_equal(gmls_cloud_random(ctx, 3, 4000, lo, hi, 1, &cl), 0);
  const double sep = 0.6 * pow(2.0 / 4000, 1.0 / 3);
  double dmin = INFINITY;
  for (int i = 0; i < 300; i++)
    for (int j = 0; j < cl.n; j++) {
      if (i == j) continue;
      double d2 = 0;
      for (int k = 0; k < 3; k++)
        d2 += pow(cl.x[3 * i + k] - cl.x[3 * j + k], 2);
      dmin = fmin(dmin, d2);
    }
  assert_true(sqrt(dmin) >= sep);
  for (int j = 0; j < cl.n; j++)
    for (int k = 0; k < 3; k++)
      assert_true(cl.x[3 * j + k] >= lo[k] && cl.x[3 * j + k] <= hi[k]);
  gmls_cloud_free(&cl);
  const int np[3] = {8, 8, 8};
  assert_int_equal(gmls_cloud_jittered(ctx, 3, np, lo, hi, 0.5, 2, &cl), 0);
  assert_int_equal(cl.n, 512);
  gmls_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

/* Options: defaults give gmls_params_default; overrides are read; bad values are errors. */
static void test_options(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const susp_opt_table *tables[] = {gmls_option_table()};
  susp_options *o = NULL;
  assert_int_equal(susp_options_create(ctx, tables, 1, &o), 0);
  gmls_params p, q;
  assert_int_equal(gmls_params_from_options(o, 3, GMLS_BASIS_VECTOR, &p), 0);
  gmls_params_default(3, GMLS_BASIS_VECTOR, 2, &q);
  assert_memory_equal(&p, &q, sizeof(p));
  assert_int_equal(susp_options_set_override(o, "gmls.order=4"), 0);
  assert_int_equal(susp_options_set_override(o, "gmls.kernel=wendland"), 0);
  assert_int_equal(susp_options_set_override(o, "gmls.neighbors=120"), 0);
  assert_int_equal(susp_options_set_override(o, "gmls.staggered_form=vector"), 0);
  assert_int_equal(gmls_params_from_options(o, 3, GMLS_BASIS_STAGGERED, &p), 0);
  assert_int_equal(p.basis, GMLS_BASIS_STAGGERED_VECTOR);
  assert_int_equal(p.degree, 4);
  assert_int_equal(p.kernel, GMLS_KERNEL_WENDLAND);
  assert_int_equal(p.k, 120);
  assert_int_equal(susp_options_set_override(o, "gmls.order=5"), 0);
  assert_int_equal(gmls_params_from_options(o, 3, GMLS_BASIS_DIVFREE, &p), SUSP_ERR_INPUT);
  susp_error_clear(ctx);
  assert_int_not_equal(susp_options_set_override(o, "gmls.order=7"), 0); /* bounds 1..6 */
  susp_error_clear(ctx);
  susp_options_destroy(&o);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_basis_sizes),
      cmocka_unit_test(test_neighbours_open),
      cmocka_unit_test(test_neighbours_periodic),
      cmocka_unit_test(test_periodic_stencil),
      cmocka_unit_test(test_threads_identical),
      cmocka_unit_test(test_bad_stencils),
      cmocka_unit_test(test_support_spacing),
      cmocka_unit_test(test_clouds),
      cmocka_unit_test(test_options),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
