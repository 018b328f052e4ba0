/* GMLS Stokes on 1 and 2 ranks (label mpi, run with -np 1 and -np 2): the rows are assembled by
 * the rank that owns their points and gathered for the direct solve; every stencil depends on
 * its target only, so the gathered matrix and the solution must equal those of a solve on one
 * rank (a context on MPI_COMM_SELF) to round-off. Asserted: V, Omega of a free settling sphere
 * and the field u, p equal to 1e-10 (absolute; values are O(1)), and the global nonzero count
 * equal. Set-up: closed unit box, sphere a = 0.25, N = 6, m = 2, F = (0, -6 pi a, 0). */
#include "gmls_stokes_testing.h"

#include <stdlib.h>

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

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ranks_agree),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
