/* Gaussian envelopes on the grid: separable 1D factors, truncation, spreading and
 * envelope-weighted integration (seed eqs. 2.1.1, 2.1.3-2.1.10). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "periodic_impl.h"

/* Truncation radius: exp(-r^2 / (2 sigma^2)) = tol, with sigma_M for supports that carry a
 * monopole and sigma_D (smaller, about half the volume) for dipole-only work. */
static double support_radius(const fcm_solver *s, double a, unsigned what) {
  const double sigma = (what & FCM_MONO) ? fcm_sigma_monopole(a) : fcm_sigma_dipole(a);
  return sigma * sqrt(2.0 * log(1.0 / s->par.envelope_tol));
}

static int points_for(const fcm_solver *s, double rc, int d) {
  return (int)ceil(2.0 * rc / s->h[d]) + 1;
}

int fcm_support_points(const fcm_solver *s, double a, int d) {
  return points_for(s, support_radius(s, a, FCM_MONO), d);
}

static int wrap_index(long i, int n) {
  long r = i % n;
  return (int)(r < 0 ? r + n : r);
}

/* Split the entries into runs of consecutive grid indices (for contiguous inner loops). */
static void axis_segments(fcm_axis *ax) {
  ax->nseg = 0;
  for (int p = 0; p < ax->m; p++) {
    if (p == 0 || ax->idx[p] != ax->idx[p - 1] + 1) {
      if (ax->nseg == 2) { /* cannot happen on one wrap; keep the kernels safe anyway */
        ax->seg_len[1] += ax->m - p;
        break;
      }
      ax->seg_first[ax->nseg] = p;
      ax->seg_len[ax->nseg] = 0;
      ax->nseg++;
    }
    ax->seg_len[ax->nseg - 1]++;
  }
}

/* 1D factors along axis d for a centre y (any real) into ax, whose arrays hold at least
 * points_for(rc) entries. A support wider than the box (small periodic boxes) is folded:
 * periodic images add up on the same grid index, which keeps the envelope exactly periodic
 * and each index listed once. */
static void axis_build(const fcm_solver *s, fcm_axis *ax, int d, double y, double a,
                       unsigned what) {
  const int n = s->n[d];
  const double h = s->h[d], rc = support_radius(s, a, what);
  const double sm = fcm_sigma_monopole(a), sd = fcm_sigma_dipole(a);
  const double cm = 1.0 / sqrt(2.0 * M_PI * sm * sm), cd = 1.0 / sqrt(2.0 * M_PI * sd * sd);
  const double im = 0.5 / (sm * sm), id = 0.5 / (sd * sd);
  const int P = points_for(s, rc, d);
  const long i0 = (long)ceil((y - rc) / h);
  const int fold = P > n;
  if (fold) {
    for (int i = 0; i < n; i++) {
      ax->idx[i] = i;
      ax->gm[i] = ax->gd[i] = ax->xgd[i] = 0.0;
    }
  }
  for (int p = 0; p < P; p++) {
    const double dist = (double)(i0 + p) * h - y;
    const double gm = cm * exp(-im * dist * dist), gd = cd * exp(-id * dist * dist);
    const int k = fold ? wrap_index(i0 + p, n) : p;
    if (!fold) {
      ax->idx[p] = wrap_index(i0 + p, n);
      ax->gm[p] = ax->gd[p] = ax->xgd[p] = 0.0;
    }
    ax->gm[k] += gm;
    ax->gd[k] += gd;
    ax->xgd[k] += dist * gd;
  }
  ax->m = fold ? n : P;
}

/* Keep the x entries inside this rank's slab, as local indices. */
static void axis_restrict_slab(const fcm_solver *s, fcm_axis *ax) {
  const long lo = (long)s->fft.n0_start, hi = lo + (long)s->fft.n0_local;
  int m = 0;
  for (int p = 0; p < ax->m; p++) {
    if (ax->idx[p] < lo || ax->idx[p] >= hi) continue;
    ax->idx[m] = ax->idx[p] - (int)lo;
    ax->gm[m] = ax->gm[p];
    ax->gd[m] = ax->gd[p];
    ax->xgd[m] = ax->xgd[p];
    m++;
  }
  ax->m = m;
}

/* Pool entries one support of radius a needs (P points per axis). */
static size_t support_entries(const fcm_solver *s, double a, unsigned what) {
  const double rc = support_radius(s, a, what);
  return (size_t)points_for(s, rc, 0) + (size_t)points_for(s, rc, 1) + (size_t)points_for(s, rc, 2);
}

