/* One FCM sphere moving parallel to ONE plane wall (fcm/channel.h), far wall and periodic
 * images removed by extrapolation. Long version of test_channel_sphere.c's
 * test_mobility_parallel_near_wall (docs/fcm_channel.md, table "parallel near one wall").
 *
 * Set-up: a = 1, centre at height h above the wall y = 0, channel height H, periodic box
 * L x L in x, z, zero-flux mode (an isolated sphere in an unbounded slit), grid h = a/3,
 * N_y = the backend's default rule (centre spacing <= a/3): H = 16a, 24a, 32a -> 81, 115, 153
 * (resolution checked: 4 points per radius or N_y = 121 at H = 16a change nothing in the
 * 6th digit).
 * - Periodic images: the slit's far field of a parallel force is a 2D source doublet
 *   (~ 1/r^2), so the images shift the mobility by C(H, h) / L^2. Measured at H = 16a,
 *   h = 3a: the steps L = 32 -> 64 -> 96 -> 128 divided by the 1/L^2 steps are 10.07, 10.32,
 *   10.34 (asymptotic from L = 4H); L = 4H and 6H are Richardson-extrapolated (L = 4H/6H
 *   and 6H/8H agree to 2e-6).
 * - Far wall: its reflection of the near-wall disturbance is smooth at the near wall and
 *   vanishes on it, so at height h it is O(a h^2 / H^3) (the near-wall Stokeslet + image
 *   far field ~ F h / r^2 reaches the far wall as F h / H^2; back at height h it carries a
 *   factor h / H). Model mu(H) = mu_inf - C3 / H^3 - C4 / H^4 through H = 16a, 24a, 32a.
 *   Checked at H = 48a, h = 3a (L = 4H = 192a plus the extrapolated image shift 6e-5):
 *   measured 0.81586, predicted 0.81590. A mu_inf - C2/H^2 - C3/H^3 fit predicts 0.81605
 *   there (worse), and moves mu_inf by 0.06%; that spread is the extrapolation's error
 *   bar (well below the tolerance).
 * Two quantities per position:
 * - torque-free translational mobility mu_par / mu_0 (force only; FCM's sphere rotates
 *   freely), against Faxen's single-wall series (Faxen 1923; Happel & Brenner 1965 §7-4):
 *   mu_par / mu_0 = 1 - 9/16 s + 1/8 s^3 - 45/256 s^4 - 1/16 s^5, s = a / h. The series is a
 *   method-of-reflections result to O(s^5); the torque-free and the non-rotating sphere differ
 *   only at O(s^8) (force-rotation coupling O(s^4) squared), so it serves for both.
 * - F*_t: the drag factor of a sphere translating without rotating, F = -6 pi mu a U F*_t
 *   (Goldman, Cox & Brenner 1967, Chem. Eng. Sci. 22, 637, Table 1 notation; O'Neill 1964,
 *   Mathematika 11, 67), from the FCM 2 x 2 mobility block (U_z, Omega_x) x (F_z, T_x):
 *   F*_t = 1 / (6 pi (M_UF - M_UT M_WF / M_WT)).
 * Tolerances: 1% at h = 3a and 4a for mu_par against Faxen: FCM is a regularised multipole,
 * not a rigid sphere; its wall reflection differs at O((a/h)^3) (the normal-motion case,
 * whose wall coefficient 9/8 is twice the parallel 9/16, is +0.55% from Brenner's exact
 * result at 3a), plus the series' truncation error at O(s^6). h = 2.3524a and 1.5431a
 * (cosh alpha = 1.5431, 2.3524: the bispherical positions alpha = 1, 1.5 tabulated by GCB
 * 1967) are reported, not asserted: inside about one radius of the wall FCM is expected to
 * drift (no wall lubrication yet). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "susp_test.h"

#include "channel.h"

static double faxen_parallel_one_wall(double s) {
  return 1.0 - 9.0 / 16.0 * s + 0.125 * pow(s, 3) - 45.0 / 256.0 * pow(s, 4) - 0.0625 * pow(s, 5);
}

enum { NPOS = 4, NH = 3 };
static const double hs[NPOS] = {1.5431, 2.3524, 3.0, 4.0};

/* mu [NPOS] = 6 pi mu a U_z / F_z (torque free), ft [NPOS] = F*_t (rotation held fixed). */
static void measure(double H, double L, int ny, double *mu, double *ft) {
  susp_ctx *ctx = susp_test_ctx();
  const double Ls[3] = {L, H, L};
  const int n[3] = {(int)lround(3.0 * L), ny, (int)lround(3.0 * L)};
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, Ls, &dom), 0);
  fcm_channel *ch = NULL;
  assert_int_equal(fcm_channel_create(ctx, &ch), 0);
  assert_int_equal(fcm_channel_setup(ch, &dom, 1.0, n, 0), 0);
  fcm_channel_set_zero_flux(ch, 1);
  for (int q = 0; q < NPOS; q++) {
    const double pos[3] = {1.07, hs[q], 2.31}, a = 1.0, F[3] = {0, 0, 1}, T[3] = {1, 0, 0};
    double V[3], W[3];
    assert_int_equal(fcm_channel_mobility(ch, NULL, 0.0, 1, pos, &a, F, NULL, NULL, V, W, NULL), 0);
    const double muf = V[2], wf = W[0];
    assert_int_equal(fcm_channel_mobility(ch, NULL, 0.0, 1, pos, &a, NULL, T, NULL, V, W, NULL), 0);
    mu[q] = 6.0 * M_PI * muf;
    ft[q] = 1.0 / (6.0 * M_PI * (muf - V[2] * wf / W[0]));
  }
  fcm_channel_destroy(&ch);
  susp_ctx_destroy(&ctx);
}

