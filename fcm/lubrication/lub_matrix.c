/* The sparse lubrication correction (fcm/include/lubrication.h): neighbour pairs below the
 * cut-off with their 22 x 22 blocks taper (R_exact - R_FCM) (susp_res_table_lookup, eq. 6.2.7
 * taper, assembled by susp_res_matrix), the sphere-wall blocks of a channel
 * (susp_wall_correction_side), their products, and the positive-definiteness scan of the
 * matrix the preconditioner factors. */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "error.h"
#include "lub_impl.h"
#include "neighbor.h"
#include "resistance_impl.h"

enum { LB = SUSP_RES_MAT_N, LH = SUSP_RES_MAT_N / 2 };

/* Components (11, 12, 13, 22, 23) of a symmetric traceless tensor -> its coordinates in the
 * basis of the 22 x 22 blocks (res_strain_basis: xy, xz, yz, (xx-yy)/sqrt2, (2zz-xx-yy)/sqrt6;
 * not the FCM kernels' basis of fcm_sym_to_basis), c_a = t_a : T. */
static void lub_comp_to_res(const double comp[5], double c[5]) {
  const double T[3][3] = {{comp[0], comp[1], comp[2]},
                          {comp[1], comp[3], comp[4]},
                          {comp[2], comp[4], -comp[0] - comp[3]}};
  for (int a = 0; a < 5; a++) {
    double t[3][3], v = 0.0;
    res_strain_basis(a, t);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        v += t[i][j] * T[i][j];
    c[a] = v;
  }
}

/* The inverse: T = sum_a c_a t_a, as components (11, 12, 13, 22, 23). */
static void lub_res_to_comp(const double c[5], double comp[5]) {
  double T[3][3] = {{0}};
  for (int a = 0; a < 5; a++) {
    double t[3][3];
    res_strain_basis(a, t);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        T[i][j] += c[a] * t[i][j];
  }
  comp[0] = T[0][0];
  comp[1] = T[0][1];
  comp[2] = T[0][2];
  comp[3] = T[1][1];
  comp[4] = T[1][2];
}

void fcm_lub_params_default(fcm_lub_params *p) {
  p->xi_c = 0.8;
  p->xi_p = INFINITY;
  p->table_nodes = 400;
  p->twin_kmax = 200;
  p->wall_delta_c = 0.8;
  p->wall_nodes = 9;
  p->tol = 1e-6;
  p->max_iterations = 200;
  p->restart = 40;
  p->dense = 0;
  p->saddle = 0;
  p->warm_start = FCM_LUB_WARM_PREVIOUS;
  p->check_every = FCM_LUB_CHECK_EVERY;
  p->check_b = 0;
  p->hist_correct = 1;
  p->hist_force = 1;
  p->hist_nodes = 3;
  p->hist_degree = 2;
  p->final_pass = 0;
  p->factor_reuse = 1;
}

int fcm_lub_create(susp_ctx *ctx, const fcm_lub_params *p, const susp_domain *dom, double mu,
                   fcm_lub **out) {
  SUSP_CHECK(ctx, p && dom && out, SUSP_ERR_INTERNAL, "NULL argument");
  SUSP_CHECK(ctx, p->xi_c > 0.0 && p->xi_c < 4.0, SUSP_ERR_INPUT,
             "lubrication cut-off %g outside (0, 4)", p->xi_c);
  SUSP_CHECK(ctx, p->xi_p > 0.0, SUSP_ERR_INPUT,
             "lubrication preconditioner cut-off %g not positive", p->xi_p);
  SUSP_CHECK(ctx, p->tol > 0.0 && p->max_iterations >= 1 && p->restart >= 1, SUSP_ERR_INPUT,
             "lubrication solver tolerance %g, iterations %d, restart %d", p->tol,
             p->max_iterations, p->restart);
  SUSP_CHECK(ctx,
             p->check_every >= 1 && p->hist_nodes >= 1 && p->hist_nodes < FCM_LUB_HIST &&
                 p->hist_degree >= 0 && p->hist_degree <= 5,
             SUSP_ERR_INPUT, "lubrication check_every %d, history nodes %d, degree %d",
             p->check_every, p->hist_nodes, p->hist_degree);
  fcm_lub *l = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *l, &l));
  l->ctx = ctx;
  l->par = *p;
  l->dom = *dom;
  l->mu = mu;
  l->min_gap = INFINITY;
  const int rc = susp_neighbor_create(ctx, dom, 0.0, &l->nb);
  if (rc) {
    fcm_lub_destroy(&l);
    return rc;
  }
  *out = l;
  return SUSP_OK;
}

