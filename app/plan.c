/* Backend choice by accuracy and cost (plan.h). The models and their sources:
 *   [F]  FCM discretisation error, memory and cost: fcm_resolution_estimate (fcm/fcm_resolution.c,
 *        docs/validation.md "Resolution guard", docs/accuracy_cost_fcm_*.md).
 *   [X3] FCM modelling error at a gap: docs/cross_validation.md study 3 (two equal spheres
 *        squeezed together against the exact functions, the worst mode): plain FCM +0.14 /
 *        +1.7 / +9.3 / +106 / +1226 % at gaps 2 / 1 / 0.5 / 0.1 / 0.01 a; with lubrication the
 *        same above the cut-off (fcm.lubrication_cutoff, 0.8: +1.7 % at gap 1, +3 % for
 *        lambda = 0.5 just above it) and -0.25 / -0.075 / -0.010 % at 0.5 / 0.1 / 0.01 below.
 *        Used for the smallest gap to another body, an own periodic image or a wall (the wall
 *        by analogy: no sphere-wall table was measured).
 *   [X1] FCM in a force-driven periodic suspension: docs/cross_validation.md study 1 (one sphere
 *        in a periodic cube = the simple cubic array, against Zick & Homsy 1982 Table 2 and the
 *        Hasimoto / Sangani & Acrivos series): |K error| 3e-5 / 2.3e-4 / 6.4e-4 / 6.4e-4 /
 *        3.35e-3 / 2.60e-2 / 9.51e-2 / 0.237 at phi = 0.0005 / 0.0042 / 0.0141 / 0.027 / 0.064 /
 *        0.125 / 0.216 / 0.343 (0.027's measured 5.2e-4 raised to 6.4e-4 to keep the table
 *        monotone). The envelopes' missing quadrupoles, not the gaps: the array translates
 *        rigidly, so lubrication does not change it. Used for every force-driven periodic
 *        scene (the only force-driven suspension measured; a random one by analogy).
 *   [X4] FCM in a sheared force-free periodic suspension: docs/cross_validation.md study 4,
 *        the 8-sphere boxes (gaps 0.29-0.39 a, against the Richardson limit of enriched GMLS at
 *        N = 24, 32, converged to <= 0.15 % in the velocities; the larger of the two orders' RMS
 *        velocity errors): with lubrication 0.73 / 0.52 / 1.12 %, without 1.14 / 1.35 / 1.55 %
 *        at phi = 0.2 / 0.3 / 0.4 (angular velocities 1.35 / 3.8 / 2.6 % and 1.9 / 4.75 /
 *        3.3 %, stresslets 2.0 / 2.2 / 5.0 % and 7.6 / 17 / 24 %). (The 27-sphere boxes' figures
 *        used before 2026-12-18 carried compare's frame-shift error, 1.6 % at phi 0.3.)
 *        phi = 0.5: 16 spheres, a body-centred-cubic box moved by 0.07 a (gaps 0.109-0.153 a;
 *        GMLS N = 48, 56 iterative, converged to <= 0.25 %): 1.06 % with lubrication, 4.14 %
 *        without (angular velocities 1.8 / 4.0 %, stresslets 6.4 / 45.6 %). A near-lattice box
 *        (moved by 0.03 a) gave 0.60 / 1.70 %: the order lowers FCM's error, so it is not used.
 *        Measured in situ, it replaces the pair table [X3] when the smallest gap is within the
 *        study's range (>= 0.2 a); below it the larger of the two is taken. Held at the
 *        phi = 0.2 value below 0.2 (an assumption: the error is taken not to grow as the
 *        suspension thins) and extrapolated along its last segment above 0.5.
 *   [G]  GMLS drag error of a sphere against the surface resolution a / h_s,
 *        docs/accuracy_cost_gmls_stokes.md, "Boundary treatments" and the container_refined
 *        table (sphere in a spherical container, l = 0.5, a = 3 h at N = 12):
 *        m = 2: 62.5 / 38.5 / 24.8 % at a / h_s = 3 / 6 / 9; m = 3: 54.7 / 24.6 / 8.9 / 2.6 % at
 *        3 / 6 / 9 / 12; below a / h_s = 3 the l = 0.25 row (a = 1.5 h): 57.4 %.
 *   [GE] GMLS with the Stokes-singularity enrichment (gmls.enrich not none, sphere bodies):
 *        the drag error against the clearance c / h (c the smallest gap from a body to a wall,
 *        a container or another body; h the lattice spacing), the envelope of the measured
 *        errors (2026-12-18): sphere on a pipe axis (docs/gmls_domains.md, m = 3) 4.8 / 3.4 / 1.8 /
 *        0.6 / 0.8 / 0.1 % at c / h = 3 / 4 / 3.6 / 4.8 / 4.2 / 5.6; sphere in a spherical
 *        container (a/R = 0.25, m = 2, docs/accuracy_cost_gmls_stokes.md) 2.0 / 0.6 / 0.3 % at
 *        c / h = 4.5 / 6 / 7.5: 5 % up to c / h = 3, 3.4 % at 4, 2 % at 4.5, 0.6 % at 6, 0.3 %
 *        from 7.5 on (the floor). Two spheres at c / h = 0.75 .. 4 were within 0.07 .. 2.3 %
 *        after removing the box's reflection (docs/accuracy_cost_gmls_geometry.md), below the
 *        envelope's 5 %.
 *   [GC] GMLS cost and memory: measured on this machine (docs/cross_validation.md "susp plan",
 *        GMLS calibration), direct solver (UMFPACK) and m = 2 / 3.
 * Each model is piecewise linear in log10(error) against log10(x) between its points, constant
 * before the first, and after the last along the last segment (FCM's gap tables: the error
 * falls off with the gap) or constant (GMLS: the last measured value is taken as a floor, since
 * the observed orders 1.2 .. 4.3 are pre-asymptotic); capped at 1 = 100 %. */
