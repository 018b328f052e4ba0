#include "neighbor.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Relative slack on the candidate radius so that round-off in the triangle inequality of the
 * skin argument can never drop a true pair. */
static const double NEIGHBOR_SLACK = 1e-10;

struct susp_neighbor {
  susp_ctx *ctx;
  susp_domain dom;
  double skin;
  int n, cap;        /* particles now; capacity of the per-particle arrays */
  int built;         /* 0: the next update rebuilds */
  double *pos;       /* [cap][3] positions of the last update, owned */
  double *ext;       /* [cap] extents of the last update, owned */
  double *pos_build; /* [cap][3] positions at the last build, owned */
  double *ext_build; /* [cap] extents at the last build, owned */
  long *cand_off;    /* [cap+1] CSR offsets of the candidate rows (full rows, ascending j) */
  int *cand;         /* [cand_cap] candidate neighbour indices, owned */
  long cand_cap;
  int *cell_of;    /* [cap] cell of each particle at the build */
  int *cell_list;  /* [cap] particles sorted by cell (ascending index within a cell) */
  int *cell_start; /* [cell_cap+1] start of each cell in cell_list */
  int cell_cap;
  int ncell[3];
  /* output buffers: pairs (a) and rows (b) */
  int *pi, *pj;    /* [pair_cap] */
  double *pr, *pd; /* [pair_cap][3], [pair_cap] */
  long pair_cap;
  long *row_off;   /* [cap+1] */
  int *rj;         /* [row_cap] */
  double *rr, *rd; /* [row_cap][3], [row_cap] */
  long row_cap;
  susp_neighbor_stats stats;
};

/* Grow *ptr (elements of size `size`) to at least `need` elements; *cap is updated. */
static int grow(susp_ctx *ctx, void *ptr, long *cap, long need, size_t size) {
  if (need <= *cap) return SUSP_OK;
  long ncap = *cap > 0 ? *cap : 64;
  while (ncap < need)
    ncap *= 2;
  SUSP_CALL(ctx, susp_realloc(ctx, (size_t)ncap, size, ptr));
  *cap = ncap;
  return SUSP_OK;
}

/* Grow an output list (index arrays a, b (may be NULL), vectors r [cap][3], lengths d) to hold
 * at least `need` entries. */
static int grow_list(susp_ctx *ctx, long *cap, long need, int **a, int **b, double **r,
                     double **d) {
  if (need <= *cap) return SUSP_OK;
  long ncap = *cap > 0 ? *cap : 64;
  while (ncap < need)
    ncap *= 2;
  long c;
  c = *cap;
  SUSP_CALL(ctx, grow(ctx, a, &c, ncap, sizeof(int)));
  if (b) {
    c = *cap;
    SUSP_CALL(ctx, grow(ctx, b, &c, ncap, sizeof(int)));
  }
  c = 3 * *cap;
  SUSP_CALL(ctx, grow(ctx, r, &c, 3 * ncap, sizeof(double)));
  c = *cap;
  SUSP_CALL(ctx, grow(ctx, d, &c, ncap, sizeof(double)));
  *cap = ncap;
  return SUSP_OK;
}

int susp_neighbor_create(susp_ctx *ctx, const susp_domain *dom, double skin, susp_neighbor **nb) {
  SUSP_CHECK(ctx, skin >= 0.0 && isfinite(skin), SUSP_ERR_INPUT,
             "neighbour skin %g must be finite and >= 0", skin);
  susp_neighbor *b = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *b, &b));
  b->ctx = ctx;
  b->dom = *dom;
  b->skin = skin;
  *nb = b;
  return SUSP_OK;
}

void susp_neighbor_destroy(susp_neighbor **nb) {
  if (!nb || !*nb) return;
  susp_neighbor *b = *nb;
  void *bufs[] = {b->pos,     b->ext,       b->pos_build,  b->ext_build, b->cand_off, b->cand,
                  b->cell_of, b->cell_list, b->cell_start, b->pi,        b->pj,       b->pr,
                  b->pd,      b->row_off,   b->rj,         b->rr,        b->rd};
  for (size_t k = 0; k < sizeof bufs / sizeof bufs[0]; k++)
    free(bufs[k]);
  free(b);
  *nb = NULL;
}

void susp_neighbor_invalidate(susp_neighbor *nb) {
  nb->built = 0;
}

