/* GMLS neighbour search on point clouds, built on the shared cell list of common/neighbor.h.
 *
 * susp_neighbor finds the pairs of ONE point set with |x_j - x_i| < ext_i + ext_j (minimum
 * image). A target-to-source query is posed on the joint set [sources; targets]:
 *  - radius query (support by spacing): ext = eps_t on the targets and 0 on the sources, so the
 *    target-source cut is eps_t and source-source pairs never occur (|r| < 0 is false);
 *  - k nearest (support by count): rounds of radius queries with a common radius R for the
 *    targets still open, ext = R/2 on every point (the target-source cut is R, and the cells,
 *    of side 2 max ext, are as small as a 27-cell stencil allows), R growing by a factor each
 *    round until a target has k sources within R. A target with >= k sources strictly within
 *    R has its k-th distance d_k < R, so every source at distance <= d_k was found and the
 *    selection below is exact.
 * Rows (susp_neighbor_rows) list neighbours by ascending index; pairs with other targets (and
 * source-source pairs) are dropped. What stays private is only the final ordering: the GMLS
 * stencils want their neighbours nearest first (ties by index), the k-nearest cut needs it,
 * and the staggered scheme needs the target's own node first, so each row is sorted by
 * (squared distance, index) here (the shared layer has no ordering by distance).
 * Cost: the shared cell list builds and sorts the candidate rows of every point of the joint
 * set (sources too), serially, so this search is 5-40x slower than the former private bin grid
 * at 20,000 targets (docs/accuracy_cost_gmls.md, run C); a target-only query in
 * common/neighbor.h would remove most of it. */
#include "gmls_impl.h"
#include "neighbor.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct gmls_pair {
  double d2; /* squared distance */
  int idx;   /* source index */
} gmls_pair;

/* Everything one search needs. */
typedef struct search {
  susp_ctx *ctx;
  int dim, ns, nt;
  const double *sx; /* [ns][dim] sources, borrowed */
  const double *tx; /* [nt][dim] targets, borrowed */
  susp_domain dom;  /* the caller's domain, or one with no periodic direction */
  susp_neighbor *nb;
  double *pos;    /* [ns+nt][3] joint point set (z = 0 in 2D), owned */
  double *ext;    /* [ns+nt] extents, owned */
  double rho;     /* mean source density (per unit volume or area) */
  int *smap;      /* [ns] joint index -> source index, owned */
  int nsj;        /* sources in the joint set of the current query */
  gmls_pair *buf; /* [cap] one row, owned */
  long cap;
} search;

static int pair_cmp(const void *pa, const void *pb) {
  const gmls_pair *a = pa, *b = pb;
  if (a->d2 < b->d2) return -1;
  if (a->d2 > b->d2) return 1;
  return (a->idx > b->idx) - (a->idx < b->idx);
}

/* Coordinate v of direction k wrapped into [0, L) where periodic. */
static double wrapped(const search *sr, int k, double v) {
  if (!sr->dom.periodic[k]) return v;
  const double L = sr->dom.length[k];
  return v - L * floor(v / L);
}

/* Is source j within R of the box [lo, hi] of the open targets (per direction, circularly
 * where periodic)? Sources that cannot be a neighbour are left out of the joint set: the
 * cell list works on all its points, so this keeps a query for a few targets cheap. */
static int source_may_reach(const search *sr, int j, const double lo[3], const double hi[3],
                            double R) {
  for (int k = 0; k < sr->dim; k++) {
    const double v = sr->sx[(size_t)j * sr->dim + k];
    if (!sr->dom.periodic[k]) {
      if (v < lo[k] - R || v > hi[k] + R) return 0;
      continue;
    }
    const double L = sr->dom.length[k], w = hi[k] - lo[k];
    if (w + 2.0 * R >= L) continue; /* no restriction in this direction */
    const double u = wrapped(sr, k, v - lo[k]);
    if (u > w + R && u < L - R) return 0;
  }
  return 1;
}

/* Joint positions: the sources that may reach the targets of list (all targets if list is
 * NULL) within R, then those targets. smap [ns]: joint index -> source index (ascending).
 * Returns the number of sources kept. */