#include "plan.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "crossval.h"
#include "neighbor.h"
#ifdef SUSP_HAVE_FCM
#include "fcm.h"
#endif

typedef struct plan_point {
  double x, err;
} plan_point;

#define PLAN_NPTS(t) ((int)(sizeof(t) / sizeof((t)[0])))

/* [X3] plain FCM against the exact two-sphere functions, x = gap / a */
static const plan_point FCM_GAP_PLAIN[] = {
    {0.01, 12.26}, {0.1, 1.06}, {0.5, 0.093}, {1.0, 0.017}, {2.0, 0.0014}};
/* [X3] FCM with lubrication below the cut-off */
static const plan_point FCM_GAP_LUB[] = {{0.01, 1.0e-4}, {0.1, 7.5e-4}, {0.5, 2.5e-3}};
/* [X3] the worst case just above the cut-off (lambda = 0.5) */
#define FCM_GAP_LUB_ABOVE 0.03
/* [X1] FCM's drag error of the simple cubic array against phi (force-driven suspensions) */
static const plan_point FCM_ARRAY[] = {{0.0005, 3.0e-5}, {0.0042, 2.3e-4}, {0.0141, 6.4e-4},
                                       {0.027, 6.4e-4},  {0.064, 3.35e-3}, {0.125, 2.60e-2},
                                       {0.216, 9.51e-2}, {0.343, 0.237}};
/* [X4] FCM's RMS velocity error in a sheared force-free suspension against phi */
/* phi 0.5: the disordered 16-sphere box (docs/cross_validation.md study 4, "phi = 0.5 with 16
 * spheres", 2026-12-18) */
static const plan_point FCM_SHEAR_LUB[] = {
    {0.2, 0.0073}, {0.3, 0.0052}, {0.4, 0.0112}, {0.5, 0.0106}};
static const plan_point FCM_SHEAR_PLAIN[] = {
    {0.2, 0.0114}, {0.3, 0.0135}, {0.4, 0.0155}, {0.5, 0.0414}};
/* [X4] the smallest gap of study 4's packings, and the fewest bodies taken as a suspension */
#define FCM_SHEAR_MIN_GAP 0.2
enum { FCM_SUSPENSION_MIN_BODIES = 8 };
/* [G] drag error against a / h_s */
static const plan_point GMLS_M2[] = {{1.5, 0.574}, {3.0, 0.625}, {6.0, 0.385}, {9.0, 0.248}};
static const plan_point GMLS_M3[] = {
    {1.5, 0.574}, {3.0, 0.547}, {6.0, 0.246}, {9.0, 0.089}, {12.0, 0.026}};
/* [GE] enriched drag error against the clearance c / h */
static const plan_point GMLS_ENRICHED[] = {
    {3.0, 0.05}, {4.0, 0.034}, {4.5, 0.02}, {6.0, 0.006}, {7.5, 0.003}};

/* log-log interpolation (plan.c header); capped at 1. hold_last: constant past the last point
 * (a measured floor, not an order to extrapolate: the GMLS tables' orders are pre-asymptotic). */
static double plan_model(const plan_point *t, int n, double x, int hold_last) {
  if (x <= t[0].x) return fmin(1.0, t[0].err);
  if (hold_last && x >= t[n - 1].x) return fmin(1.0, t[n - 1].err);
  int k = 0;
  while (k < n - 2 && x > t[k + 1].x)
    k++;
  const double f = (log10(x) - log10(t[k].x)) / (log10(t[k + 1].x) - log10(t[k].x));
  return fmin(1.0, pow(10.0, log10(t[k].err) + f * (log10(t[k + 1].err) - log10(t[k].err))));
}

/* ---- the scene ---------------------------------------------------------------------------- */

/* Smallest surface gap g of the scene (bodies, own periodic images, channel walls) and the
 * radius of the body that has it: crossval_gaps (all pairs) up to PLAN_GAP_ALL_PAIRS bodies,
 * beyond that the cell list (common/neighbor.h) over pairs closer than 2 a_max (a larger gap
 * is reported as that bound: the models are flat there). */
