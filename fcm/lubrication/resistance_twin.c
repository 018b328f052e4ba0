/* Twin-multipole numbers of two spheres from the recurrence relations of Jeffrey & Onishi
 * (1984, J. Fluid Mech. 139) and Jeffrey (1992, Phys. Fluids A 4). The numbers P_npq, V_npq,
 * Q_npq do not depend on the size ratio; the series coefficients are
 * f_k(lambda) = scale 2^k sum_q X_{n(k-q)q} lambda^(q + shift (k mod 2)).
 * Sums run in long double: the recurrences mix signs and the largest k need the headroom. */
#include <math.h>
#include <stdlib.h>

#include "error.h"
#include "resistance_impl.h"

struct susp_res_twin {
  int kmax;
  /* poly[src][which][k(k+1)/2 + q]: which = 0 P1, 1 Q1, 2 P2, 3 Q2; owned */
  long double *poly[RES_NSRC][4];
};

/* Storage of P_npq for p + q <= K, 1 <= n <= p + 2 (nonzero entries need n <= p + 1 except
 * the initial value at p = q = 0). */
typedef struct res_grid {
  int K;
  size_t *off; /* [K+1][K+1], offset of (p, q) */
  size_t size;
  long double *P, *V, *Q;
  long double *binom; /* [2K+4][2K+4] Pascal triangle */
  long double *cf;    /* [K+3][K+3][RES_NCF] recurrence coefficients of (n, s), binomial included */
} res_grid;

/* Coefficients of the recurrences, tabulated per (n, s) (divisions out of the inner loop). */
enum {
  CF_A1,
  CF_A2,
  CF_A3,
  CF_AV,
  CF_T1,
  CF_T2,
  CF_T3,
  CF_T4,
  CF_TV,
  CF_Q1,
  CF_Q2,
  CF_R1,
  RES_NCF
};

static inline int res_nmax(int p) {
  return p + 2;
}

static long double res_get(const res_grid *g, const long double *a, int n, int p, int q) {
  if (p < 0 || q < 0 || p + q > g->K || n < 1 || n > res_nmax(p)) return 0.0L;
  return a[g->off[(size_t)p * (size_t)(g->K + 1) + (size_t)q] + (size_t)(n - 1)];
}

static long double *res_at(res_grid *g, long double *a, int n, int p, int q) {
  return &a[g->off[(size_t)p * (size_t)(g->K + 1) + (size_t)q] + (size_t)(n - 1)];
}

static long double res_binom(const res_grid *g, int n, int k) {
  int w = 2 * g->K + 4;
  if (k < 0 || k > n || n >= w) return 0.0L;
  return g->binom[(size_t)n * (size_t)w + (size_t)k];
}

static void res_grid_free(res_grid *g) {
  susp_free(&g->off);
  susp_free(&g->P);
  susp_free(&g->V);
  susp_free(&g->Q);
  susp_free(&g->binom);
  susp_free(&g->cf);
}

static const long double *res_cf(const res_grid *g, int n, int s) {
  return &g->cf[((size_t)n * (size_t)(g->K + 3) + (size_t)s) * RES_NCF];
}

