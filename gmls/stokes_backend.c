/* The gmls backend (scene.backend = gmls): the mobility problem of free bodies (gmls.body_shape:
 * spheres, or ellipsoids turned by the particles' quaternions) in a box with walls, in a triply
 * periodic box (Hasimoto frame) or in a spherical container (gmls.container), one GMLS Stokes solve
 * per call (the cloud is rebuilt when the bodies or the time changed, kept when only the loads
 * did); stresslets, the fluid field on the
 * cloud (write_fields) and `susp check`'s report (gmls_stokes_check_report). Its keys
 * (gmls.spacing, gmls.walls, ...) are in the gmls option table (gmls/options.c). */
#include "gmls_stokes.h"
#include "gmls_stokes_trilinos.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct backend {
  susp_ctx *ctx;
  susp_flow flow;
  susp_domain dom;
  gmls_box box;
  gmls_cloud_opts copts;
  gmls_stokes_opts sopts;
  susp_shape container; /* gmls.container = sphere: the box's container shape */
  int ellipsoid;        /* gmls.body_shape = ellipsoid */
  double axes[3];       /* gmls.body_semi_axes: semi-axes / particle radius (body frame) */
#ifdef SUSP_HAVE_TRILINOS
  gmls_trilinos_solver tri; /* env created in setup when gmls.stokes_solver = iterative */
#endif
  /* the fluid field of the last solve, for write_fields (every point of the cloud, fluid,
   * wall and surface points in the cloud's order) */
  int nlast;
  double *xlast; /* [nlast][3] point positions */
  double *ulast; /* [nlast][3] velocity */
  double *plast; /* [nlast] pressure */
  int *klast;    /* [nlast] gmls_point_kind */
  /* The cloud and the assembled system of the last solve, reused (with the direct solver's LU
   * factors) by the next call when the bodies and the time are the same: only the loads
   * change, e.g. a mobility matrix assembled column by column. */
  struct kept {
    int n;                /* bodies; -1: nothing kept */
    double *pos, *radius; /* [n][3], [n]: the state the cloud was built for */
    double *quat;         /* [n][4] its orientations (ellipsoids turn with them) */
    int has_quat;         /* 0: built without orientations (identity) */
    double time;          /* the wall velocity's time */
    susp_shape *sh;       /* [n + 1] */
    gmls_body *bodies;    /* [n + 1] */
    gmls_body_input *in;  /* [n + 1] */
    gmls_stokes_cloud cl;
    gmls_stokes *st;
    struct wall_ctx *wall; /* what the wall velocity function reads (st's opts point at it) */
  } kept;
} backend;

typedef struct wall_ctx {
  const backend *b;
  double t;
} wall_ctx;

