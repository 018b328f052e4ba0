/* The options of a shipped GMLS case for tests that run it through the backend table: the
 * scene's tables, gmls.* and scene.backend (the registry), read from cases/<name> under
 * SUSP_SOURCE_DIR (set by ctest), then the overrides (a NULL-terminated list of key=value). */
#ifndef SUSP_GMLS_CASE_TESTING_H
#define SUSP_GMLS_CASE_TESTING_H

#include <stdio.h>
#include <stdlib.h>

#include "backend.h"
#include "gmls.h"
#include "options.h"
#include "scene.h"
#include "susp_test.h"

static inline susp_options *tst_case_options(susp_ctx *ctx, const char *name,
                                             const char *const *overrides) {
  const susp_opt_table *const *common = NULL;
  const int nc = susp_scene_option_tables(&common);
  const susp_opt_table *tables[40];
  assert_true(nc + 2 <= 40);
  int n = 0;
  for (int i = 0; i < nc; i++)
    tables[n++] = common[i];
  tables[n++] = gmls_option_table();
  tables[n++] = susp_backend_option_table();
  susp_options *o = NULL;
  assert_int_equal(susp_options_create(ctx, tables, n, &o), 0);
  const char *src = getenv("SUSP_SOURCE_DIR");
  assert_non_null(src);
  char path[1024];
  snprintf(path, sizeof(path), "%s/cases/%s", src, name);
  assert_int_equal(susp_options_read_file(o, path), 0);
  for (int i = 0; overrides && overrides[i]; i++)
    assert_int_equal(susp_options_set_override(o, overrides[i]), 0);
  return o;
}

#endif