void fcm_lub_destroy(fcm_lub **lp) {
  if (!lp || !*lp) return;
  fcm_lub *l = *lp;
  for (int k = 0; k < l->ntab; k++)
    susp_res_table_destroy(&l->tab[k]);
  for (int k = 0; k < l->nwall; k++)
    susp_wall_fcm_destroy(&l->wfcm[k]);
  susp_wall_table_destroy(&l->wex);
  susp_res_twin_destroy(&l->twin);
  susp_neighbor_destroy(&l->nb);
  susp_free(&l->pi);
  susp_free(&l->pj);
  susp_free(&l->blk);
  susp_free(&l->pxi);
  susp_free(&l->pe);
  susp_free(&l->wblk);
  susp_free(&l->dwall);
  susp_free(&l->wshear);
  susp_free(&l->einf);
  susp_free(&l->radius);
  susp_free(&l->ext);
  susp_free(&l->ii);
  susp_free(&l->ij);
  susp_free(&l->ir);
  susp_free(&l->idist);
  fcm_lub_solver_free(l);
  susp_free(lp);
}

/* The table of size ratio lambda, built on first use (the twin numbers once). */
static int lub_table(fcm_lub *l, double lambda, const susp_res_table **t) {
  susp_ctx *ctx = l->ctx;
  for (int k = 0; k < l->ntab; k++)
    if (fabs(l->tab_lambda[k] - lambda) <= 1e-12 * lambda) {
      *t = l->tab[k];
      return SUSP_OK;
    }
  SUSP_CHECK(ctx, l->ntab < FCM_LUB_MAX_TABLES, SUSP_ERR_INPUT,
             "lubrication: more than %d distinct size ratios (one table each)", FCM_LUB_MAX_TABLES);
  if (!l->twin) {
    susp_timer_start(ctx, "fcm.lubrication.twin");
    const int rc = susp_res_twin_create(ctx, l->par.twin_kmax, &l->twin);
    susp_timer_stop(ctx, "fcm.lubrication.twin");
    SUSP_CALL(ctx, rc);
  }
  susp_timer_start(ctx, "fcm.lubrication.table");
  const int rc = susp_res_table_create(ctx, l->twin, lambda, l->par.xi_c, l->par.table_nodes,
                                       &l->tab[l->ntab]);
  susp_timer_stop(ctx, "fcm.lubrication.table");
  SUSP_CALL(ctx, rc);
  l->tab_lambda[l->ntab] = lambda;
  *t = l->tab[l->ntab++];
  susp_log_debug(ctx, "lubrication: table for size ratio %.6g (%d nodes)", lambda,
                 l->par.table_nodes);
  return SUSP_OK;
}