static int fill_positions(search *sr, const int *list, int nlist, double R) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int q = 0; q < nlist; q++) {
    const double *y = sr->tx + (size_t)(list ? list[q] : q) * sr->dim;
    for (int k = 0; k < sr->dim; k++) {
      lo[k] = fmin(lo[k], wrapped(sr, k, y[k]));
      hi[k] = fmax(hi[k], wrapped(sr, k, y[k]));
    }
  }
  int m = 0;
  for (int j = 0; j < sr->ns; j++) {
    if (!source_may_reach(sr, j, lo, hi, R)) continue;
    for (int k = 0; k < 3; k++)
      sr->pos[3 * m + k] = k < sr->dim ? sr->sx[j * sr->dim + k] : 0.0;
    sr->smap[m++] = j;
  }
  for (int q = 0; q < nlist; q++) {
    const int t = list ? list[q] : q;
    for (int k = 0; k < 3; k++)
      sr->pos[3 * (m + q) + k] = k < sr->dim ? sr->tx[(size_t)t * sr->dim + k] : 0.0;
  }
  return m;
}

/* The sources of row q (within the cut) into sr->buf, sorted; returns the count or -1. */
static long row_sources(search *sr, const susp_row_list *rw, int q) {
  const long a = rw->offset[q], b = rw->offset[q + 1];
  if (b - a > sr->cap) {
    gmls_pair *p = realloc(sr->buf, (size_t)(b - a) * sizeof(*p));
    if (!p) return -1;
    sr->buf = p;
    sr->cap = b - a;
  }
  long n = 0;
  for (long e = a; e < b; e++) {
    if (rw->j[e] >= sr->nsj) continue; /* another target */
    const double *r = rw->r + 3 * e;
    sr->buf[n].d2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    sr->buf[n++].idx = sr->smap[rw->j[e]];
  }
  qsort(sr->buf, (size_t)n, sizeof(*sr->buf), pair_cmp);
  return n;
}

/* A radius R must stay below half a period (only the minimum image is searched). */
static int check_period(const search *sr, double R) {
  for (int k = 0; k < sr->dim; k++)
    SUSP_CHECK(sr->ctx, !sr->dom.periodic[k] || R < 0.5 * sr->dom.length[k], SUSP_ERR_INPUT,
               "GMLS support radius %g reaches half a period of the domain (L = %g)", R,
               sr->dom.length[k]);
  return SUSP_OK;
}

/* First guess of the k-nearest radius: a ball holding about k points at the mean density. */
static double first_radius(search *sr, int k) {
  double vol = 1.0;
  for (int d = 0; d < sr->dim; d++) {
    double lo = INFINITY, hi = -INFINITY;
    for (int j = 0; j < sr->ns; j++) {
      lo = fmin(lo, sr->sx[j * sr->dim + d]);
      hi = fmax(hi, sr->sx[j * sr->dim + d]);
    }
    const double len = sr->dom.periodic[d] ? sr->dom.length[d] : hi - lo;
    vol *= len > 0.0 ? len : 1.0;
  }
  sr->rho = sr->ns / vol;
  const double ball = sr->dim == 3 ? 4.0 / 3.0 * M_PI : M_PI;
  return pow(vol * k / (ball * sr->ns), 1.0 / sr->dim);
}

/* Sort list[0..n) into spatial groups (bins of side B over the targets' box, wrapped where
 * periodic; then by index) so that each group is one query on the sources near it: the cell
 * list works on every point it is given, so a query for a few scattered targets over a large
 * cloud would otherwise cost O(sources x neighbours). gstart [n+1] (caller's): group g is
 * list[gstart[g] .. gstart[g+1]). Returns the number of groups, or -1 (out of memory). */
static int group_targets(const search *sr, int *list, int n, double B, int *gstart) {
  double lo[3] = {0, 0, 0};
  for (int k = 0; k < sr->dim; k++) {
    lo[k] = INFINITY;
    for (int q = 0; q < n; q++)
      lo[k] = fmin(lo[k], wrapped(sr, k, sr->tx[(size_t)list[q] * sr->dim + k]));
  }
  gmls_pair *key = malloc(sizeof(*key) * ((size_t)n + 1)); /* (bin, target) as (d2, idx) */
  if (!key) return -1;
  for (int q = 0; q < n; q++) {
    double bin = 0.0;
    for (int k = sr->dim - 1; k >= 0; k--) {
      const double c = floor((wrapped(sr, k, sr->tx[(size_t)list[q] * sr->dim + k]) - lo[k]) / B);
      bin = bin * 1024.0 + fmin(c, 1023.0);
    }
    key[q].d2 = bin;
    key[q].idx = list[q];
  }
  qsort(key, (size_t)n, sizeof(*key), pair_cmp);
  int ng = 0;
  for (int q = 0; q < n; q++) {
    if (q == 0 || key[q].d2 != key[q - 1].d2) gstart[ng++] = q;
    list[q] = key[q].idx;
  }
  gstart[ng] = n;
  free(key);
  return ng;
}

