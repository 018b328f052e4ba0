/* Chebyshev building blocks for the channel solver: derivative recurrence, Clenshaw-Curtis
 * weights and the O(N) Helmholtz solver by the Chebyshev integration method
 * (Greengard 1991, SIAM J. Numer. Anal. 28, 1071; the tau form of Coutsias, Hagstrom &
 * Torres 1996, Math. Comp. 65, 611). */
#include <math.h>

#include "channel.h"

/* Coefficient of a_j in (B a)_m, B = indefinite integration with (B a)_0 = 0:
 * (B a)_m = (c_{m-1} a_{m-1} - a_{m+1}) / (2 m), c_0 = 2, c_m = 1 (m >= 1). */
static double coef_b(int m, int j) {
  if (m < 1) return 0.0;
  if (j == m - 1) return (m == 1 ? 2.0 : 1.0) / (2.0 * m);
  if (j == m + 1) return -1.0 / (2.0 * m);
  return 0.0;
}

/* Coefficient of a_j in (B^2 a)_n: (B b)_n with b = B a, whose b_0 = 0. */
static double coef_b2(int n, int j) {
  if (n < 1) return 0.0;
  return (coef_b(n - 1, j) - coef_b(n + 1, j)) / (2.0 * n);
}

/* The factored operator of one parity p: K = (N - 2 - p) / 2 + 1 tau rows (n = 2k + p <= N - 2)
 * and K + 1 output coefficients (n <= N). Layout in the plan, per parity, 8 K + 4 doubles:
 * sub, minv, cp [K]: the tridiagonal rows' sub-diagonal, inverse pivots and the Thomas
 * superdiagonal ratios; yv [K]: the solution for the right-hand side lam e_0 (the coupling to
 * the integration constant c_p); s [K]: the boundary functional sum_n (B^2 x)_n = s . x;
 * lo, di, hi [K + 1]: the bands of u = B^2 x (coefficients of x_{k-1}, x_k, x_{k+1}); then
 * s . yv. */
typedef struct {
  int K;
  double *sub, *minv, *cp, *yv, *s, *lo, *di, *hi, *sy;
} helm_parity_plan;

static int parity_rows(int N, int p) {
  return (N - 2 - p) / 2 + 1;
}

static helm_parity_plan parity_plan(int N, int p, const double *plan) {
  double *q = (double *)plan;
  if (p == 1) q += 8 * parity_rows(N, 0) + 4;
  const int K = parity_rows(N, p);
  helm_parity_plan h = {K,         q + 0,     q + K,         q + 2 * K,     q + 3 * K,
                        q + 4 * K, q + 5 * K, q + 6 * K + 1, q + 7 * K + 2, q + 8 * K + 3};
  return h;
}

/* u = B^2 x for the parity's K + 1 output coefficients u_{2k+p}. */
static void apply_b2(const helm_parity_plan *h, int p, const double *x, double *u) {
  const int K = h->K;
  for (int k = 0; k <= K; k++) {
    double v = k < K ? h->di[k] * x[k] : 0.0;
    if (k > 0) v += h->lo[k] * x[k - 1];
    if (k + 1 < K) v += h->hi[k] * x[k + 1];
    u[2 * k + p] = v;
  }
}

/* Forward and back substitution with the cached pivots (the Thomas algorithm; the systems are
 * diagonally dominant: row n has |diag| = 1 + lam / (2 (n^2 - 1)), which exceeds the sum of
 * the off-diagonal moduli by 1 for n >= 3, and rows 0..2 are lower triangular or dominant
 * too, so no pivoting is needed). */
static void thomas_solve(const helm_parity_plan *h, double *x) {
  const int K = h->K;
  x[0] *= h->minv[0];
  for (int k = 1; k < K; k++)
    x[k] = (x[k] - h->sub[k] * x[k - 1]) * h->minv[k];
  for (int k = K - 2; k >= 0; k--)
    x[k] -= h->cp[k] * x[k + 1];
}

