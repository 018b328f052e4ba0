/* Time integration (common/integrate.h): AB3 with an RK3 start is third order overall, on an
 * ODE with a known solution (rigid rotation dY/dt = w e_z x (Y - c): Y(t) = c + R(wt)(Y0 - c)). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "integrate.h"
#include "susp_test.h"

typedef struct rot_data {
  double w, c[3];
} rot_data;

static int rot_setup(susp_ctx *ctx, const susp_scene *s, const susp_options *o, void **data) {
  (void)ctx, (void)s, (void)o, (void)data;
  return 0;
}

/* V = w e_z x (Y - c) * (1 + t/2): time-dependent rate, so the stage times matter too. */
static int rot_mobility(void *data, const susp_state *st, const susp_loads *l, susp_motion *m) {
  (void)l;
  const rot_data *d = data;
  const double w = d->w * (1.0 + 0.5 * st->time);
  for (int i = 0; i < st->n; i++) {
    const double *x = &st->pos[3 * i];
    m->vel[3 * i + 0] = -w * (x[1] - d->c[1]);
    m->vel[3 * i + 1] = w * (x[0] - d->c[0]);
    m->vel[3 * i + 2] = 0.0;
    for (int k = 0; k < 3; k++)
      m->omega[3 * i + k] = 0.0;
  }
  m->stats.reason = SUSP_SOLVER_NOT_RUN;
  return 0;
}

static const susp_backend_ops rot_ops = {
    .name = "rot", .description = "test", .setup = rot_setup, .mobility = rot_mobility};

/* Error at t_end after integrating with step dt; exact angle = w (t + t^2/4). */
static double run_error(double dt, double t_end) {
  susp_ctx *ctx = susp_test_ctx();
  susp_scene scene;
  memset(&scene, 0, sizeof scene);
  const double L[3] = {100, 100, 100};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &scene.domain), 0);
  assert_int_equal(susp_particles_create(ctx, 2, &scene.particles), 0);
  const double x0[2][3] = {{53, 50, 50}, {50, 45, 51}};
  memcpy(scene.particles->pos, x0, sizeof x0);
  scene.time.dt = dt;
  rot_data d = {1.0, {50, 50, 50}};
  susp_integrator *it = NULL;
  susp_backend backend = {ctx, "rot", &rot_ops, &d}; /* a hand-made handle: no setup */
  assert_int_equal(susp_integrator_create(ctx, &scene, &backend, &it), 0);
  const long steps = lround(t_end / dt);
  for (long s = 0; s < steps; s++)
    assert_int_equal(susp_integrator_step(it), 0);
  const double theta = d.w * (t_end + t_end * t_end / 4.0);
  const double *x = susp_integrator_get_state(it)->pos;
  double err = 0.0;
  for (int i = 0; i < 2; i++) {
    const double rx = x0[i][0] - 50, ry = x0[i][1] - 50;
    const double ex = 50 + cos(theta) * rx - sin(theta) * ry,
                 ey = 50 + sin(theta) * rx + cos(theta) * ry;
    err = fmax(err, hypot(x[3 * i] - ex, x[3 * i + 1] - ey));
  }
  susp_integrator_destroy(&it);
  susp_particles_destroy(&scene.particles);
  susp_ctx_destroy(&ctx);
  return err;
}

static void test_ab3_third_order(void **state) {
  (void)state;
  const double t_end = 2.0;
  double e[4];
  const double dts[4] = {0.04, 0.02, 0.01, 0.005};
  for (int k = 0; k < 4; k++)
    e[k] = run_error(dts[k], t_end);
  for (int k = 1; k < 4; k++) {
    const double order = log(e[k - 1] / e[k]) / log(2.0);
    print_message("dt = %-6g error = %.3e observed order %.3f\n", dts[k], e[k], order);
    /* third order: the ratio of errors for halved steps tends to 8 */
    assert_true(order > 2.85 && order < 3.3);
  }
}

static const struct CMUnitTest tests[] = {cmocka_unit_test(test_ab3_third_order)};
SUSP_TEST_MAIN(tests)
