/* FCM two-body resistance functions from the Gaussian closed forms (Maxey & Patel 2001;
 * METHOD.md sec. 1c): the flow of a force F spread by a Gaussian of variance s^2 is
 * u_i = (delta_ij lap - d_i d_j) B F_j / mu with
 *   B(r) = [(r + s^2/r) erf(r/(sqrt2 s)) + sqrt(2/pi) s exp(-r^2/(2 s^2))] / (8 pi),
 *   lap B = phi = erf(r/(sqrt2 s)) / (4 pi r)   (lap^2 B = -Gaussian; derived with sympy),
 * and the envelope average over the other particle's Gaussian adds its variance: a coupling
 * between envelopes of variances s1^2, s2^2 is the field of one Gaussian of variance
 * s1^2 + s2^2 at the other centre (monopole sigma_M = a/sqrt(pi), dipole
 * sigma_D = a/(6 sqrt(pi))^(1/3)). The pair mobility (F, T, S) -> (V, Omega, -E) (22 x 22,
 * stresslets and strains in an orthonormal basis of symmetric traceless tensors) is
 * inverted, which imposes the rigidity constraint E + E_inf = 0 exactly as the solver's CG
 * does, and the blocks are read out in the Jeffrey-Onishi normalisation of resistance.h. */
#include <math.h>
#include <string.h>

#include "error.h"
#include "resistance_impl.h"

enum { RF_N = 22, RF_P = 11 }; /* unknowns of the pair, per particle (F 3, T 3, S 5) */

/* D^n f = ((1/r) d/dr)^n f of B (n = 1..4) and phi (n = 0..2) at r for variance s2. */
typedef struct rf_radial {
  double b[5], p[3];
} rf_radial;

static void rf_radial_eval(double r, double s2, rf_radial *o) {
  const double pi = M_PI, s = sqrt(s2);
  double e = erf(r / (M_SQRT2 * s)), g = exp(-r * r / (2.0 * s2)) * M_SQRT2 / pow(pi, 1.5);
  double r2 = r * r, r3 = r2 * r, r4 = r2 * r2, r5 = r4 * r, r6 = r4 * r2, r7 = r6 * r,
         r8 = r4 * r4, r9 = r8 * r;
  o->b[0] = 0.0;
  o->b[1] = e / (8 * pi * r) + s * g / (8 * r2) - s2 * e / (8 * pi * r3);
  o->b[2] = -e / (8 * pi * r3) - 3 * s * g / (8 * r4) + 3 * s2 * e / (8 * pi * r5);
  o->b[3] = g / (4 * r4 * s) + 3 * e / (8 * pi * r5) + 15 * s * g / (8 * r6) -
            15 * s2 * e / (8 * pi * r7);
  o->b[4] = -g / (4 * r4 * s2 * s) - 5 * g / (2 * r6 * s) - 15 * e / (8 * pi * r7) -
            105 * s * g / (8 * r8) + 105 * s2 * e / (8 * pi * r9);
  o->p[0] = e / (4 * pi * r);
  o->p[1] = g / (4 * r2 * s) - e / (4 * pi * r3);
  o->p[2] = -g / (4 * r2 * s2 * s) - 3 * g / (4 * r4 * s) + 3 * e / (4 * pi * r5);
}

static double kd(int i, int j) {
  return i == j ? 1.0 : 0.0;
}

/* Cartesian derivatives of a radial f from its D^n f (f[n]) at separation x. */
static double rf_d2(const double *f, const double *x, int i, int j) {
  return kd(i, j) * f[1] + x[i] * x[j] * f[2];
}
static double rf_d3(const double *f, const double *x, int i, int j, int k) {
  return (kd(i, j) * x[k] + kd(i, k) * x[j] + kd(j, k) * x[i]) * f[2] + x[i] * x[j] * x[k] * f[3];
}
static double rf_d4(const double *f, const double *x, int i, int j, int k, int l) {
  double t2 = kd(i, j) * kd(k, l) + kd(i, k) * kd(j, l) + kd(i, l) * kd(j, k);
  double t3 = kd(i, j) * x[k] * x[l] + kd(i, k) * x[j] * x[l] + kd(i, l) * x[j] * x[k] +
              kd(j, k) * x[i] * x[l] + kd(j, l) * x[i] * x[k] + kd(k, l) * x[i] * x[j];
  return t2 * f[2] + t3 * f[3] + x[i] * x[j] * x[k] * x[l] * f[4];
}