susp_neighbor_stats susp_neighbor_stats_get(const susp_neighbor *nb) {
  return nb->stats;
}

/* Per-particle arrays sized for n particles. */
static int reserve_particles(susp_neighbor *b, int n) {
  if (n <= b->cap && b->cap > 0) return SUSP_OK;
  long cap = b->cap, c;
  const long need = n > 0 ? n : 1;
  c = cap;
  SUSP_CALL(b->ctx, grow(b->ctx, &b->pos, &c, 3 * need, sizeof(double)));
  c = cap;
  SUSP_CALL(b->ctx, grow(b->ctx, &b->pos_build, &c, 3 * need, sizeof(double)));
  c = cap;
  SUSP_CALL(b->ctx, grow(b->ctx, &b->ext, &c, need, sizeof(double)));
  c = cap;
  SUSP_CALL(b->ctx, grow(b->ctx, &b->ext_build, &c, need, sizeof(double)));
  c = cap;
  SUSP_CALL(b->ctx, grow(b->ctx, &b->cell_of, &c, need, sizeof(int)));
  c = cap;
  SUSP_CALL(b->ctx, grow(b->ctx, &b->cell_list, &c, need, sizeof(int)));
  c = cap;
  SUSP_CALL(b->ctx, grow(b->ctx, &b->cand_off, &c, need + 1, sizeof(long)));
  c = cap;
  SUSP_CALL(b->ctx, grow(b->ctx, &b->row_off, &c, need + 1, sizeof(long)));
  b->cap = (int)need;
  return SUSP_OK;
}

/* Minimum-image displacement x_j - x_i and its length (the one expression used everywhere, so
 * that the pair set equals a brute-force search bit for bit). */
