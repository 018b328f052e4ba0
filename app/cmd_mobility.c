/* susp mobility CASE [--set key=value ...]: one mobility solve at the case's initial
 * configuration; prints JSON (velocities, angular velocities, stresslets, solver statistics,
 * timings) on stdout. */
#include <jansson.h>
#include <stdio.h>

#include "commands.h"
#include "integrate.h"

/* [n][k] row-major values as a JSON array of n rows (commands.h). */
json_t *susp_app_json_rows(const double *a, int n, int k) {
  json_t *arr = json_array();
  for (int i = 0; i < n; i++) {
    json_t *row = json_array();
    for (int c = 0; c < k; c++)
      json_array_append_new(row, json_real(a[k * i + c]));
    json_array_append_new(arr, row);
  }
  return arr;
}

static json_t *mobility_json(const susp_ctx *ctx, const susp_scene *s,
                             const susp_step_report *rep) {
  json_t *root = json_object();
  json_object_set_new(root, "backend", json_string(s->backend));
  char eff[256];
  susp_effects_format(s->effects, eff, sizeof eff);
  json_object_set_new(root, "effects", json_string(eff));
  json_object_set_new(root, "particles", json_integer(s->particles->n));
  json_object_set_new(root, "velocity", susp_app_json_rows(rep->vel, s->particles->n, 3));
  json_object_set_new(root, "angular_velocity", susp_app_json_rows(rep->omega, s->particles->n, 3));
  json_object_set_new(root, "force", susp_app_json_rows(rep->force, s->particles->n, 3));
  if (rep->stresslet)
    json_object_set_new(root, "stresslet", susp_app_json_rows(rep->stresslet, s->particles->n, 5));
  json_t *solver = json_object();
  json_object_set_new(solver, "reason", json_string(susp_solver_reason_name(rep->stats.reason)));
  json_object_set_new(solver, "iterations", json_integer(rep->stats.iterations));
  json_object_set_new(solver, "residual", json_real(rep->stats.residual));
  json_object_set_new(root, "solver", solver);
  json_t *timers = json_object();
  for (int i = 0; i < susp_timer_count(ctx); i++) {
    const susp_timer_entry e = susp_timer_get(ctx, i);
    json_object_set_new(timers, e.phase,
                        json_pack("{s:f,s:I}", "seconds", e.seconds, "count", (json_int_t)e.count));
  }
  json_object_set_new(root, "timers", timers);
  return root;
}

int susp_cmd_mobility(susp_ctx *ctx, int argc, char **argv) {
  susp_app_args args;
  if (susp_app_parse_args(ctx, argc, argv, 0, &args)) return susp_app_fail(ctx);
  susp_options *opts = NULL;
  susp_scene *scene = NULL;
  const susp_backend_ops *ops = NULL;
  susp_backend *backend = NULL;
  susp_integrator *integ = NULL;
  int rc = susp_app_load(ctx, &args, &opts, &scene, &ops);
  if (!rc) rc = susp_backend_setup(ctx, ops, scene, opts, &backend);
  if (!rc) rc = susp_integrator_create(ctx, scene, backend, &integ);
  if (!rc) rc = susp_integrator_evaluate(integ);
  int code = rc ? susp_app_fail(ctx) : 0;
  if (!rc && susp_ctx_rank(ctx) == 0) {
    json_t *root = mobility_json(ctx, scene, susp_integrator_report(integ));
    json_dumpf(root, stdout, JSON_INDENT(1) | JSON_REAL_PRECISION(17));
    printf("\n");
    json_decref(root);
  }
  susp_integrator_destroy(&integ);
  susp_backend_destroy(&backend);
  susp_scene_destroy(&scene);
  susp_options_destroy(&opts);
  return code;
}
