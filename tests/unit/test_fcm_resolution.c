/* FCM resolution guard (fcm/fcm_resolution.c, issue 10 item 5): the grid it predicts is the
 * solver's, and its error model reproduces the measured errors it was fitted to and the issue's
 * independent measurements. */
#include <math.h>
#include <string.h>

#include "susp_test.h"
#include "fcm.h"
#include "fcm_periodic.h"

/* One sphere of radius 1 in a periodic box of side L (scene fields the estimate reads). */
static void one_sphere(susp_ctx *ctx, double L, susp_scene *scene, susp_particles *pp,
                       double *radius) {
  memset(scene, 0, sizeof *scene);
  memset(pp, 0, sizeof *pp);
  *radius = 1.0;
  pp->n = 1;
  pp->radius = radius;
  scene->particles = pp;
  scene->effects = SUSP_EFFECT_EXTERNAL_FORCE;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, (double[]){L, L, L}, &scene->domain),
                   0);
}

/* The predicted grid equals the solver's after fcm_solver_setup (the same rounding rule). */
static void test_grid_matches_solver(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double ppr[4] = {1.5, 2.2, 3.0, 3.7}, L[4] = {10.0, 13.0, 17.5, 9.0};
  for (int k = 0; k < 4; k++) {
    susp_scene scene;
    susp_particles pp;
    double radius;
    one_sphere(ctx, L[k], &scene, &pp, &radius);
    fcm_params p;
    fcm_params_default(&p);
    p.points_per_radius = ppr[k];
    fcm_resolution r;
    assert_int_equal(fcm_resolution_estimate(ctx, &p, &scene, 0, &r), 0);
    fcm_solver *s = NULL;
    assert_int_equal(fcm_solver_create(ctx, &s), 0);
    assert_int_equal(fcm_solver_setup(s, &p, &scene.domain, 1.0, 1.0), 0);
    int n[3];
    double h[3];
    fcm_solver_grid(s, n, h);
    for (int d = 0; d < 3; d++)
      assert_int_equal(n[d], (int)r.n[d]);
    assert_true(fabs(r.a_over_h - 1.0 / h[0]) < 1e-12);
    /* the memory estimate covers what the solver holds for its grid */
    assert_true(r.memory >= (double)fcm_solver_memory(s));
    fcm_solver_destroy(&s);
  }
  susp_ctx_destroy(&ctx);
}

/* The model against measurements: the one sphere at 1 point per radius, 11 % off
 * Hasimoto (issue 10, item 5, measured independently of this model's table); the table points it
 * interpolates (docs/accuracy_cost_fcm_periodic.md: a/h = 2 V 5.1e-6; a/h = 2.5 V 1.7e-7) to
 * round-off; monotone decrease with a/h. */
static void test_model_reproduces_measurements(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_scene scene;
  susp_particles pp;
  double radius;
  one_sphere(ctx, 10.0, &scene, &pp, &radius);
  fcm_params p;
  fcm_params_default(&p);
  p.envelope_tol = 1e-14; /* leave the grid term alone */
  fcm_resolution r;
  p.points_per_radius = 1.0;
  assert_int_equal(fcm_resolution_estimate(ctx, &p, &scene, 0, &r), 0);
  assert_true(r.err[0] > 0.08 && r.err[0] < 0.14);
  p.points_per_radius = 2.0;
  assert_int_equal(fcm_resolution_estimate(ctx, &p, &scene, 0, &r), 0);
  assert_rel_close(r.err_grid[0], 5.1e-6, 1e-9);
  p.grid_spacing = 0.4; /* 25 points -> 28: a/h = 2.8; between 1.7e-7 (2.5) and 4.2e-9 (3) */
  assert_int_equal(fcm_resolution_estimate(ctx, &p, &scene, 0, &r), 0);
  assert_true(fabs(r.a_over_h - 2.8) < 1e-12 && r.err_grid[0] < 1.7e-7 && r.err_grid[0] > 4.2e-9);
  p.grid_spacing = 0.0;
  double last = 2.0;
  for (double ppr = 0.5; ppr <= 6.0; ppr += 0.25) {
    p.points_per_radius = ppr;
    assert_int_equal(fcm_resolution_estimate(ctx, &p, &scene, 0, &r), 0);
    assert_true(r.err[0] <= last);
    last = r.err[0];
  }
  susp_ctx_destroy(&ctx);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_grid_matches_solver),
    cmocka_unit_test(test_model_reproduces_measurements),
};

SUSP_TEST_MAIN(tests)
