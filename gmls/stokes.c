/* Staggered GMLS Stokes system with rigid bodies: stencils, assembly of the local rows, solve,
 * body forces and torques. The equations and the numbering are in gmls_stokes.h. */
#include "gmls_stokes.h"
#include "stokes_impl.h"
#include "stokes_local_impl.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct gmls_stokes {
  susp_ctx *ctx;
  gmls_stokes_opts o;
  const gmls_stokes_cloud *cl; /* borrowed */
  gmls_body *bodies;           /* [nb] copies */
  int nb;
  int i0, i1;        /* points whose rows this rank owns */
  int last;          /* 1 on the last rank: it owns the body rows and the multiplier */
  int hasimoto;      /* 1: no walls (triply periodic): the mean pressure gradient G (3 unknowns
                      * after lambda, rows: zero mean fluid velocity; hasimoto_* below) */
  gmls_stencils *sv; /* div-free curl curl at points [i0, i1) */
  gmls_stencils *sp; /* scalar gradient at points [i0, i1) */
  gmls_stencils *sl; /* staggered Laplacian at fluid points in [i0, i1) */
  gmls_stencils *sg; /* div-free gradient at every body point (last rank) */
  gmls_stencils *sw; /* div-free gradient at the wall points [w0, w1) of this rank */
  gmls_stencils *sd; /* div-free curl curl of the Neumann datum at the boundary points of
                      * [i0, i1) (local index i - max(i0, nfluid)); NULL: sv's is used */
  int w0, w1;
  gmls_linsys sys;
  double *x;             /* [nglobal] solution of the last solve (every rank) */
  double *u, *p;         /* [n][3], [n] */
  gmls_body_result *res; /* [nb] */
  /* control spheres (last rank; see control_setup): body b's points [cptr[b], cptr[b+1]) */
  int *cptr;         /* [nb + 1] */
  double *cx, *cw;   /* [nc][3] points, [nc] quadrature weights */
  double *crad;      /* [nb] radius R_c (0: the body's own surface points are used) */
  gmls_stencils *cg; /* div-free gradient at the control points */
  gmls_stencils *cv; /* scalar value (pressure) at the control points */
  gmls_linsolve_fn iterative;
  void *iterative_user;
  gmls_umfpack_cache *lu; /* the direct solver's factors, kept between solves of this matrix */
  gmls_enrich enr;        /* the sphere bodies as enrichment centres (enrich_setup) */
  double *enr_x, *enr_a;  /* [enr.n][3] centres, [enr.n] radii (spheroids: semi-major axes) */
  double *enr_e, *enr_c;  /* [enr.n][3] axes, [enr.n] focal half-lengths (0: a sphere) */
  double *enr_q;          /* [enr.nquad][2] the Gauss-Legendre rule of the line centres */
  gmls_stokes_info info;
  /* gmls.rebuild = local (gmls/stokes_local.c): the system of the old cloud whose still-valid
   * stencils the next setup copies, and the old <-> new point map (both borrowed; NULL: none) */
  const gmls_stokes *reuse_prev;
  gmls_point_map *reuse_map;
};

void gmls_stokes_opts_default(gmls_stokes_opts *o) {
  memset(o, 0, sizeof(*o));
  o->mu = 1.0;
  o->degree = 2;
  o->support_scale = 1.25;
  o->kernel = GMLS_KERNEL_POWER;
  o->kernel_power = 2;
  o->solver = GMLS_SOLVER_DIRECT;
  o->enrich = GMLS_ENRICH_NONE;
  o->enrich_band = 3.0;
  o->enrich_nearest = 0;
}

int gmls_stokes_create(susp_ctx *ctx, gmls_stokes **st) {
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof(**st), st));
  (*st)->ctx = ctx;
  return SUSP_OK;
}

void gmls_stokes_set_reuse(gmls_stokes *st, const gmls_stokes *prev, gmls_point_map *map) {
  st->reuse_prev = prev;
  st->reuse_map = map;
}

void gmls_stokes_set_solver(gmls_stokes *st, gmls_linsolve_fn fn, void *user) {
  st->iterative = fn;
  st->iterative_user = user;
}

static void linsys_free(gmls_linsys *s) {
  susp_free(&s->rowptr);
  susp_free(&s->col);
  susp_free(&s->val);
  susp_free(&s->rhs);
  susp_free(&s->field);
  memset(s, 0, sizeof(*s));
}

void gmls_stokes_destroy(gmls_stokes **st) {
  if (!st || !*st) return;
  gmls_stokes *s = *st;
  gmls_stencils_destroy(&s->sv);
  gmls_stencils_destroy(&s->sp);
  gmls_stencils_destroy(&s->sl);
  gmls_stencils_destroy(&s->sg);
  gmls_stencils_destroy(&s->sw);
  gmls_stencils_destroy(&s->sd);
  gmls_stencils_destroy(&s->cg);
  gmls_stencils_destroy(&s->cv);
  susp_free(&s->cptr);
  susp_free(&s->cx);
  susp_free(&s->cw);
  susp_free(&s->crad);
  linsys_free(&s->sys);
  susp_free(&s->bodies);
  susp_free(&s->x);
  susp_free(&s->u);
  susp_free(&s->p);
  susp_free(&s->res);
  gmls_umfpack_cache_destroy(&s->lu);
  susp_free(&s->enr_x);
  susp_free(&s->enr_a);
  susp_free(&s->enr_e);
  susp_free(&s->enr_c);
  susp_free(&s->enr_q);
  susp_free(st);
}

/* ---- row builder ------------------------------------------------------------------------ */

typedef struct entry {
  long long c;
  double v;
} entry;

typedef struct rowbuf {
  int n, cap;
  entry *e;
} rowbuf;

static int row_add(susp_ctx *ctx, rowbuf *r, long long c, double v) {
  if (r->n == r->cap) {
    const int cap = r->cap ? 2 * r->cap : 512;
    entry *ne = realloc(r->e, sizeof(entry) * (size_t)cap);
    SUSP_CHECK(ctx, ne, SUSP_ERR_MEMORY, "out of memory for a matrix row of %d entries", cap);
    r->e = ne;
    r->cap = cap;
  }
  r->e[r->n++] = (entry){c, v};
  return SUSP_OK;
}

static int entry_cmp(const void *a, const void *b) {
  const entry *p = a, *q = b;
  return p->c < q->c ? -1 : (p->c > q->c);
}

/* Merge the duplicates of a long row (the body rows: millions of entries on a few thousand
 * columns) through a dense accumulator over the ng columns, leaving it sorted (row_flush's sort
 * then has nothing to do). */
static int row_merge_dense(susp_ctx *ctx, rowbuf *r, long long ng) {
  double *acc = NULL;
  unsigned char *mark = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)ng, sizeof(double), &acc));
  int rc = susp_calloc(ctx, (size_t)ng, 1, &mark);
  if (!rc) {
    for (int q = 0; q < r->n; q++) {
      acc[r->e[q].c] += r->e[q].v;
      mark[r->e[q].c] = 1;
    }
    r->n = 0;
    for (long long c = 0; c < ng; c++)
      if (mark[c]) r->e[r->n++] = (entry){c, acc[c]};
  }
  susp_free(&acc);
  susp_free(&mark);
  return rc;
}

/* The growing local CSR. */
typedef struct csrbuf {
  long long nnz, cap;
  int nrow;
} csrbuf;

/* Sort the row by column, merge duplicates, append it to the system as local row sys->...
 * r (entries exactly zero are kept: the pattern does not depend on the data). */
