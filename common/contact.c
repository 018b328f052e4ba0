/* Contact forces: see contact.h for the model and seed equations.
 *
 * Stress sign convention (seed eqs. 2.1.20-2.1.21 are inconsistent across chapters): with
 * F_ij the force on j from i and r_ij = x_j - x_i, each pair counted once,
 *   sigma^C = -(1/V) sum_pairs r_ij (x) F_ij,        Pi = -(1/3) tr sigma^C.
 * A repulsive F_ij is parallel to r_ij, so sigma^C is compressive (negative trace) and Pi > 0.
 * This equals the seed's double sum -(1/2V) sum_i sum_j (r_j - r_i) F_ij when F_ij there is
 * read as the force on j from i. Wall forces are not pair dipoles and are left out of sigma^C.
 */
#include "contact.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "neighbor.h"
#include "partition.h"

/* per-particle gather row: force[3], stress dipole (xx xy xz yy yz zz), torque[3] */
enum { CONTACT_ROW = 12 };

struct susp_contact {
  susp_ctx *ctx;
  susp_domain dom;
  susp_contact_params par;
  susp_neighbor *nb;
  double *row; /* [cap][CONTACT_ROW] gather buffer, owned */
  int cap;
  susp_contact_geometry geo;   /* shapes borrowed; nshapes 0: spheres */
  int face_wall[6];            /* 1: face 2k / 2k + 1 (x_k = 0 / L_k) is a wall (channel or box) */
  int face_force[6];           /* 1: that wall pushes (wall_contact / box_wall_force) */
  int box_axis[3];             /* 1: a box wall on axis k (no minimum image across it) */
  susp_contact_body container; /* the geometry's container placed (geo.container not NULL) */
  /* shaped runs only ([shape_cap], owned): 1 for a non-sphere entry, effective radius a',
   * rho' = a' rho / a, neighbour extent (bounding radius + rho' - a'), world-frame bodies */
  int shape_cap;
  int *shaped;
  double *a_eff, *rho_eff, *ext;
  susp_contact_body *body;
};

/* The contact.* rows as a table (the defaults are read from it) and as targets. */
#define CONTACT_DEF_(key, type, def, min, max, choices, help, field)                               \
  {key, type, def, min, max, choices, 0, help},
static const susp_opt_def contact_defs[] = {
    SUSP_CONTACT_OPTIONS(CONTACT_DEF_){NULL, 0, NULL, 0, 0, NULL, 0, NULL}};
#undef CONTACT_DEF_
static const susp_opt_table contact_table = {"contact", contact_defs};
#define CONTACT_TARGET_(key, type, def, min, max, choices, help, field)                            \
  SUSP_OPT_TARGET(susp_contact_params, key, field),
static const susp_opt_target contact_targets[] = {SUSP_CONTACT_OPTIONS(CONTACT_TARGET_)};
#undef CONTACT_TARGET_
#define CONTACT_CHECK_(key, type, def, min, max, choices, help, field)                             \
  _Static_assert(SUSP_OPT_FIELD_OK(susp_contact_params, type, field),                              \
                 "the field of " key " does not have its option's type");
SUSP_CONTACT_OPTIONS(CONTACT_CHECK_)
#undef CONTACT_CHECK_
enum { CONTACT_NTARGETS = sizeof contact_targets / sizeof contact_targets[0] };

int susp_contact_option_targets(const susp_opt_target **targets) {
  *targets = contact_targets;
  return CONTACT_NTARGETS;
}

int susp_contact_params_default(susp_ctx *ctx, susp_contact_params *par) {
  *par =
      (susp_contact_params){.unit_scale = 1.0, .pair_contact = 1, .wall_contact = 1, .skin = 0.2};
  SUSP_CALL(ctx,
            susp_opt_defaults_fill(ctx, &contact_table, contact_targets, CONTACT_NTARGETS, par));
  return SUSP_OK;
}

int susp_contact_params_from_options(const susp_options *opts, susp_contact_params *par) {
  susp_ctx *ctx = susp_options_ctx(opts);
  SUSP_CALL(ctx, susp_contact_params_default(ctx, par));
  SUSP_CALL(ctx, susp_options_fill(opts, contact_targets, CONTACT_NTARGETS, par));
  return SUSP_OK;
}

int susp_contact_exponent(susp_contact_model model) {
  return model == SUSP_CONTACT_MODEL_II ? 2 : 6;
}

double susp_contact_unit_value(const susp_contact_params *par, double abar) {
  switch (par->unit) {
  case SUSP_CONTACT_UNIT_MU_ABAR:
    return 6.0 * M_PI * par->unit_scale * abar; /* eq. 2.2.1 */
  case SUSP_CONTACT_UNIT_MU_GAMMADOT_ABAR2:     /* eqs. 4.2.1, 6.2.8 */
  case SUSP_CONTACT_UNIT_SIGMA0_ABAR2:          /* eq. 3.3.1 */
    return 6.0 * M_PI * abar * abar * par->unit_scale;
  case SUSP_CONTACT_UNIT_CONSTANT:
    return par->unit_scale;
  }
  return NAN;
}

/* U F_ref q^p, q = (cut^2 - r^2)/(cut^2 - touch^2) in (0, 1] (seed eqs. 2.2.1/2.2.2). */
static double profile(const susp_contact_params *par, double f_ref, double r, double touch,
                      double cut, double abar) {
  if (!(r < cut)) return 0.0;
  const double q = (cut * cut - r * r) / (cut * cut - touch * touch);
  const double q2 = q * q;
  const double qp = par->model == SUSP_CONTACT_MODEL_II ? q2 : q2 * q2 * q2;
  return susp_contact_unit_value(par, abar) * f_ref * qp;
}

