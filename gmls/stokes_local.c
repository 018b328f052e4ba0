/* Local rebuild after the bodies moved (gmls/stokes_local_impl.h): the old <-> new point map of
 * two clouds and the stencil sets that copy the still-valid stencils of the old cloud. */
#include "stokes_local_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A point with its index, sorted by its coordinates (bit-identical positions compare equal). */
typedef struct keyed {
  double x[3];
  int idx;
} keyed;

static int keyed_cmp(const void *pa, const void *pb) {
  const keyed *a = pa, *b = pb;
  for (int k = 0; k < 3; k++)
    if (a->x[k] != b->x[k]) return a->x[k] < b->x[k] ? -1 : 1;
  return (a->idx > b->idx) - (a->idx < b->idx);
}

/* Pair old points [a0, a1) with new points [b0, b1) at identical positions. */
static int match_range(susp_ctx *ctx, const double *xo, int a0, int a1, const double *xn, int b0,
                       int b1, gmls_point_map *m) {
  const int na = a1 - a0, nb = b1 - b0;
  if (na <= 0 || nb <= 0) return SUSP_OK;
  keyed *ka = NULL, *kb = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)na, sizeof(keyed), &ka));
  int rc = susp_calloc(ctx, (size_t)nb, sizeof(keyed), &kb);
  if (!rc) {
    for (int i = 0; i < na; i++) {
      memcpy(ka[i].x, xo + 3 * (size_t)(a0 + i), sizeof(ka[i].x));
      ka[i].idx = a0 + i;
    }
    for (int i = 0; i < nb; i++) {
      memcpy(kb[i].x, xn + 3 * (size_t)(b0 + i), sizeof(kb[i].x));
      kb[i].idx = b0 + i;
    }
    qsort(ka, (size_t)na, sizeof(keyed), keyed_cmp);
    qsort(kb, (size_t)nb, sizeof(keyed), keyed_cmp);
    int i = 0, j = 0;
    while (i < na && j < nb) {
      const int c = memcmp(ka[i].x, kb[j].x, sizeof(ka[i].x)) == 0 ? 0 : keyed_cmp(&ka[i], &kb[j]);
      if (c == 0) {
        m->old_to_new[ka[i].idx] = kb[j].idx;
        m->new_to_old[kb[j].idx] = ka[i].idx;
        i++;
        j++;
      } else if (c < 0) {
        i++;
      } else {
        j++;
      }
    }
  }
  susp_free(&ka);
  susp_free(&kb);
  return rc;
}

/* Cell of coordinate v in direction k of the added-point grid (wrapped where periodic). */
static int grid_cell(const gmls_point_map *m, int k, double v) {
  int c = (int)floor((v - m->lo[k]) / m->cell[k]);
  if (m->periodic[k]) {
    c %= m->nc[k];
    if (c < 0) c += m->nc[k];
  } else {
    c = c < 0 ? 0 : (c >= m->nc[k] ? m->nc[k] - 1 : c);
  }
  return c;
}

/* The cell grid over the added points, cells of side >= reach (the largest support radius a
 * test will ask about is found per call; here reach is the box's h-independent bound of
 * grid_reach below, so a target's query covers its own cell and the 26 around it). */
static int grid_build(susp_ctx *ctx, const gmls_stokes_cloud *cl, double reach, gmls_point_map *m) {
  long ncell = 1;
  for (int k = 0; k < 3; k++) {
    const double L = cl->box.hi[k] - cl->box.lo[k];
    m->lo[k] = cl->box.lo[k];
    m->periodic[k] = cl->periodic && cl->dom.periodic[k];
    m->nc[k] = (int)fmax(1.0, floor(L / reach));
    m->cell[k] = L / m->nc[k];
    ncell *= m->nc[k];
  }
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)ncell + 1, sizeof(int), &m->start));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)m->nadded + 1, sizeof(int), &m->sorted));
  int *cellof = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)m->nadded + 1, sizeof(int), &cellof));
  int q = 0;
  for (int i = 0; i < m->n_new; i++) {
    if (m->new_to_old[i] >= 0) continue;
    const double *x = m->xnew + 3 * (size_t)i;
    cellof[q] = grid_cell(m, 0, x[0]) +
                m->nc[0] * (grid_cell(m, 1, x[1]) + m->nc[1] * grid_cell(m, 2, x[2]));
    m->start[cellof[q] + 1]++;
    q++;
  }
  for (long c = 0; c < ncell; c++)
    m->start[c + 1] += m->start[c];
  int *fill = NULL;
  int rc = susp_calloc(ctx, (size_t)ncell + 1, sizeof(int), &fill);
  if (!rc) {
    memcpy(fill, m->start, sizeof(int) * (size_t)ncell);
    q = 0;
    for (int i = 0; i < m->n_new; i++)
      if (m->new_to_old[i] < 0) m->sorted[fill[cellof[q++]]++] = i;
  }
  susp_free(&fill);
  susp_free(&cellof);
  return rc;
}

