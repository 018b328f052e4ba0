/* The gmls backend (scene.backend = gmls): the mobility problem of free bodies (gmls.body_shape:
 * spheres, or ellipsoids, superellipsoids, capsules, tori or triangle meshes turned by the
 * particles' quaternions) in a box with walls, in a triply
 * periodic box (Hasimoto frame), a spherical container or a periodic pipe (gmls.container; the
 * pipe's zero-flux condition superposes a second solve, pipe_zero_flux), one GMLS Stokes solve
 * per call (the cloud is rebuilt when the bodies or the time changed, kept when only the loads
 * did); stresslets, the fluid field on the
 * cloud (write_fields) and `susp check`'s report (gmls_stokes_check_report). Its keys
 * (gmls.spacing, gmls.walls, ...) are in the gmls option table (gmls/options.c). */
#include "gmls_stokes.h"
#include "gmls_stokes_trilinos.h"
#include "stokes_impl.h"
#include "stokes_local_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "contact.h"

/* gmls.body_shape, in the order of its choice list (gmls/options.c) */
typedef enum body_kind {
  BODY_SPHERE = 0,
  BODY_ELLIPSOID,
  BODY_SUPERELLIPSOID,
  BODY_CAPSULE,
  BODY_TORUS,
  BODY_MESH
} body_kind;

typedef struct backend {
  susp_ctx *ctx;
  susp_flow flow;
  susp_domain dom;
  gmls_box box;
  gmls_cloud_opts copts;
  gmls_stokes_opts sopts;
  susp_shape container; /* gmls.container = sphere or pipe: the box's container shape */
  gmls_pipe pipe;       /* gmls.container = pipe: axis and radius (box.pipe points here) */
  int pipe_zero_flux;   /* gmls.pipe_flux = zero: a second system under a mean pressure gradient */
  int rebuild_local;    /* gmls.rebuild = local: after a move, copy the stencils still valid */
  body_kind shape;      /* gmls.body_shape */
  double axes[3];       /* gmls.body_semi_axes: semi-axes / particle radius (body frame) */
  double exponent;      /* gmls.body_exponent: the superellipsoid's p */
  double capsule[2];    /* gmls.body_capsule: half-length, radius / particle radius */
  double torus[2];      /* gmls.body_torus: centre-line and tube radius / particle radius */
  double mesh_scale;    /* gmls.body_mesh_scale */
  char mesh_path[1024]; /* gmls.body_mesh, joined to the case file's folder */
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
    susp_shape *sh;       /* [nsh]: released one by one (mesh shapes own memory) */
    int nsh;
    gmls_body *bodies;     /* [n + 1] */
    gmls_body_input *in;   /* [n + 1] */
    gmls_stokes_cloud *cl; /* owned, on the heap: st borrows it, and the kept struct is copied
                            * whole when a local rebuild replaces it (kept_build) */
    gmls_stokes *st;
    gmls_stokes *stg; /* gmls.pipe_flux = zero: the same cloud under a unit mean pressure gradient
                       * along the pipe (pipe_zero_flux) */
    struct wall_ctx *wall; /* what the wall velocity function reads (st's opts point at it) */
  } kept;
  /* rebuilds of the run, [0] full, [1] local: count and seconds per phase (the cloud includes
   * the old <-> new point map), point and stencil-target counts of the local ones; logged at the
   * end (gmls_destroy) */
  struct rebuild_stats {
    long count[2];
    double cloud[2], stencils[2], assemble[2], precond[2], krylov[2];
    long long reused, computed, kept, added;
    int last_local;
  } rebuild;
  /* contact (issue 13): each particle's body-frame shape ([ncs], owned, released one by one),
   * handed to the contact layer unless every body is a sphere; and the unresolved-gap report */
  susp_shape *csh;
  int ncs;
  int contact_on; /* the contact effect: the box faces push bodies off too */
  struct gap_report {
    double limit;   /* the surface spacing h_s: gaps below it are not resolved */
    long under;     /* configurations (cloud builds) with a gap below the limit */
    double min_gap; /* smallest body-body or body-wall gap seen */
    int warned;
  } gaps;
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

/* The body-shape keys (gmls.body_*): sizes in units of the particle radius; a value that makes
 * no body, or a mesh that cannot be read, is an input error naming the key's file and line. */
