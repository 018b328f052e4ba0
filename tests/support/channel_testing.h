/* Test helpers for the channel Stokes solver: a manufactured Stokes solution and grid filling.
 *
 * Manufactured solution (exact derivation, eta = 2 y / H - 1): for modes
 * theta_m = alpha_m x + beta_m z, k_m^2 = alpha_m^2 + beta_m^2,
 *   v   = sum g_m(y) cos theta_m,
 *   u   = sum A_m(y) sin theta_m + U_x(y),   A = -alpha g' / k^2 + beta h,
 *   w   = sum C_m(y) sin theta_m + U_z(y),   C = -beta g' / k^2 - alpha h,
 *   p   = sum q_m(y) cos theta_m,
 * with g = (1 - eta^2)^2 e^{3 eta} (g = g' = 0 at the walls), h = (1 - eta^2) e^{-2.5 eta},
 * U_x = (eta - eta^3) e^{-2 eta}, U_z = (1 - eta^2) e^{3.5 eta}, q = (1/2 + eta) e^{eta}
 * (large rates so that the Chebyshev coefficients decay slowly enough to show convergence):
 * div u = 0 and u = 0 at both walls. The body force is f = -mu lap u + grad p:
 *   f_x = sum [-mu (A'' - k^2 A) - alpha q] sin theta - mu U_x'',
 *   f_y = sum [-mu (g'' - k^2 g) + q'] cos theta,
 *   f_z = sum [-mu (C'' - k^2 C) - beta q] sin theta - mu U_z''.
 * All functions are P(eta) e^{c eta}: d^n/deta^n = e^{c eta} sum_k C(n,k) c^(n-k) P^(k). */
#ifndef SUSP_CHANNEL_TESTING_H
#define SUSP_CHANNEL_TESTING_H

#include <math.h>

#include "channel.h"

typedef struct chan_pe {
  double p[6]; /* polynomial coefficients, p[i] eta^i */
  double c;    /* exponent rate */
} chan_pe;

/* d^n/deta^n of P(eta) e^{c eta} */
static inline double chan_pe_d(const chan_pe *f, int n, double eta) {
  double dp[6], s = 0.0, binom = 1.0;
  for (int i = 0; i < 6; i++)
    dp[i] = f->p[i];
  for (int k = 0; k <= n; k++) {
    double pk = 0.0; /* P^(k)(eta) from dp (already differentiated k times) */
    for (int i = 5; i >= 0; i--)
      pk = pk * eta + dp[i];
    s += binom * pow(f->c, n - k) * pk;
    binom = binom * (n - k) / (k + 1);
    for (int i = 0; i < 5; i++)
      dp[i] = (i + 1) * dp[i + 1];
    dp[5] = 0.0;
  }
  return exp(f->c * eta) * s;
}

typedef struct chan_mms {
  double L[3], mu;
  double alpha[2], beta[2];
} chan_mms;

static const chan_pe chan_g = {{1, 0, -2, 0, 1, 0}, 3.0};
static const chan_pe chan_h = {{1, 0, -1, 0, 0, 0}, -2.5};
static const chan_pe chan_ux = {{0, 1, 0, -1, 0, 0}, -2.0};
static const chan_pe chan_uz = {{1, 0, -1, 0, 0, 0}, 3.5};
static const chan_pe chan_q = {{0.5, 1, 0, 0, 0, 0}, 1.0};

/* y-derivative of order n: (2/H)^n d^n/deta^n */
static inline double chan_dy(const chan_mms *m, const chan_pe *f, int n, double y) {
  const double H = m->L[1];
  return pow(2.0 / H, n) * chan_pe_d(f, n, 2.0 * y / H - 1.0);
}

/* Exact velocity u[3] and force f[3] at (x, y, z). */
static inline void chan_mms_eval(const chan_mms *m, const double x[3], double u[3], double f[3]) {
  const double y = x[1], mu = m->mu;
  u[0] = chan_dy(m, &chan_ux, 0, y);
  u[1] = 0.0;
  u[2] = chan_dy(m, &chan_uz, 0, y);
  f[0] = -mu * chan_dy(m, &chan_ux, 2, y);
  f[1] = 0.0;
  f[2] = -mu * chan_dy(m, &chan_uz, 2, y);
  for (int i = 0; i < 2; i++) {
    const double a = m->alpha[i], b = m->beta[i], k2 = a * a + b * b;
    const double th = a * x[0] + b * x[2], sn = sin(th), cs = cos(th);
    double g[4], h[3];
    for (int n = 0; n < 4; n++)
      g[n] = chan_dy(m, &chan_g, n, y);
    for (int n = 0; n < 3; n++)
      h[n] = chan_dy(m, &chan_h, n, y);
    const double q = chan_dy(m, &chan_q, 0, y), q1 = chan_dy(m, &chan_q, 1, y);
    const double A = -a * g[1] / k2 + b * h[0], A2 = -a * g[3] / k2 + b * h[2];
    const double C = -b * g[1] / k2 - a * h[0], C2 = -b * g[3] / k2 - a * h[2];
    u[0] += A * sn;
    u[1] += g[0] * cs;
    u[2] += C * sn;
    f[0] += (-mu * (A2 - k2 * A) - a * q) * sn;
    f[1] += (-mu * (g[2] - k2 * g[0]) + q1) * cs;
    f[2] += (-mu * (C2 - k2 * C) - b * q) * sn;
  }
}

/* The default manufactured case on an Nx x Ny x Nz grid with Nx = Nz = 8: modes (1, 2) and
 * (-3, 1) in units of 2 pi / L (below the Nyquist index 4). */
static inline chan_mms chan_mms_default(void) {
  chan_mms m = {{3.0, 2.0, 4.0}, 0.8, {0, 0}, {0, 0}};
  m.alpha[0] = 2.0 * M_PI / m.L[0];
  m.beta[0] = 2.0 * 2.0 * M_PI / m.L[2];
  m.alpha[1] = -3.0 * 2.0 * M_PI / m.L[0];
  m.beta[1] = 2.0 * M_PI / m.L[2];
  return m;
}

/* Point (ix_local, iy, iz) of the channel grid in space. */
static inline void chan_point(const fcm_channel *ch, int ixl, int iy, int iz, double x[3]) {
  int n[3], nxl, x0;
  double h[3];
  fcm_channel_sizes(ch, n, h);
  fcm_channel_slab(ch, &nxl, &x0);
  x[0] = (x0 + ixl) * h[0];
  x[1] = fcm_channel_nodes(ch)[iy];
  x[2] = iz * h[2];
}

#endif
