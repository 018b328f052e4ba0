/* Per size ratio: series coefficients c_m, residuals r_m = c_m - a_m after the singular model,
 * regularised sums and the order-one constants. */
#include <math.h>

#include "error.h"
#include "resistance_impl.h"

struct susp_res_pair {
  double lambda;
  int kmax;
  /* r[f][member][m], m = 0..kmax (zero off the member's parity); owned */
  double *r[SUSP_RES_NFAMILY][SUSP_RES_NMEMBER];
  double h[SUSP_RES_NFAMILY][SUSP_RES_NMEMBER][3]; /* bracket singular coefficients */
  double pref[SUSP_RES_NFAMILY][SUSP_RES_NMEMBER];
  int parity[SUSP_RES_NFAMILY][SUSP_RES_NMEMBER];
  double cst[SUSP_RES_NFAMILY][SUSP_RES_NMEMBER]; /* bracket constant at contact */
  /* Power-law tail of the full sum (res_tail), precomputed: w[j] = r_top (top/m)^p for
   * m = top + 2 (j + 1), j < ntail; NULL where no tail is added. owned */
  double *tw[SUSP_RES_NFAMILY][SUSP_RES_NMEMBER];
  int ntail[SUSP_RES_NFAMILY][SUSP_RES_NMEMBER], ttop[SUSP_RES_NFAMILY][SUSP_RES_NMEMBER];
};

static int res_member_is12(int m) {
  return m == SUSP_RES_12 || m == SUSP_RES_21;
}
static double res_member_lambda(int m, double lambda) {
  return (m == SUSP_RES_21 || m == SUSP_RES_22) ? 1.0 / lambda : lambda;
}

/* c_m = f_m / (2(1+l))^m = scale sum_q X_q a^(m-q) b^q l^(shift (m mod 2)), a = 1/(1+l),
 * b = l/(1+l): Horner in l, then times a^m, all in long double. */
static long double res_cm(const susp_res_twin *tw, susp_res_family f, int m, double l) {
  const res_family_spec *sp = res_family_spec_get(f);
  const long double *x = res_twin_poly(tw, f, m);
  long double L = (long double)l, acc = 0.0L;
  for (int q = m; q >= 0; q--)
    acc = acc * L + x[q];
  acc *= powl(1.0L / (1.0L + L), (long double)m) * (long double)sp->scale;
  if (sp->shift && (m % 2)) acc *= L;
  return acc;
}

static double res_tail(const double *r, int par, int n, double y);
static int res_tail_fit(const double *r, int par, int n, int *top_out, double *pw_out);

static int res_pair_member(susp_ctx *ctx, const susp_res_twin *tw, susp_res_pair *p,
                           susp_res_family f, int mem) {
  const res_family_spec *sp = res_family_spec_get(f);
  int m12 = res_member_is12(mem);
  double l = res_member_lambda(mem, p->lambda);
  int par = m12 ? 1 - sp->par11 : sp->par11;
  p->parity[f][mem] = par;
  p->pref[f][mem] = res_member_pref(f, m12, l);
  res_bracket_singular(f, m12, l, p->h[f][mem]);
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)p->kmax + 1, sizeof(double), &p->r[f][mem]));
  long double sum = 0.0L;
  for (int m = par; m <= p->kmax; m += 2) {
    long double r = res_cm(tw, f, m, l) - (long double)res_model_coeff(par, p->h[f][mem], m);
    p->r[f][mem][m] = (double)r;
    sum += r;
  }
  p->cst[f][mem] =
      (double)sum + res_tail(p->r[f][mem], par, p->kmax, 1.0) + res_model_const(par, p->h[f][mem]);
  int top;
  double pw;
  if (res_tail_fit(p->r[f][mem], par, p->kmax, &top, &pw)) {
    int nt = (64 * p->kmax - top) / 2;
    SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nt, sizeof(double), &p->tw[f][mem]));
    for (int j = 0; j < nt; j++)
      p->tw[f][mem][j] = (double)((long double)p->r[f][mem][top] *
                                  powl((long double)top / (top + 2 * (j + 1)), (long double)pw));
    p->ntail[f][mem] = nt;
    p->ttop[f][mem] = top;
  }
  SUSP_CHECK(ctx, isfinite(p->cst[f][mem]), SUSP_ERR_NONFINITE,
             "resistance series %s member %d not finite at lambda %g", susp_res_family_name(f), mem,
             p->lambda);
  return SUSP_OK;
}