static int supports_reserve(fcm_solver *s, int n, size_t entries) {
  fcm_supports *sup = &s->sup;
  susp_ctx *ctx = s->ctx;
  if (n > sup->cap) {
    susp_free(&sup->axes);
    susp_free(&sup->order);
    SUSP_CALL(ctx, susp_calloc(ctx, 6 * (size_t)n, sizeof(fcm_axis), &sup->axes));
    SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n, sizeof(int), &sup->order));
    sup->cap = n;
  }
  if (entries > sup->pool_cap) {
    susp_free(&sup->idx_pool);
    susp_free(&sup->val_pool);
    SUSP_CALL(ctx, susp_calloc(ctx, entries, sizeof(int), &sup->idx_pool));
    SUSP_CALL(ctx, susp_calloc(ctx, 3 * entries, sizeof(double), &sup->val_pool));
    sup->pool_cap = entries;
  }
  if (!sup->zbuf)
    SUSP_CALL(ctx, susp_calloc(ctx, 12 * (size_t)s->axis_cap, sizeof(double), &sup->zbuf));
  return SUSP_OK;
}

/* Point the three axes of one support at the pool from entry *e on, then build them. */
static void support_build(fcm_solver *s, fcm_axis ax[3], size_t *e, const double pos[3], double a,
                          unsigned what) {
  const double rc = support_radius(s, a, what);
  for (int d = 0; d < 3; d++) {
    const size_t P = (size_t)points_for(s, rc, d);
    ax[d].idx = s->sup.idx_pool + *e;
    ax[d].gm = s->sup.val_pool + 3 * *e;
    ax[d].gd = ax[d].gm + P;
    ax[d].xgd = ax[d].gm + 2 * P;
    *e += P;
  }
  axis_build(s, &ax[0], 0, pos[0], a, what);
  axis_restrict_slab(s, &ax[0]);
  ax[1].m = ax[2].m = 0;
  ax[2].nseg = 0;
  if (ax[0].m == 0) return;
  axis_build(s, &ax[1], 1, pos[1], a, what);
  axis_build(s, &ax[2], 2, pos[2], a, what);
  axis_segments(&ax[2]);
}

/* Sort key: the particle's cell in a coarse grid (8 grid spacings a side), x slowest like
 * the grid, so that consecutive particles share grid lines in cache. Ties keep the index
 * order: the ordering (and the spreading sums) are deterministic. */
typedef struct cell_key {
  long key;
  int i;
} cell_key;

static int cell_key_cmp(const void *pa, const void *pb) {
  const cell_key *a = pa, *b = pb;
  if (a->key != b->key) return a->key < b->key ? -1 : 1;
  return (a->i > b->i) - (a->i < b->i);
}

static int supports_order(fcm_solver *s, int n, const double *pos) {
  cell_key *keys = NULL;
  SUSP_CALL(s->ctx, susp_calloc(s->ctx, (size_t)(n > 0 ? n : 1), sizeof *keys, &keys));
  long nc[3];
  for (int d = 0; d < 3; d++)
    nc[d] = (s->n[d] + 7) / 8;
  for (int i = 0; i < n; i++) {
    long c[3];
    for (int d = 0; d < 3; d++) {
      const long g = (long)floor(pos[3 * i + d] / s->h[d]);
      c[d] = wrap_index(g, s->n[d]) / 8;
    }
    keys[i].key = (c[0] * nc[1] + c[1]) * nc[2] + c[2];
    keys[i].i = i;
  }
  qsort(keys, (size_t)n, sizeof *keys, cell_key_cmp);
  for (int i = 0; i < n; i++)
    s->sup.order[i] = keys[i].i;
  susp_free(&keys);
  return SUSP_OK;
}

int fcm_supports_prepare(fcm_solver *s, int n, const double *pos, const double *radius) {
  size_t entries = 0;
  for (int i = 0; i < n; i++)
    entries += support_entries(s, radius[i], FCM_MONO) + support_entries(s, radius[i], FCM_DIP);
  SUSP_CALL(s->ctx, supports_reserve(s, n, entries));
  size_t e = 0;
  for (int i = 0; i < n; i++) {
    fcm_axis *ax = s->sup.axes + 6 * (size_t)i;
    support_build(s, ax, &e, pos + 3 * i, radius[i], FCM_MONO);
    support_build(s, ax + 3, &e, pos + 3 * i, radius[i], FCM_DIP);
  }
  SUSP_CALL(s->ctx, supports_order(s, n, pos));
  s->sup.n = n;
  return SUSP_OK;
}