int gmls_point_map_build(susp_ctx *ctx, const gmls_stokes_cloud *co, const gmls_stokes_cloud *cn,
                         gmls_point_map *m) {
  memset(m, 0, sizeof(*m));
  SUSP_CHECK(ctx, co->nbodies == cn->nbodies, SUSP_ERR_INTERNAL,
             "local rebuild: %d bodies before, %d after", co->nbodies, cn->nbodies);
  m->n_old = co->pts.n;
  m->n_new = cn->pts.n;
  m->xnew = cn->pts.x;
  m->dom = cn->dom;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)m->n_old + 1, sizeof(int), &m->old_to_new));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)m->n_new + 1, sizeof(int), &m->new_to_old));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)m->n_new + 1, 1, &m->fresh));
  for (int i = 0; i < m->n_old; i++)
    m->old_to_new[i] = -1;
  for (int i = 0; i < m->n_new; i++)
    m->new_to_old[i] = -1;
  const double *xo = co->pts.x, *xn = cn->pts.x;
  SUSP_CALL(ctx, match_range(ctx, xo, 0, co->nfluid, xn, 0, cn->nfluid, m));
  SUSP_CALL(ctx, match_range(ctx, xo, co->nfluid, co->nfluid + co->nwall, xn, cn->nfluid,
                             cn->nfluid + cn->nwall, m));
  for (int b = 0; b < co->nbodies; b++)
    SUSP_CALL(ctx, match_range(ctx, xo, co->body_ptr[b], co->body_ptr[b + 1], xn, cn->body_ptr[b],
                               cn->body_ptr[b + 1], m));
  m->monotone = 1;
  int last = -1;
  for (int i = 0; i < m->n_old; i++) {
    if (m->old_to_new[i] < 0) continue;
    if (m->old_to_new[i] <= last) m->monotone = 0;
    last = m->old_to_new[i];
  }
  for (int i = 0; i < m->n_new; i++)
    m->nadded += m->new_to_old[i] < 0;
  /* cells of side >= the largest support radius of the Stokes stencils: about 2.9 h at m = 2 and
   * 3.5 h at m = 4 (k ~ 1.25 x 2.7 x the basis size nearest points); a target whose eps exceeds
   * the cell is tested against all added points (below) */
  double vol = 1.0;
  for (int k = 0; k < 3; k++)
    vol *= cn->box.hi[k] - cn->box.lo[k];
  const double h = cbrt(vol / fmax(1.0, (double)cn->pts.n));
  SUSP_CALL(ctx, grid_build(ctx, cn, 4.0 * h, m));
  return SUSP_OK;
}

void gmls_point_map_free(gmls_point_map *m) {
  if (!m) return;
  susp_free(&m->old_to_new);
  susp_free(&m->new_to_old);
  susp_free(&m->start);
  susp_free(&m->sorted);
  susp_free(&m->fresh);
  susp_free(&m->guard);
  memset(m, 0, sizeof(*m));
}

/* Room for `add` more guards (the array grows, its entries kept). */
static int guard_grow(susp_ctx *ctx, gmls_point_map *m, int add) {
  gmls_guard *g = realloc(m->guard, sizeof(gmls_guard) * (size_t)(m->nguard + add + 1));
  SUSP_CHECK(ctx, g, SUSP_ERR_MEMORY, "local rebuild: out of memory for %d guards",
             m->nguard + add);
  m->guard = g;
  return SUSP_OK;
}