double susp_contact_pair_magnitude(const susp_contact_params *par, double r, double a_i, double a_j,
                                   double rho_i, double rho_j) {
  return profile(par, par->f_ref, r, a_i + a_j, rho_i + rho_j, 0.5 * (a_i + a_j));
}

double susp_contact_wall_magnitude(const susp_contact_params *par, double h, double a, double rho) {
  return profile(par, par->wall_f_ref, h, a, rho, a);
}

int susp_contact_create(susp_ctx *ctx, const susp_domain *dom, const susp_contact_params *par,
                        susp_contact **c) {
  SUSP_CHECK(ctx, par->model == SUSP_CONTACT_MODEL_I || par->model == SUSP_CONTACT_MODEL_II,
             SUSP_ERR_INPUT, "unknown contact model %d", (int)par->model);
  SUSP_CHECK(ctx, par->unit >= SUSP_CONTACT_UNIT_MU_ABAR && par->unit <= SUSP_CONTACT_UNIT_CONSTANT,
             SUSP_ERR_INPUT, "unknown contact force unit %d", (int)par->unit);
  SUSP_CHECK(ctx, par->f_ref >= 0.0 && isfinite(par->f_ref), SUSP_ERR_INPUT,
             "contact F_ref = %g must be finite and >= 0", par->f_ref);
  SUSP_CHECK(ctx, par->wall_f_ref >= 0.0 && isfinite(par->wall_f_ref), SUSP_ERR_INPUT,
             "wall contact F_ref = %g must be finite and >= 0", par->wall_f_ref);
  SUSP_CHECK(ctx, isfinite(par->unit_scale), SUSP_ERR_INPUT, "contact unit scale %g must be finite",
             par->unit_scale);
  susp_contact *k = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *k, &k));
  k->ctx = ctx;
  k->dom = *dom;
  k->par = *par;
  if (dom->kind == SUSP_DOMAIN_CHANNEL) { /* walls y = 0 and y = H_y */
    k->face_wall[2] = k->face_wall[3] = 1;
    k->face_force[2] = k->face_force[3] = par->wall_contact;
  }
  int rc = susp_neighbor_create(ctx, dom, par->skin, &k->nb);
  if (rc) {
    free(k);
    return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, "susp_neighbor_create");
  }
  *c = k;
  return SUSP_OK;
}

void susp_contact_destroy(susp_contact **c) {
  if (!c || !*c) return;
  susp_neighbor_destroy(&(*c)->nb);
  susp_free(&(*c)->row);
  susp_free(&(*c)->shaped);
  susp_free(&(*c)->a_eff);
  susp_free(&(*c)->rho_eff);
  susp_free(&(*c)->ext);
  susp_free(&(*c)->body);
  free(*c);
  *c = NULL;
}

/* ---- shaped bodies (contact.h) --------------------------------------------------------------- */

/* Tolerances in units of the body's bounding radius: landing |phi| below LAND_TOL (round-off of
 * the signed distances ~1e-16 times the coordinates, which are O(L) ~ 10 radii), gradient steps
 * of GRAD_STEP (central differences: truncation 1e-12, round-off 1e-16 / 1e-6 = 1e-10
 * relative), Hessian steps of HESS_STEP (error of the minimiser ~ HESS_STEP^2 ~ 1e-8 radii; the
 * gap is stationary there, so its error is second order), Newton stops when a step is below
 * STEP_TOL. */
static const double LAND_TOL = 1e-13, GRAD_STEP = 1e-6, HESS_STEP = 1e-4, STEP_TOL = 1e-10;
enum { LAND_MAX = 40, NEWTON_MAX = 60, HALVINGS = 40 };

void susp_contact_body_set(susp_contact_body *b, const susp_shape *shape, const double centre[3],
                           const double *q) {
  b->shape = shape;
  for (int k = 0; k < 3; k++)
    b->centre[k] = centre[k];
  if (!q) {
    const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    memcpy(b->rot, I, sizeof I);
    return;
  }
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                       2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                       2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
  memcpy(b->rot, R, sizeof R);
}

double susp_contact_body_sdf(const susp_contact_body *b, const double x[3]) {
  const double d[3] = {x[0] - b->centre[0], x[1] - b->centre[1], x[2] - b->centre[2]};
  double y[3]; /* R^T d */
  for (int k = 0; k < 3; k++)
    y[k] = b->rot[k] * d[0] + b->rot[3 + k] * d[1] + b->rot[6 + k] * d[2];
  return susp_shape_signed_distance(b->shape, y);
}

static double body_size(const susp_contact_body *b) {
  const double r = susp_shape_bounding_radius(b->shape);
  return r > 0.0 && isfinite(r) ? r : 1.0;
}

/* grad phi by central differences (step GRAD_STEP x size). */
static void body_grad(const susp_contact_body *b, const double x[3], double size, double g[3]) {
  const double hs = GRAD_STEP * size;
  for (int k = 0; k < 3; k++) {
    double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
    xp[k] += hs;
    xm[k] -= hs;
    g[k] = (susp_contact_body_sdf(b, xp) - susp_contact_body_sdf(b, xm)) / (2.0 * hs);
  }
}

/* Move x onto the surface: x -= phi grad phi / |grad phi|^2 (one step for an exact signed
 * distance: the closest point), until |phi| <= LAND_TOL size. */
static void body_land(const susp_contact_body *b, double size, double x[3]) {
  for (int it = 0; it < LAND_MAX; it++) {
    const double phi = susp_contact_body_sdf(b, x);
    if (fabs(phi) <= LAND_TOL * size) return;
    double g[3];
    body_grad(b, x, size, g);
    const double gg = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    if (!(gg > 0.0)) return;
    for (int k = 0; k < 3; k++)
      x[k] -= phi * g[k] / gg;
  }
}

