/* susp: particles suspended in Stokes flow. Entry point and subcommand dispatch. */
#include <mpi.h>
#include <stdio.h>
#include <string.h>

#include "commands.h"

static const susp_command commands[] = {
    {"run", "susp run CASE [--set key=value ...] [--out DIR] [--restart CHECKPOINT] [--log LEVEL]",
     susp_cmd_run},
    {"mobility", "susp mobility CASE [--set key=value ...]   one mobility solve, JSON on stdout",
     susp_cmd_mobility},
    {"compare",
     "susp compare CASE [--backends fcm,gmls] [--refine] [--set ...]   cross-validate backends "
     "(compare.json; --help)",
     susp_cmd_compare},
    {"verify",
     "susp verify RUN.h5 --frame K [--backend fcm|gmls] [--set ...]   re-solve a stored frame at "
     "high fidelity (verify_frameK.json; --help)",
     susp_cmd_verify},
    {"plan",
     "susp plan CASE [--set ...]   predicted error, memory, cost per backend; auto's choice",
     susp_cmd_plan},
    {"check", "susp check CASE [--set key=value ...]   validate and show what would be computed",
     susp_cmd_check},
    {"help",
     "susp help [KEY-PREFIX]       the options (type, default, bounds, help) under a prefix",
     susp_cmd_help},
    {"version", "susp version | --version     version, git hash, build flags, backends",
     susp_cmd_version},
    {"resistance",
     "susp resistance --lambda L --gap XI   two-sphere resistance functions (JSON; --help)",
     susp_cmd_resistance},
};
enum { NCOMMANDS = sizeof commands / sizeof commands[0] };

static void print_usage(FILE *f) {
  fprintf(f, "usage:\n");
  for (int i = 0; i < NCOMMANDS; i++)
    fprintf(f, "  %s\n", commands[i].usage);
  fprintf(f, "--log quiet|warn|info|debug sets how much is logged (debug adds error tracebacks).\n"
             "Exit codes: 0 ok, 1 other failure, 2 bad input, 3 failure while running.\n");
}

int susp_app_fail(susp_ctx *ctx) {
  int code = susp_error_code_get(ctx);
  if (susp_ctx_rank(ctx) == 0) susp_error_print(ctx);
  return susp_error_exit_code(code ? code : SUSP_ERR_INTERNAL);
}

int susp_app_help_requested(susp_ctx *ctx, int argc, char **argv, void (*help)(FILE *)) {
  for (int i = 1; i < argc; i++)
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      if (susp_ctx_rank(ctx) == 0) help(stdout);
      return 1;
    }
  return 0;
}

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  int exit_code = 1;
  susp_ctx *ctx = NULL;
  if (susp_ctx_create(MPI_COMM_WORLD, &ctx)) {
    fprintf(stderr, "susp: cannot create the context\n");
    MPI_Finalize();
    return 1;
  }
  if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
    if (susp_ctx_rank(ctx) == 0) print_usage(argc < 2 ? stderr : stdout);
    exit_code = argc < 2 ? 2 : 0;
  } else {
    const susp_command *cmd = NULL;
    /* --version is the usual spelling of the version command */
    const char *name = strcmp(argv[1], "--version") == 0 ? "version" : argv[1];
    for (int i = 0; i < NCOMMANDS; i++)
      if (strcmp(name, commands[i].name) == 0) cmd = &commands[i];
    if (cmd) {
      exit_code = cmd->run(ctx, argc - 1, argv + 1);
    } else {
      if (susp_ctx_rank(ctx) == 0) {
        fprintf(stderr, "susp: unknown command '%s'\n", argv[1]);
        print_usage(stderr);
      }
      exit_code = 2;
    }
  }
  susp_ctx_destroy(&ctx);
  MPI_Finalize();
  return exit_code;
}
