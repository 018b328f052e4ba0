/* GMLS Stokes on 1 and 2 ranks (label mpi, run with -np 1 and -np 2): the rows are assembled by
 * the rank that owns their points and gathered for the direct solve; every stencil depends on
 * its target only, so the gathered matrix and the solution must equal those of a solve on one
 * rank (a context on MPI_COMM_SELF) to round-off. Asserted: V, Omega of a free settling sphere
 * and the field u, p equal to 1e-10 (absolute; values are O(1)), and the global nonzero count
 * equal. Set-up: closed unit box, sphere a = 0.25, N = 6, m = 2, F = (0, -6 pi a, 0). */
#include "gmls_stokes_testing.h"

#include <stdlib.h>

#include "gmls_stokes_bodies.h"

typedef struct out {
  gmls_body_result r;
  long long nnz;
  int n;
  double *u, *p;
} out;

static void solve_on(susp_ctx *ctx, out *o) {
  gmls_box box;
  tst_box(&box, 0.0, 1.0, 1);
  susp_shape sph;
  assert_int_equal(susp_shape_sphere(ctx, 0.25, &sph), 0);
  gmls_body b;
  memset(&b, 0, sizeof(b));
  b.shape = &sph;
  b.centre[0] = b.centre[1] = b.centre[2] = 0.5;
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / 6;
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &b, 1, &co, &cl), 0);
  gmls_stokes_opts so;
  gmls_stokes_opts_default(&so);
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, &b, 1, &so), 0);
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  in.f[1] = -6.0 * M_PI * 0.25;
  assert_int_equal(gmls_stokes_solve(st, &in), 0);
  assert_int_equal(gmls_stokes_body(st, 0, &o->r), 0);
  gmls_stokes_info info;
  gmls_stokes_get_info(st, &info);
  o->nnz = info.nonzeros;
  o->n = cl.pts.n;
  const double *u, *p;
  gmls_stokes_field(st, &u, &p);
  o->u = malloc(sizeof(double) * 3 * o->n);
  o->p = malloc(sizeof(double) * o->n);
  memcpy(o->u, u, sizeof(double) * 3 * o->n);
  memcpy(o->p, p, sizeof(double) * o->n);
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
}

static void test_ranks_agree(void **state) {
  (void)state;
  susp_ctx *world = susp_test_ctx(), *self = NULL;
  assert_int_equal(susp_ctx_create(MPI_COMM_SELF, &self), 0);
  out a, b;
  solve_on(world, &a);
  solve_on(self, &b);
  assert_int_equal(a.n, b.n);
  assert_true(a.nnz == b.nnz);
  for (int c = 0; c < 3; c++) {
    assert_close(a.r.v[c], b.r.v[c], 1e-10);
    assert_close(a.r.w[c], b.r.w[c], 1e-10);
  }
  double d = 0.0;
  for (int i = 0; i < a.n; i++) {
    for (int c = 0; c < 3; c++)
      d = fmax(d, fabs(a.u[3 * i + c] - b.u[3 * i + c]));
    d = fmax(d, fabs(a.p[i] - b.p[i]));
  }
  assert_true(d < 1e-10);
  free(a.u);
  free(a.p);
  free(b.u);
  free(b.p);
  susp_ctx_destroy(&self);
  susp_ctx_destroy(&world);
}

/* Force- and torque-free sphere in shear with the iterative solver (issue 11 "Force-free and
 * torque-free bodies"): walled box [-1/2, 1/2]^3 carrying u = (0, 0, y), free sphere a = 0.25 at
 * the centre with no load, N = 8, m = 2. The Krylov tolerance is set to 1e-10 (relative
 * residual of GMRES(100) + ILUT; on 2 ranks ILUT is local to each rank's rows: 86 iterations
 * against 20 on one rank). Asserted on 1 and 2 ranks, with the measured values (2026-12-17):
 *  - the true relative residual below 1e-9 (4.5e-11 / 7.5e-11);
 *  - the net force and torque of the body on the fluid (minus the traction quadrature of the free
 *    body rows) vanish to the solver tolerance: |F_h| < 1e-9 x 6 pi mu a |u_wall| (the Stokes drag
 *    at the wall speed 1/2) and |T_h| < 1e-9 x 8 pi mu a^3 gamma (measured 6.5e-14 / 3.6e-14 and
 *    1.5e-14 / 3.8e-15 of those scales);
 *  - V, Omega equal the direct (UMFPACK) solve of the same system, itself the same on 1 and 2
 *    ranks to 1e-10 (test_ranks_agree), to 1e-9 (measured 4.1e-14 / 4.8e-14): so 1 vs 2 ranks
 *    with the iterative solver agree to 2e-9 at this tolerance (measured 1e-13). */
static void test_free_body_iterative(void **state) {
  (void)state;
#ifdef SUSP_HAVE_TRILINOS
  susp_ctx *ctx = susp_test_ctx();
  susp_tri_env *env = NULL;
  assert_int_equal(susp_tri_env_create(ctx, &env), 0);
  susp_shape sph;
  const double a = 0.25;
  assert_int_equal(susp_shape_sphere(ctx, a, &sph), 0);
  tsb_case c;
  tsb_case_init(&c, 1.0, 1.0 / 8, 2);
  c.grad_u[7] = 1.0;
  tsb_add(&c, &sph, 0.0, 0.0, 0.0, 0);
  tsb_result rd, ri;
  assert_int_equal(tsb_run(ctx, &c, NULL, &rd), 0);
  c.iterative = 1;
  c.tol = 1e-10;
  assert_int_equal(tsb_run(ctx, &c, env, &ri), 0);
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const gmls_body_result *d = &rd.res[0], *it = &ri.res[0];
  double dv = 0, df = 0, dt = 0;
  for (int k = 0; k < 3; k++) {
    dv = fmax(dv, fmax(fabs(d->v[k] - it->v[k]), fabs(d->w[k] - it->w[k])));
    df = fmax(df, fabs(it->f[k]));
    dt = fmax(dt, fabs(it->t[k]));
  }
  const double fs = 6.0 * M_PI * a * 0.5, ts = 8.0 * M_PI * a * a * a;
  printf("np %d: GMRES %d iterations, residual %.2e; Omega_x %.10f (direct %.10f), max |iterative "
         "- direct| %.2e; |F_h| / (6 pi a 0.5) = %.2e, |T_h| / (8 pi a^3) = %.2e; wall force "
         "(%.3e, %.3e, %.3e)\n",
         size, ri.info.stats.iterations, ri.info.stats.residual, it->w[0], d->w[0], dv, df / fs,
         dt / ts, ri.info.wall_force[0], ri.info.wall_force[1], ri.info.wall_force[2]);
  assert_int_equal(ri.info.stats.reason, SUSP_SOLVER_CONVERGED);
  assert_true(ri.info.stats.residual < 1e-9);
  assert_true(df < 1e-9 * fs);
  assert_true(dt < 1e-9 * ts);
  assert_true(dv < 1e-9);
  susp_tri_env_destroy(&env);
  susp_ctx_destroy(&ctx);
#else
  skip();
#endif
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ranks_agree),
      cmocka_unit_test(test_free_body_iterative),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
