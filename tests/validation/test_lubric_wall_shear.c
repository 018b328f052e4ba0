/* The sphere-wall shear coupling (fcm/lubrication/wall_shear.c, wall_fcm.c; docs/
 * lubrication_wall.md): a sphere near a plane wall in the shear flow u = gamma d (d the wall
 * distance).
 *
 * 1. The exact functions F^s*, T^s* (Goldman, Cox & Brenner 1967b, "GCB II", their table of the
 *    fixed sphere; contact values O'Neill 1968), interpolated by a spline in s = a/h with the
 *    far-field limit 1 at s = 0: the leave-one-out error at the rows alpha = 0.1 .. 2 (each row
 *    dropped and predicted by the spline of the others; an upper bound of the error between
 *    rows, whose spacing it doubles) asserted <= 1e-3 in F^s*, 5e-4 in T^s* (measured 5.2e-4
 *    and 2.2e-4). The far field: the spline's slope d(F^s*) / ds at s -> 0 against GCB II's
 *    9/16 (within 5 %: measured 0.581, from the table rows alone); T^s* - (1 - 5/32 s^3) at
 *    alpha = 2, 3 within 5e-5 (GCB II's 5 digits; the coefficient is read off those rows).
 * 2. A free (force- and torque-free) sphere (a = 1, rotation, stresslets, lubrication) in the
 *    Couette flow u_z = gamma (y - H/2) of the channel 9 x 6 x 9 (grid 27 x 33 x 27, h = a/3,
 *    as test_lubric_wall_fcm.c) at gaps 0.5, 0.1, 1e-2, 1e-3 above the bottom wall: its
 *    velocity relative to the wall, U_z / (gamma h), and Omega_x / gamma against the exact
 *    single-wall free sphere, (U, Omega) = R^-1 (F^s, T^s) with R the exact resistance
 *    (wall_exact.c, checked against GCB I in test_lubric_sphere_wall.c) and (F^s, T^s) from
 *    GCB II (this file, part 1). Inside the cut-off the correction replaces FCM's whole
 *    sphere-wall response (the far wall included) by the exact single-wall one, so what remains
 *    is FCM's own table interpolation in the gap (1e-5 of the mobility at delta = 1e-2,
 *    test_lubric_wall_fcm.c) and the solver tolerances (1e-8, 1e-10): asserted 1e-4 relative,
 *    as test_lubric_wall_channel.c. The same sphere near the top wall moves with the reflected
 *    motion (asserted 1e-6 relative). No drift across (V_y ~ 0 by symmetry). FCM without
 *    lubrication is printed alongside.
 * 3. FCM's own shear functions (susp_wall_fcm_measure_shear) in the same channel at gaps 0.1 ..
 *    0.8, printed next to GCB II's (docs/lubrication_wall.md); asserted: only F_z and T_x are
 *    non-zero (the flow's reflection symmetries; the others below 1e-8 of them). */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "susp_test.h"

#include "channel.h"
#include "fcm.h"
#include "flow.h"
#include "wall.h"

static void test_shear_functions(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double *al, *fs, *ts;
  susp_wall_shear_published(&al, &fs, &ts);
  double wf = 0.0, wt = 0.0;
  for (int k = 2; k <= 7; k++) { /* alpha = 0.1 .. 2 */
    double f, t;
    assert_int_equal(susp_wall_shear_exact(ctx, cosh(al[k]) - 1.0, k, &f, &t), 0);
    print_message("leave-one-out alpha %.2f: F^s* %.5f (GCB II %.5f) T^s* %.5f (%.5f)\n", al[k], f,
                  fs[k], t, ts[k]);
    wf = fmax(wf, fabs(f - fs[k]));
    wt = fmax(wt, fabs(t - ts[k]));
  }
  print_message("leave-one-out worst: F^s* %.2e, T^s* %.2e\n", wf, wt);
  assert_true(wf <= 1e-3);
  assert_true(wt <= 5e-4);
  /* the spline passes through the rows; contact is O'Neill's 1.7005, 0.9440 */
  double f, t;
  assert_int_equal(susp_wall_shear_exact(ctx, 0.0, -1, &f, &t), 0);
  assert_true(fabs(f - 1.7005) < 1e-12 && fabs(t - 0.94399) < 1e-12);
  /* far field */
  const double s3 = 1.0 / cosh(3.0), s2 = 1.0 / cosh(2.0), ds = 1e-4;
  double f0, t0;
  assert_int_equal(susp_wall_shear_exact(ctx, 1.0 / ds - 1.0, -1, &f0, &t0), 0);
  print_message("far field: dF^s*/ds at s -> 0 %.4f (GCB II 9/16 = 0.5625); T^s* - 1 %.1e; "
                "alpha 3: F^s* - (1 + 9/16 s) = %.2e\n",
                (f0 - 1.0) / ds, t0 - 1.0, fs[8] - (1.0 + 9.0 / 16.0 * s3));
  assert_true(fabs((f0 - 1.0) / ds / 0.5625 - 1.0) < 0.05);
  assert_true(fabs(t0 - 1.0) < 1e-6);
  assert_true(fabs(ts[8] - (1.0 - 5.0 / 32.0 * s3 * s3 * s3)) <= 5e-5);
  assert_true(fabs(ts[7] - (1.0 - 5.0 / 32.0 * s2 * s2 * s2)) <= 5e-5);
  susp_ctx_destroy(&ctx);
}

