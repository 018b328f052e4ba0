/* The FCM backend table, its options, the grid choice, the effects-to-work map and the warm
 * start. Scenes are built directly (no case file). */
#include <math.h>
#include <string.h>

#include "susp_test.h"
#include "fcm_testing.h"
#include "flow.h"

static susp_options *fcm_options(susp_ctx *ctx) {
  const susp_opt_table *tables[1] = {fcm_option_table()};
  susp_options *opts = NULL;
  assert_int_equal(susp_options_create(ctx, tables, 1, &opts), 0);
  return opts;
}

static void scene_init(susp_ctx *ctx, susp_scene *sc, susp_domain_kind kind, int n) {
  memset(sc, 0, sizeof *sc);
  snprintf(sc->backend, sizeof sc->backend, "fcm");
  const double L[3] = {10.0, 10.0, 10.0};
  assert_int_equal(susp_domain_init(ctx, kind, L, &sc->domain), 0);
  sc->viscosity = 1.0;
  sc->flow.kind = SUSP_FLOW_NONE;
  assert_int_equal(susp_particles_create(ctx, n, &sc->particles), 0);
}

static void test_option_table(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const susp_opt_table *t = fcm_option_table();
  assert_string_equal(t->module, "fcm");
  const char *keys[] = {
      "fcm.grid_spacing",  "fcm.points_per_radius",        "fcm.envelope_tol",
      "fcm.stresslet_tol", "fcm.stresslet_max_iterations", "fcm.stresslet_warm_start",
      "fcm.fft_planner"};
  for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
    int found = 0;
    for (const susp_opt_def *d = t->defs; d->key; d++)
      if (strcmp(d->key, keys[k]) == 0) found = d->help && d->help[0];
    assert_true(found);
  }
  susp_options *opts = fcm_options(ctx);
  fcm_params p, q;
  fcm_params_default(&q);
  assert_int_equal(fcm_params_from_options(ctx, opts, &p), 0);
  /* The table's defaults are fcm_params_default's. */
  assert_true(p.grid_spacing == q.grid_spacing && p.points_per_radius == q.points_per_radius);
  assert_true(p.envelope_tol == q.envelope_tol && p.stresslet_tol == q.stresslet_tol);
  assert_true(p.stresslet_max_iterations == q.stresslet_max_iterations);
  assert_true(p.warm_start == q.warm_start && p.fft_measure == q.fft_measure);
  assert_int_not_equal(susp_options_set(opts, "fcm.envelope_tol", "2", NULL, 0), 0);
  susp_error_clear(ctx);
  assert_int_equal(susp_options_set(opts, "fcm.points_per_radius", "2.5", NULL, 0), 0);
  assert_int_equal(fcm_params_from_options(ctx, opts, &p), 0);
  assert_true(p.points_per_radius == 2.5);
  susp_options_destroy(&opts);
  susp_ctx_destroy(&ctx);
}

static void test_check_domains(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_options *opts = fcm_options(ctx);
  const susp_backend_ops *ops = fcm_backend_periodic(), *chan = fcm_backend_channel();
  assert_string_equal(ops->name, "fcm");
  assert_string_equal(chan->name, "fcm");
  const unsigned want = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION |
                        SUSP_EFFECT_CONTACT | SUSP_EFFECT_WALL_CONTACT | SUSP_EFFECT_EXTERNAL_FORCE;
  assert_true(ops->supported_effects == want);
  assert_true(chan->supported_effects == want);
  susp_scene sc;
  /* The channel table takes channels, fields included, and refuses a box; the periodic
   * table refuses a channel, and a box has no field output yet. */
  scene_init(ctx, &sc, SUSP_DOMAIN_CHANNEL, 1);
  sc.fields_stride = 2;
  assert_int_equal(chan->check(ctx, &sc, opts), 0);
  assert_int_equal(ops->check(ctx, &sc, opts), SUSP_ERR_INPUT);
  susp_error_clear(ctx);
  susp_particles_destroy(&sc.particles);
  scene_init(ctx, &sc, SUSP_DOMAIN_PERIODIC, 1);
  assert_int_equal(chan->check(ctx, &sc, opts), SUSP_ERR_INPUT);
  susp_error_clear(ctx);
  sc.fields_stride = 2;
  assert_int_equal(ops->check(ctx, &sc, opts), SUSP_ERR_INPUT);
  susp_error_clear(ctx);
  susp_particles_destroy(&sc.particles);
  /* Linear flows with any schedule are accepted (instantaneous mobility at the state's
   * time; the scene refuses time stepping with them). */
  scene_init(ctx, &sc, SUSP_DOMAIN_PERIODIC, 1);
  sc.flow.kind = SUSP_FLOW_LINEAR;
  sc.flow.schedule = SUSP_SCHEDULE_SINE;
  sc.flow.period = 4.0;
  assert_int_equal(ops->check(ctx, &sc, opts), 0);
  sc.flow.schedule = SUSP_SCHEDULE_STEADY;
  assert_int_equal(ops->check(ctx, &sc, opts), 0);
  susp_particles_destroy(&sc.particles);
  susp_options_destroy(&opts);
  susp_ctx_destroy(&ctx);
}

