/* The susp subcommands and what they share. Each command returns a process exit code
 * (0 ok, 1 other failure, 2 bad input, 3 run-time failure). */
#ifndef SUSP_APP_COMMANDS_H
#define SUSP_APP_COMMANDS_H

#include <jansson.h>
#include <stdio.h>

#include "backend.h"
#include "context.h"
#include "options.h"
#include "scene.h"

typedef struct susp_command {
  const char *name;
  const char *usage; /* one line */
  int (*run)(susp_ctx *ctx, int argc, char **argv);
} susp_command;

int susp_cmd_version(susp_ctx *ctx, int argc, char **argv);
int susp_cmd_help(susp_ctx *ctx, int argc, char **argv);
int susp_cmd_check(susp_ctx *ctx, int argc, char **argv);
int susp_cmd_run(susp_ctx *ctx, int argc, char **argv);
int susp_cmd_mobility(susp_ctx *ctx, int argc, char **argv);
int susp_cmd_resistance(susp_ctx *ctx, int argc, char **argv);
int susp_cmd_compare(susp_ctx *ctx, int argc, char **argv);
int susp_cmd_verify(susp_ctx *ctx, int argc, char **argv);
int susp_cmd_plan(susp_ctx *ctx, int argc, char **argv);
/* The long help of `susp compare` and `susp verify` (also `susp help compare|verify`). */
void susp_cmd_compare_help(FILE *f);
void susp_cmd_verify_help(FILE *f);
void susp_cmd_plan_help(FILE *f);

/* Print the error recorded in ctx (rank 0) and return its exit code. */
int susp_app_fail(susp_ctx *ctx);
/* 1 (after help(stdout) on rank 0) if an argument after the command is --help or -h. */
int susp_app_help_requested(susp_ctx *ctx, int argc, char **argv, void (*help)(FILE *));

/* Most extra active modules a command may name (susp_app_args.active_extra). */
enum { SUSP_APP_ACTIVE_EXTRA_MAX = 8 };

/* Command-line arguments shared by run/check/mobility/compare. */
typedef struct susp_app_args {
  const char *case_path;
  /* the case's text itself (susp verify: a run's stored case), read instead of the file
   * case_path, which then only names it (messages, the folder of relative paths); or NULL */
  const char *case_text;
  const char *out_dir; /* --out, or NULL */
  const char *restart; /* --restart, or NULL */
  int strict;          /* --strict: a key no active module reads is an input error */
  int nsets;
  const char *sets[64]; /* --set key=value */
  /* option modules read although the chosen backend does not own them (compare: every
   * compared backend's), so their keys are not reported as unused; 0 for run/check/mobility */
  int nactive_extra;
  const char *active_extra[SUSP_APP_ACTIVE_EXTRA_MAX];
} susp_app_args;

int susp_app_parse_args(susp_ctx *ctx, int argc, char **argv, int allow_restart,
                        susp_app_args *args);

/* Mark the option module of backend `name` (NULL: of every backend in the registry) active in
 * args, so that its keys are not reported as unused (compare, verify, plan). */
void susp_app_activate_backend(susp_app_args *args, const char *name);

/* Create the option store with every module's table (shared layer and built backends). */
int susp_app_options_create(susp_ctx *ctx, susp_options **opts);

/* Options from the case file and overrides, the scene resolved and checked, the backend chosen
 * from the registry (by name and domain) and checked against the scene, and keys of modules
 * the case does not use reported (warnings; errors with --strict). All problems are input
 * errors (exit 2). */
int susp_app_load(susp_ctx *ctx, const susp_app_args *args, susp_options **opts, susp_scene **scene,
                  const susp_backend_ops **ops);

/* The first half of susp_app_load: options from the case file and overrides, the scene
 * resolved and checked (no backend chosen yet). Problems are input errors (exit 2). */
/* [n][k] row-major values as a JSON array of n arrays of k numbers (cmd_mobility.c). */
json_t *susp_app_json_rows(const double *a, int n, int k);

int susp_app_load_scene(susp_ctx *ctx, const susp_app_args *args, susp_options **opts,
                        susp_scene **scene);

/* Report keys given for modules the case does not use (warnings; SUSP_ERR_INPUT with
 * args->strict): active are the shared layer, the registry, the row's backend and
 * args->active_extra. */
int susp_app_check_unused(const susp_app_args *args, const susp_options *opts,
                          const susp_backend_entry *row);

/* mkdir -p (SUSP_ERR_SYSTEM naming the directory on failure). */
int susp_app_make_dir(susp_ctx *ctx, const char *path);

#endif