int gmls_point_map_guard(susp_ctx *ctx, gmls_point_map *m, const double *old_c, const double *new_c,
                         const double *radius, int nb, double reach) {
  susp_free(&m->guard);
  m->nguard = 0;
  SUSP_CALL(ctx, guard_grow(ctx, m, 2 * nb));
  for (int b = 0; b < nb; b++) {
    if (memcmp(old_c + 3 * b, new_c + 3 * b, 3 * sizeof(double)) == 0) continue;
    for (int side = 0; side < 2; side++) {
      gmls_guard *g = m->guard + m->nguard++;
      *g = (gmls_guard){.a = radius[b], .cf = 0.0, .lo = -INFINITY, .hi = reach};
      memcpy(g->c, (side ? new_c : old_c) + 3 * b, sizeof(g->c));
    }
  }
  return SUSP_OK;
}

/* The pose of centre c of en as a guard with distances [lo, hi). */
static gmls_guard enrich_pose(const gmls_enrich *en, int c, double lo, double hi) {
  gmls_guard g = {.a = en->radius[c], .cf = en->focal ? en->focal[c] : 0.0, .lo = lo, .hi = hi};
  memcpy(g.c, en->centre + 3 * (size_t)c, sizeof(g.c));
  if (g.cf > 0.0) memcpy(g.e, en->axis + 3 * (size_t)c, sizeof(g.e));
  return g;
}

/* 1 if centre c has the same pose and functions in both enrichments (bit for bit). */
static int same_pose(const gmls_enrich *p, const gmls_enrich *q, int c) {
  const gmls_guard a = enrich_pose(p, c, 0.0, 0.0), b = enrich_pose(q, c, 0.0, 0.0);
  return memcmp(a.c, b.c, sizeof(a.c)) == 0 && a.a == b.a && a.cf == b.cf &&
         (a.cf == 0.0 || memcmp(a.e, b.e, sizeof(a.e)) == 0);
}

int gmls_point_map_guard_enrich(susp_ctx *ctx, gmls_point_map *m, const gmls_enrich *en_old,
                                const gmls_enrich *en_new, double margin) {
  SUSP_CHECK(ctx, en_old->n == en_new->n && margin >= 1.0, SUSP_ERR_INTERNAL,
             "local rebuild: %d enrichment centres before the move, %d after (margin %g)",
             en_old->n, en_new->n, margin);
  SUSP_CALL(ctx, guard_grow(ctx, m, 2 * en_new->n));
  const double bo = en_old->band, bn = en_new->band;
  for (int c = 0; c < en_new->n; c++) {
    if (!same_pose(en_old, en_new, c)) { /* every target in either band */
      m->guard[m->nguard++] = enrich_pose(en_old, c, -INFINITY, margin * bo);
      m->guard[m->nguard++] = enrich_pose(en_new, c, -INFINITY, margin * bn);
    } else if (bo != bn) { /* the targets whose band test (s < band) may flip */
      m->guard[m->nguard++] = enrich_pose(en_new, c, fmin(bo, bn) / margin, margin * fmax(bo, bn));
    }
  }
  return SUSP_OK;
}

/* 1 if y is inside a guard (gmls_point_map_guard, gmls_point_map_guard_enrich). */
static int guarded(const gmls_point_map *m, const double y[3]) {
  for (int q = 0; q < m->nguard; q++) {
    const gmls_guard *g = m->guard + q;
    double d[3];
    gmls_disp(&m->dom, 3, y, g->c, d);        /* y - c, as gmls_enrich_select forms it */
    if (g->cf == 0.0 && g->lo == -INFINITY) { /* a ball of radius a + hi */
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < (g->a + g->hi) * (g->a + g->hi)) return 1;
      continue;
    }
    const double s = gmls_enrich_pose_distance(g->a, g->cf, g->e, d);
    if (s >= g->lo && s < g->hi) return 1;
  }
  return 0;
}