/* What is minimised over A's surface: phi of body B, or the height over a plane. */
typedef struct surface_obj {
  const susp_contact_body *other; /* NULL: the plane */
  double m[3], off;
  double sign; /* other: +1 a body (phi_B), -1 a container (-phi_C, the distance to its wall) */
} surface_obj;

static double obj_value(const surface_obj *o, const double x[3]) {
  if (o->other) return o->sign * susp_contact_body_sdf(o->other, x);
  return x[0] * o->m[0] + x[1] * o->m[1] + x[2] * o->m[2] - o->off;
}

/* f at the landed point a + s e1 + t e2 (landed point into y). */
static double obj_at(const susp_contact_body *A, double size, const surface_obj *o,
                     const double a[3], const double e1[3], const double e2[3], double s, double t,
                     double y[3]) {
  for (int k = 0; k < 3; k++)
    y[k] = a[k] + s * e1[k] + t * e2[k];
  body_land(A, size, y);
  return obj_value(o, y);
}

static void cross3(const double u[3], const double v[3], double w[3]) {
  w[0] = u[1] * v[2] - u[2] * v[1];
  w[1] = u[2] * v[0] - u[0] * v[2];
  w[2] = u[0] * v[1] - u[1] * v[0];
}

static double norm3(const double u[3]) {
  return sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
}

/* Minimise f over A's surface from the landed seed a (in/out): damped Newton in the tangent
 * plane at the current point (coordinates s, t along e1, e2; f(s, t) = f(land(a + s e1 + t e2))),
 * gradient and Hessian by central differences of step HESS_STEP x size; a Hessian that is not
 * positive definite gives a gradient step of 0.1 size; steps capped at size / 2 and halved until
 * f does not increase. Stops when the step is below STEP_TOL size, or f < 0 for a body
 * (overlap found: the sign is all that is needed). Returns f at a. */
static double surface_min(const susp_contact_body *A, const surface_obj *o, double a[3],
                          int *iterations) {
  const double size = body_size(A), hd = HESS_STEP * size;
  body_land(A, size, a);
  double f = obj_value(o, a);
  int it = 0;
  for (; it < NEWTON_MAX; it++) {
    if (o->other && f < 0.0) break;
    double n[3], e1[3], e2[3], y[3];
    body_grad(A, a, size, n);
    const double nn = norm3(n);
    if (!(nn > 0.0)) break;
    for (int k = 0; k < 3; k++)
      n[k] /= nn;
    /* e1: n x the axis least aligned with n */
    int kmin = 0;
    for (int k = 1; k < 3; k++)
      if (fabs(n[k]) < fabs(n[kmin])) kmin = k;
    double ax[3] = {0, 0, 0};
    ax[kmin] = 1.0;
    cross3(n, ax, e1);
    const double n1 = norm3(e1);
    for (int k = 0; k < 3; k++)
      e1[k] /= n1;
    cross3(n, e1, e2);
    /* 3 x 3 stencil of f (f00 = f at a itself) */
    double F[3][3];
    for (int p = 0; p < 3; p++)
      for (int q = 0; q < 3; q++)
        F[p][q] =
            (p == 1 && q == 1) ? f : obj_at(A, size, o, a, e1, e2, (p - 1) * hd, (q - 1) * hd, y);
    const double g1 = (F[2][1] - F[0][1]) / (2 * hd), g2 = (F[1][2] - F[1][0]) / (2 * hd);
    const double h11 = (F[2][1] - 2 * f + F[0][1]) / (hd * hd);
    const double h22 = (F[1][2] - 2 * f + F[1][0]) / (hd * hd);
    const double h12 = (F[2][2] - F[2][0] - F[0][2] + F[0][0]) / (4 * hd * hd);
    const double det = h11 * h22 - h12 * h12, gn = sqrt(g1 * g1 + g2 * g2);
    double s, t;
    if (h11 > 0.0 && det > 0.0) { /* Newton: H (s, t) = -g */
      s = -(h22 * g1 - h12 * g2) / det;
      t = -(h11 * g2 - h12 * g1) / det;
    } else if (gn > 0.0) {
      s = -0.1 * size * g1 / gn;
      t = -0.1 * size * g2 / gn;
    } else {
      break;
    }
    const double len = sqrt(s * s + t * t);
    if (len > 0.5 * size) {
      s *= 0.5 * size / len;
      t *= 0.5 * size / len;
    }
    int accepted = 0;
    double step = 1.0;
    for (int h = 0; h < HALVINGS && step * len > STEP_TOL * size; h++, step *= 0.5) {
      const double fy = obj_at(A, size, o, a, e1, e2, step * s, step * t, y);
      if (fy <= f) {
        accepted = 1;
        memcpy(a, y, 3 * sizeof(double));
        f = fy;
        break;
      }
    }
    if (!accepted || step * len <= STEP_TOL * size) {
      it++;
      break;
    }
  }
  if (iterations) *iterations = it;
  return f;
}

void susp_contact_body_gap(const susp_contact_body *A, const susp_contact_body *B,
                           susp_contact_gap *g) {
  surface_obj o = {B, {0, 0, 0}, 0.0, 1.0};
  double a[3] = {B->centre[0], B->centre[1], B->centre[2]}; /* seed: A's point nearest B's centre */
  g->gap = surface_min(A, &o, a, &g->iterations);
  double gr[3];
  body_grad(B, a, body_size(B), gr);
  const double gn = norm3(gr);
  for (int k = 0; k < 3; k++) {
    g->pa[k] = g->pb[k] = a[k];
    g->normal[k] = gn > 0.0 ? -gr[k] / gn : 0.0;
  }
  if (g->gap > 0.0) body_land(B, body_size(B), g->pb);
}