static int walls_from_options(const susp_options *opts, const susp_domain *dom, gmls_box *box) {
  static const char *faces[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
  const int all = susp_options_list_has(opts, "gmls.walls", "all");
  const int from_dom = susp_options_list_has(opts, "gmls.walls", "domain");
  for (int f = 0; f < 6; f++)
    box->wall[f] = all || susp_options_list_has(opts, "gmls.walls", faces[f]) ||
                   (from_dom && !dom->periodic[f / 2]);
  for (int k = 0; k < 3; k++) {
    if (box->wall[2 * k] != box->wall[2 * k + 1])
      return susp_options_error(opts, "gmls.walls",
                                "gmls.walls: direction %c has a wall on one face only", "xyz"[k]);
    box->lo[k] = 0.0;
    box->hi[k] = dom->length[k];
  }
  return SUSP_OK;
}

/* No walls at all: the Hasimoto frame (gmls_stokes.h). */
static int triply_periodic(const gmls_box *box) {
  return !box->container && !box->wall[0] && !box->wall[2] && !box->wall[4];
}

static int options_to(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                      backend *b) {
  gmls_params gp;
  SUSP_CALL(ctx, gmls_params_from_options(opts, 3, GMLS_BASIS_DIVFREE, &gp));
  gmls_stokes_opts_default(&b->sopts);
  b->sopts.mu = scene->viscosity > 0.0 ? scene->viscosity : 1.0;
  b->sopts.degree = gp.degree;
  b->sopts.kernel = gp.kernel;
  b->sopts.kernel_power = gp.kernel_power;
  b->sopts.max_cond = gp.max_cond; /* gmls.max_condition reaches the Stokes fits */
  b->sopts.support_scale = susp_options_get_real(opts, "gmls.support_scale");
  b->sopts.bc_degree = (int)susp_options_get_int(opts, "gmls.bc_degree");
  b->sopts.bc_kernel_power = (int)susp_options_get_int(opts, "gmls.bc_kernel_power");
  b->sopts.solver = susp_options_choice_is(opts, "gmls.stokes_solver", "iterative")
                        ? GMLS_SOLVER_ITERATIVE
                        : GMLS_SOLVER_DIRECT;
  b->ellipsoid = susp_options_choice_is(opts, "gmls.body_shape", "ellipsoid");
  const double *ax = NULL;
  SUSP_CHECK(ctx, susp_options_get_reals(opts, "gmls.body_semi_axes", &ax) == 3, SUSP_ERR_INTERNAL,
             "gmls.body_semi_axes: 3 values expected");
  memcpy(b->axes, ax, sizeof(b->axes));
  gmls_cloud_opts_default(&b->copts);
  const double h = susp_options_get_real(opts, "gmls.spacing");
  b->copts.h = h > 0.0 ? h
                       : scene->domain.length[1] /
                             (double)susp_options_get_int(opts, "gmls.points_per_side");
  b->copts.jitter = susp_options_get_real(opts, "gmls.jitter");
  b->copts.seed = (unsigned long)susp_options_get_int(opts, "gmls.cloud_seed");
  b->copts.gap = susp_options_get_real(opts, "gmls.gap");
  b->copts.refine_h = susp_options_get_real(opts, "gmls.refine_spacing");
  b->copts.refine_width = susp_options_get_real(opts, "gmls.refine_width");
  SUSP_CALL(ctx, walls_from_options(opts, &scene->domain, &b->box));
  if (susp_options_choice_is(opts, "gmls.container", "sphere")) {
    /* a spherical container at the centre of the domain box replaces its faces */
    double R = susp_options_get_real(opts, "gmls.container_radius"), Lmin = INFINITY;
    for (int k = 0; k < 3; k++)
      Lmin = fmin(Lmin, scene->domain.length[k]);
    if (R == 0.0) R = 0.5 * Lmin;
    if (R > 0.5 * Lmin * (1.0 + 1e-12))
      return susp_options_error(opts, "gmls.container_radius",
                                "gmls.container_radius = %g does not fit the domain box (at most "
                                "half its shortest side, %g)",
                                R, 0.5 * Lmin);
    for (int f = 0; f < 6; f++)
      if (b->box.wall[f])
        return susp_options_error(opts, "gmls.walls",
                                  "gmls.container = sphere replaces the box's walls: leave "
                                  "gmls.walls = domain with a periodic-kind domain");
    SUSP_CALL(ctx, susp_shape_sphere(ctx, R, &b->container));
    b->box.container = &b->container;
    for (int k = 0; k < 3; k++)
      b->box.container_centre[k] = 0.5 * scene->domain.length[k];
  }
  /* the triply periodic box: the disturbance of a linear background flow (or none) */
  if (triply_periodic(&b->box) && scene->flow.kind != SUSP_FLOW_NONE &&
      scene->flow.kind != SUSP_FLOW_LINEAR)
    return susp_options_error(opts, "flow.kind",
                              "the gmls backend in a triply periodic box (no gmls.walls) takes "
                              "flow.kind = none or linear (Couette and Poiseuille need walls)");
  return SUSP_OK;
}

static int gmls_check(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts) {
  backend b;
  memset(&b, 0, sizeof(b));
  SUSP_CALL(ctx, options_to(ctx, scene, opts, &b));
  SUSP_CHECK(ctx, b.sopts.degree <= 4, SUSP_ERR_INPUT,
             "gmls.order = %d: the div-free velocity basis has m <= 4", b.sopts.degree);
  return SUSP_OK;
}

/* Body i's shape and orientation (gmls.body_shape): a sphere of the particle's radius, or the
 * ellipsoid with semi-axes radius x gmls.body_semi_axes in the body frame, turned by the
 * particle's unit quaternion q = (w, x, y, z) (NULL: identity) into the world frame,
 * R = [[1 - 2(y^2 + z^2), 2(xy - wz), 2(xz + wy)], [2(xy + wz), 1 - 2(x^2 + z^2), 2(yz - wx)],
 *      [2(xz - wy), 2(yz + wx), 1 - 2(x^2 + y^2)]] (row-major, body to world). */
static int body_shape(susp_ctx *ctx, const backend *b, double radius, const double *q,
                      susp_shape *sh, gmls_body *body) {
  memset(body->rot, 0, sizeof(body->rot));
  body->shape = sh;
  if (!b->ellipsoid) return susp_shape_sphere(ctx, radius, sh);
  SUSP_CALL(ctx, susp_shape_ellipsoid(ctx, radius * b->axes[0], radius * b->axes[1],
                                      radius * b->axes[2], sh));
  if (q) {
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                         2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                         2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
    memcpy(body->rot, R, sizeof(R));
  }
  return SUSP_OK;
}

/* Neighbour count of one Stokes stencil family (as gmls/stokes.c sizes them). */
static int stencil_k(const gmls_stokes_opts *o, gmls_basis basis) {
  return (int)ceil(gmls_default_count(3, basis, o->degree) * o->support_scale);
}

int gmls_stokes_check_report(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                             FILE *f) {
  backend b;
  memset(&b, 0, sizeof(b));
  SUSP_CALL(ctx, options_to(ctx, scene, opts, &b));
  const susp_particles *pa = scene->particles;
  const int nb = pa ? pa->n : 0;
  susp_shape *sh = NULL;
  gmls_body *bodies = NULL;
  int rc = susp_calloc(ctx, (size_t)nb + 1, sizeof(susp_shape), &sh);
  if (!rc) rc = susp_calloc(ctx, (size_t)nb + 1, sizeof(gmls_body), &bodies);
  for (int i = 0; i < nb && !rc; i++) {
    rc = body_shape(ctx, &b, pa->radius[i], pa->quat ? pa->quat + 4 * i : NULL, &sh[i], &bodies[i]);
    memcpy(bodies[i].centre, pa->pos + 3 * i, sizeof(bodies[i].centre));
  }
  gmls_stokes_cloud cl;
  memset(&cl, 0, sizeof(cl));
  if (!rc) rc = gmls_stokes_cloud_build(ctx, &b.box, bodies, nb, &b.copts, &cl);
  if (!rc && f && susp_ctx_rank(ctx) == 0) {
    const int kv = stencil_k(&b.sopts, GMLS_BASIS_DIVFREE);
    const int kp = stencil_k(&b.sopts, GMLS_BASIS_SCALAR);
    const int kl = stencil_k(&b.sopts, GMLS_BASIS_STAGGERED);
    const long long n = cl.pts.n, nf = cl.nfluid, nbd = n - nf; /* wall + surface points */
    const long long nsurf = n - nf - cl.nwall;
    const int hasimoto = triply_periodic(&b.box);
    const long long unknowns = 4 * n + 6LL * nb + 1 + 3 * hasimoto;
    /* upper bound on the nonzeros, row by row as gmls/stokes.c assembles them (duplicate
     * columns merge, so the count is lower): fluid momentum 3 kv + kp, fluid pressure kl + 1,
     * boundary velocity 1 (wall) or 4 (surface), boundary pressure kl + 3 kv + 1, a free body's
     * six rows at most 4 x (every point), the pressure-constant row n */
    long long nnz = nf * (3LL * (3 * kv + kp) + kl + 1) + cl.nwall * 3LL + nsurf * 12LL +
                    nbd * (kl + 3LL * kv + 1) + n + hasimoto * (6LL * nf + 3LL * nbd + 18LL * nb);
    for (int i = 0; i < nb; i++) {
      const long long ns = cl.body_ptr[i + 1] - cl.body_ptr[i];
      const long long rowb = ns * (1 + 3LL * kv);
      nnz += 6 * (rowb < 4 * n ? rowb : 4 * n);
    }
    /* memory: the CSR matrix (8 B value + 8 B global column per entry), the stencils (values
     * and int columns of about as many entries), per solver: GMRES restart + 2 vectors and the
     * ILUT factors (ilut_fill x the matrix) for iterative; the LU factors of UMFPACK for direct
     * are not estimated (they depend on the fill-reducing ordering) */
    const double mib = 1.0 / (1024.0 * 1024.0);
    const double m_mat = (double)nnz * 16.0 * mib + (double)unknowns * 24.0 * mib;
    const double m_st = (double)nnz * 12.0 * mib;
    fprintf(f,
            "gmls cloud  %lld points: %d fluid (%d removed near bodies, %d added by refinement), "
            "%d wall",
            n, cl.nfluid, cl.nremoved, cl.nrefined, cl.nwall);
    for (int i = 0; i < nb; i++)
      fprintf(f, ", %d on body %d", cl.body_ptr[i + 1] - cl.body_ptr[i], i);
    fprintf(f, "\n");
    fprintf(f,
            "            h = %.6g, m = %d, neighbours %d (div-free) / %d (gradient) / %d "
            "(staggered Laplacian)\n",
            b.copts.h, b.sopts.degree, kv, kp, kl);
    fprintf(f,
            "gmls system %lld unknowns (4 per point, 6 per body, 1 multiplier%s), nonzeros <= "
            "%lld (estimate from the stencil sizes)\n",
            unknowns, hasimoto ? ", 3 mean pressure gradient" : "", nnz);
    if (b.sopts.solver == GMLS_SOLVER_ITERATIVE) {
      const double fill = susp_options_get_real(opts, "gmls.solver.ilut_fill");
      const long restart = susp_options_get_int(opts, "gmls.solver.restart");
      const double m_kr = (double)(restart + 2) * (double)unknowns * 8.0 * mib;
      const double m_pc = fill * m_mat;
      fprintf(f,
              "gmls memory about %.0f MiB: matrix %.0f, stencils %.0f, GMRES vectors %.0f, "
              "ILUT factors %.0f (fill %g; other preconditioners differ)\n",
              m_mat + m_st + m_kr + m_pc, m_mat, m_st, m_kr, m_pc, fill);
    } else {
      fprintf(f,
              "gmls memory about %.0f MiB before the direct factorisation: matrix %.0f, "
              "stencils %.0f (+ a copy of the matrix and its UMFPACK LU factors on rank 0, "
              "not estimated)\n",
              m_mat + m_st, m_mat, m_st);
    }
  }
  gmls_stokes_cloud_free(&cl);
  susp_free(&sh);
  susp_free(&bodies);
  return rc;
}

static int gmls_setup(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                      void **data) {
  backend *b = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof(*b), &b));
  *data = b;
  b->ctx = ctx;
  b->flow = scene->flow;
  b->dom = scene->domain;
  b->kept.n = -1;
  SUSP_CALL(ctx, options_to(ctx, scene, opts, b));