/* 1 if an added point lies closer than eps to y (min image where periodic). */
static int added_within(const gmls_point_map *m, const double y[3], double eps) {
  if (m->nadded == 0) return 0;
  const double e2 = eps * eps;
  int lo[3], hi[3], all = 0;
  for (int k = 0; k < 3; k++) {
    if (eps > m->cell[k]) all = 1;
    const int c = grid_cell(m, k, y[k]);
    lo[k] = c - 1;
    hi[k] = c + 1;
    if (m->periodic[k] && m->nc[k] <= 3) { /* the block wraps onto itself: every cell once */
      lo[k] = 0;
      hi[k] = m->nc[k] - 1;
    }
  }
  if (all) { /* support wider than a cell: every added point */
    for (int q = 0; q < m->nadded; q++) {
      double d[3];
      gmls_disp(&m->dom, 3, m->xnew + 3 * (size_t)m->sorted[q], y, d);
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < e2) return 1;
    }
    return 0;
  }
  for (int a = lo[0]; a <= hi[0]; a++)
    for (int b = lo[1]; b <= hi[1]; b++)
      for (int c = lo[2]; c <= hi[2]; c++) {
        int cc[3] = {a, b, c}, skip = 0;
        for (int k = 0; k < 3; k++) {
          if (m->periodic[k])
            cc[k] = (cc[k] % m->nc[k] + m->nc[k]) % m->nc[k];
          else
            skip |= cc[k] < 0 || cc[k] >= m->nc[k];
        }
        if (skip) continue;
        const int cell = cc[0] + m->nc[0] * (cc[1] + m->nc[1] * cc[2]);
        for (int q = m->start[cell]; q < m->start[cell + 1]; q++) {
          double d[3];
          gmls_disp(&m->dom, 3, m->xnew + 3 * (size_t)m->sorted[q], y, d);
          if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < e2) return 1;
        }
      }
  return 0;
}

/* Old target index of new target t (-1: none), when its old stencil is still exact: the target
 * kept, every neighbour kept, no added point within eps, and (for a map that reorders kept
 * points) the renumbered neighbours still in the (distance, index) order of the search. */
static int old_target(const gmls_point_map *m, const gmls_cloud *src, const gmls_stencils *old,
                      int old_first, int inew) {
  const int io = m->new_to_old[inew], ot = io - old_first;
  if (io < 0 || ot < 0 || ot >= old->nt) return -1;
  for (int k = old->nbr_ptr[ot]; k < old->nbr_ptr[ot + 1]; k++)
    if (m->old_to_new[old->nbr_idx[k]] < 0) return -1;
  const double *y = src->x + 3 * (size_t)inew;
  if (added_within(m, y, old->eps[ot]) || guarded(m, y)) return -1;
  if (!m->monotone) {
    double dprev = -1.0;
    int jprev = -1;
    for (int k = old->nbr_ptr[ot]; k < old->nbr_ptr[ot + 1]; k++) {
      const int j = m->old_to_new[old->nbr_idx[k]];
      double d[3];
      gmls_disp(&m->dom, 3, src->x + 3 * (size_t)j, y, d);
      const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      if (d2 == dprev && j < jprev) return -1;
      dprev = d2;
      jprev = j;
    }
  }
  return ot;
}

/* Column kind of an operator's CSR: source index x ncomp + component, or a plain node index. */
static int op_node_columns(gmls_op op) {
  return op == GMLS_OP_STAG_LAPLACIAN;
}