static int body_options(susp_ctx *ctx, const susp_options *opts, backend *b) {
  b->shape = (body_kind)susp_options_get_choice(opts, "gmls.body_shape");
  const double *v = NULL;
  SUSP_CHECK(ctx, susp_options_get_reals(opts, "gmls.body_semi_axes", &v) == 3, SUSP_ERR_INTERNAL,
             "gmls.body_semi_axes: 3 values expected");
  memcpy(b->axes, v, sizeof(b->axes));
  b->exponent = susp_options_get_real(opts, "gmls.body_exponent");
  SUSP_CHECK(ctx, susp_options_get_reals(opts, "gmls.body_capsule", &v) == 2, SUSP_ERR_INTERNAL,
             "gmls.body_capsule: 2 values expected");
  memcpy(b->capsule, v, sizeof(b->capsule));
  SUSP_CHECK(ctx, susp_options_get_reals(opts, "gmls.body_torus", &v) == 2, SUSP_ERR_INTERNAL,
             "gmls.body_torus: 2 values expected");
  memcpy(b->torus, v, sizeof(b->torus));
  b->mesh_scale = susp_options_get_real(opts, "gmls.body_mesh_scale");
  if (b->shape == BODY_CAPSULE && !(b->capsule[1] > 0.0))
    return susp_options_error(opts, "gmls.body_capsule",
                              "gmls.body_capsule = %g, %g: the radius (second value) must be "
                              "positive",
                              b->capsule[0], b->capsule[1]);
  if (b->shape == BODY_TORUS && !(b->torus[1] > 0.0 && b->torus[0] > b->torus[1]))
    return susp_options_error(opts, "gmls.body_torus",
                              "gmls.body_torus = %g, %g: a ring torus needs centre-line radius > "
                              "tube radius > 0",
                              b->torus[0], b->torus[1]);
  if (b->shape != BODY_MESH) return SUSP_OK;
  /* the mesh path, relative to the folder of the case file that set it */
  const char *path = susp_options_get_string(opts, "gmls.body_mesh");
  const char *file = susp_options_source_file(opts, "gmls.body_mesh");
  const char *slash = file ? strrchr(file, '/') : NULL;
  if (!path[0])
    return susp_options_error(opts, "gmls.body_shape",
                              "gmls.body_shape = mesh needs gmls.body_mesh (an STL, OBJ or PLY "
                              "file)");
  const int len = path[0] != '/' && slash ? snprintf(b->mesh_path, sizeof b->mesh_path, "%.*s/%s",
                                                     (int)(slash - file), file, path)
                                          : snprintf(b->mesh_path, sizeof b->mesh_path, "%s", path);
  if (len >= (int)sizeof b->mesh_path)
    return susp_options_error(opts, "gmls.body_mesh", "the mesh path is too long (%d characters)",
                              len);
  /* read it once here so that a bad file is reported before any work, with the key */
  susp_shape probe;
  if (susp_shape_mesh(ctx, b->mesh_path, b->mesh_scale, &probe)) {
    char msg[600];
    snprintf(msg, sizeof msg, "%s", susp_error_message(ctx));
    susp_error_clear(ctx);
    susp_shape_release(&probe);
    return susp_options_error(opts, "gmls.body_mesh", "gmls.body_mesh = %s: %s", path, msg);
  }
  susp_shape_release(&probe);
  return SUSP_OK;
}

/* gmls.container = pipe (gmls/stokes_domain_pipe.c): a circular pipe of radius
 * gmls.container_radius (0: half the shortest side across) along gmls.pipe_axis through the centre
 * of the domain's cross-section, periodic along the axis with the domain's length as the period;
 * the walls are at rest (flow.kind = none). */
static int pipe_options(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                        backend *b) {
  const double *L = scene->domain.length;
  b->pipe.axis = susp_options_get_choice(opts, "gmls.pipe_axis");
  const int ax = b->pipe.axis, a1 = (ax + 1) % 3, a2 = (ax + 2) % 3;
  double R;
  const int rc_radius = gmls_container_radius(opts, 0.5 * fmin(L[a1], L[a2]), "pipe", &R);
  if (rc_radius) return rc_radius; /* the key is named */
  for (int f = 0; f < 6; f++)
    if (b->box.wall[f])
      return susp_options_error(opts, "gmls.walls",
                                "gmls.container = pipe replaces the box's walls: leave "
                                "gmls.walls = domain with a periodic-kind domain");
  if (scene->flow.kind != SUSP_FLOW_NONE)
    return susp_options_error(opts, "flow.kind",
                              "gmls.container = pipe has its wall at rest: flow.kind = none (drive "
                              "the bodies by forces)");
  b->pipe.radius = R;
  SUSP_CALL(ctx, gmls_box_pipe(ctx, &b->pipe, L[ax], &b->box, &b->container));
  for (int k = 0; k < 3; k++) { /* the domain box, the pipe through its centre */
    b->box.hi[k] = L[k];
    b->box.container_centre[k] = 0.5 * L[k];
  }
  b->pipe_zero_flux = susp_options_choice_is(opts, "gmls.pipe_flux", "zero");
  return SUSP_OK;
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
  b->sopts.enrich = susp_options_choice_is(opts, "gmls.enrich", "stokes_strain")
                        ? GMLS_ENRICH_STOKES_STRAIN
                    : susp_options_choice_is(opts, "gmls.enrich", "stokes")   ? GMLS_ENRICH_STOKES
                    : susp_options_choice_is(opts, "gmls.enrich", "velocity") ? GMLS_ENRICH_VELOCITY
                                                                              : GMLS_ENRICH_NONE;
  b->sopts.enrich_band = susp_options_get_real(opts, "gmls.enrich_band");
  b->sopts.enrich_nearest = susp_options_choice_is(opts, "gmls.enrich_centres", "nearest");
  b->sopts.solver = susp_options_choice_is(opts, "gmls.stokes_solver", "iterative")
                        ? GMLS_SOLVER_ITERATIVE
                        : GMLS_SOLVER_DIRECT;
  SUSP_CALL(ctx, body_options(ctx, opts, b));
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
  b->rebuild_local = susp_options_choice_is(opts, "gmls.rebuild", "local");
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
  if (susp_options_choice_is(opts, "gmls.container", "pipe"))
    SUSP_CALL(ctx, pipe_options(ctx, scene, opts, b));
  if (susp_options_choice_is(opts, "gmls.container", "mesh") ||
      susp_options_choice_is(opts, "gmls.container", "constriction")) /* stokes_domain_shape.c */
    SUSP_CALL(ctx,
              gmls_container_from_options(ctx, scene, opts, b->copts.h, &b->box, &b->container));
  /* the triply periodic box: the disturbance of a linear background flow (or none) */
  if (triply_periodic(&b->box) && scene->flow.kind != SUSP_FLOW_NONE &&
      scene->flow.kind != SUSP_FLOW_LINEAR)
    return susp_options_error(opts, "flow.kind",
                              "the gmls backend in a triply periodic box (no gmls.walls) takes "
                              "flow.kind = none or linear (Couette and Poiseuille need walls)");
  return SUSP_OK;
}