const fcm_axis *fcm_supports_axes(const fcm_solver *s, int i, unsigned what) {
  return s->sup.axes + 6 * (size_t)i + ((what & FCM_MONO) ? 0 : 3);
}

void fcm_supports_free(fcm_supports *sup) {
  susp_free(&sup->axes);
  susp_free(&sup->order);
  susp_free(&sup->idx_pool);
  susp_free(&sup->val_pool);
  susp_free(&sup->zbuf);
  sup->n = sup->cap = 0;
  sup->pool_cap = 0;
}

size_t fcm_supports_memory(const fcm_supports *sup) {
  return (size_t)sup->cap * (6 * sizeof(fcm_axis) + sizeof(int)) +
         sup->pool_cap * (sizeof(int) + 3 * sizeof(double));
}

/* ---- row kernels ----------------------------------------------------------------------
 * A grid row (fixed x, y) holds 3 interleaved components, flat index j = 3 k + c. The z
 * factors are expanded to that layout once per particle (e[j] = f_k), so a row is one
 * contiguous loop. Per-row coefficients that depend on the component repeat with period 3;
 * they are held as period-6 vectors (3 components x 2 SIMD lanes), and the loops run in
 * blocks of 6 with a fixed lane pattern: vectorisable with no reassociation, and the sums are
 * the same whatever the vector width (bit-reproducible). len = 3 m is a multiple of 3. */

/* e [3][3 m]: gm, gd, xgd expanded to the row layout. */
static void expand_z(const fcm_axis *az, double *restrict em, double *restrict ed,
                     double *restrict ex) {
  for (int k = 0; k < az->m; k++)
    for (int c = 0; c < 3; c++) {
      em[3 * k + c] = az->gm[k];
      ed[3 * k + c] = az->gd[k];
      ex[3 * k + c] = az->xgd[k];
    }
}

#if defined(__GNUC__)
/* Two-lane vectors (GCC / clang vector extension; SSE2 on x86-64), loaded and stored with
 * memcpy (unaligned, no aliasing issue). Lane l of vector v in a block is flat index
 * j + 2 v + l: exactly the lanes of the portable loops below, so both give the same bits. */
typedef double fcm_v2 __attribute__((vector_size(16)));

static inline fcm_v2 v2_load(const double *p) {
  fcm_v2 v;
  memcpy(&v, p, sizeof v);
  return v;
}
static inline void v2_store(double *p, fcm_v2 v) {
  memcpy(p, &v, sizeof v);
}

static void row_spread1(double *restrict p, int len, const double *restrict e1,
                        const double *restrict c1) {
  const fcm_v2 a0 = v2_load(c1), a1 = v2_load(c1 + 2), a2 = v2_load(c1 + 4);
  int j = 0;
  for (; j + 6 <= len; j += 6) {
    v2_store(p + j, v2_load(p + j) + a0 * v2_load(e1 + j));
    v2_store(p + j + 2, v2_load(p + j + 2) + a1 * v2_load(e1 + j + 2));
    v2_store(p + j + 4, v2_load(p + j + 4) + a2 * v2_load(e1 + j + 4));
  }
  for (int q = 0; j + q < len; q++)
    p[j + q] += c1[q] * e1[j + q];
}

static void row_spread2(double *restrict p, int len, const double *restrict e1,
                        const double *restrict e2, const double *restrict c1,
                        const double *restrict c2) {
  const fcm_v2 a0 = v2_load(c1), a1 = v2_load(c1 + 2), a2 = v2_load(c1 + 4);
  const fcm_v2 b0 = v2_load(c2), b1 = v2_load(c2 + 2), b2 = v2_load(c2 + 4);
  int j = 0;
  for (; j + 6 <= len; j += 6) {
    v2_store(p + j, v2_load(p + j) + (a0 * v2_load(e1 + j) + b0 * v2_load(e2 + j)));
    v2_store(p + j + 2, v2_load(p + j + 2) + (a1 * v2_load(e1 + j + 2) + b1 * v2_load(e2 + j + 2)));
    v2_store(p + j + 4, v2_load(p + j + 4) + (a2 * v2_load(e1 + j + 4) + b2 * v2_load(e2 + j + 4)));
  }
  for (int q = 0; j + q < len; q++)
    p[j + q] += c1[q] * e1[j + q] + c2[q] * e2[j + q];
}

