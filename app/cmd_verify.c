/* susp verify RUN.h5 --frame K [--backend fcm|gmls] [--refine-factor F] [--replay]
 *                  [--set key=value ...] [--out DIR] [--strict]
 *
 * High-fidelity verification of a stored frame of a production run (issue 14,
 * docs/cross_validation.md "susp verify"). Frame K of RUN.h5 (positions, orientations, its step
 * and time) is solved again with the run's own case (the resolved case stored in /meta/case:
 * every key the run was given, from its file or --set; the defaults of this susp for the rest)
 * at a high-fidelity reference setting, and the production run's stored velocities, angular
 * velocities and stresslets of that frame are compared with it body by body (crossval.h: the
 * difference |q_prod,i - q_ref,i|, relative to the largest |q|, worst and RMS, against the gap
 * of each body to its nearest neighbour, own image or wall).
 *
 * Reference (the run's backend unless --backend):
 *   fcm:  grid spacing / F (default F = 2), envelope_tol 1e-12, stresslet and lubrication
 *         tolerances x 1e-3 (crossval_refine_sets), the rest as in the run;
 *   gmls: the GMLS backend at the case's gmls.* settings and --set (nothing is refined
 *         automatically: set gmls.points_per_side / gmls.refine_spacing / gmls.enrich). Its
 *         drag is 25-65 % low without gmls.enrich (issue 11, docs/accuracy_cost_gmls_stokes.md);
 *         the output says which case applies.
 * Before any solve, a GMLS reference whose estimated memory exceeds the memory available is
 * refused (exit 2) with the point count and memory it would need (plan.h's GMLS estimate).
 * A frame without stored velocities is re-solved at the production settings ("replay", said in
 * the output); --replay re-solves it also when they are stored (the difference stored vs
 * re-solved is then the solver tolerance and the warm start, a check of the frame's pairing).
 *
 * Writes, next to the run (or in --out): verify_frameK.json and verify_frameK.h5, and appends a
 * reference to them to the run's summary.json (key "verifications") when it is there.
 * Exit 2: bad arguments, a missing or unreadable RUN.h5, a frame that does not exist, the
 * memory refusal, a reference backend that cannot run the scene; 3: a solve failed. */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "crossval.h"
#include "h5io.h"
#include "plan.h"

enum {
  VERIFY_ARGV_MAX = 160, /* arguments passed on to susp_app_parse_args */
  VERIFY_NRUNS = 3,      /* production (stored), replay, reference */
  VERIFY_PATH_LEN = 1200
};

/* The labels of the three runs. */
enum { RUN_PRODUCTION = 0, RUN_REPLAY = 1, RUN_REFERENCE = 2 };

static const char verify_usage[] =
    "usage: susp verify RUN.h5 --frame K [--backend fcm|gmls] [--refine-factor F] [--replay]\n"
    "                   [--set key=value ...] [--out DIR] [--strict]\n"
    "Solve frame K of a production run again at high fidelity and report the production run's\n"
    "per-body errors (velocity, angular velocity, stresslet; worst and RMS, against the gap to\n"
    "the nearest neighbour or wall).\n"
    "  --frame K        the output frame of RUN.h5 (0 = the first; -1 = the last)\n"
    "  --backend B      the reference backend (default: the run's): fcm refines the grid\n"
    "                   spacing by F and the tolerances by 1e-3; gmls uses the case's gmls.*\n"
    "                   settings and --set (without gmls.enrich its drag is 25-65 % low: issue\n"
    "                   11)\n"
    "  --refine-factor F  FCM reference grid spacing / F, F in (1, 4] (default 2)\n"
    "  --replay         also re-solve the frame at the production settings (done anyway when\n"
    "                   the frame stores no velocities)\n"
    "  --set key=value  a setting of the reference run (repeatable); --out DIR, --strict, --log\n"
    "A GMLS reference that would not fit in memory is refused before any work (exit 2, with the\n"
    "point count and memory it needs). Writes verify_frameK.json and verify_frameK.h5 beside\n"
    "RUN.h5 (or in --out) and lists them under \"verifications\" in the run's summary.json.\n"
    "Exit 2: bad arguments, a missing RUN.h5 or frame, the memory refusal; 3: a solve failed.\n";

void susp_cmd_verify_help(FILE *f) {
  fputs(verify_usage, f);
}

typedef struct verify_args {
  const char *run_path; /* RUN.h5 */
  long frame;
  int has_frame;
  char backend[16]; /* "" = the run's */
  double refine_factor;
  int replay;
  susp_app_args app; /* --set (reference only), --out, --strict; case_path = RUN.h5 */
} verify_args;

/* What verify reads from RUN.h5. */
typedef struct verify_frame {
  int n, index, nframes;
  long step;
  double time;
  char *case_text;                 /* /meta/case without the keys at their defaults, owned (free) */
  char case_name[VERIFY_PATH_LEN]; /* the case file the run read (its relative paths) */
  double *pos;                     /* [n][3], owned */
  double *quat;                    /* [n][4], owned, or NULL */
  double *vel;                     /* [n][3], owned, or NULL (not stored) */
  double *omega;                   /* [n][3], owned, or NULL */
  double *stresslet;               /* [n][5], owned, or NULL */
} verify_frame;