/* thomas_solve of two right-hand sides per parity at once, x[p][0], x[p][1] with the plan
 * h[p] (K_0 = K_1 or K_1 + 1): the same operations on each, so the same results; the four
 * recurrences interleave, so their latencies overlap (each one is serial). */
static void thomas_solve4(const helm_parity_plan h[2], double *const x[2][2]) {
  const int K0 = h[0].K, K1 = h[1].K;
  for (int p = 0; p < 2; p++)
    for (int r = 0; r < 2; r++)
      x[p][r][0] *= h[p].minv[0];
  for (int k = 1; k < K0; k++)
    for (int p = 0; p < 2; p++) {
      if (k >= h[p].K) continue;
      const double sub = h[p].sub[k], mi = h[p].minv[k];
      for (int r = 0; r < 2; r++)
        x[p][r][k] = (x[p][r][k] - sub * x[p][r][k - 1]) * mi;
    }
  for (int k = (K0 > K1 ? K0 : K1) - 2; k >= 0; k--)
    for (int p = 0; p < 2; p++) {
      if (k > h[p].K - 2) continue;
      const double cp = h[p].cp[k];
      for (int r = 0; r < 2; r++)
        x[p][r][k] -= cp * x[p][r][k + 1];
    }
}

/* One parity p. Unknowns: a_n (n = p, p+2, ... <= M = N-2), the coefficients of u'', and the
 * integration constant c_p; u = B^2 a + c_0 T_0 + c_1 T_1. Rows n <= M: a_n - lam (B^2 a)_n -
 * lam c_p delta_{np} = f_n (the tau equations); one boundary row: sum_{n = p mod 2} (B^2 a)_n
 * + c_p = g (the even or odd part of u(+-1)). With a = x + c_p y, T x = f, T y = lam e_0, the
 * boundary row gives c_p. The factor depends on lam only: one per Fourier mode. */
static void factor_parity(int N, int p, double lam, double *plan, int bands) {
  const helm_parity_plan h = parity_plan(N, p, plan);
  const int K = h.K;
  if (bands) { /* lam-independent: kept by fcm_cheb_helm_refactor */
    for (int k = 0; k <= K; k++) {
      const int n = 2 * k + p;
      h.lo[k] = coef_b2(n, n - 2);
      h.di[k] = coef_b2(n, n);
      h.hi[k] = coef_b2(n, n + 2);
    }
    for (int k = 0; k < K; k++) /* s_k: the B^2 coefficients of x_k over the rows k-1, k, k+1 */
      h.s[k] = h.lo[k + 1] + h.di[k] + (k > 0 ? h.hi[k - 1] : 0.0);
  }
  double prev_cp = 0.0;
  for (int k = 0; k < K; k++) {
    h.sub[k] = -lam * h.lo[k];
    const double m = 1.0 - lam * h.di[k] - (k > 0 ? h.sub[k] * prev_cp : 0.0);
    h.minv[k] = 1.0 / m;
    h.cp[k] = prev_cp = k < K - 1 ? -lam * h.hi[k] / m : 0.0;
    h.yv[k] = k == 0 ? lam : 0.0;
  }
  thomas_solve(&h, h.yv);
  double sy = 0.0;
  for (int k = 0; k < K; k++)
    sy += h.s[k] * h.yv[k];
  *h.sy = sy;
}

/* The boundary row's c_p, x += c_p yv, and u = B^2 x + c_p T_p, once x = T^-1 f. */
static void finish_parity(const helm_parity_plan *h, int p, double g, double *x, double *u) {
  double sx = 0.0;
  for (int k = 0; k < h->K; k++)
    sx += h->s[k] * x[k];
  const double c = (g - sx) / (1.0 + *h->sy);
  for (int k = 0; k < h->K; k++)
    x[k] += c * h->yv[k];
  apply_b2(h, p, x, u);
  u[p] += c;
}

static void solve_parity(int N, int p, const double *plan, const double *f, double g, double *u,
                         double *x) {
  const helm_parity_plan h = parity_plan(N, p, plan);
  for (int k = 0; k < h.K; k++)
    x[k] = f[2 * k + p];
  thomas_solve(&h, x);
  finish_parity(&h, p, g, x, u);
}

