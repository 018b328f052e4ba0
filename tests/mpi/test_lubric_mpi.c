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

#include "susp_test.h"

#include "fcm.h"
#include "flow.h"

enum { NP = 5 };

static double max_rel(const double *a, const double *b, int m) {
  double d = 0.0, r = 0.0;
  for (int k = 0; k < m; k++) {
    d = fmax(d, fabs(a[k] - b[k]));
    r = fmax(r, fabs(b[k]));
  }
  return d / r;
}

typedef struct result {
  double V[3 * NP], W[3 * NP], S[5 * NP];
  int it;
} result;

static void run(susp_ctx *ctx, int channel, const char *route, int n, const double *pos,
                result *r) {
  const susp_opt_table *tables[1] = {fcm_option_table()};
  susp_options *opts = NULL;
  assert_int_equal(susp_options_create(ctx, tables, 1, &opts), 0);
  /* a solver test, not an accuracy one: 60 twin-multipole terms (set-up 1/100 of the default's) */
  assert_int_equal(susp_options_set(opts, "fcm.lubrication_series_terms", "60", NULL, 0), 0);
  assert_int_equal(susp_options_set(opts, "fcm.lubrication_route", route, NULL, 0), 0);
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
  const susp_state st = {n, 0.0, pos, NULL, rad};
  const susp_loads ld = {F, T};
  susp_motion out = {r->V, r->W, r->S, {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
  assert_int_equal(ops->mobility(data, &st, &ld, &out), 0);
  assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
  r->it = out.stats.iterations;
  ops->destroy(&data);
  susp_particles_destroy(&sc.particles);
  susp_options_destroy(&opts);
}

static void compare(int channel, const char *route, int n, const double *pos) {
  susp_ctx *world = susp_test_ctx(), *self = NULL;
  assert_int_equal(susp_ctx_create(MPI_COMM_SELF, &self), 0);
  result r[2];
  run(world, channel, route, n, pos, &r[0]);
  run(self, channel, route, n, pos, &r[1]);
  const double dv = max_rel(r[0].V, r[1].V, 3 * n), dw = max_rel(r[0].W, r[1].W, 3 * n);
  const double ds = max_rel(r[0].S, r[1].S, 5 * n);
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
  const double pos[3 * NP] = {3.0,  3.0, 1.0, 3.0,  3.0, 3.0001, 3.3, 3.2,
                              4.99, 3.4, 3.5, 7.25, 3.0, 2.9,    9.3};
  compare(0, "nested", NP, pos);
  compare(0, "saddle", NP, pos);
}

static void test_channel_ranks(void **state) {
  (void)state;
  const double pos[3 * 3] = {2.0, 1.01, 2.0, 3.0, 2.4, 4.0, 3.1, 2.45, 6.001};
  compare(1, "nested", 3, pos);
  compare(1, "saddle", 3, pos);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_periodic_ranks),
                                     cmocka_unit_test(test_channel_ranks)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