typedef struct verify_state {
  verify_args args;
  verify_frame fr;
  susp_app_args case_args; /* the run's case text, no overrides */
  char prod_backend[16];
  susp_options *prod_opts;
  susp_scene *prod_scene; /* the case at the frame's configuration (gaps, problem) */
  crossval_run runs[VERIFY_NRUNS];
  int have[VERIFY_NRUNS];
  crossval_body *body; /* [n], owned */
  char note[512];      /* what the reader must know about the reference */
  char out_dir[VERIFY_PATH_LEN];
} verify_state;

static void verify_state_free(verify_state *st) {
  for (int r = 0; r < VERIFY_NRUNS; r++)
    crossval_run_free(&st->runs[r]);
  free(st->fr.case_text);
  susp_free(&st->fr.pos);
  susp_free(&st->fr.quat);
  susp_free(&st->fr.vel);
  susp_free(&st->fr.omega);
  susp_free(&st->fr.stresslet);
  susp_free(&st->body);
  susp_scene_destroy(&st->prod_scene);
  susp_options_destroy(&st->prod_opts);
}

/* ---- arguments -------------------------------------------------------------------------- */

static int verify_parse(susp_ctx *ctx, int argc, char **argv, verify_args *a) {
  memset(a, 0, sizeof *a);
  a->refine_factor = 2.0;
  char *rest[VERIFY_ARGV_MAX];
  int nrest = 0;
  rest[nrest++] = argv[0];
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    const int has_value = i + 1 < argc;
    if (strcmp(arg, "--frame") == 0) {
      SUSP_CHECK(ctx, has_value, SUSP_ERR_INPUT, "--frame needs a frame index");
      const char *v = argv[++i];
      char *end = NULL;
      errno = 0;
      a->frame = strtol(v, &end, 10);
      SUSP_CHECK(ctx,
                 end != v && *end == '\0' && errno == 0 && a->frame > -1000000000L &&
                     a->frame < 1000000000L,
                 SUSP_ERR_INPUT, "--frame %s: expected an integer frame index", v);
      a->has_frame = 1;
    } else if (strcmp(arg, "--backend") == 0) {
      SUSP_CHECK(ctx, has_value, SUSP_ERR_INPUT, "--backend needs fcm or gmls");
      const char *v = argv[++i];
      SUSP_CHECK(ctx, strcmp(v, "fcm") == 0 || strcmp(v, "gmls") == 0, SUSP_ERR_INPUT,
                 "--backend %s: the reference backend is fcm or gmls", v);
      snprintf(a->backend, sizeof a->backend, "%s", v);
    } else if (strcmp(arg, "--refine-factor") == 0) {
      SUSP_CHECK(ctx, has_value, SUSP_ERR_INPUT, "--refine-factor needs a number in (1, 4]");
      char *end = NULL;
      const char *v = argv[++i];
      a->refine_factor = strtod(v, &end);
      SUSP_CHECK(ctx, end != v && *end == '\0' && a->refine_factor > 1.0 && a->refine_factor <= 4.0,
                 SUSP_ERR_INPUT, "--refine-factor %s: expected a number in (1, 4]", v);
    } else if (strcmp(arg, "--replay") == 0) {
      a->replay = 1;
    } else {
      SUSP_CHECK(ctx, nrest < VERIFY_ARGV_MAX, SUSP_ERR_INPUT, "too many arguments");
      rest[nrest++] = argv[i];
    }
  }
  SUSP_CALL(ctx, susp_app_parse_args(ctx, nrest, rest, 0, &a->app));
  a->run_path = a->app.case_path;
  SUSP_CHECK(ctx, a->has_frame, SUSP_ERR_INPUT,
             "susp verify %s: --frame K is required (the output frame to verify)", a->run_path);
  return SUSP_OK;
}

/* ---- reading the run -------------------------------------------------------------------- */

/* The stored case without the keys at their defaults (so this susp's check of unused keys and
 * its defaults apply as to a case file), and the case file the run read, from the first
 * "; file:line" source (relative paths in the case are relative to its folder). */
static int verify_case_text(susp_ctx *ctx, const char *text, verify_frame *fr) {
  const size_t len = strlen(text);
  SUSP_CALL(ctx, susp_calloc(ctx, len + 1, 1, &fr->case_text));
  size_t w = 0;
  for (const char *line = text; *line;) {
    const char *eol = strchr(line, '\n');
    const size_t l = eol ? (size_t)(eol - line) + 1 : strlen(line);
    const char *src = NULL;
    for (const char *c = line; c + 2 < line + l; c++) /* the source comment: " ; " */
      if (c[0] == ' ' && c[1] == ';' && c[2] == ' ') src = c + 3;
    const int is_default = src && strncmp(src, "default", 7) == 0;
    if (src && !is_default && !fr->case_name[0] && strncmp(src, "--set", 5) != 0) {
      const char *colon = NULL;
      for (const char *c = src; c < line + l && *c != '\n'; c++)
        if (*c == ':') colon = c;
      if (colon) snprintf(fr->case_name, sizeof fr->case_name, "%.*s", (int)(colon - src), src);
    }
    if (!is_default) {
      memcpy(fr->case_text + w, line, l);
      w += l;
    }
    line += l;
  }
  fr->case_text[w] = '\0';
  return SUSP_OK;
}

static int verify_read_optional(susp_h5 *f, const char *frame_group, const char *name, size_t count,
                                double **out) {
  char ds[128];
  snprintf(ds, sizeof ds, "%s/%s", frame_group, name);
  int exists = 0;
  SUSP_CALL(susp_h5_ctx(f), susp_h5_exists(f, ds, &exists));
  if (!exists) return SUSP_OK;
  SUSP_CALL(susp_h5_ctx(f), susp_calloc(susp_h5_ctx(f), count, sizeof(double), out));
  SUSP_CALL(susp_h5_ctx(f), susp_h5_read_double(f, ds, count, *out));
  return SUSP_OK;
}