void susp_contact_plane_gap(const susp_contact_body *A, const double m[3], double off,
                            susp_contact_gap *g) {
  surface_obj o = {NULL, {m[0], m[1], m[2]}, off, 0.0};
  const double size = body_size(A);
  double a[3]; /* seed: far behind the centre towards the plane, landed on A */
  for (int k = 0; k < 3; k++)
    a[k] = A->centre[k] - 2.0 * size * m[k];
  g->gap = surface_min(A, &o, a, &g->iterations);
  for (int k = 0; k < 3; k++) {
    g->pa[k] = a[k];
    g->pb[k] = a[k] - g->gap * m[k];
    g->normal[k] = -m[k];
  }
}

void susp_contact_container_gap(const susp_contact_body *A, const susp_contact_body *C,
                                susp_contact_gap *g) {
  surface_obj o = {C, {0, 0, 0}, 0.0, -1.0};
  const double size = body_size(A);
  double n[3], a[3]; /* seed: beyond A's centre towards C's nearest wall, landed on A */
  body_grad(C, A->centre, body_size(C), n);
  const double nn = norm3(n);
  for (int k = 0; k < 3; k++)
    a[k] = A->centre[k] + 2.0 * size * (nn > 0.0 ? n[k] / nn : (k == 0));
  g->gap = surface_min(A, &o, a, &g->iterations);
  double gr[3];
  body_grad(C, a, body_size(C), gr);
  const double gn = norm3(gr);
  for (int k = 0; k < 3; k++) {
    g->pa[k] = g->pb[k] = a[k];
    g->normal[k] = gn > 0.0 ? gr[k] / gn : 0.0;
  }
  body_land(C, body_size(C), g->pb);
}

double susp_contact_effective_radius(const susp_shape *s, double fallback) {
  const double v = susp_shape_volume(s);
  return v > 0.0 && isfinite(v) ? cbrt(3.0 * v / (4.0 * M_PI)) : fallback;
}

/* 1 for a shape that is not a sphere of radius a (those keep the sphere path). */
static int is_shaped(const susp_shape *s, double a) {
  return !(s->ops && strcmp(s->ops->name, "sphere") == 0 && s->param[0] == a);
}

int susp_contact_set_geometry(susp_contact *c, const susp_contact_geometry *g) {
  memset(&c->geo, 0, sizeof c->geo);
  for (int f = 0; f < 6; f++) { /* the channel's own walls stay; box faces are added */
    const int chan = c->dom.kind == SUSP_DOMAIN_CHANNEL && (f == 2 || f == 3);
    c->face_wall[f] = chan || (g && g->box_wall[f]);
    c->face_force[f] = chan ? c->par.wall_contact : (g && g->box_wall[f] && g->box_wall_force);
  }
  for (int k = 0; k < 3; k++)
    c->box_axis[k] = g && (g->box_wall[2 * k] || g->box_wall[2 * k + 1]);
  if (!g) return SUSP_OK;
  SUSP_CHECK(c->ctx, g->nshapes >= 0 && (g->nshapes == 0 || g->shapes), SUSP_ERR_INPUT,
             "contact geometry: %d shapes without an array", g->nshapes);
  c->geo = *g;
  if (g->container) susp_contact_body_set(&c->container, g->container, g->container_centre, NULL);
  susp_neighbor_invalidate(c->nb); /* the extents change */
  return SUSP_OK;
}

int susp_contact_has_shapes(const susp_contact *c) {
  return c->geo.nshapes > 0;
}

/* Fill the per-particle shape data (shaped runs): world bodies at the current positions and
 * orientations, effective radii and neighbour extents. */
static int shape_particles(susp_contact *c, const susp_particles *p) {
  SUSP_CHECK(c->ctx, c->geo.nshapes == p->n, SUSP_ERR_INPUT,
             "contact geometry holds %d shapes for %d particles", c->geo.nshapes, p->n);
  if (p->n > c->shape_cap) {
    susp_free(&c->shaped);
    susp_free(&c->a_eff);
    susp_free(&c->rho_eff);
    susp_free(&c->ext);
    susp_free(&c->body);
    c->shape_cap = 0;
    const size_t n = (size_t)p->n;
    SUSP_CALL(c->ctx, susp_calloc(c->ctx, n, sizeof(int), &c->shaped));
    SUSP_CALL(c->ctx, susp_calloc(c->ctx, n, sizeof(double), &c->a_eff));
    SUSP_CALL(c->ctx, susp_calloc(c->ctx, n, sizeof(double), &c->rho_eff));
    SUSP_CALL(c->ctx, susp_calloc(c->ctx, n, sizeof(double), &c->ext));
    SUSP_CALL(c->ctx, susp_calloc(c->ctx, n, sizeof(susp_contact_body), &c->body));
    c->shape_cap = p->n;
  }
  for (int i = 0; i < p->n; i++) {
    const susp_shape *s = &c->geo.shapes[i];
    const double a = p->radius[i];
    c->shaped[i] = is_shaped(s, a);
    susp_contact_body_set(&c->body[i], s, p->pos + 3 * i, p->quat ? p->quat + 4 * i : NULL);
    if (!c->shaped[i]) {
      c->a_eff[i] = a;
      c->rho_eff[i] = p->rho[i];
      c->ext[i] = p->rho[i];
      continue;
    }
    c->a_eff[i] = susp_contact_effective_radius(s, a);
    c->rho_eff[i] = c->a_eff[i] * p->rho[i] / a;
    c->ext[i] = susp_shape_bounding_radius(s) + (c->rho_eff[i] - c->a_eff[i]);
    SUSP_CHECK(c->ctx, isfinite(c->ext[i]) && c->ext[i] > 0.0, SUSP_ERR_INPUT,
               "particle %d: shape %s has no finite bounding radius", i, s->ops->name);
  }
  return SUSP_OK;
}

