/* Point clouds for GMLS Stokes: a box with walls and periodic directions, jittered fluid
 * lattice, wall points, body surfaces from common/shape.h, optional refinement near bodies. */
#include "gmls_stokes.h"
#include "stokes_impl.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

void gmls_cloud_opts_default(gmls_cloud_opts *o) {
  memset(o, 0, sizeof(*o));
  o->h = 0.1;
  o->jitter = 0.3;
  o->seed = 1;
  o->gap = 0.5;
}

/* splitmix64 (the generator of gmls/cloud.c; state passed by the caller, no globals). */
static double rng_uniform(uint64_t *s) {
  uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53;
}

/* Body-to-world rotation (identity when the matrix is all zero). */
static void body_rot(const gmls_body *b, double r[9]) {
  double s = 0.0;
  for (int q = 0; q < 9; q++)
    s += fabs(b->rot[q]);
  for (int q = 0; q < 9; q++)
    r[q] = s > 0.0 ? b->rot[q] : (q % 4 == 0 ? 1.0 : 0.0);
}

/* Signed distance of x to the nearest body surface (min image in periodic directions). */
static double body_distance(const gmls_stokes_cloud *cl, const gmls_body *bodies, int nb,
                            const double x[3]) {
  double best = INFINITY;
  for (int b = 0; b < nb; b++) {
    double d[3], r[9], y[3];
    for (int k = 0; k < 3; k++)
      d[k] = x[k] - bodies[b].centre[k];
    if (cl->periodic) susp_domain_min_image(&cl->dom, d);
    body_rot(&bodies[b], r);
    for (int k = 0; k < 3; k++) /* y = R^T d */
      y[k] = r[k] * d[0] + r[3 + k] * d[1] + r[6 + k] * d[2];
    const double s = susp_shape_signed_distance(bodies[b].shape, y);
    if (s < best) best = s;
  }
  return best;
}

/* Distance of x inside the container (negative outside; +inf without a container). */
static double container_depth(const gmls_box *box, const double x[3]) {
  if (!box->container) return INFINITY;
  double y[3];
  for (int k = 0; k < 3; k++)
    y[k] = x[k] - box->container_centre[k];
  return -susp_shape_signed_distance(box->container, y);
}

/* Local spacing at signed distance d from the nearest surface. */
static double local_h(const gmls_cloud_opts *o, double d) {
  if (!(o->refine_h > 0.0 && o->refine_h < o->h)) return o->h;
  const double w = o->refine_width > 0.0 ? o->refine_width : 4.0 * o->h;
  const double t = fmin(1.0, fmax(0.0, d / w));
  return o->refine_h + (o->h - o->refine_h) * t;
}

/* A growable point list. */
typedef struct plist {
  int n, cap;
  double *x;  /* [cap][3] */
  double *hl; /* [cap] local spacing */
} plist;

static int plist_push(susp_ctx *ctx, plist *l, const double x[3], double hl) {
  if (l->n == l->cap) {
    const int cap = l->cap ? 2 * l->cap : 1024;
    double *nx = realloc(l->x, sizeof(double) * 3 * (size_t)cap);
    SUSP_CHECK(ctx, nx, SUSP_ERR_MEMORY, "out of memory for %d cloud points", cap);
    l->x = nx;
    double *nh = realloc(l->hl, sizeof(double) * (size_t)cap);
    SUSP_CHECK(ctx, nh, SUSP_ERR_MEMORY, "out of memory for %d cloud points", cap);
    l->hl = nh;
    l->cap = cap;
  }
  memcpy(l->x + 3 * (size_t)l->n, x, sizeof(double) * 3);
  l->hl[l->n++] = hl;
  return SUSP_OK;
}

/* gmls_cloud_opts.symmetric: the jitter j [3] (in [-1/2, 1/2)) of cell id as a function of the
 * cell, drawn for the first of the pair (id, id') of cells that the rotation by pi about the z axis
 * through the box centre, (i, j, l) -> (n0 - 1 - i, n1 - 1 - j, l), swaps, and turned with the
 * cell: (j_x, j_y) -> (-j_x, -j_y); a cell that is its own image gets j_x = j_y = 0. The lattice
 * is then invariant under that rotation (for every draw). */