enum { PLAN_GAP_ALL_PAIRS = 2000 };
static int plan_min_gap(susp_ctx *ctx, const susp_scene *s, double *g, double *radius) {
  const susp_particles *p = s->particles;
  const susp_domain *dom = &s->domain;
  *g = INFINITY;
  *radius = p->n ? p->radius[0] : 1.0;
  if (p->n == 0) return SUSP_OK;
  crossval_body *b = NULL;
  if (p->n <= PLAN_GAP_ALL_PAIRS) {
    SUSP_CALL(ctx, susp_calloc(ctx, (size_t)p->n, sizeof *b, &b));
    crossval_gaps(s, b);
    for (int i = 0; i < p->n; i++)
      if (b[i].gap < *g) {
        *g = b[i].gap;
        *radius = p->radius[i];
      }
    susp_free(&b);
    return SUSP_OK;
  }
  double amax = 0.0, lmin = INFINITY;
  for (int i = 0; i < p->n; i++)
    amax = fmax(amax, p->radius[i]);
  for (int k = 0; k < 3; k++)
    if (dom->periodic[k]) lmin = fmin(lmin, dom->length[k]);
  /* the cell list sees one image only: pair cut-offs below L/2 */
  const double reach = fmax(0.0, fmin(2.0 * amax, 0.5 * lmin - 2.0 * amax - 1e-9));
  double *ext = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)p->n, sizeof(double), &ext));
  for (int i = 0; i < p->n; i++)
    ext[i] = p->radius[i] + 0.5 * reach;
  susp_neighbor *nb = NULL;
  susp_pair_list pl = {0};
  int rc = susp_neighbor_create(ctx, dom, 0.0, &nb);
  if (!rc) rc = susp_neighbor_update(nb, p->n, p->pos, ext, NULL);
  if (!rc) rc = susp_neighbor_pairs(nb, &pl);
  *g = reach;
  for (long k = 0; !rc && k < pl.npairs; k++) {
    const double gij = pl.dist[k] - p->radius[pl.i[k]] - p->radius[pl.j[k]];
    if (gij < *g) {
      *g = gij;
      *radius = fmin(p->radius[pl.i[k]], p->radius[pl.j[k]]);
    }
  }
  susp_neighbor_destroy(&nb);
  susp_free(&ext);
  SUSP_CALL(ctx, rc);
  for (int i = 0; i < p->n; i++) { /* own images and walls */
    const double a = p->radius[i];
    for (int k = 0; k < 3; k++)
      if (dom->periodic[k] && dom->length[k] - 2 * a < *g) {
        *g = dom->length[k] - 2 * a;
        *radius = a;
      }
    if (dom->kind == SUSP_DOMAIN_CHANNEL) {
      const double y = p->pos[3 * i + 1], gw = fmin(y - a, dom->length[1] - y - a);
      if (gw < *g) {
        *g = gw;
        *radius = a;
      }
    }
  }
  return SUSP_OK;
}

/* The GMLS keys that make a problem only GMLS can pose: bodies that are not spheres, or a
 * curved container. Writes what it is into why. */
static int plan_needs_gmls(const susp_options *o, char *why, size_t len) {
  why[0] = '\0';
  if (!susp_options_module(o, "gmls.body_shape")) return 0; /* GMLS not built */
  if (!susp_options_choice_is(o, "gmls.body_shape", "sphere")) {
    snprintf(why, len, "%s bodies (gmls.body_shape)",
             susp_options_get_choice_word(o, "gmls.body_shape"));
    return 1;
  }
  if (!susp_options_choice_is(o, "gmls.container", "none")) {
    snprintf(why, len, "a %s container (gmls.container)",
             susp_options_get_choice_word(o, "gmls.container"));
    return 1;
  }
  return 0;
}

/* ---- GMLS --------------------------------------------------------------------------------- */

/* [GC] CPU seconds on one core per solve and bytes, direct solver, from the measured points
 * and order: power laws c (n / 1000)^e (docs/cross_validation.md, "GMLS calibration"). */
typedef struct plan_gmls_cost {
  double t1000, t_exp; /* seconds per solve at 1000 points, exponent */
  double m1000, m_exp; /* bytes at 1000 points, exponent */
} plan_gmls_cost;
/* m = 2: `susp mobility cases/gmls_sphere_shear.ini` (walled box, one sphere, direct solver) at
 * N = 12 / 16: 2538 / 5455 points, 6.75 / 14.1 s, peak RSS 344 / 792 MB (this machine, load 7,
 * 2026-12-17), with the N = 24 / 32 rows of docs/accuracy_cost_gmls_stokes.md (16609 points,
 * 101 s; about 37000 points, 681 s, 9.4 GB); least-squares fits in log-log: within 1.4x of
 * every point. m = 3: the same case at N = 12 / 16: 11.3 / 26.5 s, 528 / 1275 MB (1.7-1.9x
 * the time and 1.55x the memory of m = 2, exponents taken from m = 2). Those times are wall
 * seconds at a load of 7 on 2 cores; the prefactors are CPU seconds (the FCM model's footing,
 * fcm_resolution.c): `susp mobility cases/gmls_sphere_shear.ini` (m = 3, N = 12) re-measured
 * 2026-12-18 at a load of 13: 3.64 / 3.46 s CPU (getrusage) against 9.35 s of the wall fit,
 * so both prefactors times 3.55 / 9.35 (the m = 3 / m = 2 ratio 1.8 kept). */
static const plan_gmls_cost GMLS_COST_M2 = {0.38, 1.73, 1.03e8, 1.245};
static const plan_gmls_cost GMLS_COST_M3 = {0.68, 1.73, 1.6e8, 1.245};