static int check_shape_overlaps(susp_ctx *ctx, const backend *b, const susp_scene *scene);

static int gmls_check(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts) {
  backend b;
  memset(&b, 0, sizeof(b));
  SUSP_CALL(ctx, options_to(ctx, scene, opts, &b));
  susp_shape_release(&b.container); /* a mesh container owns memory */
  SUSP_CHECK(ctx, b.sopts.degree <= 4, SUSP_ERR_INPUT,
             "gmls.order = %d: the div-free velocity basis has m <= 4", b.sopts.degree);
  /* contact forces through the shape gap (issue 13) are for shaped bodies; sphere cases keep
   * the backend's earlier contract (no contact effect), so `auto` and `susp plan` choose as
   * before for every sphere scene */
  if ((scene->effects & SUSP_EFFECT_CONTACT) && b.shape == BODY_SPHERE)
    return susp_options_error(opts, "scene.effects",
                              "the gmls backend applies contact forces to shaped bodies only "
                              "(gmls.body_shape other than sphere): for spheres drop contact "
                              "from scene.effects or use fcm");
  SUSP_CALL(ctx, check_shape_overlaps(ctx, &b, scene));
  return SUSP_OK;
}

/* Body i's shape and orientation (gmls.body_shape): a sphere of the particle's radius, or the
 * ellipsoid / superellipsoid with semi-axes radius x gmls.body_semi_axes, the capsule, torus or
 * mesh with sizes radius x their keys (gmls/options.c), in the body frame, turned by the
 * particle's unit quaternion q = (w, x, y, z) (NULL: identity) into the world frame,
 * R = [[1 - 2(y^2 + z^2), 2(xy - wz), 2(xz + wy)], [2(xy + wz), 1 - 2(x^2 + z^2), 2(yz - wx)],
 *      [2(xz - wy), 2(yz + wx), 1 - 2(x^2 + y^2)]] (row-major, body to world). have_shape: sh
 * was made by an earlier call for the same radius (gmls.rebuild = local): only the orientation. */
static int body_shape(susp_ctx *ctx, const backend *b, double radius, const double *q,
                      susp_shape *sh, gmls_body *body, int have_shape) {
  memset(body->rot, 0, sizeof(body->rot));
  body->shape = sh;
  const double *ax = b->axes;
  if (have_shape && b->shape == BODY_SPHERE) return SUSP_OK; /* sh made by an earlier call */
  switch (have_shape ? -1 : (int)b->shape) {
  case -1: /* sh made by an earlier call for the same radius: only the orientation */
    break;
  case BODY_SPHERE:
    return susp_shape_sphere(ctx, radius, sh);
  case BODY_ELLIPSOID:
    SUSP_CALL(ctx, susp_shape_ellipsoid(ctx, radius * ax[0], radius * ax[1], radius * ax[2], sh));
    break;
  case BODY_SUPERELLIPSOID:
    SUSP_CALL(ctx, susp_shape_superellipsoid(ctx, radius * ax[0], radius * ax[1], radius * ax[2],
                                             b->exponent, sh));
    break;
  case BODY_CAPSULE: /* susp_shape_capsule takes the tube radius and the full segment length */
    SUSP_CALL(ctx,
              susp_shape_capsule(ctx, radius * b->capsule[1], 2.0 * radius * b->capsule[0], sh));
    break;
  case BODY_TORUS:
    SUSP_CALL(ctx, susp_shape_torus(ctx, radius * b->torus[0], radius * b->torus[1], sh));
    break;
  case BODY_MESH:
    SUSP_CALL(ctx, susp_shape_mesh(ctx, b->mesh_path, radius * b->mesh_scale, sh));
    break;
  }
  if (q) {
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                         2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                         2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
    memcpy(body->rot, R, sizeof(R));
  }
  return SUSP_OK;
}

/* ---- contact geometry (issue 13) ---------------------------------------------------------- */

/* Body-frame shapes of all n particles (a sphere of the radius for gmls.body_shape = sphere),
 * into sh[n] (release each). */
static int contact_shapes(susp_ctx *ctx, const backend *b, const susp_particles *p,
                          susp_shape *sh) {
  for (int i = 0; i < p->n; i++) {
    gmls_body tmp;
    SUSP_CALL(ctx, body_shape(ctx, b, p->radius[i], NULL, &sh[i], &tmp, 0));
  }
  return SUSP_OK;
}

/* Smallest gap of the bodies (shapes sh at pos, quat) to each other and to the box's wall faces:
 * pairs whose bounding spheres are more than `within` apart, and walls farther than `within`
 * from the bounding sphere, are skipped (their gap is larger). The first overlapping pair or
 * wall (gap < 0) goes to *bad_i, *bad_j (j = -1 - f for wall face f), else *bad_i = -1. */