static void cell_jitter(const gmls_cloud_opts *o, const int np[3], const int id[3], double *jit) {
  const long long c = ((long long)id[0] * np[1] + id[1]) * np[2] + id[2];
  const long long c2 =
      ((long long)(np[0] - 1 - id[0]) * np[1] + (np[1] - 1 - id[1])) * np[2] + id[2];
  uint64_t st = 0x5eedULL + o->seed + 0x632be59bd9b4e019ULL * (uint64_t)(c < c2 ? c : c2);
  for (int k = 0; k < 3; k++)
    jit[k] = rng_uniform(&st) - 0.5;
  const double sg = c < c2 ? 1.0 : c > c2 ? -1.0 : 0.0;
  jit[0] *= sg;
  jit[1] *= sg;
}

/* Jittered cell-centred lattice of spacing ~s over the box (np_k = round(L_k / s) cells),
 * optionally only where the body distance is below dmax; points closer than gap * local spacing
 * to a surface (or inside) are counted in *removed and dropped. */
static int lattice(susp_ctx *ctx, const gmls_stokes_cloud *cl, const gmls_body *bodies, int nb,
                   const gmls_cloud_opts *o, double s, double dmax, uint64_t *rng, plist *out,
                   int *removed) {
  int np[3];
  double hk[3];
  for (int k = 0; k < 3; k++) {
    const double L = cl->box.hi[k] - cl->box.lo[k];
    np[k] = (int)fmax(1.0, nearbyint(L / s));
    hk[k] = L / np[k];
  }
  for (int i = 0; i < np[0]; i++)
    for (int j = 0; j < np[1]; j++)
      for (int l = 0; l < np[2]; l++) {
        const int id[3] = {i, j, l};
        double x[3], jit[3];
        for (int k = 0; k < 3; k++)
          jit[k] = rng_uniform(rng) - 0.5;
        if (o->symmetric) cell_jitter(o, np, id, jit);
        for (int k = 0; k < 3; k++)
          x[k] = cl->box.lo[k] + (id[k] + 0.5 + o->jitter * jit[k]) * hk[k];
        const double d = nb ? body_distance(cl, bodies, nb, x) : INFINITY;
        if (d > dmax) continue;
        const double hl = local_h(o, d);
        if (d < o->gap * hl) {
          (*removed)++;
          continue;
        }
        /* outside the container, or closer than gap * h to its wall (the wall points) */
        if (container_depth(&cl->box, x) < o->gap * o->h) continue;
        SUSP_CALL(ctx, plist_push(ctx, out, x, hl));
      }
  return SUSP_OK;
}

/* Greedy thinning for the refined cloud: candidates in order of increasing local spacing
 * (finest first), each kept if no kept point lies within 0.85 x its local spacing (a cell list
 * of side h covers the largest exclusion radius), except that two points of the coarse lattice
 * (candidates [0, ncoarse)) never exclude each other: its jittered neighbours can be as close as
 * (1 - jitter) h, and with the test between them the thinning removed coarse points far from the
 * bodies, so that the "refined" cloud had fewer fluid points than the plain one (1539 against
 * 1560, sphere a = 0.25 in the unit box, N = 12, refine_h = h/2 over 0.15). */
typedef struct cand {
  double hl;
  int idx;
} cand;

static int cand_cmp(const void *a, const void *b) {
  const cand *p = a, *q = b;
  if (p->hl != q->hl) return p->hl < q->hl ? -1 : 1;
  return p->idx - q->idx;
}

