/* Sphere-wall lubrication in the coupled FCM channel solve (channel backend, lubrication
 * effect): one sphere (a = 1) pushed towards the bottom wall, and one pushed along it (free to
 * rotate, torque-free), at gaps (h - a)/a = 1e-1, 1e-2, 1e-3, against the exact sphere-plane
 * resistance (Brenner 1961 for the normal motion; O'Neill 1964 and Dean & O'Neill 1963 as
 * corrected by Goldman, Cox & Brenner 1967 for translation-rotation parallel to the wall: the
 * bispherical series of fcm/lubrication/wall_exact.c, checked against the published tables
 * in test_lubric_sphere_wall.c), inverted for the mobility.
 *
 * Set-up as test_lubric_wall_fcm.c: channel 9 x 6 x 9 (x, y, z), grid 27 x 33 x 27 (h = a/3),
 * the backend's own FCM wall table (9 nodes on [0, 0.8], built at (x, z) = (0.31, 0.53) L),
 * the test sphere elsewhere, (x, z) = (6.37, 2.46). The correction replaces the FCM
 * channel's sphere-wall response (far wall and periodic images included) by the exact
 * single-wall one, so what remains is the FCM table's interpolation in the gap and the FCM's
 * dependence on the lateral position on the grid (test_lubric_wall_fcm.c measured the
 * corrected resistance to 9e-8 / 1e-5 / 8e-7 relative at these gaps); tolerances: 1e-4,
 * about ten times the worst of those, since the mobility here also carries the stresslet and
 * GMRES tolerances (1e-8). Iterations are printed and bounded (<= 10). */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "susp_test.h"

#include "fcm.h"
#include "flow.h"
#include "wall.h"

static void exact_motion(susp_ctx *ctx, double delta, const double F[6], double U[6]) {
  susp_wall_values v;
  assert_int_equal(susp_wall_exact(ctx, delta, 0, &v, NULL), 0);
  const double n[3] = {0.0, 1.0, 0.0};
  double R[36];
  susp_wall_matrix(&v, 1.0, n, R);
  lapack_int piv[6];
  memcpy(U, F, 6 * sizeof(double));
  assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, 6, 1, R, 6, piv, U, 1), 0);
}

static void test_wall_channel(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const susp_opt_table *tables[1] = {fcm_option_table()};
  susp_options *opts = NULL;
  assert_int_equal(susp_options_create(ctx, tables, 1, &opts), 0);
  assert_int_equal(susp_options_set(opts, "fcm.stresslet_tol", "1e-10", NULL, 0), 0);
  assert_int_equal(susp_options_set(opts, "fcm.lubrication_tol", "1e-8", NULL, 0), 0);
  assert_int_equal(susp_options_set(opts, "fcm.chebyshev_points", "33", NULL, 0), 0);
  assert_int_equal(susp_options_set(opts, "fcm.envelope_tol", "1e-12", NULL, 0), 0);
  susp_scene sc;
  memset(&sc, 0, sizeof sc);
  snprintf(sc.backend, sizeof sc.backend, "fcm");
  const double L[3] = {9.0, 6.0, 9.0};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, L, &sc.domain), 0);
  sc.viscosity = 1.0;
  sc.flow.kind = SUSP_FLOW_NONE;
  sc.effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION;
  assert_int_equal(susp_particles_create(ctx, 1, &sc.particles), 0);
  sc.particles->radius[0] = 1.0;
  const susp_backend_ops *ops = fcm_backend_channel();
  void *data = NULL;
  assert_int_equal(ops->setup(ctx, &sc, opts, &data), 0);
  static const double gaps[3] = {1e-1, 1e-2, 1e-3};
  static const char *names[2] = {"normal", "parallel"};
  const double tol = 1e-4;
  for (int mode = 0; mode < 2; mode++)
    for (int q = 0; q < 3; q++) {
      const double rad[1] = {1.0}, pos[3] = {6.37, 1.0 + gaps[q], 2.46};
      double F[6] = {0, 0, 0, 0, 0, 0};
      if (mode == 0)
        F[1] = -1.0; /* towards the wall */
      else
        F[0] = 1.0; /* along x */
      double Ue[6];
      exact_motion(ctx, gaps[q], F, Ue);
      double vel[3], om[3], S[5];
      const susp_state st = {1, 0.0, pos, NULL, rad};
      const susp_loads ld = {F, F + 3};
      susp_motion out = {vel, om, S, {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
      assert_int_equal(ops->mobility(data, &st, &ld, &out), 0);
      assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
      const int k = mode == 0 ? 1 : 0;
      const double eu = fabs(vel[k] - Ue[k]) / fabs(Ue[k]);
      double eo = 0.0;
      if (mode == 1) eo = fabs(om[2] - Ue[5]) / fabs(Ue[5]);
      print_message("%-8s gap %.0e: U exact %.6e fcm %.6e err %.2e; Omega_z exact %.6e fcm "
                    "%.6e err %.2e; GMRES %d (tol %.0e)\n",
                    names[mode], gaps[q], Ue[k], vel[k], eu, Ue[5], om[2], eo, out.stats.iterations,
                    tol);
      assert_true(eu < tol);
      assert_true(eo < tol);
      assert_true(out.stats.iterations <= 10);
    }
  ops->destroy(&data);
  susp_particles_destroy(&sc.particles);
  susp_options_destroy(&opts);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_wall_channel)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