static void res_coeffs_ns(const res_grid *g, int n, int s, long double *c) {
  long double ln = (long double)n, ls = (long double)s;
  long double ba = res_binom(g, n + s, n), bt = res_binom(g, n + s, n + 1);
  c[CF_A1] = ba * ln * (2 * ln + 1) * (2 * ln * ls - ln - ls + 2) /
             (2 * (ln + 1) * (2 * ls - 1) * (ln + ls));
  c[CF_A2] = ba * ln * (2 * ln - 1) / (2 * (ln + 1));
  c[CF_A3] = ba * ln * (4 * ln * ln - 1) / (2 * (ln + 1) * (2 * ls + 1));
  c[CF_AV] = ba * 2 * ln / ((ln + 1) * (2 * ln + 3));
  c[CF_T1] = bt * (2 * ln + 1) / (2 * (ln + 1)) *
             (3 * (ln + ls) - (ln * ls + 1) * (2 * ln * ls - ls - ln + 2)) /
             (ls * (ln + ls) * (2 * ls - 1));
  c[CF_T2] = bt * ln * (2 * ln - 1) / (2 * (ln + 1));
  c[CF_T3] = bt * ln * (4 * ln * ln - 1) / (2 * (ln + 1) * (2 * ls + 1));
  c[CF_T4] = bt * 2 * (4 * ln * ln - 1) / (3 * (ln + 1));
  c[CF_TV] = bt * 2 * ln / ((ln + 1) * (2 * ln + 3));
  c[CF_Q1] = bt * ls / (ln + 1);
  c[CF_Q2] = bt * 3 / (2 * ln * ls * (ln + 1));
  c[CF_R1] = ba * ls / (ln + 1);
}

static int res_grid_coeffs(susp_ctx *ctx, res_grid *g) {
  size_t w = (size_t)g->K + 3;
  SUSP_CALL(ctx, susp_calloc(ctx, w * w * RES_NCF, sizeof(long double), &g->cf));
  for (int n = 1; n < (int)w; n++)
    for (int s = 1; s < (int)w; s++)
      res_coeffs_ns(g, n, s, &g->cf[((size_t)n * w + (size_t)s) * RES_NCF]);
  return SUSP_OK;
}

static int res_grid_alloc(susp_ctx *ctx, int K, res_grid *g) {
  *g = (res_grid){.K = K};
  int w = 2 * K + 4;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)(K + 1) * (size_t)(K + 1), sizeof(size_t), &g->off));
  size_t n = 0;
  for (int p = 0; p <= K; p++)
    for (int q = 0; p + q <= K; q++) {
      g->off[(size_t)p * (size_t)(K + 1) + (size_t)q] = n;
      n += (size_t)res_nmax(p);
    }
  g->size = n;
  SUSP_CALL(ctx, susp_calloc(ctx, n, sizeof(long double), &g->P));
  SUSP_CALL(ctx, susp_calloc(ctx, n, sizeof(long double), &g->V));
  SUSP_CALL(ctx, susp_calloc(ctx, n, sizeof(long double), &g->Q));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)w * (size_t)w, sizeof(long double), &g->binom));
  for (int i = 0; i < w; i++) {
    g->binom[(size_t)i * (size_t)w] = 1.0L;
    for (int k = 1; k <= i; k++)
      g->binom[(size_t)i * (size_t)w + (size_t)k] =
          g->binom[(size_t)(i - 1) * (size_t)w + (size_t)(k - 1)] +
          (k <= i - 1 ? g->binom[(size_t)(i - 1) * (size_t)w + (size_t)k] : 0.0L);
  }
  return res_grid_coeffs(ctx, g);
}

/* Every term reads an entry (s, p', .) with p' <= q - s, nonzero only for s <= p' + 2. */
static inline int res_smax(int n, int p, int q) {
  (void)n;
  (void)p;
  int b = (q + 2) / 2;
  return b < q ? b : q;
}

/* JO84 eqs. 3.6-3.7 (axisymmetric translation), signs and coefficients as verified against
 * the exact f_k of seed App. A.3 / JO84 Table 1 (tests/unit/test_resistance_twin.c):
 * P_npq = sum_s C(n+s,n) [ n(2n+1)(2ns-n-s+2)/(2(n+1)(2s-1)(n+s)) P_s(q-s)(p-n+1)
 *                          - n(2n-1)/(2(n+1)) P_s(q-s)(p-n-1)
 *                          - n(4n^2-1)/(2(n+1)(2s+1)) V_s(q-s-2)(p-n+1) ],
 * V_npq = P_npq - 2n/((n+1)(2n+3)) sum_s C(n+s,n) P_s(q-s)(p-n-1). */