static int verify_read_frame(susp_ctx *ctx, susp_h5 *f, const verify_args *a, verify_frame *fr) {
  const char *path = a->run_path;
  char *text = NULL;
  int exists = 0;
  SUSP_CALL(ctx, susp_h5_exists(f, "/meta/case", &exists));
  SUSP_CHECK(ctx, exists, SUSP_ERR_INPUT,
             "%s is not the run.h5 of a susp run: it has no /meta/case (docs/output.md)", path);
  SUSP_CALL(ctx, susp_h5_read_string(f, "/meta/case", &text));
  int rc = verify_case_text(ctx, text, fr);
  susp_free(&text);
  SUSP_CALL(ctx, rc);
  susp_h5_type type;
  int rank = 0;
  size_t dims[SUSP_H5_MAX_RANK];
  SUSP_CALL(ctx, susp_h5_info(f, "/particles/radius", &type, &rank, dims));
  SUSP_CHECK(ctx, rank == 1 && dims[0] > 0, SUSP_ERR_INPUT, "%s: /particles/radius is not [n]",
             path);
  fr->n = (int)dims[0];
  SUSP_CALL(ctx, susp_h5_info(f, "/particles/time", &type, &rank, dims));
  SUSP_CHECK(ctx, rank == 1, SUSP_ERR_INPUT, "%s: /particles/time is not [nframes]", path);
  fr->nframes = (int)dims[0];
  const long k = a->frame < 0 ? fr->nframes + a->frame : a->frame;
  SUSP_CHECK(ctx, fr->nframes > 0 && k >= 0 && k < fr->nframes, SUSP_ERR_INPUT,
             "%s: frame %ld does not exist: the run has %d frame%s (0 .. %d, or -1 for the last)",
             path, a->frame, fr->nframes, fr->nframes == 1 ? "" : "s", fr->nframes - 1);
  fr->index = (int)k;
  double *times = NULL;
  long long *steps = NULL;
  rc = susp_calloc(ctx, (size_t)fr->nframes, sizeof(double), &times);
  if (!rc) rc = susp_calloc(ctx, (size_t)fr->nframes, sizeof(long long), &steps);
  if (!rc) rc = susp_h5_read_double(f, "/particles/time", (size_t)fr->nframes, times);
  if (!rc)
    rc = susp_h5_read(f, "/particles/step", SUSP_H5_INT64, (size_t)fr->nframes, (void *)steps);
  if (!rc) {
    fr->time = times[k];
    fr->step = (long)steps[k];
  }
  susp_free(&times);
  susp_free(&steps);
  SUSP_CALL(ctx, rc);
  char grp[64];
  snprintf(grp, sizeof grp, "/particles/frame_%06d", fr->index);
  const size_t n = (size_t)fr->n;
  char ds[96];
  snprintf(ds, sizeof ds, "%s/position", grp);
  SUSP_CALL(ctx, susp_h5_exists(f, ds, &exists));
  SUSP_CHECK(ctx, exists, SUSP_ERR_INPUT,
             "%s: frame %d has no positions (is the frames/ folder beside it? docs/output.md)",
             path, fr->index);
  SUSP_CALL(ctx, susp_calloc(ctx, 3 * n, sizeof(double), &fr->pos));
  SUSP_CALL(ctx, susp_h5_read_double(f, ds, 3 * n, fr->pos));
  SUSP_CALL(ctx, verify_read_optional(f, grp, "orientation", 4 * n, &fr->quat));
  SUSP_CALL(ctx, verify_read_optional(f, grp, "velocity", 3 * n, &fr->vel));
  SUSP_CALL(ctx, verify_read_optional(f, grp, "angular_velocity", 3 * n, &fr->omega));
  SUSP_CALL(ctx, verify_read_optional(f, grp, "stresslet", 5 * n, &fr->stresslet));
  return SUSP_OK;
}

static int verify_open_run(susp_ctx *ctx, const verify_args *a, verify_frame *fr) {
  SUSP_CHECK(ctx, access(a->run_path, R_OK) == 0, SUSP_ERR_INPUT, "cannot read run file '%s': %s",
             a->run_path, strerror(errno));
  susp_h5 *f = NULL;
  int rc = susp_h5_open(ctx, a->run_path, SUSP_H5_READ, &f);
  if (!rc) rc = verify_read_frame(ctx, f, a, fr);
  susp_h5_close(&f);
  if (rc && susp_error_code_get(ctx) != SUSP_ERR_INPUT) { /* a damaged file is bad input */
    char why[1024];
    snprintf(why, sizeof why, "%s", susp_error_message(ctx));
    return susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                            "cannot read the run '%s': %s", a->run_path, why);
  }
  return rc;
}

/* The backend the run used: summary.json's scene.backend beside RUN.h5, else what the stored
 * case selects now. */
static void verify_dir_of(const char *path, char *dir, size_t len) {
  const char *slash = strrchr(path, '/');
  if (slash)
    snprintf(dir, len, "%.*s", (int)(slash - path), path);
  else
    snprintf(dir, len, ".");
}

