/* Lubrication under MPI: the coupled solve (CHOLMOD-preconditioned GMRES with the slab-
 * decomposed FCM mobility) on all ranks against the same solve on one rank (MPI_COMM_SELF,
 * computed redundantly by each rank), periodic box (a chain with gaps 1e-4 .. 0.3) and
 * channel (a sphere 1e-2 a from the bottom wall next to a close pair). Requirement (the FCM
 * MPI tests' and DESIGN.md's): the same GMRES iteration count and a maximum relative
 * difference below 1e-10, i.e. round-off. Both routes of fcm.lubrication_route: nested (GMRES
 * over stresslet CGs) and saddle (one GMRES over velocities and stresslets). Run on 1 and 2
 * ranks. */
#include <math.h>
#include <string.h>

#include "lubric_mpi_scene.h"

enum { NP = LUBRIC_MPI_NP };

typedef struct result {
  double V[3 * NP], W[3 * NP], S[5 * NP];
  int it;
} result;

static void run(susp_ctx *ctx, int channel, const char *route, int n, const double *pos,
                result *r) {
  lubric_mpi_scene s;
  lubric_mpi_scene_setup(ctx, channel, route, n, &s);
  const susp_state st = {n, 0.0, pos, NULL, s.rad};
  const susp_loads ld = {s.F, s.T};
  susp_motion out = {r->V, r->W, r->S, {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
  assert_int_equal(s.ops->mobility(s.data, &st, &ld, &out), 0);
  assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
  r->it = out.stats.iterations;
  lubric_mpi_scene_free(&s);
}

static void compare(int channel, const char *route, int n, const double *pos) {
  susp_ctx *world = susp_test_ctx(), *self = NULL;
  assert_int_equal(susp_ctx_create(MPI_COMM_SELF, &self), 0);
  result r[2];
  run(world, channel, route, n, pos, &r[0]);
  run(self, channel, route, n, pos, &r[1]);
  const double dv = lubric_mpi_max_rel(r[0].V, r[1].V, 3 * n),
               dw = lubric_mpi_max_rel(r[0].W, r[1].W, 3 * n);
  const double ds = lubric_mpi_max_rel(r[0].S, r[1].S, 5 * n);
  print_message("%s, %s route: %d ranks vs 1: GMRES %d vs %d, max rel diff V %.2e, Omega %.2e, "
                "S %.2e\n",
                channel ? "channel" : "periodic", route, susp_ctx_size(world), r[0].it, r[1].it, dv,
                dw, ds);
  assert_int_equal(r[0].it, r[1].it);
  assert_true(dv < 1e-10 && dw < 1e-10 && ds < 1e-10);
  susp_ctx_destroy(&self);
  susp_ctx_destroy(&world);
}

static void test_periodic_ranks(void **state) {
  (void)state;
  const double *pos = LUBRIC_MPI_PERIODIC_POS;
  compare(0, "nested", NP, pos);
  compare(0, "saddle", NP, pos);
}

static void test_channel_ranks(void **state) {
  (void)state;
  const double *pos = LUBRIC_MPI_CHANNEL_POS;
  compare(1, "nested", 3, pos);
  compare(1, "saddle", 3, pos);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_periodic_ranks),
                                     cmocka_unit_test(test_channel_ranks)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