static double body_gaps(const backend *b, int n, const susp_shape *sh, const double *pos,
                        const double *quat, double within, int *bad_i, int *bad_j,
                        double *bad_gap) {
  double gmin = INFINITY;
  *bad_i = -1;
  for (int i = 0; i < n; i++) {
    susp_contact_body A;
    susp_contact_body_set(&A, &sh[i], pos + 3 * i, quat ? quat + 4 * i : NULL);
    const double Ri = susp_shape_bounding_radius(&sh[i]);
    if (b->box.container) { /* the container's wall (its inside is the fluid): bad_j = -7 */
      susp_contact_body C;
      susp_contact_body_set(&C, b->box.container, b->box.container_centre, NULL);
      if (-susp_contact_body_sdf(&C, pos + 3 * i) - Ri <= within) {
        susp_contact_gap g;
        susp_contact_container_gap(&A, &C, &g);
        gmin = fmin(gmin, g.gap);
        if (g.gap < 0.0 && *bad_i < 0) {
          *bad_i = i;
          *bad_j = -7;
          *bad_gap = g.gap;
        }
      }
    }
    for (int f = 0; f < 6; f++) {
      if (!b->box.wall[f]) continue;
      const int k = f / 2;
      const double hc = f % 2 ? b->box.hi[k] - pos[3 * i + k] : pos[3 * i + k] - b->box.lo[k];
      if (hc - Ri > within) continue;
      double m[3] = {0, 0, 0};
      m[k] = f % 2 ? -1.0 : 1.0;
      susp_contact_gap g;
      susp_contact_plane_gap(&A, m, f % 2 ? -b->box.hi[k] : b->box.lo[k], &g);
      gmin = fmin(gmin, g.gap);
      if (g.gap < 0.0 && *bad_i < 0) {
        *bad_i = i;
        *bad_j = -1 - f;
        *bad_gap = g.gap;
      }
    }
    for (int j = i + 1; j < n; j++) {
      double d = 0.0;
      for (int k = 0; k < 3; k++)
        d += (pos[3 * j + k] - pos[3 * i + k]) * (pos[3 * j + k] - pos[3 * i + k]);
      if (sqrt(d) - Ri - susp_shape_bounding_radius(&sh[j]) > within) continue;
      susp_contact_body B;
      susp_contact_body_set(&B, &sh[j], pos + 3 * j, quat ? quat + 4 * j : NULL);
      susp_contact_gap g;
      susp_contact_body_gap(&A, &B, &g);
      gmin = fmin(gmin, g.gap);
      if (g.gap < 0.0 && *bad_i < 0) {
        *bad_i = i;
        *bad_j = j;
        *bad_gap = g.gap;
      }
    }
  }
  return gmin;
}

/* Before any work: shaped bodies (not spheres: the scene's check covers those by their radii)
 * must not overlap each other or cross a wall face of the box, by the shape gap (exit 2 naming
 * the particles' file lines). Pairs that the scene's sphere check passes can still overlap when
 * a body reaches beyond its radius (an elongated body); the periodic images are not checked
 * (a periodic box's bodies are compared in the box frame). */
static int check_shape_overlaps(susp_ctx *ctx, const backend *b, const susp_scene *scene) {
  const susp_particles *p = scene->particles;
  if (!p || p->n == 0 || b->shape == BODY_SPHERE) return SUSP_OK;
  susp_shape *sh = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)p->n, sizeof(susp_shape), &sh));
  int rc = contact_shapes(ctx, b, p, sh);
  int bi = -1, bj = 0;
  double bg = 0.0;
  if (!rc) body_gaps(b, p->n, sh, p->pos, p->quat, 0.0, &bi, &bj, &bg);
  if (!rc && bi >= 0) {
    char w1[1200], w2[1200];
    susp_scene_particle_where(scene, bi, w1, sizeof w1);
    if (bj >= 0) {
      susp_scene_particle_where(scene, bj, w2, sizeof w2);
      rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                            "%s overlaps %s: their %s shapes (gmls.body_shape) intersect, shape "
                            "gap %.6g < 0 (centre distance %.6g; the radii alone would not tell)",
                            w1, w2, sh[bi].ops->name, bg,
                            sqrt(pow(p->pos[3 * bj] - p->pos[3 * bi], 2) +
                                 pow(p->pos[3 * bj + 1] - p->pos[3 * bi + 1], 2) +
                                 pow(p->pos[3 * bj + 2] - p->pos[3 * bi + 2], 2)));
    } else if (bj == -7) {
      rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                            "%s: its %s shape (gmls.body_shape) crosses the container's wall "
                            "(gmls.container; shape gap %.6g < 0)",
                            w1, sh[bi].ops->name, bg);
    } else {
      const int f = -1 - bj;
      rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                            "%s: its %s shape (gmls.body_shape) crosses the wall %c = %g (shape "
                            "gap %.6g < 0)",
                            w1, sh[bi].ops->name, "xyz"[f / 2],
                            f % 2 ? b->box.hi[f / 2] : b->box.lo[f / 2], bg);
    }
    susp_error_hint(ctx, "move the bodies apart or turn them (qw, qx, qy, qz columns)");
  }
  for (int i = 0; i < p->n; i++)
    susp_shape_release(&sh[i]);
  susp_free(&sh);
  return rc;
}

/* The unresolved-gap report of a new configuration: the smallest body-body or body-wall gap
 * against the surface spacing h_s (docs/shapes.md, "Gaps the cloud cannot resolve"). */