static void verify_summary_backend(const char *run_dir, char *backend, size_t len) {
  char path[VERIFY_PATH_LEN + 16];
  snprintf(path, sizeof path, "%s/summary.json", run_dir);
  json_t *root = json_load_file(path, 0, NULL);
  const json_t *b = json_object_get(json_object_get(root, "scene"), "backend");
  if (json_is_string(b)) snprintf(backend, len, "%s", json_string_value(b));
  json_decref(root);
}

/* ---- the runs --------------------------------------------------------------------------- */

/* The production run's case at the frame (its backend chosen as the run's), for the gaps and
 * the problem description of the stored velocities. */
static int verify_load_production(susp_ctx *ctx, verify_state *st) {
  verify_frame *fr = &st->fr;
  st->case_args = st->args.app;
  st->case_args.case_path = fr->case_name[0] ? fr->case_name : st->args.run_path;
  st->case_args.case_text = fr->case_text;
  st->case_args.nsets = 0; /* --set belongs to the reference run */
  st->case_args.strict = 0;
  susp_app_activate_backend(&st->case_args, NULL); /* a run's case may hold any backend's keys */
  char run_dir[VERIFY_PATH_LEN];
  verify_dir_of(st->args.run_path, run_dir, sizeof run_dir);
  verify_summary_backend(run_dir, st->prod_backend, sizeof st->prod_backend);
  const susp_backend_ops *ops = NULL;
  susp_app_args a = st->case_args;
  char set[64];
  if (st->prod_backend[0]) {
    snprintf(set, sizeof set, "scene.backend=%s", st->prod_backend);
    a.sets[a.nsets++] = set;
  }
  SUSP_CALL(ctx, susp_app_load(ctx, &a, &st->prod_opts, &st->prod_scene, &ops));
  snprintf(st->prod_backend, sizeof st->prod_backend, "%s", st->prod_scene->backend);
  susp_particles *p = st->prod_scene->particles;
  SUSP_CHECK(ctx, p->n == fr->n, SUSP_ERR_INPUT,
             "%s: the frame holds %d particles but the run's case gives %d", st->args.run_path,
             fr->n, p->n);
  memcpy(p->pos, fr->pos, 3 * (size_t)fr->n * sizeof(double));
  if (fr->quat) memcpy(p->quat, fr->quat, 4 * (size_t)fr->n * sizeof(double));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)fr->n, sizeof(crossval_body), &st->body));
  crossval_gaps(st->prod_scene, st->body);
  return SUSP_OK;
}

/* The stored velocities as a run (shifted like a solved one when GMLS in a periodic box). */
static int verify_stored_run(susp_ctx *ctx, verify_state *st, crossval_run *r) {
  const verify_frame *fr = &st->fr;
  const size_t n = (size_t)fr->n;
  snprintf(r->label, sizeof r->label, "production");
  snprintf(r->backend, sizeof r->backend, "%s", st->prod_backend);
  SUSP_CALL(ctx, susp_calloc(ctx, 3 * n, sizeof(double), &r->vel));
  SUSP_CALL(ctx, susp_calloc(ctx, 3 * n, sizeof(double), &r->omega));
  memcpy(r->vel, fr->vel, 3 * n * sizeof(double));
  if (fr->omega) memcpy(r->omega, fr->omega, 3 * n * sizeof(double));
  r->has_omega = fr->omega && (st->prod_scene->effects & SUSP_EFFECT_ROTATION);
  if (fr->stresslet) {
    SUSP_CALL(ctx, susp_calloc(ctx, 5 * n, sizeof(double), &r->stresslet));
    memcpy(r->stresslet, fr->stresslet, 5 * n * sizeof(double));
  }
  susp_effects_format(st->prod_scene->effects, r->effects, sizeof r->effects);
  int hasimoto = 0;
  crossval_problem(st->prod_scene, st->prod_opts, r, &hasimoto);
  if (hasimoto)
    crossval_frame_shift(st->prod_scene, st->prod_opts, st->prod_scene->particles->pos, fr->time,
                         r);
  snprintf(r->reason, sizeof r->reason, "stored in %s, frame %d", st->args.run_path, fr->index);
  r->status = CROSSVAL_RUN_OK;
  return SUSP_OK;
}

/* Before any work: a GMLS reference whose estimate does not fit in memory is an input error. */
/* The GMLS reference's memory estimate (refused before any solve when it exceeds MemAvailable)
 * and whether its fits are enriched (*enriched = gmls.enrich is not none). */
static int verify_gmls_memory(susp_ctx *ctx, verify_state *st, const susp_app_args *ref_args,
                              int *enriched) {
  susp_options *o = NULL;
  susp_scene *s = NULL;
  SUSP_CALL(ctx, susp_app_load_scene(ctx, ref_args, &o, &s));
  const char *enrich = susp_options_get_choice_word(o, "gmls.enrich");
  *enriched = enrich && strcmp(enrich, "none") != 0;
  memcpy(s->particles->pos, st->fr.pos, 3 * (size_t)st->fr.n * sizeof(double));
  susp_plan_gmls_estimate est;
  int rc = susp_plan_gmls_estimate_compute(ctx, s, o, &est);
  if (!rc && est.available > 0 && est.memory > est.available) {
    rc = susp_error_raise(
        ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
        "the GMLS reference cannot be resolved in memory: about %.4g cloud points "
        "(%.4g unknowns, spacing h = %.4g) need about %.3g GiB, more than the "
        "%.3g GiB available on this node (MemAvailable); nothing was solved",
        est.points, est.unknowns, est.h, est.memory / 1073741824.0, est.available / 1073741824.0);
    susp_error_hint(ctx, "coarsen gmls.points_per_side or gmls.spacing (--set), or verify with "
                         "--backend fcm");
  }
  if (!rc)
    susp_log_info(ctx, "verify: GMLS reference of about %.4g points, %.3g GiB (estimate)",
                  est.points, est.memory / 1073741824.0);
  susp_scene_destroy(&s);
  susp_options_destroy(&o);
  return rc;
}

