/* Sphere-wall lubrication under MPI (1 and 2 ranks): the FCM sphere-wall table and the
 * correction built on MPI_COMM_WORLD (slab-decomposed channel solves) equal the ones built
 * on MPI_COMM_SELF (serial), and so do the shear-coupling loads of both walls (the FCM table's
 * shear functions, measured in the channel's Couette flow), to 1e-10 relative to the largest
 * entry (the channel solver's
 * 1 vs 2 rank agreement, tests/mpi/test_channel_mpi.c). Small grid: this checks the
 * decomposition, not the accuracy (that is tests/validation/test_lubric_wall_fcm.c). */
#include <math.h>

#include "susp_test.h"

#include "channel.h"
#include "wall.h"

static void build(susp_ctx *ctx, const susp_wall_table *ex, double *corr, double *meas,
                  double *shear) {
  const double L[3] = {8.0, 6.0, 8.0}, xz[2] = {2.3, 4.1}, pos[3] = {5.2, 1.01, 3.3};
  const int n[3] = {16, 25, 16};
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, L, &dom), 0);
  fcm_channel *ch = NULL;
  assert_int_equal(fcm_channel_create(ctx, &ch), 0);
  assert_int_equal(fcm_channel_setup(ch, &dom, 1.0, n, 0), 0);
  susp_wall_fcm *t = NULL;
  assert_int_equal(susp_wall_fcm_create(ctx, ch, 1.0, 0.8, 4, xz, 1, &t), 0);
  assert_int_equal(susp_wall_correction(ctx, ex, t, 1.01, corr), 0);
  assert_int_equal(susp_wall_correction(ctx, ex, t, 6.0 - 1.3, corr + 36), 0);
  assert_int_equal(susp_wall_fcm_measure(ctx, ch, 1.0, pos, 1, meas), 0);
  const double gb[3] = {0.3, 0.0, 1.0}, gt[3] = {0.0, 0.0, -1.0}; /* wall shear vectors */
  assert_int_equal(susp_wall_shear_correction_side(ctx, t, 1.01, 0, gb, shear), 0);
  assert_int_equal(susp_wall_shear_correction_side(ctx, t, 6.0 - 1.3, 1, gt, shear + 6), 0);
  susp_wall_fcm_destroy(&t);
  fcm_channel_destroy(&ch);
}

static void test_world_equals_self(void **state) {
  (void)state;
  susp_ctx *world = susp_test_ctx(), *self = NULL;
  assert_int_equal(susp_ctx_create(MPI_COMM_SELF, &self), 0);
  susp_wall_table *ex = NULL;
  assert_int_equal(susp_wall_table_create(self, 64, &ex), 0);
  double cw[72], cs[72], mw[36], ms[36], hw[12], hs[12];
  build(world, ex, cw, mw, hw);
  build(self, ex, cs, ms, hs);
  double dc = 0.0, sc = 0.0, dm = 0.0, sm = 0.0, dh = 0.0, sh = 0.0;
  for (int q = 0; q < 12; q++) {
    dh = fmax(dh, fabs(hw[q] - hs[q]));
    sh = fmax(sh, fabs(hs[q]));
  }
  for (int q = 0; q < 72; q++) {
    dc = fmax(dc, fabs(cw[q] - cs[q]));
    sc = fmax(sc, fabs(cs[q]));
  }
  for (int q = 0; q < 36; q++) {
    dm = fmax(dm, fabs(mw[q] - ms[q]));
    sm = fmax(sm, fabs(ms[q]));
  }
  print_message("world vs self: correction %.1e, FCM resistance %.1e, shear loads %.1e (relative "
                "to max entry)\n",
                dc / sc, dm / sm, dh / sh);
  assert_true(sh > 0.0);
  assert_true(dh <= 1e-10 * sh);
  assert_true(dc <= 1e-10 * sc);
  assert_true(dm <= 1e-10 * sm);
  susp_wall_table_destroy(&ex);
  susp_ctx_destroy(&self);
  susp_ctx_destroy(&world);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_world_equals_self)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