int fcm_lub_setup_walls(fcm_lub *l, fcm_channel *ch, int n, const double *radius) {
  susp_ctx *ctx = l->ctx;
  SUSP_CHECK(ctx, l->dom.kind == SUSP_DOMAIN_CHANNEL, SUSP_ERR_INTERNAL,
             "wall lubrication outside a channel");
  if (!l->wex) { /* the exact sphere-wall table: one-off set-up, timed with the FCM ones */
    susp_timer_start(ctx, "fcm.lubrication.wall_table");
    const int rc = susp_wall_table_create(ctx, 0, &l->wex);
    susp_timer_stop(ctx, "fcm.lubrication.wall_table");
    SUSP_CALL(ctx, rc);
  }
  const double xz[2] = {0.31 * l->dom.length[0], 0.53 * l->dom.length[2]};
  for (int i = 0; i < n; i++) {
    int have = 0;
    for (int k = 0; k < l->nwall && !have; k++)
      have = fabs(l->wall_a[k] - radius[i]) <= 1e-12 * radius[i];
    if (have) continue;
    SUSP_CHECK(ctx, l->nwall < FCM_LUB_MAX_TABLES, SUSP_ERR_INPUT,
               "wall lubrication: more than %d distinct radii", FCM_LUB_MAX_TABLES);
    susp_timer_start(ctx, "fcm.lubrication.wall_table");
    const int rc = susp_wall_fcm_create(ctx, ch, radius[i], l->par.wall_delta_c, l->par.wall_nodes,
                                        xz, 1, &l->wfcm[l->nwall]);
    susp_timer_stop(ctx, "fcm.lubrication.wall_table");
    SUSP_CALL(ctx, rc);
    l->wall_a[l->nwall++] = radius[i];
  }
  l->walls = 1;
  return SUSP_OK;
}

static const susp_wall_fcm *lub_wall_table(const fcm_lub *l, double a) {
  for (int k = 0; k < l->nwall; k++)
    if (fabs(l->wall_a[k] - a) <= 1e-12 * a) return l->wfcm[k];
  return NULL;
}

static int lub_reserve_pairs(fcm_lub *l, long np) {
  if (np <= l->pcap) return SUSP_OK;
  susp_ctx *ctx = l->ctx;
  long cap = l->pcap > 0 ? l->pcap : 16;
  while (cap < np)
    cap *= 2;
  susp_free(&l->pi);
  susp_free(&l->pj);
  susp_free(&l->blk);
  susp_free(&l->pxi);
  susp_free(&l->pe);
  l->pcap = 0;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)cap, sizeof(int), &l->pi));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)cap, sizeof(int), &l->pj));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)cap * LB * LB, sizeof(double), &l->blk));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)cap, sizeof(double), &l->pxi));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)cap * 5, sizeof(double), &l->pe));
  l->pcap = cap;
  return SUSP_OK;
}

static int lub_reserve_particles(fcm_lub *l, int n) {
  if (n <= l->cap) return SUSP_OK;
  susp_ctx *ctx = l->ctx;
  susp_free(&l->wblk);
  susp_free(&l->dwall);
  susp_free(&l->wshear);
  susp_free(&l->einf);
  susp_free(&l->radius);
  susp_free(&l->ext);
  l->cap = 0;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n * 72, sizeof(double), &l->wblk));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n * 12, sizeof(double), &l->dwall));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n * 12, sizeof(double), &l->wshear));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n * 5, sizeof(double), &l->einf));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n, sizeof(double), &l->radius));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n, sizeof(double), &l->ext));
  l->cap = n;
  return SUSP_OK;
}

/* 1 when the pair cut-off cut reaches half a period somewhere: the minimum image (the
 * neighbour list's one image per pair) then misses pairs, so every image is listed. */
static int lub_needs_images(const fcm_lub *l, double cut) {
  for (int d = 0; d < 3; d++)
    if (l->dom.periodic[d] && cut >= 0.5 * l->dom.length[d]) return 1;
  return 0;
}

static int lub_reserve_images(fcm_lub *l, long np) {
  if (np <= l->icap) return SUSP_OK;
  susp_ctx *ctx = l->ctx;
  long cap = l->icap > 0 ? 2 * l->icap : 64;
  while (cap < np)
    cap *= 2;
  SUSP_CALL(ctx, susp_realloc(ctx, (size_t)cap, sizeof(int), &l->ii));
  SUSP_CALL(ctx, susp_realloc(ctx, (size_t)cap, sizeof(int), &l->ij));
  SUSP_CALL(ctx, susp_realloc(ctx, (size_t)cap * 3, sizeof(double), &l->ir));
  SUSP_CALL(ctx, susp_realloc(ctx, (size_t)cap, sizeof(double), &l->idist));
  l->icap = cap;
  return SUSP_OK;
}

