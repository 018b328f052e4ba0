/* susp compare CASE [--backends B1,B2,...] [--run-set K:key=value ...] [--refine]
 *                   [--refine-factor F] [--set key=value ...] [--out DIR] [--strict]
 *
 * Cross-validation of backends (issue 14): the case's mobility problem at its initial
 * configuration (what `susp mobility` solves) is solved by every listed backend that can run
 * the scene, and, with --refine, once more by each at a refined "reference" setting. A backend
 * that cannot run the scene (not built, a domain it does not serve, an effect or shape it does
 * not support: the front end's input checks) is skipped with the reason. Per body it records
 * each run's velocity, angular velocity and stresslet (where the run has them) and, per pair
 * of runs, the per-body differences, worst and RMS, against the gap of each body to its
 * nearest neighbour or wall; compare.json goes to the output directory (output.dir or --out),
 * a short table to stdout. scripts/plot_compare.py draws difference against gap.
 *
 * What is compared (docs/cross_validation.md):
 * - difference of body i between runs A and B: d_i = |q_A,i - q_B,i| (Euclidean norm of the
 *   velocity or angular velocity; for the stresslet the Frobenius norm of the symmetric
 *   traceless tensor, S33 = -S11 - S22); rel_i = d_i / scale, scale = max over bodies of
 *   max(|q_A,i|, |q_B,i|) (so a body at rest in one run is not an infinite relative error);
 *   worst = max_i, rms = sqrt(mean_i d_i^2).
 * - velocity frame: in a triply periodic box the velocity is defined up to a uniform
 *   translation. FCM's has zero mean over the whole box (its grid fills the particles); the
 *   GMLS Hasimoto frame has zero mean over the fluid (docs/gmls_stokes.md). A GMLS run in the
 *   periodic box is shifted to FCM's frame by subtracting the whole-box mean of its own field,
 *   sum_j vol_j V_j / L^3 (the fluid part has zero mean; a rigid body contributes vol_j V_j);
 *   the shift is stored with the run. Walls fix the frame: no shift.
 * - gap of body i: min over the other bodies (minimum image) and over its own periodic images
 *   of r - a_i - a_j, and over the scene's walls (channel: y = 0, H_y) of the wall distance
 *   minus a_i; spheres of the particle radius (a GMLS ellipsoid is measured by its radius).
 *   Walls that only one run has (gmls.walls on a periodic-kind domain, gmls.container) are a
 *   different problem: the pair is marked "same_problem": false and a warning says so.
 * Refined reference settings (--refine, factor F = --refine-factor, default 1.5):
 *   fcm: grid spacing / F (fcm.points_per_radius x F, or fcm.grid_spacing / F when set),
 *        fcm.chebyshev_points x F when set, fcm.envelope_tol = 1e-12, fcm.stresslet_tol and
 *        fcm.lubrication_tol / 100;
 *   gmls: spacing / F (gmls.points_per_side x F rounded, or gmls.spacing / F when set),
 *        gmls.refine_spacing / F when set, gmls.solver.tol / 100;
 *   other backends have no resolution setting: no reference run (stated).
 * Exit codes: 2 for bad arguments or case input (file/line/key as the other commands), or
 * fewer than two runs to compare; 3 when a run fails while solving (compare.json is written
 * with the runs that worked and the failure's reason). */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "integrate.h"

enum {
  CMP_MAX_ITEMS = 8,     /* backends in --backends */
  CMP_MAX_RUNS = 16,     /* items, and their references */
  CMP_MAX_RUN_SETS = 16, /* settings of one run (--run-set and refinement) */
  CMP_SET_LEN = 256,     /* one key=value */
  CMP_NQ = 3,            /* compared quantities */
  CMP_REASON_LEN = 1024, /* why a run was skipped or failed */
  CMP_LABEL_LEN = 48,    /* run label */
  CMP_PROBLEM_LEN = 160, /* what the run solves ("periodic box", ...) */
  CMP_ARGV_MAX = 160     /* arguments passed on to susp_app_parse_args */
};

typedef enum cmp_status { CMP_RUN_OK, CMP_RUN_SKIPPED, CMP_RUN_FAILED } cmp_status;

static const char *const cmp_status_name[] = {"ok", "skipped", "failed"};

/* One solve of the comparison. */
typedef struct cmp_run {
  char label[CMP_LABEL_LEN];
  char backend[16]; /* registry name */
  int item;         /* 1-based position in --backends */
  int reference;    /* 1: the refined reference of item */
  int nsets;
  char sets[CMP_MAX_RUN_SETS][CMP_SET_LEN]; /* this run's own key=value settings */
  cmp_status status;
  int code; /* the error code of a failed run */
  char reason[CMP_REASON_LEN];
  char problem[CMP_PROBLEM_LEN];
  char effects[256];
  int shifted;           /* 1: velocities shifted to the zero whole-box mean frame */
  double frame_shift[3]; /* what was subtracted from every velocity */
  double *vel;           /* [n][3], owned */
  double *omega;         /* [n][3], owned (zero when rotation is not simulated) */
  double *stresslet;     /* [n][5] (S11, S12, S13, S22, S23), owned, or NULL */
  int has_omega;         /* the rotation effect was on */
  double setup_s, mobility_s;
  susp_solver_stats stats;
} cmp_run;

/* Per body: the gap to the nearest neighbour, own image or wall. */
typedef struct cmp_body {
  double gap;       /* surface distance (length units); INFINITY when nothing is near */
  char nearest[48]; /* "particle 3", "own image", "wall y = 0", "none" */
} cmp_body;

typedef struct cmp_args {
  int nitems;
  char items[CMP_MAX_ITEMS][16];
  int nrun_sets;
  int run_set_item[64];
  const char *run_set[64]; /* key=value for item run_set_item[k] */
  int refine;
  double refine_factor;
  susp_app_args app; /* case, --set, --out, --strict */
} cmp_args;

