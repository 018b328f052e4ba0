/* One FCM sphere between no-slip walls (fcm/channel.h, channel_fcm.c).
 *
 * References:
 * - wall treatment (exact by construction, see channel.h): the spread force density carries
 *   exactly the force F, a dipole exactly its first moment G and no net force, at contact
 *   (y = a) as in the centre;
 * - parallel motion midway between two walls, separation 2l: Faxen (1923), quoted by Happel &
 *   Brenner (1965) eq. 7-4.28: mu_par / mu_0 = 1 - 1.004 (a/l) + 0.418 (a/l)^3
 *   + 0.21 (a/l)^4 - 0.169 (a/l)^5;
 * - normal motion near one wall at distance h: Brenner (1961) exact series for the drag
 *   factor lambda (mu_perp / mu_0 = 1 / lambda);
 * - parallel motion near one wall: Faxen's single-wall series (Faxen 1923; Happel & Brenner
 *   1965 §7-4) mu_par / mu_0 = 1 - 9/16 s + 1/8 s^3 - 45/256 s^4 - 1/16 s^5, s = a/h, compared
 *   in tests/slow/test_channel_parallel_wall.c (far wall and images extrapolated away); here
 *   the H = 16a channel value that study starts from;
 * - the discrete mobility's symmetry (two spheres: M_12 against M_21^T), measured;
 * - centre plane of a Couette flow, rate gamma: Omega_x = gamma / 2 and
 *   S_yz = (20/3) pi mu a^3 E_yz = (10/3) pi mu a^3 gamma in an unbounded fluid (METHOD.md §1,
 *   the FCM exactness result); the wall effect is reported at H = 24 a and 40 a.
 * The FCM values are not those of a rigid sphere at O((a/h)^3): the tolerances are stated per
 * test, with the reason. mu_0 = 1 / (6 pi mu a). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "susp_test.h"

#include "channel.h"

/* Brenner (1961), Chem. Eng. Sci. 16, 242, eq. 2.19: drag factor of a sphere moving
 * normal to a plane wall, centre at distance h (alpha = acosh(h / a)). */
static double brenner_lambda(double h_over_a) {
  const double al = acosh(h_over_a);
  double s = 0.0;
  for (int n = 1; n < 200; n++) {
    const double num = 2.0 * sinh((2 * n + 1) * al) + (2 * n + 1) * sinh(2.0 * al);
    const double den = 4.0 * pow(sinh((n + 0.5) * al), 2) - pow((2 * n + 1) * sinh(al), 2);
    const double t = n * (n + 1.0) / ((2.0 * n - 1.0) * (2.0 * n + 3.0)) * (num / den - 1.0);
    s += t;
    if (fabs(t) < 1e-17 * fabs(s)) break;
  }
  return 4.0 / 3.0 * sinh(al) * s;
}

static double faxen_parallel_midway(double s) {
  return 1.0 - 1.004 * s + 0.418 * pow(s, 3) + 0.21 * pow(s, 4) - 0.169 * pow(s, 5);
}

typedef struct chan_case {
  double L[3];
  int n[3];
} chan_case;

static fcm_channel *make(susp_ctx *ctx, const chan_case *c, int zero_flux) {
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, c->L, &dom), 0);
  fcm_channel *ch = NULL;
  assert_int_equal(fcm_channel_create(ctx, &ch), 0);
  assert_int_equal(fcm_channel_setup(ch, &dom, 1.0, c->n, 0), 0);
  fcm_channel_set_zero_flux(ch, zero_flux);
  return ch;
}