/* Exact free sphere in the bottom wall's frame per unit gamma: (U, Omega) = R^-1 (F^s, T^s). */
static void exact_free(susp_ctx *ctx, double delta, double U[6]) {
  susp_wall_values v;
  assert_int_equal(susp_wall_exact(ctx, delta, 0, &v, NULL), 0);
  const double n[3] = {0.0, 1.0, 0.0};
  double R[36], f, t;
  susp_wall_matrix(&v, 1.0, n, R);
  assert_int_equal(susp_wall_shear_exact(ctx, delta, -1, &f, &t), 0);
  const double h = 1.0 + delta;
  double F[6] = {0.0, 0.0, 6.0 * M_PI * f * h, 4.0 * M_PI * t, 0.0, 0.0};
  lapack_int piv[6];
  memcpy(U, F, sizeof F);
  assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, 6, 1, R, 6, piv, U, 1), 0);
}

typedef struct shear_setup {
  susp_options *opts;
  susp_scene sc;
  const susp_backend_ops *ops;
  void *data;
} shear_setup;

static void setup_backend(susp_ctx *ctx, shear_setup *s, int lub) {
  const susp_opt_table *tables[1] = {fcm_option_table()};
  assert_int_equal(susp_options_create(ctx, tables, 1, &s->opts), 0);
  assert_int_equal(susp_options_set(s->opts, "fcm.stresslet_tol", "1e-10", NULL, 0), 0);
  assert_int_equal(susp_options_set(s->opts, "fcm.lubrication_tol", "1e-8", NULL, 0), 0);
  assert_int_equal(susp_options_set(s->opts, "fcm.chebyshev_points", "33", NULL, 0), 0);
  assert_int_equal(susp_options_set(s->opts, "fcm.envelope_tol", "1e-12", NULL, 0), 0);
  memset(&s->sc, 0, sizeof s->sc);
  snprintf(s->sc.backend, sizeof s->sc.backend, "fcm");
  const double L[3] = {9.0, 6.0, 9.0};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, L, &s->sc.domain), 0);
  s->sc.viscosity = 1.0;
  s->sc.flow.kind = SUSP_FLOW_COUETTE;
  s->sc.flow.viscosity = 1.0;
  s->sc.flow.shear_rate = 1.0;
  s->sc.flow.schedule = SUSP_SCHEDULE_STEADY;
  s->sc.effects =
      SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | (lub ? SUSP_EFFECT_LUBRICATION : 0);
  assert_int_equal(susp_particles_create(ctx, 1, &s->sc.particles), 0);
  s->sc.particles->radius[0] = 1.0;
  s->ops = fcm_backend_channel();
  assert_int_equal(s->ops->setup(ctx, &s->sc, s->opts, &s->data), 0);
}

static void free_backend(shear_setup *s) {
  s->ops->destroy(&s->data);
  susp_particles_destroy(&s->sc.particles);
  susp_options_destroy(&s->opts);
}