#ifdef SUSP_HAVE_TRILINOS
  if (b->sopts.solver == GMLS_SOLVER_ITERATIVE) {
    SUSP_CALL(ctx, gmls_solver_params_from_options(opts, &b->tri.params));
    SUSP_CALL(ctx, susp_tri_env_create(ctx, &b->tri.env));
  }
#endif
  return SUSP_OK;
}

/* The background flow of the scene on the walls (Couette, Poiseuille, linear u = A x). */
static void wall_velocity(const double x[3], double u[3], void *user) {
  const wall_ctx *w = user;
  susp_flow_velocity(&w->b->flow, &w->b->dom, w->t, x, u);
}

/* Copy the cloud and the field of the last solve (write_fields reads them). */
static int keep_field(backend *b, const gmls_stokes_cloud *cl, const gmls_stokes *st) {
  susp_ctx *ctx = b->ctx;
  const int n = cl->pts.n;
  if (n != b->nlast) {
    susp_free(&b->xlast);
    susp_free(&b->ulast);
    susp_free(&b->plast);
    susp_free(&b->klast);
    b->nlast = 0;
    SUSP_CALL(ctx, susp_calloc(ctx, 3 * (size_t)n, sizeof(double), &b->xlast));
    SUSP_CALL(ctx, susp_calloc(ctx, 3 * (size_t)n, sizeof(double), &b->ulast));
    SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n, sizeof(double), &b->plast));
    SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n, sizeof(int), &b->klast));
    b->nlast = n;
  }
  const double *u, *p;
  gmls_stokes_field(st, &u, &p);
  memcpy(b->xlast, cl->pts.x, 3 * (size_t)n * sizeof(double));
  memcpy(b->ulast, u, 3 * (size_t)n * sizeof(double));
  memcpy(b->plast, p, (size_t)n * sizeof(double));
  for (int i = 0; i < n; i++)
    b->klast[i] = (int)gmls_stokes_point_kind(cl, i);
  return SUSP_OK;
}

