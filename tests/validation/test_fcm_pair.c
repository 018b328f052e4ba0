/* Two spheres far apart in a periodic box.
 *
 * References:
 * - the exact lattice sum of the full 11 x 11 pair block (F, T, S -> V, Omega, E) for
 *   Gaussian envelopes (tests/support/fcm_reference.h);
 * - the unbounded-fluid FCM pair mobility of two Gaussians (Maxey & Patel 2001, closed form
 *   with error functions). In a periodic box the pair and self mobilities both shift by the
 *   same O(a/L) lattice term; the relative mobility M_11 - M_12 differs from the unbounded
 *   one by O(r^2 / L^3), checked by doubling L;
 * - Rotne-Prager-Yamakawa (Rotne & Prager 1969): the Gaussian pair mobility equals it at
 *   O(1/r) (Oseen) and differs at O(a^2/r^3) by (2/pi - 2/3) a^2 (I - 3 rr/r^2) / (8 pi mu r^3)
 *   (the Gaussians' second moment 2 sigma_M^2 = 2 a^2/pi against the sphere's 2 a^2/3),
 *   up to terms exp(-r^2 / (4 sigma_M^2)).
 * - Batchelor's far field for two rigid, torque-free, force-free-but-one spheres (Batchelor
 *   1976; Jeffrey & Onishi 1984 eqs. for the mobility functions with lambda = 1,
 *   rho = r / a, in units of 1 / (6 pi mu a)):
 *     x11a = 1 - 15 / (4 rho^4) + O(rho^-6),   y11a = 1 - 17 / (16 rho^6) + O(rho^-8),
 *     x12a = 3 / (2 rho) - 1 / rho^3 + 75 / (4 rho^7),   y12a = 3 / (4 rho) + 1 / (2 rho^3).
 *   Where FCM and rigid spheres agree and where they must differ: the O(1/rho) terms are
 *   Oseen's in both; the O(rho^-3) terms of x12a, y12a come from the envelopes' second
 *   moment (2 a^2 / pi for two Gaussians, 2 a^2 / 3 for spheres), so FCM's are
 *   x12a = 3 / (2 rho) - 3 / (pi rho^3), y12a = 3 / (4 rho) + 3 / (2 pi rho^3) (the Maxey-Patel
 *   closed form, test above). The rho^-4 term of x11a is the reflection from the stresslet
 *   the force-free sphere takes up in the Oseen strain; it needs only the point stresslet
 *   strength (20/3) pi mu a^3 E, which FCM's dipole envelope reproduces exactly (METHOD.md
 *   §1), so FCM and rigid spheres agree there (checked to 3%: -3.73 measured); from rho^-6 on
 *   the finite size of the envelopes (Faxen-type a^2 Laplacian terms, with Gaussian rather
 *   than sphere moments) enters x11a and y11a, and from rho^-9 x12a (its 75/4 rho^-7 term is
 *   the second point-stresslet reflection), so agreement is claimed only at the orders above;
 *   FCM's own rho^-6 coefficient of x11a is printed (about +11).
 */
#include <math.h>

#include "fcm_reference.h"
#include "susp_test.h"
#include "fcm_testing.h"

/* Columns col0..col1-1 of the pair block from the solver: unit load on particle 2, response
 * on particle 1. */
static void solver_pair_block(fcm_solver *s, const double pos[6], int col0, int col1,
                              double M[11][11]) {
  const double rad[2] = {1.0, 1.0};
  for (int col = col0; col < col1; col++) {
    double F[6] = {0}, T[6] = {0}, S[10] = {0}, V[6], W[6], E[10];
    if (col < 3)
      F[3 + col] = 1.0;
    else if (col < 6)
      T[3 + col - 3] = 1.0;
    else
      S[5 + col - 6] = 1.0;
    assert_int_equal(fcm_solver_apply(s, 2, pos, rad, F, T, S, V, W, E), 0);
    for (int r = 0; r < 3; r++) {
      M[r][col] = V[r];
      M[3 + r][col] = W[r];
    }
    for (int r = 0; r < 5; r++)
      M[6 + r][col] = E[r];
  }
}

static void test_pair_vs_lattice_sum(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double L = 16.0, Ls[3] = {L, L, L};
  fcm_solver *s = fcm_test_solver(ctx, Ls, 1.0, 4.0, 1e-14);
  const double pos[6] = {4.1, 5.3, 7.7, 4.1 + 2.6, 5.3 - 1.9, 7.7 + 2.2};
  const double r12[3] = {pos[0] - pos[3], pos[1] - pos[4], pos[2] - pos[5]};
  double M[11][11], R[11][11];
  solver_pair_block(s, pos, 0, 11, M);
  fcm_ref_matrix(Ls, 1.0, 1.0, 1.0, r12, R);
  double maxerr = 0.0, maxref = 0.0;
  for (int r = 0; r < 11; r++)
    for (int c = 0; c < 11; c++) {
      maxerr = fmax(maxerr, fabs(M[r][c] - R[r][c]));
      maxref = fmax(maxref, fabs(R[r][c]));
    }
  print_message("pair block at |r| = %.3f, L = %.0f: max |M - lattice| / max |lattice| = %.2e\n",
                sqrt(r12[0] * r12[0] + r12[1] * r12[1] + r12[2] * r12[2]), L, maxerr / maxref);
  assert_true(maxerr < 1e-8 * maxref);
  fcm_solver_destroy(&s);
  susp_ctx_destroy(&ctx);
}

