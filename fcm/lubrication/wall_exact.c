/* Exact resistance of a sphere near a plane wall in bispherical coordinates (xi, eta): the
 * wall is xi = 0, the sphere xi = alpha with cosh alpha = h/a = 1 + delta, c = a sinh alpha.
 *
 * - Normal translation: Brenner (1961, Chem. Eng. Sci. 16, 242) eq. 2.19, a plain sum.
 * - Parallel translation without rotation: O'Neill (1964, Mathematika 11, 67). The unknowns
 *   A_n (n >= 1) satisfy the three-term system (his eq. 23)
 *     [(2n-1) k_{n-1} - (2n-3) k_n] [(n-1) A_{n-1}/(2n-1) - n A_n/(2n+1)]
 *   - [(2n+5) k_n - (2n+3) k_{n+1}] [(n+1) A_n/(2n+1) - (n+2) A_{n+1}/(2n+3)] = b_n,
 *     k_n = (n+1/2) coth((n+1/2) alpha) - coth alpha,
 *     b_n = sqrt2 [2 coth((n+1/2)a) - coth((n-1/2)a) - coth((n+3/2)a)];
 *   B_n, C_n, D_n, E_n follow (his eqs. 13, 14, 18, 19), F* = (sqrt2/6) sinh a sum [E_n +
 *   n(n+1) C_n] (eq. 26), and G* from eq. 27.
 * - Parallel rotation without translation: Dean & O'Neill (1963, Mathematika 10, 13), the same
 *   operator with b_n of their eq. 27, C_n, E_n with the extra lambda_n terms (eqs. 19, 22),
 *   lambda_n the Legendre coefficients of (cosh a - mu)^(1/2) (below), the torque from their
 *   eq. 30 and the force from eq. 29. Their printed numbers are wrong (GCB 1967 sec. 3.2 found
 *   them in error and tabulated corrected values, Table 2): their A_n are twice ours and
 *   their G at alpha = 1 is 1.16 against GCB's 1.0998; the equations as printed, solved here,
 *   give GCB's Table 2 to all digits (tests/validation/test_lubric_sphere_wall.c).
 * - Rotation about the normal: Jeffery (1915, Proc. London Math. Soc. 14, 327):
 *   T = -8 pi mu a^3 Omega sinh^3 a sum_{n>=1} csch^3(n a).
 * The series are summed in long double (k_n and b_n are differences of numbers ~ 1/alpha) and
 * the tridiagonal system is solved in double by LAPACK dgtsv (partial pivoting). */
#include <lapacke.h>
#include <math.h>

#include "error.h"
#include "wall.h"

static const char *const wall_names[SUSP_WALL_NFUNC] = {"f_n", "f_tt", "f_rt", "f_rr", "f_nr"};

const char *susp_wall_func_name(susp_wall_func k) {
  return (k >= 0 && k < SUSP_WALL_NFUNC) ? wall_names[k] : "?";
}

/* Brenner (1961) eq. 2.19: lambda = (4/3) sinh a sum n(n+1)/((2n-1)(2n+3)) [(2 sinh(2n+1)a
 * + (2n+1) sinh 2a) / (4 sinh^2(n+1/2)a - (2n+1)^2 sinh^2 a) - 1]. Terms decay like
 * n e^{-(2n-1) a}: summed while (2n+1) a < 90. */
static long double wall_brenner(long double al, int nmax) {
  long double s = 0.0L, sa = sinhl(al);
  for (int n = 1; n <= nmax && (2.0L * n - 1.0L) * al < 90.0L; n++) {
    const long double m = 2.0L * n + 1.0L, sh = sinhl(0.5L * m * al);
    const long double num = 2.0L * sinhl(m * al) + m * sinhl(2.0L * al);
    const long double den = 4.0L * sh * sh - m * m * sa * sa;
    s += n * (n + 1.0L) / ((2.0L * n - 1.0L) * (2.0L * n + 3.0L)) * (num / den - 1.0L);
  }
  return 4.0L / 3.0L * sa * s;
}