static void kept_free(struct kept *k) {
  gmls_stokes_destroy(&k->st);
  gmls_stokes_cloud_free(&k->cl);
  susp_free(&k->pos);
  susp_free(&k->radius);
  susp_free(&k->quat);
  susp_free(&k->sh);
  susp_free(&k->bodies);
  susp_free(&k->in);
  susp_free(&k->wall);
  k->n = -1;
}

/* 1 if the kept system was built for exactly these bodies at this time. */
static int kept_matches(const struct kept *k, const susp_state *s) {
  return k->st && k->n == s->n && k->time == s->time &&
         memcmp(k->pos, s->pos, 3 * (size_t)s->n * sizeof(double)) == 0 &&
         memcmp(k->radius, s->radius, (size_t)s->n * sizeof(double)) == 0 &&
         (s->quat ? k->has_quat && memcmp(k->quat, s->quat, 4 * (size_t)s->n * sizeof(double)) == 0
                  : !k->has_quat);
}

/* Build the cloud and assemble the system for the bodies of s (replacing what was kept). */
static int kept_build(backend *b, const susp_state *s) {
  susp_ctx *ctx = b->ctx;
  struct kept *k = &b->kept;
  kept_free(k);
  const size_t n = (size_t)s->n;
  SUSP_CALL(ctx, susp_calloc(ctx, 3 * n + 1, sizeof(double), &k->pos));
  SUSP_CALL(ctx, susp_calloc(ctx, n + 1, sizeof(double), &k->radius));
  SUSP_CALL(ctx, susp_calloc(ctx, 4 * n + 1, sizeof(double), &k->quat));
  SUSP_CALL(ctx, susp_calloc(ctx, n + 1, sizeof(susp_shape), &k->sh));
  SUSP_CALL(ctx, susp_calloc(ctx, n + 1, sizeof(gmls_body), &k->bodies));
  SUSP_CALL(ctx, susp_calloc(ctx, n + 1, sizeof(gmls_body_input), &k->in));
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof(wall_ctx), &k->wall));
  memcpy(k->pos, s->pos, 3 * n * sizeof(double));
  memcpy(k->radius, s->radius, n * sizeof(double));
  if (s->quat) memcpy(k->quat, s->quat, 4 * n * sizeof(double));
  k->has_quat = s->quat != NULL;
  for (int i = 0; i < s->n; i++) {
    SUSP_CALL(ctx, body_shape(ctx, b, s->radius[i], s->quat ? s->quat + 4 * i : NULL, &k->sh[i],
                              &k->bodies[i]));
    memcpy(k->bodies[i].centre, s->pos + 3 * i, sizeof(k->bodies[i].centre));
  }
  SUSP_CALL(ctx, gmls_stokes_cloud_build(ctx, &b->box, k->bodies, s->n, &b->copts, &k->cl));
  k->wall->b = b;
  k->wall->t = s->time;
  gmls_stokes_opts o = b->sopts;
  o.wall_fn = wall_velocity;
  o.user = k->wall;
  SUSP_CALL(ctx, gmls_stokes_create(ctx, &k->st));