static void row_spread3(double *restrict p, int len, const double *restrict e1,
                        const double *restrict e2, const double *restrict e3,
                        const double *restrict c1, const double *restrict c2,
                        const double *restrict c3) {
  const fcm_v2 a0 = v2_load(c1), a1 = v2_load(c1 + 2), a2 = v2_load(c1 + 4);
  const fcm_v2 b0 = v2_load(c2), b1 = v2_load(c2 + 2), b2 = v2_load(c2 + 4);
  const fcm_v2 d0 = v2_load(c3), d1 = v2_load(c3 + 2), d2 = v2_load(c3 + 4);
  int j = 0;
  for (; j + 6 <= len; j += 6) {
    v2_store(p + j,
             v2_load(p + j) + (a0 * v2_load(e1 + j) + b0 * v2_load(e2 + j) + d0 * v2_load(e3 + j)));
    v2_store(p + j + 2, v2_load(p + j + 2) + (a1 * v2_load(e1 + j + 2) + b1 * v2_load(e2 + j + 2) +
                                              d1 * v2_load(e3 + j + 2)));
    v2_store(p + j + 4, v2_load(p + j + 4) + (a2 * v2_load(e1 + j + 4) + b2 * v2_load(e2 + j + 4) +
                                              d2 * v2_load(e3 + j + 4)));
  }
  for (int q = 0; j + q < len; q++)
    p[j + q] += c1[q] * e1[j + q] + c2[q] * e2[j + q] + c3[q] * e3[j + q];
}

static void row_dot1(const double *restrict p, int len, const double *restrict e1,
                     double *restrict r1) {
  fcm_v2 a0 = {0, 0}, a1 = {0, 0}, a2 = {0, 0};
  int j = 0;
  for (; j + 6 <= len; j += 6) {
    a0 += v2_load(e1 + j) * v2_load(p + j);
    a1 += v2_load(e1 + j + 2) * v2_load(p + j + 2);
    a2 += v2_load(e1 + j + 4) * v2_load(p + j + 4);
  }
  v2_store(r1, a0), v2_store(r1 + 2, a1), v2_store(r1 + 4, a2);
  for (int q = 0; j + q < len; q++)
    r1[q] += e1[j + q] * p[j + q];
}

static void row_dot2(const double *restrict p, int len, const double *restrict e1,
                     const double *restrict e2, double *restrict r1, double *restrict r2) {
  fcm_v2 a0 = {0, 0}, a1 = {0, 0}, a2 = {0, 0}, b0 = {0, 0}, b1 = {0, 0}, b2 = {0, 0};
  int j = 0;
  for (; j + 6 <= len; j += 6) {
    const fcm_v2 u0 = v2_load(p + j), u1 = v2_load(p + j + 2), u2 = v2_load(p + j + 4);
    a0 += v2_load(e1 + j) * u0;
    a1 += v2_load(e1 + j + 2) * u1;
    a2 += v2_load(e1 + j + 4) * u2;
    b0 += v2_load(e2 + j) * u0;
    b1 += v2_load(e2 + j + 2) * u1;
    b2 += v2_load(e2 + j + 4) * u2;
  }
  v2_store(r1, a0), v2_store(r1 + 2, a1), v2_store(r1 + 4, a2);
  v2_store(r2, b0), v2_store(r2 + 2, b1), v2_store(r2 + 4, b2);
  for (int q = 0; j + q < len; q++) {
    r1[q] += e1[j + q] * p[j + q];
    r2[q] += e2[j + q] * p[j + q];
  }
}

#else /* portable loops with the same lanes */
static void row_spread1(double *restrict p, int len, const double *restrict e1,
                        const double *restrict c1) {
  int j = 0;
  for (; j + 6 <= len; j += 6)
    for (int q = 0; q < 6; q++)
      p[j + q] += c1[q] * e1[j + q];
  for (int q = 0; j + q < len; q++)
    p[j + q] += c1[q] * e1[j + q];
}

static void row_spread2(double *restrict p, int len, const double *restrict e1,
                        const double *restrict e2, const double *restrict c1,
                        const double *restrict c2) {
  int j = 0;
  for (; j + 6 <= len; j += 6)
    for (int q = 0; q < 6; q++)
      p[j + q] += c1[q] * e1[j + q] + c2[q] * e2[j + q];
  for (int q = 0; j + q < len; q++)
    p[j + q] += c1[q] * e1[j + q] + c2[q] * e2[j + q];
}