/* Radii must be positive with rho_i >= a_i, and the largest cut-off below half of each
 * periodic length (only the minimum image is searched; axes with box walls are not searched
 * across). */
static int check_particles(susp_contact *c, const susp_particles *p) {
  double max_rho = 0.0;
  for (int i = 0; i < p->n; i++) {
    SUSP_CHECK(c->ctx, p->radius[i] > 0.0 && p->rho[i] >= p->radius[i] && isfinite(p->rho[i]),
               SUSP_ERR_INPUT, "particle %d: radius %g and roughness radius %g need 0 < a <= rho",
               i, p->radius[i], p->rho[i]);
    max_rho = fmax(max_rho, p->rho[i]);
  }
  if (c->geo.nshapes) {
    SUSP_CALL(c->ctx, shape_particles(c, p));
    for (int i = 0; i < p->n; i++)
      max_rho = fmax(max_rho, c->ext[i]);
  }
  for (int k = 0; k < 3; k++)
    if (c->dom.periodic[k] && !c->box_axis[k] && p->n > 1)
      SUSP_CHECK(c->ctx, 2.0 * max_rho < 0.5 * c->dom.length[k], SUSP_ERR_INPUT,
                 "contact cut-off 2 rho = %g is not below half the period L_%c = %g", 2 * max_rho,
                 "xyz"[k], c -> dom.length[k]);
  return SUSP_OK;
}

/* Per-rank accumulation of statistics; overlap_key encodes the first offending contact:
 * i (n + WALLS) + j for a pair, j = n + f for the wall face f (2k: x_k = 0, 2k + 1: x_k = L_k)
 * or the container (f = CONTAINER_WALL). */
enum { CONTAINER_WALL = 6, WALLS = 7 };
typedef struct local_stats {
  long npairs, nwall;
  double min_gap, min_wall_gap, max_force;
  long long overlap_key;
} local_stats;

static void note_overlap(local_stats *ls, long long key) {
  if (key < ls->overlap_key) ls->overlap_key = key;
}

/* 1 when the minimum image of the pair was taken across an axis with a box wall. */
static int across_box_wall(const susp_contact *c, const susp_particles *p, int i, int j,
                           const double r[3]) {
  for (int k = 0; k < 3; k++)
    if (c->box_axis[k] &&
        fabs(p->pos[3 * j + k] - p->pos[3 * i + k] - r[k]) > 0.5 * c->dom.length[k])
      return 1;
  return 0;
}

/* Gap of the pair (i, j) computed in the order A = min(i, j), B = max(i, j), so both rows of the
 * pair get the same numbers; B's centre is A's plus the minimum image r_AB. */
static void shape_pair_gap(const susp_contact *c, int i, int j, const double r_ij[3],
                           susp_contact_gap *g) {
  const int A = i < j ? i : j, B = i < j ? j : i;
  const double sg = i < j ? 1.0 : -1.0;
  susp_contact_body bB = c->body[B];
  for (int k = 0; k < 3; k++)
    bB.centre[k] = c->body[A].centre[k] + sg * r_ij[k];
  susp_contact_body_gap(&c->body[A], &bB, g);
}

/* Shaped pair: the force law of the gap with the effective radii, along the normal at the
 * closest points, applied there (torque about the centre). */
static void shape_pair(const susp_contact *c, const susp_particles *p, int i, int j,
                       const double *r, double *row, local_stats *ls) {
  susp_contact_gap g;
  shape_pair_gap(c, i, j, r, &g);
  const double delta = g.gap;
  if (!(delta >= 0.0)) {
    note_overlap(ls, (long long)i * (p->n + WALLS) + j);
    return;
  }
  const int A = i < j ? i : j, B = i < j ? j : i;
  const double abar = 0.5 * (c->a_eff[A] + c->a_eff[B]);
  if (j > i) ls->min_gap = fmin(ls->min_gap, delta / abar);
  if (!c->par.pair_contact) return;
  const double mag =
      susp_contact_pair_magnitude(&c->par, c->a_eff[A] + c->a_eff[B] + delta, c->a_eff[A],
                                  c->a_eff[B], c->rho_eff[A], c->rho_eff[B]);
  if (mag == 0.0) return;
  /* force on B is +mag u (u from A to B), on A -mag u */
  const double sgn = i == B ? 1.0 : -1.0;
  double F[3], arm[3], tq[3];
  for (int k = 0; k < 3; k++) {
    F[k] = sgn * mag * g.normal[k];
    /* i = A: contact point pa about x_A; i = B: pb about x_B = x_A + r_AB */
    arm[k] = i == A ? g.pa[k] - c->body[A].centre[k]
                    : g.pb[k] - (c->body[A].centre[k] - r[k]); /* r = r_BA here */
    row[k] += F[k];
  }
  cross3(arm, F, tq);
  for (int k = 0; k < 3; k++)
    row[9 + k] += tq[k];
  if (j < i) return;
  ls->npairs++;
  ls->max_force = fmax(ls->max_force, mag);
  /* r_ij (x) F_ij, F_ij = -F (the force on j); its symmetric part (the antisymmetric part is
   * balanced by the contact torques) */
  const double Fj[3] = {-F[0], -F[1], -F[2]};
  const double d[6] = {
      r[0] * Fj[0], 0.5 * (r[0] * Fj[1] + r[1] * Fj[0]), 0.5 * (r[0] * Fj[2] + r[2] * Fj[0]),
      r[1] * Fj[1], 0.5 * (r[1] * Fj[2] + r[2] * Fj[1]), r[2] * Fj[2]};
  for (int q = 0; q < 6; q++)
    row[3 + q] += d[q];
}