#ifdef SUSP_HAVE_TRILINOS
  if (b->tri.env) gmls_stokes_set_solver(k->st, gmls_linsolve_trilinos, &b->tri);
#endif
  SUSP_CALL(ctx, gmls_stokes_setup(k->st, &k->cl, k->bodies, s->n, &o));
  k->n = s->n; /* complete: usable by the next call */
  k->time = s->time;
  return SUSP_OK;
}

/* The stresslet of body i (gmls_stokes.h, FCM's convention) plus, in the Hasimoto frame, the
 * background stress's part 2 mu E vol. */
static void body_stresslet(const backend *b, const susp_state *s, int i, const double rs[5],
                           double out[5]) {
  double e[5] = {0, 0, 0, 0, 0};
  if (triply_periodic(&b->box)) {
    double g[9];
    susp_flow_gradient(&b->flow, &b->dom, s->time, s->pos + 3 * i, g);
    const double vol = 2.0 * b->sopts.mu * susp_shape_volume(&b->kept.sh[i]);
    e[0] = vol * g[0];
    e[1] = vol * 0.5 * (g[1] + g[3]);
    e[2] = vol * 0.5 * (g[2] + g[6]);
    e[3] = vol * g[4];
    e[4] = vol * 0.5 * (g[5] + g[7]);
  }
  for (int k = 0; k < 5; k++)
    out[k] = rs[k] + e[k];
}