int susp_res_pair_create(susp_ctx *ctx, const susp_res_twin *twin, double lambda,
                         susp_res_pair **out) {
  SUSP_CHECK(ctx, out && twin, SUSP_ERR_INTERNAL, "NULL argument");
  SUSP_CHECK(ctx, lambda > 0.0 && isfinite(lambda), SUSP_ERR_INPUT,
             "size ratio lambda = %g must be positive", lambda);
  susp_res_pair *p = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *p, &p));
  p->lambda = lambda;
  p->kmax = susp_res_twin_kmax(twin);
  *out = p;
  for (int f = 0; f < SUSP_RES_NFAMILY; f++) {
    if (res_family_spec_get((susp_res_family)f)->src == RES_SRC_NONE) continue;
    for (int mem = 0; mem < SUSP_RES_NMEMBER; mem++) {
      int rc = res_pair_member(ctx, twin, p, (susp_res_family)f, mem);
      if (rc) {
        susp_res_pair_destroy(out);
        return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, "member");
      }
    }
  }
  return SUSP_OK;
}

void susp_res_pair_destroy(susp_res_pair **pair) {
  if (!pair || !*pair) return;
  for (int f = 0; f < SUSP_RES_NFAMILY; f++)
    for (int m = 0; m < SUSP_RES_NMEMBER; m++) {
      susp_free(&(*pair)->r[f][m]);
      susp_free(&(*pair)->tw[f][m]);
    }
  susp_free(pair);
}

double susp_res_pair_lambda(const susp_res_pair *pair) {
  return pair->lambda;
}

static int res_avail(susp_res_family f) {
  return res_family_spec_get(f)->src != RES_SRC_NONE;
}

/* Residual sum sum_{m <= n} r_m y^m (Horner over the member's parity). */
static double res_resid_sum(const double *r, int par, int n, double y) {
  int top = n - ((n - par) % 2 + 2) % 2;
  long double acc = 0.0L, y2 = (long double)y * (long double)y;
  for (int m = top; m >= par; m -= 2)
    acc = acc * y2 + (long double)r[m];
  if (par) acc *= (long double)y;
  return (double)acc;
}

/* Tail of the residual sum beyond the last retained term n: the residuals decay as a power
 * r_m ~ C m^-p (p = 3 for the (1-y^2)^2 log(1-y^2) behaviour left after the subtraction);
 * C and p are fitted to the last three residuals of the parity and the tail summed to
 * m = 64n. Skipped unless the fit is a clean power law (same sign, p in [2.5, 4.5] and stable
 * to 5% over the last three): in practice it acts on X^C, whose residuals are a clean m^-3
 * (tests/validation/test_resistance_exact.c: 100x smaller error against Jeffery's solution). */
static int res_tail_fit(const double *r, int par, int n, int *top_out, double *pw_out) {
  int top = n - ((n - par) % 2 + 2) % 2;
  *top_out = top;
  if (top < 20) return 0;
  double r0 = r[top - 4], r1 = r[top - 2], r2 = r[top];
  if (r0 == 0.0 || r1 == 0.0 || r2 == 0.0 || (r1 > 0) != (r2 > 0) || (r0 > 0) != (r2 > 0)) return 0;
  double pw = log(r1 / r2) / log((double)top / (top - 2));
  double pw0 = log(r0 / r1) / log((double)(top - 2) / (top - 4));
  if (!(pw >= 2.5 && pw <= 4.5) || fabs(pw - pw0) > 0.05 * pw) return 0;
  *pw_out = pw;
  return 1;
}

static double res_tail(const double *r, int par, int n, double y) {
  int top;
  double pw;
  if (!res_tail_fit(r, par, n, &top, &pw)) return 0.0;
  double r2 = r[top];
  long double acc = 0.0L, ym = powl((long double)y, (long double)top);
  for (int m = top + 2; m <= 64 * n; m += 2) {
    ym *= (long double)y * (long double)y;
    acc += (long double)r2 * powl((long double)top / m, (long double)pw) * ym;
    if (ym < 1e-30L) break;
  }
  return (double)acc;
}