static void test_grid_choice(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double L[3] = {10.0, 7.0, 10.3};
  fcm_solver *s = fcm_test_solver(ctx, L, 1.0, 3.0, 1e-8);
  int n[3];
  double h[3];
  fcm_solver_grid(s, n, h);
  /* Smallest even 2^a 3^b 5^c 7^d >= L/h_target: 30, 21 -> 24, 30.9 -> 32. */
  assert_int_equal(n[0], 30);
  assert_int_equal(n[1], 24);
  assert_int_equal(n[2], 32);
  for (int d = 0; d < 3; d++)
    assert_true(h[d] <= 1.0 / 3.0 + 1e-15);
  assert_true(fcm_solver_memory(s) >= 3 * sizeof(double) * 30 * 24 * 32);
  fcm_solver_destroy(&s);
  assert_null(s);
  fcm_solver_destroy(NULL);
  susp_ctx_destroy(&ctx);
}

/* Through the backend table: the same numbers as the solver, effects select the work. */
static void test_backend_mobility_and_effects(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_options *opts = fcm_options(ctx);
  assert_int_equal(susp_options_set(opts, "fcm.fft_planner", "estimate", NULL, 0), 0);
  const susp_backend_ops *ops = fcm_backend_periodic();
  susp_scene sc;
  scene_init(ctx, &sc, SUSP_DOMAIN_PERIODIC, 2);
  sc.effects = SUSP_EFFECT_ROTATION;
  const double pos[6] = {2.0, 3.0, 4.0, 5.5, 3.5, 6.0}, rad[2] = {1.0, 1.0};
  const double F[6] = {0, 0, 1, 0, 0, -1}, T[6] = {1, 0, 0, 0, 0, 0};
  void *data = NULL;
  assert_int_equal(ops->setup(ctx, &sc, opts, &data), 0);
  const susp_state st = {2, 0.0, pos, NULL, rad};
  const susp_loads ld = {F, T};
  double V[6], W[6], S[10];
  susp_motion out = {V, W, S, {0}, NULL};
  assert_int_equal(ops->mobility(data, &st, &ld, &out), 0);
  assert_int_equal(out.stats.reason, SUSP_SOLVER_NOT_RUN);
  for (int k = 0; k < 10; k++)
    assert_true(S[k] == 0.0);
  assert_true(W[0] > 0.0);
  /* Same problem on a solver built by hand. */
  fcm_params p;
  assert_int_equal(fcm_params_from_options(ctx, opts, &p), 0);
  fcm_solver *s = NULL;
  assert_int_equal(fcm_solver_create(ctx, &s), 0);
  assert_int_equal(fcm_solver_setup(s, &p, &sc.domain, 1.0, 1.0), 0);
  double V2[6], W2[6];
  assert_int_equal(fcm_solver_apply(s, 2, pos, rad, F, T, NULL, V2, W2, NULL), 0);
  for (int k = 0; k < 6; k++) {
    assert_close(V[k], V2[k], 1e-15);
    assert_close(W[k], W2[k], 1e-15);
  }
  /* Monopole only: torques ignored, Omega zero. */
  const fcm_problem mono = {2, pos, rad, F, T, NULL, 0, NULL};
  assert_int_equal(fcm_solver_mobility(s, &mono, &out), 0);
  for (int k = 0; k < 6; k++)
    assert_true(W[k] == 0.0);
  /* With stresslets: CG runs, and a second identical solve starts converged (warm start). */
  const fcm_problem full = {2,   pos, rad, F, T, NULL, SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET,
                            NULL};
  assert_int_equal(fcm_solver_mobility(s, &full, &out), 0);
  assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
  assert_true(out.stats.iterations >= 1);
  assert_true(fcm_test_norm(S, 10) > 0.0);
  assert_int_equal(fcm_solver_mobility(s, &full, &out), 0);
  assert_int_equal(out.stats.iterations, 0);
  /* every mobility solve is counted, direct ones too (issue 10 item 11): the backend's, the
   * monopole-only one and the two with stresslets */
  assert_int_equal(out.stats.solves, 4);
  int nw = 0;
  const double *w = NULL;
  assert_int_equal(fcm_solver_warm_start_get(s, &nw, &w), 0);
  assert_int_equal(nw, 2);
  for (int k = 0; k < 10; k++)
    assert_true(w[k] == S[k]);
  /* Every phase was timed. */
  const char *phases[] = {"fcm.spread", "fcm.fft", "fcm.solve", "fcm.interpolate",
                          "fcm.stresslet_cg"};
  for (int q = 0; q < 5; q++) {
    int found = 0;
    for (int i = 0; i < susp_timer_count(ctx); i++)
      found |= strcmp(susp_timer_get(ctx, i).phase, phases[q]) == 0;
    assert_true(found);
  }
  fcm_solver_destroy(&s);
  ops->destroy(&data);
  assert_null(data);
  susp_particles_destroy(&sc.particles);
  susp_options_destroy(&opts);
  susp_ctx_destroy(&ctx);
}