static int row_flush(susp_ctx *ctx, gmls_linsys *s, csrbuf *cb, rowbuf *r, double rhs, int field) {
  qsort(r->e, (size_t)r->n, sizeof(entry), entry_cmp);
  int m = 0;
  for (int q = 0; q < r->n; q++) {
    if (m > 0 && r->e[m - 1].c == r->e[q].c)
      r->e[m - 1].v += r->e[q].v;
    else
      r->e[m++] = r->e[q];
  }
  if (cb->nnz + m > cb->cap) {
    long long cap = cb->cap ? 2 * cb->cap : 1 << 16;
    while (cap < cb->nnz + m)
      cap *= 2;
    long long *nc = realloc(s->col, sizeof(long long) * (size_t)cap);
    SUSP_CHECK(ctx, nc, SUSP_ERR_MEMORY, "out of memory for %lld matrix entries", cap);
    s->col = nc;
    double *nv = realloc(s->val, sizeof(double) * (size_t)cap);
    SUSP_CHECK(ctx, nv, SUSP_ERR_MEMORY, "out of memory for %lld matrix entries", cap);
    s->val = nv;
    cb->cap = cap;
  }
  for (int q = 0; q < m; q++) {
    s->col[cb->nnz + q] = r->e[q].c;
    s->val[cb->nnz + q] = r->e[q].v;
  }
  cb->nnz += m;
  s->rhs[cb->nrow] = rhs;
  s->field[cb->nrow] = field;
  s->rowptr[++cb->nrow] = cb->nnz;
  r->n = 0;
  return SUSP_OK;
}

/* Add scale x row o of target t of a div-free CSR (columns j*3+d -> unknown 4j+d). */
static int add_vec_row(susp_ctx *ctx, rowbuf *r, const gmls_csr *a, int nout, int t, int o,
                       double scale) {
  const int row = t * nout + o;
  for (int q = a->rowptr[row]; q < a->rowptr[row + 1]; q++) {
    const int j = a->col[q] / 3, d = a->col[q] % 3;
    SUSP_CALL(ctx, row_add(ctx, r, 4LL * j + d, scale * a->val[q]));
  }
  return SUSP_OK;
}

/* Add scale x row (t, o) of a scalar CSR (columns j -> the pressure unknown 4j+3). */
static int add_p_row(susp_ctx *ctx, rowbuf *r, const gmls_csr *a, int nout, int t, int o,
                     double scale) {
  const int row = t * nout + o;
  for (int q = a->rowptr[row]; q < a->rowptr[row + 1]; q++)
    SUSP_CALL(ctx, row_add(ctx, r, 4LL * a->col[q] + 3, scale * a->val[q]));
  return SUSP_OK;
}

/* ---- set-up ------------------------------------------------------------------------------ */

static int params_for(const gmls_stokes *st, gmls_basis basis, gmls_params *p) {
  SUSP_CALL(st->ctx, gmls_params_default(3, basis, st->o.degree, p));
  p->k = (int)ceil(p->k * st->o.support_scale);
  p->kernel = st->o.kernel;
  p->kernel_power = st->o.kernel_power;
  p->domain = st->cl->periodic ? &st->cl->dom : NULL;
  p->nthreads = st->o.nthreads;
  if (st->o.max_cond > 0.0) p->max_cond = st->o.max_cond;
  const int pressure = basis == GMLS_BASIS_SCALAR || basis == GMLS_BASIS_STAGGERED;
  if (st->enr.n > 0 &&
      (basis == GMLS_BASIS_DIVFREE || (pressure && st->o.enrich >= GMLS_ENRICH_STOKES)))
    p->enrich = &st->enr;
  return SUSP_OK;
}

/* The prolate spheroid of an ellipsoid body (two equal minor semi-axes below the third, to
 * 1e-12 relative): 1 with its semi-major axis *a, focal half-length *cf = sqrt(a^2 - b^2) and
 * world axis ax (the body axis of a turned by rot); 0 for other ellipsoids (oblate, triaxial). */
static int prolate_axis(const gmls_body *bd, double *a, double *cf, double ax[3]) {
  const double *p = bd->shape->param;
  for (int k = 0; k < 3; k++) {
    const double b = p[(k + 1) % 3], b2 = p[(k + 2) % 3];
    if (!(p[k] > b) || fabs(b - b2) > 1e-12 * p[k]) continue;
    *a = p[k];
    *cf = sqrt(p[k] * p[k] - b * b);
    int any = 0;
    for (int q = 0; q < 9; q++)
      any |= bd->rot[q] != 0.0;
    for (int q = 0; q < 3; q++) /* column k of the row-major body-to-world rotation */
      ax[q] = any ? bd->rot[3 * q + k] : (double)(q == k);
    return 1;
  }
  return 0;
}

/* The enrichment centres: every sphere body (its centre and radius) and every prolate spheroid
 * (an ellipsoid body with two equal minor semi-axes: a line centre on its focal segment,
 * gmls/enrich.c), band enrich_band * h; with enrich_nearest a target takes its nearest body's
 * functions only. Other shapes (oblate or triaxial ellipsoids, capsules, superellipsoids, tori,
 * meshes, point sets, sdf bodies) have no enrichment: their fits are polynomial (noted in the
 * log at the first set-up). */
static int enrich_setup(gmls_stokes *st) {
  susp_ctx *ctx = st->ctx;
  const gmls_stokes_cloud *cl = st->cl;
  memset(&st->enr, 0, sizeof(st->enr));
  if (st->o.enrich == GMLS_ENRICH_NONE || st->nb == 0 || cl->nfluid == 0) return SUSP_OK;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)st->nb * 3, sizeof(double), &st->enr_x));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)st->nb, sizeof(double), &st->enr_a));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)st->nb * 3, sizeof(double), &st->enr_e));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)st->nb, sizeof(double), &st->enr_c));
  int n = 0, lines = 0, nq = 0, skipped = 0;
  for (int b = 0; b < st->nb; b++) {
    const susp_shape *sh = st->bodies[b].shape;
    const char *name = sh && sh->ops ? sh->ops->name : "";
    double a = 0.0, cf = 0.0, ax[3] = {0, 0, 1};
    if (strcmp(name, "sphere") == 0) {
      a = sh->param[0];
    } else if (strcmp(name, "ellipsoid") != 0 || !prolate_axis(&st->bodies[b], &a, &cf, ax)) {
      skipped++;
      continue;
    }
    memcpy(st->enr_x + 3 * (size_t)n, st->bodies[b].centre, sizeof(double) * 3);
    memcpy(st->enr_e + 3 * (size_t)n, ax, sizeof(double) * 3);
    st->enr_a[n] = a;
    st->enr_c[n++] = cf;
    if (cf > 0.0) {
      lines++;
      nq = (int)fmax(nq, gmls_enrich_line_nodes(a, cf));
    }
  }
  if (skipped && !st->reuse_prev)
    susp_log_info(ctx,
                  "GMLS enrichment: %d of %d bodies are neither spheres nor prolate spheroids "
                  "and keep polynomial fits (no Stokes-singularity enrichment; their drag "
                  "converges with the spacing only, docs/accuracy_cost_gmls_geometry.md)",
                  skipped, st->nb);
  if (lines) {
    SUSP_CALL(ctx, susp_calloc(ctx, 2 * (size_t)nq, sizeof(double), &st->enr_q));
    SUSP_CALL(ctx, gmls_enrich_line_rule(ctx, nq, st->enr_q));
  }
  double vol = 1.0;
  for (int k = 0; k < 3; k++)
    vol *= cl->box.hi[k] - cl->box.lo[k];
  const double h = cbrt(vol / cl->nfluid);
  st->enr = (gmls_enrich){n,
                          st->enr_x,
                          st->enr_a,
                          (st->o.enrich_band > 0.0 ? st->o.enrich_band : 3.0) * h,
                          st->o.enrich == GMLS_ENRICH_STOKES_STRAIN,
                          st->o.enrich_nearest,
                          lines ? st->enr_e : NULL,
                          lines ? st->enr_c : NULL,
                          lines ? nq : 0,
                          lines ? st->enr_q : NULL};
  return SUSP_OK;
}

/* A local rebuild (gmls_stokes_set_reuse) copies the stencils that depend on the points only;
 * the enriched ones depend on the enrichment centres too: a target reads the centres whose band
 * test picks it (gmls_enrich_select) and their functions, which follow the centre and, for a
 * prolate spheroid's line centre, its axis. So every target in the band of a moved or turned
 * centre, about its old or new pose, is recomputed, and for the centres that stayed, the shell
 * where the band itself moved (band = enrich_band h, h from the fluid point count, which the move
 * changes slightly); margin 1.01 on the bands (gmls_point_map_guard_enrich). The band is measured
 * by the selection's own distance: a ball of radius a + 1.01 band about a spheroid's centre, the
 * earlier guard, missed targets that its first-order distance estimate picks (0.35 at 0.69 from
 * the centre of the 2:1 spheroid a = 0.3, band 0.385): on the turning enriched ellipsoid of
 * tests/validation/test_gmls_geom_moving_turn.c the pressure row of the wall point
 * (0.5625, 0.0625, 1), 0.722 from the centre (ball 0.688), picked after the turn (distance 0.379)
 * and not before (0.390), was copied from the old pose (|A_l - A_f| / |A| = 0.44). */