static int thin(susp_ctx *ctx, const gmls_stokes_cloud *cl, double h, int ncoarse, const plist *in,
                plist *out) {
  int nc[3];
  long ncell = 1;
  for (int k = 0; k < 3; k++) {
    nc[k] = (int)fmax(1.0, floor((cl->box.hi[k] - cl->box.lo[k]) / h));
    ncell *= nc[k];
  }
  int *head = NULL, *next = NULL;
  unsigned char *kc = NULL; /* [in->n] 1: kept point q came from the coarse lattice */
  cand *c = NULL;
  int rc = SUSP_OK;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)ncell, sizeof(int), &head));
  if ((rc = susp_calloc(ctx, (size_t)in->n + 1, sizeof(int), &next))) goto done;
  if ((rc = susp_calloc(ctx, (size_t)in->n + 1, sizeof(cand), &c))) goto done;
  if ((rc = susp_calloc(ctx, (size_t)in->n + 1, 1, &kc))) goto done;
  for (long q = 0; q < ncell; q++)
    head[q] = -1;
  for (int q = 0; q < in->n; q++)
    c[q] = (cand){in->hl[q], q};
  qsort(c, (size_t)in->n, sizeof(cand), cand_cmp);
  for (int q = 0; q < in->n; q++) {
    const double *x = in->x + 3 * (size_t)c[q].idx, r = 0.85 * c[q].hl;
    const int coarse = c[q].idx < ncoarse;
    int ci[3];
    for (int k = 0; k < 3; k++) {
      const double L = cl->box.hi[k] - cl->box.lo[k];
      ci[k] = (int)floor((x[k] - cl->box.lo[k]) / L * nc[k]);
      ci[k] = ci[k] < 0 ? 0 : (ci[k] >= nc[k] ? nc[k] - 1 : ci[k]);
    }
    int ok = 1;
    for (int a = -1; a <= 1 && ok; a++)
      for (int b = -1; b <= 1 && ok; b++)
        for (int e = -1; e <= 1 && ok; e++) {
          int cc[3] = {ci[0] + a, ci[1] + b, ci[2] + e};
          int skip = 0;
          for (int k = 0; k < 3; k++) {
            if (cl->dom.periodic[k]) cc[k] = (cc[k] + nc[k]) % nc[k];
            skip |= cc[k] < 0 || cc[k] >= nc[k];
          }
          if (skip) continue;
          for (int j = head[cc[0] + nc[0] * (cc[1] + nc[1] * cc[2])]; j >= 0; j = next[j]) {
            if (coarse && kc[j]) continue;
            double d[3];
            for (int k = 0; k < 3; k++)
              d[k] = out->x[3 * (size_t)j + k] - x[k];
            if (cl->periodic) susp_domain_min_image(&cl->dom, d);
            if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < r * r) {
              ok = 0;
              break;
            }
          }
        }
    if (!ok) continue;
    const int cell = ci[0] + nc[0] * (ci[1] + nc[1] * ci[2]);
    next[out->n] = head[cell];
    kc[out->n] = (unsigned char)coarse;
    head[cell] = out->n;
    if ((rc = plist_push(ctx, out, x, c[q].hl))) goto done;
  }
done:
  susp_free(&head);
  susp_free(&next);
  susp_free(&c);
  susp_free(&kc);
  return rc;
}

static int check_geometry(susp_ctx *ctx, const gmls_box *box, const gmls_body *bodies, int nb,
                          const gmls_cloud_opts *o) {
  SUSP_CHECK(ctx, o->h > 0.0 && isfinite(o->h), SUSP_ERR_INPUT, "cloud spacing %g must be positive",
             o->h);
  SUSP_CHECK(ctx, o->jitter >= 0.0 && o->jitter < 0.9, SUSP_ERR_INPUT,
             "cloud jitter %g out of [0, 0.9)", o->jitter);
  for (int k = 0; k < 3; k++) {
    SUSP_CHECK(ctx, box->hi[k] > box->lo[k], SUSP_ERR_INPUT, "box side %d is empty", k);
    SUSP_CHECK(ctx, box->wall[2 * k] == box->wall[2 * k + 1], SUSP_ERR_INPUT,
               "box direction %c has a wall on one face only (walls on both faces, or neither "
               "for a periodic direction)",
               "xyz"[k]);
  }
  if (box->pipe) { /* a pipe: gmls/stokes_domain_pipe.c (checks its container too) */
    SUSP_CALL(ctx, gmls_pipe_check(ctx, box));
  } else if (box->container) { /* that it fits the box: container_wall_check, on its points */
    for (int f = 0; f < 6; f++)
      SUSP_CHECK(ctx, !box->wall[f], SUSP_ERR_INPUT,
                 "a container replaces the box's walls (face %d has one)", f);
  }
  for (int b = 0; b < nb; b++) {
    SUSP_CHECK(ctx, bodies[b].shape, SUSP_ERR_INPUT, "body %d has no shape", b);
    /* a sphere by its radius (exact); any other shape by its centre here and by its surface
     * points once sampled (surface_inside): its bounding sphere may cross a wall that the body
     * itself clears (an elongated body resting against a wall) */
    const int sphere = bodies[b].shape->ops && strcmp(bodies[b].shape->ops->name, "sphere") == 0;
    const double r = sphere ? susp_shape_bounding_radius(bodies[b].shape) : 0.0;
    SUSP_CHECK(ctx, !box->container || container_depth(box, bodies[b].centre) > r, SUSP_ERR_INPUT,
               "body %d (bounding radius %g) is not inside the container", b, r);
    for (int k = 0; k < 3; k++)
      if (box->wall[2 * k])
        SUSP_CHECK(ctx,
                   bodies[b].centre[k] - r > box->lo[k] && bodies[b].centre[k] + r < box->hi[k],
                   SUSP_ERR_INPUT, "body %d (bounding radius %g at %c = %g) crosses a wall", b, r,
                   "xyz"[k], bodies[b].centre[k]);
  }
  return SUSP_OK;
}