static int verify_solve(susp_ctx *ctx, verify_state *st) {
  const verify_frame *fr = &st->fr;
  const crossval_frame cf = {fr->n, fr->pos, fr->quat, fr->step, fr->time};
  crossval_run *prod = &st->runs[RUN_PRODUCTION], *replay = &st->runs[RUN_REPLAY],
               *ref = &st->runs[RUN_REFERENCE];
  /* the reference: its backend, settings and (GMLS) the memory refusal before any solve */
  snprintf(ref->label, sizeof ref->label, "reference");
  snprintf(ref->backend, sizeof ref->backend, "%s",
           st->args.backend[0] ? st->args.backend : st->prod_backend);
  ref->reference = 1;
  susp_app_args ref_args = st->case_args;
  ref_args.strict = st->args.app.strict;
  for (int k = 0; k < st->args.app.nsets && ref_args.nsets < 63; k++)
    ref_args.sets[ref_args.nsets++] = st->args.app.sets[k];
  /* every backend's keys may appear in the run's case (compare, or a case that names several) */
  susp_app_activate_backend(&ref_args, NULL);
  if (strcmp(ref->backend, "fcm") == 0) {
    if (strcmp(st->prod_backend, "fcm") == 0) {
      int none = 0;
      SUSP_CALL(ctx,
                crossval_refine_sets(ctx, st->prod_opts, st->args.refine_factor, 1e-3, ref, &none));
    }
    snprintf(st->note, sizeof st->note,
             "FCM reference: grid spacing / %g, envelope_tol 1e-12, stresslet and lubrication "
             "tolerances x 1e-3 of the run's; its difference from the production run is the "
             "production run's discretisation error, not FCM's modelling error (envelopes, "
             "lubrication cut-off: docs/cross_validation.md)",
             st->args.refine_factor);
  } else {
    char bset[64];
    snprintf(bset, sizeof bset, "scene.backend=gmls");
    susp_app_args m = ref_args;
    if (m.nsets < 64) m.sets[m.nsets++] = bset;
    int enriched = 0;
    SUSP_CALL(ctx, verify_gmls_memory(ctx, st, &m, &enriched));
    if (enriched)
      snprintf(st->note, sizeof st->note,
               "GMLS reference at the case's gmls.* settings and --set, with the Stokes "
               "enrichment: one sphere's drag within 0.2-5 %% in the measured containers and "
               "pipe (docs/accuracy_cost_gmls_stokes.md, docs/gmls_domains.md); gaps between "
               "bodies below the spacing are not resolved, so differences of that size are the "
               "reference's error, not the production run's");
    else
      snprintf(st->note, sizeof st->note,
               "GMLS reference at the case's gmls.* settings and --set, without enrichment: its "
               "drag (translational velocities under force) is 25-65 %% low at affordable "
               "spacings (issue 11, docs/accuracy_cost_gmls_stokes.md; --set gmls.enrich=stokes "
               "removes most of it for spheres), so velocity differences of that size are the "
               "reference's error, not the production run's");
    susp_log_warn(ctx, "verify: %s", st->note);
  }
  /* the production velocities: stored, or re-solved at the run's settings */
  if (fr->vel) SUSP_CALL(ctx, verify_stored_run(ctx, st, prod));
  st->have[RUN_PRODUCTION] = fr->vel != NULL;
  if (!fr->vel || st->args.replay) {
    snprintf(replay->label, sizeof replay->label, "replay");
    snprintf(replay->backend, sizeof replay->backend, "%s", st->prod_backend);
    if (!fr->vel)
      susp_log_warn(ctx,
                    "verify: frame %d of %s stores no velocities: the frame is re-solved at the "
                    "production settings (\"replay\") and that solve stands for the production "
                    "run",
                    fr->index, st->args.run_path);
    susp_log_info(ctx, "verify: replay at the production settings (%s)", st->prod_backend);
    SUSP_CALL(ctx, crossval_solve(ctx, &st->case_args, &cf, replay, NULL));
    st->have[RUN_REPLAY] = 1;
  }
  susp_log_info(ctx, "verify: reference run (%s)", ref->backend);
  SUSP_CALL(ctx, crossval_solve(ctx, &ref_args, &cf, ref, NULL));
  st->have[RUN_REFERENCE] = 1;
  for (int r = 0; r < VERIFY_NRUNS; r++) {
    const crossval_run *x = &st->runs[r];
    if (!st->have[r]) continue;
    if (x->status == CROSSVAL_RUN_SKIPPED)
      return susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                              "the %s run (%s) cannot run this scene: %s", x->label, x->backend,
                              x->reason);
    if (x->status == CROSSVAL_RUN_FAILED)
      return susp_error_raise(ctx, x->code ? x->code : SUSP_ERR_INTERNAL, __FILE__, __LINE__,
                              __func__, "the %s run (%s) failed while solving: %s", x->label,
                              x->backend, x->reason);
  }
  return SUSP_OK;
}

/* ---- output ----------------------------------------------------------------------------- */

