/* A quarter Jeffery orbit with moving-body local rebuilds (cases/gmls_spheroid_jeffery.ini at
 * N = 8, m = 2, direct solver): a free prolate spheroid r = 2 (semi-axes 0.15, 0.15, 0.3) at the
 * centre of the closed unit box whose walls carry u_z = y - 1/2 (gamma = 1), its axis
 * p = (0, cos phi, sin phi) turning about x from phi = 0 (along the gradient). By symmetry the body
 * only turns about x, dphi/dt = Omega_x, integrated here by Heun's rule (the trapezoid
 * predictor-corrector, 2 solves a step, dt = 0.5, to t = 4). Reference: Jeffery 1922, unbounded
 * fluid, tan phi = r tan(gamma t / (r + 1/r)), phi = pi/2 at t_J = (pi/2)(r + 1/r) = 3.927.
 * The box confines the body (walls 0.2 from its tips when it lies along z) and N = 8 resolves its
 * semi-minor axis by 1.2 h only; measured (2026-12-17): Omega_x(0) = 0.746 against 0.8 (-6.7 %),
 * Omega_x near pi/2 0.251-0.255, 25 % above Jeffery's 0.2 (confinement between the moving z
 * walls), the quarter orbit reached at t = 3.717 (-5.3 % against t_J). Asserted: the
 * quarter-orbit time within 8 % of t_J, and Omega_x at phi = 0 within 10 % of Jeffery's
 * r^2 / (r^2 + 1) = 0.8. These are measured bounds of this confined, coarse scene, not a
 * convergence claim (at N = 10 the case
 * gives t = 3.59, -8.5 %: the confinement, not the resolution, sets the difference;
 * docs/accuracy_cost_gmls_geometry.md). */
#include "gmls_case_testing.h"
#include "gmls_stokes_testing.h"
#include "scene.h"

#include <stdlib.h>

static susp_options *jeffery_options(susp_ctx *ctx) {
  const char *const set[] = {"gmls.points_per_side=8", "time.steps=0", NULL};
  return tst_case_options(ctx, "gmls_spheroid_jeffery.ini", set);
}

/* Omega_x of the spheroid at angle phi (axis (0, cos phi, sin phi): a turn about x by
 * phi - pi/2 of the body z axis). */
static double omega_x(const susp_backend_ops *ops, void *data, const double *pos, double radius,
                      double t, double phi) {
  const double th = phi - 0.5 * M_PI;
  double quat[4] = {cos(0.5 * th), sin(0.5 * th), 0.0, 0.0}, r = radius, p[3];
  memcpy(p, pos, sizeof(p));
  susp_state s = {1, t, p, quat, &r};
  double zero[3] = {0, 0, 0}, vel[3], om[3];
  susp_loads l = {zero, zero};
  susp_motion m;
  memset(&m, 0, sizeof(m));
  m.vel = vel;
  m.omega = om;
  assert_int_equal(ops->mobility(data, &s, &l, &m), 0);
  return om[0];
}

static void test_quarter_orbit(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_options *o = jeffery_options(ctx);
  susp_scene *sc = NULL;
  const int rc = susp_scene_create(ctx, o, &sc);
  if (rc) susp_error_print(ctx);
  assert_int_equal(rc, 0);
  const susp_backend_ops *ops = gmls_stokes_backend();
  void *data = NULL;
  assert_int_equal(ops->setup(ctx, sc, o, &data), 0);
  const susp_particles *p = sc->particles;
  const double r = 2.0, tj = 0.5 * M_PI * (r + 1.0 / r), dt = 0.5;
  double phi = 0.0, t = 0.0, t_quarter = -1.0, w0 = 0.0;
  for (int step = 0; step < 8 && t_quarter < 0.0; step++) {
    const double k1 = omega_x(ops, data, p->pos, p->radius[0], t, phi);
    if (step == 0) w0 = k1;
    const double k2 = omega_x(ops, data, p->pos, p->radius[0], t + dt, phi + dt * k1);
    const double next = phi + 0.5 * dt * (k1 + k2);
    const double pj = atan(r * tan((t + dt) / (r + 1.0 / r)));
    printf("t = %.2f: phi = %.4f (Jeffery %.4f), Omega_x %.4f -> %.4f\n", t + dt, next,
           (t + dt) / (r + 1.0 / r) < 0.5 * M_PI ? pj : pj + M_PI, k1, k2);
    if (next >= 0.5 * M_PI) /* linear in the step: the time phi = pi/2 is crossed */
      t_quarter = t + dt * (0.5 * M_PI - phi) / (next - phi);
    phi = next;
    t += dt;
  }
  printf("Omega_x(0) = %.4f (Jeffery %.4f, %+.1f %%); quarter orbit at t = %.3f (Jeffery %.3f, "
         "%+.1f %%)\n",
         w0, r * r / (r * r + 1.0), 100.0 * (w0 / 0.8 - 1.0), t_quarter, tj,
         100.0 * (t_quarter / tj - 1.0));
  assert_true(t_quarter > 0.0);
  assert_rel_close(t_quarter, tj, 0.08);
  assert_rel_close(w0, 0.8, 0.10);
  ops->destroy(&data);
  susp_scene_destroy(&sc);
  susp_options_destroy(&o);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_quarter_orbit),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