static void report_gaps(backend *b, const susp_state *s) {
  if (!b->csh || s->n != b->ncs) return;
  int bi, bj;
  double bg;
  const double g = body_gaps(b, s->n, b->csh, s->pos, s->quat, b->gaps.limit, &bi, &bj, &bg);
  b->gaps.min_gap = fmin(b->gaps.min_gap, g);
  if (!(g < b->gaps.limit)) return;
  b->gaps.under++;
  if (b->gaps.warned) return;
  b->gaps.warned = 1;
  susp_log_warn(b->ctx,
                "gmls: a body-body or body-wall gap of %.4g at t = %g is below the surface "
                "spacing h_s = %.4g: the cloud cannot resolve the film between the surfaces "
                "(lubrication-scale gaps need a finer gmls.refine_spacing; warned once, the "
                "count and the smallest gap are logged at the end)",
                g, s->time, b->gaps.limit);
}

static int gmls_contact_geometry(void *data, susp_contact_geometry *geo) {
  backend *b = data;
  if (b->shape != BODY_SPHERE && b->csh) {
    geo->nshapes = b->ncs;
    geo->shapes = b->csh;
  }
  for (int f = 0; f < 6; f++)
    geo->box_wall[f] = b->box.wall[f];
  geo->box_wall_force = b->contact_on;
  if (b->box.container) { /* gmls.container: its wall pushes bodies off like the box faces */
    geo->container = b->box.container;
    memcpy(geo->container_centre, b->box.container_centre, sizeof geo->container_centre);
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
    rc = body_shape(ctx, &b, pa->radius[i], pa->quat ? pa->quat + 4 * i : NULL, &sh[i], &bodies[i],
                    0);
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
  for (int i = 0; sh && i <= nb; i++)
    susp_shape_release(&sh[i]);
  susp_shape_release(&b.container); /* a mesh container owns memory */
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
  b->contact_on = (scene->effects & SUSP_EFFECT_CONTACT) != 0;
  b->gaps.limit = b->copts.refine_h > 0.0 ? b->copts.refine_h : b->copts.h;
  b->gaps.min_gap = INFINITY;
  if (scene->particles && scene->particles->n > 0) {
    SUSP_CALL(ctx, susp_calloc(ctx, (size_t)scene->particles->n, sizeof(susp_shape), &b->csh));
    b->ncs = scene->particles->n;
    SUSP_CALL(ctx, contact_shapes(ctx, b, scene->particles, b->csh));
  }
#ifdef SUSP_HAVE_TRILINOS
  if (b->sopts.solver == GMLS_SOLVER_ITERATIVE) {
    SUSP_CALL(ctx, gmls_solver_params_from_options(opts, &b->tri.params));
    /* enriched systems: the ILU diagonal perturbed unless the case says otherwise
     * (GMLS_ENRICHED_ILU_RTHRESH) */
    if (b->sopts.enrich != GMLS_ENRICH_NONE &&
        !susp_options_is_set(opts, "gmls.solver.ilu_relative_threshold"))
      b->tri.params.ilu_rthresh = GMLS_ENRICHED_ILU_RTHRESH;
    b->tri.scaling = susp_options_choice_is(opts, "gmls.solver.scaling", "rowcol")
                         ? GMLS_SCALING_ROWCOL
                         : GMLS_SCALING_NONE;
    b->tri.partition = susp_options_choice_is(opts, "gmls.solver.partition", "coordinates")
                           ? GMLS_PARTITION_COORDINATES
                           : GMLS_PARTITION_INDEX;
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

/* Copy the cloud and the field of the last solve (write_fields reads them); with stg (the pipe's
 * pressure-gradient solve) the field is st's + alpha x stg's (the pressure without the mean
 * gradient's linear part). */
static int keep_field(backend *b, const gmls_stokes_cloud *cl, const gmls_stokes *st,
                      const gmls_stokes *stg, double alpha) {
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
  if (stg) {
    gmls_stokes_field(stg, &u, &p);
    for (size_t i = 0; i < (size_t)n; i++) {
      for (int c = 0; c < 3; c++)
        b->ulast[3 * i + c] += alpha * u[3 * i + c];
      b->plast[i] += alpha * p[i];
    }
  }
  return SUSP_OK;
}

static void kept_free(struct kept *k) {
  gmls_stokes_destroy(&k->st);
  gmls_stokes_destroy(&k->stg);
  gmls_stokes_cloud_free(k->cl);
  susp_free(&k->cl);
  susp_free(&k->pos);
  susp_free(&k->radius);
  susp_free(&k->quat);
  for (int i = 0; i < k->nsh; i++)
    susp_shape_release(&k->sh[i]);
  k->nsh = 0;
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

/* gmls.pipe_flux = zero: a unit force density along the pipe in the fluid (with a force
 * volume x 1 on each body, pipe_zero_flux: together a mean pressure gradient -1). */
static void pipe_unit_force(const double x[3], double f[3], double *divf, void *user) {
  const gmls_pipe *p = user;
  (void)x;
  f[0] = f[1] = f[2] = 0.0;
  f[p->axis] = 1.0;
  *divf = 0.0;
}

/* Least-squares c of u_axis = c (1 - r^2 / R^2), the Poiseuille profile of flux pi R^2 c / 2,
 * over the fluid points at least R from every body centre along the axis (min image): there the
 * disturbance of a body, whose net flux is carried by the Poiseuille part, has decayed like
 * exp(-4.47 z / R) (the slowest Stokes mode of a pipe). */
static int pipe_flux_fit(const backend *b, const susp_state *s, const gmls_stokes *st, double *c) {
  const gmls_stokes_cloud *cl = b->kept.cl;
  const int ax = b->pipe.axis, a1 = (ax + 1) % 3, a2 = (ax + 2) % 3;
  const double R = b->pipe.radius, L = b->dom.length[ax];
  const double *u, *p;
  gmls_stokes_field(st, &u, &p);
  double num = 0.0, den = 0.0;
  for (int i = 0; i < cl->nfluid; i++) {
    const double *x = cl->pts.x + 3 * (size_t)i;
    int clear = 1;
    for (int j = 0; j < s->n && clear; j++) {
      const double dz = fabs(fmod(x[ax] - s->pos[3 * j + ax], L));
      clear = fmin(dz, L - dz) >= R;
    }
    if (!clear) continue;
    const double y1 = x[a1] - b->box.container_centre[a1], y2 = x[a2] - b->box.container_centre[a2];
    const double phi = 1.0 - (y1 * y1 + y2 * y2) / (R * R);
    num += u[3 * (size_t)i + ax] * phi;
    den += phi * phi;
  }
  SUSP_CHECK(
      b->ctx, den > 0.0, SUSP_ERR_INPUT,
      "gmls.pipe_flux = zero: no fluid point is a pipe radius (%g) from every body along the "
      "pipe: lengthen the period (the domain along gmls.pipe_axis)",
      R);
  *c = num / den;
  return SUSP_OK;
}

/* gmls.pipe_flux = zero: solve the second system (unit mean pressure gradient, each body loaded
 * with its volume along the axis) and return alpha such that the first solve + alpha x the second
 * has zero net flux (both are periodic Stokes solutions on the same cloud: linear superposition).
 */
static int pipe_zero_flux(backend *b, const susp_state *s, double *alpha) {
  struct kept *k = &b->kept;
  for (int i = 0; i < s->n; i++) {
    memset(k->in[i].f, 0, sizeof(k->in[i].f));
    memset(k->in[i].t, 0, sizeof(k->in[i].t));
    k->in[i].f[b->pipe.axis] = susp_shape_volume(&k->sh[i]);
  }
  SUSP_CALL(b->ctx, gmls_stokes_solve(k->stg, k->in));
  double ca, cb;
  SUSP_CALL(b->ctx, pipe_flux_fit(b, s, k->st, &ca));
  SUSP_CALL(b->ctx, pipe_flux_fit(b, s, k->stg, &cb));
  SUSP_CHECK(b->ctx, cb != 0.0, SUSP_ERR_INTERNAL, "pipe flux of the pressure-gradient solve is 0");
  *alpha = -ca / cb;
  return SUSP_OK;
}

/* Build the cloud and assemble the system for the bodies of s into k (zeroed by the caller).
 * prev (gmls.rebuild = local; NULL: full rebuild): the system of the previous step, whose body
 * shapes are taken over when the radius is the same (a mesh is then not read again) and whose
 * stencils are copied where their support did not change (gmls/stokes_local_impl.h). The cloud
 * is built whole either way: the builder is deterministic (the jitter of a lattice point is a
 * function of its lattice index and gmls.cloud_seed), so it is the cloud of a full rebuild, and
 * it costs a small part of the stencils (docs/accuracy_cost_gmls_geometry.md). */
static int kept_make(backend *b, const susp_state *s, struct kept *prev, struct kept *k) {
  susp_ctx *ctx = b->ctx;
  const double t0 = susp_wtime();
  k->n = -1;
  const size_t n = (size_t)s->n;
  SUSP_CALL(ctx, susp_calloc(ctx, 3 * n + 1, sizeof(double), &k->pos));
  SUSP_CALL(ctx, susp_calloc(ctx, n + 1, sizeof(double), &k->radius));
  SUSP_CALL(ctx, susp_calloc(ctx, 4 * n + 1, sizeof(double), &k->quat));
  SUSP_CALL(ctx, susp_calloc(ctx, n + 1, sizeof(susp_shape), &k->sh));
  k->nsh = (int)n + 1;
  SUSP_CALL(ctx, susp_calloc(ctx, n + 1, sizeof(gmls_body), &k->bodies));
  SUSP_CALL(ctx, susp_calloc(ctx, n + 1, sizeof(gmls_body_input), &k->in));
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof(wall_ctx), &k->wall));
  memcpy(k->pos, s->pos, 3 * n * sizeof(double));
  memcpy(k->radius, s->radius, n * sizeof(double));
  if (s->quat) memcpy(k->quat, s->quat, 4 * n * sizeof(double));
  k->has_quat = s->quat != NULL;
  for (int i = 0; i < s->n; i++) {
    const int same = prev && prev->radius[i] == s->radius[i];
    if (same) { /* the body-frame shape does not depend on the pose: take it over */
      k->sh[i] = prev->sh[i];
      memset(&prev->sh[i], 0, sizeof(prev->sh[i])); /* now owned by k */
    }
    SUSP_CALL(ctx, body_shape(ctx, b, s->radius[i], s->quat ? s->quat + 4 * i : NULL, &k->sh[i],
                              &k->bodies[i], same));
    memcpy(k->bodies[i].centre, s->pos + 3 * i, sizeof(k->bodies[i].centre));
  }
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof(*k->cl), &k->cl));
  SUSP_CALL(ctx, gmls_stokes_cloud_build(ctx, &b->box, k->bodies, s->n, &b->copts, k->cl));
  gmls_point_map map;
  memset(&map, 0, sizeof(map));
  if (prev) {
    const int rcm = gmls_point_map_build(ctx, prev->cl, k->cl, &map);
    if (rcm) gmls_point_map_free(&map);
    SUSP_CALL(ctx, rcm);
  }
  const double t1 = susp_wtime();
  k->wall->b = b;
  k->wall->t = s->time;
  gmls_stokes_opts o = b->sopts;
  o.wall_fn = wall_velocity;
  o.user = k->wall;
  int rc = gmls_stokes_create(ctx, &k->st);
#ifdef SUSP_HAVE_TRILINOS
  if (!rc && b->tri.env) gmls_stokes_set_solver(k->st, gmls_linsolve_trilinos, &b->tri);
#endif
  if (!rc && prev) gmls_stokes_set_reuse(k->st, prev->st, &map);
  if (!rc) rc = gmls_stokes_setup(k->st, k->cl, k->bodies, s->n, &o);
  if (!rc && b->pipe_zero_flux) { /* the wall is at rest: no wall function, the force reads the
                                   * pipe */
    gmls_stokes_opts og = b->sopts;
    og.force_fn = pipe_unit_force;
    og.user = &b->pipe;
    rc = gmls_stokes_create(ctx, &k->stg);
#ifdef SUSP_HAVE_TRILINOS
    if (!rc && b->tri.env) gmls_stokes_set_solver(k->stg, gmls_linsolve_trilinos, &b->tri);
#endif
    if (!rc && prev && prev->stg) gmls_stokes_set_reuse(k->stg, prev->stg, &map);
    if (!rc) rc = gmls_stokes_setup(k->stg, k->cl, k->bodies, s->n, &og);
  }
  if (k->st) gmls_stokes_set_reuse(k->st, NULL, NULL);
  if (k->stg) gmls_stokes_set_reuse(k->stg, NULL, NULL);
  /* the rebuild's statistics (gmls_rebuild_stats; logged at the end of the run) */
  struct rebuild_stats *r = &b->rebuild;
  if (!rc) {
    gmls_stokes_info info;
    gmls_stokes_get_info(k->st, &info);
    const int local = prev != NULL;
    r->count[local]++;
    r->cloud[local] += t1 - t0;
    r->stencils[local] += info.time.stencils;
    r->assemble[local] += info.time.assemble;
    r->reused += map.reused;
    r->computed += prev ? map.computed : 0;
    r->kept += prev ? map.n_new - map.nadded : 0;
    r->added += prev ? map.nadded : 0;
    r->last_local = local;
    susp_log_debug(ctx,
                   "gmls %s rebuild: %d points (%d new), stencils %lld copied / %lld computed, "
                   "cloud %.3g s, stencils %.3g s, assembly %.3g s",
                   local ? "local" : "full", map.n_new, map.nadded, map.reused, map.computed,
                   t1 - t0, info.time.stencils, info.time.assemble);
  }
  gmls_point_map_free(&map);
  SUSP_CALL(ctx, rc);
  k->n = s->n; /* complete: usable by the next call */
  k->time = s->time;
  return SUSP_OK;
}