int gmls_stencils_reuse(susp_ctx *ctx, const gmls_params *p, const gmls_cloud *src, int first,
                        int nt, const gmls_op *ops, int nops, const gmls_stencils *old,
                        int old_first, gmls_point_map *map, gmls_stencils **out) {
  *out = NULL;
  const double *tx = src->x + 3 * (size_t)first;
  int usable = old && map && !(p->store & GMLS_STORE_FUNCTIONALS) && old->dim == 3 &&
               src->dim == 3 && old->p.basis == p->basis && old->p.degree == p->degree &&
               old->p.k == p->k;
  for (int q = 0; q < nops && usable; q++)
    usable = ops[q] != GMLS_OP_EDGE_DIV && old->op[ops[q]] != NULL;
  if (!usable) {
    SUSP_CALL(ctx, gmls_stencils_compute(ctx, p, src, nt, tx, ops, nops, out));
    if (map) {
      map->computed += nt;
      memset(map->fresh + first, 1, (size_t)nt);
    }
    return SUSP_OK;
  }
  int *from = NULL;  /* [nt] old target, or -(1 + position in the fresh set) */
  double *fx = NULL; /* [nfresh][3] targets computed fresh */
  gmls_stencils *fresh = NULL, *s = NULL;
  int rc = susp_calloc(ctx, (size_t)nt + 1, sizeof(int), &from);
  if (!rc) rc = susp_calloc(ctx, 3 * (size_t)nt + 1, sizeof(double), &fx);
  int nfresh = 0;
  for (int t = 0; t < nt && !rc; t++) {
    const int ot = old_target(map, src, old, old_first, first + t);
    if (ot >= 0) {
      from[t] = ot;
    } else {
      memcpy(fx + 3 * (size_t)nfresh, tx + 3 * (size_t)t, 3 * sizeof(double));
      from[t] = -1 - nfresh++;
      map->fresh[first + t] = 1;
    }
  }
  if (!rc && nfresh > 0) rc = gmls_stencils_compute(ctx, p, src, nfresh, fx, ops, nops, &fresh);
  if (!rc) rc = susp_calloc(ctx, 1, sizeof(*s), &s);
  if (rc) goto done;
  s->nt = nt;
  s->dim = 3;
  s->p = *p;
  s->p.domain = NULL;
  if (fresh) s->timing = gmls_stencils_timing(fresh);
  /* an upper bound: the old maximum may come from a target not copied */
  s->max_cond = fresh ? fmax(old->max_cond, gmls_stencils_max_cond(fresh)) : old->max_cond;
  /* neighbour lists: copied (renumbered) or fresh */
  if ((rc = susp_calloc(ctx, (size_t)nt + 1, sizeof(int), &s->nbr_ptr))) goto done;
  if ((rc = susp_calloc(ctx, (size_t)nt + 1, sizeof(double), &s->eps))) goto done;
  for (int t = 0; t < nt; t++) {
    const int f = from[t];
    const int cnt = f >= 0 ? old->nbr_ptr[f + 1] - old->nbr_ptr[f]
                           : fresh->nbr_ptr[-1 - f + 1] - fresh->nbr_ptr[-1 - f];
    s->nbr_ptr[t + 1] = s->nbr_ptr[t] + cnt;
    s->eps[t] = f >= 0 ? old->eps[f] : fresh->eps[-1 - f];
  }
  if ((rc = susp_calloc(ctx, (size_t)s->nbr_ptr[nt] + 1, sizeof(int), &s->nbr_idx))) goto done;
  for (int t = 0; t < nt; t++) {
    const int f = from[t];
    int *dst = s->nbr_idx + s->nbr_ptr[t];
    if (f >= 0)
      for (int k = old->nbr_ptr[f]; k < old->nbr_ptr[f + 1]; k++)
        *dst++ = map->old_to_new[old->nbr_idx[k]];
    else
      for (int k = fresh->nbr_ptr[-1 - f]; k < fresh->nbr_ptr[-f]; k++)
        *dst++ = fresh->nbr_idx[k];
  }
  /* operator weights: row r = t * nout + o; columns renumbered for copied targets */
  for (int q = 0; q < nops && !rc; q++) {
    const gmls_csr *a = old->op[ops[q]], *b = fresh ? gmls_stencils_op(fresh, ops[q]) : NULL;
    const int nout = a->nrows / old->nt, nd = op_node_columns(ops[q]) ? 1 : a->ncols / map->n_old;
    long nnz = 0;
    for (int t = 0; t < nt; t++) {
      const int f = from[t];
      const gmls_csr *c = f >= 0 ? a : b;
      const int ct = f >= 0 ? f : -1 - f;
      nnz += c->rowptr[(ct + 1) * nout] - c->rowptr[ct * nout];
    }
    gmls_csr *m = NULL;
    if ((rc = gmls_csr_alloc(ctx, nt * nout, src->n * nd, (int)nnz, &m))) break;
    s->op[ops[q]] = m;
    int e = 0;
    for (int t = 0; t < nt; t++) {
      const int f = from[t];
      const gmls_csr *c = f >= 0 ? a : b;
      const int ct = f >= 0 ? f : -1 - f;
      for (int o = 0; o < nout; o++) {
        const int r = ct * nout + o;
        for (int z = c->rowptr[r]; z < c->rowptr[r + 1]; z++, e++) {
          m->col[e] = f >= 0 ? map->old_to_new[c->col[z] / nd] * nd + c->col[z] % nd : c->col[z];
          m->val[e] = c->val[z];
        }
        m->rowptr[t * nout + o + 1] = e;
      }
    }
  }
  if (!rc && old->edge_grad) { /* staggered: the edge gradient, rows are edge ids */
    const gmls_csr *a = old->edge_grad, *b = fresh ? gmls_stencils_edge_grad(fresh) : NULL;
    const int ne = s->nbr_ptr[nt];
    gmls_csr *g = NULL;
    if (!(rc = gmls_csr_alloc(ctx, ne, src->n, 2 * (ne - nt), &g))) {
      s->edge_grad = g;
      int e = 0;
      for (int t = 0; t < nt; t++) {
        const int f = from[t];
        const gmls_csr *c = f >= 0 ? a : b;
        const int k0 = f >= 0 ? old->nbr_ptr[f] : fresh->nbr_ptr[-1 - f];
        const int cnt = s->nbr_ptr[t + 1] - s->nbr_ptr[t];
        for (int k = 0; k < cnt; k++) {
          for (int z = c->rowptr[k0 + k]; z < c->rowptr[k0 + k + 1]; z++, e++) {
            g->col[e] = f >= 0 ? map->old_to_new[c->col[z]] : c->col[z];
            g->val[e] = c->val[z];
          }
          g->rowptr[s->nbr_ptr[t] + k + 1] = e;
        }
      }
    }
  }
  if (!rc) {
    map->reused += nt - nfresh;
    map->computed += nfresh;
  }
done:
  susp_free(&from);
  susp_free(&fx);
  gmls_stencils_destroy(&fresh);
  if (rc)
    gmls_stencils_destroy(&s);
  else
    *out = s;
  return rc;
}