/* Points of the refinement shells around nb spheres whose radii sum to sa (and whose squares
 * sum to sa2): the spacing grows linearly from hs at a surface to h at distance w, the
 * lattice's own points there are already counted; sum_i int_0^w 4 pi (a_i + r)^2
 * (h(r)^-3 - h^-3) dr by the midpoint rule. */
static double plan_shell_points(int nb, double sa, double sa2, double h, double hs, double w) {
  if (!(hs < h) || w <= 0 || nb == 0) return 0.0;
  const int nq = 32;
  double sum = 0.0;
  for (int q = 0; q < nq; q++) {
    const double r = (q + 0.5) * w / nq, hr = hs + (h - hs) * r / w;
    sum += 4.0 * M_PI * (sa2 + 2.0 * r * sa + nb * r * r) *
           (1.0 / (hr * hr * hr) - 1.0 / (h * h * h)) * w / nq;
  }
  return sum;
}

/* The estimate at lattice spacing h, surface spacing hs and order m (everything else from the
 * options): points, memory, cost and predicted error. */
/* Smallest clearance from a body to the GMLS domain's boundary: a spherical container or pipe
 * about the domain centre, or the box faces that carry walls (walls[f], faces x-, x+, y-, ...);
 * INFINITY without any. */
static double plan_gmls_wall_clearance(const susp_scene *s, const char *container, double R,
                                       int axis, const int walls[6]) {
  const susp_particles *p = s->particles;
  const double *L = s->domain.length;
  double c = INFINITY;
  for (int i = 0; i < p->n; i++) {
    const double *x = p->pos + 3 * i, a = p->radius[i];
    double d2 = 0.0;
    for (int k = 0; k < 3; k++)
      if (strcmp(container, "sphere") == 0 || k != axis)
        d2 += (x[k] - 0.5 * L[k]) * (x[k] - 0.5 * L[k]);
    if (strcmp(container, "sphere") == 0 || strcmp(container, "pipe") == 0)
      c = fmin(c, R - sqrt(d2) - a);
    else
      for (int f = 0; f < 6; f++)
        if (walls[f]) c = fmin(c, (f % 2 ? L[f / 2] - x[f / 2] : x[f / 2]) - a);
  }
  return c;
}

