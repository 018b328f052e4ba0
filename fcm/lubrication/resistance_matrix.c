/* Two-body grand resistance matrix from the scalar functions (METHOD.md sec. 1c; Kim &
 * Karrila 1991 ch. 11 tensor forms), and its eigenvalues for the positive-definiteness check.
 *
 * Row particle p, column particle q, member (p, q); d_p = (x_other - x_p)/r is the line of
 * centres seen from the row particle (d for p = 0, -d for p = 1), which is how members 21 and
 * 22 of the odd families are defined (docs/resistance.md). With sp = a_p + a_q (mu = 1):
 *   F_p = A U_q,  A_ij = 3 pi sp (X^A d_i d_j + Y^A (delta_ij - d_i d_j))
 *   T_p = B U_q,  B_ij = pi sp^2 Y^B eps_ijk d_k
 *   T_p = C Om_q, C like A with pi sp^3 X^C, Y^C
 *   S_p = -pi sp^2 G_ijk U_k,  G_ijk = X^G (d_i d_j - delta_ij/3) d_k
 *                                      + Y^G (d_i delta_jk + d_j delta_ik - 2 d_i d_j d_k)
 *   S_p = -pi sp^3 H_ijk Om_k, H_ijk = Y^H (eps_ikl d_l d_j + eps_jkl d_l d_i)
 *   S_p = (5/6) pi sp^3 M_ijkl E_kl,  M = X^M d0 + Y^M d1 + Z^M d2 (METHOD.md sec. 1c)
 * (E the imposed strain, i.e. minus the disturbance strain the FCM mobility returns). The
 * blocks above the diagonal of each particle pair (F from Om and E, T from E) follow from the
 * symmetry of the grand resistance (reciprocal theorem: B~^ab_ij = B^ba_ji, likewise G, H).
 * These are exactly the inverse of the FCM read-out (rf_readout in resistance_fcm.c), which
 * tests/validation/test_resistance_pd.c checks by rebuilding the inverted FCM mobility. */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "error.h"
#include "resistance_impl.h"

enum { RM_N = SUSP_RES_MAT_N, RM_P = SUSP_RES_MAT_N / 2 };

void res_strain_basis(int a, double t[3][3]) {
  memset(t, 0, 9 * sizeof(double));
  const double h = M_SQRT1_2;
  switch (a) {
  case 0:
    t[0][1] = t[1][0] = h;
    break;
  case 1:
    t[0][2] = t[2][0] = h;
    break;
  case 2:
    t[1][2] = t[2][1] = h;
    break;
  case 3:
    t[0][0] = h;
    t[1][1] = -h;
    break;
  default:
    t[0][0] = t[1][1] = -1.0 / sqrt(6.0);
    t[2][2] = 2.0 / sqrt(6.0);
    break;
  }
}

static double rm_kd(int i, int j) {
  return i == j ? 1.0 : 0.0;
}
static double rm_eps(int i, int j, int k) {
  return (double)((i - j) * (j - k) * (k - i)) / 2.0;
}

static double rm_g(double xg, double yg, const double *d, int i, int j, int k) {
  return xg * (d[i] * d[j] - rm_kd(i, j) / 3.0) * d[k] +
         yg * (d[i] * rm_kd(j, k) + d[j] * rm_kd(i, k) - 2.0 * d[i] * d[j] * d[k]);
}

static double rm_h(double yh, const double *d, int i, int j, int k) {
  double s = 0.0;
  for (int l = 0; l < 3; l++)
    s += rm_eps(i, k, l) * d[l] * d[j] + rm_eps(j, k, l) * d[l] * d[i];
  return yh * s;
}

static double rm_m(double xm, double ym, double zm, const double *d, int i, int j, int k, int l) {
  double dd = d[i] * d[j] * d[k] * d[l];
  double d0 = 1.5 * (d[i] * d[j] - rm_kd(i, j) / 3.0) * (d[k] * d[l] - rm_kd(k, l) / 3.0);
  double t1 = d[i] * rm_kd(j, l) * d[k] + d[j] * rm_kd(i, l) * d[k] + d[i] * rm_kd(j, k) * d[l] +
              d[j] * rm_kd(i, k) * d[l];
  double d1 = 0.5 * (t1 - 4.0 * dd);
  double d2 =
      0.5 * (rm_kd(i, k) * rm_kd(j, l) + rm_kd(j, k) * rm_kd(i, l) - rm_kd(i, j) * rm_kd(k, l) +
             d[i] * d[j] * rm_kd(k, l) + rm_kd(i, j) * d[k] * d[l] - t1 + dd);
  return xm * d0 + ym * d1 + zm * d2;
}

/* The strain-basis contractions of the pair's tensors, which depend on the line of centres d
 * alone (not on the scalar functions): G~[f][al][k] = t_al : G_f(d)[., ., k] (f = 0: the X^G
 * tensor, 1: the Y^G one), H~[al][k] = t_al : H(d)[., ., k] / Y^H, M~[f][al][be] = t_al : d_f :
 * t_be (f = 0, 1, 2: X^M, Y^M, Z^M). G is odd in d (so G~ flips sign for the second particle's
 * d_p = -d, exactly), H and M even (the same for both). Computed once per pair, instead of
 * once per member with the member's functions inside the sums: 4x fewer of the 81-term
 * contractions (susp_res_matrix was the largest part of fcm_lub_update; docs/accuracy_cost_fcm_
 * lubrication.md sec. 12). */
typedef struct rm_contract {
  double g[2][5][3], h[5][3], m[3][5][5];
} rm_contract;