static int enrich_guard(gmls_stokes *st) {
  const gmls_stokes *pr = st->reuse_prev;
  if (!pr || (st->enr.n == 0 && pr->enr.n == 0)) return SUSP_OK;
  return gmls_point_map_guard_enrich(st->ctx, st->reuse_map, &pr->enr, &st->enr, 1.01);
}

/* The stencils of op at the cloud points [first, first + nt): computed, or with a previous system
 * (gmls_stokes_set_reuse) copied from its stencils old (targets from old_first on) where still
 * valid (gmls/stokes_local.c). */
static int point_stencils(gmls_stokes *st, const gmls_params *p, int first, int nt, gmls_op op,
                          const gmls_stencils *old, int old_first, gmls_stencils **out) {
  const gmls_cloud *pts = &st->cl->pts;
  if (!st->reuse_prev)
    return gmls_stencils_compute(st->ctx, p, pts, nt, pts->x + 3 * (size_t)first, &op, 1, out);
  return gmls_stencils_reuse(st->ctx, p, pts, first, nt, &op, 1, old, old_first, st->reuse_map,
                             out);
}

static int compute_stencils(gmls_stokes *st) {
  susp_ctx *ctx = st->ctx;
  const gmls_stokes_cloud *cl = st->cl;
  const int nt = st->i1 - st->i0;
  gmls_params pv, ps, pl;
  SUSP_CALL(ctx, params_for(st, GMLS_BASIS_DIVFREE, &pv));
  SUSP_CALL(ctx, params_for(st, GMLS_BASIS_SCALAR, &ps));
  SUSP_CALL(ctx, params_for(st, GMLS_BASIS_STAGGERED, &pl));
  st->info.neighbours[0] = pv.k;
  st->info.neighbours[1] = ps.k;
  st->info.neighbours[2] = pl.k;
  const gmls_op cc = GMLS_OP_CURLCURL, gr = GMLS_OP_GRAD, sl = GMLS_OP_STAG_LAPLACIAN;
  const gmls_stokes *pr = st->reuse_prev; /* NULL: every stencil computed */
  SUSP_CALL(ctx,
            point_stencils(st, &pv, st->i0, nt, cc, pr ? pr->sv : NULL, pr ? pr->i0 : 0, &st->sv));
  SUSP_CALL(ctx,
            point_stencils(st, &ps, st->i0, nt, gr, pr ? pr->sp : NULL, pr ? pr->i0 : 0, &st->sp));
  /* every point of the range: the fluid rows use the weights, the boundary rows (Neumann fit,
   * stokes_neumann.c) the neighbour lists */
  SUSP_CALL(ctx,
            point_stencils(st, &pl, st->i0, nt, sl, pr ? pr->sl : NULL, pr ? pr->i0 : 0, &st->sl));
  const int b0 = cl->body_ptr[0], nbp = cl->body_ptr[st->nb] - b0;
  if (st->last && nbp > 0)
    SUSP_CALL(ctx, point_stencils(st, &pv, b0, nbp, gr, pr ? pr->sg : NULL,
                                  pr ? pr->cl->body_ptr[0] : 0, &st->sg));
  const int d0 = st->i0 > cl->nfluid ? st->i0 : cl->nfluid;
  const int bdeg = st->o.bc_degree > 0 ? st->o.bc_degree : st->o.degree;
  const int bpow = st->o.bc_kernel_power > 0 ? st->o.bc_kernel_power : st->o.kernel_power;
  if ((bdeg != st->o.degree || bpow != st->o.kernel_power) && st->i1 > d0) {
    gmls_params pd; /* the datum's own fit: degree bc_degree, kernel power bc_kernel_power */
    SUSP_CALL(ctx, gmls_params_default(3, GMLS_BASIS_DIVFREE, bdeg, &pd));
    pd.k = (int)ceil(pd.k * st->o.support_scale);
    pd.kernel = pv.kernel;
    pd.kernel_power = bpow;
    pd.domain = pv.domain;
    pd.nthreads = pv.nthreads;
    pd.max_cond = pv.max_cond;
    pd.enrich = pv.enrich;
    SUSP_CALL(ctx, point_stencils(st, &pd, d0, st->i1 - d0, cc, pr ? pr->sd : NULL,
                                  pr ? (pr->i0 > pr->cl->nfluid ? pr->i0 : pr->cl->nfluid) : 0,
                                  &st->sd));
  }
  st->w0 = st->i0 > cl->nfluid ? st->i0 : cl->nfluid;
  st->w1 = st->i1 < cl->nfluid + cl->nwall ? st->i1 : cl->nfluid + cl->nwall;
  if (st->w1 > st->w0)
    SUSP_CALL(ctx, point_stencils(st, &pv, st->w0, st->w1 - st->w0, gr, pr ? pr->sw : NULL,
                                  pr ? pr->w0 : 0, &st->sw));
  double mc = gmls_stencils_max_cond(st->sv);
  mc = fmax(mc, gmls_stencils_max_cond(st->sp));
  if (st->sl) mc = fmax(mc, gmls_stencils_max_cond(st->sl));
  if (st->sg) mc = fmax(mc, gmls_stencils_max_cond(st->sg));
  if (st->sd) mc = fmax(mc, gmls_stencils_max_cond(st->sd));
  MPI_Allreduce(&mc, &st->info.max_cond, 1, MPI_DOUBLE, MPI_MAX, susp_ctx_comm(ctx));
  return SUSP_OK;
}

/* Displacement x - X of a surface point from its body centre (min image where periodic). */
static void arm(const gmls_stokes *st, int b, const double *x, double r[3]) {
  for (int k = 0; k < 3; k++)
    r[k] = x[k] - st->bodies[b].centre[k];
  if (st->cl->periodic) susp_domain_min_image(&st->cl->dom, r);
}

static int body_of(const gmls_stokes_cloud *cl, int i) {
  for (int b = 0; b < cl->nbodies; b++)
    if (i >= cl->body_ptr[b] && i < cl->body_ptr[b + 1]) return b;
  return -1;
}

/* ---- control spheres for the body force and torque ---------------------------------------
 * The hydrodynamic force and torque on a body equal the momentum flux through any closed
 * surface S_c that encloses it and no other boundary, when the fluid carries no body force
 * (div sigma = 0 between them): F = int_Sc sigma n dS, T = int_Sc (x - X) x sigma n dS.
 * On the body's own points sigma needs one-sided fits, whose gradient error on a sphere in shear
 * (a = 0.25, N = 12 .. 20) was O(h) for every m, 0.25 RMS with the exact field, and it set the
 * Omega error (tests/slow/test_gmls_stokes_exact_sphere.c). On a concentric sphere of radius
 * R_c half way between the bounding sphere and the nearest wall or other body the fits are
 * two-sided, and the quadrature (Gauss-Legendre in cos theta x the trapezoid rule in phi) is
 * spectral: the torque of the exact field with the exact gradient came out 5e-12, with the GMLS
 * gradients 1e-4 .. 3e-5 at N = 12 .. 20 (surface points: 6e-4 .. 4e-4). The flux is averaged
 * over 4 concentric spheres between r_b + max(h, c/4) and r_b + c - max(h, c/4) (c the
 * clearance), which halved the Omega_x error of the sphere in shear at N = 12, 16 (3.0e-4,
 * 2.4e-4 with one sphere at r_b + c/2; 1.5e-4, 1.1e-4 with four): the error of one sphere
 * varies with the cloud like noise. Used when the box has
 * no periodic direction, there is no force density, and the gap R_c - r_b is at least h
 * (h = (box volume / fluid points)^(1/3)); otherwise the surface quadrature of the body points. */