/* Sum of the local grid force density weighted by h_x h_z w_j (and by (x_d - Y_d)). */
static void grid_moments(fcm_channel *ch, const double Y[3], double F[3], double M[9]) {
  int n[3], nxl, x0;
  double h[3];
  fcm_channel_sizes(ch, n, h);
  fcm_channel_slab(ch, &nxl, &x0);
  const double *g = fcm_channel_grid(ch), *y = fcm_channel_nodes(ch), *w = fcm_channel_weights(ch);
  for (int q = 0; q < 9; q++)
    M[q] = q < 3 ? (F[q] = 0.0) : 0.0;
  for (int i = 0; i < nxl; i++)
    for (int k = 0; k < n[2]; k++)
      for (int j = 0; j < n[1]; j++) {
        const double *p = g + fcm_channel_index(ch, i, j, k);
        const double wt = h[0] * h[2] * w[j];
        double r[3] = {(x0 + i) * h[0] - Y[0], y[j] - Y[1], k * h[2] - Y[2]};
        for (int d = 0; d < 3; d += 2) { /* minimum image in x and z */
          const double L = n[d] * h[d];
          r[d] -= L * round(r[d] / L);
        }
        for (int c = 0; c < 3; c++) {
          F[c] += wt * p[c];
          for (int d = 0; d < 3; d++)
            M[3 * c + d] += wt * p[c] * r[d];
        }
      }
  MPI_Allreduce(MPI_IN_PLACE, F, 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, M, 9, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
}

/* At contact and in the centre: sum f = F; a torque + stresslet dipole: sum f = 0 and
 * sum f_c r_d = -G_cd (int r_d G_ck d_k Delta = -G_cd). */
static void test_wall_renormalisation(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const chan_case c = {{8.0, 8.0, 8.0}, {24, 49, 24}};
  fcm_channel *ch = make(ctx, &c, 0);
  const double ys[3] = {1.0, 4.0, 7.0}, a = 1.0;
  for (int q = 0; q < 3; q++) {
    const double pos[3] = {3.1, ys[q], 5.3}, F[3] = {0.3, -1.0, 0.7};
    const double T[3] = {0.2, -0.5, 0.9}, S[5] = {0.4, -0.3, 0.25, -0.6, 0.35};
    double Fs[3], M[9];
    fcm_channel_zero(ch);
    assert_int_equal(fcm_channel_spread(ch, 1, pos, &a, F, NULL, NULL), 0);
    grid_moments(ch, pos, Fs, M);
    for (int k = 0; k < 3; k++)
      assert_close(Fs[k], F[k], 1e-12);
    fcm_channel_zero(ch);
    assert_int_equal(fcm_channel_spread(ch, 1, pos, &a, NULL, T, S), 0);
    grid_moments(ch, pos, Fs, M);
    const double G[9] = {S[0],        S[1] + 0.5 * T[2], S[2] - 0.5 * T[1], S[1] - 0.5 * T[2],
                         S[3],        S[4] + 0.5 * T[0], S[2] + 0.5 * T[1], S[4] - 0.5 * T[0],
                         -S[0] - S[3]};
    for (int k = 0; k < 3; k++)
      assert_close(Fs[k], 0.0, 1e-12);
    for (int k = 0; k < 9; k++)
      assert_close(M[k], -G[k], 1e-10);
  }
  fcm_channel_destroy(&ch);
  susp_ctx_destroy(&ctx);
}

/* 6 pi mu a V / F for a force along d at height y0 (zero-flux channel). */
static double mobility(const chan_case *c, double y0, int d) {
  susp_ctx *ctx = susp_test_ctx();
  fcm_channel *ch = make(ctx, c, 1);
  const double pos[3] = {1.07, y0, 2.31}, a = 1.0;
  double F[3] = {0, 0, 0}, V[3];
  F[d] = 1.0;
  assert_int_equal(fcm_channel_mobility(ch, NULL, 0.0, 1, pos, &a, F, NULL, NULL, V, NULL, NULL),
                   0);
  fcm_channel_destroy(&ch);
  susp_ctx_destroy(&ctx);
  return 6.0 * M_PI * V[d];
}

/* Midway between walls H = 8a apart (a/l = 1/4), parallel motion. The periodic images of
 * the slit's far field (a 2D source doublet, ~ 1/r^2) shift the mobility by C / L^2
 * (measured: the steps L = 32 -> 64 -> 96 are 0.00995 and 0.00184, the ratio of
 * 1/32^2 - 1/64^2 to 1/64^2 - 1/96^2), so L = 32 and 64 are Richardson-extrapolated.
 * Tolerance 0.5%: Faxen's series is a rigid-sphere result good to about that at a/l = 1/4
 * (its next terms), and FCM differs from a rigid sphere at O((a/l)^3). Grid h = a/3. */
static void test_mobility_midway_parallel(void **state) {
  (void)state;
  const chan_case c1 = {{32.0, 8.0, 32.0}, {96, 41, 96}}, c2 = {{64.0, 8.0, 64.0}, {192, 41, 192}};
  const double m1 = mobility(&c1, 4.0, 2), m2 = mobility(&c2, 4.0, 2);
  const double ext = m2 + (m2 - m1) / 3.0, ref = faxen_parallel_midway(0.25);
  print_message("midway parallel, H = 8a: L = 32a %.5f, 64a %.5f, L -> inf %.5f; Faxen %.5f "
                "(%+.2f%%)\n",
                m1, m2, ext, ref, 100.0 * (ext / ref - 1.0));
  assert_rel_close(ext, ref, 5e-3);
}

/* Normal motion near one wall (H = 16a, L = 64a = 4H: the normal far field decays
 * exponentially, L = 4H and 8H agree to 1e-6 at H = 8a). The far wall barely matters here
 * (H = 16a and 24a agree to 0.05% at h = 1.5a and 2a), so the reference is Brenner's single
 * wall. FCM is a regularised multipole, not a rigid sphere: it drifts from the exact drag as
 * the gap closes (no wall lubrication yet). Tolerances from that expectation, not tuned:
 * 3% at 3a, 6% at 2a. Reported only: h = 1.5a (FCM +21%, inside one radius of contact) and
 * h = 5a (-1%: there the far wall, 11a away, is no longer negligible against Brenner's
 * single wall, so the comparison does not test FCM). */
static void test_mobility_normal_near_wall(void **state) {
  (void)state;
  const chan_case c = {{64.0, 16.0, 64.0}, {192, 81, 192}};
  const double hs[4] = {1.5, 2.0, 3.0, 5.0}, tol[4] = {0.0, 0.06, 0.03, 0.0};
  for (int q = 0; q < 4; q++) {
    const double m = mobility(&c, hs[q], 1), ref = 1.0 / brenner_lambda(hs[q]);
    print_message("normal, h = %.1fa: FCM %.5f, Brenner %.5f (%+.2f%%)\n", hs[q], m, ref,
                  100.0 * (m / ref - 1.0));
    if (tol[q] > 0.0) assert_rel_close(m, ref, tol[q]);
  }
}

static double faxen_parallel_one_wall(double s) {
  return 1.0 - 9.0 / 16.0 * s + 0.125 * pow(s, 3) - 45.0 / 256.0 * pow(s, 4) - 0.0625 * pow(s, 5);
}

/* Parallel motion at h = 3a and 4a from one wall, H = 16a (short version of
 * tests/slow/test_channel_parallel_wall.c, which removes the far wall by H = 16a, 24a, 32a
 * and a C3/H^3 + C4/H^4 fit, checked at 48a, and compares with Faxen's single-wall series:
 * FCM +0.23% at 3a, +0.05% at 4a, asserted there at 1%). Here L = 32a, 64a (2H, 4H) are
 * extrapolated by L^-2 and checked against the slow test's H = 16a values (L = 4H, 6H):
 * 0.802236 (3a), 0.838987 (4a). The 2H/4H extrapolation is off by 7.5e-5 and 1.1e-4
 * (measured: at L = 2H the images are not yet in their 1/L^2 regime); asserted to 3e-4.
 * The far wall at H = 16a still lowers the mobility by 1.8% (3a) and 2.6% (4a) against the
 * one-wall limit, so Faxen is printed for orientation only. */
static void test_mobility_parallel_near_wall(void **state) {
  (void)state;
  const chan_case c1 = {{32.0, 16.0, 32.0}, {96, 81, 96}},
                  c2 = {{64.0, 16.0, 64.0}, {192, 81, 192}};
  const double hs[2] = {3.0, 4.0}, slow[2] = {0.802236, 0.838987};
  for (int q = 0; q < 2; q++) {
    const double m1 = mobility(&c1, hs[q], 2), m2 = mobility(&c2, hs[q], 2);
    const double ext = m2 + (m2 - m1) / 3.0, fax = faxen_parallel_one_wall(1.0 / hs[q]);
    print_message("parallel, h = %.0fa, H = 16a: L = 32a %.6f, 64a %.6f, L -> inf %.6f (slow "
                  "test %.6f); one-wall Faxen %.5f\n",
                  hs[q], m1, m2, ext, slow[q], fax);
    assert_close(ext, slow[q], 3e-4);
  }
}

/* Two spheres at different heights (H = 8a, L = 16a): the cross mobility M_12 (velocity of
 * 1 from a force on 2) against M_21^T. The Chebyshev discretisation is self-adjoint only up
 * to quadrature, so the asymmetry is measured: 5e-12 of the largest entry (the envelopes are
 * resolved, so Clenshaw-Curtis is nearly exact on the spread/interpolated products);
 * asserted below 1e-9. */
static void test_mobility_symmetry(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const chan_case c = {{16.0, 8.0, 16.0}, {48, 41, 48}};
  fcm_channel *ch = make(ctx, &c, 1);
  const double pos[6] = {3.1, 2.0, 4.2, 5.3, 5.1, 6.0}, a[2] = {1.0, 1.0};
  double M[6][6];
  for (int j = 0; j < 6; j++) {
    double F[6] = {0}, V[6];
    F[j] = 1.0;
    assert_int_equal(fcm_channel_mobility(ch, NULL, 0.0, 2, pos, a, F, NULL, NULL, V, NULL, NULL),
                     0);
    for (int i = 0; i < 6; i++)
      M[i][j] = V[i];
  }
  double asym = 0.0, mmax = 0.0;
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      asym = fmax(asym, fabs(M[i][j] - M[j][i]));
      mmax = fmax(mmax, fabs(M[i][j]));
    }
  print_message("two spheres: max |M - M^T| / max |M| = %.2e\n", asym / mmax);
  assert_true(asym < 1e-9 * mmax);
  fcm_channel_destroy(&ch);
  susp_ctx_destroy(&ctx);
}