/* res_tail of the full sum with the precomputed weights (same terms, same cut-off). */
static double res_tail_fast(const susp_res_pair *p, int f, int m, double y) {
  const double *w = p->tw[f][m];
  double y2 = y * y, ym = pow(y, p->ttop[f][m]), acc = 0.0;
  for (int j = 0; j < p->ntail[f][m]; j++) {
    ym *= y2;
    acc += w[j] * ym;
    if (ym < 1e-30) break;
  }
  return acc;
}

int susp_res_pair_series(susp_ctx *ctx, const susp_res_pair *pair, double xi, int nterms,
                         susp_res_values *out) {
  SUSP_CHECK(ctx, xi > 0.0 && isfinite(xi), SUSP_ERR_INPUT, "gap xi = %g must be positive", xi);
  int n = (nterms <= 0 || nterms > pair->kmax) ? pair->kmax : nterms;
  double y = 2.0 / (2.0 + xi);
  for (int f = 0; f < SUSP_RES_NFAMILY; f++) {
    out->avail[f] = res_avail((susp_res_family)f);
    for (int m = 0; m < SUSP_RES_NMEMBER; m++) {
      if (!out->avail[f]) {
        out->v[f][m] = NAN;
        continue;
      }
      int par = pair->parity[f][m];
      double b = res_bracket_model(par, pair->h[f][m], y) + res_resid_sum(pair->r[f][m], par, n, y);
      if (n < pair->kmax)
        b += res_tail(pair->r[f][m], par, n, y);
      else if (pair->tw[f][m])
        b += res_tail_fast(pair, f, m, y);
      out->v[f][m] = pair->pref[f][m] * b;
    }
  }
  return SUSP_OK;
}

int susp_res_pair_asymptotic(susp_ctx *ctx, const susp_res_pair *pair, double xi,
                             susp_res_values *out) {
  SUSP_CHECK(ctx, xi > 0.0 && isfinite(xi), SUSP_ERR_INPUT, "gap xi = %g must be positive", xi);
  double lg = log(1.0 / xi);
  for (int f = 0; f < SUSP_RES_NFAMILY; f++) {
    out->avail[f] = res_avail((susp_res_family)f);
    for (int m = 0; m < SUSP_RES_NMEMBER; m++) {
      const double *h = pair->h[f][m];
      out->v[f][m] = out->avail[f] ? pair->pref[f][m] *
                                         (h[0] / xi + h[1] * lg + h[2] * xi * lg + pair->cst[f][m])
                                   : NAN;
    }
  }
  return SUSP_OK;
}

void susp_res_pair_constants(const susp_res_pair *pair, susp_res_values *out) {
  for (int f = 0; f < SUSP_RES_NFAMILY; f++) {
    out->avail[f] = res_avail((susp_res_family)f);
    for (int m = 0; m < SUSP_RES_NMEMBER; m++)
      out->v[f][m] = out->avail[f] ? pair->pref[f][m] * pair->cst[f][m] : NAN;
  }
}

double susp_res_pair_tail(const susp_res_pair *pair, susp_res_family f, int member, double xi) {
  if (!res_avail(f)) return NAN;
  double y = 2.0 / (2.0 + xi), s = 0.0;
  const double *r = pair->r[f][member];
  for (int m = pair->kmax - 19; m <= pair->kmax; m++)
    if (m >= 0) s += r[m] * pow(y, m);
  return fabs(pair->pref[f][member] * s);
}

double susp_res_pair_residual(const susp_res_pair *pair, susp_res_family f, int member, int m) {
  if (!res_avail(f) || m < 0 || m > pair->kmax) return NAN;
  return pair->r[f][member][m];
}

double susp_res_far_series(const susp_res_twin *twin, susp_res_family f, int member, double lambda,
                           double xi, int kmax) {
  if (!res_avail(f)) return NAN;
  int m12 = res_member_is12(member);
  double l = res_member_lambda(member, lambda);
  /* reference sphere of radius 1, the other l: r = (1 + l)(1 + xi/2), t = a_ref/(2r) */
  double t = 1.0 / (2.0 * (1.0 + l) * (1.0 + 0.5 * xi)), s = 0.0, tk = 1.0;
  int mem = m12 ? SUSP_RES_12 : SUSP_RES_11;
  for (int k = 0; k <= kmax && k <= susp_res_twin_kmax(twin); k++, tk *= t)
    s += susp_res_twin_fk(twin, f, mem, k, l) * tk;
  return res_member_pref(f, m12, l) * s;
}
