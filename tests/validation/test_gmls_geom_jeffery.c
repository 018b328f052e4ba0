/* The start of a Jeffery orbit with moving-body local rebuilds (cases/gmls_spheroid_jeffery.ini at
 * N = 8, m = 2, direct solver, gmls.enrich = stokes_strain, the case's accurate setting): a free
 * prolate spheroid r = 2 (semi-axes 0.15, 0.15, 0.3) at the centre of the closed unit box whose
 * walls carry u_z = y - 1/2 (gamma = 1), its axis p = (0, cos phi, sin phi) turning about x from
 * phi = 0 (along the gradient). By symmetry the body only turns about x, dphi/dt = Omega_x,
 * integrated here by Heun's rule (2 solves a step, dt = 0.5, to t = 1). The spheroid turns in
 * place, so every enriched stencil is recomputed at each rebuild (gmls/stokes.c, enrich_guard).
 * Reference: Jeffery 1922, unbounded fluid, tan phi = r tan(gamma t / (r + 1/r)): phi(1) =
 * 0.7019, Omega_x(0) = r^2 / (r^2 + 1) = 0.8. The box confines the body (walls 0.35 from its
 * tips at phi = 0, 0.2 when it lies along z), which the reference lacks: early in the orbit it is
 * small. Measured (2026-12-18, enriched): Omega_x(0) = 0.8255 (+3.2 %), phi(0.5) = 0.3884
 * (Jeffery 0.3852), phi(1) = 0.7024 (+0.07 %); unenriched (the case file's default) 0.7462
 * (-6.7 %) and phi(1) = 0.6677 (-4.9 %). Asserted: Omega_x(0) within 5 % and phi(1) within 2 % of
 * Jeffery (the enriched error in the periodic box, where the confinement is O(phi) = 1.5 %, is
 * below 0.7 %: validation.test_gmls_geom_spheroid_jeffery; the rest is the walls').
 * Later in the orbit the walls dominate: Omega_x near phi = pi/2 is 0.180 (N = 8) and 0.160
 * (N = 10) enriched, against Jeffery's 0.2; the unenriched 0.25 there (+25 %) is a discretisation
 * error, not the confinement (the unenriched fit is +25 % at phi = pi/2 in the periodic box too):
 * docs/accuracy_cost_gmls_geometry.md, "Jeffery orbit". */
#include "gmls_case_testing.h"
#include "gmls_stokes_testing.h"
#include "scene.h"

#include <stdlib.h>

static susp_options *jeffery_options(susp_ctx *ctx) {
  const char *const set[] = {"gmls.points_per_side=8", "time.steps=0", "gmls.enrich=stokes_strain",
                             NULL};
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

static void test_orbit_start(void **state) {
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
  const double r = 2.0, dt = 0.5;
  double phi = 0.0, t = 0.0, w0 = 0.0;
  for (int step = 0; step < 2; step++) {
    const double k1 = omega_x(ops, data, p->pos, p->radius[0], t, phi);
    if (step == 0) w0 = k1;
    const double k2 = omega_x(ops, data, p->pos, p->radius[0], t + dt, phi + dt * k1);
    const double next = phi + 0.5 * dt * (k1 + k2);
    const double pj = atan(r * tan((t + dt) / (r + 1.0 / r)));
    printf("t = %.2f: phi = %.4f (Jeffery %.4f), Omega_x %.4f -> %.4f\n", t + dt, next,
           (t + dt) / (r + 1.0 / r) < 0.5 * M_PI ? pj : pj + M_PI, k1, k2);
    phi = next;
    t += dt;
  }
  const double pj = atan(r * tan(t / (r + 1.0 / r)));
  printf("Omega_x(0) = %.4f (Jeffery %.4f, %+.1f %%); phi(%.1f) = %.4f (Jeffery %.4f, %+.2f %%)\n",
         w0, r * r / (r * r + 1.0), 100.0 * (w0 / 0.8 - 1.0), t, phi, pj, 100.0 * (phi / pj - 1.0));
  assert_rel_close(phi, pj, 0.02);
  assert_rel_close(w0, 0.8, 0.05);
  ops->destroy(&data);
  susp_scene_destroy(&sc);
  susp_options_destroy(&o);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_orbit_start),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