/* Replace the kept system by one for the bodies of s: rebuilt whole, or (gmls.rebuild = local,
 * with a previous system for as many bodies) from the previous one's still-valid stencils. */
static int kept_build(backend *b, const susp_state *s) {
  struct kept next;
  memset(&next, 0, sizeof(next));
  const int local =
      b->rebuild_local && b->kept.st && b->kept.n == s->n && b->kept.has_quat == (s->quat != NULL);
  if (!local) kept_free(&b->kept);
  const int rc = kept_make(b, s, local ? &b->kept : NULL, &next);
  kept_free(&b->kept);
  if (rc) {
    kept_free(&next);
    return rc;
  }
  b->kept = next;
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
    report_gaps(b, s);
  }
  for (int i = 0; i < s->n; i++)
    for (int c = 0; c < 3; c++) {
      k->in[i].f[c] = l->force ? l->force[3 * i + c] : 0.0;
      k->in[i].t[c] = l->torque ? l->torque[3 * i + c] : 0.0;
    }
  SUSP_CALL(ctx, gmls_stokes_solve(k->st, k->in));
  double alpha = 0.0; /* gmls.pipe_flux = zero: the weight of the pressure-gradient solve */
  if (k->stg) SUSP_CALL(ctx, pipe_zero_flux(b, s, &alpha));
  for (int i = 0; i < s->n; i++) {
    gmls_body_result r, rg;
    SUSP_CALL(ctx, gmls_stokes_body(k->st, i, &r));
    if (k->stg) {
      SUSP_CALL(ctx, gmls_stokes_body(k->stg, i, &rg));
      for (int c = 0; c < 3; c++) {
        r.v[c] += alpha * rg.v[c];
        r.w[c] += alpha * rg.w[c];
      }
      for (int c = 0; c < 5; c++)
        r.s[c] += alpha * rg.s[c];
    }
    memcpy(out->vel + 3 * i, r.v, sizeof(r.v));
    memcpy(out->omega + 3 * i, r.w, sizeof(r.w));
    /* the rigid bodies always satisfy the rigidity constraint: their stresslets are reported
     * whenever the scene asks for them */
    if (out->stresslet) body_stresslet(b, s, i, r.s, out->stresslet + 5 * i);
  }
  SUSP_CALL(ctx, keep_field(b, k->cl, k->st, k->stg, alpha));
  gmls_stokes_info info;
  gmls_stokes_get_info(k->st, &info);
  b->rebuild.precond[b->rebuild.last_local] += info.time.solver_setup;
  b->rebuild.krylov[b->rebuild.last_local] += info.time.solve;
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
    const struct rebuild_stats *r = &b->rebuild;
    for (int l = 0; l < 2; l++)
      if (r->count[l] > 0)
        susp_log_info(b->ctx,
                      "gmls %s rebuilds: %ld, seconds per rebuild (this rank): cloud %.4g, "
                      "stencils %.4g, assembly %.4g, preconditioner %.4g, Krylov %.4g%s",
                      l ? "local" : "full", r->count[l], r->cloud[l] / r->count[l],
                      r->stencils[l] / r->count[l], r->assemble[l] / r->count[l],
                      r->precond[l] / r->count[l], r->krylov[l] / r->count[l],
                      l ? "" : " (the first of a local run is full)");
    if (b->gaps.under > 0)
      susp_log_warn(b->ctx,
                    "gmls: %ld configurations had a body-body or body-wall gap below the surface "
                    "spacing h_s = %.4g; smallest gap %.4g",
                    b->gaps.under, b->gaps.limit, b->gaps.min_gap);
    for (int i = 0; i < b->ncs && b->csh; i++)
      susp_shape_release(&b->csh[i]);
    susp_free(&b->csh);
    if (r->count[1] > 0)
      susp_log_info(b->ctx,
                    "gmls local rebuilds: %.1f %% of the points kept, %.1f %% of the stencil "
                    "targets copied",
                    100.0 * (double)r->kept / (double)(r->kept + r->added),
                    100.0 * (double)r->reused / (double)(r->reused + r->computed));