static double body_clearance(const gmls_stokes *st, int b) {
  const gmls_box *bx = &st->cl->box;
  const double *X = st->bodies[b].centre, rb = susp_shape_bounding_radius(st->bodies[b].shape);
  double c = INFINITY;
  for (int k = 0; k < 3; k++)
    c = fmin(c, fmin(X[k] - bx->lo[k], bx->hi[k] - X[k]) - rb);
  if (bx->container) { /* the centre's depth inside the container bounds the gap to its wall */
    double y[3];
    for (int k = 0; k < 3; k++)
      y[k] = X[k] - bx->container_centre[k];
    c = fmin(c, -susp_shape_signed_distance(bx->container, y) - rb);
  }
  for (int o = 0; o < st->nb; o++) {
    if (o == b) continue;
    const double *Y = st->bodies[o].centre;
    const double d = sqrt((X[0] - Y[0]) * (X[0] - Y[0]) + (X[1] - Y[1]) * (X[1] - Y[1]) +
                          (X[2] - Y[2]) * (X[2] - Y[2]));
    c = fmin(c, d - rb - susp_shape_bounding_radius(st->bodies[o].shape));
  }
  return c;
}

/* Gauss-Legendre nodes and weights on [-1, 1] (Golub-Welsch: the eigenvalues of the Jacobi
 * matrix, weights 2 v_0^2). */
static int gauss_legendre(susp_ctx *ctx, int n, double *z, double *w) {
  double *e = NULL, *v = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n, sizeof(double), &e));
  int rc = susp_calloc(ctx, (size_t)n * n, sizeof(double), &v);
  for (int k = 1; k < n && !rc; k++)
    e[k - 1] = k / sqrt(4.0 * k * k - 1.0);
  for (int k = 0; k < n && !rc; k++)
    z[k] = 0.0;
  if (!rc && LAPACKE_dstev(LAPACK_COL_MAJOR, 'V', n, z, e, v, n) != 0) {
    susp_error_raise(ctx, SUSP_ERR_SYSTEM, __FILE__, __LINE__, __func__,
                     "LAPACK dstev failed for %d Gauss-Legendre nodes", n);
    rc = SUSP_ERR_SYSTEM;
  }
  for (int k = 0; k < n && !rc; k++)
    w[k] = 2.0 * v[(size_t)k * n] * v[(size_t)k * n];
  susp_free(&e);
  susp_free(&v);
  return rc;
}

static int control_setup(gmls_stokes *st) {
  susp_ctx *ctx = st->ctx;
  const gmls_stokes_cloud *cl = st->cl;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)st->nb + 1, sizeof(int), &st->cptr));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)st->nb + 1, sizeof(double), &st->crad));
  if (cl->periodic || st->o.force_fn || cl->nfluid == 0) return SUSP_OK;
  double vol = 1.0;
  for (int k = 0; k < 3; k++)
    vol *= cl->box.hi[k] - cl->box.lo[k];
  const double h = cbrt(vol / cl->nfluid);
  const int ns = 4; /* concentric spheres averaged (see the top of this section) */
  /* control spheres for the first 64 bodies (fixed arrays, no VLAs); the others, and any body
   * closer than 2 h to a wall or another body, use the surface quadrature */
  int nth[64] = {0}, nc = 0;
  double rlo[64] = {0}, rhi[64] = {0};
  for (int b = 0; b < st->nb && b < 64; b++) {
    const double rb = susp_shape_bounding_radius(st->bodies[b].shape);
    const double c = body_clearance(st, b);
    if (c < 2.0 * h) continue;
    st->crad[b] = rb + 0.5 * c;
    const double lo = fmax(h, 0.25 * c);
    rlo[b] = ns > 1 && c > 2.0 * lo ? rb + lo : st->crad[b];
    rhi[b] = ns > 1 && c > 2.0 * lo ? rb + c - lo : st->crad[b];
    nth[b] = (int)fmin(64.0, fmax(8.0, ceil(M_PI * rhi[b] / h)));
    nc += ns * 2 * nth[b] * nth[b];
  }
  if (nc == 0) return SUSP_OK;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nc * 3, sizeof(double), &st->cx));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nc, sizeof(double), &st->cw));
  double z[64], wz[64];
  int q = 0;
  for (int b = 0; b < st->nb; b++) {
    st->cptr[b] = q;
    if (b >= 64 || nth[b] == 0) continue;
    const int nt = nth[b], np = 2 * nt;
    const double *X = st->bodies[b].centre;
    SUSP_CALL(ctx, gauss_legendre(ctx, nt, z, wz));
    for (int l = 0; l < ns; l++) {
      const double R = ns > 1 ? rlo[b] + (rhi[b] - rlo[b]) * l / (ns - 1) : st->crad[b];
      for (int i = 0; i < nt; i++)
        for (int j = 0; j < np; j++, q++) {
          const double s = sqrt(fmax(0.0, 1.0 - z[i] * z[i])), ph = 2.0 * M_PI * (j + 0.5) / np;
          st->cx[3 * q] = X[0] + R * s * cos(ph);
          st->cx[3 * q + 1] = X[1] + R * s * sin(ph);
          st->cx[3 * q + 2] = X[2] + R * z[i];
          st->cw[q] = R * R * wz[i] * 2.0 * M_PI / np / ns;
        }
    }
  }
  st->cptr[st->nb] = q;
  gmls_params pv, ps;
  SUSP_CALL(ctx, params_for(st, GMLS_BASIS_DIVFREE, &pv));
  SUSP_CALL(ctx, params_for(st, GMLS_BASIS_SCALAR, &ps));
  const gmls_op gr = GMLS_OP_GRAD, va = GMLS_OP_VALUE;
  SUSP_CALL(ctx, gmls_stencils_compute(ctx, &pv, &cl->pts, nc, st->cx, &gr, 1, &st->cg));
  SUSP_CALL(ctx, gmls_stencils_compute(ctx, &ps, &cl->pts, nc, st->cx, &va, 1, &st->cv));
  return SUSP_OK;
}

/* Forcing at x (zero without a force function). */
static void forcing(const gmls_stokes *st, const double *x, double f[3], double *divf) {
  f[0] = f[1] = f[2] = 0.0;
  *divf = 0.0;
  if (st->o.force_fn) st->o.force_fn(x, f, divf, st->o.user);
}

/* ---- Hasimoto frame (triply periodic box; gmls_stokes.h) -------------------------------------
 * The unknown u is the periodic disturbance, the total pressure p + G . x with G the mean
 * pressure gradient: G enters each fluid momentum row (+G), each boundary pressure row through
 * the Neumann datum (-n . G), and each body's force and torque through the quadrature of
 * -(G . r) n (r = x - X; the G . X part integrates to sum_q w_q n_q ~ 0 and is a gauge of the
 * pressure); its rows ask for zero mean fluid velocity, sum_i u_i / nfluid = 0 over the fluid
 * points with equal weights (the jittered lattice gives each fluid point one cell of volume
 * h^3; with refinement near bodies the mean is biased towards the refined band). */
static long long hasimoto_col(const gmls_stokes *st) {
  return 4LL * st->cl->pts.n + 6LL * st->nb + 1;
}

/* -(G . r) n integrated over body b's surface: coefficient of G_k in force component c is
 * -sum_q w_q n_c r_k, in torque component c -sum_q w_q r_k (r x n)_c. out[c][k] (c < 3: force,
 * c >= 3: torque). */
static void hasimoto_body_coef(const gmls_stokes *st, int b, double out[6][3]) {
  const gmls_stokes_cloud *cl = st->cl;
  memset(out, 0, sizeof(double) * 18);
  for (int q = cl->body_ptr[b]; q < cl->body_ptr[b + 1]; q++) {
    double ra[3];
    arm(st, b, cl->pts.x + 3 * (size_t)q, ra);
    const double *n = cl->pts.normal + 3 * (size_t)q, w = cl->pts.area[q];
    for (int c = 0; c < 3; c++) {
      const double rxn = ra[(c + 1) % 3] * n[(c + 2) % 3] - ra[(c + 2) % 3] * n[(c + 1) % 3];
      for (int k = 0; k < 3; k++) {
        out[c][k] -= w * n[c] * ra[k];
        out[3 + c][k] -= w * ra[k] * rxn;
      }
    }
  }
}