static void rm_contractions(const double d[3], const double t[5][3][3], rm_contract *c) {
  memset(c, 0, sizeof *c);
  for (int al = 0; al < 5; al++) {
    for (int k = 0; k < 3; k++)
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
          c->g[0][al][k] += t[al][i][j] * rm_g(1.0, 0.0, d, i, j, k);
          c->g[1][al][k] += t[al][i][j] * rm_g(0.0, 1.0, d, i, j, k);
          c->h[al][k] += t[al][i][j] * rm_h(1.0, d, i, j, k);
        }
    for (int be = 0; be < 5; be++)
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
          for (int k = 0; k < 3; k++)
            for (int l = 0; l < 3; l++) {
              const double tt = t[al][i][j] * t[be][k][l];
              if (tt == 0.0) continue;
              c->m[0][al][be] += tt * rm_m(1.0, 0.0, 0.0, d, i, j, k, l);
              c->m[1][al][be] += tt * rm_m(0.0, 1.0, 0.0, d, i, j, k, l);
              c->m[2][al][be] += tt * rm_m(0.0, 0.0, 1.0, d, i, j, k, l);
            }
  }
}

void susp_res_matrix(const susp_res_values *v, double a1, double a2, const double d[3], double *r) {
  static const int mem[2][2] = {{SUSP_RES_11, SUSP_RES_12}, {SUSP_RES_21, SUSP_RES_22}};
  const double a[2] = {a1, a2}, pi = M_PI;
  double t[5][3][3];
  for (int b = 0; b < 5; b++)
    res_strain_basis(b, t[b]);
  rm_contract ct;
  rm_contractions(d, (const double(*)[3][3])t, &ct);
  memset(r, 0, sizeof(double) * RM_N * RM_N);
#define RM(i, j) r[(size_t)(i)*RM_N + (size_t)(j)]
  for (int p = 0; p < 2; p++)
    for (int q = 0; q < 2; q++) {
      int m = mem[p][q], rp = p * RM_P, cq = q * RM_P, rq = q * RM_P, cp = p * RM_P;
      double sp = a[p] + a[q], s2 = sp * sp, s3 = s2 * sp, dp[3];
      const double sg = p == 0 ? 1.0 : -1.0; /* d_p = sg d; G odd in d */
      for (int i = 0; i < 3; i++)
        dp[i] = p == 0 ? d[i] : -d[i];
      double xa = v->v[SUSP_RES_XA][m], ya = v->v[SUSP_RES_YA][m], yb = v->v[SUSP_RES_YB][m],
             xc = v->v[SUSP_RES_XC][m], yc = v->v[SUSP_RES_YC][m], xg = v->v[SUSP_RES_XG][m],
             yg = v->v[SUSP_RES_YG][m], yh = v->v[SUSP_RES_YH][m], xm = v->v[SUSP_RES_XM][m],
             ym = v->v[SUSP_RES_YM][m], zm = v->v[SUSP_RES_ZM][m];
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
          double dd = dp[i] * dp[j], o = rm_kd(i, j) - dd, b = 0.0;
          RM(rp + i, cq + j) = 3.0 * pi * sp * (xa * dd + ya * o);
          RM(rp + 3 + i, cq + 3 + j) = pi * s3 * (xc * dd + yc * o);
          for (int k = 0; k < 3; k++)
            b += rm_eps(i, j, k) * dp[k];
          RM(rp + 3 + i, cq + j) = pi * s2 * yb * b; /* T_p from U_q */
          RM(cq + j, rp + 3 + i) = pi * s2 * yb * b; /* F_q from Om_p (transpose) */
        }
      for (int al = 0; al < 5; al++) {
        for (int k = 0; k < 3; k++) {
          const double g = sg * (xg * ct.g[0][al][k] + yg * ct.g[1][al][k]);
          const double h = yh * ct.h[al][k];
          RM(rp + 6 + al, cq + k) = -pi * s2 * g;     /* S_p from U_q */
          RM(rq + k, cp + 6 + al) = -pi * s2 * g;     /* F_q from E_p */
          RM(rp + 6 + al, cq + 3 + k) = -pi * s3 * h; /* S_p from Om_q */
          RM(rq + 3 + k, cp + 6 + al) = -pi * s3 * h; /* T_q from E_p */
        }
        for (int be = 0; be < 5; be++) {
          const double s = xm * ct.m[0][al][be] + ym * ct.m[1][al][be] + zm * ct.m[2][al][be];
          RM(rp + 6 + al, cq + 6 + be) = 5.0 / 6.0 * pi * s3 * s;
        }
      }
    }
#undef RM
}

int susp_res_matrix_eig(susp_ctx *ctx, const double *r, const double *ref, double *w, double *z) {
  double a[RM_N * RM_N], sc[RM_N];
  const double *dg = ref ? ref : r;
  for (int i = 0; i < RM_N; i++) {
    double g = dg[(size_t)i * RM_N + (size_t)i];
    SUSP_CHECK(ctx, g > 0.0 && isfinite(g), SUSP_ERR_NONFINITE,
               "resistance matrix diagonal %d = %g not positive", i, g);
    sc[i] = 1.0 / sqrt(g);
  }
  for (int i = 0; i < RM_N; i++)
    for (int j = 0; j < RM_N; j++)
      a[i * RM_N + j] = 0.5 * (r[i * RM_N + j] + r[j * RM_N + i]) * sc[i] * sc[j];
  lapack_int info = LAPACKE_dsyev(LAPACK_ROW_MAJOR, z ? 'V' : 'N', 'U', RM_N, a, RM_N, w);
  SUSP_CHECK(ctx, info == 0, SUSP_ERR_NOT_CONVERGED, "dsyev failed (info %d)", (int)info);
  if (z) memcpy(z, a, sizeof a); /* column k of z: eigenvector of w[k] (scaled variables) */
  return SUSP_OK;
}