static void res_axi_entry(res_grid *g, int n, int p, int q) {
  long double sp = 0.0L, sv = 0.0L;
  int smax = res_smax(n, p, q);
  for (int s = 1; s <= smax; s++) {
    const long double *c = res_cf(g, n, s);
    long double pm = res_get(g, g->P, s, q - s, p - n - 1);
    sp += c[CF_A1] * res_get(g, g->P, s, q - s, p - n + 1) - c[CF_A2] * pm -
          c[CF_A3] * res_get(g, g->V, s, q - s - 2, p - n + 1);
    sv += c[CF_AV] * pm;
  }
  *res_at(g, g->P, n, p, q) = sp;
  *res_at(g, g->V, n, p, q) = sp - sv;
}

/* JO84 sec. 4 (rotation about the line of centres): Q_npq = sum_s C(n+s,n) s/(n+1)
 * Q_s(q-s-1)(p-n) (each reflection of a rotlet-type field costs r^-(n+s+1)). */
static void res_rot_entry(res_grid *g, int n, int p, int q) {
  long double sq = 0.0L;
  int smax = res_smax(n, p, q);
  for (int s = 1; s <= smax; s++)
    sq += res_cf(g, n, s)[CF_R1] * res_get(g, g->Q, s, q - s - 1, p - n);
  *res_at(g, g->Q, n, p, q) = sq;
}

/* JO84 sec. 5 (transverse), verified against seed App. A.3 (Y^A, Y^B, Y^C, Y^G, Y^H):
 * P_npq = sum_s C(n+s,n+1) [ (2n+1)/(2(n+1)) (3(n+s)-(ns+1)(2ns-s-n+2))/(s(n+s)(2s-1))
 *             P_s(q-s)(p-n+1) + n(2n-1)/(2(n+1)) P_s(q-s)(p-n-1)
 *           + n(4n^2-1)/(2(n+1)(2s+1)) V_s(q-s-2)(p-n+1) - 2(4n^2-1)/(3(n+1)) Q_s(q-s-1)(p-n+1) ]
 * V_npq = P_npq + 2n/((n+1)(2n+3)) sum_s C(n+s,n+1) P_s(q-s)(p-n-1)
 * Q_npq = sum_s C(n+s,n+1) [ s/(n+1) Q_s(q-s-1)(p-n) - 3/(2ns(n+1)) P_s(q-s)(p-n) ]. */
static void res_tra_entry(res_grid *g, int n, int p, int q) {
  long double sp = 0.0L, sv = 0.0L, sq = 0.0L;
  int smax = res_smax(n, p, q);
  for (int s = 1; s <= smax; s++) {
    const long double *c = res_cf(g, n, s);
    long double pm = res_get(g, g->P, s, q - s, p - n - 1);
    sp += c[CF_T1] * res_get(g, g->P, s, q - s, p - n + 1) + c[CF_T2] * pm +
          c[CF_T3] * res_get(g, g->V, s, q - s - 2, p - n + 1) -
          c[CF_T4] * res_get(g, g->Q, s, q - s - 1, p - n + 1);
    sv += c[CF_TV] * pm;
    sq += c[CF_Q1] * res_get(g, g->Q, s, q - s - 1, p - n) -
          c[CF_Q2] * res_get(g, g->P, s, q - s, p - n);
  }
  *res_at(g, g->P, n, p, q) = sp;
  *res_at(g, g->V, n, p, q) = sp + sv;
  *res_at(g, g->Q, n, p, q) = sq;
}