/* Estimated cost of querying the groups of list at radius R: the points of each group's
 * joint set (sources in its box padded by R at the mean density rho, plus its targets), and
 * a scan of all sources per group (fill_positions: a few comparisons per source, while
 * a joint point costs its candidate row, some 4k distances and a sort: weight 1/512). */
static double groups_cost(const search *sr, const int *list, const int *gstart, int ng, double R,
                          double rho) {
  double cost = ng * (double)sr->ns / 512.0;
  for (int g = 0; g < ng; g++) {
    double vol = 1.0;
    for (int k = 0; k < sr->dim; k++) {
      double lo = INFINITY, hi = -INFINITY;
      for (int q = gstart[g]; q < gstart[g + 1]; q++) {
        const double v = wrapped(sr, k, sr->tx[(size_t)list[q] * sr->dim + k]);
        lo = fmin(lo, v);
        hi = fmax(hi, v);
      }
      vol *= hi - lo + 2.0 * R;
    }
    cost += rho * vol + (gstart[g + 1] - gstart[g]);
  }
  return cost;
}

/* Group list[0..n) for queries at radius R with the bin side (2R .. 32R) of least estimated
 * cost: small bins for a few scattered targets, large ones for targets filling the cloud.
 * Returns the number of groups (gstart as in group_targets), -1 if out of memory. */
static int group_for_radius(const search *sr, int *list, int n, double R, double rho, int *gstart) {
  double best = INFINITY, bside = 2.0 * R;
  for (double B = 2.0 * R; B <= 32.0 * R * 1.0001; B *= 2.0) {
    const int ng = group_targets(sr, list, n, B, gstart);
    if (ng < 0) return -1;
    const double c = groups_cost(sr, list, gstart, ng, R, rho);
    if (c < best) {
      best = c;
      bside = B;
    }
  }
  return group_targets(sr, list, n, bside, gstart);
}

/* One cell-list query for the targets list[0..n): the joint set of the sources that may reach
 * them within R and the targets, with extents R/2 on every point (k nearest, eps NULL) or
 * eps_t on the targets and 0 on the sources (radius query). */
static int query(search *sr, const int *list, int n, double R, const double *eps,
                 susp_row_list *rw) {
  sr->nsj = fill_positions(sr, list, n, R);
  for (int j = 0; j < sr->nsj; j++)
    sr->ext[j] = eps ? 0.0 : 0.5 * R;
  /* the radius query gets a relative slack so that the exact test d^2 < eps^2 decides */
  for (int q = 0; q < n; q++)
    sr->ext[sr->nsj + q] = eps ? eps[list[q]] * (1.0 + 1e-12) : 0.5 * R;
  SUSP_CALL(sr->ctx,
            susp_neighbor_query(sr->nb, sr->nsj + n, sr->pos, sr->ext, sr->nsj, sr->nsj + n, rw));
  return SUSP_OK;
}

static int oom(const search *sr) {
  return susp_error_raise(sr->ctx, SUSP_ERR_MEMORY, __FILE__, __LINE__, __func__,
                          "out of memory in the GMLS neighbour search");
}

/* One round of the k-nearest search over the groups of open[0..nopen) at radius R: found
 * targets fill nbr/dk2, the others are compacted into open (*nopen) and *grow is the factor
 * for the next round (about 1.1 k sources at the local density, 1.15..2). */
static int knn_round(search *sr, int k, double R, int *open, int *nopen, int *gstart, int *nbr,
                     double *dk2, double *grow) {
  const int ng = group_for_radius(sr, open, *nopen, R, sr->rho, gstart);
  if (ng < 0) return oom(sr);
  int still = 0;
  *grow = 1.0;
  for (int g = 0; g < ng; g++) {
    const int q0 = gstart[g], n = gstart[g + 1] - q0;
    susp_row_list rw;
    SUSP_CALL(sr->ctx, query(sr, open + q0, n, R, NULL, &rw));
    for (int q = 0; q < n; q++) {
      const int t = open[q0 + q];
      const long m = row_sources(sr, &rw, q);
      if (m < 0) return oom(sr);
      if (m < k) {
        *grow = fmax(
            *grow, fmin(2.0, fmax(1.15, pow(1.1 * k / (m > 0 ? (double)m : 0.5), 1.0 / sr->dim))));
        open[still++] = t; /* still <= q0 + q: never overwrites an unread entry */
        continue;
      }
      for (int i = 0; i < k; i++)
        nbr[(size_t)t * k + i] = sr->buf[i].idx;
      dk2[t] = sr->buf[k - 1].d2;
    }
  }
  *nopen = still;
  return SUSP_OK;
}