/* Pair forces on owned particle i from its row; pairs with j > i add their dipole. */
static void pair_row(const susp_contact *c, const susp_particles *p, const susp_row_list *rl, int i,
                     double *row, local_stats *ls) {
  const long n = p->n;
  const int boxed = c->box_axis[0] || c->box_axis[1] || c->box_axis[2];
  for (long t = rl->offset[i - rl->lo]; t < rl->offset[i - rl->lo + 1]; t++) {
    const int j = rl->j[t];
    const double *r = rl->r + 3 * t, dist = rl->dist[t];
    if (boxed && across_box_wall(c, p, i, j, r)) continue;
    if (c->geo.nshapes && (c->shaped[i] || c->shaped[j])) {
      shape_pair(c, p, i, j, r, row, ls);
      continue;
    }
    const double touch = p->radius[i] + p->radius[j];
    if (dist < touch) {
      note_overlap(ls, (long long)i * (n + WALLS) + j);
      continue;
    }
    if (j > i) ls->min_gap = fmin(ls->min_gap, (dist - touch) / (0.5 * touch));
    if (!c->par.pair_contact) continue;
    const double mag = susp_contact_pair_magnitude(&c->par, dist, p->radius[i], p->radius[j],
                                                   p->rho[i], p->rho[j]);
    if (mag == 0.0) continue;
    const double s = mag / dist; /* F_ij = s r_ij acts on j; i receives -s r_ij */
    for (int k = 0; k < 3; k++)
      row[k] -= s * r[k];
    if (j < i) continue;
    ls->npairs++;
    ls->max_force = fmax(ls->max_force, mag);
    const double d[6] = {r[0] * r[0], r[0] * r[1], r[0] * r[2],
                         r[1] * r[1], r[1] * r[2], r[2] * r[2]};
    for (int q = 0; q < 6; q++)
      row[3 + q] += s * d[q]; /* r_ij (x) F_ij */
  }
}

/* The plane of face f: x . m = off with m the unit normal into the domain. */
static void face_plane(const susp_contact *c, int f, double m[3], double *off) {
  const int k = f / 2;
  m[0] = m[1] = m[2] = 0.0;
  m[k] = f % 2 ? -1.0 : 1.0;
  *off = f % 2 ? -c->dom.length[k] : 0.0;
}

/* The container wall on owned particle i (geo.container): a sphere by the container's signed
 * distance at its centre (gap -phi_C - a, exact for an exact distance function; force along
 * -grad phi_C), a shaped body by the container gap (closest points, force at its point on the
 * body, and its torque about the centre); cut-offs as for the box faces. */
static void container_row(const susp_contact *c, const susp_particles *p, int i, int shaped,
                          double *row, local_stats *ls) {
  const susp_contact_body *C = &c->container;
  const double *x = p->pos + 3 * i;
  const double phi = susp_contact_body_sdf(C, x); /* < 0 inside: -phi is the centre's distance */
  const double a = shaped ? c->a_eff[i] : p->radius[i];
  const double margin = (shaped ? c->rho_eff[i] : p->rho[i]) - a;
  const double reach = shaped ? susp_shape_bounding_radius(c->body[i].shape) : a;
  if (-phi - reach >= margin) return; /* too far from the wall */
  const long long key = (long long)i * (p->n + WALLS) + p->n + CONTAINER_WALL;
  susp_contact_gap g;
  if (shaped) {
    susp_contact_container_gap(&c->body[i], C, &g);
  } else {
    g.gap = -phi - a;
    double n[3];
    const double hs = 1e-6 * fmax(a, 1.0);
    for (int k = 0; k < 3; k++) { /* grad phi_C by central differences, as body_grad */
      double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
      xp[k] += hs;
      xm[k] -= hs;
      n[k] = (susp_contact_body_sdf(C, xp) - susp_contact_body_sdf(C, xm)) / (2 * hs);
    }
    const double nn = norm3(n);
    for (int k = 0; k < 3; k++) {
      g.normal[k] = nn > 0.0 ? n[k] / nn : 0.0;
      g.pa[k] = x[k] + a * g.normal[k];
    }
  }
  if (!(g.gap >= 0.0)) {
    note_overlap(ls, key);
    return;
  }
  if (!(g.gap < margin)) return;
  ls->min_wall_gap = fmin(ls->min_wall_gap, g.gap / a);
  if (!c->geo.box_wall_force) return;
  const double mag = susp_contact_wall_magnitude(&c->par, a + g.gap, a, a + margin);
  double F[3], arm[3], tq[3];
  for (int q = 0; q < 3; q++) {
    F[q] = -mag * g.normal[q];
    arm[q] = g.pa[q] - x[q];
    row[q] += F[q];
  }
  if (shaped) {
    cross3(arm, F, tq);
    for (int q = 0; q < 3; q++)
      row[9 + q] += tq[q];
  }
  ls->nwall++;
  ls->max_force = fmax(ls->max_force, mag);
}

/* Wall forces on owned particle i: spheres by the centre's distance h (cut-off rho_i,
 * abar = a_i), shaped bodies by the plane gap (cut-off rho' - a', applied at the closest point);
 * then the container's (container_row). */
