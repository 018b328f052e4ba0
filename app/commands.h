/* The susp subcommands and what they share. Each command returns a process exit code
 * (0 ok, 1 other failure, 2 bad input, 3 run-time failure). */
#ifndef SUSP_APP_COMMANDS_H
#define SUSP_APP_COMMANDS_H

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

/* Print the error recorded in ctx (rank 0) and return its exit code. */
int susp_app_fail(susp_ctx *ctx);

/* Command-line arguments shared by run/check/mobility. */
typedef struct susp_app_args {
  const char *case_path;
  const char *out_dir; /* --out, or NULL */
  const char *restart; /* --restart, or NULL */
  int strict;          /* --strict: a key no active module reads is an input error */
  int nsets;
  const char *sets[64]; /* --set key=value */
} susp_app_args;

int susp_app_parse_args(susp_ctx *ctx, int argc, char **argv, int allow_restart,
                        susp_app_args *args);

/* Create the option store with every module's table (shared layer and built backends). */
int susp_app_options_create(susp_ctx *ctx, susp_options **opts);

/* Options from the case file and overrides, the scene resolved and checked, the backend chosen
 * from the registry (by name and domain) and checked against the scene, and keys of modules
 * the case does not use reported (warnings; errors with --strict). All problems are input
 * errors (exit 2). */
int susp_app_load(susp_ctx *ctx, const susp_app_args *args, susp_options **opts, susp_scene **scene,
                  const susp_backend_ops **ops);

#endif
