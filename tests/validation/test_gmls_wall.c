/* One-sided GMLS stencils keep their order (METHOD.md §2): targets on the wall y = 0 of a
 * jittered cloud in [0,1]^3, and on the surface of a sphere (a particle: Fibonacci surface
 * points plus the volume points outside it; there value/gradient/Laplacian for m = 3, 4 are
 * asserted, m = 2 and the staggered Laplacian are printed here and asserted at finer levels in
 * tests/slow/test_gmls_surface_long.c). Expected
 * orders as in the interior:
 * value m + 1, gradient m, Laplacian m - 1, staggered Laplacian m. RMS error over targets;
 * asserts rate >= expected - 0.3. */
#include "gmls_test_util.h"

static void wall(gmls_basis basis, int m, const gmls_op *ops, int nops, const double *expect) {
  susp_ctx *ctx = susp_test_ctx();
  tfield f;
  tfield_default(&f, 0);
  tu_conv c;
  tu_conv_setup(&c, basis, m, 0.5, 5, ops, nops, &f);
  c.centre[1] = -0.1; /* nearest cloud points to a ball below the wall: the first layer */
  c.rad = 0.1;
  c.ntgt = 30;
  double err[TU_MAX_RES][8], emax[TU_MAX_RES][8];
  tu_convergence(ctx, &c, err, emax);
  tu_report("3D wall, one-sided", &c, err, emax, expect, 0.3);
  susp_ctx_destroy(&ctx);
}

static void test_wall(void **state) {
  (void)state;
  const gmls_op ops[] = {GMLS_OP_VALUE, GMLS_OP_GRAD, GMLS_OP_LAPLACIAN};
  const gmls_op sops[] = {GMLS_OP_STAG_LAPLACIAN};
  for (int m = 2; m <= 4; m++) {
    const double expect[] = {m + 1, m, m - 1};
    wall(GMLS_BASIS_SCALAR, m, ops, 3, expect);
    const double sexp[] = {m};
    wall(GMLS_BASIS_STAGGERED, m, sops, 1, sexp);
  }
}

/* Sphere of radius R = 0.25 at the centre of [0,1]^3: volume points of a jittered cloud
 * outside r > R + h/2, surface points (Fibonacci, spacing ~h); targets: surface points. */
static double sphere_err(susp_ctx *ctx, int n, int m, gmls_op op, double *hout) {
  const double R = 0.25, c0[3] = {0.5, 0.5, 0.5}, h = 1.0 / n;
  const int np[3] = {n, n, n};
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  gmls_cloud vol, sur, cl;
  assert_int_equal(gmls_cloud_jittered(ctx, 3, np, lo, hi, 0.5, 4, &vol), 0);
  const int ns = (int)ceil(4.0 * M_PI * R * R / (h * h));
  assert_int_equal(gmls_cloud_sphere(ctx, ns, c0, R, &sur), 0);
  memset(&cl, 0, sizeof(cl));
  cl.dim = 3;
  cl.x = malloc(sizeof(double) * 3 * (vol.n + sur.n));
  memcpy(cl.x, sur.x, sizeof(double) * 3 * sur.n);
  cl.n = sur.n;
  for (int j = 0; j < vol.n; j++) {
    const double *x = vol.x + 3 * j;
    const double r = sqrt(pow(x[0] - 0.5, 2) + pow(x[1] - 0.5, 2) + pow(x[2] - 0.5, 2));
    if (r > R + 0.5 * h) memcpy(cl.x + 3 * cl.n++, x, sizeof(double) * 3);
  }
  const int nt = 40;
  gmls_params p;
  gmls_params_default(3, op == GMLS_OP_STAG_LAPLACIAN ? GMLS_BASIS_STAGGERED : GMLS_BASIS_SCALAR, m,
                      &p);
  const gmls_op ops[] = {op};
  gmls_stencils *s = NULL;
  const int stride = sur.n / nt;
  double *tx = malloc(sizeof(double) * 3 * nt);
  for (int t = 0; t < nt; t++)
    memcpy(tx + 3 * t, sur.x + 3 * (t * stride), sizeof(double) * 3);
  const int rc = gmls_stencils_compute(ctx, &p, &cl, nt, tx, ops, 1, &s);
  if (rc) susp_error_print(ctx);
  assert_int_equal(rc, 0);
  tfield f;
  tfield_default(&f, 0);
  double *u = malloc(sizeof(double) * cl.n);
  for (int j = 0; j < cl.n; j++)
    u[j] = tu_d1(tfield_deriv, &f, 0, -1, cl.x + 3 * j, 3);
  const gmls_csr *a = gmls_stencils_op(s, op);
  const int nout = a->nrows / nt;
  double *y = malloc(sizeof(double) * a->nrows), e2 = 0.0;
  gmls_csr_apply(a, u, y);
  for (int t = 0; t < nt; t++)
    for (int o = 0; o < nout; o++) {
      const double d = y[t * nout + o] - tu_exact_op(op, o, tfield_deriv, &f, 1, tx + 3 * t, 3);
      e2 += d * d;
    }
  free(u);
  free(y);
  free(tx);
  free(cl.x);
  gmls_stencils_destroy(&s);
  gmls_cloud_free(&vol);
  gmls_cloud_free(&sur);
  *hout = h;
  return sqrt(e2 / (nt * nout));
}

static void test_particle_surface(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const gmls_op ops[] = {GMLS_OP_VALUE, GMLS_OP_GRAD, GMLS_OP_LAPLACIAN, GMLS_OP_STAG_LAPLACIAN};
  const int ns[4] = {20, 28, 40, 56};
  for (int m = 2; m <= 4; m++)
    for (int q = 0; q < 4; q++) {
      const double expect = q == 3 ? m : m + 1 - q;
      double e[4], h[4];
      printf("  3D sphere surface  %-19s m=%d rms:", gmls_op_name(ops[q]), m);
      for (int r = 0; r < 4; r++) {
        e[r] = sphere_err(ctx, ns[r], m, ops[q], &h[r]);
        printf(" %.2e", e[r]);
      }
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (int r = 0; r < 4; r++) {
        sx += log(h[r]);
        sy += log(e[r]);
        sxx += log(h[r]) * log(h[r]);
        sxy += log(h[r]) * log(e[r]);
      }
      const double rate = (4 * sxy - sx * sy) / (4 * sxx - sx * sx);
      /* Printed only: m = 2 (its standard Laplacian, order 1: 0.64 here) and the staggered
       * Laplacian (m = 4: 3.5, below 4 - 0.3). Both are pre-asymptotic, not a loss of order:
       * tests/slow/test_gmls_surface_long.c (every surface point a target, h = 1/40 .. 1/160)
       * asserts every case, m = 2 Laplacian 0.94 and m = 4 staggered 3.80, with pairwise rates
       * rising towards the order; see docs/accuracy_cost_gmls.md. The wall test above checks
       * the staggered Laplacian on one-sided stencils for every m. */
      const int asserted = m > 2 && ops[q] != GMLS_OP_STAG_LAPLACIAN;
      printf("  rate %.2f (expected %.0f%s)\n", rate, expect, asserted ? "" : ", not asserted");
      if (asserted) assert_true(rate >= expect - 0.3);
    }
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_wall),
      cmocka_unit_test(test_particle_surface),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