static double pair_vector(const susp_domain *dom, const double *xi, const double *xj, double d[3]) {
  for (int k = 0; k < 3; k++)
    d[k] = xj[k] - xi[k];
  susp_domain_min_image(dom, d);
  return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

/* Does any particle violate the skin criterion (see neighbor.h)? */
static int needs_rebuild(const susp_neighbor *b) {
  const double half = 0.5 * b->skin;
  for (int i = 0; i < b->n; i++) {
    double d[3];
    const double moved = pair_vector(&b->dom, b->pos_build + 3 * i, b->pos + 3 * i, d);
    const double grew = fmax(0.0, b->ext[i] - b->ext_build[i]);
    if (!(moved + grew <= half)) return 1;
  }
  return 0;
}

/* Cell grid geometry of one build: cells per direction, origin and width. */
typedef struct cell_grid {
  int nc[3];
  double origin[3], width[3];
} cell_grid;

static void grid_layout(const susp_neighbor *b, double w, cell_grid *g) {
  const int n = b->n;
  for (int k = 0; k < 3; k++) {
    double lo = 0.0, span = b->dom.length[k];
    if (!b->dom.periodic[k]) { /* bin the particles' own extent (clamped edge cells) */
      double hi = -INFINITY;
      lo = INFINITY;
      for (int i = 0; i < n; i++) {
        lo = fmin(lo, b->pos[3 * i + k]);
        hi = fmax(hi, b->pos[3 * i + k]);
      }
      span = n > 0 ? hi - lo : 0.0;
    }
    double c = w > 0.0 ? floor(span / w) : 1.0;
    g->nc[k] = c < 1.0 ? 1 : (c > 1e6 ? 1000000 : (int)c);
    g->origin[k] = lo;
  }
  /* Keep the number of cells O(n): merge cells in the direction with the most of them. */
  const double max_cells = 2.0 * n + 27.0;
  while ((double)g->nc[0] * g->nc[1] * g->nc[2] > max_cells) {
    int k = 0;
    for (int q = 1; q < 3; q++)
      if (g->nc[q] > g->nc[k]) k = q;
    g->nc[k] = g->nc[k] * 4 / 5 > 0 ? g->nc[k] * 4 / 5 : 1;
  }
  for (int k = 0; k < 3; k++) {
    double span = b->dom.periodic[k] ? b->dom.length[k] : 0.0;
    if (!b->dom.periodic[k])
      for (int i = 0; i < n; i++)
        span = fmax(span, b->pos[3 * i + k] - g->origin[k]);
    g->width[k] = span > 0.0 ? span / g->nc[k] : 1.0;
  }
}

static int cell_coord(const susp_neighbor *b, const cell_grid *g, const double *x, int k) {
  double u = x[k] - g->origin[k];
  if (b->dom.periodic[k]) u -= b->dom.length[k] * floor(u / b->dom.length[k]);
  double c = floor(u / g->width[k]);
  if (!(c >= 0.0)) return 0; /* also catches NaN (positions are checked before) */
  return c >= g->nc[k] ? g->nc[k] - 1 : (int)c;
}

/* Bin particles into cells (stable counting sort: ascending index within a cell). */
static int bin_particles(susp_neighbor *b, const cell_grid *g) {
  const int ncell = g->nc[0] * g->nc[1] * g->nc[2];
  long cap = b->cell_cap;
  SUSP_CALL(b->ctx, grow(b->ctx, &b->cell_start, &cap, ncell + 1, sizeof(int)));
  b->cell_cap = (int)cap;
  memset(b->cell_start, 0, (size_t)(ncell + 1) * sizeof(int));
  for (int i = 0; i < b->n; i++) {
    const double *x = b->pos + 3 * i;
    const int c = (cell_coord(b, g, x, 0) * g->nc[1] + cell_coord(b, g, x, 1)) * g->nc[2] +
                  cell_coord(b, g, x, 2);
    b->cell_of[i] = c;
    b->cell_start[c + 1]++;
  }
  for (int c = 0; c < ncell; c++)
    b->cell_start[c + 1] += b->cell_start[c];
  for (int i = 0; i < b->n; i++)
    b->cell_list[b->cell_start[b->cell_of[i]]++] = i;
  for (int c = ncell; c > 0; c--)
    b->cell_start[c] = b->cell_start[c - 1];
  b->cell_start[0] = 0;
  return SUSP_OK;
}

/* The distinct neighbouring cell coordinates of coordinate c in direction k (at most 3). */
static int stencil_1d(const susp_neighbor *b, const cell_grid *g, int k, int c, int out[3]) {
  const int nc = g->nc[k];
  int m = 0;
  if (b->dom.periodic[k] && nc < 3) { /* every cell once: no duplicate images */
    for (int q = 0; q < nc; q++)
      out[m++] = q;
    return m;
  }
  for (int dc = -1; dc <= 1; dc++) {
    int q = c + dc;
    if (b->dom.periodic[k])
      q = (q + nc) % nc;
    else if (q < 0 || q >= nc)
      continue;
    out[m++] = q;
  }
  return m;
}

static int cmp_int(const void *a, const void *b) {
  const int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

static void sort_row(int *row, long m) {
  if (m > 32) {
    qsort(row, (size_t)m, sizeof(int), cmp_int);
    return;
  }
  for (long s = 1; s < m; s++) {
    const int v = row[s];
    long t = s - 1;
    for (; t >= 0 && row[t] > v; t--)
      row[t + 1] = row[t];
    row[t + 1] = v;
  }
}

/* Append the candidates of particle i (all j != i within ext_i + ext_j + skin), sorted. */
static int candidate_row(susp_neighbor *b, const cell_grid *g, int i, long *count) {
  const double *xi = b->pos + 3 * i;
  int s[3][3], m[3];
  for (int k = 0; k < 3; k++)
    m[k] = stencil_1d(b, g, k, cell_coord(b, g, xi, k), s[k]);
  const long start = *count;
  for (int a = 0; a < m[0]; a++)
    for (int c = 0; c < m[1]; c++)
      for (int e = 0; e < m[2]; e++) {
        const int cell = (s[0][a] * g->nc[1] + s[1][c]) * g->nc[2] + s[2][e];
        for (int t = b->cell_start[cell]; t < b->cell_start[cell + 1]; t++) {
          const int j = b->cell_list[t];
          if (j == i) continue;
          double d[3];
          const double cut = b->ext[i] + b->ext[j] + b->skin;
          if (pair_vector(&b->dom, xi, b->pos + 3 * j, d) >= cut * (1.0 + NEIGHBOR_SLACK)) continue;
          SUSP_CALL(b->ctx, grow(b->ctx, &b->cand, &b->cand_cap, *count + 1, sizeof(int)));
          b->cand[(*count)++] = j;
        }
      }
  if (*count > start) sort_row(b->cand + start, *count - start); /* cand may still be NULL */
  return SUSP_OK;
}

static int rebuild(susp_neighbor *b) {
  double max_ext = 0.0;
  for (int i = 0; i < b->n; i++)
    max_ext = fmax(max_ext, b->ext[i]);
  cell_grid g;
  grid_layout(b, (2.0 * max_ext + b->skin) * (1.0 + 2.0 * NEIGHBOR_SLACK), &g);
  SUSP_CALL(b->ctx, bin_particles(b, &g));
  long count = 0;
  b->cand_off[0] = 0;
  for (int i = 0; i < b->n; i++) {
    SUSP_CALL(b->ctx, candidate_row(b, &g, i, &count));
    b->cand_off[i + 1] = count;
  }
  memcpy(b->pos_build, b->pos, 3 * (size_t)b->n * sizeof(double));
  memcpy(b->ext_build, b->ext, (size_t)b->n * sizeof(double));
  for (int k = 0; k < 3; k++)
    b->stats.ncell[k] = g.nc[k];
  b->stats.candidates = count / 2;
  b->stats.rebuilds++;
  b->built = 1;
  return SUSP_OK;
}

int susp_neighbor_update(susp_neighbor *nb, int n, const double *pos, const double *ext,
                         int *rebuilt) {
  susp_ctx *ctx = nb->ctx;
  SUSP_CHECK(ctx, n >= 0, SUSP_ERR_INPUT, "particle count %d must not be negative", n);
  for (int i = 0; i < n; i++) {
    SUSP_CHECK(ctx, isfinite(pos[3 * i]) && isfinite(pos[3 * i + 1]) && isfinite(pos[3 * i + 2]),
               SUSP_ERR_NONFINITE, "particle %d has a non-finite position (%g, %g, %g)", i,
               pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    SUSP_CHECK(ctx, ext[i] >= 0.0 && isfinite(ext[i]), SUSP_ERR_INPUT,
               "particle %d has neighbour extent %g (must be finite and >= 0)", i, ext[i]);
  }
  if (n != nb->n) nb->built = 0;
  SUSP_CALL(ctx, reserve_particles(nb, n));
  nb->n = n;
  memcpy(nb->pos, pos, 3 * (size_t)n * sizeof(double));
  memcpy(nb->ext, ext, (size_t)n * sizeof(double));
  nb->stats.updates++;
  const int need = !nb->built || needs_rebuild(nb);
  if (need) SUSP_CALL(ctx, rebuild(nb));
  if (rebuilt) *rebuilt = need;
  return SUSP_OK;
}

/* Exact test of candidate pair (i, j); returns 1 and fills d, dist if it is a neighbour. */
static int exact_pair(const susp_neighbor *b, int i, int j, double d[3], double *dist) {
  *dist = pair_vector(&b->dom, b->pos + 3 * i, b->pos + 3 * j, d);
  return *dist < b->ext[i] + b->ext[j];
}

int susp_neighbor_pairs(susp_neighbor *nb, susp_pair_list *out) {
  susp_ctx *ctx = nb->ctx;
  SUSP_CHECK(ctx, nb->built, SUSP_ERR_INTERNAL, "susp_neighbor_pairs before any update");
  long np = 0;
  for (int i = 0; i < nb->n; i++)
    for (long t = nb->cand_off[i]; t < nb->cand_off[i + 1]; t++) {
      const int j = nb->cand[t];
      double d[3], dist;
      if (j <= i || !exact_pair(nb, i, j, d, &dist)) continue;
      SUSP_CALL(ctx, grow_list(ctx, &nb->pair_cap, np + 1, &nb->pi, &nb->pj, &nb->pr, &nb->pd));
      nb->pi[np] = i;
      nb->pj[np] = j;
      nb->pd[np] = dist;
      memcpy(nb->pr + 3 * np, d, sizeof d);
      np++;
    }
  *out = (susp_pair_list){np, nb->pi, nb->pj, nb->pr, nb->pd};
  return SUSP_OK;
}

int susp_neighbor_rows(susp_neighbor *nb, int lo, int hi, susp_row_list *out) {
  susp_ctx *ctx = nb->ctx;
  SUSP_CHECK(ctx, nb->built, SUSP_ERR_INTERNAL, "susp_neighbor_rows before any update");
  SUSP_CHECK(ctx, 0 <= lo && lo <= hi && hi <= nb->n, SUSP_ERR_INTERNAL,
             "owned range [%d, %d) outside [0, %d)", lo, hi, nb->n);
  long m = 0;
  nb->row_off[0] = 0;
  for (int i = lo; i < hi; i++) {
    for (long t = nb->cand_off[i]; t < nb->cand_off[i + 1]; t++) {
      const int j = nb->cand[t];
      double d[3], dist;
      if (!exact_pair(nb, i, j, d, &dist)) continue;
      SUSP_CALL(ctx, grow_list(ctx, &nb->row_cap, m + 1, &nb->rj, NULL, &nb->rr, &nb->rd));
      nb->rj[m] = j;
      nb->rd[m] = dist;
      memcpy(nb->rr + 3 * m, d, sizeof d);
      m++;
    }
    nb->row_off[i - lo + 1] = m;
  }
  *out = (susp_row_list){lo, hi, nb->row_off, nb->rj, nb->rr, nb->rd};
  return SUSP_OK;
}

/* Exact row of particle i straight from the cells (for susp_neighbor_query). */
static int query_row(susp_neighbor *b, const cell_grid *g, int i, long *m) {
  const double *xi = b->pos + 3 * i;
  int s[3][3], cnt[3];
  for (int k = 0; k < 3; k++)
    cnt[k] = stencil_1d(b, g, k, cell_coord(b, g, xi, k), s[k]);
  const long start = *m;
  for (int a = 0; a < cnt[0]; a++)
    for (int c = 0; c < cnt[1]; c++)
      for (int e = 0; e < cnt[2]; e++) {
        const int cell = (s[0][a] * g->nc[1] + s[1][c]) * g->nc[2] + s[2][e];
        for (int t = b->cell_start[cell]; t < b->cell_start[cell + 1]; t++) {
          const int j = b->cell_list[t];
          double d[3], dist;
          if (j == i || !exact_pair(b, i, j, d, &dist)) continue;
          SUSP_CALL(b->ctx, grow_list(b->ctx, &b->row_cap, *m + 1, &b->rj, NULL, &b->rr, &b->rd));
          b->rj[*m] = j;
          (*m)++;
        }
      }
  /* ascending j, as rows (b) are; then the vectors in that order */
  sort_row(b->rj + start, *m - start);
  for (long t = start; t < *m; t++)
    b->rd[t] = pair_vector(&b->dom, xi, b->pos + 3 * b->rj[t], b->rr + 3 * t);
  return SUSP_OK;
}

int susp_neighbor_query(susp_neighbor *nb, int n, const double *pos, const double *ext, int lo,
                        int hi, susp_row_list *out) {
  susp_ctx *ctx = nb->ctx;
  SUSP_CHECK(ctx, n >= 0 && 0 <= lo && lo <= hi && hi <= n, SUSP_ERR_INTERNAL,
             "query range [%d, %d) outside [0, %d)", lo, hi, n);
  SUSP_CALL(ctx, reserve_particles(nb, n));
  nb->n = n;
  memcpy(nb->pos, pos, 3 * (size_t)n * sizeof(double));
  memcpy(nb->ext, ext, (size_t)n * sizeof(double));
  double max_ext = 0.0;
  for (int i = 0; i < n; i++) {
    SUSP_CHECK(ctx, isfinite(pos[3 * i]) && isfinite(pos[3 * i + 1]) && isfinite(pos[3 * i + 2]),
               SUSP_ERR_NONFINITE, "point %d has a non-finite position", i);
    SUSP_CHECK(ctx, ext[i] >= 0.0 && isfinite(ext[i]), SUSP_ERR_INPUT,
               "point %d has neighbour extent %g (must be finite and >= 0)", i, ext[i]);
    max_ext = fmax(max_ext, ext[i]);
  }
  cell_grid g;
  grid_layout(nb, 2.0 * max_ext * (1.0 + 2.0 * NEIGHBOR_SLACK), &g);
  SUSP_CALL(ctx, bin_particles(nb, &g));
  nb->built = 0; /* no candidate lists: the next update rebuilds */
  long m = 0;
  nb->row_off[0] = 0;
  for (int i = lo; i < hi; i++) {
    SUSP_CALL(ctx, query_row(nb, &g, i, &m));
    nb->row_off[i - lo + 1] = m;
  }
  *out = (susp_row_list){lo, hi, nb->row_off, nb->rj, nb->rr, nb->rd};
  return SUSP_OK;
}