/* The m surface points x of body b (world frame) must lie inside the container and strictly
 * between the box's walls (a shaped body's check; spheres are checked by their radius). */
static int surface_inside(susp_ctx *ctx, const gmls_box *box, int b, int m, const double *x) {
  for (int i = 0; i < m; i++) {
    const double *y = x + 3 * i;
    SUSP_CHECK(ctx, container_depth(box, y) > 0.0, SUSP_ERR_INPUT,
               "body %d reaches outside the container: its surface point (%g, %g, %g) is %g "
               "beyond the wall",
               b, y[0], y[1], y[2], -container_depth(box, y));
    for (int k = 0; k < 3; k++)
      SUSP_CHECK(ctx, !box->wall[2 * k] || (y[k] > box->lo[k] && y[k] < box->hi[k]), SUSP_ERR_INPUT,
                 "body %d crosses a wall: its surface point has %c = %g", b, "xyz"[k], y[k]);
  }
  return SUSP_OK;
}

static int fluid_points(susp_ctx *ctx, gmls_stokes_cloud *cl, const gmls_body *bodies, int nb,
                        const gmls_cloud_opts *o, plist *fl) {
  uint64_t rng = 0x5eedULL + o->seed;
  const int refine = nb > 0 && o->refine_h > 0.0 && o->refine_h < o->h;
  if (!refine) return lattice(ctx, cl, bodies, nb, o, o->h, INFINITY, &rng, fl, &cl->nremoved);
  /* candidates: the coarse lattice everywhere and the fine one in the band, then thinned */
  plist all = {0, 0, NULL, NULL};
  const double w = o->refine_width > 0.0 ? o->refine_width : 4.0 * o->h;
  int rm_coarse = 0, rm_fine = 0, rc;
  if ((rc = lattice(ctx, cl, bodies, nb, o, o->h, INFINITY, &rng, &all, &rm_coarse))) goto done;
  const int ncoarse = all.n;
  if ((rc = lattice(ctx, cl, bodies, nb, o, o->refine_h, w, &rng, &all, &rm_fine))) goto done;
  cl->nremoved = rm_coarse;
  if ((rc = thin(ctx, cl, o->h, ncoarse, &all, fl))) goto done;
  cl->nrefined = fl->n - ncoarse;
done:
  free(all.x);
  free(all.hl);
  return rc;
}

/* The shape whose sampling gives the container's wall points. */
static const susp_shape *container_wall_shape(const gmls_box *box) {
  return box->container_surface ? box->container_surface : box->container;
}

/* Wall points of a container at spacing h: a point set's own count, else about area / h^2 (at
 * least 12); a shape without a sampling (a bare susp_shape_sdf) is an input error. */
static int container_wall_count(susp_ctx *ctx, const gmls_box *box, double h, int *n) {
  *n = 0;
  if (box->pipe) {
    *n = gmls_pipe_wall_count(box, h);
    return SUSP_OK;
  }
  if (!box->container) return SUSP_OK;
  const susp_shape *s = container_wall_shape(box);
  if (s->npts > 0) {
    *n = s->npts;
    return SUSP_OK;
  }
  const double area = susp_shape_area(s);
  SUSP_CHECK(ctx, isfinite(area) && area > 0.0, SUSP_ERR_INPUT,
             "the container (%s) has no surface sampling: pair its signed distance with a point "
             "set of its wall (gmls_box.container_surface, docs/gmls_domains.md)",
             s->ops->name);
  *n = (int)fmax(12.0, ceil(area / (h * h)));
  return SUSP_OK;
}

/* The container's wall points x [n][3] (world frame) must lie in the box (the fluid lattice fills
 * only the box) and on the container's zero level set (a container_surface that does not belong
 * to the container would make a wall the fluid points do not see), to 1e-9 of the box and 1e-6
 * of the container's bounding radius. */
