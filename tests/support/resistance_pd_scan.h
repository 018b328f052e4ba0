/* Positive-definiteness scan of the two-body resistance matrices of one size ratio, shared by
 * tests/validation/test_resistance_pd.c (sampled) and tests/slow/test_resistance_pd_scan.c
 * (every table node). Exact: regularised twin-multipole sums; FCM: the directly inverted pair
 * mobility; correction: exact - FCM (the eq. 6.2.7 taper is a non-negative scalar, so it does
 * not change the sign of any eigenvalue below the cut-off). Eigenvalues of D R D with
 * D = diag(R)^-1/2 for the exact and FCM matrices themselves, and for the correction with
 * D = diag(R_self)^-1/2, R_self the isolated spheres' resistance (6 pi a, 8 pi a^3,
 * (20/3) pi a^3): an eigenvalue -e then means that the correction removes a fraction e of the
 * isolated-sphere resistance along that mode, so M_self^-1 + R^L (METHOD.md sec. 1d) stays
 * positive definite for a pair while e < 1. */
#ifndef SUSP_TEST_RESISTANCE_PD_SCAN_H
#define SUSP_TEST_RESISTANCE_PD_SCAN_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "resistance.h"

/* Lower bound asserted on the smallest scaled correction eigenvalue (docs/resistance.md:
 * the correction is indefinite; this is the size the full scan found, rounded up). */
#define RES_PD_CORR_FLOOR (-0.05)
#define RES_PD_XI_MIN 1e-6
#define RES_PD_XI_MAX 4.0
#define RES_PD_XI_C 0.8

typedef struct res_pd_report {
  double lambda;
  int n, n_neg; /* gaps scanned; gaps below xi_c with a negative correction eigenvalue */
  double min_exact, xi_exact, min_fcm, xi_fcm;
  double min_corr, xi_corr; /* most negative correction eigenvalue below xi_c and where */
  double neg_lo, neg_hi;    /* range of gaps (below xi_c) where the correction is indefinite */
  double min_corr_all, xi_corr_all; /* the same over the whole range (no taper) */
  char vec[160];                    /* leading components of the eigenvector of min_corr */
} res_pd_report;

static void res_pd_label(int i, char *buf, size_t n) {
  static const char *const part[] = {"Ux",  "Uy",  "Uz",  "Wx",     "Wy",  "Wz",
                                     "Exy", "Exz", "Eyz", "Exx-yy", "E2zz"};
  snprintf(buf, n, "%s%d", part[i % 11], i / 11 + 1);
}

static void res_pd_describe(const double *z, int col, char *out, size_t n) {
  int used[SUSP_RES_MAT_N] = {0};
  out[0] = '\0';
  for (int k = 0; k < 4; k++) {
    int best = -1;
    for (int i = 0; i < SUSP_RES_MAT_N; i++)
      if (!used[i] &&
          (best < 0 || fabs(z[i * SUSP_RES_MAT_N + col]) > fabs(z[best * SUSP_RES_MAT_N + col])))
        best = i;
    used[best] = 1;
    if (fabs(z[best * SUSP_RES_MAT_N + col]) < 0.05) break;
    char lab[16], item[40];
    res_pd_label(best, lab, sizeof lab);
    snprintf(item, sizeof item, "%s%+.2f %s", k ? " " : "", z[best * SUSP_RES_MAT_N + col], lab);
    strncat(out, item, n - strlen(out) - 1);
  }
}

static int res_pd_scan(susp_ctx *ctx, const susp_res_twin *tw, double lambda, int ngap,
                       res_pd_report *rep) {
  enum { N = SUSP_RES_MAT_N };
  const double d[3] = {0.0, 0.0, 1.0};
  susp_res_pair *p = NULL;
  int rc = susp_res_pair_create(ctx, tw, lambda, &p);
  if (rc) return rc;
  memset(rep, 0, sizeof *rep);
  rep->lambda = lambda;
  rep->n = ngap;
  rep->min_exact = rep->min_fcm = rep->min_corr = rep->min_corr_all = INFINITY;
  rep->neg_lo = INFINITY;
  double u0 = log(RES_PD_XI_MIN), du = (log(RES_PD_XI_MAX) - u0) / (ngap - 1);
  static double re[N * N], rf[N * N], rc_[N * N], z[N * N], rs[N * N];
  memset(rs, 0, sizeof rs);
  for (int q = 0; q < 2; q++) {
    double a = q ? lambda : 1.0;
    for (int k = 0; k < 11; k++)
      rs[(q * 11 + k) * (N + 1)] =
          k < 3 ? 6 * M_PI * a : (k < 6 ? 8 : 20.0 / 3.0) * M_PI * a * a * a;
  }
  for (int i = 0; i < ngap && !rc; i++) {
    double xi = exp(u0 + i * du), w[N];
    susp_res_values v;
    rc = susp_res_pair_series(ctx, p, xi, 0, &v);
    if (!rc) rc = susp_res_fcm_matrix(ctx, lambda, xi, rf);
    if (rc) break;
    susp_res_matrix(&v, 1.0, lambda, d, re);
    if ((rc = susp_res_matrix_eig(ctx, re, NULL, w, NULL))) break;
    if (w[0] < rep->min_exact) rep->min_exact = w[0], rep->xi_exact = xi;
    if ((rc = susp_res_matrix_eig(ctx, rf, NULL, w, NULL))) break;
    if (w[0] < rep->min_fcm) rep->min_fcm = w[0], rep->xi_fcm = xi;
    for (int k = 0; k < N * N; k++)
      rc_[k] = re[k] - rf[k];
    if ((rc = susp_res_matrix_eig(ctx, rc_, rs, w, z))) break;
    if (w[0] < rep->min_corr_all) rep->min_corr_all = w[0], rep->xi_corr_all = xi;
    if (xi < RES_PD_XI_C && w[0] < -1e-10) {
      rep->n_neg++;
      rep->neg_lo = fmin(rep->neg_lo, xi);
      rep->neg_hi = fmax(rep->neg_hi, xi);
    }
    if (xi < RES_PD_XI_C && w[0] < rep->min_corr) {
      rep->min_corr = w[0], rep->xi_corr = xi;
      res_pd_describe(z, 0, rep->vec, sizeof rep->vec);
    }
  }
  susp_res_pair_destroy(&p);
  return rc;
}

static void res_pd_print(const res_pd_report *r) {
  printf("lambda %.2f (%d gaps): min eig exact %.3e (xi %.2e), fcm %.3e (xi %.2e); "
         "correction below xi_c: min %.3e at xi %.3e [%s], indefinite at %d gaps in "
         "[%.2e, %.2e]; whole range min %.3e at xi %.3e\n",
         r->lambda, r->n, r->min_exact, r->xi_exact, r->min_fcm, r->xi_fcm, r->min_corr, r->xi_corr,
         r->vec, r->n_neg, r->n_neg ? r->neg_lo : 0.0, r->n_neg ? r->neg_hi : 0.0, r->min_corr_all,
         r->xi_corr_all);
  fflush(stdout);
}

#endif