/* k nearest sources of every target: nbr [nt][k] (sorted), dk2 [nt] squared k-th distance. */
static int knn(search *sr, int k, int *nbr, double *dk2) {
  SUSP_CHECK(sr->ctx, k <= sr->ns, SUSP_ERR_INPUT, "GMLS: fewer than %d sources (%d)", k, sr->ns);
  int *open = NULL, *gstart = NULL; /* [nt] targets without k sources within R; [nt+1] */
  SUSP_CALL(sr->ctx, susp_calloc(sr->ctx, (size_t)sr->nt + 1, sizeof(int), &open));
  SUSP_CALL(sr->ctx, susp_calloc(sr->ctx, (size_t)sr->nt + 1, sizeof(int), &gstart));
  int nopen = sr->nt;
  for (int t = 0; t < sr->nt; t++)
    open[t] = t;
  double R = first_radius(sr, k), grow = 1.0;
  int rc = SUSP_OK;
  while (nopen > 0 && rc == SUSP_OK) {
    rc = check_period(sr, R);
    if (!rc) rc = knn_round(sr, k, R, open, &nopen, gstart, nbr, dk2, &grow);
    R *= grow;
  }
  susp_free(&open);
  susp_free(&gstart);
  return rc;
}

/* Every source with |x_j - y_t| < eps_t, sorted: CSR ptr [nt+1], idx (allocated here). The
 * groups are visited in spatial order: rows go to tmp and are copied in target order. */
static int within(search *sr, const double *eps, int *ptr, int **idx) {
  double emax = 0.0;
  for (int t = 0; t < sr->nt; t++)
    emax = fmax(emax, eps[t]);
  SUSP_CALL(sr->ctx, check_period(sr, emax));
  int *list = NULL, *gstart = NULL, *cnt = NULL, *tmp = NULL; /* [nt], [nt+1], [nt], [cap] */
  long *start = NULL, cap = 0, used = 0;                      /* [nt] */
  SUSP_CALL(sr->ctx, susp_calloc(sr->ctx, (size_t)sr->nt + 1, sizeof(int), &list));
  SUSP_CALL(sr->ctx, susp_calloc(sr->ctx, (size_t)sr->nt + 1, sizeof(int), &gstart));
  SUSP_CALL(sr->ctx, susp_calloc(sr->ctx, (size_t)sr->nt + 1, sizeof(int), &cnt));
  SUSP_CALL(sr->ctx, susp_calloc(sr->ctx, (size_t)sr->nt + 1, sizeof(long), &start));
  for (int t = 0; t < sr->nt; t++)
    list[t] = t;
  const int ng = group_for_radius(sr, list, sr->nt, emax, sr->rho, gstart);
  int rc = ng < 0 ? oom(sr) : SUSP_OK;
  for (int g = 0; g < ng && !rc; g++) {
    const int q0 = gstart[g], n = gstart[g + 1] - q0;
    double R = 0.0;
    for (int q = 0; q < n; q++)
      R = fmax(R, eps[list[q0 + q]]);
    susp_row_list rw;
    rc = query(sr, list + q0, n, R * (1.0 + 1e-9), eps, &rw);
    for (int q = 0; q < n && !rc; q++) {
      const int t = list[q0 + q];
      const long m = row_sources(sr, &rw, q);
      if (m < 0 || used + m > cap) {
        const long ncap = 2 * (used + (m > 0 ? m : 0)) + 1024;
        int *p = m < 0 ? NULL : realloc(tmp, (size_t)ncap * sizeof(int));
        if (!p) {
          rc = oom(sr);
          break;
        }
        tmp = p;
        cap = ncap;
      }
      start[t] = used;
      cnt[t] = 0;
      while (cnt[t] < m && sr->buf[cnt[t]].d2 < eps[t] * eps[t]) /* W(1) = 0: r = eps is out */
        tmp[used++] = sr->buf[cnt[t]++].idx;
    }
  }
  if (!rc) {
    ptr[0] = 0;
    for (int t = 0; t < sr->nt; t++)
      ptr[t + 1] = ptr[t] + cnt[t];
    rc = susp_calloc(sr->ctx, (size_t)ptr[sr->nt] + 1, sizeof(int), idx);
  }
  for (int t = 0; t < sr->nt && !rc; t++)
    if (cnt[t]) memcpy(*idx + ptr[t], tmp + start[t], sizeof(int) * (size_t)cnt[t]);
  free(tmp);
  susp_free(&list);
  susp_free(&gstart);
  susp_free(&cnt);
  susp_free(&start);
  return rc;
}