/* Jeffery (1915): sinh^3 a sum csch^3(n a); terms ~ e^{-3 n a}: summed while n a < 30. */
static long double wall_jeffery(long double al, int nmax) {
  long double s = 0.0L, sa = sinhl(al);
  for (int n = 1; n <= nmax && (n - 1) * al < 30.0L; n++) {
    const long double q = sa / sinhl(n * al);
    s += q * q * q;
  }
  return s;
}

/* The parallel problems. rot = 0: translation (O'Neill 1964), 1: rotation (Dean & O'Neill
 * 1963). Work: dl, d, du, b [N] doubles, A [N + 3], k, lam [N + 3] long double.
 * Out: force and torque coefficients (translation: F*, G*; rotation: F, G) and A_1. */
typedef struct wall_work {
  int N;
  double *dl, *d, *du, *b;
  long double *A, *k, *lam;
} wall_work;

static int wall_parallel(susp_ctx *ctx, wall_work *w, long double al, int rot, double *force,
                         double *torque, double *a1) {
  const int N = w->N;
  const long double sq2 = sqrtl(2.0L), sa = sinhl(al), ct = coshl(al) / sa;
  for (int n = 0; n <= N + 2; n++) {
    const long double x = (n + 0.5L) * al;
    w->k[n] = (n + 0.5L) * coshl(x) / sinhl(x) - ct;
    /* (cosh a - mu)^(1/2) = sum lambda_n P_n(mu): from (cosh a - mu)^(-1/2) = sqrt2 sum
     * e^{-(n+1/2) a} P_n times (cosh a - mu), with mu P_n = ((n+1) P_{n+1} + n P_{n-1})/(2n+1) */
    w->lam[n] =
        -(expl(-(n - 0.5L) * al) / (2.0L * n - 1.0L) - expl(-(n + 1.5L) * al) / (2.0L * n + 3.0L)) /
        sq2;
  }
  for (int n = 1; n <= N; n++) {
    const long double ca = (2.0L * n - 1.0L) * w->k[n - 1] - (2.0L * n - 3.0L) * w->k[n];
    const long double cb = (2.0L * n + 5.0L) * w->k[n] - (2.0L * n + 3.0L) * w->k[n + 1];
    const int i = n - 1;
    w->d[i] = (double)(-ca * n / (2.0L * n + 1.0L) - cb * (n + 1.0L) / (2.0L * n + 1.0L));
    if (n > 1) w->dl[i - 1] = (double)(ca * (n - 1.0L) / (2.0L * n - 1.0L));
    if (n < N) w->du[i] = (double)(cb * (n + 2.0L) / (2.0L * n + 3.0L));
    const long double xm = (n - 0.5L) * al, x0 = (n + 0.5L) * al, xp = (n + 1.5L) * al;
    long double rhs;
    if (!rot) {
      rhs = sq2 * (2.0L * coshl(x0) / sinhl(x0) - coshl(xm) / sinhl(xm) - coshl(xp) / sinhl(xp));
    } else {
      const long double m = 2.0L * n + 1.0L;
      rhs = m * m * (expl(al) / (2.0L * n - 1.0L) + expl(-al) / (2.0L * n + 3.0L)) / sinhl(x0) -
            (2.0L * n - 1.0L) / sinhl(xm) - (2.0L * n + 3.0L) / sinhl(xp);
      rhs *= -sq2 * expl(-x0) / (m * sa);
    }
    w->b[i] = (double)rhs;
  }
  lapack_int info = LAPACKE_dgtsv(LAPACK_COL_MAJOR, N, 1, w->dl, w->d, w->du, w->b, N);
  SUSP_CHECK(ctx, info == 0, SUSP_ERR_INTERNAL, "dgtsv failed (info %d) at alpha = %g", (int)info,
             (double)al);
  w->A[0] = 0.0L;
  for (int n = 1; n <= N; n++)
    w->A[n] = w->b[n - 1];
  w->A[N + 1] = w->A[N + 2] = 0.0L;
  long double sF = 0.0L, sG = 0.0L;
  for (int n = 0; n <= N; n++) {
    const long double *A = w->A, am = n >= 1 ? A[n - 1] : 0.0L, x0 = (n + 0.5L) * al;
    const long double nn = n * (n + 1.0L);
    const long double B =
        n >= 1 ? (n - 1.0L) * am - (2.0L * n + 1.0L) * A[n] + (n + 2.0L) * A[n + 1] : 0.0L;
    const long double D = -0.5L * (n - 1.0L) * n * am + 0.5L * (n + 1.0L) * (n + 2.0L) * A[n + 1];
    long double C = n >= 1 ? -2.0L * w->k[n] *
                                 ((n - 1.0L) * am / (2.0L * n - 1.0L) - A[n] +
                                  (n + 2.0L) * A[n + 1] / (2.0L * n + 3.0L))
                           : 0.0L;
    long double E = w->k[n] * ((n - 1.0L) * n * am / (2.0L * n - 1.0L) -
                               (n + 1.0L) * (n + 2.0L) * A[n + 1] / (2.0L * n + 3.0L));
    if (!rot) {
      E += 2.0L * sq2 * expl(-x0) / sinhl(x0); /* O'Neill eq. 19 */
    } else {
      E += (sq2 * (2.0L * n + 1.0L) * expl(-x0) - w->lam[n] / sa) / sinhl(x0); /* D&O eq. 22 */
      if (n >= 1) C += 4.0L * w->lam[n] / (sa * sinhl(x0));                    /* eq. 19 */
    }
    sF += E + nn * C;
    const long double e = expl(-(2.0L * n + 1.0L) * al);
    sG += (2.0L + e) * (nn * (2.0L * A[n] + C * ct) - (2.0L * n + 1.0L - ct) * E) +
          (2.0L - e) * (nn * B * ct - (2.0L * n + 1.0L - ct) * D);
  }
  if (!rot) {
    *force = (double)(sq2 / 6.0L * sa * sF);          /* O'Neill eq. 26: F* */
    *torque = (double)(sa * sa / (12.0L * sq2) * sG); /* eq. 27: G* */
  } else {
    *force = (double)(-sq2 / 6.0L * sa * sa * sF);                        /* D&O eq. 29: F */
    *torque = (double)((1.0L - sa * sa * sa / (4.0L * sq2) * sG) / 3.0L); /* eq. 30: G */
  }
  *a1 = (double)w->A[1];
  return SUSP_OK;
}