/* The pair (a, b) as JSON with the per-quantity differences; prints its table rows. */
static json_t *verify_pair(const verify_state *st, int a, int b, double summary[CROSSVAL_NQ][2]) {
  const crossval_run *A = &st->runs[a], *B = &st->runs[b];
  const int n = st->fr.n;
  const susp_particles *p = st->prod_scene->particles;
  json_t *o = json_object();
  json_object_set_new(o, "a", json_string(A->label));
  json_object_set_new(o, "b", json_string(B->label));
  json_object_set_new(o, "same_problem", json_boolean(strcmp(A->problem, B->problem) == 0));
  for (int q = 0; q < CROSSVAL_NQ; q++) {
    if (summary) summary[q][0] = summary[q][1] = NAN;
    if (!crossval_quantity(A, q) || !crossval_quantity(B, q)) {
      json_object_set_new(o, crossval_quantity_name(q), json_null());
      continue;
    }
    crossval_diff_summary s;
    json_object_set_new(o, crossval_quantity_name(q), crossval_diff(q, A, B, n, &s));
    if (summary) {
      summary[q][0] = s.worst_rel;
      summary[q][1] = s.rms_rel;
    }
    const int wb = s.worst_body;
    if (susp_ctx_rank(susp_options_ctx(st->prod_opts)) == 0)
      printf("%-24s %-17s %10.3e %10.3e %10.3e %6d %9.3g\n", "", crossval_quantity_name(q),
             s.worst_rel, s.rms_rel, s.worst_abs, wb + 1, st->body[wb].gap / p->radius[wb]);
  }
  return o;
}

/* Per body, sorted by gap: the production-vs-reference differences relative to the scale. */
static void verify_print_bodies(const verify_state *st, const json_t *pair) {
  const int n = st->fr.n;
  const susp_particles *p = st->prod_scene->particles;
  int *order = malloc((size_t)n * sizeof(int));
  if (!order) return;
  for (int i = 0; i < n; i++)
    order[i] = i;
  for (int i = 1; i < n; i++) /* insertion sort by gap (n is a few dozen here) */
    for (int j = i; j > 0 && st->body[order[j]].gap < st->body[order[j - 1]].gap; j--) {
      const int t = order[j];
      order[j] = order[j - 1];
      order[j - 1] = t;
    }
  const int show = n <= 32 ? n : 16;
  printf("\nper body (%s%d nearest the others), differences relative to the largest |q|:\n",
         n <= 32 ? "all " : "the ", show);
  printf("%6s %9s %-18s %11s %11s %11s\n", "body", "gap/a", "nearest", "velocity", "ang.vel",
         "stresslet");
  for (int k = 0; k < show; k++) {
    const int i = order[k];
    printf("%6d %9.3g %-18s", i + 1, st->body[i].gap / p->radius[i], st->body[i].nearest);
    for (int q = 0; q < CROSSVAL_NQ; q++) {
      const json_t *rel = json_object_get(json_object_get(pair, crossval_quantity_name(q)), "rel");
      const json_t *v = json_array_get(rel, (size_t)i);
      if (json_is_number(v))
        printf(" %11.3e", json_number_value(v));
      else
        printf(" %11s", "-");
    }
    printf("\n");
  }
  free(order);
}

/* verify_frameK.h5: the gaps, each run's motion and the per-body differences (finite only:
 * a gap with nothing near is written as -1). */
static int verify_write_h5(susp_ctx *ctx, const verify_state *st, const json_t *errors,
                           const char *path) {
  const int n = st->fr.n;
  const size_t d1[1] = {(size_t)n}, d3[2] = {(size_t)n, 3}, d5[2] = {(size_t)n, 5};
  susp_h5 *f = NULL;
  SUSP_CALL(ctx, susp_h5_open(ctx, path, SUSP_H5_CREATE, &f));
  double *g = NULL;
  int rc = susp_calloc(ctx, 2 * (size_t)n, sizeof(double), &g);
  for (int i = 0; !rc && i < n; i++) {
    const double a = st->prod_scene->particles->radius[i];
    g[i] = isfinite(st->body[i].gap) ? st->body[i].gap : -1.0;
    g[n + i] = isfinite(st->body[i].gap) ? st->body[i].gap / a : -1.0;
  }
  if (!rc) rc = susp_h5_attr_set_string(f, "/", "format", "susp-verify");
  if (!rc) rc = susp_h5_attr_set_string(f, "/", "run", st->args.run_path);
  if (!rc) rc = susp_h5_attr_set_int(f, "/", "frame", st->fr.index);
  if (!rc) rc = susp_h5_attr_set_int(f, "/", "step", st->fr.step);
  if (!rc) rc = susp_h5_attr_set_double(f, "/", "time", st->fr.time);
  if (!rc) rc = susp_h5_attr_set_string(f, "/", "note", st->note);
  if (!rc) rc = susp_h5_write_double(f, "/bodies/position", 2, d3, st->fr.pos);
  if (!rc) rc = susp_h5_write_double(f, "/bodies/radius", 1, d1, st->prod_scene->particles->radius);
  if (!rc) rc = susp_h5_write_double(f, "/bodies/gap", 1, d1, g);
  if (!rc) rc = susp_h5_write_double(f, "/bodies/gap_over_radius", 1, d1, g + n);
  for (int r = 0; !rc && r < VERIFY_NRUNS; r++) {
    const crossval_run *x = &st->runs[r];
    if (!st->have[r]) continue;
    char grp[96];
    snprintf(grp, sizeof grp, "/runs/%s", x->label);
    rc = susp_h5_group(f, grp);
    if (!rc) rc = susp_h5_attr_set_string(f, grp, "backend", x->backend);
    if (!rc) rc = susp_h5_attr_set_string(f, grp, "problem", x->problem);
    for (int q = 0; !rc && q < CROSSVAL_NQ; q++) {
      const double *v = crossval_quantity(x, q);
      if (!v) continue;
      char ds[160];
      snprintf(ds, sizeof ds, "%s/%s", grp, crossval_quantity_name(q));
      rc = susp_h5_write_double(f, ds, 2, q == 2 ? d5 : d3, v);
    }
  }
  /* per quantity the differences of production (or replay) against the reference */
  for (int q = 0; !rc && q < CROSSVAL_NQ; q++) {
    const json_t *e = json_object_get(errors, crossval_quantity_name(q));
    if (!json_is_object(e)) continue;
    char grp[96];
    snprintf(grp, sizeof grp, "/errors/%s", crossval_quantity_name(q));
    for (int k = 0; !rc && k < 2; k++) {
      const char *arr = k ? "rel" : "abs";
      const json_t *a = json_object_get(e, arr);
      for (int i = 0; i < n; i++) {
        const json_t *v = json_array_get(a, (size_t)i);
        g[i] = json_is_number(v) ? json_number_value(v) : 0.0;
      }
      char ds[128];
      snprintf(ds, sizeof ds, "%s/%s", grp, arr);
      rc = susp_h5_write_double(f, ds, 1, d1, g);
    }
    static const char *const keys[] = {"worst_abs", "worst_rel", "rms_abs", "rms_rel"};
    for (int k = 0; !rc && k < 4; k++)
      rc = susp_h5_attr_set_double(f, grp, keys[k], json_number_value(json_object_get(e, keys[k])));
  }
  susp_free(&g);
  const int rc_close = susp_h5_close(&f);
  SUSP_CALL(ctx, rc);
  SUSP_CALL(ctx, rc_close);
  return SUSP_OK;
}

