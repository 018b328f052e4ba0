/* GMLS Stokes: a free sphere in a shear box (seed §7.1.3.1). Box [-1/2, 1/2]^3 with walls on
 * all six faces carrying u = (0, 0, y); sphere of radius a = 0.25 at the centre (the seed's
 * radius 1/2 would touch the walls; METHOD.md §2: by the cubic symmetry Omega_x = 1/2 exactly
 * for any centred radius, V = 0 and Omega_y = Omega_z = 0). N = 1/h lattice points per side.
 * Seed Table 7.1: |Omega_x - 0.5| = 6.8e-4 (N = 12), 3.2e-3 (24), 1.5e-4 (32).
 * Asserted here (default suite, N = 12, m = 2): |Omega_x - 0.5| < 6.8e-4 (the seed's error at
 * the same N), and the free-body rows: |F|, |T| of the traction quadrature below 1e-9 (zero
 * load, solver tolerance: the direct solve's residual is ~1e-14). The N = 16, 24 table is
 * tests/slow/test_gmls_stokes_shear_long.c. */
#include "gmls_stokes_testing.h"
#include <stdlib.h>

static void run(int N, int m, double *err, double *fmx, gmls_stokes_info *info,
                gmls_body_result *res) {
  susp_ctx *ctx = susp_test_ctx();
  gmls_box box;
  tst_box(&box, -0.5, 0.5, 1);
  susp_shape sph;
  assert_int_equal(susp_shape_sphere(ctx, 0.25, &sph), 0);
  gmls_body body;
  memset(&body, 0, sizeof(body));
  body.shape = &sph;
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / N;
  if (getenv("DBG_RH")) co.refine_h = co.h * atof(getenv("DBG_RH"));
  if (getenv("DBG_RW")) co.refine_width = atof(getenv("DBG_RW"));
  if (getenv("DBG_NS")) body.nsurf = atoi(getenv("DBG_NS"));
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &body, 1, &co, &cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = m;
  o.grad_u[2 * 3 + 1] = 1.0; /* u_z = y */
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, &body, 1, &o), 0);
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  assert_int_equal(gmls_stokes_solve(st, &in), 0);
  assert_int_equal(gmls_stokes_body(st, 0, res), 0);
  gmls_stokes_get_info(st, info);
  *err = fabs(res->w[0] - 0.5);
  *fmx = 0.0;
  for (int c = 0; c < 3; c++)
    *fmx = fmax(*fmx, fmax(fabs(res->f[c]), fabs(res->t[c])));
  printf("N = %d, m = %d: points %d (fluid %d, wall %d, surface %d), unknowns %lld, nonzeros "
         "%lld\n  Omega = (%.6f, %.2e, %.2e), |Omega_x - 0.5| = %.2e, V = (%.1e, %.1e, %.1e), "
         "max |F|, |T| = %.1e, residual %.1e\n  time: stencils %.2f s, assembly %.2f s, "
         "factor %.2f s, solve %.2f s\n",
         N, m, info->npoints, info->nfluid, info->nwall, info->nsurface, info->unknowns,
         info->nonzeros, res->w[0], res->w[1], res->w[2], *err, res->v[0], res->v[1], res->v[2],
         *fmx, info->stats.residual, info->time.stencils, info->time.assemble,
         info->time.solver_setup, info->time.solve);
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

static void test_shear_n12(void **state) {
  (void)state;
  double err, fm;
  gmls_stokes_info info;
  gmls_body_result res;
  const int N = getenv("DBG_N") ? atoi(getenv("DBG_N")) : 12;
  const int m = getenv("DBG_M") ? atoi(getenv("DBG_M")) : 2;
  run(N, m, &err, &fm, &info, &res);
  assert_true(err < 6.8e-4);
  assert_true(fm < 1e-9);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_shear_n12),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
