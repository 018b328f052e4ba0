/* What run, check and mobility share: arguments, options, scene and backend selection. */
/* fmemopen (POSIX.1-2008) for a case given as text */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "commands.h"
#include "plan.h"

int susp_app_parse_args(susp_ctx *ctx, int argc, char **argv, int allow_restart, susp_app_args *a) {
  memset(a, 0, sizeof *a);
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    const int has_value = i + 1 < argc;
    if (strcmp(arg, "--set") == 0) {
      SUSP_CHECK(ctx, has_value, SUSP_ERR_INPUT, "--set needs key=value");
      SUSP_CHECK(ctx, a->nsets < 64, SUSP_ERR_INPUT, "too many --set options (64 at most)");
      a->sets[a->nsets++] = argv[++i];
    } else if (strcmp(arg, "--out") == 0) {
      SUSP_CHECK(ctx, has_value, SUSP_ERR_INPUT, "--out needs a directory");
      a->out_dir = argv[++i];
    } else if (strcmp(arg, "--log") == 0) {
      SUSP_CHECK(ctx, has_value, SUSP_ERR_INPUT, "--log needs quiet, warn, info or debug");
      static const char *const levels[] = {"quiet", "warn", "info", "debug"};
      const char *want = argv[++i];
      int level = -1;
      for (int k = 0; k < 4; k++)
        if (strcmp(want, levels[k]) == 0) level = k;
      SUSP_CHECK(ctx, level >= 0, SUSP_ERR_INPUT, "--log %s: expected quiet, warn, info or debug",
                 want);
      susp_ctx_set_log_level(ctx, (susp_log_level)level);
    } else if (strcmp(arg, "--strict") == 0) {
      a->strict = 1;
    } else if (strcmp(arg, "--restart") == 0 && allow_restart) {
      SUSP_CHECK(ctx, has_value, SUSP_ERR_INPUT, "--restart needs a checkpoint file");
      a->restart = argv[++i];
    } else if (arg[0] == '-') {
      return susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                              "unknown argument '%s'", arg);
    } else {
      SUSP_CHECK(ctx, !a->case_path, SUSP_ERR_INPUT, "only one case file may be given ('%s', '%s')",
                 a->case_path, arg);
      a->case_path = arg;
    }
  }
  SUSP_CHECK(ctx, a->case_path, SUSP_ERR_INPUT, "no case file given");
  return SUSP_OK;
}

void susp_app_activate_backend(susp_app_args *a, const char *name) {
  const susp_backend_entry *rows = NULL;
  const int nrows = susp_backend_registry(&rows);
  for (int r = 0; r < nrows; r++) {
    const susp_opt_table *t = rows[r].options ? rows[r].options() : NULL;
    if (!t || (name && strcmp(rows[r].name, name) != 0)) continue;
    int dup = 0;
    for (int k = 0; k < a->nactive_extra; k++)
      dup |= strcmp(a->active_extra[k], t->module) == 0;
    if (!dup && a->nactive_extra < SUSP_APP_ACTIVE_EXTRA_MAX)
      a->active_extra[a->nactive_extra++] = t->module;
  }
}

int susp_app_options_create(susp_ctx *ctx, susp_options **opts) {
  const susp_opt_table *tables[32];
  const int n = susp_backend_all_option_tables(tables, 32);
  SUSP_CALL(ctx, susp_options_create(ctx, tables, n, opts));
  return SUSP_OK;
}

/* Keys given for a module the case does not use: the shared layer and the registry are always
 * active, a backend's own table only when that backend runs (e.g. gmls.* on an FCM case), plus
 * the modules in a->active_extra (susp compare: every compared backend's). */
int susp_app_check_unused(const susp_app_args *a, const susp_options *opts,
                          const susp_backend_entry *row) {
  const susp_opt_table *const *common = NULL;
  const int ncommon = susp_scene_option_tables(&common);
  const char *active[40 + SUSP_APP_ACTIVE_EXTRA_MAX];
  int n = 0;
  for (int i = 0; i < ncommon && n < 38; i++)
    active[n++] = common[i]->module;
  active[n++] = susp_backend_option_table()->module;
  const susp_opt_table *own = row->options ? row->options() : NULL;
  if (own) active[n++] = own->module;
  for (int i = 0; i < a->nactive_extra && i < SUSP_APP_ACTIVE_EXTRA_MAX; i++)
    active[n++] = a->active_extra[i];
  char why[64];
  snprintf(why, sizeof why, "backend %s", row->name);
  return susp_options_check_unused(opts, active, n, why, a->strict);
}

int susp_app_load_scene(susp_ctx *ctx, const susp_app_args *a, susp_options **opts,
                        susp_scene **scene) {
  *opts = NULL;
  *scene = NULL;
  int rc = susp_app_options_create(ctx, opts);
  if (!rc && a->case_text) {
    FILE *f = fmemopen((void *)a->case_text, strlen(a->case_text), "r");
    rc = f ? susp_options_read_stream(*opts, f, a->case_path)
           : susp_error_raise(ctx, SUSP_ERR_SYSTEM, __FILE__, __LINE__, __func__,
                              "cannot read the case text of '%s': %s", a->case_path,
                              strerror(errno));
    if (f) fclose(f);
  } else if (!rc) {
    rc = susp_options_read_file(*opts, a->case_path);
  }
  for (int i = 0; !rc && i < a->nsets; i++)
    rc = susp_options_set_override(*opts, a->sets[i]);
  if (!rc && a->out_dir) rc = susp_options_set(*opts, "output.dir", a->out_dir, NULL, 0);
  if (!rc) rc = susp_scene_create(ctx, *opts, scene);
  if (rc) {
    susp_scene_destroy(scene);
    susp_options_destroy(opts);
    return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, a->case_path);
  }
  return SUSP_OK;
}

int susp_app_load(susp_ctx *ctx, const susp_app_args *a, susp_options **opts, susp_scene **scene,
                  const susp_backend_ops **ops) {
  *ops = NULL;
  const susp_backend_entry *row = NULL;
  SUSP_CALL(ctx, susp_app_load_scene(ctx, a, opts, scene));
  /* scene.backend = auto: by the predicted accuracy and cost (plan.h) */
  int rc = susp_plan_auto(ctx, *opts, *scene);
  if (!rc) rc = susp_backend_select(ctx, *opts, *scene, &row);
  if (!rc) rc = susp_app_check_unused(a, *opts, row);
  if (!rc) {
    *ops = row->ops();
    rc = susp_backend_check(ctx, *ops, *scene, *opts);
  }
  if (rc) {
    susp_scene_destroy(scene);
    susp_options_destroy(opts);
    *ops = NULL;
    return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, a->case_path);
  }
  return SUSP_OK;
}

int susp_app_make_dir(susp_ctx *ctx, const char *path) {
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *p = buf + 1; *p; p++) {
    if (*p != '/') continue;
    *p = '\0';
    if (mkdir(buf, 0755) && errno != EEXIST) break;
    *p = '/';
  }
  SUSP_CHECK(ctx, mkdir(buf, 0755) == 0 || errno == EEXIST, SUSP_ERR_SYSTEM,
             "cannot create output directory '%s': %s", path, strerror(errno));
  return SUSP_OK;
}