int gmls_linsys_copy_rows(susp_ctx *ctx, gmls_linsys *sys, long long *nnz, long long *cap,
                          int *nrow, const gmls_linsys *prev, int r0, int nr,
                          const gmls_point_map *m) {
  SUSP_CHECK(ctx, m->monotone && r0 >= 0 && r0 + nr <= prev->nlocal, SUSP_ERR_INTERNAL,
             "local rebuild: rows %d..%d of %d cannot be copied", r0, r0 + nr, prev->nlocal);
  const long long add = prev->rowptr[r0 + nr] - prev->rowptr[r0];
  if (*nnz + add > *cap) { /* grow as gmls/stokes.c's row builder does */
    long long c = *cap ? 2 * *cap : 1 << 16;
    while (c < *nnz + add)
      c *= 2;
    long long *nc = realloc(sys->col, sizeof(long long) * (size_t)c);
    SUSP_CHECK(ctx, nc, SUSP_ERR_MEMORY, "out of memory for %lld matrix entries", c);
    sys->col = nc;
    double *nv = realloc(sys->val, sizeof(double) * (size_t)c);
    SUSP_CHECK(ctx, nv, SUSP_ERR_MEMORY, "out of memory for %lld matrix entries", c);
    sys->val = nv;
    *cap = c;
  }
  const long long pts_old = 4LL * m->n_old, shift = 4LL * (m->n_new - m->n_old);
  for (int r = r0; r < r0 + nr; r++) {
    for (long long q = prev->rowptr[r]; q < prev->rowptr[r + 1]; q++) {
      const long long c = prev->col[q];
      long long cn = c + shift;
      if (c < pts_old) {
        const int j = m->old_to_new[c / 4];
        SUSP_CHECK(ctx, j >= 0, SUSP_ERR_INTERNAL,
                   "local rebuild: a copied row refers to removed point %lld", c / 4);
        cn = 4LL * j + c % 4;
      }
      sys->col[*nnz] = cn;
      sys->val[(*nnz)++] = prev->val[q];
    }
    sys->rhs[*nrow] = prev->rhs[r];
    sys->field[*nrow] = prev->field[r];
    sys->rowptr[++*nrow] = *nnz;
  }
  return SUSP_OK;
}