/* Azimuthal order m = 2 (Jeffrey 1992, the Z^M problem), reconstructed here as the member
 * m = 2 of the family whose m = 0, 1 members are the recurrences above: binomial
 * C(n+s, n+m), P<->Q couplings proportional to m, and the P<-P coefficient
 * K_m = (2n+1) [(ns + m^2) X - 3 m^2 (n+s)] / (2(n+1) s (n+s)(2s-1)), X = 2ns - n - s + 2
 * (K_0 = A1, K_1 = -T1). With m = 2 (entries need n, s >= 2):
 * P_npq = sum_s C(n+s,n+2) [ K_2 P_s(q-s)(p-n+1) - n(2n-1)/(2(n+1)) P_s(q-s)(p-n-1)
 *          - n(4n^2-1)/(2(n+1)(2s+1)) V_s(q-s-2)(p-n+1) - 4(4n^2-1)/(3(n+1)) Q_s(q-s-1)(p-n+1) ]
 * V_npq = P_npq - 2n/((n+1)(2n+3)) sum_s C(n+s,n+2) P_s(q-s)(p-n-1)
 * Q_npq = -sum_s C(n+s,n+2) [ s/(n+1) Q_s(q-s-1)(p-n) + 3/(ns(n+1)) P_s(q-s)(p-n) ].
 * The sign of the Q<-Q term relative to P<-P alternates as it does from m = 0 to m = 1; the
 * other sign choice misses the independent Lamb's-method values by 2e-5 at s = 3, this one
 * agrees to 1e-8 (tests/validation/test_resistance_exact.c, test_zm_lamb). */
static void res_zm_entry(res_grid *g, int n, int p, int q) {
  long double sp = 0.0L, sv = 0.0L, sq = 0.0L, ln = (long double)n;
  int smax = res_smax(n, p, q);
  for (int s = 2; s <= smax; s++) {
    long double ls = (long double)s, b = res_binom(g, n + s, n + 2);
    long double x = 2 * ln * ls - ln - ls + 2;
    long double k2 = (2 * ln + 1) * ((ln * ls + 4) * x - 12 * (ln + ls)) /
                     (2 * (ln + 1) * ls * (ln + ls) * (2 * ls - 1));
    long double pm = res_get(g, g->P, s, q - s, p - n - 1);
    sp +=
        b * (k2 * res_get(g, g->P, s, q - s, p - n + 1) - ln * (2 * ln - 1) / (2 * (ln + 1)) * pm -
             ln * (4 * ln * ln - 1) / (2 * (ln + 1) * (2 * ls + 1)) *
                 res_get(g, g->V, s, q - s - 2, p - n + 1) -
             4 * (4 * ln * ln - 1) / (3 * (ln + 1)) * res_get(g, g->Q, s, q - s - 1, p - n + 1));
    sv += b * 2 * ln / ((ln + 1) * (2 * ln + 3)) * pm;
    sq -= b * (ls / (ln + 1) * res_get(g, g->Q, s, q - s - 1, p - n) +
               3 / (ln * ls * (ln + 1)) * res_get(g, g->P, s, q - s, p - n));
  }
  *res_at(g, g->P, n, p, q) = sp;
  *res_at(g, g->V, n, p, q) = sp - sv;
  *res_at(g, g->Q, n, p, q) = sq;
}

/* Fill the grid in order of increasing p + q (every term refers to a smaller p + q). */
static void res_grid_run(res_grid *g, res_source src) {
  int K = g->K;
  int n0 = (src == RES_SRC_AXI2 || src == RES_SRC_TRM || src == RES_SRC_ZM) ? 2 : 1;
  if (src == RES_SRC_ROT || src == RES_SRC_TRC)
    *res_at(g, g->Q, 1, 0, 0) = 1.0L;
  else {
    *res_at(g, g->P, n0, 0, 0) = 1.0L;
    *res_at(g, g->V, n0, 0, 0) = 1.0L;
  }
  for (int m = 1; m <= K; m++)
    for (int q = 1; q <= m; q++) {
      int p = m - q;
      /* entry (n, p, q) is read by a parent of order >= n + p + q, so n <= K - p - q
       * suffices, besides the read-out degrees n = 1, 2 */
      int ntop = K - p - q > 2 ? K - p - q : 2;
      if (ntop > res_nmax(p)) ntop = res_nmax(p);
      for (int n = (src == RES_SRC_ZM ? 2 : 1); n <= ntop; n++) {
        if (src == RES_SRC_ZM)
          res_zm_entry(g, n, p, q);
        else if (src == RES_SRC_AXI1 || src == RES_SRC_AXI2)
          res_axi_entry(g, n, p, q);
        else if (src == RES_SRC_ROT)
          res_rot_entry(g, n, p, q);
        else
          res_tra_entry(g, n, p, q);
      }
    }
}