/* 1 when the image shift s [3] is the first of the pair {s, -s}: its first nonzero component
 * is positive. A sphere and its own image at +s L form the same pair as the sphere at -s L
 * and the sphere itself, so a self pair is listed once, for the positive shift. */
static int shift_positive(const int s[3]) {
  for (int d = 0; d < 3; d++)
    if (s[d] != 0) return s[d] > 0;
  return 0;
}

/* Every pair (i <= j, image shift s) with |x_j + s L - x_i| < ext_i + ext_j, the shifts
 * s_d in [-m_d, m_d] (m_d = ceil(cut / L_d + 1/2) in a periodic direction, 0 otherwise) added
 * to the minimum image; i = j with s = 0 excluded and self pairs once (shift_positive). A
 * brute-force O(n^2 (2 m + 1)^3) search: it is only needed for boxes below 2 cut-offs across,
 * which hold few spheres (an 8-sphere box at phi = 0.3 has L = 4.8 a against 2.8 a). The
 * order (i, j, then the shifts lexicographically) is the same on every rank. */
static int lub_image_pairs(fcm_lub *l, int n, const double *pos, susp_pair_list *pl) {
  int m[3];
  double cutmax = 0.0;
  for (int i = 0; i < n; i++) {
    SUSP_CHECK(l->ctx, isfinite(pos[3 * i]) && isfinite(pos[3 * i + 1]) && isfinite(pos[3 * i + 2]),
               SUSP_ERR_NONFINITE, "lubrication: particle %d has a non-finite position", i);
    cutmax = fmax(cutmax, 2.0 * l->ext[i]);
  }
  for (int d = 0; d < 3; d++)
    m[d] = l->dom.periodic[d] ? (int)ceil(cutmax / l->dom.length[d] + 0.5) : 0;
  long np = 0;
  for (int i = 0; i < n; i++)
    for (int j = i; j < n; j++) {
      double r0[3];
      for (int k = 0; k < 3; k++)
        r0[k] = pos[3 * j + k] - pos[3 * i + k];
      susp_domain_min_image(&l->dom, r0);
      const double cut = l->ext[i] + l->ext[j];
      int s[3];
      for (s[0] = -m[0]; s[0] <= m[0]; s[0]++)
        for (s[1] = -m[1]; s[1] <= m[1]; s[1]++)
          for (s[2] = -m[2]; s[2] <= m[2]; s[2]++) {
            if (i == j && !shift_positive(s)) continue;
            double r[3], r2 = 0.0;
            for (int k = 0; k < 3; k++) {
              r[k] = r0[k] + s[k] * l->dom.length[k];
              r2 += r[k] * r[k];
            }
            if (r2 >= cut * cut) continue;
            SUSP_CALL(l->ctx, lub_reserve_images(l, np + 1));
            l->ii[np] = i;
            l->ij[np] = j;
            memcpy(l->ir + 3 * np, r, sizeof r);
            l->idist[np] = sqrt(r2);
            np++;
          }
    }
  *pl = (susp_pair_list){.npairs = np, .i = l->ii, .j = l->ij, .r = l->ir, .dist = l->idist};
  return SUSP_OK;
}

