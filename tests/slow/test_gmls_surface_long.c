/* Longer h-refinement of the GMLS rates on the surface of a particle (label slow; the default
 * suite keeps the 4-level study of tests/validation/test_gmls_wall.c, test_particle_surface).
 * Same setup: sphere R = 0.25 at the centre of [0,1]^3, volume points of a jittered cloud
 * (jitter 0.5, seed 4) outside r > R + h/2, Fibonacci surface points (spacing ~h), default
 * GMLS parameters; but levels h = 1/40 .. 1/160 and EVERY surface point a target (RMS over
 * 1257 .. 20107 targets instead of 40, whose sample of the one-sided configurations is noisy).
 * Rates are least-squares slopes over the finest 4 levels (h = 1/56 .. 1/160). Expected orders
 * (METHOD.md §2): value m + 1, gradient m, Laplacian m - 1 (standard GMLS, m + 1 - k for a k-th
 * derivative), staggered Laplacian m (seed §7.1.1); asserted rate >= expected - 0.3 as in the
 * short studies. Why the finer levels (docs/accuracy_cost_gmls.md): the surface stencils are
 * pre-asymptotic in h/R, the pairwise rates rise with refinement (m = 4 staggered: 2.84, 3.22,
 * 3.68, 3.75, 3.78, 3.88 from h = 1/20 to 1/160); larger supports do not help (they see more
 * curvature). About 40 s. */
#include "gmls_test_util.h"

enum { NLEV = 5, NOPS = 4 };
static const int levels[NLEV] = {40, 56, 80, 112, 160};

/* RMS errors of value, gradient, Laplacian (scalar basis) and staggered Laplacian at level n
 * for degrees m = 2..4: e[m - 2][q]. */
static void level_errors(susp_ctx *ctx, int n, double e[3][NOPS]) {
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
  gmls_cloud_free(&vol);
  tfield f;
  tfield_default(&f, 0);
  double *u = malloc(sizeof(double) * cl.n);
  for (int j = 0; j < cl.n; j++)
    u[j] = tu_d1(tfield_deriv, &f, 0, -1, cl.x + 3 * j, 3);
  const int nt = sur.n;
  const double *tx = sur.x;
  const gmls_op ops[NOPS] = {GMLS_OP_VALUE, GMLS_OP_GRAD, GMLS_OP_LAPLACIAN,
                             GMLS_OP_STAG_LAPLACIAN};
  double *y = malloc(sizeof(double) * 3 * nt);
  for (int m = 2; m <= 4; m++)
    for (int stag = 0; stag <= 1; stag++) {
      gmls_params p;
      gmls_params_default(3, stag ? GMLS_BASIS_STAGGERED : GMLS_BASIS_SCALAR, m, &p);
      gmls_stencils *s = NULL;
      const int rc =
          gmls_stencils_compute(ctx, &p, &cl, nt, tx, stag ? ops + 3 : ops, stag ? 1 : 3, &s);
      if (rc) susp_error_print(ctx);
      assert_int_equal(rc, 0);
      for (int q = stag ? 3 : 0; q < (stag ? 4 : 3); q++) {
        const gmls_csr *a = gmls_stencils_op(s, ops[q]);
        const int nout = a->nrows / nt;
        double e2 = 0.0;
        gmls_csr_apply(a, u, y);
        for (int t = 0; t < nt; t++)
          for (int o = 0; o < nout; o++) {
            const double d =
                y[t * nout + o] - tu_exact_op(ops[q], o, tfield_deriv, &f, 1, tx + 3 * t, 3);
            e2 += d * d;
          }
        e[m - 2][q] = sqrt(e2 / ((double)nt * nout));
      }
      gmls_stencils_destroy(&s);
    }
  free(y);
  free(u);
  free(cl.x);
  gmls_cloud_free(&sur);
}

static double slope(const double *e, int r0, int r1) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const int n = r1 - r0;
  for (int r = r0; r < r1; r++) {
    const double x = log(1.0 / levels[r]), y = log(e[r]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

static void test_surface_long(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  double e[NLEV][3][NOPS];
  for (int r = 0; r < NLEV; r++)
    level_errors(ctx, levels[r], e[r]);
  const gmls_op ops[NOPS] = {GMLS_OP_VALUE, GMLS_OP_GRAD, GMLS_OP_LAPLACIAN,
                             GMLS_OP_STAG_LAPLACIAN};
  for (int m = 2; m <= 4; m++)
    for (int q = 0; q < NOPS; q++) {
      const double expect = q == 3 ? m : m + 1 - q;
      double er[NLEV];
      printf("  long sphere surface %-19s m=%d rms:", gmls_op_name(ops[q]), m);
      for (int r = 0; r < NLEV; r++) {
        er[r] = e[r][m - 2][q];
        printf(" %.2e", er[r]);
      }
      printf("  pairwise:");
      for (int r = 1; r < NLEV; r++)
        printf(" %.2f", slope(er, r - 1, r + 1));
      const double rate = slope(er, NLEV - 4, NLEV);
      printf("  rate(h=1/56..1/160) %.2f (expected %.0f)\n", rate, expect);
      fflush(stdout);
      assert_true(rate >= expect - 0.3);
    }
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_surface_long)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