/* The three velocity rows of point i: momentum (fluid) or the Dirichlet condition (walls,
 * bodies). */
static int velocity_rows(gmls_stokes *st, int i, csrbuf *cb, rowbuf *r) {
  susp_ctx *ctx = st->ctx;
  const gmls_stokes_cloud *cl = st->cl;
  const double *x = cl->pts.x + 3 * (size_t)i, mu = st->o.mu;
  const int t = i - st->i0;
  const gmls_csr *cc = gmls_stencils_op(st->sv, GMLS_OP_CURLCURL);
  const gmls_csr *pg = gmls_stencils_op(st->sp, GMLS_OP_GRAD);
  double f[3], divf;
  forcing(st, x, f, &divf);
  if (i < cl->nfluid) {
    for (int c = 0; c < 3; c++) { /* mu curlcurl_h u + grad_h p = f (eq. 7.1.5) */
      SUSP_CALL(ctx, add_vec_row(ctx, r, cc, 3, t, c, mu));
      SUSP_CALL(ctx, add_p_row(ctx, r, pg, 3, t, c, 1.0));
      if (st->hasimoto) SUSP_CALL(ctx, row_add(ctx, r, hasimoto_col(st) + c, 1.0));
      SUSP_CALL(ctx, row_flush(ctx, &st->sys, cb, r, f[c], GMLS_FIELD_VELOCITY));
    }
    return SUSP_OK;
  }
  const int b = body_of(cl, i);
  double w[3] = {0, 0, 0}, ra[3] = {0, 0, 0};
  if (b < 0) {
    if (st->o.wall_fn)
      st->o.wall_fn(x, w, st->o.user);
    else
      for (int c = 0; c < 3; c++)
        w[c] = st->o.u0[c] + st->o.grad_u[3 * c] * x[0] + st->o.grad_u[3 * c + 1] * x[1] +
               st->o.grad_u[3 * c + 2] * x[2];
  } else {
    arm(st, b, x, ra);
    if (st->hasimoto) { /* u is the disturbance: u - V - Omega x r = -u_background(x) */
      if (st->o.wall_fn)
        st->o.wall_fn(x, w, st->o.user);
      else
        for (int c = 0; c < 3; c++)
          w[c] = st->o.u0[c] + st->o.grad_u[3 * c] * x[0] + st->o.grad_u[3 * c + 1] * x[1] +
                 st->o.grad_u[3 * c + 2] * x[2];
      for (int c = 0; c < 3; c++)
        w[c] = -w[c];
    }
  }
  for (int c = 0; c < 3; c++) { /* u = w on walls, u - V - Omega x r = 0 on bodies (7.1.7) */
    SUSP_CALL(ctx, row_add(ctx, r, 4LL * i + c, 1.0));
    if (b >= 0) {
      const long long vb = 4LL * cl->pts.n + 6LL * b;
      const int c1 = (c + 1) % 3, c2 = (c + 2) % 3;
      /* (Omega x r)_c = Omega_c1 r_c2 - Omega_c2 r_c1 */
      SUSP_CALL(ctx, row_add(ctx, r, vb + c, -1.0));
      SUSP_CALL(ctx, row_add(ctx, r, vb + 3 + c1, -ra[c2]));
      SUSP_CALL(ctx, row_add(ctx, r, vb + 3 + c2, ra[c1]));
    }
    SUSP_CALL(ctx, row_flush(ctx, &st->sys, cb, r, w[c], GMLS_FIELD_VELOCITY));
  }
  return SUSP_OK;
}

/* The pressure row of point i: the staggered Poisson equation (fluid) or the Poisson equation
 * with the Neumann datum in the fit (boundary). */
static int pressure_row(gmls_stokes *st, int i, csrbuf *cb, rowbuf *r) {
  susp_ctx *ctx = st->ctx;
  const gmls_stokes_cloud *cl = st->cl;
  const double *x = cl->pts.x + 3 * (size_t)i, mu = st->o.mu;
  const int t = i - st->i0;
  const long long lam = 4LL * cl->pts.n + 6LL * st->nb;
  double f[3], divf;
  forcing(st, x, f, &divf);
  SUSP_CALL(ctx, row_add(ctx, r, lam, 1.0));
  if (i < cl->nfluid) { /* lap_h p + lambda = div f (eq. 7.1.6, staggered eqs. 7.1.3-7.1.4) */
    SUSP_CALL(ctx,
              add_p_row(ctx, r, gmls_stencils_op(st->sl, GMLS_OP_STAG_LAPLACIAN), 1, t, 0, 1.0));
    return row_flush(ctx, &st->sys, cb, r, divf, GMLS_FIELD_PRESSURE);
  }
  /* lap q* = div f with the Neumann datum g = n . f - mu n . curlcurl_h u in the fit of q*
   * (eq. 7.1.6; stokes_neumann.c): sum_k alpha_k p_k - beta mu n . curlcurl_h u + lambda
   * = div f - beta n . f */
  const gmls_csr *cc = gmls_stencils_op(st->sv, GMLS_OP_CURLCURL);
  const double *n = cl->pts.normal + 3 * (size_t)i;
  const int *ptr, *idx;
  const double *eps;
  gmls_stencils_neighbours(st->sl, &ptr, &idx, &eps);
  const int cnt = ptr[t + 1] - ptr[t];
  double *alpha = NULL, beta = 0.0, nf = 0.0;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)cnt, sizeof(double), &alpha));
  int rc = gmls_stokes_neumann_weights(
      ctx, &cl->pts, cl->periodic ? &cl->dom : NULL, st->o.degree + 1, st->o.kernel,
      st->o.bc_kernel_power > 0 ? st->o.bc_kernel_power : st->o.kernel_power, i, idx + ptr[t], cnt,
      eps[t], i >= cl->nfluid + cl->nwall ? 10.0 : 1.0,
      st->enr.n > 0 && st->o.enrich >= GMLS_ENRICH_STOKES ? &st->enr : NULL, alpha, &beta);
  for (int k = 0; k < cnt && !rc; k++)
    rc = row_add(ctx, r, 4LL * idx[ptr[t] + k] + 3, alpha[k]);
  susp_free(&alpha);
  SUSP_CALL(ctx, rc);
  for (int k = 0; k < 3; k++) {
    if (st->sd) /* the datum's own fit (bc_degree, bc_kernel_power) */
      SUSP_CALL(ctx,
                add_vec_row(ctx, r, gmls_stencils_op(st->sd, GMLS_OP_CURLCURL), 3,
                            i - (st->i0 > cl->nfluid ? st->i0 : cl->nfluid), k, -beta * mu * n[k]));
    else
      SUSP_CALL(ctx, add_vec_row(ctx, r, cc, 3, t, k, -beta * mu * n[k]));
    if (st->hasimoto) SUSP_CALL(ctx, row_add(ctx, r, hasimoto_col(st) + k, -beta * n[k]));
    nf += n[k] * f[k];
  }
  return row_flush(ctx, &st->sys, cb, r, divf - beta * nf, GMLS_FIELD_PRESSURE);
}

static int point_rows(gmls_stokes *st, int i, csrbuf *cb, rowbuf *r) {
  SUSP_CALL(st->ctx, velocity_rows(st, i, cb, r));
  return pressure_row(st, i, cb, r);
}

/* Add scale x traction component c at surface point q (local index tq in st->sg):
 * t_c = -p n_c + mu sum_k (d_k u_c + d_c u_k) n_k. */
static int add_traction(gmls_stokes *st, rowbuf *r, int q, int c, double scale) {
  susp_ctx *ctx = st->ctx;
  const gmls_csr *g = gmls_stencils_op(st->sg, GMLS_OP_GRAD); /* row o = l*3 + k: d_k u_l */
  const double *n = st->cl->pts.normal + 3 * (size_t)q, mu = st->o.mu;
  const int tq = q - st->cl->body_ptr[0];
  SUSP_CALL(ctx, row_add(ctx, r, 4LL * q + 3, -scale * n[c]));
  for (int k = 0; k < 3; k++) {
    SUSP_CALL(ctx, add_vec_row(ctx, r, g, 9, tq, c * 3 + k, scale * mu * n[k]));
    SUSP_CALL(ctx, add_vec_row(ctx, r, g, 9, tq, k * 3 + c, scale * mu * n[k]));
  }
  return SUSP_OK;
}