static const char cmp_usage[] =
    "usage: susp compare CASE [--backends B1,B2,...] [--run-set K:key=value ...] [--refine]\n"
    "                    [--refine-factor F] [--set key=value ...] [--out DIR] [--strict]\n"
    "Solve the case's mobility problem (as `susp mobility` does) with each listed backend that\n"
    "can run the scene and compare the per-body velocity, angular velocity and stresslet.\n"
    "  --backends LIST  comma-separated registry names (default fcm,gmls); a name may repeat\n"
    "                   (then the runs are labelled name#K, K its position in the list)\n"
    "  --run-set K:key=value  a setting for the K-th listed backend only (repeatable), e.g.\n"
    "                   --backends fcm,fcm --run-set 2:fcm.points_per_radius=4\n"
    "  --refine         also solve each at a refined reference setting (label NAME.ref):\n"
    "                   fcm: grid spacing / F, envelope_tol 1e-12, stresslet and lubrication\n"
    "                   tolerances / 100; gmls: spacing / F, solver tolerance / 100\n"
    "  --refine-factor F  refinement factor F in (1, 4] (default 1.5; implies --refine)\n"
    "  --set, --out, --strict, --log as for `susp run`; --set applies to every run\n"
    "A backend that cannot run the scene is skipped with the reason. Writes DIR/compare.json\n"
    "(runs, skipped runs with reasons, per body the gap to the nearest neighbour or wall, per\n"
    "pair of runs the per-body differences, worst and RMS) and prints a table; plot it with\n"
    "scripts/plot_compare.py DIR/compare.json. GMLS velocities in a periodic box are shifted\n"
    "from its zero-mean-fluid frame to FCM's zero-mean-box frame (stored as frame_shift).\n"
    "Exit 2: bad arguments or case input, or fewer than two runs; 3: a run failed while\n"
    "solving (compare.json holds the others). docs/cross_validation.md.\n";

void susp_cmd_compare_help(FILE *f) {
  fputs(cmp_usage, f);
}

/* ---- arguments -------------------------------------------------------------------------- */

static int cmp_parse_backends(susp_ctx *ctx, const char *list, cmp_args *a) {
  a->nitems = 0;
  const char *c = list;
  for (;;) {
    const char *end = strchr(c, ',');
    const size_t len = end ? (size_t)(end - c) : strlen(c);
    SUSP_CHECK(ctx, len > 0 && len < sizeof a->items[0], SUSP_ERR_INPUT,
               "--backends %s: expected comma-separated backend names", list);
    SUSP_CHECK(ctx, a->nitems < CMP_MAX_ITEMS, SUSP_ERR_INPUT, "--backends %s: at most %d backends",
               list, CMP_MAX_ITEMS);
    memcpy(a->items[a->nitems], c, len);
    a->items[a->nitems][len] = '\0';
    a->nitems++;
    if (!end) break;
    c = end + 1;
  }
  /* every name must be a registry row (built or not: a row not built is skipped with its hint) */
  const susp_backend_entry *rows = NULL;
  const int nrows = susp_backend_registry(&rows);
  for (int i = 0; i < a->nitems; i++) {
    int found = 0;
    for (int r = 0; r < nrows; r++)
      found |= strcmp(rows[r].name, a->items[i]) == 0;
    if (!found) {
      char built[128];
      susp_backend_built_names(built, sizeof built);
      return susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                              "--backends: there is no backend '%s' (built: %s)", a->items[i],
                              built);
    }
  }
  return SUSP_OK;
}

static int cmp_parse_run_set(susp_ctx *ctx, const char *arg, cmp_args *a) {
  char *end = NULL;
  const long k = strtol(arg, &end, 10);
  SUSP_CHECK(ctx, end != arg && *end == ':' && strchr(end + 1, '='), SUSP_ERR_INPUT,
             "--run-set %s: expected K:key=value (K the position in --backends)", arg);
  SUSP_CHECK(ctx, a->nrun_sets < 64, SUSP_ERR_INPUT, "too many --run-set options (64 at most)");
  SUSP_CHECK(ctx, strlen(end + 1) < CMP_SET_LEN, SUSP_ERR_INPUT, "--run-set %s: too long", arg);
  a->run_set_item[a->nrun_sets] = (int)k;
  a->run_set[a->nrun_sets++] = end + 1;
  return SUSP_OK;
}

/* Compare's own options are taken out; the rest goes to susp_app_parse_args. */
static int cmp_parse(susp_ctx *ctx, int argc, char **argv, cmp_args *a) {
  memset(a, 0, sizeof *a);
  a->refine_factor = 1.5;
  const char *backends = "fcm,gmls";
  char *rest[CMP_ARGV_MAX];
  int nrest = 0;
  rest[nrest++] = argv[0];
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    const int has_value = i + 1 < argc;
    if (strcmp(arg, "--backends") == 0) {
      SUSP_CHECK(ctx, has_value, SUSP_ERR_INPUT, "--backends needs a comma-separated list");
      backends = argv[++i];
    } else if (strcmp(arg, "--run-set") == 0) {
      SUSP_CHECK(ctx, has_value, SUSP_ERR_INPUT, "--run-set needs K:key=value");
      SUSP_CALL(ctx, cmp_parse_run_set(ctx, argv[++i], a));
    } else if (strcmp(arg, "--refine") == 0) {
      a->refine = 1;
    } else if (strcmp(arg, "--refine-factor") == 0) {
      SUSP_CHECK(ctx, has_value, SUSP_ERR_INPUT, "--refine-factor needs a number in (1, 4]");
      char *end = NULL;
      const char *v = argv[++i];
      a->refine_factor = strtod(v, &end);
      SUSP_CHECK(ctx, end != v && *end == '\0' && a->refine_factor > 1.0 && a->refine_factor <= 4.0,
                 SUSP_ERR_INPUT, "--refine-factor %s: expected a number in (1, 4]", v);
      a->refine = 1;
    } else {
      SUSP_CHECK(ctx, nrest < CMP_ARGV_MAX, SUSP_ERR_INPUT, "too many arguments");
      rest[nrest++] = argv[i];
    }
  }
  SUSP_CALL(ctx, susp_app_parse_args(ctx, nrest, rest, 0, &a->app));
  SUSP_CALL(ctx, cmp_parse_backends(ctx, backends, a));
  for (int k = 0; k < a->nrun_sets; k++)
    SUSP_CHECK(ctx, a->run_set_item[k] >= 1 && a->run_set_item[k] <= a->nitems, SUSP_ERR_INPUT,
               "--run-set %d:%s: K must be between 1 and %d (the backends listed)",
               a->run_set_item[k], a->run_set[k], a->nitems);
  return SUSP_OK;
}

