/* Stability of the lubrication solve (fcm/include/lubrication.h; CHOLMOD-preconditioned
 * GMRES, periodic backend, rotation + stresslets + lubrication, random forces and torques):
 * - three spheres in a bent chain with both gaps equal to 1e-1 .. 1e-5 (of the mean radius):
 *   GMRES iterations at most 12 at every gap, and those of the three smallest gaps no more
 *   than the largest of the three widest gaps + 1 (the preconditioned operator
 *   I + (M - M_self) R^L P^-1 stays bounded as R^L grows: METHOD.md sec. 1d), velocities
 *   finite;
 * - a random packing at phi = 0.5 (common/packing.c, minimum gap 1e-3) and a bidisperse one,
 *   lambda = 0.5, phi = 0.4, half the spheres small by number: the solve converges within 40
 *   iterations and everything is finite. Iterations, residuals and times are printed;
 * - both for the nested route (fcm.lubrication_route = nested: GMRES over the velocities, the
 *   bounds above) and for the saddle route (the default: one GMRES over velocities and
 *   stresslets, so more unknowns and iterations, each one Stokes solve instead of a stresslet
 *   CG of 6-9; test_lubric_saddle.c checks it uses fewer Stokes solves): there the gap sweep
 *   asserts the gap independence (smallest gaps <= widest + 1) and both clusters convergence
 *   and finite results, without the nested route's absolute bounds;
 * - a solve that cannot converge reaches the front end as SUSP_ERR_NOT_CONVERGED (what the
 *   integrator's step rejection retries).
 * The exact functions use 60 twin-multipole terms (fcm.lubrication_series_terms): this is a
 * test of the solver, whose conditioning the singular parts (closed form) set. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "susp_test.h"

#include "fcm.h"
#include "flow.h"
#include "lubrication.h"
#include "packing.h"

static double rnd(unsigned long long *st) {
  *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*st >> 11) * (1.0 / 9007199254740992.0);
}

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct rig {
  susp_options *opts;
  susp_scene sc;
  const susp_backend_ops *ops;
  void *data;
} rig;

static void rig_open(susp_ctx *ctx, rig *g, const double L[3], int n, const double *rad,
                     const char *route) {
  memset(g, 0, sizeof *g);
  const susp_opt_table *tables[1] = {fcm_option_table()};
  assert_int_equal(susp_options_create(ctx, tables, 1, &g->opts), 0);
  assert_int_equal(susp_options_set(g->opts, "fcm.lubrication_route", route, NULL, 0), 0);
  /* a solver test, not an accuracy one: 60 twin-multipole terms (set-up 1/100 of the default's) */
  assert_int_equal(susp_options_set(g->opts, "fcm.lubrication_series_terms", "60", NULL, 0), 0);
  snprintf(g->sc.backend, sizeof g->sc.backend, "fcm");
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &g->sc.domain), 0);
  g->sc.viscosity = 1.0;
  g->sc.flow.kind = SUSP_FLOW_NONE;
  g->sc.effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION;
  assert_int_equal(susp_particles_create(ctx, n, &g->sc.particles), 0);
  memcpy(g->sc.particles->radius, rad, (size_t)n * sizeof(double));
  g->ops = fcm_backend_periodic();
  assert_int_equal(g->ops->setup(ctx, &g->sc, g->opts, &g->data), 0);
}

static void rig_close(rig *g) {
  g->ops->destroy(&g->data);
  susp_particles_destroy(&g->sc.particles);
  susp_options_destroy(&g->opts);
}