/* K_ij = delta_ij phi - d_i d_j B and its first (d_k K_ij) and second (d_l d_k K_ij)
 * derivatives (mu = 1). */
static double rf_k(const rf_radial *q, const double *x, int i, int j) {
  return kd(i, j) * q->p[0] - rf_d2(q->b, x, i, j);
}
static double rf_k1(const rf_radial *q, const double *x, int i, int j, int k) {
  return kd(i, j) * x[k] * q->p[1] - rf_d3(q->b, x, i, j, k);
}
static double rf_k2(const rf_radial *q, const double *x, int i, int j, int k, int l) {
  return kd(i, j) * rf_d2(q->p, x, k, l) - rf_d4(q->b, x, i, j, k, l);
}

static double eps3(int i, int j, int k) {
  return (double)((i - j) * (j - k) * (k - i)) / 2.0;
}

static void rf_basis(int a, double t[3][3]) {
  res_strain_basis(a, t);
}

/* Dipole tensor G_jk = S_jk + (1/2) eps_jkn T_n of load column c (0..2 T, 3..7 S). */
static void rf_dipole(int c, double g[3][3]) {
  if (c >= 3) {
    rf_basis(c - 3, g);
    return;
  }
  for (int j = 0; j < 3; j++)
    for (int k = 0; k < 3; k++)
      g[j][k] = 0.5 * eps3(j, k, c);
}

/* Response rows (V 3, Omega 3, -e 5) at the target to a unit load col (0..2 F, 3..5 T, 6..10
 * S) at the source, r = x_target - x_source; sm, sd: variances (source monopole or dipole
 * plus target monopole / dipole as the pairing needs). */
static void rf_cross(const double *x, double vm_m, double vm_d, double vd_m, double vd_d, int col,
                     double out[RF_P]) {
  rf_radial q;
  double g[3][3] = {{0}}, e[3][3] = {{0}}, v[3] = {0}, w[3] = {0};
  int dip = col >= 3;
  double r = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  if (dip) rf_dipole(col - 3, g);
  /* velocity: monopole readout */
  rf_radial_eval(r, dip ? vd_m : vm_m, &q);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      if (!dip)
        v[i] += rf_k(&q, x, i, j) * (j == col);
      else
        for (int k = 0; k < 3; k++)
          v[i] += rf_k1(&q, x, i, j, k) * g[j][k];
    }
  /* rotation and strain: dipole readout, gradient tensor L_ml = d_l u_m */
  rf_radial_eval(r, dip ? vd_d : vm_d, &q);
  double L[3][3] = {{0}};
  for (int m = 0; m < 3; m++)
    for (int l = 0; l < 3; l++)
      for (int j = 0; j < 3; j++) {
        if (!dip)
          L[m][l] += rf_k1(&q, x, m, j, l) * (j == col);
        else
          for (int k = 0; k < 3; k++)
            L[m][l] += rf_k2(&q, x, m, j, k, l) * g[j][k];
      }
  for (int i = 0; i < 3; i++)
    for (int l = 0; l < 3; l++) {
      e[i][l] = 0.5 * (L[i][l] + L[l][i]);
      for (int m = 0; m < 3; m++)
        w[i] += 0.5 * eps3(i, l, m) * L[m][l];
    }
  for (int i = 0; i < 3; i++)
    out[i] = v[i], out[3 + i] = w[i];
  for (int a = 0; a < 5; a++) {
    double t[3][3], s = 0.0;
    rf_basis(a, t);
    for (int i = 0; i < 3; i++)
      for (int l = 0; l < 3; l++)
        s += t[i][l] * e[i][l];
    out[6 + a] = -s;
  }
}

static double rf_sm(double a) {
  return a * a / M_PI;
}
static double rf_sd(double a) {
  return a * a / pow(6.0 * sqrt(M_PI), 2.0 / 3.0);
}