int fcm_lub_update(fcm_lub *l, int n, int nd, const double *pos, const double *radius,
                   const double *einf, const double *dwall, const double *gwall) {
  susp_ctx *ctx = l->ctx;
  SUSP_CHECK(ctx, nd == 3 || nd == 6, SUSP_ERR_INTERNAL, "lubrication with %d unknowns", nd);
  SUSP_CALL(ctx, lub_reserve_particles(l, n > 0 ? n : 1));
  l->n = n;
  l->nd = nd;
  l->min_gap = INFINITY;
  l->nwall_active = 0;
  const double xc = l->par.xi_c;
  double amax = 0.0;
  for (int i = 0; i < n; i++) {
    l->radius[i] = radius[i];
    l->ext[i] = (1.0 + 0.5 * xc) * radius[i]; /* r < ext_i + ext_j <=> xi < xi_c */
    amax = fmax(amax, radius[i]);
    for (int k = 0; k < 5; k++)
      l->einf[5 * i + k] = einf ? einf[5 * i + k] : 0.0;
    for (int k = 0; k < 12; k++)
      l->dwall[12 * i + k] = dwall ? dwall[12 * i + k] : 0.0;
  }
  susp_timer_start(ctx, "fcm.lubrication.assemble");
  susp_pair_list pl;
  int rc = SUSP_OK;
  if (lub_needs_images(l, 2.0 * (1.0 + 0.5 * xc) * amax)) {
    rc = lub_image_pairs(l, n, pos, &pl);
  } else {
    rc = susp_neighbor_update(l->nb, n, pos, l->ext, NULL);
    if (!rc) rc = susp_neighbor_pairs(l->nb, &pl);
  }
  if (rc) susp_timer_stop(ctx, "fcm.lubrication.assemble");
  SUSP_CALL(ctx, rc);
  SUSP_CALL(ctx, lub_reserve_pairs(l, pl.npairs > 0 ? pl.npairs : 1));
  long np = 0;
  for (long q = 0; q < pl.npairs; q++) {
    int i = pl.i[q], j = pl.j[q];
    const double r = pl.dist[q], ai = radius[i], aj = radius[j];
    const double abar = 0.5 * (ai + aj), xi = (r - ai - aj) / abar;
    SUSP_CHECK(ctx, xi > 0.0, SUSP_ERR_OVERLAP,
               "lubrication: particles %d and %d overlap or touch (gap %.3g of the mean radius)", i,
               j, xi);
    l->min_gap = fmin(l->min_gap, xi);
    if (xi >= xc) continue;
    /* sphere 1 of the table is the larger one, d from sphere 1 to sphere 2 */
    double d[3], sg = 1.0;
    if (aj > ai) {
      const int t = i;
      i = j;
      j = t;
      sg = -1.0;
    }
    const double a1 = radius[i], a2 = radius[j], lambda = a2 / a1;
    SUSP_CHECK(ctx, xc <= 4.0 * lambda / (1.0 + lambda) * (1.0 + 1e-12), SUSP_ERR_INPUT,
               "lubrication cut-off xi_c = %g exceeds the small sphere's diameter for size ratio "
               "%g: need xi_c <= 4 lambda / (1 + lambda) = %g",
               xc, lambda, 4.0 * lambda / (1.0 + lambda));
    for (int k = 0; k < 3; k++)
      d[k] = sg * pl.r[3 * q + k] / r;
    const susp_res_table *t = NULL;
    SUSP_CALL(ctx, lub_table(l, lambda, &t));
    susp_res_values corr;
    SUSP_CALL(ctx, susp_res_table_lookup(ctx, t, xi, NULL, NULL, &corr));
    susp_res_matrix(&corr, a1, a2, d, l->blk + (size_t)np * LB * LB);
    l->pi[np] = i;
    l->pj[np] = j;
    l->pxi[np] = xi;
    double e[5]; /* the pair's background strain: mean of its centres', basis coordinates */
    for (int k = 0; k < 5; k++)
      e[k] = 0.5 * (l->einf[5 * i + k] + l->einf[5 * j + k]);
    lub_comp_to_res(e, l->pe + 5 * np);
    np++;
  }
  l->np = np;
  memset(l->wblk, 0, (size_t)n * 72 * sizeof(double));
  memset(l->wshear, 0, (size_t)n * 12 * sizeof(double));
  if (l->walls) {
    for (int i = 0; i < n; i++) {
      const susp_wall_fcm *w = lub_wall_table(l, radius[i]);
      SUSP_CHECK(ctx, w, SUSP_ERR_INTERNAL, "no wall table for radius %g", radius[i]);
      const double y = pos[3 * i + 1], a = radius[i];
      const double gap[2] = {(y - a) / a, (l->dom.length[1] - y - a) / a};
      for (int s = 0; s < 2; s++) {
        SUSP_CHECK(ctx, gap[s] > 0.0, SUSP_ERR_OVERLAP,
                   "lubrication: particle %d touches or crosses the %s wall (gap %.3g a)", i,
                   s ? "top" : "bottom", gap[s]);
        l->min_gap = fmin(l->min_gap, gap[s]);
        if (gap[s] >= susp_wall_fcm_cutoff(w)) continue;
        SUSP_CALL(ctx, susp_wall_correction_side(ctx, l->wex, w, y, s, l->wblk + 72 * i + 36 * s));
        if (gwall) /* the shear coupling (GCB II): exact - FCM, tapered */
          SUSP_CALL(ctx, susp_wall_shear_correction_side(ctx, w, y, s, gwall + 6 * i + 3 * s,
                                                         l->wshear + 12 * i + 6 * s));
        l->nwall_active++;
      }
    }
  }
  susp_timer_stop(ctx, "fcm.lubrication.assemble");
  return SUSP_OK;
}

