/* susp help [KEY-PREFIX]: every option with type, default, bounds and one-line help. */
#include <stdio.h>
#include <string.h>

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
    if (!prefix || strncmp("scene.backend", prefix, strlen(prefix)) == 0) {
      /* every registry row: what it serves, whether it is built, how to enable it if not */
      const susp_backend_entry *rows = NULL;
      const int n = susp_backend_registry(&rows);
      printf("    backends (registry rows):\n");
      for (int r = 0; r < n; r++) {
        const susp_backend_ops *ops = rows[r].ops ? rows[r].ops() : NULL;
        printf("      %-5s %-9s %s%s\n", rows[r].name, rows[r].variant,
               ops ? ops->description : "not built: ", ops ? "" : rows[r].enable_hint);
      }
    }
  }
  susp_options_destroy(&opts);
  return 0;
}
