/* GMLS Stokes, manufactured solution in a box with walls on all six faces (seed eqs.
 * 7.1.5-7.1.6, METHOD.md §2): the field of gmls_stokes_testing.h (smooth, div-free), the
 * forcing f = -lap u + grad p and its divergence given, u on the walls. Errors (RMS over all
 * points; pressure after removing the mean over the points) vs spacing h for m = 2, 3, 4 on
 * jittered clouds (jitter 0.3 h, seed 1), direct solve (UMFPACK).
 * Expected order: m - 1 for both, from the truncation order of the curl curl operator on the
 * div-free basis (docs/accuracy_cost_gmls.md: 0.97 / 2.03 / 3.01 at m = 2 / 3 / 4, jittered),
 * which enters the momentum rows and the Neumann condition. Asserted: observed >= expected - 0.3
 * (issue 11's tolerance), and the residual of the direct solve < 1e-10. */
#include "gmls_stokes_testing.h"
#include <stdlib.h>

typedef struct mms_err {
  double eu, ep, res;
  long long nunk, nnz;
  int npts;
  double t;
} mms_err;

static void mms_run(int m, double h, mms_err *e) {
  double o_ss = 1.0;
  susp_ctx *ctx = susp_test_ctx();
  gmls_box box;
  tst_box(&box, 0.0, 1.0, 1);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = h;
  if (getenv("DBG_SEED")) co.seed = atoi(getenv("DBG_SEED"));
  if (getenv("DBG_JIT")) co.jitter = atof(getenv("DBG_JIT"));
  if (getenv("DBG_SS")) o_ss = atof(getenv("DBG_SS"));
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, NULL, 0, &co, &cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = m;
  o.support_scale = o_ss;
  o.wall_fn = tst_wall;
  o.force_fn = tst_force;
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, NULL, 0, &o), 0);
  assert_int_equal(gmls_stokes_solve(st, NULL), 0);
  const double *u, *p;
  gmls_stokes_field(st, &u, &p);
  double su = 0, sp = 0, pm = 0, pem = 0;
  const int n = cl.pts.n;
  for (int i = 0; i < n; i++) {
    double ue[3], pe;
    tst_exact(cl.pts.x + 3 * i, ue, &pe);
    pm += p[i] / n;
    pem += pe / n;
  }
  for (int i = 0; i < n; i++) {
    double ue[3], pe;
    tst_exact(cl.pts.x + 3 * i, ue, &pe);
    for (int c = 0; c < 3; c++)
      su += (u[3 * i + c] - ue[c]) * (u[3 * i + c] - ue[c]);
    sp += (p[i] - pm - (pe - pem)) * (p[i] - pm - (pe - pem));
  }
  gmls_stokes_info in;
  gmls_stokes_get_info(st, &in);
  e->eu = sqrt(su / (3.0 * n));
  e->ep = sqrt(sp / n);
  e->res = in.stats.residual;
  e->nunk = in.unknowns;
  e->nnz = in.nonzeros;
  e->npts = n;
  e->t = in.time.total;
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

static void study(int m, int nlev, const double *hs) {
  double eu[8], ep[8];
  printf("m = %d: h, points, unknowns, nonzeros, |u - u_ex|_rms, |p - p_ex|_rms, residual, time\n",
         m);
  for (int l = 0; l < nlev; l++) {
    mms_err e;
    mms_run(m, hs[l], &e);
    eu[l] = e.eu;
    ep[l] = e.ep;
    printf("  1/%-4.0f %7d %8lld %10lld  %.3e  %.3e  %.1e  %.2f s\n", 1.0 / hs[l], e.npts, e.nunk,
           e.nnz, e.eu, e.ep, e.res, e.t);
    assert_true(e.res < 1e-10);
  }
  const double ru = tst_rate(nlev, hs, eu), rp = tst_rate(nlev, hs, ep);
  printf("  observed order: velocity %.2f, pressure %.2f (expected %d, asserted >= %.1f)\n", ru, rp,
         m - 1, m - 1.3);
  assert_true(ru >= m - 1.3);
  assert_true(rp >= m - 1.3);
}

static void test_mms_m2(void **state) {
  (void)state;
  const double hs[] = {1.0 / 6, 1.0 / 8, 1.0 / 10, 1.0 / 12};
  study(2, 4, hs);
}
static void test_mms_m3(void **state) {
  (void)state;
  const double hs[] = {1.0 / 6, 1.0 / 8, 1.0 / 10, 1.0 / 12};
  study(3, 4, hs);
}
static void test_mms_m4(void **state) {
  (void)state;
  const double hs[] = {1.0 / 6, 1.0 / 8, 1.0 / 10, 1.0 / 12};
  study(4, 4, hs);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mms_m2),
      cmocka_unit_test(test_mms_m3),
      cmocka_unit_test(test_mms_m4),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
