/* susp help [KEY-PREFIX]: every option with type, default, bounds and one-line help. A prefix
 * that matches no key is an input error (exit 2) naming the closest keys and sections. */
#include <stdio.h>
#include <string.h>

#include "commands.h"

/* No key starts with `topic`: an input error with the close matches. */
static int help_unknown_topic(susp_ctx *ctx, const susp_options *opts, const char *topic) {
  char near[512];
  const int n = susp_options_suggest(opts, topic, near, sizeof near);
  const int rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                                  "no option key starts with '%s'%s%s%s", topic,
                                  n ? " (did you mean: " : "", n ? near : "", n ? "?)" : "");
  susp_error_hint(ctx, "'susp help' lists every key; a topic is a key prefix such as 'time' or "
                       "'fcm.grid'");
  return rc;
}

int susp_cmd_help(susp_ctx *ctx, int argc, char **argv) {
  susp_options *opts = NULL;
  if (susp_app_options_create(ctx, &opts)) return susp_app_fail(ctx);
  if (argc > 2) {
    susp_options_destroy(&opts);
    susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                     "susp help takes one key prefix, got %d arguments", argc - 1);
    return susp_app_fail(ctx);
  }
  const char *prefix = argc > 1 ? argv[1] : NULL;
  if (prefix && (strcmp(prefix, "compare") == 0 || strcmp(prefix, "verify") == 0)) {
    /* a command with a long help, not a key */
    susp_options_destroy(&opts);
    if (susp_ctx_rank(ctx) == 0)
      (strcmp(prefix, "compare") == 0 ? susp_cmd_compare_help : susp_cmd_verify_help)(stdout);
    return 0;
  }
  if (prefix && susp_options_count_prefix(opts, prefix) == 0) {
    help_unknown_topic(ctx, opts, prefix);
    susp_options_destroy(&opts);
    return susp_app_fail(ctx);
  }
  if (susp_ctx_rank(ctx) == 0) {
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
