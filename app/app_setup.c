/* What run, check and mobility share: arguments, options, scene and backend selection. */
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#ifdef SUSP_HAVE_FCM
#include "fcm.h"
#endif
#ifdef SUSP_HAVE_GMLS
#include "gmls.h"
#endif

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

int susp_app_options_create(susp_ctx *ctx, susp_options **opts) {
  const susp_opt_table *const *common = NULL;
  const int ncommon = susp_scene_option_tables(&common);
  const susp_opt_table *tables[32];
  int n = 0;
  for (int i = 0; i < ncommon; i++)
    tables[n++] = common[i];
#ifdef SUSP_HAVE_FCM
  tables[n++] = fcm_option_table();
#endif
#ifdef SUSP_HAVE_GMLS
  tables[n++] = gmls_option_table();
#endif
  SUSP_CALL(ctx, susp_options_create(ctx, tables, n, opts));
  return SUSP_OK;
}

const char *susp_app_backend_names(void) {
#ifdef SUSP_HAVE_FCM
  return "self fcm";
#else
  return "self";
#endif
}

/* Pick the backend for scene->backend ("auto" resolved here, with the reason logged). */
static int app_select_backend(susp_ctx *ctx, const susp_options *opts, susp_scene *scene,
                              const susp_backend_ops **ops) {
  const char *want = scene->backend;
  if (strcmp(want, "auto") == 0) {
    /* GMLS for non-spherical particles or complex domains; every particle is a sphere and
     * every domain a box or channel so far, so FCM when it is built. */
#ifdef SUSP_HAVE_FCM
    want = "fcm";
    snprintf(scene->backend_reason, sizeof scene->backend_reason, "auto: spheres in a %s, so FCM",
             scene->domain.kind == SUSP_DOMAIN_CHANNEL ? "channel" : "box");
#else
    want = "self";
    snprintf(scene->backend_reason, sizeof scene->backend_reason,
             "auto: FCM is not built, so the free-draining self backend");
#endif
    susp_log_info(ctx, "%s", scene->backend_reason);
  }
  *ops = NULL;
  if (strcmp(want, "self") == 0) *ops = susp_backend_self();
#ifdef SUSP_HAVE_FCM
  if (strcmp(want, "fcm") == 0)
    *ops =
        scene->domain.kind == SUSP_DOMAIN_CHANNEL ? fcm_backend_channel() : fcm_backend_periodic();
#endif
  if (!*ops)
    return susp_options_error(opts, "scene.backend", "backend '%s' is not built (built: %s)", want,
                              susp_app_backend_names());
  snprintf(scene->backend, sizeof scene->backend, "%s", (*ops)->name);
  SUSP_CALL(ctx, susp_backend_check(ctx, *ops, scene, opts));
  return SUSP_OK;
}

int susp_app_load(susp_ctx *ctx, const susp_app_args *a, susp_options **opts, susp_scene **scene,
                  const susp_backend_ops **ops) {
  *opts = NULL;
  *scene = NULL;
  int rc = susp_app_options_create(ctx, opts);
  if (!rc) rc = susp_options_read_file(*opts, a->case_path);
  for (int i = 0; !rc && i < a->nsets; i++)
    rc = susp_options_set_override(*opts, a->sets[i]);
  if (!rc && a->out_dir) rc = susp_options_set(*opts, "output.dir", a->out_dir, NULL, 0);
  if (!rc) rc = susp_scene_create(ctx, *opts, scene);
  if (!rc) rc = app_select_backend(ctx, *opts, *scene, ops);
  if (rc) {
    susp_scene_destroy(scene);
    susp_options_destroy(opts);
    return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, a->case_path);
  }
  return SUSP_OK;
}