int susp_wall_exact(susp_ctx *ctx, double delta, int nterms, susp_wall_values *out,
                    susp_wall_exact_info *info) {
  SUSP_CHECK(ctx, out, SUSP_ERR_INTERNAL, "NULL argument");
  SUSP_CHECK(ctx, delta > 0.0 && isfinite(delta), SUSP_ERR_INPUT,
             "sphere-wall gap delta = %g must be positive", delta);
  const long double al = acoshl(1.0L + (long double)delta);
  int N = nterms > 0 ? nterms : (int)(40.0L / al) + 40;
  SUSP_CHECK(ctx, N <= 50000000, SUSP_ERR_INPUT, "sphere-wall series: %d terms", N);
  wall_work w = {.N = N};
  int rc = susp_calloc(ctx, (size_t)N, sizeof(double), &w.dl);
  if (!rc) rc = susp_calloc(ctx, (size_t)N, sizeof(double), &w.d);
  if (!rc) rc = susp_calloc(ctx, (size_t)N, sizeof(double), &w.du);
  if (!rc) rc = susp_calloc(ctx, (size_t)N, sizeof(double), &w.b);
  if (!rc) rc = susp_calloc(ctx, (size_t)N + 3, sizeof(long double), &w.A);
  if (!rc) rc = susp_calloc(ctx, (size_t)N + 3, sizeof(long double), &w.k);
  if (!rc) rc = susp_calloc(ctx, (size_t)N + 3, sizeof(long double), &w.lam);
  double ft = 0.0, gt = 0.0, fr = 0.0, gr = 0.0, a1t = 0.0, a1r = 0.0;
  if (!rc) rc = wall_parallel(ctx, &w, al, 0, &ft, &gt, &a1t);
  if (!rc) rc = wall_parallel(ctx, &w, al, 1, &fr, &gr, &a1r);
  susp_free(&w.dl);
  susp_free(&w.d);
  susp_free(&w.du);
  susp_free(&w.b);
  susp_free(&w.A);
  susp_free(&w.k);
  susp_free(&w.lam);
  SUSP_CALL(ctx, rc);
  const int nsum = 4 * N + 100; /* the two plain sums stop on their own exponential rule */
  out->f[SUSP_WALL_FN] = (double)wall_brenner(al, nsum);
  out->f[SUSP_WALL_FTT] = ft;
  out->f[SUSP_WALL_FRT] = gt;
  out->f[SUSP_WALL_FRR] = gr;
  out->f[SUSP_WALL_FNR] = (double)wall_jeffery(al, nsum);
  if (info) {
    info->nterms = N;
    info->f_tr = 0.75 * fr; /* D&O's F is normalised by 6 pi mu a^2 Omega, f_rt by 8 pi ... */
    info->a1_rot = a1r;
  }
  return SUSP_OK;
}