/* Pair mobility m [22][22] of spheres of radii a[0] at the origin and a[1] at (0, 0, r). */
static void rf_mobility(const double a[2], double r, int stresslets, double *m) {
  memset(m, 0, sizeof(double) * RF_N * RF_N);
  for (int p = 0; p < 2; p++) {
    double *d = &m[(size_t)(p * RF_P) * RF_N + (size_t)(p * RF_P)];
    for (int i = 0; i < 3; i++) {
      d[i * RF_N + i] = 1.0 / (6.0 * M_PI * a[p]);
      d[(3 + i) * RF_N + 3 + i] = 1.0 / (8.0 * M_PI * a[p] * a[p] * a[p]);
    }
    for (int i = 6; i < RF_P; i++) /* rigid sphere: S = (20/3) pi a^3 E */
      d[i * RF_N + i] = stresslets ? 3.0 / (20.0 * M_PI * a[p] * a[p] * a[p]) : 1.0;
  }
  for (int src = 0; src < 2; src++) {
    int tgt = 1 - src;
    double x[3] = {0.0, 0.0, tgt == 1 ? r : -r};
    double sm = rf_sm(a[src]), sd = rf_sd(a[src]), tm = rf_sm(a[tgt]), td = rf_sd(a[tgt]);
    for (int c = 0; c < RF_P; c++) {
      double o[RF_P];
      if (!stresslets && c >= 6) continue;
      rf_cross(x, sm + tm, sm + td, sd + tm, sd + td, c, o);
      for (int i = 0; i < RF_P; i++)
        if (stresslets || i < 6)
          m[(size_t)(tgt * RF_P + i) * RF_N + (size_t)(src * RF_P + c)] = o[i];
    }
  }
}

/* In-place inverse of an n x n symmetric positive definite matrix (Gauss-Jordan, pivoting). */
static int rf_invert(susp_ctx *ctx, double *m, int n) {
  int piv[RF_N];
  double w[RF_N * 2 * RF_N];
  for (int i = 0; i < n; i++)
    for (int j = 0; j < 2 * n; j++)
      w[i * 2 * n + j] = j < n ? m[i * RF_N + j] : (j - n == i);
  for (int c = 0; c < n; c++) {
    int best = c;
    for (int i = c + 1; i < n; i++)
      if (fabs(w[i * 2 * n + c]) > fabs(w[best * 2 * n + c])) best = i;
    SUSP_CHECK(ctx, fabs(w[best * 2 * n + c]) > 1e-300, SUSP_ERR_NONFINITE,
               "FCM pair mobility singular");
    piv[c] = best;
    for (int j = 0; j < 2 * n; j++) {
      double t = w[c * 2 * n + j];
      w[c * 2 * n + j] = w[best * 2 * n + j];
      w[best * 2 * n + j] = t;
    }
    double d = 1.0 / w[c * 2 * n + c];
    for (int j = 0; j < 2 * n; j++)
      w[c * 2 * n + j] *= d;
    for (int i = 0; i < n; i++) {
      double f = w[i * 2 * n + c];
      if (i == c || f == 0.0) continue;
      for (int j = 0; j < 2 * n; j++)
        w[i * 2 * n + j] -= f * w[c * 2 * n + j];
    }
  }
  (void)piv;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++)
      m[i * RF_N + j] = w[i * 2 * n + n + j];
  return SUSP_OK;
}

/* Stresslet tensor S_ij of particle p for input column c of the resistance r [22][22]. */
static double rf_stress(const double *r, int p, int c, int i, int j) {
  double s = 0.0;
  for (int a = 0; a < 5; a++) {
    double t[3][3];
    rf_basis(a, t);
    s += r[(size_t)(p * RF_P + 6 + a) * RF_N + (size_t)c] * t[i][j];
  }
  return s;
}

/* S_ij of particle p for a background strain e [3][3] imposed on particle q. */
static double rf_stress_e(const double *r, int p, int q, const double e[3][3], int i, int j) {
  double s = 0.0;
  for (int b = 0; b < 5; b++) {
    double t[3][3], eb = 0.0;
    rf_basis(b, t);
    for (int k = 0; k < 3; k++)
      for (int l = 0; l < 3; l++)
        eb += t[k][l] * e[k][l];
    for (int a = 0; a < 5; a++) {
      double u[3][3];
      rf_basis(a, u);
      s += r[(size_t)(p * RF_P + 6 + a) * RF_N + (size_t)(q * RF_P + 6 + b)] * eb * u[i][j];
    }
  }
  return s;
}

/* Scalar functions of member (p, q) from the resistance r, d = e3 from particle 0 to 1
 * (KK tensor forms, METHOD.md sec. 1c; G, H read from S = -G U - H Omega). */