static int res_twin_extract(susp_ctx *ctx, susp_res_twin *t, const res_grid *g, res_source src) {
  int K = t->kmax;
  size_t ntri = (size_t)(K + 1) * (size_t)(K + 2) / 2;
  for (int w = 0; w < 4; w++) {
    SUSP_CALL(ctx, susp_calloc(ctx, ntri, sizeof(long double), &t->poly[src][w]));
    const long double *a = (w % 2) ? g->Q : g->P;
    int n = 1 + w / 2;
    for (int k = 0; k <= K; k++)
      for (int q = 0; q <= k; q++)
        t->poly[src][w][(size_t)k * (size_t)(k + 1) / 2 + (size_t)q] = res_get(g, a, n, k - q, q);
  }
  return SUSP_OK;
}

int susp_res_twin_create(susp_ctx *ctx, int kmax, susp_res_twin **out) {
  SUSP_CHECK(ctx, out != NULL, SUSP_ERR_INTERNAL, "out is NULL");
  SUSP_CHECK(ctx, kmax >= 12 && kmax <= 600, SUSP_ERR_INPUT,
             "twin-multipole order %d outside [12, 600]", kmax);
  susp_res_twin *t = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *t, &t));
  t->kmax = kmax;
  *out = t;
  for (int src = 0; src < RES_NSRC; src++) {
    res_grid g;
    int rc = res_grid_alloc(ctx, kmax, &g);
    if (!rc) {
      res_grid_run(&g, (res_source)src);
      rc = res_twin_extract(ctx, t, &g, (res_source)src);
    }
    res_grid_free(&g);
    if (rc) {
      susp_res_twin_destroy(out);
      return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, "recurrences");
    }
  }
  return SUSP_OK;
}

void susp_res_twin_destroy(susp_res_twin **twin) {
  if (!twin || !*twin) return;
  for (int s = 0; s < RES_NSRC; s++)
    for (int w = 0; w < 4; w++)
      susp_free(&(*twin)->poly[s][w]);
  susp_free(twin);
}

int susp_res_twin_kmax(const susp_res_twin *twin) {
  return twin->kmax;
}

const long double *res_twin_poly(const susp_res_twin *twin, susp_res_family f, int k) {
  const res_family_spec *sp = res_family_spec_get(f);
  if (sp->src == RES_SRC_NONE || k < 0 || k > twin->kmax) return NULL;
  int w = (sp->n - 1) * 2 + sp->use_q;
  return &twin->poly[sp->src][w][(size_t)k * (size_t)(k + 1) / 2];
}

double susp_res_twin_fk(const susp_res_twin *twin, susp_res_family f, int member, int k,
                        double lambda) {
  const res_family_spec *sp = res_family_spec_get(f);
  const long double *x = res_twin_poly(twin, f, k);
  int par = (member == SUSP_RES_11 || member == SUSP_RES_22) ? sp->par11 : 1 - sp->par11;
  if (!x || k % 2 != par) return x ? 0.0 : NAN;
  long double acc = 0.0L, lam = (long double)lambda;
  for (int q = k; q >= 0; q--)
    acc = acc * lam + x[q];
  if (sp->shift && k % 2) acc *= lam;
  return (double)(acc * (long double)sp->scale * powl(2.0L, (long double)k));
}