#ifdef SUSP_HAVE_TRILINOS
    susp_tri_env_destroy(&b->tri.env);
#endif
    susp_free(&b->xlast);
    susp_free(&b->ulast);
    susp_free(&b->plast);
    susp_free(&b->klast);
    kept_free(&b->kept);
    susp_shape_release(&b->container); /* a mesh container owns memory */
  }
  susp_free(data);
}

/* summary.json (backend.gmls.*): the rebuilds of the run, full and local, with their seconds
 * per phase on this rank, and the gaps the cloud could not resolve (report_gaps): how many
 * configurations had a body-body or body-wall gap below the surface spacing, the smallest gap
 * seen and that spacing (docs/shapes.md, "Gaps the cloud cannot resolve"). */
static int gmls_summary(void *data, susp_summary *sm) {
  backend *b = data;
  susp_ctx *ctx = b->ctx;
  const struct rebuild_stats *r = &b->rebuild;
  static const char *const kind[2] = {"full", "local"};
  for (int l = 0; l < 2; l++) {
    char key[96];
    snprintf(key, sizeof key, "backend.gmls.rebuilds_%s", kind[l]);
    SUSP_CALL(ctx, susp_summary_set_int(sm, key, r->count[l]));
    if (r->count[l] == 0) continue;
    const double per[5] = {r->cloud[l] / r->count[l], r->stencils[l] / r->count[l],
                           r->assemble[l] / r->count[l], r->precond[l] / r->count[l],
                           r->krylov[l] / r->count[l]};
    snprintf(key, sizeof key, "backend.gmls.rebuild_%s_seconds", kind[l]);
    SUSP_CALL(ctx, susp_summary_set_numbers(sm, key, 5, per));
  }
  SUSP_CALL(ctx, susp_summary_set_string(sm, "backend.gmls.rebuild_seconds_order",
                                         "cloud, stencils, assembly, preconditioner, Krylov"));
  SUSP_CALL(ctx, susp_summary_set_number(sm, "backend.gmls.gap_limit", b->gaps.limit));
  SUSP_CALL(ctx,
            susp_summary_set_int(sm, "backend.gmls.unresolved_gap_configurations", b->gaps.under));
  if (isfinite(b->gaps.min_gap))
    SUSP_CALL(ctx, susp_summary_set_number(sm, "backend.gmls.smallest_gap", b->gaps.min_gap));
  else
    SUSP_CALL(ctx, susp_summary_set_null(sm, "backend.gmls.smallest_gap"));
  return SUSP_OK;
}

static const susp_backend_ops gmls_ops = {
    .name = "gmls",
    .description = "staggered GMLS Stokes with resolved rigid bodies (spheres, ellipsoids, "
                   "superellipsoids, capsules, tori, meshes) in a walled or periodic box, a "
                   "spherical container or a periodic pipe (seed ch. 7)",
    .supported_effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_EXTERNAL_FORCE |
                         SUSP_EFFECT_CONTACT,
    .check = gmls_check,
    .setup = gmls_setup,
    .mobility = gmls_mobility,
    .write_fields = gmls_write_fields,
    .warm_start_get = NULL,
    .warm_start_set = NULL,
    .destroy = gmls_destroy,
    .contact_geometry = gmls_contact_geometry,
    .summary = gmls_summary,
};

const susp_backend_ops *gmls_stokes_backend(void) {
  return &gmls_ops;
}
