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

/* (B^2 a)_n for the parity-p entries of a (stored compactly: a[k] = a_{2k+p}, k < K). */
static double b2_row(int n, int p, int K, const double *a) {
  double s = 0.0;
  for (int j = n - 2; j <= n + 2; j += 2) {
    const int k = (j - p) / 2;
    if (j < 0 || k >= K) continue;
    s += coef_b2(n, j) * a[k];
  }
  return s;
}

/* Thomas algorithm for two right-hand sides; the systems are diagonally dominant (row n:
 * |diag| = 1 + lam / (2 (n^2 - 1)) exceeds the sum of the off-diagonal moduli by 1 for
 * n >= 3, and rows 0..2 are lower triangular or dominant too), so no pivoting is needed. */
static void thomas2(int K, const double *sub, const double *dia, const double *sup, double *x,
                    double *y, double *cp) {
  double m = dia[0];
  cp[0] = K > 1 ? sup[0] / m : 0.0;
  x[0] /= m;
  y[0] /= m;
  for (int k = 1; k < K; k++) {
    m = dia[k] - sub[k] * cp[k - 1];
    cp[k] = k < K - 1 ? sup[k] / m : 0.0;
    x[k] = (x[k] - sub[k] * x[k - 1]) / m;
    y[k] = (y[k] - sub[k] * y[k - 1]) / m;
  }
  for (int k = K - 2; k >= 0; k--) {
    x[k] -= cp[k] * x[k + 1];
    y[k] -= cp[k] * y[k + 1];
  }
}

/* One parity p of the Helmholtz solve. Unknowns: a_n (n = p, p+2, ... <= M = N-2), the
 * coefficients of u'', and the integration constant c_p; u = B^2 a + c_0 T_0 + c_1 T_1.
 * Rows n <= M: a_n - lam (B^2 a)_n - lam c_p delta_{np} = f_n (the tau equations); one
 * boundary row: sum_{n = p mod 2} (B^2 a)_n + c_p = g (the even or odd part of u(+-1)).
 * With a = x + c_p y, T x = f, T y = lam e_0, the boundary row gives c_p. */
static void helm_parity(int N, int p, double lam, const double *f, double g, double *u, double *w) {
  const int M = N - 2, K = (M - p) / 2 + 1;
  double *sub = w, *dia = w + K, *sup = w + 2 * K, *x = w + 3 * K, *y = w + 4 * K, *cp = w + 5 * K;
  for (int k = 0; k < K; k++) {
    const int n = 2 * k + p;
    sub[k] = -lam * coef_b2(n, n - 2);
    dia[k] = 1.0 - lam * coef_b2(n, n);
    sup[k] = -lam * coef_b2(n, n + 2);
    x[k] = f[n];
    y[k] = k == 0 ? lam : 0.0;
  }
  thomas2(K, sub, dia, sup, x, y, cp);
  double sx = 0.0, sy = 0.0;
  for (int n = p; n <= N; n += 2) {
    sx += b2_row(n, p, K, x);
    sy += b2_row(n, p, K, y);
  }
  const double c = (g - sx) / (1.0 + sy);
  for (int k = 0; k < K; k++)
    x[k] += c * y[k];
  for (int n = p; n <= N; n += 2)
    u[n] = b2_row(n, p, K, x);
  u[p] += c;
}

void fcm_cheb_helmholtz(int N, double lam, const double *f, double g_top, double g_bottom,
                        double *u, double *work) {
  helm_parity(N, 0, lam, f, 0.5 * (g_top + g_bottom), u, work);
  helm_parity(N, 1, lam, f, 0.5 * (g_top - g_bottom), u, work);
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
