/* susp help [KEY-PREFIX]: every option with type, default, bounds and one-line help. */
#include <stdio.h>

#include "commands.h"

int susp_cmd_help(susp_ctx *ctx, int argc, char **argv) {
  susp_options *opts = NULL;
  if (susp_app_options_create(ctx, &opts)) return susp_app_fail(ctx);
  if (susp_ctx_rank(ctx) == 0) {
    const char *prefix = argc > 1 ? argv[1] : NULL;
    if (!prefix) {
      printf(
          "Case files are INI: [section] then key = value; `--set section.key=value` overrides.\n");
      printf("Keys (type, default, range, help):\n\n");
    }
    susp_options_print_help(opts, prefix, stdout);
  }
  susp_options_destroy(&opts);
  return 0;
}
