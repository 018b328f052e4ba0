/* Helpers for the GMLS Stokes tests: the manufactured solution, a walled box, rates. */
#ifndef SUSP_GMLS_STOKES_TESTING_H
#define SUSP_GMLS_STOKES_TESTING_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gmls_stokes.h"
#include "susp_test.h"

/* Manufactured Stokes solution (mu = 1), smooth and divergence free:
 *   u = (sin X cos Y cos Z, cos X sin Y cos Z, -2 cos X cos Y sin Z), (X, Y, Z) = x + shift,
 *   div u = (1 + 1 - 2) cos X cos Y cos Z = 0, -lap u = 3 u;
 *   p = sin(X + Y) cos Z, grad p = (cos(X+Y) cos Z, cos(X+Y) cos Z, -sin(X+Y) sin Z),
 *   lap p = -3 p; f = -mu lap u + grad p, div f = lap p. */
static const double tst_shift[3] = {0.3, 0.2, 0.1};

static inline void tst_exact(const double x[3], double u[3], double *p) {
  const double X = x[0] + tst_shift[0], Y = x[1] + tst_shift[1], Z = x[2] + tst_shift[2];
  u[0] = sin(X) * cos(Y) * cos(Z);
  u[1] = cos(X) * sin(Y) * cos(Z);
  u[2] = -2.0 * cos(X) * cos(Y) * sin(Z);
  if (p) *p = sin(X + Y) * cos(Z);
}

static inline void tst_wall(const double x[3], double u[3], void *user) {
  (void)user;
  tst_exact(x, u, NULL);
}

static inline void tst_force(const double x[3], double f[3], double *divf, void *user) {
  (void)user;
  const double X = x[0] + tst_shift[0], Y = x[1] + tst_shift[1], Z = x[2] + tst_shift[2];
  double u[3], p;
  tst_exact(x, u, &p);
  const double g[3] = {cos(X + Y) * cos(Z), cos(X + Y) * cos(Z), -sin(X + Y) * sin(Z)};
  for (int c = 0; c < 3; c++)
    f[c] = 3.0 * u[c] + g[c];
  *divf = -3.0 * p;
}

/* Observed order: minus the least-squares slope of log e against log h. */
static inline double tst_rate(int n, const double *h, const double *e) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < n; i++) {
    const double X = log(h[i]), Y = log(e[i]);
    sx += X;
    sy += Y;
    sxx += X * X;
    sxy += X * Y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

static inline void tst_box(gmls_box *b, double lo, double hi, int walls) {
  memset(b, 0, sizeof(*b));
  for (int k = 0; k < 3; k++) {
    b->lo[k] = lo;
    b->hi[k] = hi;
  }
  for (int f = 0; f < 6; f++)
    b->wall[f] = walls;
}

#endif