/* Add scale x traction component c at control point t of body b (normal (x_t - X) / R_c). */
static int add_ctl_traction(gmls_stokes *st, rowbuf *r, int b, int t, int c, double scale) {
  susp_ctx *ctx = st->ctx;
  const gmls_csr *g = gmls_stencils_op(st->cg, GMLS_OP_GRAD); /* row o = l*3 + k: d_k u_l */
  const gmls_csr *v = gmls_stencils_op(st->cv, GMLS_OP_VALUE);
  const double mu = st->o.mu;
  double n[3];
  for (int k = 0; k < 3; k++)
    n[k] = st->cx[3 * (size_t)t + k] - st->bodies[b].centre[k];
  const double nr = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (int k = 0; k < 3; k++)
    n[k] /= nr;
  SUSP_CALL(ctx, add_p_row(ctx, r, v, 1, t, 0, -scale * n[c]));
  for (int k = 0; k < 3; k++) {
    SUSP_CALL(ctx, add_vec_row(ctx, r, g, 9, t, c * 3 + k, scale * mu * n[k]));
    SUSP_CALL(ctx, add_vec_row(ctx, r, g, 9, t, k * 3 + c, scale * mu * n[k]));
  }
  return SUSP_OK;
}

/* Force (t = NULL) or torque component c of body b as a row: on the control sphere or by the
 * surface quadrature of the body points. */
static int add_load_row(gmls_stokes *st, rowbuf *r, int b, int c, int torque) {
  susp_ctx *ctx = st->ctx;
  const gmls_stokes_cloud *cl = st->cl;
  const int c1 = (c + 1) % 3, c2 = (c + 2) % 3;
  if (st->crad[b] > 0.0) {
    for (int t = st->cptr[b]; t < st->cptr[b + 1]; t++) {
      if (!torque) {
        SUSP_CALL(ctx, add_ctl_traction(st, r, b, t, c, st->cw[t]));
        continue;
      }
      double ra[3];
      for (int k = 0; k < 3; k++)
        ra[k] = st->cx[3 * (size_t)t + k] - st->bodies[b].centre[k];
      SUSP_CALL(ctx, add_ctl_traction(st, r, b, t, c2, st->cw[t] * ra[c1]));
      SUSP_CALL(ctx, add_ctl_traction(st, r, b, t, c1, -st->cw[t] * ra[c2]));
    }
    return SUSP_OK;
  }
  for (int q = cl->body_ptr[b]; q < cl->body_ptr[b + 1]; q++) {
    if (!torque) {
      SUSP_CALL(ctx, add_traction(st, r, q, c, cl->pts.area[q]));
      continue;
    }
    double ra[3];
    arm(st, b, cl->pts.x + 3 * (size_t)q, ra);
    /* (r x t)_c = r_c1 t_c2 - r_c2 t_c1 */
    SUSP_CALL(ctx, add_traction(st, r, q, c2, cl->pts.area[q] * ra[c1]));
    SUSP_CALL(ctx, add_traction(st, r, q, c1, -cl->pts.area[q] * ra[c2]));
  }
  return SUSP_OK;
}

static int body_rows(gmls_stokes *st, int b, csrbuf *cb, rowbuf *r) {
  susp_ctx *ctx = st->ctx;
  const gmls_stokes_cloud *cl = st->cl;
  const long long vb = 4LL * cl->pts.n + 6LL * b;
  if (st->bodies[b].held) { /* V and Omega given: identity rows, values set per solve */
    for (int c = 0; c < 6; c++) {
      SUSP_CALL(ctx, row_add(ctx, r, vb + c, 1.0));
      SUSP_CALL(ctx, row_flush(ctx, &st->sys, cb, r, 0.0, GMLS_FIELD_BODY));
    }
    return SUSP_OK;
  }
  /* sum_q w_q t_q = -F, sum_q w_q r_q x t_q = -T (eq. 7.1.7 with zero inertia), on the control
   * sphere or on the body points; in the Hasimoto frame (never a control sphere: control_setup)
   * plus the -(G . r) n part of the total pressure */
  double hc[6][3];
  if (st->hasimoto) hasimoto_body_coef(st, b, hc);
  for (int c = 0; c < 6; c++) {
    SUSP_CALL(ctx, add_load_row(st, r, b, c % 3, c >= 3));
    for (int k = 0; k < 3 && st->hasimoto; k++)
      SUSP_CALL(ctx, row_add(ctx, r, hasimoto_col(st) + k, hc[c][k]));
    SUSP_CALL(ctx, row_merge_dense(ctx, r, st->sys.nglobal));
    SUSP_CALL(ctx, row_flush(ctx, &st->sys, cb, r, 0.0, GMLS_FIELD_BODY));
  }
  return SUSP_OK;
}

/* gmls.rebuild = local: the old point whose rows point i takes over (renumbered), or -1 to
 * assemble them: every stencil of i copied (gmls/stokes_local.c) and its rows on this rank. */
static int copy_source(const gmls_stokes *st, int i) {
  const gmls_point_map *m = st->reuse_map;
  const int io = m->new_to_old[i];
  if (!m->monotone || io < 0 || m->fresh[i]) return -1;
  return io >= st->reuse_prev->i0 && io < st->reuse_prev->i1 ? io : -1;
}

static int assemble(gmls_stokes *st) {
  susp_ctx *ctx = st->ctx;
  const gmls_stokes_cloud *cl = st->cl;
  gmls_linsys *s = &st->sys;
  s->nglobal = 4LL * cl->pts.n + 6LL * st->nb + 1 + 3 * st->hasimoto;
  s->row0 = 4LL * st->i0;
  s->nlocal = 4 * (st->i1 - st->i0) + (st->last ? 6 * st->nb + 1 + 3 * st->hasimoto : 0);
  s->npoints = cl->pts.n;
  s->xyz = cl->pts.dim == 3 ? cl->pts.x : NULL;
  s->nbodies = st->nb;
  s->body_ptr = cl->body_ptr;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)s->nlocal + 1, sizeof(long long), &s->rowptr));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)s->nlocal + 1, sizeof(double), &s->rhs));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)s->nlocal + 1, sizeof(int), &s->field));
  csrbuf cb = {0, 0, 0};
  rowbuf r = {0, 0, NULL};
  int rc = SUSP_OK;
  const gmls_stokes *pr = st->reuse_prev; /* gmls.rebuild = local: rows copied where valid */
  for (int i = st->i0; i < st->i1 && !rc; i++) {
    const int io = pr ? copy_source(st, i) : -1;
    if (io < 0) {
      rc = point_rows(st, i, &cb, &r);
    } else if (i < cl->nfluid) { /* momentum and pressure rows of a fluid point */
      rc = gmls_linsys_copy_rows(ctx, s, &cb.nnz, &cb.cap, &cb.nrow, &pr->sys, 4 * (io - pr->i0), 4,
                                 st->reuse_map);
    } else { /* boundary: the velocity rows again (the wall data may depend on the time) */
      rc = velocity_rows(st, i, &cb, &r);
      if (!rc)
        rc = gmls_linsys_copy_rows(ctx, s, &cb.nnz, &cb.cap, &cb.nrow, &pr->sys,
                                   4 * (io - pr->i0) + 3, 1, st->reuse_map);
    }
  }
  for (int b = 0; st->last && b < st->nb && !rc; b++)
    rc = body_rows(st, b, &cb, &r);
  if (st->last && !rc) { /* sum_i p_i = 0 */
    for (int i = 0; i < cl->pts.n && !rc; i++)
      rc = row_add(ctx, &r, 4LL * i + 3, 1.0);
    if (!rc) rc = row_flush(ctx, s, &cb, &r, 0.0, GMLS_FIELD_MULTIPLIER);
  }
  for (int c = 0; c < 3 && st->last && st->hasimoto && !rc; c++) { /* sum_i u_i / nfluid = 0 */
    for (int i = 0; i < cl->nfluid && !rc; i++)
      rc = row_add(ctx, &r, 4LL * i + c, 1.0 / cl->nfluid);
    if (!rc) rc = row_flush(ctx, s, &cb, &r, 0.0, GMLS_FIELD_MULTIPLIER);
  }
  free(r.e);
  SUSP_CALL(ctx, rc);
  SUSP_CHECK(ctx, cb.nrow == s->nlocal, SUSP_ERR_INTERNAL, "assembled %d of %d rows", cb.nrow,
             s->nlocal);
  s->nnz_local = cb.nnz;
  long long nnz = cb.nnz;
  MPI_Allreduce(&nnz, &st->info.nonzeros, 1, MPI_LONG_LONG, MPI_SUM, susp_ctx_comm(ctx));
  return SUSP_OK;
}