static void row_spread3(double *restrict p, int len, const double *restrict e1,
                        const double *restrict e2, const double *restrict e3,
                        const double *restrict c1, const double *restrict c2,
                        const double *restrict c3) {
  int j = 0;
  for (; j + 6 <= len; j += 6)
    for (int q = 0; q < 6; q++)
      p[j + q] += c1[q] * e1[j + q] + c2[q] * e2[j + q] + c3[q] * e3[j + q];
  for (int q = 0; j + q < len; q++)
    p[j + q] += c1[q] * e1[j + q] + c2[q] * e2[j + q] + c3[q] * e3[j + q];
}

/* r_t[q] += sum over blocks of e_t[j + q] p[j + q] (lane q holds component q % 3). */
static void row_dot1(const double *restrict p, int len, const double *restrict e1,
                     double *restrict r1) {
  double a[6] = {0, 0, 0, 0, 0, 0};
  int j = 0;
  for (; j + 6 <= len; j += 6)
    for (int q = 0; q < 6; q++)
      a[q] += e1[j + q] * p[j + q];
  for (int q = 0; j + q < len; q++)
    a[q] += e1[j + q] * p[j + q];
  for (int q = 0; q < 6; q++)
    r1[q] = a[q];
}

static void row_dot2(const double *restrict p, int len, const double *restrict e1,
                     const double *restrict e2, double *restrict r1, double *restrict r2) {
  double a[6] = {0, 0, 0, 0, 0, 0}, b[6] = {0, 0, 0, 0, 0, 0};
  int j = 0;
  for (; j + 6 <= len; j += 6)
    for (int q = 0; q < 6; q++) {
      a[q] += e1[j + q] * p[j + q];
      b[q] += e2[j + q] * p[j + q];
    }
  for (int q = 0; j + q < len; q++) {
    a[q] += e1[j + q] * p[j + q];
    b[q] += e2[j + q] * p[j + q];
  }
  for (int q = 0; q < 6; q++) {
    r1[q] = a[q];
    r2[q] = b[q];
  }
}

#endif

/* ---- spreading (seed eq. 2.1.1) -------------------------------------------------------
 * f_c += F_c w_M - g_cj r_j w_D with g = G / sigma_D^2 (d_j Delta_D = -r_j Delta_D / sigma_D^2)
 * and separable weights w_M = gm_x gm_y gm_z, r_x w_D = xgd_x gd_y gd_z, etc. Along a row:
 *   f_c(k) += A_c gm_k + B_c gd_k + C_c xgd_k,
 *   A_c = F_c am,  B_c = -(g_c0 adx + g_c1 ady),  C_c = -g_c2 ad
 * with am = gm_x gm_y, adx = xgd_x gd_y, ady = gd_x xgd_y, ad = gd_x gd_y. */

static void spread_coefficients(const double *F, const double *g, double am, double adx, double ady,
                                double ad, double A[6], double B[6], double C[6]) {
  for (int q = 0; q < 6; q++) {
    const int c = q % 3;
    A[q] = F ? F[c] * am : 0.0;
    B[q] = g ? -(g[3 * c] * adx + g[3 * c + 1] * ady) : 0.0;
    C[q] = g ? -g[3 * c + 2] * ad : 0.0;
  }
}

/* Loops run x, y, z with z (contiguous in memory) innermost. */
void fcm_spread_particle(fcm_solver *s, const fcm_axis ax3[3], const double F[3], const double G[9],
                         double sigma_d) {
  const fcm_axis *ax = &ax3[0], *ay = &ax3[1], *az = &ax3[2];
  const int ny = s->n[1], nzp = s->nzp, m3 = 3 * s->axis_cap;
  double g[9];
  if (G)
    for (int c = 0; c < 9; c++)
      g[c] = G[c] / (sigma_d * sigma_d);
  double *em = s->sup.zbuf, *ed = em + m3, *ex = ed + m3;
  expand_z(az, em, ed, ex);
  for (int a = 0; a < ax->m; a++) {
    for (int b = 0; b < ay->m; b++) {
      double *row = s->fft.grid + ((size_t)ax->idx[a] * ny + (size_t)ay->idx[b]) * nzp * 3;
      double A[6], B[6], C[6];
      spread_coefficients(F, G ? g : NULL, ax->gm[a] * ay->gm[b], ax->xgd[a] * ay->gd[b],
                          ax->gd[a] * ay->xgd[b], ax->gd[a] * ay->gd[b], A, B, C);
      for (int q = 0; q < az->nseg; q++) {
        const int j0 = 3 * az->seg_first[q], len = 3 * az->seg_len[q];
        double *p = row + 3 * (size_t)az->idx[az->seg_first[q]];
        if (F && G)
          row_spread3(p, len, em + j0, ed + j0, ex + j0, A, B, C);
        else if (F)
          row_spread1(p, len, em + j0, A);
        else
          row_spread2(p, len, ed + j0, ex + j0, B, C);
      }
    }
  }
}