/* Gauss elimination with partial pivoting, n <= 5 (test only). */
static void solve5(double A[5][5], double b[5]) {
  for (int k = 0; k < 5; k++) {
    int p = k;
    for (int r = k + 1; r < 5; r++)
      if (fabs(A[r][k]) > fabs(A[p][k])) p = r;
    for (int j = 0; j < 5; j++) {
      const double t = A[k][j];
      A[k][j] = A[p][j];
      A[p][j] = t;
    }
    const double t = b[k];
    b[k] = b[p];
    b[p] = t;
    for (int r = k + 1; r < 5; r++) {
      const double f = A[r][k] / A[k][k];
      for (int j = k; j < 5; j++)
        A[r][j] -= f * A[k][j];
      b[r] -= f * b[k];
    }
  }
  for (int k = 4; k >= 0; k--) {
    for (int j = k + 1; j < 5; j++)
      b[k] -= A[k][j] * b[j];
    b[k] /= A[k][k];
  }
}

/* Free sphere at the centre plane of a Couette flow u_z = gamma (y - H/2), gamma = 1: the
 * stresslet from the rigidity constraint <e(u)> = 0 (one sphere: the 5 x 5 mobility block
 * M_ES built from 5 unit-stresslet solves, then S = -M_ES^-1 E_0), the rotation rate
 * Omega_x = Omega_0 + M_WS S. Also measures the symmetry of the discrete block. */