static int gmls_mobility(void *data, const susp_state *s, const susp_loads *l, susp_motion *out) {
  backend *b = data;
  susp_ctx *ctx = b->ctx;
  struct kept *k = &b->kept;
  if (!kept_matches(k, s)) {
    const int rc = kept_build(b, s);
    if (rc) {
      kept_free(k);
      return rc;
    }
  }
  for (int i = 0; i < s->n; i++)
    for (int c = 0; c < 3; c++) {
      k->in[i].f[c] = l->force ? l->force[3 * i + c] : 0.0;
      k->in[i].t[c] = l->torque ? l->torque[3 * i + c] : 0.0;
    }
  SUSP_CALL(ctx, gmls_stokes_solve(k->st, k->in));
  for (int i = 0; i < s->n; i++) {
    gmls_body_result r;
    SUSP_CALL(ctx, gmls_stokes_body(k->st, i, &r));
    memcpy(out->vel + 3 * i, r.v, sizeof(r.v));
    memcpy(out->omega + 3 * i, r.w, sizeof(r.w));
    /* the rigid bodies always satisfy the rigidity constraint: their stresslets are reported
     * whenever the scene asks for them */
    if (out->stresslet) body_stresslet(b, s, i, r.s, out->stresslet + 5 * i);
  }
  SUSP_CALL(ctx, keep_field(b, &k->cl, k->st));
  gmls_stokes_info info;
  gmls_stokes_get_info(k->st, &info);
  out->stats.reason = info.stats.reason;
  out->stats.iterations = info.stats.iterations;
  out->stats.residual = info.stats.residual;
  out->stats.total_iterations += info.stats.iterations;
  out->stats.solves++;
  return SUSP_OK;
}

/* The velocity, pressure and point kind of the last solve on every stride-th point of the
 * cloud (XDMF Polyvertex in fields.xdmf; docs/gmls_stokes.md). The velocity is the total one
 * (background flow included). */
static int gmls_write_fields(void *data, susp_output *out, long long step, double time,
                             int stride) {
  backend *b = data;
  susp_ctx *ctx = b->ctx;
  SUSP_CHECK(ctx, b->nlast > 0, SUSP_ERR_INTERNAL, "gmls write_fields before any solve");
  const int m = (b->nlast + stride - 1) / stride;
  double *x = NULL, *u = NULL, *p = NULL, *kind = NULL;
  int rc = susp_calloc(ctx, 3 * (size_t)m, sizeof(double), &x);
  if (!rc) rc = susp_calloc(ctx, 3 * (size_t)m, sizeof(double), &u);
  if (!rc) rc = susp_calloc(ctx, (size_t)m, sizeof(double), &p);
  if (!rc) rc = susp_calloc(ctx, (size_t)m, sizeof(double), &kind);
  for (int q = 0; q < m && !rc; q++) {
    const int i = q * stride;
    memcpy(x + 3 * q, b->xlast + 3 * (size_t)i, 3 * sizeof(double));
    memcpy(u + 3 * q, b->ulast + 3 * (size_t)i, 3 * sizeof(double));
    p[q] = b->plast[i];
    kind[q] = b->klast[i];
  }
  if (!rc) {
    const susp_output_field fl[3] = {
        {"velocity", 3, u}, {"pressure", 1, p}, {"point_kind", 1, kind}};
    susp_output_fields f;
    memset(&f, 0, sizeof(f));
    f.step = step;
    f.time = time;
    f.nfields = 3;
    f.fields = fl;
    rc = susp_output_fields_write_points(out, &f, m, x);
  }
  susp_free(&x);
  susp_free(&u);
  susp_free(&p);
  susp_free(&kind);
  return rc;
}

static void gmls_destroy(void **data) {
  backend *b = *data;
  if (b) {
#ifdef SUSP_HAVE_TRILINOS
    susp_tri_env_destroy(&b->tri.env);
#endif
    susp_free(&b->xlast);
    susp_free(&b->ulast);
    susp_free(&b->plast);
    susp_free(&b->klast);
    kept_free(&b->kept);
  }
  susp_free(data);
}

static const susp_backend_ops gmls_ops = {
    .name = "gmls",
    .description = "staggered GMLS Stokes with resolved rigid spheres or ellipsoids in a walled or "
                   "periodic box or a spherical container (seed ch. 7)",
    .supported_effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_EXTERNAL_FORCE,
    .check = gmls_check,
    .setup = gmls_setup,
    .mobility = gmls_mobility,
    .write_fields = gmls_write_fields,
    .warm_start_get = NULL,
    .warm_start_set = NULL,
    .destroy = gmls_destroy,
};

const susp_backend_ops *gmls_stokes_backend(void) {
  return &gmls_ops;
}
