/* The saddle route's time-stepping start under MPI (fcm.lubrication_warm_start = lean with the
 * defaults of docs/accuracy_cost_fcm_lubrication.md section 11: the history corrected by one
 * preconditioned step on each solve's final residual and extrapolated in the near-field loads,
 * check solves every 16th): STEPS Euler steps x += dt V of a periodic chain (gaps 1e-4 .. 0.3)
 * and of a channel scene (a sphere 1e-2 a from the bottom wall next to a close pair, Couette
 * flow), each mobility solve warm-started from the ones before, on all ranks against the same
 * solves on one rank (MPI_COMM_SELF, computed redundantly by each rank; the one-rank run replays
 * the all-rank run's positions and times, so that both solve the same configurations).
 * Requirement (the FCM MPI tests' and DESIGN.md's): the same GMRES iteration count every solve
 * and a maximum relative difference of V, Omega, S below 1e-10 (round-off: the extrapolation,
 * the residual correction and the near-field loads are per-particle and sparse operations on
 * replicated vectors, the same on every rank). Run on 1 and 2 ranks. */
#include <math.h>
#include <string.h>

#include "lubric_mpi_scene.h"

enum { NP = LUBRIC_MPI_NP, STEPS = 8 };

/* One run: the motion of each solve [STEPS + 1] and the trajectory (recorded when record = 1,
 * else replayed). */
typedef struct result {
  double V[STEPS + 1][3 * NP], W[STEPS + 1][3 * NP], S[STEPS + 1][5 * NP];
  int it[STEPS + 1];
} result;

typedef struct trajectory {
  double pos[STEPS + 1][3 * NP], t[STEPS + 1];
} trajectory;

static void run(susp_ctx *ctx, int channel, int n, trajectory *tr, int record, result *r) {
  lubric_mpi_scene sc;
  lubric_mpi_scene_setup(ctx, channel, NULL, n, &sc);
  double dt = 0.0;
  for (int s = 0; s <= STEPS; s++) {
    if (record && s > 0) { /* Euler step with the previous solve's velocities */
      for (int k = 0; k < 3 * n; k++)
        tr->pos[s][k] = tr->pos[s - 1][k] + dt * r->V[s - 1][k];
      tr->t[s] = tr->t[s - 1] + dt;
    }
    const susp_state st = {n, tr->t[s], tr->pos[s], NULL, sc.rad};
    const susp_loads ld = {sc.F, sc.T};
    susp_motion out = {r->V[s], r->W[s], r->S[s], {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
    assert_int_equal(sc.ops->mobility(sc.data, &st, &ld, &out), 0);
    assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
    r->it[s] = out.stats.iterations;
    if (record && s == 0) { /* the fastest sphere moves 1e-3 a per step */
      double vmax = 0.0;
      for (int k = 0; k < 3 * n; k++)
        vmax = fmax(vmax, fabs(r->V[0][k]));
      dt = 1e-3 / vmax;
    }
  }
  lubric_mpi_scene_free(&sc);
}

static void compare(int channel, int n, const double *pos) {
  susp_ctx *world = susp_test_ctx(), *self = NULL;
  assert_int_equal(susp_ctx_create(MPI_COMM_SELF, &self), 0);
  static trajectory tr;
  static result r[2];
  memset(&tr, 0, sizeof tr);
  memcpy(tr.pos[0], pos, 3 * (size_t)n * sizeof(double));
  run(world, channel, n, &tr, 1, &r[0]);
  run(self, channel, n, &tr, 0, &r[1]);
  double dv = 0.0, dw = 0.0, ds = 0.0;
  int its[2] = {0, 0};
  for (int s = 0; s <= STEPS; s++) {
    dv = fmax(dv, lubric_mpi_max_rel(r[0].V[s], r[1].V[s], 3 * n));
    dw = fmax(dw, lubric_mpi_max_rel(r[0].W[s], r[1].W[s], 3 * n));
    ds = fmax(ds, lubric_mpi_max_rel(r[0].S[s], r[1].S[s], 5 * n));
    assert_int_equal(r[0].it[s], r[1].it[s]);
    its[0] += r[0].it[s];
    its[1] += r[1].it[s];
  }
  print_message("%s, %d solves: %d ranks vs 1: GMRES %d vs %d in all (cold %d), max rel diff "
                "V %.2e, Omega %.2e, S %.2e\n",
                channel ? "channel" : "periodic", STEPS + 1, susp_ctx_size(world), its[0], its[1],
                r[0].it[0], dv, dw, ds);
  assert_true(dv < 1e-10 && dw < 1e-10 && ds < 1e-10);
  /* the warm-started solves are the point of the test: fewer iterations than the cold one */
  assert_true(its[0] - r[0].it[0] < STEPS * r[0].it[0]);
  susp_ctx_destroy(&self);
  susp_ctx_destroy(&world);
}

static void test_periodic_ranks(void **state) {
  (void)state;
  const double *pos = LUBRIC_MPI_PERIODIC_POS;
  compare(0, NP, pos);
}

static void test_channel_ranks(void **state) {
  (void)state;
  const double *pos = LUBRIC_MPI_CHANNEL_POS;
  compare(1, 3, pos);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_periodic_ranks),
                                     cmocka_unit_test(test_channel_ranks)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