/* ---- refinement rules (per backend name; a candidate for a registry hook) ---------------- */

static int cmp_add_set(susp_ctx *ctx, cmp_run *r, const char *fmt, const char *key, double v) {
  SUSP_CHECK(ctx, r->nsets < CMP_MAX_RUN_SETS, SUSP_ERR_INPUT,
             "run %s: too many settings (%d at most)", r->label, CMP_MAX_RUN_SETS);
  snprintf(r->sets[r->nsets++], CMP_SET_LEN, fmt, key, v);
  return SUSP_OK;
}

/* The reference settings of run r from the resolved options of its base run. Returns 0 and
 * *none = 1 when the backend has no resolution setting. */
static int cmp_refine_sets(susp_ctx *ctx, const susp_options *o, double f, cmp_run *r, int *none) {
  *none = 0;
  if (strcmp(r->backend, "fcm") == 0) {
    const double gs = susp_options_get_real(o, "fcm.grid_spacing");
    if (gs > 0)
      SUSP_CALL(ctx, cmp_add_set(ctx, r, "%s=%.17g", "fcm.grid_spacing", gs / f));
    else
      SUSP_CALL(ctx, cmp_add_set(ctx, r, "%s=%.17g", "fcm.points_per_radius",
                                 susp_options_get_real(o, "fcm.points_per_radius") * f));
    const long cp = susp_options_get_int(o, "fcm.chebyshev_points");
    if (cp > 0)
      SUSP_CALL(ctx, cmp_add_set(ctx, r, "%s=%.0f", "fcm.chebyshev_points", ceil(cp * f)));
    SUSP_CALL(ctx, cmp_add_set(ctx, r, "%s=%.17g", "fcm.envelope_tol",
                               fmin(susp_options_get_real(o, "fcm.envelope_tol"), 1e-12)));
    SUSP_CALL(ctx, cmp_add_set(ctx, r, "%s=%.17g", "fcm.stresslet_tol",
                               fmax(susp_options_get_real(o, "fcm.stresslet_tol") / 100, 1e-14)));
    SUSP_CALL(ctx, cmp_add_set(ctx, r, "%s=%.17g", "fcm.lubrication_tol",
                               fmax(susp_options_get_real(o, "fcm.lubrication_tol") / 100, 1e-14)));
  } else if (strcmp(r->backend, "gmls") == 0) {
    const double sp = susp_options_get_real(o, "gmls.spacing");
    if (sp > 0)
      SUSP_CALL(ctx, cmp_add_set(ctx, r, "%s=%.17g", "gmls.spacing", sp / f));
    else
      SUSP_CALL(ctx,
                cmp_add_set(ctx, r, "%s=%.0f", "gmls.points_per_side",
                            round((double)susp_options_get_int(o, "gmls.points_per_side") * f)));
    const double rs = susp_options_get_real(o, "gmls.refine_spacing");
    if (rs > 0) SUSP_CALL(ctx, cmp_add_set(ctx, r, "%s=%.17g", "gmls.refine_spacing", rs / f));
    SUSP_CALL(ctx, cmp_add_set(ctx, r, "%s=%.17g", "gmls.solver.tol",
                               fmax(susp_options_get_real(o, "gmls.solver.tol") / 100, 1e-15)));
  } else {
    *none = 1;
  }
  return SUSP_OK;
}

/* ---- what a run solves ------------------------------------------------------------------ */

/* Describe the boundary problem of a run (its boundaries, and body shapes when they are not
 * spheres of the particle radius), and whether its velocities need the frame shift. */