static void plan_gmls_at(const susp_scene *s, const susp_options *o, double h, double hs, int m,
                         double min_gap, susp_plan_gmls_estimate *e) {
  const susp_domain *dom = &s->domain;
  const susp_particles *p = s->particles;
  const double *L = dom->length;
  e->h = h;
  e->h_surface = hs;
  e->order = m;
  double fluid = L[0] * L[1] * L[2], walls = 0.0; /* volume, wall area */
  int hasimoto = 0, wall_face[6] = {0, 0, 0, 0, 0, 0}, axis = -1;
  const char *container = susp_options_get_choice_word(o, "gmls.container");
  double R = susp_options_get_real(o, "gmls.container_radius");
  if (strcmp(container, "sphere") == 0) {
    if (R == 0.0) R = 0.5 * fmin(L[0], fmin(L[1], L[2]));
    fluid = 4.0 / 3.0 * M_PI * R * R * R;
    walls = 4.0 * M_PI * R * R;
  } else if (strcmp(container, "pipe") == 0) {
    const int ax = susp_options_get_choice(o, "gmls.pipe_axis");
    axis = ax;
    if (R == 0.0) R = 0.5 * fmin(L[(ax + 1) % 3], L[(ax + 2) % 3]);
    fluid = M_PI * R * R * L[ax];
    walls = 2.0 * M_PI * R * L[ax];
  } else {
    static const char *const faces[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
    const int all = susp_options_list_has(o, "gmls.walls", "all");
    const int from_dom = susp_options_list_has(o, "gmls.walls", "domain");
    int nwalls = 0;
    for (int f = 0; f < 6; f++)
      if (all || susp_options_list_has(o, "gmls.walls", faces[f]) ||
          (from_dom && !dom->periodic[f / 2])) {
        walls += L[(f / 2 + 1) % 3] * L[(f / 2 + 2) % 3];
        wall_face[f] = 1;
        nwalls++;
      }
    hasimoto = nwalls == 0;
  }
  double surface = 0.0, body_volume = 0.0, sa = 0.0, sa2 = 0.0;
  const double width = susp_options_get_real(o, "gmls.refine_width") > 0
                           ? susp_options_get_real(o, "gmls.refine_width")
                           : 4.0 * h;
  for (int i = 0; i < p->n; i++) {
    const double a = p->radius[i];
    body_volume += 4.0 / 3.0 * M_PI * a * a * a;
    surface += 4.0 * M_PI * a * a / (hs * hs);
    sa += a;
    sa2 += a * a;
  }
  const double shell = plan_shell_points(p->n, sa, sa2, h, hs, width);
  e->points = fmax(fluid - body_volume, 0.0) / (h * h * h) + walls / (h * h) + surface + shell;
  e->unknowns = 4.0 * e->points + 6.0 * p->n + 1.0 + 3.0 * hasimoto;
  const plan_gmls_cost *c = m >= 3 ? &GMLS_COST_M3 : &GMLS_COST_M2;
  const double x = e->points / 1000.0;
  e->memory = c->m1000 * pow(x, c->m_exp);
  const int two = strcmp(container, "pipe") == 0 &&
                  susp_options_choice_is(o, "gmls.pipe_flux", "zero"); /* two systems */
  e->seconds_per_step = (two ? 2.0 : 1.0) * c->t1000 * pow(x, c->t_exp);
  e->min_gap = min_gap;
  const double amin = susp_particles_min_radius(p, 1.0);
  e->clearance = 0.0;
  e->enriched = !susp_options_choice_is(o, "gmls.enrich", "none") &&
                susp_options_choice_is(o, "gmls.body_shape", "sphere");
  if (e->enriched) { /* [GE]: the clearance to the nearest wall, container or body */
    e->clearance = fmin(min_gap, plan_gmls_wall_clearance(s, container, R, axis, wall_face));
    e->predicted = plan_model(GMLS_ENRICHED, PLAN_NPTS(GMLS_ENRICHED), e->clearance / h, 1);
  } else {
    e->predicted = m >= 3 ? plan_model(GMLS_M3, PLAN_NPTS(GMLS_M3), amin / hs, 1)
                          : plan_model(GMLS_M2, PLAN_NPTS(GMLS_M2), amin / hs, 1);
    if (p->n > 0 && e->min_gap < hs) e->predicted = 1.0; /* a gap below the spacing */
  }
  e->available = susp_mem_available();
}

/* The case's settings: spacing, surface spacing and order. */
static void plan_gmls_case(const susp_scene *s, const susp_options *o, double *h, double *hs,
                           int *m) {
  const double sp = susp_options_get_real(o, "gmls.spacing");
  *h = sp > 0 ? sp : s->domain.length[1] / (double)susp_options_get_int(o, "gmls.points_per_side");
  const double rs = susp_options_get_real(o, "gmls.refine_spacing");
  *hs = rs > 0 && rs < *h ? rs : *h;
  *m = (int)susp_options_get_int(o, "gmls.order");
}

int susp_plan_gmls_estimate_compute(susp_ctx *ctx, const susp_scene *scene,
                                    const susp_options *opts, susp_plan_gmls_estimate *est) {
  memset(est, 0, sizeof *est);
  SUSP_CHECK(ctx, susp_options_module(opts, "gmls.spacing"), SUSP_ERR_INPUT,
             "the GMLS backend is not built in this susp");
  double h = 0, hs = 0, g = INFINITY, radius = 1.0;
  int m = 2;
  plan_gmls_case(scene, opts, &h, &hs, &m);
  SUSP_CALL(ctx, plan_min_gap(ctx, scene, &g, &radius));
  plan_gmls_at(scene, opts, h, hs, m, g, est);
  return SUSP_OK;
}

/* ---- the backends --------------------------------------------------------------------------- */

/* Whether the backend named `name` can run the scene: built, serving the domain, its effects
 * and its own checks (the registry front end's input errors, taken as the reason). */
static int plan_runnable(susp_ctx *ctx, const susp_scene *s, const susp_options *o,
                         const char *name, char *why, size_t len) {
  const susp_backend_entry *rows = NULL;
  const int nrows = susp_backend_registry(&rows);
  const susp_backend_entry *row = NULL;
  int named = 0;
  for (int r = 0; r < nrows && !row; r++)
    if (strcmp(rows[r].name, name) == 0) {
      named = 1;
      if (rows[r].domains & SUSP_DOMAIN_BIT(s->domain.kind)) row = &rows[r];
    }
  if (!named || !row) {
    snprintf(why, len, "the %s backend does not serve this domain", name);
    return 0;
  }
  if (!row->ops) {
    snprintf(why, len, "not built (%s)", row->enable_hint);
    return 0;
  }
  const int rc = susp_backend_check(ctx, row->ops(), s, o);
  if (rc) {
    snprintf(why, len, "%s", susp_error_message(ctx));
    susp_error_clear(ctx);
    return 0;
  }
  return 1;
}

#ifdef SUSP_HAVE_FCM
/* [X3] FCM's modelling error at the smallest gap g (over radius). */
static double plan_fcm_gap_error(double g, int lubrication, double cutoff) {
  if (!isfinite(g)) return 0.0;
  if (lubrication && g < cutoff) return plan_model(FCM_GAP_LUB, PLAN_NPTS(FCM_GAP_LUB), g, 0);
  const double plain = plan_model(FCM_GAP_PLAIN, PLAN_NPTS(FCM_GAP_PLAIN), g, 0);
  return lubrication && g < 1.0 ? fmax(plain, FCM_GAP_LUB_ABOVE) : plain;
}

/* FCM's modelling error of the scene (the header's [X1], [X3], [X4]): the pair table at the
 * smallest gap g, the sheared-suspension table in its place for a sheared force-free periodic
 * suspension whose gaps are within study 4's range, and the cubic array's error on top (the
 * larger) for a force-driven periodic scene. `which` names the tables used. */
static double plan_fcm_model_error(const susp_scene *s, double phi, double g, int lub,
                                   double cutoff, char *which, size_t len) {
  const double pair = plan_fcm_gap_error(g, lub, cutoff);
  const int periodic = s->domain.kind != SUSP_DOMAIN_CHANNEL;
  const int forced = (s->effects & SUSP_EFFECT_EXTERNAL_FORCE) != 0;
  const int sheared =
      s->flow.kind != SUSP_FLOW_NONE && !forced && s->particles->n >= FCM_SUSPENSION_MIN_BODIES;
  double e = pair;
  snprintf(which, len, "pair table at the smallest gap %.3g a (%s)", g,
           lub ? "with lubrication" : "no lubrication");
  if (periodic && sheared) {
    const double susp = lub ? plan_model(FCM_SHEAR_LUB, PLAN_NPTS(FCM_SHEAR_LUB), phi, 0)
                            : plan_model(FCM_SHEAR_PLAIN, PLAN_NPTS(FCM_SHEAR_PLAIN), phi, 0);
    e = g >= FCM_SHEAR_MIN_GAP ? susp : fmax(susp, pair);
    snprintf(which, len, "sheared suspension table at phi %.3g (%s)%s", phi,
             lub ? "with lubrication" : "no lubrication",
             g >= FCM_SHEAR_MIN_GAP ? "" : " or the pair table at its gap below 0.2 a");
  }
  if (periodic && forced) {
    const double array = plan_model(FCM_ARRAY, PLAN_NPTS(FCM_ARRAY), phi, 0);
    if (array > e) snprintf(which, len, "cubic-array table at phi %.3g (force-driven)", phi);
    e = fmax(e, array);
  }
  return fmin(1.0, e);
}

static int plan_fcm(susp_ctx *ctx, const susp_scene *s, const susp_options *o, double g,
                    susp_plan_backend *b, double tol) {
  fcm_params p;
  SUSP_CALL(ctx, fcm_params_from_options(ctx, o, &p));
  const int lub = (s->effects & SUSP_EFFECT_LUBRICATION) != 0;
  const double phi = susp_particles_volume(s->particles) / susp_domain_volume(&s->domain);
  char which[128];
  const double model = plan_fcm_model_error(s, phi, g, lub, p.lub_cutoff, which, sizeof which);
  /* lubrication is suggested only where its model would at least halve the error */
  char unused[128];
  const int suggest_lub =
      !lub && model > tol &&
      plan_fcm_model_error(s, phi, g, 1, p.lub_cutoff, unused, sizeof unused) <= 0.5 * model;
  const long cheb = susp_options_get_int(o, "fcm.chebyshev_points");
  fcm_resolution r;
  SUSP_CALL(ctx, fcm_resolution_estimate(ctx, &p, s, (int)cheb, &r));
  b->case_error = fmin(1.0, r.predicted + model);
  b->case_seconds = r.seconds_per_step;
  b->case_memory = r.memory;
  const double avail = susp_mem_available();
  /* candidates: points per radius (the grid rule of fcm_resolution), the case's tolerances */
  static const double ladder[] = {1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0};
  int best = -1, accurate = -1;
  double best_s = INFINITY, best_e = INFINITY;
  fcm_resolution rb;
  memset(&rb, 0, sizeof rb);
  for (int k = 0; k < PLAN_NPTS(ladder); k++) {
    fcm_params q = p;
    q.grid_spacing = 0.0;
    q.points_per_radius = ladder[k];
    fcm_resolution rk;
    SUSP_CALL(ctx, fcm_resolution_estimate(ctx, &q, s, 0, &rk));
    const double e = fmin(1.0, rk.predicted + model);
    if (avail > 0 && rk.memory > avail) continue;
    if (e <= tol && rk.seconds_per_step < best_s) {
      best = k;
      best_s = rk.seconds_per_step;
      rb = rk;
    }
    if (e < best_e - 1e-15) {
      best_e = e;
      accurate = k;
      if (best < 0) rb = rk;
    }
  }
  b->meets = best >= 0;
  const int k = best >= 0 ? best : accurate;
  if (k < 0) {
    snprintf(b->settings, sizeof b->settings, "(no grid fits in memory)");
    b->error = b->seconds = b->memory = INFINITY;
    return SUSP_OK;
  }
  if (best < 0) { /* the most accurate: recompute its figures */
    fcm_params q = p;
    q.grid_spacing = 0.0;
    q.points_per_radius = ladder[k];
    SUSP_CALL(ctx, fcm_resolution_estimate(ctx, &q, s, 0, &rb));
  }
  b->error = fmin(1.0, rb.predicted + model);
  b->seconds = rb.seconds_per_step;
  b->memory = rb.memory;
  snprintf(b->settings, sizeof b->settings, "fcm.points_per_radius=%g (grid %ld x %ld x %ld)%s",
           ladder[k], rb.n[0], rb.n[1], rb.n[2],
           !suggest_lub ? ""
           : (s->effects & SUSP_EFFECT_STRESSLET) != 0
               ? "; add lubrication to scene.effects"
               : "; add stresslet, lubrication to scene.effects");
  snprintf(b->detail, sizeof b->detail,
           "discretisation %.2g (V %.2g: grid %.2g, envelope %.2g, stresslet CG %.2g; Omega "
           "%.2g) + model %.2g (%s)",
           rb.predicted, rb.err[0], rb.err_grid[0], rb.err_env[0], rb.err_str[0], rb.err[1], model,
           which);
  return SUSP_OK;
}
#endif

static void plan_gmls(const susp_scene *s, const susp_options *o, double min_gap,
                      susp_plan_backend *b, double tol) {
  double h = 0, hs = 0;
  int m = 2;
  plan_gmls_case(s, o, &h, &hs, &m);
  susp_plan_gmls_estimate e;
  plan_gmls_at(s, o, h, hs, m, min_gap, &e);
  b->case_error = e.predicted;
  b->case_seconds = e.seconds_per_step;
  b->case_memory = e.memory;
  /* candidates: N points across H_y (the lattice) x surface refinement h / r, order 3 (the
   * converging treatment, [G]) */
  static const int sides[] = {8, 12, 16, 24, 32, 48, 64};
  static const int refine[] = {1, 2, 3, 4};
  double best_s = INFINITY, best_e = INFINITY;
  susp_plan_gmls_estimate best, accurate;
  int nbest = 0, nacc = 0, rb = 1, ra = 1, sb = 0, sa = 0;
  memset(&best, 0, sizeof best);
  memset(&accurate, 0, sizeof accurate);
  for (int i = 0; i < PLAN_NPTS(sides); i++)
    for (int j = 0; j < PLAN_NPTS(refine); j++) {
      const double hi = s->domain.length[1] / sides[i];
      susp_plan_gmls_estimate c;
      plan_gmls_at(s, o, hi, hi / refine[j], 3, min_gap, &c);
      if (c.available > 0 && c.memory > c.available) continue;
      if (c.predicted <= tol && c.seconds_per_step < best_s) {
        best = c;
        best_s = c.seconds_per_step;
        nbest = 1;
        sb = sides[i];
        rb = refine[j];
      }
      if (c.predicted < best_e - 1e-15 ||
          (fabs(c.predicted - best_e) <= 1e-15 && c.seconds_per_step < accurate.seconds_per_step)) {
        accurate = c;
        best_e = c.predicted;
        nacc = 1;
        sa = sides[i];
        ra = refine[j];
      }
    }
  b->meets = nbest;
  const susp_plan_gmls_estimate *c = nbest ? &best : &accurate;
  const int side = nbest ? sb : sa, r = nbest ? rb : ra;
  if (!nbest && !nacc) {
    snprintf(b->settings, sizeof b->settings, "(no cloud fits in memory)");
    b->error = b->seconds = b->memory = INFINITY;
    return;
  }
  b->error = c->predicted;
  b->seconds = c->seconds_per_step;
  b->memory = c->memory;
  if (r > 1)
    snprintf(b->settings, sizeof b->settings,
             "gmls.order=3 gmls.points_per_side=%d gmls.refine_spacing=%.4g (about %.3g points)",
             side, c->h / r, c->points);
  else
    snprintf(b->settings, sizeof b->settings,
             "gmls.order=3 gmls.points_per_side=%d (about %.3g points)", side, c->points);
  if (c->enriched)
    snprintf(b->detail, sizeof b->detail,
             "enriched drag error (gmls.enrich) at a clearance of %.3g spacings h (the [GE] "
             "table); at the case's settings %.3g points, h = %.3g",
             c->clearance / c->h, e.points, e.h);
  else
    snprintf(b->detail, sizeof b->detail,
             "drag error of a sphere at a / h_surface = %.3g (m = 3)%s; at the case's settings "
             "%.3g points, a / h_surface = %.3g (m = %d)",
             susp_particles_min_radius(s->particles, 1.0) / c->h_surface,
             c->min_gap < c->h_surface ? ", the smallest gap is below the spacing" : "", e.points,
             susp_particles_min_radius(s->particles, 1.0) / hs, m);
}

int susp_plan_make(susp_ctx *ctx, const susp_scene *s, const susp_options *o, susp_plan *plan) {
  memset(plan, 0, sizeof *plan);
  plan->choice = -1;
  plan->tolerance = s->tolerance > 0 ? s->tolerance : 1e-2;
  plan->n = s->particles->n;
  plan->phi = susp_particles_volume(s->particles) / susp_domain_volume(&s->domain);
  double g = INFINITY, radius = 1.0;
  SUSP_CALL(ctx, plan_min_gap(ctx, s, &g, &radius));
  plan->min_gap_over_radius = g / radius;
  char needs[128];
  plan->needs_gmls = plan_needs_gmls(o, needs, sizeof needs);
  static const char *const names[SUSP_PLAN_MAX_BACKENDS] = {"fcm", "gmls"};
  plan->nbackends = SUSP_PLAN_MAX_BACKENDS;
  for (int k = 0; k < SUSP_PLAN_MAX_BACKENDS; k++) {
    susp_plan_backend *b = &plan->b[k];
    snprintf(b->name, sizeof b->name, "%s", names[k]);
    b->runnable = plan_runnable(ctx, s, o, names[k], b->why_not, sizeof b->why_not);
    if (k == 0 && b->runnable && plan->needs_gmls) {
      b->runnable = 0;
      snprintf(b->why_not, sizeof b->why_not,
               "FCM models spheres in a box or channel only: "
               "the case has %s",
               needs);
    }
    if (!b->runnable) continue;
#ifdef SUSP_HAVE_FCM
    if (k == 0) SUSP_CALL(ctx, plan_fcm(ctx, s, o, plan->min_gap_over_radius, b, plan->tolerance));
#endif
    if (k == 1) plan_gmls(s, o, g, b, plan->tolerance);
  }
  /* the choice: the only runnable one; else the cheapest meeting the tolerance; else the most
   * accurate */
  const susp_plan_backend *F = &plan->b[0], *G = &plan->b[1];
  const char *where = s->domain.kind == SUSP_DOMAIN_CHANNEL ? "channel" : "periodic box";
  if (plan->needs_gmls && G->runnable) {
    plan->choice = 1;
    snprintf(plan->reason, sizeof plan->reason, "auto: %.60s, so GMLS (predicted error %.2g)",
             needs, G->case_error);
  } else if (F->runnable && G->runnable) {
    int pick;
    if (F->meets != G->meets)
      pick = F->meets ? 0 : 1;
    else if (F->meets)
      pick = F->seconds <= G->seconds ? 0 : 1;
    else
      pick = F->error <= G->error ? 0 : 1;
    plan->choice = pick;
    const susp_plan_backend *c = &plan->b[pick], *other = &plan->b[1 - pick];
    snprintf(plan->reason, sizeof plan->reason,
             "auto: spheres in a %s, tolerance %.2g: %s %s (%.2g, %.2g s/step) vs %s %.2g", where,
             plan->tolerance, c->name, c->meets ? "meets it" : "is closest", c->error, c->seconds,
             other->name, other->error);
  } else if (F->runnable || G->runnable) {
    plan->choice = F->runnable ? 0 : 1;
    snprintf(plan->reason, sizeof plan->reason,
             "auto: only %s can run this scene (predicted error %.2g)", plan->b[plan->choice].name,
             plan->b[plan->choice].case_error);
  } else {
    snprintf(plan->reason, sizeof plan->reason,
             "auto: neither FCM nor GMLS can run this scene, so the free-draining self backend");
  }
  return SUSP_OK;
}

void susp_plan_print(const susp_plan *p, FILE *f) {
  fprintf(f,
          "plan       tolerance %.3g (scene.tolerance) on the relative error of the particle "
          "velocities\n",
          p->tolerance);
  fprintf(f, "scene      %d particles, volume fraction %.4f, smallest gap %.3g a%s\n", p->n, p->phi,
          p->min_gap_over_radius, p->needs_gmls ? "; needs GMLS (shape or container)" : "");
  for (int k = 0; k < p->nbackends; k++) {
    const susp_plan_backend *b = &p->b[k];
    if (!b->runnable) {
      fprintf(f, "%-10s cannot run the case: %s\n", b->name, b->why_not);
      continue;
    }
    fprintf(f, "%-10s case settings: predicted error %.2g, %.3g MiB, %.3g s per step\n", b->name,
            b->case_error, b->case_memory / 1048576.0, b->case_seconds);
    fprintf(f, "%-10s %s: %s\n", "",
            b->meets ? "cheapest meeting the tolerance"
                     : "does NOT meet the tolerance; most accurate",
            b->settings);
    fprintf(f, "%-10s   predicted error %.2g, %.3g MiB, %.3g s per step\n", "", b->error,
            b->memory / 1048576.0, b->seconds);
    fprintf(f, "%-10s   %s\n", "", b->detail);
  }
  fprintf(f, "choice     %s -- %s\n", p->choice >= 0 ? p->b[p->choice].name : "self", p->reason);
  fprintf(f, "note       seconds per step are CPU seconds on one core (wall time: about "
             "CPU / T x max(1, (load + T) / cores) for a backend that keeps T threads busy, FCM "
             "1, GMLS its OpenMP threads; scripts/bench_plan measures both); errors from the "
             "measured tables in docs/cross_validation.md \"susp plan\"\n");
}

int susp_plan_auto(susp_ctx *ctx, const susp_options *o, susp_scene *scene) {
  if (!susp_options_choice_is(o, "scene.backend", "auto")) return SUSP_OK;
  susp_plan plan;
  SUSP_CALL(ctx, susp_plan_make(ctx, scene, o, &plan));
  if (plan.choice < 0) return SUSP_OK; /* the registry's own rule: self */
  const susp_plan_backend *b = &plan.b[plan.choice];
  snprintf(scene->backend, sizeof scene->backend, "%s", b->name);
  snprintf(scene->backend_reason, sizeof scene->backend_reason, "%s", plan.reason);
  scene->predicted_error = b->case_error;
  scene->predicted_seconds = b->case_seconds;
  scene->predicted_memory = b->case_memory;
  susp_log_info(ctx, "%s", plan.reason);
  if (b->case_error > plan.tolerance)
    susp_log_warn(ctx,
                  "the %s backend's predicted error at the case's settings, %.2g, is above "
                  "scene.tolerance = %.2g: `susp plan` gives settings that meet it (%s)",
                  b->name, b->case_error, plan.tolerance, b->meets ? b->settings : "none does");
  return SUSP_OK;
}