static int container_wall_check(susp_ctx *ctx, const gmls_box *box, int n, const double *x) {
  double L = 0.0;
  for (int k = 0; k < 3; k++)
    L = fmax(L, box->hi[k] - box->lo[k]);
  const double tol = 1e-6 * susp_shape_bounding_radius(box->container);
  for (int i = 0; i < n; i++) {
    const double *p = x + 3 * (size_t)i;
    for (int k = 0; k < 3; k++)
      SUSP_CHECK(ctx, p[k] >= box->lo[k] - 1e-9 * L && p[k] <= box->hi[k] + 1e-9 * L,
                 SUSP_ERR_INPUT,
                 "the container (%s at (%g, %g, %g)) leaves the box: its wall point (%g, %g, %g) "
                 "is outside [%g, %g] in %c",
                 box->container->ops->name, box->container_centre[0], box->container_centre[1],
                 box->container_centre[2], p[0], p[1], p[2], box->lo[k], box->hi[k], "xyz"[k]);
    const double d = -container_depth(box, p);
    SUSP_CHECK(ctx, fabs(d) <= tol, SUSP_ERR_INPUT,
               "container wall point %d (%g, %g, %g) is %g from the container's surface (its "
               "signed distance; at most %g): the wall points do not belong to the container",
               i, p[0], p[1], p[2], d, tol);
  }
  return SUSP_OK;
}

int gmls_container_check(susp_ctx *ctx, const gmls_box *box, double h) {
  if (!box->container || box->pipe) return SUSP_OK;
  int n = 0;
  SUSP_CALL(ctx, container_wall_count(ctx, box, h, &n));
  double *x = NULL, *nr = NULL, *w = NULL;
  int rc = susp_calloc(ctx, 3 * (size_t)n, sizeof(double), &x);
  if (!rc) rc = susp_calloc(ctx, 3 * (size_t)n, sizeof(double), &nr);
  if (!rc) rc = susp_calloc(ctx, (size_t)n, sizeof(double), &w);
  if (!rc) rc = susp_shape_sample_surface(container_wall_shape(box), n, x, nr, w);
  for (int i = 0; i < n && !rc; i++)
    for (int k = 0; k < 3; k++)
      x[3 * i + k] += box->container_centre[k];
  if (!rc) rc = container_wall_check(ctx, box, n, x);
  susp_free(&x);
  susp_free(&nr);
  susp_free(&w);
  return rc;
}

static int surface_count(const gmls_body *b, double hs) {
  if (b->nsurf > 0) return b->nsurf;
  const double a = susp_shape_area(b->shape);
  return (int)fmax(12.0, ceil(a / (hs * hs)));
}

