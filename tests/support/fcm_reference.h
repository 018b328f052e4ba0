/* Reference values for the FCM tests, derived exactly (no fitted numbers).
 *
 * 1. Lattice sum. For Gaussian envelopes in a periodic box [0,L)^3 with zero mean velocity,
 *    the grand mobility (F, T, S of particle j -> V, Omega, E of particle i) is the Fourier
 *    series over k != 0 (u = (1/V) sum_k u_hat e^{ik.x}, f_hat = int f e^{-ik.x}):
 *      f_hat = [F g_Mj + (i/2) (k x T) g_Dj + i S k g_Dj] e^{-ik.Y_j},  g = exp(-k^2 sigma^2 / 2)
 *      u_hat = (I - k k / k^2) f_hat / (mu k^2)
 *      V_i = (1/V) sum u_hat g_Mi e^{ik.Y_i},   Omega_i = (1/V) sum (1/2) (i k x u_hat) g_Di
 * e^{..}, E_i = (1/V) sum (i/2) (k u_hat^T + u_hat k^T) g_Di e^{ik.Y_i}. It is summed here to
 * convergence (terms below exp(-40) dropped).
 * 2. Unbounded-fluid FCM pair mobility of two equal Gaussians (Maxey & Patel 2001, eq. for
 *    the velocity of a Gaussian force distribution; the envelope average of that field over
 *    the second Gaussian is the same formula with sigma^2 -> 2 sigma^2):
 *      M_12 = [A(r) I + B(r) rr/r^2] / (8 pi mu r),  s = sqrt(2) sigma_M, x = r / (sqrt2 s)
 *      A = (1 + s^2/r^2) erf(x) - (s/r) sqrt(2/pi) exp(-x^2)
 *      B = (1 - 3 s^2/r^2) erf(x) + 3 (s/r) sqrt(2/pi) exp(-x^2)
 * Components of symmetric traceless tensors are (11, 12, 13, 22, 23). */
#ifndef SUSP_FCM_REFERENCE_H
#define SUSP_FCM_REFERENCE_H

#include <complex.h>
#include <math.h>

/* Hasimoto (1959) constant of the simple cubic lattice, 1 - 2.837297 (a/L) + ... */
#define FCM_REF_HASIMOTO 2.837297

static inline void fcm_ref_full_sym(const double c[5], double S[9]) {
  S[0] = c[0];
  S[1] = S[3] = c[1];
  S[2] = S[6] = c[2];
  S[4] = c[3];
  S[5] = S[7] = c[4];
  S[8] = -c[0] - c[3];
}

/* Columns col0 <= c < col1 of M [11][11] (row: V, Omega, E of particle i; column: F, T, S of
 * particle j), rij = Y_i - Y_j; the other columns are zero. */