int gmls_stokes_setup(gmls_stokes *st, const gmls_stokes_cloud *cl, const gmls_body *bodies, int nb,
                      const gmls_stokes_opts *o) {
  susp_ctx *ctx = st->ctx;
  SUSP_CHECK(ctx, cl && cl->pts.n > 0 && nb == cl->nbodies, SUSP_ERR_INPUT,
             "GMLS Stokes: the cloud has %d bodies, %d given", cl ? cl->nbodies : 0, nb);
  SUSP_CHECK(ctx, o->mu > 0.0, SUSP_ERR_INPUT, "GMLS Stokes: viscosity %g must be positive", o->mu);
  SUSP_CHECK(ctx, o->degree >= 1 && o->degree <= 4, SUSP_ERR_INPUT,
             "GMLS Stokes: degree m = %d out of range 1..4 (div-free basis)", o->degree);
  SUSP_CHECK(ctx, o->support_scale >= 0.5 && o->support_scale <= 10.0, SUSP_ERR_INPUT,
             "GMLS Stokes: support scale %g out of [0.5, 10]", o->support_scale);
  SUSP_CHECK(ctx, o->bc_degree >= 0 && o->bc_degree <= 4, SUSP_ERR_INPUT,
             "GMLS Stokes: boundary datum degree %d out of range 0..4 (div-free basis)",
             o->bc_degree);
  SUSP_CHECK(ctx,
             o->enrich >= GMLS_ENRICH_NONE && o->enrich <= GMLS_ENRICH_STOKES_STRAIN &&
                 o->enrich_band >= 0.0,
             SUSP_ERR_INPUT, "GMLS Stokes: enrichment mode %d / band %g out of range",
             (int)o->enrich, o->enrich_band);
  SUSP_CHECK(ctx, o->bc_kernel_power >= 0, SUSP_ERR_INPUT,
             "GMLS Stokes: boundary kernel power %d is negative", o->bc_kernel_power);
  SUSP_CHECK(ctx, !st->sv, SUSP_ERR_INPUT, "GMLS Stokes: setup called twice");
  const double t0 = susp_wtime();
  st->o = *o;
  st->cl = cl;
  st->nb = nb;
  if (nb > 0) {
    SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nb, sizeof(gmls_body), &st->bodies));
    memcpy(st->bodies, bodies, sizeof(gmls_body) * (size_t)nb);
  }
  const int rank = susp_ctx_rank(ctx);
  int size = 1;
  MPI_Comm_size(susp_ctx_comm(ctx), &size);
  /* block partition of the points; the last rank also owns the body rows and lambda */
  st->i0 = (int)((long long)cl->pts.n * rank / size);
  st->i1 = (int)((long long)cl->pts.n * (rank + 1) / size);
  st->last = rank == size - 1;
  st->hasimoto = !cl->box.container && !cl->box.wall[0] && !cl->box.wall[2] && !cl->box.wall[4];
  SUSP_CHECK(ctx, !st->hasimoto || cl->nfluid > 0, SUSP_ERR_INPUT,
             "GMLS Stokes: a triply periodic box without fluid points");
  SUSP_CALL(ctx, enrich_setup(st));
  SUSP_CALL(ctx, enrich_guard(st));
  SUSP_CALL(ctx, compute_stencils(st));
  const double tc = susp_wtime();
  if (st->last)
    SUSP_CALL(ctx, control_setup(st));
  else
    SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nb + 1, sizeof(double), &st->crad));
  const double t1 = susp_wtime();
  SUSP_CALL(ctx, assemble(st));
  const double t2 = susp_wtime();
  const long long ng = st->sys.nglobal;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)ng, sizeof(double), &st->x));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)cl->pts.n * 3, sizeof(double), &st->u));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)cl->pts.n, sizeof(double), &st->p));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nb + 1, sizeof(gmls_body_result), &st->res));
  gmls_stokes_info *in = &st->info;
  in->npoints = cl->pts.n;
  in->nfluid = cl->nfluid;
  in->nwall = cl->nwall;
  in->nsurface = cl->pts.n - cl->nfluid - cl->nwall;
  in->unknowns = ng;
  in->time.stencils = t1 - t0;
  in->time.control = t1 - tc;
  in->time.assemble = t2 - t1;
  return SUSP_OK;
}

/* ---- solve -------------------------------------------------------------------------------- */

/* Traction quadrature sum_q w_q t_q over the points [q0, q1) whose gradient stencils are the
 * targets of g from point g0 on, and its moment about X (NULL: no moment). */
static void traction_sum(const gmls_stokes *st, const gmls_stencils *gs, int g0, int q0, int q1,
                         int b, const double *x, double f[3], double t[3]) {
  const gmls_stokes_cloud *cl = st->cl;
  const gmls_csr *g = gmls_stencils_op(gs, GMLS_OP_GRAD);
  for (int c = 0; c < 3; c++)
    f[c] = t[c] = 0.0;
  for (int q = q0; q < q1; q++) {
    const int tq = q - g0;
    double G[9] = {0}; /* G[l*3+k] = d_k u_l */
    for (int o = 0; o < 9; o++)
      for (int e = g->rowptr[tq * 9 + o]; e < g->rowptr[tq * 9 + o + 1]; e++)
        G[o] += g->val[e] * x[4 * (g->col[e] / 3) + g->col[e] % 3];
    const double *n = cl->pts.normal + 3 * (size_t)q, pq = x[4 * (size_t)q + 3];
    double tr[3], ra[3];
    for (int c = 0; c < 3; c++) {
      tr[c] = -pq * n[c];
      for (int k = 0; k < 3; k++)
        tr[c] += st->o.mu * (G[c * 3 + k] + G[k * 3 + c]) * n[k];
    }
    if (b >= 0)
      arm(st, b, cl->pts.x + 3 * (size_t)q, ra);
    else
      ra[0] = ra[1] = ra[2] = 0.0;
    const double w = cl->pts.area[q];
    for (int c = 0; c < 3; c++) {
      f[c] += w * tr[c];
      t[c] += w * (ra[(c + 1) % 3] * tr[(c + 2) % 3] - ra[(c + 2) % 3] * tr[(c + 1) % 3]);
    }
  }
}

/* Force and torque of body b on its control sphere from the solution x. */
static void control_sum(const gmls_stokes *st, int b, const double *x, double f[3], double t[3]) {
  const gmls_csr *g = gmls_stencils_op(st->cg, GMLS_OP_GRAD);
  const gmls_csr *v = gmls_stencils_op(st->cv, GMLS_OP_VALUE);
  for (int c = 0; c < 3; c++)
    f[c] = t[c] = 0.0;
  for (int q = st->cptr[b]; q < st->cptr[b + 1]; q++) {
    double G[9] = {0}, pq = 0.0, n[3], ra[3], tr[3]; /* G[l*3+k] = d_k u_l */
    for (int o = 0; o < 9; o++)
      for (int e = g->rowptr[q * 9 + o]; e < g->rowptr[q * 9 + o + 1]; e++)
        G[o] += g->val[e] * x[4 * (g->col[e] / 3) + g->col[e] % 3];
    for (int e = v->rowptr[q]; e < v->rowptr[q + 1]; e++)
      pq += v->val[e] * x[4 * (size_t)v->col[e] + 3];
    for (int k = 0; k < 3; k++)
      ra[k] = st->cx[3 * (size_t)q + k] - st->bodies[b].centre[k];
    const double nr = sqrt(ra[0] * ra[0] + ra[1] * ra[1] + ra[2] * ra[2]);
    for (int k = 0; k < 3; k++)
      n[k] = ra[k] / nr;
    for (int c = 0; c < 3; c++) {
      tr[c] = -pq * n[c];
      for (int k = 0; k < 3; k++)
        tr[c] += st->o.mu * (G[c * 3 + k] + G[k * 3 + c]) * n[k];
    }
    for (int c = 0; c < 3; c++) {
      f[c] += st->cw[q] * tr[c];
      t[c] += st->cw[q] * (ra[(c + 1) % 3] * tr[(c + 2) % 3] - ra[(c + 2) % 3] * tr[(c + 1) % 3]);
    }
  }
}