static void couette_sphere(double H, int ny, double *W, double *Syz, double *asym) {
  susp_ctx *ctx = susp_test_ctx();
  const chan_case c = {{24.0, H, 24.0}, {72, ny, 72}};
  fcm_channel *ch = make(ctx, &c, 0);
  susp_flow fl = {0};
  fl.kind = SUSP_FLOW_COUETTE;
  fl.viscosity = 1.0;
  fl.shear_rate = 1.0;
  const double pos[3] = {5.07, 0.5 * H, 7.31}, a = 1.0;
  double E0[5], W0[3], K[5][5], Wk[5][3];
  assert_int_equal(fcm_channel_mobility(ch, &fl, 0.0, 1, pos, &a, NULL, NULL, NULL, NULL, W0, E0),
                   0);
  for (int k = 0; k < 5; k++) {
    double S[5] = {0, 0, 0, 0, 0}, E[5];
    S[k] = 1.0;
    assert_int_equal(fcm_channel_mobility(ch, NULL, 0.0, 1, pos, &a, NULL, NULL, S, NULL, Wk[k], E),
                     0);
    for (int r = 0; r < 5; r++)
      K[r][k] = E[r];
  }
  /* symmetry in the S:E pairing: with components (11,12,13,22,23) the Frobenius pairing
   * weights are P = diag-form; compare <S_i, K S_j> with <S_j, K S_i> */
  double pk[5][5];
  for (int i = 0; i < 5; i++)
    for (int j = 0; j < 5; j++) {
      const double *e = NULL;
      double col[5];
      for (int r = 0; r < 5; r++)
        col[r] = K[r][j];
      e = col;
      double Si[9] = {0};
      const int map[5][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}};
      double Ei[9] = {e[0], e[1], e[2], e[1], e[3], e[4], e[2], e[4], -e[0] - e[3]};
      Si[3 * map[i][0] + map[i][1]] = Si[3 * map[i][1] + map[i][0]] = 1.0;
      if (i == 0 || i == 3) Si[8] = -1.0;
      double sum = 0.0;
      for (int q = 0; q < 9; q++)
        sum += Si[q] * Ei[q];
      pk[i][j] = sum;
    }
  double am = 0.0, km = 0.0;
  for (int i = 0; i < 5; i++)
    for (int j = 0; j < 5; j++) {
      am = fmax(am, fabs(pk[i][j] - pk[j][i]));
      km = fmax(km, fabs(pk[i][j]));
    }
  *asym = am / km;
  double s[5];
  for (int r = 0; r < 5; r++)
    s[r] = -E0[r];
  solve5(K, s);
  *W = W0[0];
  for (int k = 0; k < 5; k++)
    *W += Wk[k][0] * s[k];
  *Syz = s[4];
  fcm_channel_destroy(&ch);
  susp_ctx_destroy(&ctx);
}

