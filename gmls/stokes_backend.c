/* The gmls backend (scene.backend = gmls): the mobility problem of free spheres in a box with
 * walls, one GMLS Stokes solve per call (the cloud is rebuilt for the current positions). Its keys
 * (gmls.spacing, gmls.walls, ...) are in the gmls option table (gmls/options.c). */
#include "gmls_stokes.h"
#include "gmls_stokes_trilinos.h"

#include <math.h>
#include <string.h>

typedef struct backend {
  susp_ctx *ctx;
  susp_flow flow;
  susp_domain dom;
  gmls_box box;
  gmls_cloud_opts copts;
  gmls_stokes_opts sopts;
#ifdef SUSP_HAVE_TRILINOS
  gmls_trilinos_solver tri; /* env created in setup when gmls.stokes_solver = iterative */
#endif
} backend;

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
  if (!box->wall[0] && !box->wall[2] && !box->wall[4])
    return susp_options_error(opts, "gmls.walls",
                              "the gmls backend needs walls in at least one direction (a triply "
                              "periodic box needs the Hasimoto frame, not implemented)");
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
  b->sopts.support_scale = susp_options_get_real(opts, "gmls.support_scale");
  b->sopts.solver = susp_options_choice_is(opts, "gmls.stokes_solver", "iterative")
                        ? GMLS_SOLVER_ITERATIVE
                        : GMLS_SOLVER_DIRECT;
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

static int gmls_setup(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                      void **data) {
  backend *b = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof(*b), &b));
  *data = b;
  b->ctx = ctx;
  b->flow = scene->flow;
  b->dom = scene->domain;
  SUSP_CALL(ctx, options_to(ctx, scene, opts, b));
#ifdef SUSP_HAVE_TRILINOS
  if (b->sopts.solver == GMLS_SOLVER_ITERATIVE) {
    SUSP_CALL(ctx, gmls_solver_params_from_options(opts, &b->tri.params));
    SUSP_CALL(ctx, susp_tri_env_create(ctx, &b->tri.env));
  }
#endif
  return SUSP_OK;
}

typedef struct wall_ctx {
  const backend *b;
  double t;
} wall_ctx;

/* The background flow of the scene on the walls (Couette, Poiseuille, linear u = A x). */
static void wall_velocity(const double x[3], double u[3], void *user) {
  const wall_ctx *w = user;
  susp_flow_velocity(&w->b->flow, &w->b->dom, w->t, x, u);
}

static int solve_once(backend *b, const susp_state *s, const susp_loads *l, susp_shape *sh,
                      gmls_body *bodies, gmls_body_input *in, susp_motion *out) {
  susp_ctx *ctx = b->ctx;
  for (int i = 0; i < s->n; i++) {
    SUSP_CALL(ctx, susp_shape_sphere(ctx, s->radius[i], &sh[i]));
    bodies[i].shape = &sh[i];
    for (int k = 0; k < 3; k++) {
      bodies[i].centre[k] = s->pos[3 * i + k];
      in[i].f[k] = l->force ? l->force[3 * i + k] : 0.0;
      in[i].t[k] = l->torque ? l->torque[3 * i + k] : 0.0;
    }
  }
  gmls_stokes_cloud cl;
  SUSP_CALL(ctx, gmls_stokes_cloud_build(ctx, &b->box, bodies, s->n, &b->copts, &cl));
  wall_ctx wc = {b, s->time};
  gmls_stokes_opts o = b->sopts;
  o.wall_fn = wall_velocity;
  o.user = &wc;
  gmls_stokes *st = NULL;
  int rc = gmls_stokes_create(ctx, &st);
#ifdef SUSP_HAVE_TRILINOS
  if (!rc && b->tri.env) gmls_stokes_set_solver(st, gmls_linsolve_trilinos, &b->tri);
#endif
  if (!rc) rc = gmls_stokes_setup(st, &cl, bodies, s->n, &o);
  if (!rc) rc = gmls_stokes_solve(st, in);
  for (int i = 0; i < s->n && !rc; i++) {
    gmls_body_result r;
    rc = gmls_stokes_body(st, i, &r);
    for (int k = 0; k < 3 && !rc; k++) {
      out->vel[3 * i + k] = r.v[k];
      out->omega[3 * i + k] = l->torque ? r.w[k] : r.w[k];
    }
  }
  if (!rc) {
    gmls_stokes_info info;
    gmls_stokes_get_info(st, &info);
    out->stats.reason = info.stats.reason;
    out->stats.iterations = info.stats.iterations;
    out->stats.residual = info.stats.residual;
    out->stats.total_iterations += info.stats.iterations;
    out->stats.solves++;
  }
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  return rc;
}

static int gmls_mobility(void *data, const susp_state *s, const susp_loads *l, susp_motion *out) {
  backend *b = data;
  susp_ctx *ctx = b->ctx;
  susp_shape *sh = NULL;
  gmls_body *bodies = NULL;
  gmls_body_input *in = NULL;
  int rc = susp_calloc(ctx, (size_t)s->n + 1, sizeof(susp_shape), &sh);
  if (!rc) rc = susp_calloc(ctx, (size_t)s->n + 1, sizeof(gmls_body), &bodies);
  if (!rc) rc = susp_calloc(ctx, (size_t)s->n + 1, sizeof(gmls_body_input), &in);
  if (!rc) rc = solve_once(b, s, l, sh, bodies, in, out);
  susp_free(&sh);
  susp_free(&bodies);
  susp_free(&in);
  return rc;
}

static void gmls_destroy(void **data) {
#ifdef SUSP_HAVE_TRILINOS
  backend *b = *data;
  if (b) susp_tri_env_destroy(&b->tri.env);
#endif
  susp_free(data);
}

static const susp_backend_ops gmls_ops = {
    .name = "gmls",
    .description = "staggered GMLS Stokes with resolved rigid spheres in a walled box (seed ch. 7)",
    .supported_effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_EXTERNAL_FORCE,
    .check = gmls_check,
    .setup = gmls_setup,
    .mobility = gmls_mobility,
    .write_fields = NULL,
    .warm_start_get = NULL,
    .warm_start_set = NULL,
    .destroy = gmls_destroy,
};

const susp_backend_ops *gmls_stokes_backend(void) {
  return &gmls_ops;
}
