/* A rigid sphere in a linear flow in a periodic box: the stresslet constraint (seed eq. 2.1.7).
 *
 * References:
 * - dilute limit S = +(20/3) pi mu a^3 E (METHOD.md §1: exact for sigma_D = a/(6 sqrt pi)^(1/3)
 *   in an unbounded fluid; Batchelor 1970 for a rigid sphere), approached as (a/L)^3;
 * - the exact periodic answer for Gaussians: S solves M_ES S = -E_inf with M_ES the
 *   stresslet-strain block of the lattice sum (tests/support/fcm_reference.h);
 * - free sphere in simple shear: Omega = half the vorticity, V = u_inf(Y) (symmetry).
 */
#include <math.h>
#include <string.h>

#include "fcm_reference.h"
#include "susp_test.h"
#include "fcm_testing.h"

/* Solve the 5x5 system A x = b by Gaussian elimination with partial pivoting. */
static void solve5(double A[5][5], double b[5], double x[5]) {
  for (int c = 0; c < 5; c++) {
    int p = c;
    for (int r = c + 1; r < 5; r++)
      if (fabs(A[r][c]) > fabs(A[p][c])) p = r;
    for (int k = 0; k < 5; k++) {
      double t = A[c][k];
      A[c][k] = A[p][k];
      A[p][k] = t;
    }
    double t = b[c];
    b[c] = b[p];
    b[p] = t;
    for (int r = c + 1; r < 5; r++) {
      const double f = A[r][c] / A[c][c];
      for (int k = c; k < 5; k++)
        A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int r = 4; r >= 0; r--) {
    double s = b[r];
    for (int k = r + 1; k < 5; k++)
      s -= A[r][k] * x[k];
    x[r] = s / A[r][r];
  }
}

/* Strain components (11, 12, 13, 22, 23) of a symmetric traceless A [3][3]. */
static void strain_of(const double A[9], double E[5]) {
  E[0] = A[0];
  E[1] = 0.5 * (A[1] + A[3]);
  E[2] = 0.5 * (A[2] + A[6]);
  E[3] = A[4];
  E[4] = 0.5 * (A[5] + A[7]);
}

/* Exact periodic stresslet of a Gaussian sphere (a = 1) in strain E_inf, box side L. */
static void lattice_stresslet(double L, const double Einf[5], double S[5]) {
  const double Ls[3] = {L, L, L}, r0[3] = {0, 0, 0};
  double M[11][11], K[5][5], b[5];
  fcm_ref_columns(Ls, 1.0, 1.0, 1.0, r0, 6, 11, M);
  for (int i = 0; i < 5; i++) {
    b[i] = -Einf[i];
    for (int j = 0; j < 5; j++)
      K[i][j] = M[6 + i][6 + j];
  }
  solve5(K, b, S);
}

/* Mobility solve of one sphere in the flow u = A x with the given effects. */
static void solve_in_flow(susp_ctx *ctx, double L, const double A[9], unsigned effects, double V[3],
                          double W[3], double S[5], susp_solver_stats *st) {
  const double Ls[3] = {L, L, L};
  fcm_solver *s = fcm_test_solver(ctx, Ls, 1.0, 4.0, 1e-14);
  const double pos[3] = {0.31 * L, 0.55 * L, 0.72 * L}, a = 1.0, F[3] = {0, 0, 0};
  const fcm_problem pb = {1, pos, &a, F, F, A, effects, NULL};
  susp_motion out = {V, W, S, {0}, NULL};
  assert_int_equal(fcm_solver_warm_start_set(s, 0, NULL), 0);
  assert_int_equal(fcm_solver_mobility(s, &pb, &out), 0);
  *st = out.stats;
  fcm_solver_destroy(&s);
}

static const double strain_diag[9] = {1.0, 0.0, 0.0, 0.0, -0.4, 0.0, 0.0, 0.0, -0.6};
static const double strain_off[9] = {0.0, 0.5, 0.0, 0.5, 0.0, 0.2, 0.0, 0.2, 0.0};

static void test_strain_vs_lattice_sum(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double *flows[2] = {strain_diag, strain_off};
  for (int f = 0; f < 2; f++) {
    for (int t = 0; t < 2; t++) {
      const double L = t ? 16.0 : 8.0;
      double V[3], W[3], S[5], Sref[5], E[5];
      susp_solver_stats st;
      solve_in_flow(ctx, L, flows[f], SUSP_EFFECT_STRESSLET | SUSP_EFFECT_ROTATION, V, W, S, &st);
      strain_of(flows[f], E);
      lattice_stresslet(L, E, Sref);
      const double err = fcm_test_rel_diff(S, Sref, 5);
      print_message("flow %d, L = %4.1f: S_11 = %.10f S_12 = %.10f, lattice rel err %.2e, CG %d "
                    "iterations, strain residual %.1e\n",
                    f, L, S[0], S[1], err, st.iterations, st.residual);
      assert_int_equal(st.reason, SUSP_SOLVER_CONVERGED);
      /* Default fcm.stresslet_tol = 1e-6 bounds the residual strain relative to |E_inf|; the
       * stresslet error follows it (K is well conditioned for one sphere). */
      assert_true(st.residual <= 1e-6);
      assert_true(err < 2e-6);
      /* Pure strain, no vorticity: no translation and no rotation. */
      assert_true(fcm_test_norm(W, 3) < 1e-10);
    }
  }
  susp_ctx_destroy(&ctx);
}

/* S -> (20/3) pi mu a^3 E as L grows, with a deviation of order (a/L)^3. */
static void test_strain_dilute_limit(void **state) {
  (void)state;
  const double *flows[2] = {strain_diag, strain_off};
  for (int f = 0; f < 2; f++) {
    double E[5], dev[3];
    strain_of(flows[f], E);
    const double Lv[3] = {8.0, 16.0, 32.0};
    for (int t = 0; t < 3; t++) {
      double S[5], Sd[5];
      lattice_stresslet(Lv[t], E, S);
      for (int k = 0; k < 5; k++)
        Sd[k] = 20.0 / 3.0 * M_PI * E[k];
      dev[t] = fcm_test_rel_diff(S, Sd, 5);
      print_message(
          "flow %d, a/L = %.4f: |S - (20/3) pi mu a^3 E| / |.| = %.3e, x (L/a)^3 = %.4f\n", f,
          1.0 / Lv[t], dev[t], dev[t] * pow(Lv[t], 3));
    }
    /* Third-order convergence: each doubling of L divides the deviation by about 8. */
    for (int t = 1; t < 3; t++)
      assert_true(dev[t - 1] / dev[t] > 7.0 && dev[t - 1] / dev[t] < 9.0);
    assert_true(dev[2] < 1e-3);
  }
}

/* Free sphere in simple shear u_x = y: Omega_z = -1/2, V = u_inf(Y), S_12 > 0. */
static void test_free_sphere_in_shear(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double L = 8.0, A[9] = {0, 1, 0, 0, 0, 0, 0, 0, 0};
  double V[3], W[3], S[5], Sref[5], E[5];
  susp_solver_stats st;
  solve_in_flow(ctx, L, A, SUSP_EFFECT_STRESSLET | SUSP_EFFECT_ROTATION, V, W, S, &st);
  const double Y1 = 0.55 * L;
  assert_close(V[0], Y1, 1e-10);
  assert_close(V[1], 0.0, 1e-10);
  assert_close(V[2], 0.0, 1e-10);
  assert_close(W[0], 0.0, 1e-10);
  assert_close(W[1], 0.0, 1e-10);
  assert_close(W[2], -0.5, 1e-10);
  strain_of((const double[9]){0, 0.5, 0, 0.5, 0, 0, 0, 0, 0}, E);
  lattice_stresslet(L, E, Sref);
  assert_true(S[1] > 0.0);
  assert_true(fcm_test_rel_diff(S, Sref, 5) < 2e-6);
  /* Without the stresslet effect the constraint does not run and S is reported as zero. */
  solve_in_flow(ctx, L, A, SUSP_EFFECT_ROTATION, V, W, S, &st);
  assert_int_equal(st.reason, SUSP_SOLVER_NOT_RUN);
  assert_true(fcm_test_norm(S, 5) == 0.0);
  assert_close(W[2], -0.5, 1e-10);
  susp_ctx_destroy(&ctx);
}

/* A torqued sphere with the constraint on: the torque carries no strain, S stays zero. */
static void test_torque_with_constraint(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double L = 8.0, Ls[3] = {L, L, L};
  fcm_solver *s = fcm_test_solver(ctx, Ls, 1.0, 4.0, 1e-14);
  const double pos[3] = {1.3, 4.1, 6.2}, a = 1.0, F[3] = {0, 0, 0}, T[3] = {0.2, -1.0, 0.5};
  double V[3], W[3], S[5], M[11][11];
  const double r0[3] = {0, 0, 0};
  fcm_ref_matrix(Ls, 1.0, 1.0, 1.0, r0, M);
  const fcm_problem pb = {1,   pos, &a, F, T, NULL, SUSP_EFFECT_STRESSLET | SUSP_EFFECT_ROTATION,
                          NULL};
  susp_motion out = {V, W, S, {0}, NULL};
  assert_int_equal(fcm_solver_mobility(s, &pb, &out), 0);
  assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
  assert_true(fcm_test_norm(S, 5) < 1e-10);
  for (int k = 0; k < 3; k++)
    assert_rel_close(W[k], M[3 + k][3 + k] * T[k], 1e-8);
  fcm_solver_destroy(&s);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_strain_vs_lattice_sum),
      cmocka_unit_test(test_strain_dilute_limit),
      cmocka_unit_test(test_free_sphere_in_shear),
      cmocka_unit_test(test_torque_with_constraint),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof tests / sizeof tests[0]);
}