/* Free sphere at height y: velocity and angular velocity. */
static int free_motion(shear_setup *s, double y, double vel[3], double om[3]) {
  const double rad[1] = {1.0}, pos[3] = {6.37, y, 2.46}, F[6] = {0, 0, 0, 0, 0, 0};
  double S[5];
  const susp_state st = {1, 0.0, pos, NULL, rad};
  const susp_loads ld = {F, F + 3};
  susp_motion out = {vel, om, S, {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
  assert_int_equal(s->ops->mobility(s->data, &st, &ld, &out), 0);
  assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
  return out.stats.iterations;
}

static void test_free_sphere(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  shear_setup lub, plain;
  setup_backend(ctx, &lub, 1);
  setup_backend(ctx, &plain, 0);
  static const double gaps[4] = {0.5, 1e-1, 1e-2, 1e-3};
  const double H = 6.0, Ub = -0.5 * H, tol = 1e-4;
  for (int q = 0; q < 4; q++) {
    const double y = 1.0 + gaps[q], h = y;
    double Ue[6], vel[3], om[3], vp[3], op[3];
    exact_free(ctx, gaps[q], Ue);
    const int it = free_motion(&lub, y, vel, om);
    free_motion(&plain, y, vp, op);
    const double u = (vel[2] - Ub) / h, ue = Ue[2] / h, w = om[0], we = Ue[3];
    const double eu = fabs(u - ue) / fabs(ue), ew = fabs(w - we) / fabs(we);
    print_message("gap %.0e: U/(gamma h) exact %.6f fcm+lub %.6f (err %.2e) fcm %.6f; "
                  "Omega/gamma exact %.6f fcm+lub %.6f (err %.2e) fcm %.6f; V_y %.1e; GMRES %d\n",
                  gaps[q], ue, u, eu, (vp[2] - Ub) / h, we, w, ew, op[0], vel[1], it);
    assert_true(eu < tol);
    assert_true(ew < tol);
    assert_true(fabs(vel[1]) < 1e-6 * fabs(vel[2] - Ub));
    if (q == 1) { /* the top wall, reflected: U - U_top = -(U - U_bottom), Omega the same */
      double vt[3], ot[3];
      free_motion(&lub, H - y, vt, ot);
      const double du = fabs((vt[2] + Ub) + (vel[2] - Ub)) / fabs(vel[2] - Ub);
      const double dw = fabs(ot[0] - om[0]) / fabs(om[0]);
      print_message("top wall gap %.0e: U - U_top %.6f, Omega %.6f (reflection %.1e, %.1e)\n",
                    gaps[q], (vt[2] + Ub) / h, ot[0], du, dw);
      assert_true(du < 1e-6 && dw < 1e-6);
    }
  }
  free_backend(&plain);
  free_backend(&lub);
  susp_ctx_destroy(&ctx);
}

/* FCM's own shear functions against GCB II at rows alpha = 1, 1.5 and near the cut-off (the
 * channel of test_free_sphere, set up as the backend: narrow dipoles, envelope 1e-12). */
static void test_fcm_shear_functions(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double L[3] = {9.0, 6.0, 9.0};
  const int n[3] = {27, 33, 27};
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, L, &dom), 0);
  fcm_channel *ch = NULL;
  assert_int_equal(fcm_channel_create(ctx, &ch), 0);
  assert_int_equal(fcm_channel_setup(ch, &dom, 1.0, n, 0), 0);
  assert_int_equal(fcm_channel_set_envelope_tol(ch, 1e-12), 0);
  fcm_channel_set_narrow_dipoles(ch, 1);
  const double deltas[4] = {0.1, 0.5, cosh(1.0) - 1.0, 0.8};
  for (int q = 0; q < 4; q++) {
    const double pos[3] = {6.37, 1.0 + deltas[q], 2.46};
    double r[36], load[6], phi[2], f, t;
    assert_int_equal(susp_wall_fcm_measure(ctx, ch, 1.0, pos, 1, r), 0);
    assert_int_equal(susp_wall_fcm_measure_shear(ctx, ch, 1.0, pos, 1, r, load, phi), 0);
    assert_int_equal(susp_wall_shear_exact(ctx, deltas[q], -1, &f, &t), 0);
    print_message("delta %.4f: FCM F^s* %.5f T^s* %.5f; GCB II %.5f %.5f; other loads %.1e %.1e "
                  "%.1e %.1e\n",
                  deltas[q], phi[0], phi[1], f, t, load[0], load[1], load[4], load[5]);
    /* by the flow's reflection symmetries only F_z and T_x are non-zero */
    assert_true(fabs(load[0]) + fabs(load[1]) + fabs(load[4]) + fabs(load[5]) <
                1e-8 * (fabs(load[2]) + fabs(load[3])));
  }
  fcm_channel_destroy(&ch);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_shear_functions),
                                     cmocka_unit_test(test_fcm_shear_functions),
                                     cmocka_unit_test(test_free_sphere)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
