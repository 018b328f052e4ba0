/* susp compare CASE [--backends B1,B2,...] [--run-set K:key=value ...] [--refine]
 *                   [--refine-factor F] [--steps K] [--set key=value ...] [--out DIR] [--strict]
 *
 * Cross-validation of backends (issue 14): the case's mobility problem at its initial
 * configuration (what `susp mobility` solves), or with --steps K a short run of K time steps
 * from it (displacements compared too), is solved by every listed backend that can run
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

#include "crossval.h"

enum {
  CMP_MAX_ITEMS = 8, /* backends in --backends */
  CMP_MAX_RUNS = 16, /* items, and their references */
  CMP_ARGV_MAX = 160 /* arguments passed on to susp_app_parse_args */
};

typedef struct cmp_args {
  int nitems;
  char items[CMP_MAX_ITEMS][16];
  int nrun_sets;
  int run_set_item[64];
  const char *run_set[64]; /* key=value for item run_set_item[k] */
  int refine;
  double refine_factor;
  long steps;         /* --steps K: a short run of K time steps per backend (0: none) */
  char steps_set[32]; /* "time.steps=K", added to every run's settings */
  susp_app_args app;  /* case, --set, --out, --strict */
} cmp_args;

static const char cmp_usage[] =
    "usage: susp compare CASE [--backends B1,B2,...] [--run-set K:key=value ...] [--refine]\n"
    "                    [--refine-factor F] [--steps K] [--set key=value ...] [--out DIR]\n"
    "                    [--strict]\n"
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
    "  --steps K        a short run instead of one solve: each run takes K time steps of\n"
    "                   time.dt (as `susp run`, with the case's effects and contact) and\n"
    "                   the per-body displacements are compared too, with the velocities\n"
    "                   at the final configuration\n"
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
  SUSP_CHECK(ctx, strlen(end + 1) < CROSSVAL_SET_LEN, SUSP_ERR_INPUT, "--run-set %s: too long",
             arg);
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
    } else if (strcmp(arg, "--steps") == 0) {
      SUSP_CHECK(ctx, has_value, SUSP_ERR_INPUT, "--steps needs a whole number in [1, 100000]");
      char *end = NULL;
      const char *v = argv[++i];
      a->steps = strtol(v, &end, 10);
      SUSP_CHECK(ctx, end != v && *end == '\0' && a->steps >= 1 && a->steps <= 100000,
                 SUSP_ERR_INPUT, "--steps %s: expected a whole number in [1, 100000]", v);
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
  snprintf(a->steps_set, sizeof a->steps_set, "time.steps=%ld", a->steps);
  for (int k = 0; k < a->nrun_sets; k++)
    SUSP_CHECK(ctx, a->run_set_item[k] >= 1 && a->run_set_item[k] <= a->nitems, SUSP_ERR_INPUT,
               "--run-set %d:%s: K must be between 1 and %d (the backends listed)",
               a->run_set_item[k], a->run_set[k], a->nitems);
  return SUSP_OK;
}

/* ---- the command ------------------------------------------------------------------------ */

typedef struct cmp_state {
  cmp_args args;
  int nruns;
  crossval_run *runs;  /* [nruns], owned */
  crossval_body *body; /* [n], owned */
  susp_options *base_opts[CMP_MAX_ITEMS];
  susp_scene *scene; /* the case's scene (gaps, positions), owned */
  susp_options *scene_opts;
} cmp_state;

static void cmp_state_free(cmp_state *st) {
  for (int r = 0; st->runs && r < st->nruns; r++)
    crossval_run_free(&st->runs[r]);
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
  SUSP_CALL(ctx, susp_calloc(ctx, CMP_MAX_RUNS, sizeof(crossval_run), &st->runs));
  for (int i = 0; i < a->nitems; i++) {
    crossval_run *r = &st->runs[st->nruns++];
    snprintf(r->backend, sizeof r->backend, "%s", a->items[i]);
    r->item = i + 1;
    int repeats = 0;
    for (int j = 0; j < a->nitems; j++)
      repeats += strcmp(a->items[j], a->items[i]) == 0;
    if (repeats > 1)
      snprintf(r->label, sizeof r->label, "%s#%d", r->backend, i + 1);
    else
      snprintf(r->label, sizeof r->label, "%s", r->backend);
    /* the case's time.steps is set to K so that the scene's checks on stepping apply (e.g.
     * a linear flow in a periodic box cannot be time-stepped) */
    if (a->steps > 0) {
      r->steps = a->steps;
      snprintf(r->sets[r->nsets++], CROSSVAL_SET_LEN, "%s", a->steps_set);
    }
    for (int k = 0; k < a->nrun_sets; k++)
      if (a->run_set_item[k] == i + 1) {
        SUSP_CHECK(ctx, r->nsets < CROSSVAL_MAX_RUN_SETS, SUSP_ERR_INPUT,
                   "--run-set: at most %d settings per backend", CROSSVAL_MAX_RUN_SETS);
        snprintf(r->sets[r->nsets++], CROSSVAL_SET_LEN, "%s", a->run_set[k]);
      }
  }
  return SUSP_OK;
}

/* Every compared backend's option module is active in every run (their keys are read by
 * some run), so none of them is reported as unused. */