/* |(M11 - M12)_periodic - (M11 - M12)_unbounded| / |(.)_unbounded| from the lattice sums. */
static double relative_mobility_error(double L, const double r[3]) {
  const double Ls[3] = {L, L, L}, r0[3] = {0, 0, 0};
  double Mself[11][11], Mpair[11][11], Minf[9], d = 0.0, n = 0.0;
  fcm_ref_columns(Ls, 1.0, 1.0, 1.0, r0, 0, 3, Mself);
  fcm_ref_columns(Ls, 1.0, 1.0, 1.0, r, 0, 3, Mpair);
  fcm_ref_pair_unbounded(1.0, 1.0, r, Minf);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      const double per = Mself[i][j] - Mpair[i][j];
      const double inf = (i == j) / (6.0 * M_PI) - Minf[3 * i + j];
      d += (per - inf) * (per - inf);
      n += inf * inf;
    }
  return sqrt(d / n);
}

static void test_pair_vs_maxey_patel(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  /* The solver reproduces the lattice sum (test above); here the lattice sum is compared
   * with the unbounded closed form as the box grows. First the solver at L = 12 directly. */
  const double r[3] = {3.0, -2.0, 1.5};
  const double L0 = 12.0, Ls[3] = {L0, L0, L0};
  fcm_solver *s = fcm_test_solver(ctx, Ls, 1.0, 4.0, 1e-14);
  const double pos[6] = {5.0 + r[0], 6.0 + r[1], 4.0 + r[2], 5.0, 6.0, 4.0}, rad[2] = {1, 1};
  double Minf[9], d = 0.0, nrm = 0.0;
  fcm_ref_pair_unbounded(1.0, 1.0, r, Minf);
  for (int j = 0; j < 3; j++) { /* unit force on particle 2: V_2 = self, V_1 = pair */
    double F[6] = {0}, V[6];
    F[3 + j] = 1.0;
    assert_int_equal(fcm_solver_apply(s, 2, pos, rad, F, NULL, NULL, V, NULL, NULL), 0);
    for (int i = 0; i < 3; i++) {
      const double inf = (i == j) / (6.0 * M_PI) - Minf[3 * i + j];
      d += (V[3 + i] - V[i] - inf) * (V[3 + i] - V[i] - inf);
      nrm += inf * inf;
    }
  }
  fcm_solver_destroy(&s);
  const double esolver = sqrt(d / nrm);
  double e[3];
  const double Lv[3] = {12.0, 24.0, 48.0};
  for (int t = 0; t < 3; t++) {
    e[t] = relative_mobility_error(Lv[t], r);
    print_message("L = %4.0f: relative pair mobility vs Maxey-Patel unbounded: rel diff %.3e, "
                  "x (L/|r|)^3 = %.4f\n",
                  Lv[t], e[t], e[t] * pow(Lv[t] / sqrt(15.25), 3));
  }
  print_message("solver at L = 12: relative mobility vs Maxey-Patel rel diff %.6e (lattice "
                "sum %.6e)\n",
                esolver, e[0]);
  assert_close(esolver, e[0], 1e-8);
  for (int t = 1; t < 3; t++)
    assert_true(e[t - 1] / e[t] > 7.0 && e[t - 1] / e[t] < 9.0);
  assert_true(e[2] < 1e-3);
  susp_ctx_destroy(&ctx);
}

static void test_maxey_patel_vs_rpy(void **state) {
  (void)state;
  const double dir[3] = {0.6, -0.48, 0.64}; /* unit vector */
  for (int t = 0; t < 4; t++) {
    const double rr = 6.0 + 4.0 * t, r[3] = {rr * dir[0], rr * dir[1], rr * dir[2]};
    double G[9], R[9], maxd = 0.0, maxo = 0.0, maxp = 0.0;
    fcm_ref_pair_unbounded(1.0, 1.0, r, G);
    fcm_ref_pair_rpy(1.0, 1.0, r, R);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        const double oseen = ((i == j) + dir[i] * dir[j]) / (8.0 * M_PI * rr);
        const double pred = (2.0 / M_PI - 2.0 / 3.0) * ((i == j) - 3.0 * dir[i] * dir[j]) /
                            (8.0 * M_PI * rr * rr * rr);
        maxd = fmax(maxd, fabs(G[3 * i + j] - R[3 * i + j] - pred));
        maxo = fmax(maxo, fabs(G[3 * i + j] - oseen));
        maxp = fmax(maxp, fabs(pred));
      }
    print_message("r = %4.1f a: |M_FCM - M_RPY - predicted O(r^-3)| = %.2e, |M_FCM - Oseen| = "
                  "%.2e, |predicted| = %.2e\n",
                  rr, maxd, maxo, maxp);
    assert_true(maxd < 1e-12);
    /* Oseen agreement at leading order: the remainder is O(a^2 / r^3). */
    assert_true(maxo * rr * rr * rr < 0.1);
  }
}

