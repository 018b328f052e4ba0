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

#include "susp_test.h"

#include "fcm.h"
#include "flow.h"

enum { NP = 5, STEPS = 8 };

static double max_rel(const double *a, const double *b, int m) {
  double d = 0.0, r = 0.0;
  for (int k = 0; k < m; k++) {
    d = fmax(d, fabs(a[k] - b[k]));
    r = fmax(r, fabs(b[k]));
  }
  return d / r;
}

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
  const susp_opt_table *tables[1] = {fcm_option_table()};
  susp_options *opts = NULL;
  assert_int_equal(susp_options_create(ctx, tables, 1, &opts), 0);
  /* a solver test, not an accuracy one: 60 twin-multipole terms (set-up 1/100 of the default's) */
  assert_int_equal(susp_options_set(opts, "fcm.lubrication_series_terms", "60", NULL, 0), 0);
  susp_scene sc;
  memset(&sc, 0, sizeof sc);
  snprintf(sc.backend, sizeof sc.backend, "fcm");
  const double Lp[3] = {6.0, 6.0, 14.0}, Lc[3] = {6.0, 4.0, 7.0};
  assert_int_equal(susp_domain_init(ctx, channel ? SUSP_DOMAIN_CHANNEL : SUSP_DOMAIN_PERIODIC,
                                    channel ? Lc : Lp, &sc.domain),
                   0);
  sc.viscosity = 1.0;
  sc.flow.kind = channel ? SUSP_FLOW_COUETTE : SUSP_FLOW_NONE;
  sc.flow.viscosity = 1.0;
  sc.flow.shear_rate = 0.5;
  sc.effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION;
  assert_int_equal(susp_particles_create(ctx, n, &sc.particles), 0);
  double rad[NP], F[3 * NP], T[3 * NP];
  for (int i = 0; i < n; i++) {
    rad[i] = 1.0;
    sc.particles->radius[i] = 1.0;
    for (int k = 0; k < 3; k++) {
      F[3 * i + k] = sin(1.3 * i + 0.7 * k + 0.1);
      T[3 * i + k] = cos(0.9 * i - 0.4 * k);
    }
  }
  const susp_backend_ops *ops = channel ? fcm_backend_channel() : fcm_backend_periodic();
  void *data = NULL;
  assert_int_equal(ops->setup(ctx, &sc, opts, &data), 0);
  double dt = 0.0;
  for (int s = 0; s <= STEPS; s++) {
    if (record && s > 0) { /* Euler step with the previous solve's velocities */
      for (int k = 0; k < 3 * n; k++)
        tr->pos[s][k] = tr->pos[s - 1][k] + dt * r->V[s - 1][k];
      tr->t[s] = tr->t[s - 1] + dt;
    }
    const susp_state st = {n, tr->t[s], tr->pos[s], NULL, rad};
    const susp_loads ld = {F, T};
    susp_motion out = {r->V[s], r->W[s], r->S[s], {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
    assert_int_equal(ops->mobility(data, &st, &ld, &out), 0);
    assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
    r->it[s] = out.stats.iterations;
    if (record && s == 0) { /* the fastest sphere moves 1e-3 a per step */
      double vmax = 0.0;
      for (int k = 0; k < 3 * n; k++)
        vmax = fmax(vmax, fabs(r->V[0][k]));
      dt = 1e-3 / vmax;
    }
  }
  ops->destroy(&data);
  susp_particles_destroy(&sc.particles);
  susp_options_destroy(&opts);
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
    dv = fmax(dv, max_rel(r[0].V[s], r[1].V[s], 3 * n));
    dw = fmax(dw, max_rel(r[0].W[s], r[1].W[s], 3 * n));
    ds = fmax(ds, max_rel(r[0].S[s], r[1].S[s], 5 * n));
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
  const double pos[3 * NP] = {3.0,  3.0, 1.0, 3.0,  3.0, 3.0001, 3.3, 3.2,
                              4.99, 3.4, 3.5, 7.25, 3.0, 2.9,    9.3};
  compare(0, NP, pos);
}

static void test_channel_ranks(void **state) {
  (void)state;
  const double pos[3 * 3] = {2.0, 1.01, 2.0, 3.0, 2.4, 4.0, 3.1, 2.45, 6.001};
  compare(1, 3, pos);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_periodic_ranks),
                                     cmocka_unit_test(test_channel_ranks)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