long fcm_lub_npairs(const fcm_lub *l) {
  return l->np;
}
double fcm_lub_min_gap(const fcm_lub *l) {
  return l->min_gap;
}
int fcm_lub_active(const fcm_lub *l) {
  return l->np > 0 || l->nwall_active > 0;
}

/* Row/column of unknown c (0..nd-1) of pair member s (0, 1) in a 22 x 22 block. */
static int lub_slot(int s, int c) {
  return s * LH + c;
}

/* f = R^L u over the pairs (all, or with k those of K: fcm_lub_in_k) and the walls. */
static void lub_apply_set(const fcm_lub *l, int k_only, const double *u, double *f) {
  susp_timer_start(l->ctx, "fcm.lubrication.blocks");
  const int nd = l->nd;
  memset(f, 0, (size_t)l->n * nd * sizeof(double));
  for (long q = 0; q < l->np; q++) {
    if (k_only && !fcm_lub_in_k(l, q)) continue;
    const double *B = l->blk + (size_t)q * LB * LB;
    const int p[2] = {l->pi[q], l->pj[q]};
    for (int s = 0; s < 2; s++)
      for (int c = 0; c < nd; c++) {
        double acc = 0.0;
        const double *row = B + (size_t)lub_slot(s, c) * LB;
        for (int t = 0; t < 2; t++)
          for (int e = 0; e < nd; e++)
            acc += row[lub_slot(t, e)] * u[(size_t)p[t] * nd + e];
        f[(size_t)p[s] * nd + c] += acc;
      }
  }
  for (int i = 0; i < l->n && l->walls; i++)
    for (int s = 0; s < 2; s++) {
      const double *W = l->wblk + 72 * i + 36 * s;
      for (int c = 0; c < nd; c++)
        for (int e = 0; e < nd; e++)
          f[(size_t)i * nd + c] += W[6 * c + e] * u[(size_t)i * nd + e];
    }
  susp_timer_stop(l->ctx, "fcm.lubrication.blocks");
}

void fcm_lub_apply(const fcm_lub *l, const double *u, double *f) {
  lub_apply_set(l, 0, u, f);
}

void fcm_lub_apply_k(const fcm_lub *l, const double *u, double *f) {
  lub_apply_set(l, 1, u, f);
}