/* One solve; returns GMRES iterations, asserts convergence and finite results. */
static int solve(rig *g, int n, const double *pos, const double *rad, unsigned long long seed,
                 double *resid) {
  double *buf = NULL;
  assert_int_equal(susp_calloc(NULL, (size_t)n * 17, sizeof(double), &buf), 0);
  double *F = buf, *T = buf + 3 * n, *V = buf + 6 * n, *W = buf + 9 * n, *S = buf + 12 * n;
  unsigned long long s = seed;
  for (int k = 0; k < 3 * n; k++) {
    F[k] = rnd(&s) - 0.5;
    T[k] = rnd(&s) - 0.5;
  }
  const susp_state st = {n, 0.0, pos, NULL, rad};
  const susp_loads ld = {F, T};
  susp_motion out = {V, W, S, {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
  assert_int_equal(g->ops->mobility(g->data, &st, &ld, &out), 0);
  assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
  for (int k = 0; k < 3 * n; k++)
    assert_true(isfinite(V[k]) && isfinite(W[k]));
  for (int k = 0; k < 5 * n; k++)
    assert_true(isfinite(S[k]));
  *resid = out.stats.residual;
  susp_free(&buf);
  return out.stats.iterations;
}

static void gap_sweep(const char *route) {
  const int nested = strcmp(route, "nested") == 0;
  susp_ctx *ctx = susp_test_ctx();
  const double L[3] = {8.0, 8.0, 8.0}, rad[3] = {1.0, 1.0, 1.0};
  rig g;
  rig_open(ctx, &g, L, 3, rad, route);
  static const double gaps[5] = {1e-1, 1e-2, 1e-3, 1e-4, 1e-5};
  int it[5];
  for (int q = 0; q < 5; q++) {
    const double r = 2.0 + gaps[q], c = cos(1.1), s = sin(1.1);
    const double pos[9] = {4.0, 4.0, 3.0, 4.0, 4.0, 3.0 + r, 4.0 + r * s, 4.0, 3.0 + r + r * c};
    double res = 0.0;
    const double t0 = now();
    it[q] = solve(&g, 3, pos, rad, 5, &res);
    print_message("%s route, gap %.0e: GMRES %d iterations, residual %.2e, %.2f s\n", route,
                  gaps[q], it[q], res, now() - t0);
    if (nested) assert_true(it[q] <= 12);
  }
  const int wide =
      it[0] > it[1] ? (it[0] > it[2] ? it[0] : it[2]) : (it[1] > it[2] ? it[1] : it[2]);
  for (int q = 2; q < 5; q++)
    assert_true(it[q] <= wide + 1);
  rig_close(&g);
  susp_ctx_destroy(&ctx);
}

static void test_gap_sweep(void **state) {
  (void)state;
  gap_sweep("nested");
  gap_sweep("saddle");
}

static void cluster(double phi, double lambda, double small_fraction, double L, const char *route) {
  susp_ctx *ctx = susp_test_ctx();
  const double Lb[3] = {L, L, L};
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, Lb, &dom), 0);
  susp_packing_params pp;
  assert_int_equal(susp_packing_params_default(ctx, &pp), 0);
  pp.phi = phi;
  pp.lambda = lambda;
  pp.small_fraction = small_fraction;
  pp.seed = 3;
  susp_particles *p = NULL;
  susp_packing_stats ps;
  assert_int_equal(susp_packing_generate(ctx, &dom, &pp, &p, &ps), 0);
  rig g;
  rig_open(ctx, &g, Lb, p->n, p->radius, route);
  double res = 0.0;
  const double t0 = now();
  const int it = solve(&g, p->n, p->pos, p->radius, 9, &res);
  print_message("%s route, phi %.2f lambda %.2f: %d spheres (%d small), box %.2f, min gap %.2e; "
                "GMRES %d iterations, residual %.2e, %.2f s\n",
                route, ps.phi, lambda, p->n, ps.n_small, L, ps.min_gap, it, res, now() - t0);
  if (strcmp(route, "nested") == 0) assert_true(it <= 40);
  rig_close(&g);
  susp_particles_destroy(&p);
  susp_ctx_destroy(&ctx);
}

static void test_cluster_dense(void **state) {
  (void)state;
  cluster(0.5, 1.0, 0.0, 6.4, "nested");
  cluster(0.5, 1.0, 0.0, 6.4, "saddle");
}

static void test_cluster_bidisperse(void **state) {
  (void)state;
  cluster(0.4, 0.5, 0.5, 6.2, "nested");
  cluster(0.4, 0.5, 0.5, 6.2, "saddle");
}

/* A lubrication solve that cannot converge (one GMRES iteration allowed) goes through the
 * front end's not-converged path (common/backend.c), which the integrator's step rejection
 * retries: SUSP_ERR_NOT_CONVERGED naming the reason. */
static void test_not_converged_front_end(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const susp_opt_table *tables[1] = {fcm_option_table()};
  susp_options *opts = NULL;
  assert_int_equal(susp_options_create(ctx, tables, 1, &opts), 0);
  assert_int_equal(susp_options_set(opts, "fcm.lubrication_series_terms", "60", NULL, 0), 0);
  assert_int_equal(susp_options_set(opts, "fcm.lubrication_max_iterations", "1", NULL, 0), 0);
  susp_scene sc;
  memset(&sc, 0, sizeof sc);
  snprintf(sc.backend, sizeof sc.backend, "fcm");
  const double L[3] = {8.0, 8.0, 8.0}, rad[3] = {1.0, 1.0, 1.0};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &sc.domain), 0);
  sc.viscosity = 1.0;
  sc.effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION;
  assert_int_equal(susp_particles_create(ctx, 3, &sc.particles), 0);
  memcpy(sc.particles->radius, rad, sizeof rad);
  susp_backend *b = NULL;
  assert_int_equal(susp_backend_setup(ctx, fcm_backend_periodic(), &sc, opts, &b), 0);
  const double pos[9] = {4.0, 4.0, 2.0, 4.0, 4.0, 4.001, 4.0, 5.2, 5.7};
  const double F[9] = {0.1, 0.2, 1.0, -0.3, 0.1, -1.0, 0.2, 0.3, 0.1}, T[9] = {0};
  double V[9], W[9], S[15];
  const susp_state st = {3, 0.0, pos, NULL, rad};
  const susp_loads ld = {F, T};
  susp_motion out = {V, W, S, {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
  susp_ctx_set_log_level(ctx, SUSP_LOG_QUIET);
  assert_int_equal(susp_backend_mobility(b, &st, &ld, &out), SUSP_ERR_NOT_CONVERGED);
  print_message("front end: %s\n", susp_error_message(ctx));
  assert_non_null(strstr(susp_error_message(ctx), "maximum iterations"));
  susp_error_clear(ctx);
  susp_backend_destroy(&b);
  susp_particles_destroy(&sc.particles);
  susp_options_destroy(&opts);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_gap_sweep), cmocka_unit_test(test_not_converged_front_end),
      cmocka_unit_test(test_cluster_dense), cmocka_unit_test(test_cluster_bidisperse)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
