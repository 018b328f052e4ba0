/* susp plan CASE [--set key=value ...] [--out DIR]: before anything runs, for each backend that
 * can run the case, the predicted error, memory and seconds per step at the case's settings and
 * the cheapest settings that meet scene.tolerance, and the backend scene.backend = auto would
 * choose, with the reason (plan.h; docs/cross_validation.md "susp plan"). Writes plan.json into
 * the output directory. Exit 2 for bad input (file/line/key). */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "commands.h"
#include "crossval.h"
#include "plan.h"

/* A finite number, or null (a setting that fits nowhere has infinite figures). */
static json_t *plan_number(double x) {
  return isfinite(x) ? json_real(x) : json_null();
}

static json_t *plan_json(const susp_plan *p, const char *case_path, const char *named) {
  json_t *root = json_object();
  json_object_set_new(root, "case", json_string(case_path));
  json_object_set_new(root, "tolerance", json_real(p->tolerance));
  json_object_set_new(root, "particles", json_integer(p->n));
  json_object_set_new(root, "volume_fraction", json_real(p->phi));
  json_object_set_new(root, "min_gap_over_radius", plan_number(p->min_gap_over_radius));
  json_object_set_new(root, "needs_gmls", json_boolean(p->needs_gmls));
  json_object_set_new(root, "case_backend", json_string(named));
  json_object_set_new(root, "choice", json_string(p->choice >= 0 ? p->b[p->choice].name : "self"));
  json_object_set_new(root, "reason", json_string(p->reason));
  json_t *bs = json_array();
  for (int k = 0; k < p->nbackends; k++) {
    const susp_plan_backend *b = &p->b[k];
    json_t *o = json_object();
    json_object_set_new(o, "backend", json_string(b->name));
    json_object_set_new(o, "runnable", json_boolean(b->runnable));
    if (!b->runnable) {
      json_object_set_new(o, "reason", json_string(b->why_not));
    } else {
      json_object_set_new(o, "case_error", plan_number(b->case_error));
      json_object_set_new(o, "case_seconds_per_step", plan_number(b->case_seconds));
      json_object_set_new(o, "case_memory_bytes", plan_number(b->case_memory));
      json_object_set_new(o, "meets_tolerance", json_boolean(b->meets));
      json_object_set_new(o, "settings", json_string(b->settings));
      json_object_set_new(o, "error", plan_number(b->error));
      json_object_set_new(o, "seconds_per_step", plan_number(b->seconds));
      json_object_set_new(o, "memory_bytes", plan_number(b->memory));
      json_object_set_new(o, "detail", json_string(b->detail));
    }
    json_array_append_new(bs, o);
  }
  json_object_set_new(root, "backends", bs);
  return root;
}

void susp_cmd_plan_help(FILE *f) {
  fprintf(f, "usage: susp plan CASE [--set key=value ...] [--out DIR]\n"
             "For each backend that can run the case: the predicted error, memory and seconds "
             "per step\nat the case's settings and the cheapest settings that meet "
             "scene.tolerance; the backend\nscene.backend = auto chooses and why. Writes "
             "DIR/plan.json. docs/cross_validation.md.\n");
}

int susp_cmd_plan(susp_ctx *ctx, int argc, char **argv) {
  if (susp_app_help_requested(ctx, argc, argv, susp_cmd_plan_help)) return 0;
  susp_app_args args;
  if (susp_app_parse_args(ctx, argc, argv, 0, &args)) return susp_app_fail(ctx);
  susp_app_activate_backend(&args, NULL); /* every backend's keys are read: the plan weighs all */
  susp_options *opts = NULL;
  susp_scene *scene = NULL;
  if (susp_app_load_scene(ctx, &args, &opts, &scene)) return susp_app_fail(ctx);
  susp_plan plan;
  int rc = susp_plan_make(ctx, scene, opts, &plan);
  const char *named = susp_options_get_choice_word(opts, "scene.backend");
  if (!rc && susp_ctx_rank(ctx) == 0) {
    printf("susp plan %s\n", args.case_path);
    susp_plan_print(&plan, stdout);
    if (strcmp(named, "auto") != 0)
      printf("case       names scene.backend = %s (auto would choose %s)\n", named,
             plan.choice >= 0 ? plan.b[plan.choice].name : "self");
    json_t *root = plan_json(&plan, args.case_path, named);
    char path[sizeof scene->out_dir + 16];
    snprintf(path, sizeof path, "%s/plan.json", scene->out_dir);
    rc = susp_app_make_dir(ctx, scene->out_dir);
    if (!rc) rc = crossval_json_write(ctx, root, path);
    json_decref(root);
    if (!rc) printf("wrote %s\n", path);
  }
  susp_scene_destroy(&scene);
  susp_options_destroy(&opts);
  return rc ? susp_app_fail(ctx) : 0;
}