static void wall_row(const susp_contact *c, const susp_particles *p, int i, double *row,
                     local_stats *ls) {
  const int shaped = c->geo.nshapes && c->shaped[i];
  if (c->geo.container) container_row(c, p, i, shaped, row, ls);
  for (int f = 0; f < 6; f++) {
    if (!c->face_wall[f]) continue;
    const int k = f / 2;
    const double dir = f % 2 ? -1.0 : 1.0;
    if (shaped) {
      const double x = p->pos[3 * i + k], hc = f % 2 ? c->dom.length[k] - x : x;
      const double ae = c->a_eff[i], margin = c->rho_eff[i] - ae;
      if (hc - susp_shape_bounding_radius(c->body[i].shape) >= margin) continue; /* too far */
      double m[3], off;
      face_plane(c, f, m, &off);
      susp_contact_gap g;
      susp_contact_plane_gap(&c->body[i], m, off, &g);
      if (!(g.gap >= 0.0)) {
        note_overlap(ls, (long long)i * (p->n + WALLS) + p->n + f);
        continue;
      }
      if (!(g.gap < margin)) continue;
      ls->min_wall_gap = fmin(ls->min_wall_gap, g.gap / ae);
      if (!c->face_force[f]) continue;
      const double mag = susp_contact_wall_magnitude(&c->par, ae + g.gap, ae, c->rho_eff[i]);
      double F[3], arm[3], tq[3];
      for (int q = 0; q < 3; q++) {
        F[q] = mag * m[q];
        arm[q] = g.pa[q] - c->body[i].centre[q];
        row[q] += F[q];
      }
      cross3(arm, F, tq);
      for (int q = 0; q < 3; q++)
        row[9 + q] += tq[q];
      ls->nwall++;
      ls->max_force = fmax(ls->max_force, mag);
      continue;
    }
    const double y = p->pos[3 * i + k], a = p->radius[i];
    const double h = f % 2 ? c->dom.length[k] - y : y;
    if (h < a) {
      note_overlap(ls, (long long)i * (p->n + WALLS) + p->n + f);
      continue;
    }
    if (!c->face_force[f] || !(h < p->rho[i])) continue;
    const double mag = susp_contact_wall_magnitude(&c->par, h, a, p->rho[i]);
    row[k] += dir * mag;
    ls->nwall++;
    ls->min_wall_gap = fmin(ls->min_wall_gap, (h - a) / a);
    ls->max_force = fmax(ls->max_force, mag);
  }
}

/* What helps against an overlap (issue 10 item 3: a larger F_ref makes the contact stiffer, and
 * a stiff contact needs a smaller step, so raising it fails sooner). */
static const char OVERLAP_HINT[] =
    "the step is too large for the loads and the contact stiffness: reduce time.dt (susp run "
    "halves it itself down to time.dt 2^-time.max_halvings); a softer contact (smaller "
    "contact.F_ref or wall_F_ref, or contact.model = 2) or a wider contact range "
    "(particles.rho_ratio) allows larger steps; a larger F_ref is stiffer and needs smaller ones";

/* Agree on the first overlap over all ranks; raise the same message everywhere. */
static int check_overlap(susp_contact *c, const susp_particles *p, long long key) {
  long long first = key;
  SUSP_CALL_MPI(c->ctx,
                MPI_Allreduce(&key, &first, 1, MPI_LONG_LONG, MPI_MIN, susp_ctx_comm(c->ctx)));
  if (first == LLONG_MAX) return SUSP_OK;
  const long long n2 = p->n + WALLS;
  const int i = (int)(first / n2), j = (int)(first % n2);
  const int shaped_i = c->geo.nshapes && c->shaped[i];
  if (j == p->n + CONTAINER_WALL) {
    const double depth = -susp_contact_body_sdf(&c->container, p->pos + 3 * i);
    susp_contact_gap g = {.gap = depth - p->radius[i]};
    if (shaped_i) susp_contact_container_gap(&c->body[i], &c->container, &g);
    const int rc = susp_error_raise(
        c->ctx, SUSP_ERR_OVERLAP, __FILE__, __LINE__, __func__,
        "%s %d%s%s%s crosses the container wall (gmls.container): gap %.6g (the centre %.6g "
        "inside the wall)",
        shaped_i ? "body" : "particle", i, shaped_i ? " (" : "",
        shaped_i ? c->body[i].shape->ops->name : "", shaped_i ? ")" : "", g.gap, depth);
    if (c->geo.box_wall_force)
      susp_error_hint(c->ctx, "%s", OVERLAP_HINT);
    else
      susp_error_hint(c->ctx, "nothing keeps bodies off the container: add contact to "
                              "scene.effects (it pushes off the container's wall too)");
    return rc;
  }
  if (j >= p->n) {
    const int f = j - p->n, k = f / 2;
    const double x = p->pos[3 * i + k], h = f % 2 ? c->dom.length[k] - x : x;
    const double wall = f % 2 ? c->dom.length[k] : 0.0;
    int rc;
    if (shaped_i) {
      double m[3], off;
      face_plane(c, f, m, &off);
      susp_contact_gap g;
      susp_contact_plane_gap(&c->body[i], m, off, &g);
      rc = susp_error_raise(c->ctx, SUSP_ERR_OVERLAP, __FILE__, __LINE__, __func__,
                            "body %d (%s) crosses the wall %c = %g: shape gap %.6g (centre at "
                            "distance %.6g)",
                            i, c->body[i].shape->ops->name, "xyz"[k], wall, g.gap, h);
    } else {
      rc = susp_error_raise(c->ctx, SUSP_ERR_OVERLAP, __FILE__, __LINE__, __func__,
                            "particle %d crosses the wall %c = %g: gap h - a = %.6g (a = %g)", i,
                            "xyz"[k], wall, h - p->radius[i], p->radius[i]);
    }
    if (c->face_force[f])
      susp_error_hint(c->ctx, "%s", OVERLAP_HINT);
    else if (c->dom.kind == SUSP_DOMAIN_CHANNEL && (f == 2 || f == 3))
      susp_error_hint(c->ctx, "nothing keeps particles off the walls: add wall_contact to "
                              "scene.effects");
    else
      susp_error_hint(c->ctx, "nothing keeps bodies off the box walls: add contact to "
                              "scene.effects (it pushes off the gmls.walls faces too)");
    return rc;
  }
  double d[3];
  for (int k = 0; k < 3; k++)
    d[k] = p->pos[3 * j + k] - p->pos[3 * i + k];
  susp_domain_min_image(&c->dom, d);
  const double dist = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  int rc;
  if (shaped_i || (c->geo.nshapes && c->shaped[j])) {
    susp_contact_gap g;
    shape_pair_gap(c, i, j, d, &g);
    rc = susp_error_raise(c->ctx, SUSP_ERR_OVERLAP, __FILE__, __LINE__, __func__,
                          "bodies %d (%s) and %d (%s) overlap: shape gap %.6g (centre distance "
                          "%.9g; the gap is an estimate of the depth when negative)",
                          i, c->body[i].shape->ops->name, j, c->body[j].shape->ops->name, g.gap,
                          dist);
  } else {
    rc = susp_error_raise(c->ctx, SUSP_ERR_OVERLAP, __FILE__, __LINE__, __func__,
                          "particles %d and %d overlap: gap r - a_i - a_j = %.6g (r = %.9g, "
                          "a_i = %g, a_j = %g)",
                          i, j, dist - p->radius[i] - p->radius[j], dist, p->radius[i],
                          p->radius[j]);
  }
  if (c->par.pair_contact)
    susp_error_hint(c->ctx, "%s", OVERLAP_HINT);
  else
    susp_error_hint(c->ctx, "nothing keeps particles apart: add contact to scene.effects");
  return rc;
}