/* A scheduled linear flow through the backend: the gradient is A s(t) at the state's time
 * (common/flow.h) and the background velocity is taken about the box centre,
 * u_inf = s(t) A (x - L/2). A lone force-free sphere moves with the flow at its centre
 * (its own stresslet's disturbance is odd about the centre and averages to zero, up to the
 * grid's discretisation error: at a/h = 3 about 1e-8 in V and 1e-7 in Omega, relative; see
 * docs/accuracy_cost_fcm_periodic.md),
 * rotates
 * with (1/2) curl u_inf, and carries S = (20/3) pi mu a^3 E s(t) up to the periodic images'
 * O(phi) correction: S is linear in s(t), so S(t1) / S(t2) = s(t1) / s(t2). */
static void test_backend_flow_schedule(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_options *opts = fcm_options(ctx);
  assert_int_equal(susp_options_set(opts, "fcm.fft_planner", "estimate", NULL, 0), 0);
  const susp_backend_ops *ops = fcm_backend_periodic();
  susp_scene sc;
  scene_init(ctx, &sc, SUSP_DOMAIN_PERIODIC, 1);
  sc.effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET;
  sc.flow.kind = SUSP_FLOW_LINEAR;
  sc.flow.gradient[7] = 1.0; /* simple shear u_z = y (about the centre) */
  sc.flow.schedule = SUSP_SCHEDULE_SINE;
  sc.flow.period = 4.0;
  void *data = NULL;
  assert_int_equal(ops->setup(ctx, &sc, opts, &data), 0);
  const double pos[3] = {3.0, 2.5, 6.0}, rad[1] = {1.0}, F[3] = {0, 0, 0}, T[3] = {0, 0, 0};
  const susp_loads ld = {F, T};
  const double times[2] = {0.5, 1.25};
  double S1[5] = {0}, s1 = 0.0;
  for (int q = 0; q < 2; q++) {
    const double t = times[q], sv = susp_flow_schedule(&sc.flow, t);
    assert_true(fabs(sv) > 0.1);
    const susp_state st = {1, t, pos, NULL, rad};
    double V[3], W[3], S[5];
    susp_motion out = {V, W, S, {0}, NULL};
    assert_int_equal(ops->mobility(data, &st, &ld, &out), 0);
    assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
    assert_close(V[0], 0.0, 1e-8);
    assert_close(V[1], 0.0, 1e-8);
    assert_close(V[2], sv * (pos[1] - 5.0), 1e-8);
    assert_close(W[0], 0.5 * sv, 1e-6); /* (1/2) (du_z/dy - du_y/dz) */
    assert_close(W[1], 0.0, 1e-6);
    assert_close(W[2], 0.0, 1e-6);
    if (q == 0) {
      for (int k = 0; k < 5; k++)
        S1[k] = S[k];
      s1 = sv;
      /* S_23 = (20/3) pi a^3 E_23 (1 + O(phi)), E_23 = s / 2: within 5% at phi = 0.004 */
      assert_rel_close(S[4], 20.0 / 3.0 * M_PI * 0.5 * sv, 0.05);
    } else {
      for (int k = 0; k < 5; k++)
        assert_close(S[k], S1[k] * sv / s1, 1e-6 * fabs(S1[4]));
    }
  }
  ops->destroy(&data);
  susp_particles_destroy(&sc.particles);
  susp_options_destroy(&opts);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_option_table),
      cmocka_unit_test(test_check_domains),
      cmocka_unit_test(test_grid_choice),
      cmocka_unit_test(test_backend_mobility_and_effects),
      cmocka_unit_test(test_backend_flow_schedule),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof tests / sizeof tests[0]);
}