static void rf_readout(const double *r, const double a[2], int p, int q, int member,
                       susp_res_values *out) {
  double s1 = a[p] + a[q], s2 = s1 * s1, s3 = s2 * s1, odd = p == 1 ? -1.0 : 1.0;
  int rp = p * RF_P, cq = q * RF_P;
  const double ax[3][3] = {{-0.5, 0, 0}, {0, -0.5, 0}, {0, 0, 1}};
  const double e13[3][3] = {{0, 0, 1}, {0, 0, 0}, {1, 0, 0}};
  const double e12[3][3] = {{0, 1, 0}, {1, 0, 0}, {0, 0, 0}};
#define RF_R(i, j) r[(size_t)(rp + (i)) * RF_N + (size_t)(cq + (j))]
  out->v[SUSP_RES_XA][member] = RF_R(2, 2) / (3 * M_PI * s1);
  out->v[SUSP_RES_YA][member] = RF_R(0, 0) / (3 * M_PI * s1);
  out->v[SUSP_RES_YB][member] = odd * RF_R(3, 1) / (M_PI * s2);
  out->v[SUSP_RES_XC][member] = RF_R(5, 5) / (M_PI * s3);
  out->v[SUSP_RES_YC][member] = RF_R(3, 3) / (M_PI * s3);
#undef RF_R
  out->v[SUSP_RES_XG][member] = -odd * 1.5 * rf_stress(r, p, cq + 2, 2, 2) / (M_PI * s2);
  out->v[SUSP_RES_YG][member] = -odd * rf_stress(r, p, cq + 0, 0, 2) / (M_PI * s2);
  out->v[SUSP_RES_YH][member] = -rf_stress(r, p, cq + 4, 0, 2) / (M_PI * s3);
  double mn = 5.0 / 6.0 * M_PI * s3;
  out->v[SUSP_RES_XM][member] = rf_stress_e(r, p, q, ax, 2, 2) / mn;
  out->v[SUSP_RES_YM][member] = rf_stress_e(r, p, q, e13, 0, 2) / mn;
  out->v[SUSP_RES_ZM][member] = rf_stress_e(r, p, q, e12, 0, 1) / mn;
}

void susp_res_matrix_readout(const double *r, double lambda, susp_res_values *out) {
  static const int mem[2][2] = {{SUSP_RES_11, SUSP_RES_12}, {SUSP_RES_21, SUSP_RES_22}};
  const double a[2] = {1.0, lambda};
  for (int p = 0; p < 2; p++)
    for (int q = 0; q < 2; q++)
      rf_readout(r, a, p, q, mem[p][q], out);
  for (int f = 0; f < SUSP_RES_NFAMILY; f++)
    out->avail[f] = 1;
}

int susp_res_fcm_matrix(susp_ctx *ctx, double lambda, double xi, double *r) {
  SUSP_CHECK(ctx, lambda > 0.0 && isfinite(lambda), SUSP_ERR_INPUT, "lambda = %g", lambda);
  SUSP_CHECK(ctx, xi > -2.0 && isfinite(xi), SUSP_ERR_INPUT, "gap xi = %g", xi);
  const double a[2] = {1.0, lambda};
  rf_mobility(a, (1.0 + lambda) * (1.0 + 0.5 * xi), 1, r);
  return rf_invert(ctx, r, RF_N);
}

int susp_res_fcm(susp_ctx *ctx, double lambda, double xi, int stresslets, susp_res_values *out) {
  SUSP_CHECK(ctx, lambda > 0.0 && isfinite(lambda), SUSP_ERR_INPUT, "lambda = %g", lambda);
  SUSP_CHECK(ctx, xi > -2.0 && isfinite(xi), SUSP_ERR_INPUT, "gap xi = %g", xi);
  const double a[2] = {1.0, lambda};
  double m[RF_N * RF_N];
  rf_mobility(a, (1.0 + lambda) * (1.0 + 0.5 * xi), stresslets, m);
  SUSP_CALL(ctx, rf_invert(ctx, m, RF_N));
  static const int mem[2][2] = {{SUSP_RES_11, SUSP_RES_12}, {SUSP_RES_21, SUSP_RES_22}};
  for (int p = 0; p < 2; p++)
    for (int q = 0; q < 2; q++)
      rf_readout(m, a, p, q, mem[p][q], out);
  for (int f = 0; f < SUSP_RES_NFAMILY; f++) {
    int s = f >= SUSP_RES_XG ? stresslets : 1;
    out->avail[f] = s;
    if (!s)
      for (int k = 0; k < SUSP_RES_NMEMBER; k++)
        out->v[f][k] = NAN;
  }
  return SUSP_OK;
}