/* f0 = the background loads (R^L_UE E_inf of the pairs, all or those of K; the walls'). */
static void lub_background_set(const fcm_lub *l, int k_only, double *f0) {
  susp_timer_start(l->ctx, "fcm.lubrication.blocks");
  const int nd = l->nd;
  memset(f0, 0, (size_t)l->n * nd * sizeof(double));
  for (long q = 0; q < l->np; q++) {
    if (k_only && !fcm_lub_in_k(l, q)) continue;
    const double *B = l->blk + (size_t)q * LB * LB, *e = l->pe + 5 * q;
    const int p[2] = {l->pi[q], l->pj[q]};
    for (int s = 0; s < 2; s++)
      for (int c = 0; c < nd; c++) {
        double acc = 0.0;
        const double *row = B + (size_t)lub_slot(s, c) * LB;
        for (int t = 0; t < 2; t++)
          for (int k = 0; k < 5; k++)
            acc += row[t * LH + 6 + k] * e[k];
        f0[(size_t)p[s] * nd + c] += acc;
      }
  }
  for (int i = 0; i < l->n && l->walls; i++)
    for (int s = 0; s < 2; s++) {
      const double *W = l->wblk + 72 * i + 36 * s, *dw = l->dwall + 12 * i + 6 * s;
      const double *sh = l->wshear + 12 * i + 6 * s;
      /* the flow's lubrication loads on the fluid: R^L_w (u_inf(Y) - U_wall, Omega_inf) less
         the shear coupling's load of the fluid on the sphere */
      for (int c = 0; c < nd; c++) {
        for (int e = 0; e < nd; e++)
          f0[(size_t)i * nd + c] += W[6 * c + e] * dw[e];
        f0[(size_t)i * nd + c] -= sh[c];
      }
    }
  susp_timer_stop(l->ctx, "fcm.lubrication.blocks");
}

void fcm_lub_background(const fcm_lub *l, double *f0) {
  lub_background_set(l, 0, f0);
}

void fcm_lub_background_k(const fcm_lub *l, double *f0) {
  lub_background_set(l, 1, f0);
}

void fcm_lub_stresslets(const fcm_lub *l, const double *u, double *S) {
  const int nd = l->nd;
  memset(S, 0, (size_t)l->n * 5 * sizeof(double));
  for (long q = 0; q < l->np; q++) {
    const double *B = l->blk + (size_t)q * LB * LB, *e = l->pe + 5 * q;
    const int p[2] = {l->pi[q], l->pj[q]};
    for (int s = 0; s < 2; s++) {
      double c[5], comp[5];
      for (int k = 0; k < 5; k++) {
        const double *row = B + (size_t)(s * LH + 6 + k) * LB;
        double v = 0.0;
        for (int t = 0; t < 2; t++) {
          for (int m = 0; m < nd; m++)
            v += row[lub_slot(t, m)] * u[(size_t)p[t] * nd + m];
          for (int m = 0; m < 5; m++)
            v += row[t * LH + 6 + m] * e[m];
        }
        c[k] = v;
      }
      lub_res_to_comp(c, comp);
      for (int k = 0; k < 5; k++)
        S[5 * p[s] + k] += comp[k];
    }
  }
}

void fcm_lub_dense(const fcm_lub *l, double *R) {
  const int nd = l->nd;
  const size_t m = (size_t)l->n * nd;
  memset(R, 0, m * m * sizeof(double));
  for (long q = 0; q < l->np; q++) {
    const double *B = l->blk + (size_t)q * LB * LB;
    const int p[2] = {l->pi[q], l->pj[q]};
    for (int s = 0; s < 2; s++)
      for (int c = 0; c < nd; c++)
        for (int t = 0; t < 2; t++)
          for (int e = 0; e < nd; e++)
            R[((size_t)p[s] * nd + c) * m + (size_t)p[t] * nd + e] +=
                B[(size_t)lub_slot(s, c) * LB + lub_slot(t, e)];
  }
  for (int i = 0; i < l->n && l->walls; i++)
    for (int s = 0; s < 2; s++)
      for (int c = 0; c < nd; c++)
        for (int e = 0; e < nd; e++)
          R[((size_t)i * nd + c) * m + (size_t)i * nd + e] += l->wblk[72 * i + 36 * s + 6 * c + e];
}

double fcm_lub_self_resistance(const fcm_lub *l, int i, int c) {
  const double a = l->radius[i];
  return c < 3 ? 6.0 * M_PI * l->mu * a : 8.0 * M_PI * l->mu * a * a * a;
}