static void cmp_problem(const susp_scene *s, const susp_options *o, cmp_run *r, int *hasimoto) {
  *hasimoto = 0;
  const int channel = s->domain.kind == SUSP_DOMAIN_CHANNEL;
  char where[CMP_PROBLEM_LEN], shape[CMP_PROBLEM_LEN] = "";
  snprintf(where, sizeof where, "%s",
           channel ? "channel (no-slip walls at y = 0 and y = H_y, periodic in x and z)"
                   : "triply periodic box");
  const int gmls = strcmp(r->backend, "gmls") == 0;
  if (gmls && susp_options_choice_is(o, "gmls.body_shape", "ellipsoid")) {
    const double *ax = NULL;
    susp_options_get_reals(o, "gmls.body_semi_axes", &ax);
    snprintf(shape, sizeof shape, "; ellipsoids (%g, %g, %g) x radius (gmls.body_shape)", ax[0],
             ax[1], ax[2]);
  } else if (gmls && !susp_options_choice_is(o, "gmls.body_shape", "sphere")) {
    /* the frame shift (cmp_body_volume) still uses the particle sphere's volume */
    snprintf(shape, sizeof shape, "; %s bodies (gmls.body_shape)",
             susp_options_get_choice_word(o, "gmls.body_shape"));
  }
  if (gmls && susp_options_choice_is(o, "gmls.container", "pipe")) {
    snprintf(where, sizeof where, "pipe (gmls.container) of radius %g along %s",
             susp_options_get_real(o, "gmls.container_radius"),
             susp_options_get_choice_word(o, "gmls.pipe_axis"));
  } else if (gmls && !susp_options_choice_is(o, "gmls.container", "none")) {
    snprintf(where, sizeof where, "spherical container (gmls.container), radius %g",
             susp_options_get_real(o, "gmls.container_radius"));
  } else if (gmls) {
    static const char *const faces[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
    const int all = susp_options_list_has(o, "gmls.walls", "all");
    if (susp_options_list_has(o, "gmls.walls", "domain") && !all) {
      *hasimoto = !channel; /* the Hasimoto frame: zero mean fluid velocity */
    } else {
      int w = snprintf(where, sizeof where, "box with no-slip walls on");
      for (int k = 0; k < 6 && w < (int)sizeof where; k++)
        if (all || susp_options_list_has(o, "gmls.walls", faces[k]))
          w += snprintf(where + w, sizeof where - (size_t)w, " %s", faces[k]);
      if (w < (int)sizeof where) snprintf(where + w, sizeof where - (size_t)w, " (gmls.walls)");
    }
  }
  snprintf(r->problem, sizeof r->problem, "%.100s%.58s", where, shape);
}

/* Volume of body i as the run models it: a sphere, or the GMLS ellipsoid radius^3 x a b c. */
static double cmp_body_volume(const susp_scene *s, const susp_options *o, const cmp_run *r, int i) {
  const double a = s->particles->radius[i];
  double v = 4.0 / 3.0 * M_PI * a * a * a;
  if (strcmp(r->backend, "gmls") == 0 &&
      susp_options_choice_is(o, "gmls.body_shape", "ellipsoid")) {
    const double *ax = NULL;
    susp_options_get_reals(o, "gmls.body_semi_axes", &ax);
    v *= ax[0] * ax[1] * ax[2];
  }
  return v;
}

/* ---- one run ---------------------------------------------------------------------------- */

/* Record the current error as the run's reason (message and hint) and clear it. */
static void cmp_take_reason(susp_ctx *ctx, cmp_run *r, cmp_status st) {
  r->code = susp_error_code_get(ctx);
  const char *hint = susp_error_hint_get(ctx);
  snprintf(r->reason, sizeof r->reason, "%s%s%s", susp_error_message(ctx),
           hint && *hint ? "; hint: " : "", hint ? hint : "");
  r->status = st;
  susp_error_clear(ctx);
}

/* The app arguments of run r: the global ones, then its own settings, then its backend. */
static void cmp_run_args(const cmp_args *a, const cmp_run *r, char *backend_set, size_t len,
                         susp_app_args *out) {
  *out = a->app;
  for (int k = 0; k < r->nsets && out->nsets < 63; k++)
    out->sets[out->nsets++] = r->sets[k];
  snprintf(backend_set, len, "scene.backend=%s", r->backend);
  if (out->nsets < 64) out->sets[out->nsets++] = backend_set;
}

static double cmp_timer(const susp_ctx *ctx, const char *phase) {
  for (int i = 0; i < susp_timer_count(ctx); i++) {
    const susp_timer_entry e = susp_timer_get(ctx, i);
    if (strcmp(e.phase, phase) == 0) return e.seconds;
  }
  return 0.0;
}

/* Solve run r. Input problems in the run's own settings (and, with --strict, unused keys) are
 * returned (exit 2); a backend that cannot run the scene marks the run skipped; a failure while
 * solving marks it failed. keep_opts (may be NULL) receives the run's options (for --refine). */
static int cmp_solve(susp_ctx *ctx, const cmp_args *a, cmp_run *r, susp_options **keep_opts) {
  char backend_set[64];
  susp_app_args args;
  cmp_run_args(a, r, backend_set, sizeof backend_set, &args);
  susp_options *opts = NULL;
  susp_scene *scene = NULL;
  const susp_backend_entry *row = NULL;
  susp_backend *backend = NULL;
  susp_integrator *integ = NULL;
  SUSP_CALL(ctx, susp_app_load_scene(ctx, &args, &opts, &scene));
  int rc = susp_backend_select(ctx, opts, scene, &row);
  if (rc && rc == SUSP_ERR_INPUT) {
    cmp_take_reason(ctx, r, CMP_RUN_SKIPPED);
    rc = 0;
    goto done;
  }
  if (!rc) rc = susp_app_check_unused(&args, opts, row);
  if (!rc) {
    rc = susp_backend_check(ctx, row->ops(), scene, opts);
    if (rc == SUSP_ERR_INPUT) {
      cmp_take_reason(ctx, r, CMP_RUN_SKIPPED);
      rc = 0;
      goto done;
    }
  }
  if (rc) goto done;
  susp_effects_format(scene->effects, r->effects, sizeof r->effects);
  int hasimoto = 0;
  cmp_problem(scene, opts, r, &hasimoto);
  susp_timer_reset(ctx);
  int srun = susp_backend_setup(ctx, row->ops(), scene, opts, &backend);
  if (!srun) srun = susp_integrator_create(ctx, scene, backend, &integ);
  if (!srun) srun = susp_integrator_evaluate(integ);
  r->setup_s = cmp_timer(ctx, "backend.setup");
  r->mobility_s = cmp_timer(ctx, "backend.mobility");
  if (srun) {
    /* an input error found by the backend's set-up (e.g. memory) still means it cannot run it */
    cmp_take_reason(ctx, r, srun == SUSP_ERR_INPUT ? CMP_RUN_SKIPPED : CMP_RUN_FAILED);
    goto done;
  }
  const int n = scene->particles->n;
  const susp_step_report *rep = susp_integrator_report(integ);
  rc = susp_calloc(ctx, (size_t)n * 3, sizeof(double), &r->vel);
  if (!rc) rc = susp_calloc(ctx, (size_t)n * 3, sizeof(double), &r->omega);
  if (!rc && rep->stresslet) rc = susp_calloc(ctx, (size_t)n * 5, sizeof(double), &r->stresslet);
  if (rc) goto done;
  memcpy(r->vel, rep->vel, (size_t)n * 3 * sizeof(double));
  memcpy(r->omega, rep->omega, (size_t)n * 3 * sizeof(double));
  if (rep->stresslet) memcpy(r->stresslet, rep->stresslet, (size_t)n * 5 * sizeof(double));
  r->has_omega = (scene->effects & SUSP_EFFECT_ROTATION) != 0;
  r->stats = rep->stats;
  r->status = CMP_RUN_OK;
  if (hasimoto) {
    /* zero mean over the fluid -> zero mean over the box: subtract sum_j vol_j V_j / L^3 */
    const double box = scene->domain.length[0] * scene->domain.length[1] * scene->domain.length[2];
    for (int i = 0; i < n; i++) {
      const double v = cmp_body_volume(scene, opts, r, i) / box;
      for (int c = 0; c < 3; c++)
        r->frame_shift[c] += v * r->vel[3 * i + c];
    }
    for (int i = 0; i < n; i++)
      for (int c = 0; c < 3; c++)
        r->vel[3 * i + c] -= r->frame_shift[c];
    r->shifted = 1;
  }
done:
  susp_integrator_destroy(&integ);
  susp_backend_destroy(&backend);
  susp_scene_destroy(&scene);
  if (!rc && keep_opts)
    *keep_opts = opts;
  else
    susp_options_destroy(&opts);
  return rc;
}

/* ---- gaps and differences --------------------------------------------------------------- */

static void cmp_gaps(const susp_scene *s, cmp_body *b) {
  const susp_particles *p = s->particles;
  const susp_domain *dom = &s->domain;
  for (int i = 0; i < p->n; i++) {
    b[i].gap = INFINITY;
    snprintf(b[i].nearest, sizeof b[i].nearest, "none");
    for (int j = 0; j < p->n; j++) {
      if (j == i) continue;
      double d[3] = {p->pos[3 * j] - p->pos[3 * i], p->pos[3 * j + 1] - p->pos[3 * i + 1],
                     p->pos[3 * j + 2] - p->pos[3 * i + 2]};
      susp_domain_min_image(dom, d);
      const double g = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - p->radius[i] - p->radius[j];
      if (g < b[i].gap) {
        b[i].gap = g;
        snprintf(b[i].nearest, sizeof b[i].nearest, "particle %d", j + 1);
      }
    }
    for (int k = 0; k < 3; k++) /* own periodic image one period away */
      if (dom->periodic[k] && dom->length[k] - 2 * p->radius[i] < b[i].gap) {
        b[i].gap = dom->length[k] - 2 * p->radius[i];
        snprintf(b[i].nearest, sizeof b[i].nearest, "own image along %c", "xyz"[k]);
      }
    if (dom->kind == SUSP_DOMAIN_CHANNEL) {
      const double y = p->pos[3 * i + 1], a = p->radius[i];
      if (y - a < b[i].gap) {
        b[i].gap = y - a;
        snprintf(b[i].nearest, sizeof b[i].nearest, "wall y = 0");
      }
      if (dom->length[1] - y - a < b[i].gap) {
        b[i].gap = dom->length[1] - y - a;
        snprintf(b[i].nearest, sizeof b[i].nearest, "wall y = H_y");
      }
    }
  }
}

/* Norm of quantity q of body i: |v| for vectors, the Frobenius norm of the symmetric traceless
 * stresslet (S33 = -S11 - S22, off-diagonals twice). */
static double cmp_norm(int q, const double *x) {
  if (q < 2) return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  const double s33 = -x[0] - x[3];
  return sqrt(x[0] * x[0] + x[3] * x[3] + s33 * s33 +
              2 * (x[1] * x[1] + x[2] * x[2] + x[4] * x[4]));
}

static const char *const cmp_qname[CMP_NQ] = {"velocity", "angular_velocity", "stresslet"};

static const double *cmp_q(const cmp_run *r, int q) {
  return q == 0 ? r->vel : q == 1 ? (r->has_omega ? r->omega : NULL) : r->stresslet;
}

/* Summary of one quantity of a pair (filled by cmp_diff). */
typedef struct cmp_diff_summary {
  double scale, worst_abs, worst_rel, rms_abs, rms_rel;
  int worst_body;
} cmp_diff_summary;

/* Per-body differences of quantity q between runs A and B into a JSON object. */
static json_t *cmp_diff(int q, const cmp_run *A, const cmp_run *B, int n, cmp_diff_summary *sum) {
  const int k = q == 2 ? 5 : 3;
  const double *x = cmp_q(A, q), *y = cmp_q(B, q);
  double scale = 0.0;
  for (int i = 0; i < n; i++)
    scale = fmax(scale, fmax(cmp_norm(q, x + k * i), cmp_norm(q, y + k * i)));
  json_t *abs_arr = json_array(), *rel_arr = json_array(), *own_arr = json_array();
  memset(sum, 0, sizeof *sum);
  sum->scale = scale;
  double ss = 0.0;
  for (int i = 0; i < n; i++) {
    double d[5];
    for (int c = 0; c < k; c++)
      d[c] = x[k * i + c] - y[k * i + c];
    const double di = cmp_norm(q, d);
    const double own = fmax(cmp_norm(q, x + k * i), cmp_norm(q, y + k * i));
    json_array_append_new(abs_arr, json_real(di));
    json_array_append_new(rel_arr, scale > 0 ? json_real(di / scale) : json_null());
    json_array_append_new(own_arr, own > 0 ? json_real(di / own) : json_null());
    if (di > sum->worst_abs || i == 0) {
      sum->worst_abs = di;
      sum->worst_body = i;
    }
    ss += di * di;
  }
  sum->rms_abs = n ? sqrt(ss / n) : 0.0;
  sum->worst_rel = scale > 0 ? sum->worst_abs / scale : 0.0;
  sum->rms_rel = scale > 0 ? sum->rms_abs / scale : 0.0;
  json_t *o = json_object();
  json_object_set_new(o, "scale", json_real(scale));
  json_object_set_new(o, "worst_abs", json_real(sum->worst_abs));
  json_object_set_new(o, "worst_rel", json_real(sum->worst_rel));
  json_object_set_new(o, "rms_abs", json_real(sum->rms_abs));
  json_object_set_new(o, "rms_rel", json_real(sum->rms_rel));
  json_object_set_new(o, "worst_body", json_integer(sum->worst_body));
  json_object_set_new(o, "abs", abs_arr);
  json_object_set_new(o, "rel", rel_arr);
  json_object_set_new(o, "rel_own", own_arr);
  return o;
}

/* ---- output ----------------------------------------------------------------------------- */

static json_t *cmp_run_json(const cmp_run *r, int n) {
  json_t *o = json_object();
  json_object_set_new(o, "label", json_string(r->label));
  json_object_set_new(o, "backend", json_string(r->backend));
  json_object_set_new(o, "reference", json_boolean(r->reference));
  json_object_set_new(o, "status", json_string(cmp_status_name[r->status]));
  json_t *sets = json_array();
  for (int k = 0; k < r->nsets; k++)
    json_array_append_new(sets, json_string(r->sets[k]));
  json_object_set_new(o, "settings", sets);
  if (r->status != CMP_RUN_OK) {
    json_object_set_new(o, "reason", json_string(r->reason));
    return o;
  }
  json_object_set_new(o, "problem", json_string(r->problem));
  json_object_set_new(o, "effects", json_string(r->effects));
  json_object_set_new(
      o, "frame_shift",
      json_pack("[f,f,f]", r->frame_shift[0], r->frame_shift[1], r->frame_shift[2]));
  json_object_set_new(o, "velocity", susp_app_json_rows(r->vel, n, 3));
  json_object_set_new(o, "angular_velocity",
                      r->has_omega ? susp_app_json_rows(r->omega, n, 3) : json_null());
  json_object_set_new(o, "stresslet",
                      r->stresslet ? susp_app_json_rows(r->stresslet, n, 5) : json_null());
  json_object_set_new(o, "seconds",
                      json_pack("{s:f,s:f}", "setup", r->setup_s, "mobility", r->mobility_s));
  json_object_set_new(o, "solver",
                      json_pack("{s:s,s:i,s:f}", "reason", susp_solver_reason_name(r->stats.reason),
                                "iterations", r->stats.iterations, "residual", r->stats.residual));
  return o;
}

static void cmp_print_runs(const cmp_run *runs, int nruns) {
  printf("%-12s %-6s %-8s %9s %9s %6s  %s\n", "run", "status", "backend", "setup s", "solve s",
         "its", "settings / reason");
  for (int r = 0; r < nruns; r++) {
    const cmp_run *x = &runs[r];
    char sets[512] = "";
    int w = 0;
    for (int k = 0; k < x->nsets && w < (int)sizeof sets; k++)
      w += snprintf(sets + w, sizeof sets - (size_t)w, "%s%s", k ? " " : "", x->sets[k]);
    if (x->status == CMP_RUN_OK)
      printf("%-12s %-6s %-8s %9.3g %9.3g %6d  %s\n", x->label, "ok", x->backend, x->setup_s,
             x->mobility_s, x->stats.iterations, w ? sets : "(case settings)");
    else
      printf("%-12s %-6s %-8s %9s %9s %6s  %s\n", x->label, cmp_status_name[x->status], x->backend,
             "-", "-", "-", x->reason);
  }
}

/* ---- the command ------------------------------------------------------------------------ */

typedef struct cmp_state {
  cmp_args args;
  int nruns;
  cmp_run *runs;  /* [nruns], owned */
  cmp_body *body; /* [n], owned */
  susp_options *base_opts[CMP_MAX_ITEMS];
  susp_scene *scene; /* the case's scene (gaps, positions), owned */
  susp_options *scene_opts;
} cmp_state;

static void cmp_state_free(cmp_state *st) {
  for (int r = 0; st->runs && r < st->nruns; r++) {
    susp_free(&st->runs[r].vel);
    susp_free(&st->runs[r].omega);
    susp_free(&st->runs[r].stresslet);
  }
  for (int k = 0; k < CMP_MAX_ITEMS; k++)
    susp_options_destroy(&st->base_opts[k]);
  susp_free(&st->runs);
  susp_free(&st->body);
  susp_scene_destroy(&st->scene);
  susp_options_destroy(&st->scene_opts);
}

/* The runs: one per listed backend with its --run-set settings, labels unique. */
static int cmp_make_runs(susp_ctx *ctx, cmp_state *st) {
  const cmp_args *a = &st->args;
  SUSP_CALL(ctx, susp_calloc(ctx, CMP_MAX_RUNS, sizeof(cmp_run), &st->runs));
  for (int i = 0; i < a->nitems; i++) {
    cmp_run *r = &st->runs[st->nruns++];
    snprintf(r->backend, sizeof r->backend, "%s", a->items[i]);
    r->item = i + 1;
    int repeats = 0;
    for (int j = 0; j < a->nitems; j++)
      repeats += strcmp(a->items[j], a->items[i]) == 0;
    if (repeats > 1)
      snprintf(r->label, sizeof r->label, "%s#%d", r->backend, i + 1);
    else
      snprintf(r->label, sizeof r->label, "%s", r->backend);
    for (int k = 0; k < a->nrun_sets; k++)
      if (a->run_set_item[k] == i + 1) {
        SUSP_CHECK(ctx, r->nsets < CMP_MAX_RUN_SETS, SUSP_ERR_INPUT,
                   "--run-set: at most %d settings per backend", CMP_MAX_RUN_SETS);
        snprintf(r->sets[r->nsets++], CMP_SET_LEN, "%s", a->run_set[k]);
      }
  }
  return SUSP_OK;
}

/* Every compared backend's option module is active in every run (their keys are read by
 * some run), so none of them is reported as unused. */
static void cmp_active_modules(cmp_args *a) {
  const susp_backend_entry *rows = NULL;
  const int nrows = susp_backend_registry(&rows);
  for (int i = 0; i < a->nitems; i++)
    for (int r = 0; r < nrows; r++) {
      const susp_opt_table *t = rows[r].options ? rows[r].options() : NULL;
      if (strcmp(rows[r].name, a->items[i]) != 0 || !t) continue;
      int dup = 0;
      for (int k = 0; k < a->app.nactive_extra; k++)
        dup |= strcmp(a->app.active_extra[k], t->module) == 0;
      if (!dup && a->app.nactive_extra < SUSP_APP_ACTIVE_EXTRA_MAX)
        a->app.active_extra[a->app.nactive_extra++] = t->module;
    }
}

static int cmp_write(susp_ctx *ctx, const cmp_state *st, const char *path) {
  const int n = st->scene->particles->n;
  const susp_particles *p = st->scene->particles;
  json_t *root = json_object();
  json_object_set_new(root, "case", json_string(st->args.app.case_path));
  json_object_set_new(root, "particles", json_integer(n));
  json_object_set_new(root, "refine_factor",
                      st->args.refine ? json_real(st->args.refine_factor) : json_null());
  json_object_set_new(
      root, "definitions",
      json_pack("{s:s,s:s,s:s}", "difference",
                "abs_i = |q_A,i - q_B,i| (vector norm; stresslet: Frobenius norm of the "
                "traceless tensor); rel_i = abs_i / scale, scale = max over bodies of the larger "
                "|q|; rel_own_i = abs_i / max(|q_A,i|, |q_B,i|); rms = sqrt(mean abs_i^2)",
                "gap",
                "surface distance to the nearest other body (minimum image), own periodic image "
                "or wall of the scene's domain, spheres of the particle radius",
                "frame",
                "velocities in the zero mean box velocity frame (FCM's); a GMLS run in "
                "the periodic box is shifted by frame_shift = sum_j vol_j V_j / L^3"));
  json_t *bodies = json_array();
  for (int i = 0; i < n; i++) {
    json_t *b = json_object();
    json_object_set_new(b, "index", json_integer(i));
    json_object_set_new(b, "position",
                        json_pack("[f,f,f]", p->pos[3 * i], p->pos[3 * i + 1], p->pos[3 * i + 2]));
    json_object_set_new(b, "radius", json_real(p->radius[i]));
    json_object_set_new(b, "gap",
                        isfinite(st->body[i].gap) ? json_real(st->body[i].gap) : json_null());
    json_object_set_new(b, "gap_over_radius",
                        isfinite(st->body[i].gap) ? json_real(st->body[i].gap / p->radius[i])
                                                  : json_null());
    json_object_set_new(b, "nearest", json_string(st->body[i].nearest));
    json_array_append_new(bodies, b);
  }
  json_object_set_new(root, "bodies", bodies);
  json_t *runs = json_array(), *skipped = json_array();
  for (int r = 0; r < st->nruns; r++)
    json_array_append_new(st->runs[r].status == CMP_RUN_SKIPPED ? skipped : runs,
                          cmp_run_json(&st->runs[r], n));
  json_object_set_new(root, "runs", runs);
  json_object_set_new(root, "skipped", skipped);
  json_t *pairs = json_array();
  printf("\n%-26s %-17s %10s %10s %10s %6s %9s\n", "pair", "quantity", "worst rel", "rms rel",
         "worst abs", "body", "gap/a");
  for (int x = 0; x < st->nruns; x++)
    for (int y = x + 1; y < st->nruns; y++) {
      const cmp_run *A = &st->runs[x], *B = &st->runs[y];
      if (A->status != CMP_RUN_OK || B->status != CMP_RUN_OK) continue;
      json_t *o = json_object();
      json_object_set_new(o, "a", json_string(A->label));
      json_object_set_new(o, "b", json_string(B->label));
      const int same = strcmp(A->problem, B->problem) == 0;
      json_object_set_new(o, "same_problem", json_boolean(same));
      char name[2 * CMP_LABEL_LEN + 8];
      snprintf(name, sizeof name, "%s vs %s", A->label, B->label);
      for (int q = 0; q < CMP_NQ; q++) {
        if (!cmp_q(A, q) || !cmp_q(B, q)) {
          json_object_set_new(o, cmp_qname[q], json_null());
          continue;
        }
        cmp_diff_summary s;
        json_object_set_new(o, cmp_qname[q], cmp_diff(q, A, B, n, &s));
        const int wb = s.worst_body;
        printf("%-26s %-17s %10.3e %10.3e %10.3e %6d %9.3g\n", name, cmp_qname[q], s.worst_rel,
               s.rms_rel, s.worst_abs, wb + 1, st->body[wb].gap / p->radius[wb]);
      }
      if (!same) {
        susp_log_warn(ctx,
                      "compare: %s solves a %s, %s a %s: their differences include the "
                      "different boundaries",
                      A->label, A->problem, B->label, B->problem);
        printf("%-26s (different problems: %s / %s)\n", name, A->problem, B->problem);
      }
      json_array_append_new(pairs, o);
    }
  json_object_set_new(root, "pairs", pairs);
  FILE *f = fopen(path, "w");
  if (!f) {
    json_decref(root);
    return susp_error_raise(ctx, SUSP_ERR_SYSTEM, __FILE__, __LINE__, __func__,
                            "cannot write '%s': %s", path, strerror(errno));
  }
  const int bad = json_dumpf(root, f, JSON_INDENT(1) | JSON_REAL_PRECISION(17));
  const int closed = fclose(f);
  json_decref(root);
  SUSP_CHECK(ctx, bad == 0 && closed == 0, SUSP_ERR_SYSTEM, "cannot write '%s'", path);
  printf("\nwrote %s\n", path);
  return SUSP_OK;
}

static int cmp_main(susp_ctx *ctx, int argc, char **argv, cmp_state *st) {
  SUSP_CALL(ctx, cmp_parse(ctx, argc, argv, &st->args));
  cmp_active_modules(&st->args);
  /* the case itself (input errors: exit 2), its particles and their gaps */
  SUSP_CALL(ctx, susp_app_load_scene(ctx, &st->args.app, &st->scene_opts, &st->scene));
  const int n = st->scene->particles->n;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)(n > 0 ? n : 1), sizeof(cmp_body), &st->body));
  cmp_gaps(st->scene, st->body);
  SUSP_CALL(ctx, cmp_make_runs(ctx, st));
  const int nitems = st->nruns;
  for (int r = 0; r < nitems; r++) {
    susp_log_info(ctx, "compare: run %s", st->runs[r].label);
    SUSP_CALL(ctx, cmp_solve(ctx, &st->args, &st->runs[r], &st->base_opts[r]));
  }
  if (st->args.refine)
    for (int r = 0; r < nitems; r++) {
      const cmp_run *base = &st->runs[r];
      cmp_run *ref = &st->runs[st->nruns];
      memset(ref, 0, sizeof *ref);
      *ref = *base;
      ref->vel = ref->omega = ref->stresslet = NULL;
      ref->status = CMP_RUN_SKIPPED;
      ref->reference = 1;
      ref->shifted = 0;
      memset(ref->frame_shift, 0, sizeof ref->frame_shift);
      char base_label[CMP_LABEL_LEN];
      memcpy(base_label, base->label, sizeof base_label);
      snprintf(ref->label, sizeof ref->label, "%.40s.ref", base_label);
      st->nruns++;
      if (base->status == CMP_RUN_SKIPPED || !st->base_opts[r]) {
        snprintf(ref->reason, sizeof ref->reason, "its base run %s was skipped", base->label);
        continue;
      }
      int none = 0;
      SUSP_CALL(ctx, cmp_refine_sets(ctx, st->base_opts[r], st->args.refine_factor, ref, &none));
      if (none) {
        snprintf(ref->reason, sizeof ref->reason,
                 "the %s backend has no resolution setting to refine", ref->backend);
        continue;
      }
      susp_log_info(ctx, "compare: run %s", ref->label);
      SUSP_CALL(ctx, cmp_solve(ctx, &st->args, ref, NULL));
    }
  int ok = 0, failed = 0;
  for (int r = 0; r < st->nruns; r++) {
    ok += st->runs[r].status == CMP_RUN_OK;
    failed += st->runs[r].status == CMP_RUN_FAILED;
  }
  if (susp_ctx_rank(ctx) == 0) {
    printf("susp compare %s: %d particle%s, %d run%s solved\n", st->args.app.case_path, n,
           n == 1 ? "" : "s", ok, ok == 1 ? "" : "s");
    cmp_print_runs(st->runs, st->nruns);
  }
  if (ok + failed < 2) {
    const int rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                                    "nothing to compare: %d of the %d runs could be solved (the "
                                    "table above gives the reasons)",
                                    ok, st->nruns);
    susp_error_hint(ctx, "list backends that can run the case (--backends), or add --refine");
    return rc;
  }
  if (susp_ctx_rank(ctx) == 0) {
    SUSP_CALL(ctx, susp_app_make_dir(ctx, st->scene->out_dir));
    char path[sizeof st->scene->out_dir + 16];
    snprintf(path, sizeof path, "%s/compare.json", st->scene->out_dir);
    SUSP_CALL(ctx, cmp_write(ctx, st, path));
  }
  if (failed) {
    for (int r = 0; r < st->nruns; r++)
      if (st->runs[r].status == CMP_RUN_FAILED)
        return susp_error_raise(ctx, st->runs[r].code ? st->runs[r].code : SUSP_ERR_INTERNAL,
                                __FILE__, __LINE__, __func__,
                                "run %s failed while solving: %s (compare.json has the others)",
                                st->runs[r].label, st->runs[r].reason);
  }
  return SUSP_OK;
}

int susp_cmd_compare(susp_ctx *ctx, int argc, char **argv) {
  for (int i = 1; i < argc; i++)
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      if (susp_ctx_rank(ctx) == 0) susp_cmd_compare_help(stdout);
      return 0;
    }
  cmp_state st;
  memset(&st, 0, sizeof st);
  const int rc = cmp_main(ctx, argc, argv, &st);
  cmp_state_free(&st);
  return rc ? susp_app_fail(ctx) : 0;
}
