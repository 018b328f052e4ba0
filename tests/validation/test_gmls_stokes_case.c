/* The gmls backend table (gmls_stokes_backend) on cases/gmls_sphere_shear.ini, coarsened to
 * N = 8, m = 2 by overrides for the default suite: check, setup, one mobility solve. Asserted
 * against the direct API on the same cloud shifted to [-1/2, 1/2]^3 (tst_sphere; the lattice
 * and its jitter are the same relative to the box): V and Omega equal to 1e-9 (the scene's linear
 * flow is u = A (x - box centre), common/flow.c, so the wall data agree too).
 * Bad input: a wall on one face only is SUSP_ERR_INPUT naming gmls.walls. */
#include "gmls_case_testing.h"
#include "gmls_stokes_testing.h"
#include "scene.h"

#include <stdlib.h>

static susp_options *case_options(susp_ctx *ctx) {
  const char *const set[] = {"gmls.points_per_side=8", "gmls.order=2", NULL};
  return tst_case_options(ctx, "gmls_sphere_shear.ini", set);
}

static void test_case_backend(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_options *o = case_options(ctx);
  susp_scene *sc = NULL;
  const int rc = susp_scene_create(ctx, o, &sc);
  if (rc) susp_error_print(ctx);
  assert_int_equal(rc, 0);
  const susp_backend_ops *ops = gmls_stokes_backend();
  assert_string_equal(ops->name, "gmls");
  assert_int_equal(ops->check(ctx, sc, o), 0);
  void *data = NULL;
  assert_int_equal(ops->setup(ctx, sc, o, &data), 0);
  const susp_particles *p = sc->particles;
  susp_state s = {p->n, 0.0, p->pos, p->quat, p->radius};
  double zero[3] = {0, 0, 0}, vel[3], om[3];
  susp_loads l = {zero, zero};
  susp_motion m;
  memset(&m, 0, sizeof(m));
  m.vel = vel;
  m.omega = om;
  assert_int_equal(ops->mobility(data, &s, &l, &m), 0);
  ops->destroy(&data);
  printf("backend (N = 8, m = 2): V = (%.6f, %.6f, %.6f), Omega = (%.6f, %.6f, %.6f)\n", vel[0],
         vel[1], vel[2], om[0], om[1], om[2]);
  const double G[9] = {0, 0, 0, 0, 0, 0, 0, 1, 0};
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  tst_sphere_run r;
  tst_sphere(8, 2, 0.25, G, 0, &in, &r);
  for (int c = 0; c < 3; c++) {
    assert_close(om[c], r.res.w[c], 1e-9);
    assert_close(vel[c], r.res.v[c], 1e-9);
  }
  /* a wall on one face only */
  assert_int_equal(susp_options_set_override(o, "gmls.walls=x-,y-,y+,z-,z+"), 0);
  assert_int_equal(ops->check(ctx, sc, o), SUSP_ERR_INPUT);
  susp_scene_destroy(&sc);
  susp_options_destroy(&o);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_case_backend),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