/* ---- integration (seed eqs. 2.1.7, 2.1.9, 2.1.10) ------------------------------------
 * The z sums of a row come first (rm_c = sum_k gm_k u_c, rd_c = sum gd_k u_c,
 * rx_c = sum xgd_k u_c), then the row weights:
 *   V_c += am rm_c,  M_c0 += adx rd_c,  M_c1 += ady rd_c,  M_c2 += ad rx_c. */

/* Sum of the two lanes of each component (q and q + 3), in a fixed order. */
static void fold6(const double r[6], double out[3]) {
  for (int c = 0; c < 3; c++)
    out[c] = r[c] + r[c + 3];
}

/* z sums of one row over its runs (1 or 2): rm, rd, rx [3]. */
static void row_sums(const fcm_axis *az, const double *row, const double *em, const double *ed,
                     const double *ex, int mono, int dip, double rm[3], double rd[3],
                     double rx[3]) {
  for (int c = 0; c < 3; c++)
    rm[c] = rd[c] = rx[c] = 0.0;
  for (int q = 0; q < az->nseg; q++) {
    const int j0 = 3 * az->seg_first[q], len = 3 * az->seg_len[q];
    const double *p = row + 3 * (size_t)az->idx[az->seg_first[q]];
    double r1[6], r2[6], t[3];
    if (mono) {
      row_dot1(p, len, em + j0, r1);
      fold6(r1, t);
      for (int c = 0; c < 3; c++)
        rm[c] += t[c];
    }
    if (dip) {
      row_dot2(p, len, ed + j0, ex + j0, r1, r2);
      fold6(r1, t);
      for (int c = 0; c < 3; c++)
        rd[c] += t[c];
      fold6(r2, t);
      for (int c = 0; c < 3; c++)
        rx[c] += t[c];
    }
  }
}

/* out[0..2] += sum u_c w_M; out[3 + 3c + j] += sum u_c r_j w_D (quadrature without h^3). */
void fcm_interp_particle(fcm_solver *s, const fcm_axis ax3[3], unsigned what, double out[12]) {
  const fcm_axis *ax = &ax3[0], *ay = &ax3[1], *az = &ax3[2];
  const int ny = s->n[1], nzp = s->nzp, m3 = 3 * s->axis_cap;
  const int mono = (what & FCM_MONO) != 0, dip = (what & FCM_DIP) != 0;
  double *em = s->sup.zbuf, *ed = em + m3, *ex = ed + m3;
  expand_z(az, em, ed, ex);
  double v[3] = {0, 0, 0}, mo[9] = {0};
  for (int a = 0; a < ax->m; a++) {
    for (int b = 0; b < ay->m; b++) {
      const double *row = s->fft.grid + ((size_t)ax->idx[a] * ny + (size_t)ay->idx[b]) * nzp * 3;
      const double am = ax->gm[a] * ay->gm[b], ad = ax->gd[a] * ay->gd[b];
      const double adx = ax->xgd[a] * ay->gd[b], ady = ax->gd[a] * ay->xgd[b];
      double rm[3], rd[3], rx[3];
      row_sums(az, row, em, ed, ex, mono, dip, rm, rd, rx);
      for (int c = 0; c < 3; c++) {
        v[c] += am * rm[c];
        mo[3 * c + 0] += adx * rd[c];
        mo[3 * c + 1] += ady * rd[c];
        mo[3 * c + 2] += ad * rx[c];
      }
    }
  }
  for (int c = 0; c < 3; c++)
    out[c] += v[c];
  for (int c = 0; c < 9; c++)
    out[3 + c] += mo[c];
}