static int search_setup(susp_ctx *ctx, const gmls_params *p, const gmls_cloud *src, int nt,
                        const double *tx, search *sr) {
  memset(sr, 0, sizeof(*sr));
  sr->ctx = ctx;
  sr->dim = p->dim;
  sr->ns = src->n;
  sr->nt = nt;
  sr->sx = src->x;
  sr->tx = tx;
  if (p->domain) {
    sr->dom = *p->domain;
  } else { /* an open point set: no periodic direction (lengths unused) */
    sr->dom.kind = SUSP_DOMAIN_PERIODIC;
    for (int k = 0; k < 3; k++)
      sr->dom.length[k] = 1.0;
  }
  if (p->dim == 2) sr->dom.periodic[2] = 0; /* 2D points lie in z = 0 */
  SUSP_CALL(ctx, susp_neighbor_create(ctx, &sr->dom, 0.0, &sr->nb));
  SUSP_CALL(ctx, susp_calloc(ctx, 3 * ((size_t)sr->ns + nt) + 1, sizeof(double), &sr->pos));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)sr->ns + nt + 1, sizeof(double), &sr->ext));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)sr->ns + 1, sizeof(int), &sr->smap));
  return SUSP_OK;
}

static void search_free(search *sr) {
  susp_neighbor_destroy(&sr->nb);
  susp_free(&sr->pos);
  susp_free(&sr->ext);
  susp_free(&sr->smap);
  free(sr->buf);
  sr->buf = NULL;
}

/* Support by count: the k nearest, eps = mult * d_k. */
static int search_count(search *sr, const gmls_params *p, int *ptr, int **idx, double *eps) {
  double *dk2 = NULL; /* [nt] */
  SUSP_CALL(sr->ctx, susp_calloc(sr->ctx, (size_t)sr->nt + 1, sizeof(double), &dk2));
  SUSP_CALL(sr->ctx, susp_calloc(sr->ctx, (size_t)sr->nt * p->k + 1, sizeof(int), idx));
  const int rc = knn(sr, p->k, *idx, dk2);
  for (int t = 0; t <= sr->nt; t++)
    ptr[t] = t * p->k;
  for (int t = 0; t < sr->nt && !rc; t++)
    eps[t] = p->mult * sqrt(dk2[t]);
  susp_free(&dk2);
  return rc;
}

/* Support by spacing: h_t = distance to the nearest other source (the nearest with
 * non-zero distance among the two nearest), eps = mult * h_t, all sources within eps. */
static int search_spacing(search *sr, const gmls_params *p, int *ptr, int **idx, double *eps) {
  const int k = sr->ns >= 2 ? 2 : 1;
  int *nn = NULL;     /* [nt][k] */
  double *dk2 = NULL; /* [nt] */
  SUSP_CALL(sr->ctx, susp_calloc(sr->ctx, (size_t)sr->nt * k + 1, sizeof(int), &nn));
  SUSP_CALL(sr->ctx, susp_calloc(sr->ctx, (size_t)sr->nt + 1, sizeof(double), &dk2));
  int rc = knn(sr, k, nn, dk2);
  for (int t = 0; t < sr->nt && !rc; t++) {
    double d[3];
    const double *y = sr->tx + (size_t)t * sr->dim;
    gmls_disp(&sr->dom, sr->dim, sr->sx + (size_t)nn[t * k] * sr->dim, y, d);
    const double d0 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    eps[t] = p->mult * (d0 > 0.0 || k < 2 ? sqrt(d0) : sqrt(dk2[t]));
  }
  if (!rc) rc = within(sr, eps, ptr, idx);
  susp_free(&nn);
  susp_free(&dk2);
  return rc;
}

int gmls_search(susp_ctx *ctx, const gmls_params *p, const gmls_cloud *src, int nt,
                const double *tx, int *ptr, int **idx, double *eps) {
  search sr;
  int rc = search_setup(ctx, p, src, nt, tx, &sr);
  if (!rc && nt > 0)
    rc = p->support == GMLS_SUPPORT_COUNT ? search_count(&sr, p, ptr, idx, eps)
                                          : search_spacing(&sr, p, ptr, idx, eps);
  if (!rc && nt == 0) rc = susp_calloc(ctx, 1, sizeof(int), idx);
  search_free(&sr);
  return rc;
}
