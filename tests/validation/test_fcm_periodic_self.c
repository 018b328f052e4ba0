/* An isolated sphere in a periodic cube, a/L = 0.05 to 0.2 (METHOD.md §1a).
 *
 * References:
 * - the exact lattice sum for Gaussian envelopes (tests/support/fcm_reference.h), to which
 *   the grid solution converges spectrally: at a/h = 4 and envelope_tol = 1e-14 they agree
 *   to about 1e-8 or better;
 * - closed forms derived from the lattice sum by Poisson summation (image terms of order
 *   exp(-L^2 / (4 sigma^2)) < 1e-8 dropped):
 *     translational  6 pi mu a V / F = 1 - 2.837297 (a/L) + 4 (a/L)^3,
 *     rotational     8 pi mu a^3 Omega / T = 1 - (4 pi / 3) (a/L)^3.
 *   The first two terms are Hasimoto's (1959) series for a rigid sphere; its (a/L)^3 term is
 *   4 pi/3 (a rigid sphere) against 4 here (a Gaussian), so the comparison with Hasimoto is
 *   made at orders 1 and a/L, with the (a/L)^3 remainder checked to be the Gaussian's.
 */
#include <math.h>
#include <stdio.h>

#include "fcm_reference.h"
#include "susp_test.h"
#include "fcm_testing.h"

static const double ratios[] = {0.05, 0.1, 0.2};

/* One sphere (a = 1) at an off-grid point, load F or T; returns V or Omega (disturbance). */
static void solve_single(susp_ctx *ctx, double L, const double load[3], int torque, double out[3],
                         double strain[5]) {
  const double Ls[3] = {L, L, L};
  fcm_solver *s = fcm_test_solver(ctx, Ls, 1.0, 4.0, 1e-14);
  const double pos[3] = {0.37 * L, 0.61 * L + 0.013, 0.2 * L - 0.29}, a = 1.0;
  double vel[3], omg[3];
  assert_int_equal(fcm_solver_apply(s, 1, pos, &a, torque ? NULL : load, torque ? load : NULL, NULL,
                                    vel, omg, strain),
                   0);
  for (int k = 0; k < 3; k++)
    out[k] = torque ? omg[k] : vel[k];
  fcm_solver_destroy(&s);
}

static void test_translation_vs_lattice_sum(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  for (int t = 0; t < 3; t++) {
    const double L = 1.0 / ratios[t], Ls[3] = {L, L, L}, r0[3] = {0, 0, 0};
    const double F[3] = {1.0, 0.3, -0.7};
    double V[3], E[5], M[11][11], Vref[3] = {0, 0, 0};
    solve_single(ctx, L, F, 0, V, E);
    fcm_ref_matrix(Ls, 1.0, 1.0, 1.0, r0, M);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        Vref[i] += M[i][j] * F[j];
    const double err = fcm_test_rel_diff(V, Vref, 3);
    print_message("a/L = %.2f: 6 pi mu a V_x/F_x = %.12f, lattice sum %.12f, rel err %.2e\n",
                  ratios[t], V[0] * 6 * M_PI, Vref[0] * 6 * M_PI, err);
    assert_true(err < 1e-8);
    /* An isolated sphere under a force has no envelope-averaged strain (symmetry). */
    assert_true(fcm_test_norm(E, 5) < 1e-10 * fcm_test_norm(V, 3));
  }
  susp_ctx_destroy(&ctx);
}

static void test_translation_vs_hasimoto(void **state) {
  (void)state;
  for (int t = 0; t < 3; t++) {
    const double x = ratios[t], L = 1.0 / x, Ls[3] = {L, L, L}, r0[3] = {0, 0, 0};
    double M[11][11];
    fcm_ref_matrix(Ls, 1.0, 1.0, 1.0, r0, M);
    const double m = 6.0 * M_PI * M[0][0]; /* 6 pi mu a M_xx, isotropic by cubic symmetry */
    assert_rel_close(6.0 * M_PI * M[1][1], m, 1e-13);
    const double hasimoto2 = 1.0 - FCM_REF_HASIMOTO * x;
    const double gaussian = hasimoto2 + 4.0 * x * x * x;
    print_message("a/L = %.2f: lattice %.10f, Gaussian closed form %.10f, Hasimoto(2 terms) "
                  "%.10f, remainder/(a/L)^3 = %.6f (Gaussian 4, rigid sphere 4 pi/3 = 4.18879)\n",
                  x, m, gaussian, hasimoto2, (m - hasimoto2) / (x * x * x));
    /* 2.837297 carries 7 digits: allow 1e-6 (a/L) for its rounding. */
    assert_close(m, gaussian, 1e-6 * x + 1e-9);
    assert_close((m - hasimoto2) / (x * x * x), 4.0, 1e-6 / (x * x) + 1e-6);
  }
}

static void test_rotation_vs_lattice_sum(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  for (int t = 0; t < 3; t++) {
    const double x = ratios[t], L = 1.0 / x, Ls[3] = {L, L, L}, r0[3] = {0, 0, 0};
    const double T[3] = {-0.4, 1.0, 0.25};
    double W[3], E[5], M[11][11], Wref[3] = {0, 0, 0};
    solve_single(ctx, L, T, 1, W, E);
    fcm_ref_matrix(Ls, 1.0, 1.0, 1.0, r0, M);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        Wref[i] += M[3 + i][3 + j] * T[j];
    const double err = fcm_test_rel_diff(W, Wref, 3);
    const double closed = 1.0 - 4.0 * M_PI / 3.0 * x * x * x;
    print_message("a/L = %.2f: 8 pi mu a^3 Omega_y/T_y = %.12f, lattice %.12f, closed form "
                  "%.12f, rel err %.2e\n",
                  x, 8 * M_PI * W[1] / T[1], 8 * M_PI * M[4][4], closed, err);
    assert_true(err < 1e-8);
    assert_close(8.0 * M_PI * M[4][4], closed, 1e-9);
    /* Torqued sphere: Omega parallel to T, same sign (the sign trap of METHOD.md §1). */
    for (int k = 0; k < 3; k++)
      assert_true(W[k] * T[k] > 0.0);
    /* ... and no strain: the torque enters G antisymmetrically only. */
    assert_true(fcm_test_norm(E, 5) < 1e-10 * fcm_test_norm(W, 3));
  }
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_translation_vs_lattice_sum),
      cmocka_unit_test(test_translation_vs_hasimoto),
      cmocka_unit_test(test_rotation_vs_lattice_sum),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof tests / sizeof tests[0]);
}