static void cmp_active_modules(cmp_args *a) {
  for (int i = 0; i < a->nitems; i++)
    susp_app_activate_backend(&a->app, a->items[i]);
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
    json_array_append_new(st->runs[r].status == CROSSVAL_RUN_SKIPPED ? skipped : runs,
                          crossval_run_json(&st->runs[r], n));
  json_object_set_new(root, "runs", runs);
  json_object_set_new(root, "skipped", skipped);
  json_t *pairs = json_array();
  printf("\n%-26s %-17s %10s %10s %10s %6s %9s\n", "pair", "quantity", "worst rel", "rms rel",
         "worst abs", "body", "gap/a");
  for (int x = 0; x < st->nruns; x++)
    for (int y = x + 1; y < st->nruns; y++) {
      const crossval_run *A = &st->runs[x], *B = &st->runs[y];
      if (A->status != CROSSVAL_RUN_OK || B->status != CROSSVAL_RUN_OK) continue;
      json_t *o = json_object();
      json_object_set_new(o, "a", json_string(A->label));
      json_object_set_new(o, "b", json_string(B->label));
      const int same = strcmp(A->problem, B->problem) == 0;
      json_object_set_new(o, "same_problem", json_boolean(same));
      char name[2 * CROSSVAL_LABEL_LEN + 8];
      snprintf(name, sizeof name, "%s vs %s", A->label, B->label);
      for (int q = 0; q < CROSSVAL_NQ_STEPPED; q++) {
        if (!crossval_quantity(A, q) || !crossval_quantity(B, q)) {
          if (q == 3) continue; /* runs without steps have no displacement */
          json_object_set_new(o, crossval_quantity_name(q), json_null());
          continue;
        }
        crossval_diff_summary s;
        json_object_set_new(o, crossval_quantity_name(q), crossval_diff(q, A, B, n, &s));
        const int wb = s.worst_body;
        printf("%-26s %-17s %10.3e %10.3e %10.3e %6d %9.3g\n", name, crossval_quantity_name(q),
               s.worst_rel, s.rms_rel, s.worst_abs, wb + 1, st->body[wb].gap / p->radius[wb]);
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
  const int rc = crossval_json_write(ctx, root, path);
  json_decref(root);
  SUSP_CALL(ctx, rc);
  printf("\nwrote %s\n", path);
  return SUSP_OK;
}

static int cmp_main(susp_ctx *ctx, int argc, char **argv, cmp_state *st) {
  SUSP_CALL(ctx, cmp_parse(ctx, argc, argv, &st->args));
  cmp_active_modules(&st->args);
  /* the case itself (input errors: exit 2), its particles and their gaps */
  SUSP_CALL(ctx, susp_app_load_scene(ctx, &st->args.app, &st->scene_opts, &st->scene));
  const int n = st->scene->particles->n;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)(n > 0 ? n : 1), sizeof(crossval_body), &st->body));
  crossval_gaps(st->scene, st->body);
  SUSP_CALL(ctx, cmp_make_runs(ctx, st));
  const int nitems = st->nruns;
  for (int r = 0; r < nitems; r++) {
    susp_log_info(ctx, "compare: run %s", st->runs[r].label);
    SUSP_CALL(ctx, crossval_solve(ctx, &st->args.app, NULL, &st->runs[r], &st->base_opts[r]));
  }
  if (st->args.refine)
    for (int r = 0; r < nitems; r++) {
      const crossval_run *base = &st->runs[r];
      crossval_run *ref = &st->runs[st->nruns];
      memset(ref, 0, sizeof *ref);
      *ref = *base;
      ref->vel = ref->omega = ref->stresslet = ref->disp = NULL;
      ref->status = CROSSVAL_RUN_SKIPPED;
      ref->reference = 1;
      ref->shifted = 0;
      memset(ref->frame_shift, 0, sizeof ref->frame_shift);
      char base_label[CROSSVAL_LABEL_LEN];
      memcpy(base_label, base->label, sizeof base_label);
      snprintf(ref->label, sizeof ref->label, "%.40s.ref", base_label);
      st->nruns++;
      if (base->status == CROSSVAL_RUN_SKIPPED || !st->base_opts[r]) {
        snprintf(ref->reason, sizeof ref->reason, "its base run %s was skipped", base->label);
        continue;
      }
      int none = 0;
      SUSP_CALL(ctx, crossval_refine_sets(ctx, st->base_opts[r], st->args.refine_factor, 0.01, ref,
                                          &none));
      if (none) {
        snprintf(ref->reason, sizeof ref->reason,
                 "the %s backend has no resolution setting to refine", ref->backend);
        continue;
      }
      susp_log_info(ctx, "compare: run %s", ref->label);
      SUSP_CALL(ctx, crossval_solve(ctx, &st->args.app, NULL, ref, NULL));
    }
  int ok = 0, failed = 0;
  for (int r = 0; r < st->nruns; r++) {
    ok += st->runs[r].status == CROSSVAL_RUN_OK;
    failed += st->runs[r].status == CROSSVAL_RUN_FAILED;
  }
  if (susp_ctx_rank(ctx) == 0) {
    printf("susp compare %s: %d particle%s, %d run%s solved\n", st->args.app.case_path, n,
           n == 1 ? "" : "s", ok, ok == 1 ? "" : "s");
    crossval_print_runs(st->runs, st->nruns);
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
      if (st->runs[r].status == CROSSVAL_RUN_FAILED)
        return susp_error_raise(ctx, st->runs[r].code ? st->runs[r].code : SUSP_ERR_INTERNAL,
                                __FILE__, __LINE__, __func__,
                                "run %s failed while solving: %s (compare.json has the others)",
                                st->runs[r].label, st->runs[r].reason);
  }
  return SUSP_OK;
}

int susp_cmd_compare(susp_ctx *ctx, int argc, char **argv) {
  if (susp_app_help_requested(ctx, argc, argv, susp_cmd_compare_help)) return 0;
  cmp_state st;
  memset(&st, 0, sizeof st);
  const int rc = cmp_main(ctx, argc, argv, &st);
  cmp_state_free(&st);
  return rc ? susp_app_fail(ctx) : 0;
}