/* Both parities of two right-hand sides f0, f1 (boundary values g0, g1 = {top, bottom});
 * x: [2 K_0 + 2 K_1] <= [2 N] scratch. */
static void solve_pairs(int N, const double *plan, const double *f0, const double *f1,
                        const double g0[2], const double g1[2], double *u0, double *u1, double *x) {
  const helm_parity_plan h[2] = {parity_plan(N, 0, plan), parity_plan(N, 1, plan)};
  double *const xs[2][2] = {{x, x + h[0].K}, {x + 2 * h[0].K, x + 2 * h[0].K + h[1].K}};
  for (int p = 0; p < 2; p++)
    for (int k = 0; k < h[p].K; k++) {
      xs[p][0][k] = f0[2 * k + p];
      xs[p][1][k] = f1[2 * k + p];
    }
  thomas_solve4(h, xs);
  for (int p = 0; p < 2; p++) {
    /* the boundary rows: even part (top + bottom) / 2, odd part (top - bottom) / 2 */
    const double b0 = p == 0 ? g0[0] + g0[1] : g0[0] - g0[1];
    const double b1 = p == 0 ? g1[0] + g1[1] : g1[0] - g1[1];
    finish_parity(&h[p], p, 0.5 * b0, xs[p][0], u0);
    finish_parity(&h[p], p, 0.5 * b1, xs[p][1], u1);
  }
}

void fcm_cheb_helm_factor(int N, double lam, double *plan) {
  factor_parity(N, 0, lam, plan, 1);
  factor_parity(N, 1, lam, plan, 1);
}

void fcm_cheb_helm_refactor(int N, double lam, double *plan) {
  factor_parity(N, 0, lam, plan, 0);
  factor_parity(N, 1, lam, plan, 0);
}

void fcm_cheb_helm_solve(int N, const double *plan, const double *f, double g_top, double g_bottom,
                         double *u, double *work) {
  solve_parity(N, 0, plan, f, 0.5 * (g_top + g_bottom), u, work);
  solve_parity(N, 1, plan, f, 0.5 * (g_top - g_bottom), u, work);
}

void fcm_cheb_helm_solve2(int N, const double *plan, const double *f0, const double *f1,
                          const double g0[2], const double g1[2], double *u0, double *u1,
                          double *work) {
  solve_pairs(N, plan, f0, f1, g0, g1, u0, u1, work);
}

void fcm_cheb_helmholtz(int N, double lam, const double *f, double g_top, double g_bottom,
                        double *u, double *work) {
  fcm_cheb_helm_factor(N, lam, work);
  fcm_cheb_helm_solve(N, work, f, g_top, g_bottom, u, work + FCM_CHEB_HELM_PLAN(N));
}

/* c_{k-1} b_{k-1} = b_{k+1} + 2 k a_k (Canuto et al. 2006, eq. 2.4.22). */
void fcm_cheb_derivative(int N, const double *a, double *b) {
  b[N] = 0.0;
  if (N >= 1) b[N - 1] = 2.0 * N * a[N];
  for (int k = N - 1; k >= 1; k--)
    b[k - 1] = (k + 1 <= N ? b[k + 1] : 0.0) + 2.0 * k * a[k];
  b[0] *= 0.5;
}

/* w_j = (c_j / N) [1 - sum_{k=1}^{N/2} b_k cos(2 pi k j / N) / (4 k^2 - 1)], c_j = 1 at the
 * ends and 2 inside, b_k = 1 for k = N/2, 2 otherwise (Waldvogel 2006, BIT 46, 195). */
void fcm_cheb_cc_weights(int N, double *w) {
  for (int j = 0; j <= N; j++) {
    double s = 0.0;
    for (int k = 1; 2 * k <= N; k++) {
      const double bk = (2 * k == N) ? 1.0 : 2.0;
      s += bk * cos(2.0 * M_PI * k * j / N) / (4.0 * k * k - 1.0);
    }
    w[j] = ((j == 0 || j == N) ? 1.0 : 2.0) / N * (1.0 - s);
  }
}