/* Stresslet of body b (gmls_body_result.s): the symmetric traceless first moment of the
 * weighted tractions w_q t_q that traction_sum gives point by point (the same quadrature as the
 * force). */
static void body_stresslet(const gmls_stokes *st, int b, const double *x, double s[5]) {
  const gmls_stokes_cloud *cl = st->cl;
  double m[9] = {0}; /* m[i*3+j] = sum_q w_q t_i r_j */
  for (int q = cl->body_ptr[b]; q < cl->body_ptr[b + 1]; q++) {
    double wt[3], unused[3], ra[3];
    traction_sum(st, st->sg, cl->body_ptr[0], q, q + 1, -1, x, wt, unused);
    arm(st, b, cl->pts.x + 3 * (size_t)q, ra);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        m[3 * i + j] += wt[i] * ra[j];
  }
  const double tr = (m[0] + m[4] + m[8]) / 3.0;
  s[0] = m[0] - tr;
  s[1] = 0.5 * (m[1] + m[3]);
  s[2] = 0.5 * (m[2] + m[6]);
  s[3] = m[4] - tr;
  s[4] = 0.5 * (m[5] + m[7]);
}

int gmls_stokes_solve(gmls_stokes *st, const gmls_body_input *in) {
  susp_ctx *ctx = st->ctx;
  SUSP_CHECK(ctx, st->sv, SUSP_ERR_INPUT, "GMLS Stokes: solve before setup");
  SUSP_CHECK(ctx, in || st->nb == 0, SUSP_ERR_INPUT, "GMLS Stokes: no body input");
  gmls_linsys *s = &st->sys;
  const long long nb0 = 4LL * st->cl->pts.n;
  if (st->last) /* body rows: -F, -T (free) or V, Omega (held) */
    for (int b = 0; b < st->nb; b++)
      for (int c = 0; c < 6; c++) {
        const long long r = nb0 + 6LL * b + c - s->row0;
        if (st->bodies[b].held)
          s->rhs[r] = c < 3 ? in[b].v[c] : in[b].w[c - 3];
        else
          s->rhs[r] = c < 3 ? -in[b].f[c] : -in[b].t[c - 3];
      }
  gmls_linsolve_fn fn = gmls_linsolve_umfpack;
  if (!st->lu) SUSP_CALL(ctx, gmls_umfpack_cache_create(ctx, &st->lu));
  void *user = st->lu; /* repeated solves (new loads, same matrix) reuse the LU factors */
  if (st->o.solver == GMLS_SOLVER_ITERATIVE) {
    SUSP_CHECK(ctx, st->iterative, SUSP_ERR_INPUT,
               "GMLS Stokes: gmls.stokes_solver = iterative but no iterative solver is built in "
               "(the Trilinos bridge); use direct");
    fn = st->iterative;
    user = st->iterative_user;
  }
  double *xl = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)s->nlocal + 1, sizeof(double), &xl));
  gmls_solve_stats stats;
  memset(&stats, 0, sizeof(stats));
  int rc = fn(ctx, s, xl, user, &stats);
  if (rc) {
    susp_free(&xl);
    return rc;
  }
  /* gather the whole solution on every rank */
  MPI_Comm comm = susp_ctx_comm(ctx);
  int size = 1;
  MPI_Comm_size(comm, &size);
  int *cnt = NULL, *dsp = NULL;
  rc = susp_calloc(ctx, (size_t)size, sizeof(int), &cnt);
  if (!rc) rc = susp_calloc(ctx, (size_t)size, sizeof(int), &dsp);
  if (!rc) {
    int nl = s->nlocal;
    MPI_Allgather(&nl, 1, MPI_INT, cnt, 1, MPI_INT, comm);
    for (int r = 1; r < size; r++)
      dsp[r] = dsp[r - 1] + cnt[r - 1];
    MPI_Allgatherv(xl, nl, MPI_DOUBLE, st->x, cnt, dsp, MPI_DOUBLE, comm);
  }
  susp_free(&cnt);
  susp_free(&dsp);
  susp_free(&xl);
  SUSP_CALL(ctx, rc);
  for (int i = 0; i < st->cl->pts.n; i++) {
    for (int c = 0; c < 3; c++)
      st->u[3 * (size_t)i + c] = st->x[4 * (size_t)i + c];
    st->p[i] = st->x[4 * (size_t)i + 3];
  }
  const gmls_stokes_cloud *cl = st->cl;
  double fw[3] = {0, 0, 0}, tw[3];
  if (st->sw) traction_sum(st, st->sw, st->w0, st->w0, st->w1, -1, st->x, fw, tw);
  MPI_Allreduce(fw, st->info.wall_force, 3, MPI_DOUBLE, MPI_SUM, comm);
  for (int b = 0; b < st->nb; b++) {
    gmls_body_result *r = &st->res[b];
    for (int c = 0; c < 3; c++) {
      r->v[c] = st->x[nb0 + 6 * b + c];
      r->w[c] = st->x[nb0 + 6 * b + 3 + c];
    }
    if (st->last) {
      /* force and torque on the control sphere where there is one, else on the body points; the
       * stresslet always on the body surface (its first moment differs on another surface by the
       * shell integral of the stress) */
      if (st->crad[b] > 0.0)
        control_sum(st, b, st->x, r->f, r->t);
      else
        traction_sum(st, st->sg, cl->body_ptr[0], cl->body_ptr[b], cl->body_ptr[b + 1], b, st->x,
                     r->f, r->t);
      body_stresslet(st, b, st->x, r->s);
      if (st->hasimoto) { /* the -(G . r) n part of the total pressure, as in the body rows */
        double hc[6][3];
        hasimoto_body_coef(st, b, hc);
        for (int c = 0; c < 3; c++)
          for (int k = 0; k < 3; k++) {
            r->f[c] += hc[c][k] * st->x[hasimoto_col(st) + k];
            r->t[c] += hc[3 + c][k] * st->x[hasimoto_col(st) + k];
          }
      }
    }
    MPI_Bcast(r->f, 3, MPI_DOUBLE, size - 1, comm);
    MPI_Bcast(r->t, 3, MPI_DOUBLE, size - 1, comm);
    MPI_Bcast(r->s, 5, MPI_DOUBLE, size - 1, comm);
  }
  for (int c = 0; c < 3; c++)
    st->info.mean_pressure_gradient[c] = st->hasimoto ? st->x[hasimoto_col(st) + c] : 0.0;
  st->info.stats = stats;
  st->info.time.solver_setup = stats.t_setup;
  st->info.time.solve = stats.t_solve;
  st->info.time.total =
      st->info.time.stencils + st->info.time.assemble + stats.t_setup + stats.t_solve;
  return SUSP_OK;
}

int gmls_stokes_body(const gmls_stokes *st, int b, gmls_body_result *r) {
  SUSP_CHECK(st->ctx, b >= 0 && b < st->nb, SUSP_ERR_INPUT, "GMLS Stokes: no body %d", b);
  *r = st->res[b];
  return SUSP_OK;
}

void gmls_stokes_field(const gmls_stokes *st, const double **u, const double **p) {
  if (u) *u = st->u;
  if (p) *p = st->p;
}

const gmls_linsys *gmls_stokes_system(const gmls_stokes *st) {
  return &st->sys;
}

void gmls_stokes_get_info(const gmls_stokes *st, gmls_stokes_info *info) {
  *info = st->info;
}