static inline void fcm_ref_columns(const double L[3], double mu, double ai, double aj,
                                   const double rij[3], int col0, int col1, double M[11][11]) {
  const double smi = ai / sqrt(M_PI), smj = aj / sqrt(M_PI);
  const double sdi = ai / cbrt(6.0 * sqrt(M_PI)), sdj = aj / cbrt(6.0 * sqrt(M_PI));
  const double smin2 = 0.5 * (sdi * sdi + sdj * sdj);
  const double kcut2 = 40.0 / smin2;
  int mmax[3];
  for (int d = 0; d < 3; d++)
    mmax[d] = (int)ceil(sqrt(kcut2) * L[d] / (2.0 * M_PI));
  for (int r = 0; r < 11; r++)
    for (int c = 0; c < 11; c++)
      M[r][c] = 0.0;
  const double vol = L[0] * L[1] * L[2];
  for (int m0 = -mmax[0]; m0 <= mmax[0]; m0++)
    for (int m1 = -mmax[1]; m1 <= mmax[1]; m1++)
      for (int m2 = -mmax[2]; m2 <= mmax[2]; m2++) {
        const double k[3] = {2 * M_PI * m0 / L[0], 2 * M_PI * m1 / L[1], 2 * M_PI * m2 / L[2]};
        const double k2 = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
        if (k2 == 0.0 || k2 > kcut2) continue;
        const double gmi = exp(-0.5 * k2 * smi * smi), gmj = exp(-0.5 * k2 * smj * smj);
        const double gdi = exp(-0.5 * k2 * sdi * sdi), gdj = exp(-0.5 * k2 * sdj * sdj);
        const double complex ph =
            cexp(_Complex_I * (k[0] * rij[0] + k[1] * rij[1] + k[2] * rij[2]));
        for (int col = col0; col < col1; col++) {
          double complex f[3] = {0, 0, 0};
          if (col < 3) {
            f[col] = gmj;
          } else if (col < 6) {
            double T[3] = {0, 0, 0};
            T[col - 3] = 1.0;
            f[0] = 0.5 * _Complex_I * (k[1] * T[2] - k[2] * T[1]) * gdj;
            f[1] = 0.5 * _Complex_I * (k[2] * T[0] - k[0] * T[2]) * gdj;
            f[2] = 0.5 * _Complex_I * (k[0] * T[1] - k[1] * T[0]) * gdj;
          } else {
            double c5[5] = {0, 0, 0, 0, 0}, S[9];
            c5[col - 6] = 1.0;
            fcm_ref_full_sym(c5, S);
            for (int a = 0; a < 3; a++)
              f[a] =
                  _Complex_I * (S[3 * a] * k[0] + S[3 * a + 1] * k[1] + S[3 * a + 2] * k[2]) * gdj;
          }
          const double complex kf = (k[0] * f[0] + k[1] * f[1] + k[2] * f[2]) / k2;
          double complex u[3];
          for (int a = 0; a < 3; a++)
            u[a] = (f[a] - k[a] * kf) / (mu * k2) * ph / vol;
          for (int a = 0; a < 3; a++)
            M[a][col] += creal(u[a]) * gmi;
          M[3][col] += creal(0.5 * _Complex_I * (k[1] * u[2] - k[2] * u[1])) * gdi;
          M[4][col] += creal(0.5 * _Complex_I * (k[2] * u[0] - k[0] * u[2])) * gdi;
          M[5][col] += creal(0.5 * _Complex_I * (k[0] * u[1] - k[1] * u[0])) * gdi;
          static const int ij[5][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}};
          for (int e = 0; e < 5; e++) {
            const int a = ij[e][0], b = ij[e][1];
            M[6 + e][col] += creal(0.5 * _Complex_I * (k[b] * u[a] + k[a] * u[b])) * gdi;
          }
        }
      }
}

/* The whole 11 x 11 block. */
static inline void fcm_ref_matrix(const double L[3], double mu, double ai, double aj,
                                  const double rij[3], double M[11][11]) {
  fcm_ref_columns(L, mu, ai, aj, rij, 0, 11, M);
}

/* Unbounded-fluid pair mobility of two Gaussian monopoles of radius a at separation r
 * (Maxey & Patel 2001 with sigma^2 -> 2 sigma_M^2), M [3][3]. */
static inline void fcm_ref_pair_unbounded(double a, double mu, const double r[3], double M[9]) {
  const double rr = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  const double s = sqrt(2.0) * a / sqrt(M_PI), x = rr / (sqrt(2.0) * s);
  const double e = erf(x), g = (s / rr) * sqrt(2.0 / M_PI) * exp(-x * x);
  const double A = (1.0 + s * s / (rr * rr)) * e - g;
  const double B = (1.0 - 3.0 * s * s / (rr * rr)) * e + 3.0 * g;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      M[3 * i + j] = (A * (i == j) + B * r[i] * r[j] / (rr * rr)) / (8.0 * M_PI * mu * rr);
}

/* Rotne-Prager-Yamakawa pair mobility of equal spheres, r > 2a (Rotne & Prager 1969). */
static inline void fcm_ref_pair_rpy(double a, double mu, const double r[3], double M[9]) {
  const double rr = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]), q = a * a / (rr * rr);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      M[3 * i + j] =
          ((1.0 + 2.0 * q / 3.0) * (i == j) + (1.0 - 2.0 * q) * r[i] * r[j] / (rr * rr)) /
          (8.0 * M_PI * mu * rr);
}

#endif