/* Append (or replace: same file) this verification in the run's summary.json, written to a
 * temporary file and renamed over it. Nothing else of the run is touched. */
static int verify_update_summary(susp_ctx *ctx, const verify_state *st, const char *json_name,
                                 const char *h5_name, double summary[CROSSVAL_NQ][2]) {
  char run_dir[VERIFY_PATH_LEN], path[VERIFY_PATH_LEN + 16], tmp[VERIFY_PATH_LEN + 32];
  verify_dir_of(st->args.run_path, run_dir, sizeof run_dir);
  snprintf(path, sizeof path, "%s/summary.json", run_dir);
  json_t *root = json_load_file(path, 0, NULL);
  if (!json_is_object(root)) {
    json_decref(root);
    susp_log_warn(ctx, "verify: no summary.json beside %s: nothing to reference the result from",
                  st->args.run_path);
    return SUSP_OK;
  }
  json_t *list = json_object_get(root, "verifications");
  if (!json_is_array(list)) {
    list = json_array();
    json_object_set_new(root, "verifications", list);
  }
  for (size_t k = json_array_size(list); k-- > 0;) {
    const json_t *file = json_object_get(json_array_get(list, k), "json");
    if (json_is_string(file) && strcmp(json_string_value(file), json_name) == 0)
      json_array_remove(list, k);
  }
  json_t *e = json_pack("{s:i,s:I,s:f,s:s,s:s,s:s,s:s}", "frame", st->fr.index, "step",
                        (json_int_t)st->fr.step, "time", st->fr.time, "reference_backend",
                        st->runs[RUN_REFERENCE].backend, "json", json_name, "h5", h5_name,
                        "against", st->have[RUN_PRODUCTION] ? "stored" : "replay");
  for (int q = 0; q < CROSSVAL_NQ; q++) {
    char key[64];
    snprintf(key, sizeof key, "%s_worst_rel", crossval_quantity_name(q));
    json_object_set_new(e, key, isfinite(summary[q][0]) ? json_real(summary[q][0]) : json_null());
    snprintf(key, sizeof key, "%s_rms_rel", crossval_quantity_name(q));
    json_object_set_new(e, key, isfinite(summary[q][1]) ? json_real(summary[q][1]) : json_null());
  }
  json_array_append_new(list, e);
  snprintf(tmp, sizeof tmp, "%s.verify.tmp", path);
  int rc = crossval_json_write(ctx, root, tmp);
  json_decref(root);
  SUSP_CALL(ctx, rc);
  SUSP_CHECK(ctx, rename(tmp, path) == 0, SUSP_ERR_SYSTEM, "cannot rename '%s' to '%s': %s", tmp,
             path, strerror(errno));
  return SUSP_OK;
}