/* References: Omega_x -> gamma / 2 (seed eq. 2.1.10 with METHOD.md's factor 1/2) and
 * S_yz -> (10/3) pi mu a^3 gamma (METHOD.md §1) as H/a grows. The wall effect is a
 * measurement (reported: below 0.06% at both heights, i.e. at the level of the h = a/3
 * discretisation and the L = 24a periodic images, which this test does not separate).
 * Asserted: the stresslet's deviation shrinks from H = 24a to 40a, and the deviations stay
 * below 2% (S) and 0.5% (Omega) at 24a. Grid h = a/3, centre spacing in y about a/3. */
static void test_couette_centre_plane(void **state) {
  (void)state;
  const double Sref = 10.0 / 3.0 * M_PI;
  double W24, S24, a24, W40, S40, a40;
  couette_sphere(24.0, 113, &W24, &S24, &a24);
  couette_sphere(40.0, 189, &W40, &S40, &a40);
  print_message("Couette centre plane, H = 24a: Omega_x / gamma = %.6f (%+.3f%%), "
                "S_yz / S_inf = %.6f (%+.3f%%), M_ES asymmetry %.1e\n",
                W24, 100 * (W24 / 0.5 - 1), S24 / Sref, 100 * (S24 / Sref - 1), a24);
  print_message("Couette centre plane, H = 40a: Omega_x / gamma = %.6f (%+.3f%%), "
                "S_yz / S_inf = %.6f (%+.3f%%), M_ES asymmetry %.1e\n",
                W40, 100 * (W40 / 0.5 - 1), S40 / Sref, 100 * (S40 / Sref - 1), a40);
  assert_true(fabs(S40 / Sref - 1) < fabs(S24 / Sref - 1));
  assert_true(fabs(S24 / Sref - 1) < 0.02);
  assert_true(fabs(W24 / 0.5 - 1) < 0.005);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_wall_renormalisation),
      cmocka_unit_test(test_mobility_midway_parallel),
      cmocka_unit_test(test_mobility_normal_near_wall),
      cmocka_unit_test(test_mobility_parallel_near_wall),
      cmocka_unit_test(test_mobility_symmetry),
      cmocka_unit_test(test_couette_centre_plane),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