/* The stresslet part of the far-field mobility functions: FCM with the rigidity constraint
 * minus FCM without it, for a unit force on sphere 2 only, isolates the reflection terms.
 * Batchelor: Delta x11a = -15 / (4 rho^4) + O(rho^-6), Delta y11a = O(rho^-6).
 * The periodic box adds a relative O((r / L)^3) error (the backflow that balances the net
 * force, a uniform force density -F / L^3, strains sphere 1 by ~F r / (mu L^3) against Oseen's
 * F / (mu r^2)); measured: 12% at rho = 5, L = 24, and it scales as L^-3. It is removed by
 * Richardson extrapolation from L = 36 and 48; the O(rho^-6) term is then removed by fitting
 * A + d / rho^2 to rho = 5 and 7, and A is Batchelor's -15/4. */
static void stresslet_part(double L, double rho, int dir, double *d11, double *d12) {
  susp_ctx *ctx = susp_test_ctx();
  const double Ls[3] = {L, L, L};
  fcm_params p;
  fcm_params_default(&p);
  p.fft_measure = 0;
  p.stresslet_tol = 1e-10;
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, Ls, &dom), 0);
  fcm_solver *s = NULL;
  assert_int_equal(fcm_solver_create(ctx, &s), 0);
  assert_int_equal(fcm_solver_setup(s, &p, &dom, 1.0, 1.0), 0);
  const double c[3] = {5.0, 5.0, 5.0}, rad[2] = {1.0, 1.0};
  const double pos[6] = {c[0], c[1], c[2], c[0] + rho, c[1], c[2]};
  double F[6] = {0}, T[6] = {0}, V[6], W[6], S[10], V0[6];
  F[3 + dir] = 1.0;
  const fcm_problem pb = {2,   pos, rad, F, T, NULL, SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET,
                          NULL};
  susp_motion out = {V, W, S, {0}, NULL};
  assert_int_equal(fcm_solver_mobility(s, &pb, &out), 0);
  assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
  assert_int_equal(fcm_solver_apply(s, 2, pos, rad, F, NULL, NULL, V0, NULL, NULL), 0);
  *d11 = 6.0 * M_PI * (V[3 + dir] - V0[3 + dir]);
  *d12 = 6.0 * M_PI * (V[dir] - V0[dir]);
  fcm_solver_destroy(&s);
  susp_ctx_destroy(&ctx);
}

static void test_far_field_batchelor(void **state) {
  (void)state;
  const double Lv[2] = {36.0, 48.0}, rhos[2] = {5.0, 7.0};
  const double w0 = pow(Lv[0], 3), w1 = pow(Lv[1], 3);
  double x11[2], y11[2];
  for (int t = 0; t < 2; t++) {
    const double rho = rhos[t];
    double dx11[2], dx12[2], dy11[2], dy12[2];
    for (int l = 0; l < 2; l++) {
      stresslet_part(Lv[l], rho, 0, &dx11[l], &dx12[l]);
      stresslet_part(Lv[l], rho, 1, &dy11[l], &dy12[l]);
    }
    /* v(L) = v_inf + c / L^3 */
    x11[t] = (dx11[1] * w1 - dx11[0] * w0) / (w1 - w0) * pow(rho, 4);
    y11[t] = (dy11[1] * w1 - dy11[0] * w0) / (w1 - w0) * pow(rho, 4);
    const double x12 = (dx12[1] * w1 - dx12[0] * w0) / (w1 - w0) * pow(rho, 7);
    print_message("rho = %.0f: Delta x11a rho^4 = %.4f (L = 36), %.4f (L = 48), %.4f "
                  "(extrapolated); Delta y11a rho^4 = %.4f; Delta x12a rho^7 = %.2f "
                  "(Batchelor 75/4 = 18.75 with finite-size terms O(rho^-2))\n",
                  rho, dx11[0] * pow(rho, 4), dx11[1] * pow(rho, 4), x11[t], y11[t], x12);
  }
  /* A + d / rho^2 through both points */
  const double r0 = rhos[0] * rhos[0], r1 = rhos[1] * rhos[1];
  const double A = (x11[1] * r1 - x11[0] * r0) / (r1 - r0), d = (x11[0] - A) * r0;
  print_message("x11a: rho^-4 coefficient %.4f (Batchelor -15/4), FCM rho^-6 coefficient "
                "%.2f\n",
                A, d);
  assert_rel_close(A, -15.0 / 4.0, 0.03);
  /* y11a has no rho^-4 term: what is left is O(rho^-2) after scaling by rho^4 */
  for (int t = 0; t < 2; t++)
    assert_true(fabs(y11[t]) < 0.02 * 15.0 / 4.0);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_pair_vs_lattice_sum),
      cmocka_unit_test(test_pair_vs_maxey_patel),
      cmocka_unit_test(test_maxey_patel_vs_rpy),
      cmocka_unit_test(test_far_field_batchelor),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof tests / sizeof tests[0]);
}