static int verify_write(susp_ctx *ctx, verify_state *st) {
  const int n = st->fr.n;
  const susp_particles *p = st->prod_scene->particles;
  const int against = st->have[RUN_PRODUCTION] ? RUN_PRODUCTION : RUN_REPLAY;
  json_t *root = json_object();
  json_object_set_new(root, "run", json_string(st->args.run_path));
  json_object_set_new(root, "case", json_string(st->case_args.case_path));
  json_object_set_new(root, "frame", json_integer(st->fr.index));
  json_object_set_new(root, "step", json_integer(st->fr.step));
  json_object_set_new(root, "time", json_real(st->fr.time));
  json_object_set_new(root, "particles", json_integer(n));
  json_object_set_new(root, "production_backend", json_string(st->prod_backend));
  json_object_set_new(root, "reference_backend", json_string(st->runs[RUN_REFERENCE].backend));
  json_object_set_new(root, "velocities_stored", json_boolean(st->have[RUN_PRODUCTION]));
  json_object_set_new(root, "errors_of", json_string(st->runs[against].label));
  json_object_set_new(root, "note", json_string(st->note));
  json_t *bodies = json_array();
  for (int i = 0; i < n; i++) {
    const double gap = st->body[i].gap;
    json_array_append_new(bodies,
                          json_pack("{s:i,s:[f,f,f],s:f,s:o,s:o,s:s}", "index", i, "position",
                                    st->fr.pos[3 * i], st->fr.pos[3 * i + 1], st->fr.pos[3 * i + 2],
                                    "radius", p->radius[i], "gap",
                                    isfinite(gap) ? json_real(gap) : json_null(), "gap_over_radius",
                                    isfinite(gap) ? json_real(gap / p->radius[i]) : json_null(),
                                    "nearest", st->body[i].nearest));
  }
  json_object_set_new(root, "bodies", bodies);
  json_t *runs = json_array();
  for (int r = 0; r < VERIFY_NRUNS; r++)
    if (st->have[r]) json_array_append_new(runs, crossval_run_json(&st->runs[r], n));
  json_object_set_new(root, "runs", runs);
  const int rank0 = susp_ctx_rank(ctx) == 0;
  if (rank0) {
    printf("susp verify %s frame %d (step %ld, t = %.6g): %d particle%s, production %s, "
           "reference %s\n",
           st->args.run_path, st->fr.index, st->fr.step, st->fr.time, n, n == 1 ? "" : "s",
           st->prod_backend, st->runs[RUN_REFERENCE].backend);
    crossval_print_runs(st->runs + (st->have[RUN_PRODUCTION] ? 0 : 1),
                        VERIFY_NRUNS - (st->have[RUN_PRODUCTION] ? 0 : 1));
    if (!st->have[RUN_REPLAY]) printf("(production: the velocities stored in the frame)\n");
    printf("note: %s\n", st->note);
    printf("\n%-24s %-17s %10s %10s %10s %6s %9s\n", "errors", "quantity", "worst rel", "rms rel",
           "worst abs", "body", "gap/a");
    printf("%s vs reference\n", st->runs[against].label);
  }
  double summary[CROSSVAL_NQ][2];
  json_t *errors = verify_pair(st, against, RUN_REFERENCE, summary);
  json_object_set_new(root, "errors", errors);
  if (st->have[RUN_PRODUCTION] && st->have[RUN_REPLAY]) {
    if (rank0) printf("production (stored) vs replay\n");
    json_object_set_new(root, "stored_vs_replay",
                        verify_pair(st, RUN_PRODUCTION, RUN_REPLAY, NULL));
  }
  if (rank0) verify_print_bodies(st, errors);
  int rc = SUSP_OK;
  if (rank0) {
    char json_name[64], h5_name[64], path[VERIFY_PATH_LEN + 80];
    snprintf(json_name, sizeof json_name, "verify_frame%d.json", st->fr.index);
    snprintf(h5_name, sizeof h5_name, "verify_frame%d.h5", st->fr.index);
    rc = susp_app_make_dir(ctx, st->out_dir);
    snprintf(path, sizeof path, "%s/%s", st->out_dir, json_name);
    if (!rc) rc = crossval_json_write(ctx, root, path);
    if (!rc) printf("\nwrote %s\n", path);
    snprintf(path, sizeof path, "%s/%s", st->out_dir, h5_name);
    if (!rc) rc = verify_write_h5(ctx, st, errors, path);
    if (!rc) printf("wrote %s\n", path);
    char run_dir[VERIFY_PATH_LEN];
    verify_dir_of(st->args.run_path, run_dir, sizeof run_dir);
    /* the summary refers to files beside the run only */
    if (!rc && strcmp(run_dir, st->out_dir) == 0)
      rc = verify_update_summary(ctx, st, json_name, h5_name, summary);
  } else {
    /* the other ranks still write nothing but take part in nothing collective here */
    rc = SUSP_OK;
  }
  json_decref(root);
  SUSP_CALL(ctx, susp_h5_agree(ctx, rc));
  return SUSP_OK;
}

static int verify_main(susp_ctx *ctx, int argc, char **argv, verify_state *st) {
  SUSP_CALL(ctx, verify_parse(ctx, argc, argv, &st->args));
  SUSP_CALL(ctx, verify_open_run(ctx, &st->args, &st->fr));
  if (st->args.app.out_dir)
    snprintf(st->out_dir, sizeof st->out_dir, "%s", st->args.app.out_dir);
  else
    verify_dir_of(st->args.run_path, st->out_dir, sizeof st->out_dir);
  SUSP_CALL(ctx, verify_load_production(ctx, st));
  SUSP_CALL(ctx, verify_solve(ctx, st));
  SUSP_CALL(ctx, verify_write(ctx, st));
  return SUSP_OK;
}

int susp_cmd_verify(susp_ctx *ctx, int argc, char **argv) {
  if (susp_app_help_requested(ctx, argc, argv, susp_cmd_verify_help)) return 0;
  verify_state st;
  memset(&st, 0, sizeof st);
  const int rc = verify_main(ctx, argc, argv, &st);
  verify_state_free(&st);
  return rc ? susp_app_fail(ctx) : 0;
}