void susp_wall_singular(double delta, susp_wall_values *out) {
  const double lg = log(delta);
  out->f[SUSP_WALL_FN] = 1.0 / delta - 0.2 * lg;
  out->f[SUSP_WALL_FTT] = -8.0 / 15.0 * lg;
  out->f[SUSP_WALL_FRT] = -0.1 * lg;
  out->f[SUSP_WALL_FRR] = -0.4 * lg;
  out->f[SUSP_WALL_FNR] = 0.0;
}

void susp_wall_asymptotic(double delta, susp_wall_values *out) {
  const double zeta3 = 1.2020569031595942;
  susp_wall_singular(delta, out);
  out->f[SUSP_WALL_FN] += SUSP_WALL_C_N;
  out->f[SUSP_WALL_FTT] += SUSP_WALL_C_TT;
  out->f[SUSP_WALL_FRT] += SUSP_WALL_C_RT;
  out->f[SUSP_WALL_FRR] += SUSP_WALL_C_RR;
  /* sinh^3 a sum csch^3(n a) - zeta(3) ~ a^2 [zeta(3)/2 + int_a (x^3/sinh^3 x - 1) dx / x^3]
   * ~ -(a^2 / 2) ln(1/a) with a^2 = 2 delta: (1/2) delta ln delta + O(delta) */
  out->f[SUSP_WALL_FNR] = zeta3 + 0.5 * delta * log(delta);
}

void susp_wall_far(double delta, susp_wall_values *out) {
  const double s = 1.0 / (1.0 + delta), s3 = s * s * s, s4 = s3 * s;
  out->f[SUSP_WALL_FN] = 1.0 / (1.0 - 9.0 / 8.0 * s + 0.5 * s3);
  out->f[SUSP_WALL_FTT] =
      1.0 / (1.0 - 9.0 / 16.0 * s + 0.125 * s3 - 45.0 / 256.0 * s4 - s4 * s / 16.0);
  out->f[SUSP_WALL_FRT] = 3.0 / 32.0 * s4;
  out->f[SUSP_WALL_FRR] = 1.0 + 5.0 / 16.0 * s3;
  out->f[SUSP_WALL_FNR] = 1.0 + 0.125 * s3;
}

void susp_wall_matrix(const susp_wall_values *v, double a, const double n[3], double *r) {
  const double ct = 6.0 * M_PI * a, cc = 8.0 * M_PI * a * a, cr = 8.0 * M_PI * a * a * a;
  for (int q = 0; q < 36; q++)
    r[q] = 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      const double nn = n[i] * n[j], par = (i == j) - nn;
      r[6 * i + j] = ct * (v->f[SUSP_WALL_FN] * nn + v->f[SUSP_WALL_FTT] * par);
      r[6 * (i + 3) + j + 3] = cr * (v->f[SUSP_WALL_FNR] * nn + v->f[SUSP_WALL_FRR] * par);
    }
  /* F = -8 pi mu a^2 f_rt (n x Omega): r_{U Omega} = cc f_rt N, N_ij = eps_ikj n_k, so that
   * N w = n x w; r_{Omega U} = r_{U Omega}^T (then T = +cc f_rt n x U). */
  const double N[9] = {0.0, -n[2], n[1], n[2], 0.0, -n[0], -n[1], n[0], 0.0};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      r[6 * i + j + 3] = cc * v->f[SUSP_WALL_FRT] * N[3 * i + j];
      r[6 * (j + 3) + i] = r[6 * i + j + 3];
    }
}