int fcm_lub_pair_precond_min_eig(fcm_lub *l, double lambda, double *min_eig, double *at_xi) {
  susp_ctx *ctx = l->ctx;
  const susp_res_table *t = NULL;
  SUSP_CALL(ctx, lub_table(l, lambda, &t));
  const double a[2] = {1.0, lambda}, dz[3] = {0.0, 0.0, 1.0};
  const int nodes = l->par.table_nodes;
  const double u0 = log(1e-6), du = (log(4.0) - u0) / (nodes - 1);
  *min_eig = INFINITY;
  *at_xi = NAN;
  for (int k = 0; k < nodes; k++) {
    const double xi = exp(u0 + k * du);
    if (xi >= l->par.xi_c) break;
    susp_res_values corr;
    SUSP_CALL(ctx, susp_res_table_lookup(ctx, t, xi, NULL, NULL, &corr));
    double B[LB * LB], K[144], w[12], sc[12];
    susp_res_matrix(&corr, a[0], a[1], dz, B);
    for (int s = 0; s < 2; s++)
      for (int c = 0; c < 6; c++) {
        const double r0 = c < 3 ? 6.0 * M_PI * a[s] : 8.0 * M_PI * a[s] * a[s] * a[s];
        sc[6 * s + c] = 1.0 / sqrt(r0);
      }
    for (int r = 0; r < 12; r++)
      for (int c = 0; c < 12; c++) {
        const int br = (r / 6) * LH + r % 6, bc = (c / 6) * LH + c % 6;
        K[12 * r + c] = B[br * LB + bc] * sc[r] * sc[c] + (r == c ? 1.0 : 0.0);
      }
    const lapack_int info = LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', 12, K, 12, w);
    SUSP_CHECK(ctx, info == 0, SUSP_ERR_NOT_CONVERGED, "dsyev failed (%d)", (int)info);
    if (w[0] < *min_eig) {
      *min_eig = w[0];
      *at_xi = xi;
    }
  }
  return SUSP_OK;
}

int fcm_lub_precond_min_eig(fcm_lub *l, double *min_eig, long *nfactored) {
  susp_ctx *ctx = l->ctx;
  const int nd = l->nd;
  const size_t m = (size_t)l->n * nd;
  double *K = NULL, *w = NULL, *e = NULL, *f = NULL; /* K [m][m], w, e, f [m] */
  SUSP_CALL(ctx, susp_calloc(ctx, m * m + 3 * m, sizeof(double), &K));
  w = K + m * m;
  e = w + m;
  f = e + m;
  /* column c of D K D = D (M_self^-1 + R^L_k) D e_c, D = diag(M_self)^1/2 */
  for (size_t c = 0; c < m; c++) {
    memset(e, 0, m * sizeof(double));
    e[c] = 1.0 / sqrt(fcm_lub_self_resistance(l, (int)(c / nd), (int)(c % nd)));
    fcm_lub_apply_k(l, e, f);
    for (size_t r = 0; r < m; r++)
      K[r * m + c] = f[r] / sqrt(fcm_lub_self_resistance(l, (int)(r / nd), (int)(r % nd))) +
                     (r == c ? 1.0 : 0.0);
  }
  for (size_t r = 0; r < m; r++) /* symmetrise as lub_assemble_k does */
    for (size_t c = r + 1; c < m; c++)
      K[r * m + c] = K[c * m + r] = 0.5 * (K[r * m + c] + K[c * m + r]);
  const lapack_int info =
      LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', (lapack_int)m, K, (lapack_int)m, w);
  *min_eig = m > 0 ? w[0] : INFINITY;
  long nk = 0;
  for (long q = 0; q < l->np; q++)
    nk += fcm_lub_in_k(l, q);
  *nfactored = nk;
  susp_free(&K);
  SUSP_CHECK(ctx, info == 0, SUSP_ERR_NOT_CONVERGED, "dsyev failed (%d)", (int)info);
  return SUSP_OK;
}