/* Reduce statistics (min/max/sum of exact values: identical for any number of ranks) and sum
 * the gathered dipoles in particle order. */
static int finish_stats(susp_contact *c, const susp_particles *p, const local_stats *ls,
                        susp_contact_stats *st) {
  MPI_Comm comm = susp_ctx_comm(c->ctx);
  long cnt[2] = {ls->npairs, ls->nwall}, cnt_all[2];
  double mn[3] = {ls->min_gap, ls->min_wall_gap, -ls->max_force}, mn_all[3];
  SUSP_CALL_MPI(c->ctx, MPI_Allreduce(cnt, cnt_all, 2, MPI_LONG, MPI_SUM, comm));
  SUSP_CALL_MPI(c->ctx, MPI_Allreduce(mn, mn_all, 3, MPI_DOUBLE, MPI_MIN, comm));
  st->npairs = cnt_all[0];
  st->nwall = cnt_all[1];
  st->min_gap = mn_all[0];
  st->min_wall_gap = mn_all[1];
  st->max_force = -mn_all[2];
  double s[6] = {0};
  for (int i = 0; i < p->n; i++)
    for (int q = 0; q < 6; q++)
      s[q] += c->row[CONTACT_ROW * i + 3 + q];
  const double vinv = 1.0 / susp_domain_volume(&c->dom);
  const int map[9] = {0, 1, 2, 1, 3, 4, 2, 4, 5};
  for (int q = 0; q < 9; q++)
    st->stress[q] = -vinv * s[map[q]];                                   /* seed eq. 2.1.20 */
  st->pressure = -(st->stress[0] + st->stress[4] + st->stress[8]) / 3.0; /* seed eq. 2.1.21 */
  return SUSP_OK;
}

int susp_contact_compute_torque(susp_contact *c, const susp_particles *p, double *force,
                                double *torque, susp_contact_stats *stats) {
  susp_ctx *ctx = c->ctx;
  SUSP_CALL(ctx, check_particles(c, p));
  int rebuilt = 0;
  SUSP_CALL(ctx,
            susp_neighbor_update(c->nb, p->n, p->pos, c->geo.nshapes ? c->ext : p->rho, &rebuilt));
  if (p->n > c->cap) {
    susp_free(&c->row);
    c->cap = 0;
    SUSP_CALL(ctx, susp_calloc(ctx, (size_t)p->n * CONTACT_ROW, sizeof(double), &c->row));
    c->cap = p->n;
  }
  memset(c->row, 0, (size_t)p->n * CONTACT_ROW * sizeof(double));
  int lo, hi;
  susp_partition_local(ctx, p->n, &lo, &hi);
  susp_row_list rl;
  SUSP_CALL(ctx, susp_neighbor_rows(c->nb, lo, hi, &rl));
  local_stats ls = {0, 0, INFINITY, INFINITY, 0.0, LLONG_MAX};
  int walls = c->geo.container != NULL;
  for (int f = 0; f < 6; f++)
    walls |= c->face_wall[f];
  for (int i = lo; i < hi; i++) {
    pair_row(c, p, &rl, i, c->row + CONTACT_ROW * i, &ls);
    if (walls) wall_row(c, p, i, c->row + CONTACT_ROW * i, &ls);
  }
  SUSP_CALL(ctx, check_overlap(c, p, ls.overlap_key));
  SUSP_CALL(ctx, susp_partition_allgather(ctx, p->n, CONTACT_ROW, c->row));
  for (int i = 0; i < p->n; i++)
    for (int k = 0; k < 3; k++)
      force[3 * i + k] = c->row[CONTACT_ROW * i + k];
  if (torque)
    for (int i = 0; i < p->n; i++)
      for (int k = 0; k < 3; k++)
        torque[3 * i + k] = c->row[CONTACT_ROW * i + 9 + k];
  if (stats) {
    SUSP_CALL(ctx, finish_stats(c, p, &ls, stats));
    stats->rebuilt = rebuilt;
  }
  return SUSP_OK;
}

int susp_contact_compute(susp_contact *c, const susp_particles *p, double *force,
                         susp_contact_stats *stats) {
  return susp_contact_compute_torque(c, p, force, NULL, stats);
}
