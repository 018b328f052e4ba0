/* A tilted ellipsoid settles onto the floor of the closed GMLS box and stops there without
 * overlapping it (issue 13: shape-aware contact with the box faces). One 1.2:1:1 ellipsoid
 * (radius 0.1: semi-axes 0.12, 0.1, 0.1) turned 30 degrees about z, its lowest point 0.05 above
 * y = 0, under F = (0, -1, 0) in [0, 1]^3 with walls on every face, N = 8 (h = 0.125), effects
 * rotation, external_force, contact (the box faces push with the wall law of the shape gap,
 * contact.h), rho = 1.5 a: contact range 0.5 a' (a' = 0.1063, the equivalent-volume radius).
 * Asserted: every step is accepted without overlap and the shape gap to the floor
 * (susp_contact_plane_gap, exact for any shape) stays positive; at the end the body rests inside
 * the contact range and its vertical speed is below a quarter of the first step's (it has stopped
 * falling: F = 1 is carried by the contact force, whose equilibrium gap 0.221 a' follows from
 * U F_ref q^6 = 1 with U = 6 pi a', wall F_ref = 10). The case is
 * tests/cli/cases/gmls_geom_contact_settle.ini (why the wide range: see there), run in-process
 * through the backend table and the integrator (what `susp run` does, without the output). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gmls_case_testing.h"
#include "gmls_stokes.h"
#include "integrate.h"

#include "contact.h"

static void test_settle(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_options *o = tst_case_options(ctx, "../tests/cli/cases/gmls_geom_contact_settle.ini", NULL);
  susp_scene *sc = NULL;
  assert_int_equal(susp_scene_create(ctx, o, &sc), 0);
  susp_backend *be = NULL;
  assert_int_equal(susp_backend_setup(ctx, gmls_stokes_backend(), sc, o, &be), 0);
  susp_integrator *it = NULL;
  assert_int_equal(susp_integrator_create(ctx, sc, be, &it), 0);
  const double dt = sc->time.dt;
  susp_shape sh;
  assert_int_equal(susp_shape_ellipsoid(ctx, 0.12, 0.1, 0.1, &sh), 0);
  const double ae = cbrt(0.12 * 0.1 * 0.1), m[3] = {0, 1, 0};
  double y_prev = sc->particles->pos[1], v_first = 0.0, v_last = 0.0, gap = 0.0;
  for (long step = 0; step < sc->time.steps; step++) {
    const int rc = susp_integrator_step(it);
    if (rc) printf("step %ld: %s\n", step + 1, susp_error_message(ctx));
    assert_int_equal(rc, 0);
    const susp_integrator_state *st = susp_integrator_get_state(it);
    const double v = (st->pos[1] - y_prev) / dt;
    y_prev = st->pos[1];
    if (step == 0) v_first = v;
    v_last = v;
    susp_contact_body b;
    susp_contact_body_set(&b, &sh, st->pos, st->quat);
    susp_contact_gap g;
    susp_contact_plane_gap(&b, m, 0.0, &g);
    gap = g.gap;
    printf("step %2ld: y = %.6f, V_y = %+.4f, floor gap %.4e (%.4f a'), q = (%.4f, %.4f, %.4f, "
           "%.4f), rejected %ld\n",
           step + 1, st->pos[1], v, gap, gap / ae, st->quat[0], st->quat[1], st->quat[2],
           st->quat[3], st->rejected);
    assert_true(gap > 0.0); /* never through the floor */
  }
  assert_true(v_first < 0.0);
  assert_true(gap < 0.5 * ae); /* resting inside the contact range */
  /* the static equilibrium gap: U F_ref q^6 = 1 (contact.h wall law, model I), q = (rho'^2 -
   * h^2) / (rho'^2 - a'^2), h = a' + gap, rho' = 1.5 a' (measured at the end: 0.2228 a' against
   * 0.2213 a'; the body is still turning towards lying flat, so the force is not exactly the
   * static one: asserted to 0.01 a') */
  const double q = pow(6.0 * M_PI * ae * sc->contact.wall_f_ref, -1.0 / 6.0);
  const double h_eq = sqrt(2.25 - q * 1.25) * ae;
  printf("equilibrium gap %.4f a', final %.4f a'\n", h_eq / ae - 1.0, gap / ae);
  assert_close(gap / ae, h_eq / ae - 1.0, 0.01);
  assert_true(fabs(v_last) < 0.25 * fabs(v_first));
  susp_integrator_destroy(&it);
  susp_backend_destroy(&be);
  susp_scene_destroy(&sc);
  susp_options_destroy(&o);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_settle)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