/* x [3] solving A x = b for the model b = x0 - x1 / H^3 - x2 / H^4 at three heights. */
static double far_wall_fit(const double H[NH], const double b[NH]) {
  double A[NH][NH + 1];
  for (int i = 0; i < NH; i++) {
    A[i][0] = 1.0;
    A[i][1] = -pow(H[i], -3);
    A[i][2] = -pow(H[i], -4);
    A[i][3] = b[i];
  }
  for (int k = 0; k < NH; k++)
    for (int r = k + 1; r < NH; r++) {
      const double f = A[r][k] / A[k][k];
      for (int j = k; j <= NH; j++)
        A[r][j] -= f * A[k][j];
    }
  double x[NH];
  for (int k = NH - 1; k >= 0; k--) {
    x[k] = A[k][NH];
    for (int j = k + 1; j < NH; j++)
      x[k] -= A[k][j] * x[j];
    x[k] /= A[k][k];
  }
  return x[0];
}

static void test_parallel_one_wall(void **state) {
  (void)state;
  const double H[NH] = {16.0, 24.0, 32.0};
  const int ny[NH] = {81, 115, 153};
  double mu[NH][NPOS], ft[NH][NPOS];
  for (int i = 0; i < NH; i++) {
    double m4[NPOS], f4[NPOS], m6[NPOS], f6[NPOS];
    measure(H[i], 4.0 * H[i], ny[i], m4, f4);
    measure(H[i], 6.0 * H[i], ny[i], m6, f6);
    for (int q = 0; q < NPOS; q++) { /* L^-2: x_inf = x6 + (x6 - x4) 16 / (36 - 16) */
      mu[i][q] = m6[q] + 0.8 * (m6[q] - m4[q]);
      ft[i][q] = f6[q] + 0.8 * (f6[q] - f4[q]);
      print_message("H = %2.0fa, h = %.4fa: L = 4H %.6f, 6H %.6f, L -> inf %.6f; F*_t %.6f\n", H[i],
                    hs[q], m4[q], m6[q], mu[i][q], ft[i][q]);
    }
  }
  for (int q = 0; q < NPOS; q++) {
    double bm[NH], bf[NH];
    for (int i = 0; i < NH; i++) {
      bm[i] = mu[i][q];
      bf[i] = ft[i][q];
    }
    const double m = far_wall_fit(H, bm), f = far_wall_fit(H, bf);
    const double ref = faxen_parallel_one_wall(1.0 / hs[q]);
    print_message("one wall, h = %.4fa: mu_par/mu_0 %.5f (Faxen %.5f, %+.2f%%), F*_t %.5f "
                  "(1/Faxen %.5f)\n",
                  hs[q], m, ref, 100.0 * (m / ref - 1.0), f, 1.0 / ref);
    if (hs[q] >= 3.0) assert_rel_close(m, ref, 0.01);
  }
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_parallel_one_wall),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
