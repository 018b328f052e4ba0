/* The step controller (common/integrate.h, docs/time_stepping.md) on an ODE with a known
 * solution, rigid rotation with a time-dependent rate, dY/dt = w (1 + t/2) e_z x (Y - c):
 * Y(t) = c + R(theta) (Y0 - c), theta = w (t + t^2/4) (the same problem as
 * tests/unit/test_integrate.c). The backend reports a solver that did not converge at chosen
 * solves, so sub-steps are rejected on purpose. */
#include <math.h>
#include <string.h>

#include "integrate.h"
#include "susp_test.h"

typedef struct fail_data {
  double w, c[3];
  long solves;    /* solves so far */
  long fail_from; /* solves number fail_from .. fail_to - 1 (0-based) report non-convergence */
  long fail_to;
} fail_data;

static int fail_setup(susp_ctx *ctx, const susp_scene *s, const susp_options *o, void **data) {
  (void)ctx, (void)s, (void)o, (void)data;
  return 0;
}

static int fail_mobility(void *data, const susp_state *st, const susp_loads *l, susp_motion *m) {
  (void)l;
  fail_data *d = data;
  const double w = d->w * (1.0 + 0.5 * st->time);
  for (int i = 0; i < st->n; i++) {
    const double *x = &st->pos[3 * i];
    m->vel[3 * i + 0] = -w * (x[1] - d->c[1]);
    m->vel[3 * i + 1] = w * (x[0] - d->c[0]);
    m->vel[3 * i + 2] = 0.0;
    for (int k = 0; k < 3; k++)
      m->omega[3 * i + k] = 0.0;
  }
  const int fail = d->solves >= d->fail_from && d->solves < d->fail_to;
  m->stats.reason = fail ? SUSP_SOLVER_MAX_ITERATIONS : SUSP_SOLVER_CONVERGED;
  m->stats.iterations = 1;
  d->solves++;
  return 0;
}

static const susp_backend_ops fail_ops = {
    .name = "fail", .description = "test", .setup = fail_setup, .mobility = fail_mobility};

typedef struct outcome {
  int rc;
  long step, accepted, rejected;
  int level;
  double time, err;
  double pos[6];
} outcome;

static const double X0[2][3] = {{53, 50, 50}, {50, 45, 51}};

/* Integrate `steps` case steps of dt with failures at solves [from, to). */
static outcome run(double dt, long steps, long from, long to, int max_halvings, long grow_after) {
  susp_ctx *ctx = susp_test_ctx();
  susp_scene scene;
  memset(&scene, 0, sizeof scene);
  const double L[3] = {100, 100, 100};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &scene.domain), 0);
  assert_int_equal(susp_particles_create(ctx, 2, &scene.particles), 0);
  memcpy(scene.particles->pos, X0, sizeof X0);
  scene.time.dt = dt;
  scene.time.max_halvings = max_halvings;
  scene.time.grow_after = grow_after;
  fail_data d = {1.0, {50, 50, 50}, 0, from, to};
  susp_integrator *it = NULL;
  susp_backend backend = {ctx, "fail", &fail_ops, &d}; /* a hand-made handle: no setup */
  assert_int_equal(susp_integrator_create(ctx, &scene, &backend, &it), 0);
  outcome o = {0};
  for (long s = 0; s < steps && !o.rc; s++)
    o.rc = susp_integrator_step(it);
  if (o.rc) print_message("stopped: %s\n", susp_error_message(ctx));
  const susp_integrator_state *st = susp_integrator_get_state(it);
  o.step = st->step;
  o.accepted = st->accepted;
  o.rejected = st->rejected;
  o.level = st->level;
  o.time = susp_integrator_time(it);
  memcpy(o.pos, st->pos, sizeof o.pos);
  const double theta = d.w * (o.time + o.time * o.time / 4.0);
  for (int i = 0; i < 2; i++) {
    const double rx = X0[i][0] - 50, ry = X0[i][1] - 50;
    const double ex = 50 + cos(theta) * rx - sin(theta) * ry,
                 ey = 50 + sin(theta) * rx + cos(theta) * ry;
    o.err = fmax(o.err, hypot(st->pos[3 * i] - ex, st->pos[3 * i + 1] - ey));
  }
  susp_integrator_destroy(&it);
  susp_particles_destroy(&scene.particles);
  susp_ctx_destroy(&ctx);
  return o;
}

/* Solves 30 and 31 fail (two rejections in a row, in the AB3 phase): the run goes on at dt/4,
 * grows back to dt after 2 x grow_after accepted sub-steps, ends exactly at steps * dt, and is as
 * accurate as the run without failures (the sub-steps and RK3 restarts are third order too). */
static void test_rejected_step_is_retried(void **state) {
  (void)state;
  const double dt = 0.01;
  const long steps = 200;
  const outcome clean = run(dt, steps, -1, -1, 12, 5);
  const outcome o = run(dt, steps, 30, 32, 12, 5);
  print_message(
      "clean: err %.3e; with 2 failures: %ld accepted, %ld rejected, level %d, err %.3e\n",
      clean.err, o.accepted, o.rejected, o.level, o.err);
  assert_int_equal(clean.rc, 0);
  assert_int_equal(clean.rejected, 0);
  assert_int_equal(clean.accepted, steps);
  assert_int_equal(o.rc, 0);
  assert_int_equal(o.step, steps);
  assert_int_equal(o.rejected, 2);
  assert_true(o.accepted > steps);
  assert_int_equal(o.level, 0); /* dt grew back to time.dt */
  assert_true(o.time == (double)steps * dt);
  assert_true(o.err < 1.5 * clean.err);
}

/* Failures from solve 30 on: every retry fails, so after max_halvings = 3 halvings the run
 * stops with SUSP_ERR_STEP at the last accepted state, identical to the run without failures
 * stopped at the same step (nothing of the rejected attempts leaked into the state). */
static void test_floor_keeps_last_accepted(void **state) {
  (void)state;
  const double dt = 0.01;
  const outcome o = run(dt, 200, 30, 1000000, 3, 5);
  assert_int_equal(o.rc, SUSP_ERR_STEP);
  assert_int_equal(o.rejected, 4); /* levels 0, 1, 2, 3 */
  const outcome ref = run(dt, o.step, -1, -1, 3, 5);
  assert_int_equal(ref.rc, 0);
  assert_int_equal(ref.step, o.step);
  assert_memory_equal(ref.pos, o.pos, sizeof o.pos);
  print_message("stopped at step %ld after %ld rejections, state = uninterrupted run's\n", o.step,
                o.rejected);
}

static const struct CMUnitTest tests[] = {cmocka_unit_test(test_rejected_step_is_retried),
                                          cmocka_unit_test(test_floor_keeps_last_accepted)};
SUSP_TEST_MAIN(tests)