int gmls_stokes_cloud_build(susp_ctx *ctx, const gmls_box *box, const gmls_body *bodies, int nb,
                            const gmls_cloud_opts *o, gmls_stokes_cloud *cl) {
  memset(cl, 0, sizeof(*cl));
  SUSP_CALL(ctx, check_geometry(ctx, box, bodies, nb, o));
  cl->box = *box;
  cl->nbodies = nb;
  double L[3];
  for (int k = 0; k < 3; k++)
    L[k] = box->hi[k] - box->lo[k];
  SUSP_CALL(ctx, susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &cl->dom));
  for (int k = 0; k < 3; k++) {
    cl->dom.periodic[k] =
        !box->wall[2 * k] && (!box->container || (box->pipe && k == box->pipe->axis));
    cl->periodic |= cl->dom.periodic[k];
  }
  plist fl = {0, 0, NULL, NULL};
  int rc = fluid_points(ctx, cl, bodies, nb, o, &fl);
  if (rc) goto done;
  int np[3];
  double hk[3];
  for (int k = 0; k < 3; k++) {
    np[k] = (int)fmax(1.0, nearbyint(L[k] / o->h));
    hk[k] = L[k] / np[k];
  }
  int nwall = 0, nsurf = 0;
  for (int k = 0; k < 3; k++)
    if (box->wall[2 * k]) nwall += 2 * np[(k + 1) % 3] * np[(k + 2) % 3];
  int ncont = 0;
  if ((rc = container_wall_count(ctx, box, o->h, &ncont))) goto done;
  nwall += ncont;
  const double hs = (o->refine_h > 0.0 && o->refine_h < o->h) ? o->refine_h : o->h;
  for (int b = 0; b < nb; b++)
    nsurf += surface_count(&bodies[b], hs);
  const int n = fl.n + nwall + nsurf;
  cl->nfluid = fl.n;
  cl->nwall = nwall;
  cl->pts.dim = 3;
  cl->pts.n = n;
  if ((rc = susp_calloc(ctx, (size_t)n * 3, sizeof(double), &cl->pts.x))) goto done;
  if ((rc = susp_calloc(ctx, (size_t)n * 3, sizeof(double), &cl->pts.normal))) goto done;
  if ((rc = susp_calloc(ctx, (size_t)n, sizeof(double), &cl->pts.area))) goto done;
  if ((rc = susp_calloc(ctx, (size_t)nb + 1, sizeof(int), &cl->body_ptr))) goto done;
  memcpy(cl->pts.x, fl.x, sizeof(double) * 3 * (size_t)fl.n);
  int q = fl.n;
  /* walls: the in-plane lattice of the fluid points on each face, outward normal, midpoint
   * weight h_a h_b (exact face area) */
  for (int k = 0; k < 3; k++) {
    if (!box->wall[2 * k]) continue;
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    for (int side = 0; side < 2; side++)
      for (int i = 0; i < np[a]; i++)
        for (int j = 0; j < np[b]; j++, q++) {
          double *x = cl->pts.x + 3 * (size_t)q;
          x[k] = side ? box->hi[k] : box->lo[k];
          x[a] = box->lo[a] + (i + 0.5) * hk[a];
          x[b] = box->lo[b] + (j + 0.5) * hk[b];
          cl->pts.normal[3 * (size_t)q + k] = side ? 1.0 : -1.0;
          cl->pts.area[q] = hk[a] * hk[b];
        }
  }
  if (ncont > 0 && box->pipe) { /* the pipe's wall rings */
    if ((rc = gmls_pipe_wall_points(ctx, box, o->h, ncont, cl->pts.x + 3 * (size_t)q,
                                    cl->pts.normal + 3 * (size_t)q, cl->pts.area + q)))
      goto done;
    q += ncont;
  } else if (ncont > 0) { /* the container's wall: its surface points, normals out of the fluid */
    double *x = cl->pts.x + 3 * (size_t)q;
    if ((rc = susp_shape_sample_surface(container_wall_shape(box), ncont, x,
                                        cl->pts.normal + 3 * (size_t)q, cl->pts.area + q)))
      goto done;
    for (int i = 0; i < ncont; i++)
      for (int k = 0; k < 3; k++)
        x[3 * i + k] += box->container_centre[k];
    if ((rc = container_wall_check(ctx, box, ncont, x))) goto done;
    q += ncont;
  }
  for (int b = 0; b < nb; b++) {
    const int m = surface_count(&bodies[b], hs);
    double r[9];
    body_rot(&bodies[b], r);
    cl->body_ptr[b] = q;
    double *x = cl->pts.x + 3 * (size_t)q, *nr = cl->pts.normal + 3 * (size_t)q;
    if ((rc = susp_shape_sample_surface(bodies[b].shape, m, x, nr, cl->pts.area + q))) goto done;
    for (int i = 0; i < m; i++) {
      double y[3], g[3];
      for (int k = 0; k < 3; k++) {
        y[k] = bodies[b].centre[k];
        g[k] = 0.0;
        for (int l = 0; l < 3; l++) {
          y[k] += r[3 * k + l] * x[3 * i + l];
          g[k] += r[3 * k + l] * nr[3 * i + l];
        }
      }
      memcpy(x + 3 * i, y, sizeof(y));
      memcpy(nr + 3 * i, g, sizeof(g));
    }
    if ((rc = surface_inside(ctx, box, b, m, x))) goto done;
    q += m;
  }
  cl->body_ptr[nb] = q;
done:
  free(fl.x);
  free(fl.hl);
  if (rc) gmls_stokes_cloud_free(cl);
  return rc;
}

void gmls_stokes_cloud_free(gmls_stokes_cloud *cl) {
  if (!cl) return;
  gmls_cloud_free(&cl->pts);
  susp_free(&cl->body_ptr);
  memset(cl, 0, sizeof(*cl));
}

gmls_point_kind gmls_stokes_point_kind(const gmls_stokes_cloud *cl, int i) {
  if (i < cl->nfluid) return GMLS_PT_FLUID;
  if (i < cl->nfluid + cl->nwall) return GMLS_PT_WALL;
  return GMLS_PT_BODY;
}
