/* Every option default is written once, in its option table (issue 9): for each module whose
 * parameter struct is filled from the options through targets (common/options.h), the struct
 * filled from the registered tables' defaults equals (1) what the table documents (the default
 * text, parsed here independently of common/options.c) and (2) the module's own library
 * defaults (*_params_default), so no module keeps a second default. The GMLS structs not yet
 * filled through targets (gmls_params, gmls_stokes_opts, gmls_cloud_opts: gmls/api.c,
 * gmls/stokes*.c) are held to the gmls.* table the same way for the fields that have a key. */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "backend.h"
#include "contact.h"
#include "options.h"
#include "packing.h"
#include "scene.h"
#include "susp_test.h"
#ifdef SUSP_HAVE_FCM
#include "fcm.h"
#endif
#ifdef SUSP_HAVE_GMLS
#include "gmls.h"
#include "trilinos_bridge.h"
#endif
#ifdef SUSP_HAVE_GMLS_STOKES
#include "gmls_stokes.h"
#endif

enum { MAX_TABLES = 32, STRUCT_MAX = 4096 };

/* The definition of key among the registered tables, and the table's module. */
static const susp_opt_def *find_def(const susp_opt_table *const *tables, int nt, const char *key,
                                    const char **module) {
  for (int t = 0; t < nt; t++)
    for (const susp_opt_def *d = tables[t]->defs; d->key; d++)
      if (strcmp(d->key, key) == 0) {
        *module = tables[t]->module;
        return d;
      }
  return NULL;
}

/* Index of word in "a|b|c", or -1. */
static int word_index(const char *choices, const char *word) {
  int idx = 0;
  for (const char *s = choices;; idx++) {
    const size_t len = strcspn(s, "|");
    if (len == strlen(word) && strncmp(s, word, len) == 0) return idx;
    if (!s[len]) return -1;
    s += len + 1;
  }
}

/* The documented default of d in the C form of target t, written into buf (the forms of
 * common/options.h), parsed with the C library only. */
static void documented_value(const susp_opt_def *d, const susp_opt_target *t, char *buf) {
  const char *text = d->default_value;
  assert_non_null(text);
  switch (d->type) {
  case SUSP_OPT_REAL: {
    const double v = strtod(text, NULL);
    assert_int_equal(t->size, sizeof v);
    memcpy(buf, &v, sizeof v);
    break;
  }
  case SUSP_OPT_INT: {
    const long v = strtol(text, NULL, 10);
    if (t->size == sizeof(long)) {
      memcpy(buf, &v, sizeof v);
    } else {
      assert_int_equal(t->size, sizeof(int));
      const int iv = (int)v;
      memcpy(buf, &iv, sizeof iv);
    }
    break;
  }
  case SUSP_OPT_BOOL: {
    const int v = strcmp(text, "true") == 0 || strcmp(text, "yes") == 0 ||
                  strcmp(text, "on") == 0 || strcmp(text, "1") == 0;
    assert_int_equal(t->size, sizeof v);
    memcpy(buf, &v, sizeof v);
    break;
  }
  case SUSP_OPT_CHOICE: {
    const int v = t->word ? strcmp(text, t->word) == 0 : word_index(d->choices, text);
    assert_true(v >= 0);
    assert_int_equal(t->size, sizeof v);
    memcpy(buf, &v, sizeof v);
    break;
  }
  case SUSP_OPT_REALS: {
    assert_true(d->count > 0);
    assert_int_equal(t->size, (size_t)d->count * sizeof(double));
    const char *s = text;
    for (int i = 0; i < d->count; i++) {
      char *end = NULL;
      const double v = strtod(s, &end);
      memcpy(buf + (size_t)i * sizeof v, &v, sizeof v);
      s = *end == ',' ? end + 1 : end;
    }
    break;
  }
  default:
    fail_msg("%s: type without a target form", d->key);
  }
}

/* A module's struct and its defaults: targets, size, and the library default constructor
 * (NULL if the module has none: its struct is only ever filled from options). */
typedef struct binding {
  const char *name;
  const susp_opt_target *targets;
  int n;
  size_t size;
  int (*defaults)(susp_ctx *ctx, void *dst);
  const char *module; /* the table every target key must belong to */
} binding;

static int contact_defaults(susp_ctx *ctx, void *dst) {
  return susp_contact_params_default(ctx, dst);
}
static int packing_defaults(susp_ctx *ctx, void *dst) {
  return susp_packing_params_default(ctx, dst);
}
#ifdef SUSP_HAVE_FCM
static int fcm_defaults(susp_ctx *ctx, void *dst) {
  (void)ctx;
  fcm_params_default(dst);
  return SUSP_OK;
}
#endif
#ifdef SUSP_HAVE_GMLS
/* gmls_params_default (gmls/api.c) keeps hand-written defaults too (with the degree-dependent
 * neighbour count that gmls.neighbors = 0 stands for); at the table's gmls.order they must
 * agree with the gmls.* table. */
static const susp_opt_target gmls_params_targets[] = {
    SUSP_OPT_TARGET(gmls_params, "gmls.order", degree),
    SUSP_OPT_TARGET(gmls_params, "gmls.kernel", kernel), /* power|wendland: the enum's order */
    SUSP_OPT_TARGET(gmls_params, "gmls.kernel_power", kernel_power),
    SUSP_OPT_TARGET(gmls_params, "gmls.support", support), /* count|spacing: the enum's order */
    SUSP_OPT_TARGET(gmls_params, "gmls.support_multiplier", mult),
    SUSP_OPT_TARGET(gmls_params, "gmls.max_condition", max_cond)};
static int gmls_params_defaults(susp_ctx *ctx, void *dst) {
  (void)ctx;
  return gmls_params_default(3, GMLS_BASIS_SCALAR, 2, dst); /* 2: gmls.order's default */
}
#endif
#ifdef SUSP_HAVE_GMLS_STOKES
/* gmls/stokes*.c keep hand-written defaults (their conversion is gmls/'s); the fields with an
 * option key must still agree with the gmls.* table. */
static const susp_opt_target gmls_stokes_targets[] = {
    SUSP_OPT_TARGET(gmls_stokes_opts, "gmls.order", degree),
    SUSP_OPT_TARGET(gmls_stokes_opts, "gmls.support_scale", support_scale),
    SUSP_OPT_TARGET(gmls_stokes_opts, "gmls.kernel_power", kernel_power),
    SUSP_OPT_TARGET(gmls_stokes_opts, "gmls.bc_degree", bc_degree),
    SUSP_OPT_TARGET(gmls_stokes_opts, "gmls.bc_kernel_power", bc_kernel_power),
    SUSP_OPT_TARGET_IS(gmls_stokes_opts, "gmls.stokes_solver", solver, "iterative")};
static const susp_opt_target gmls_cloud_targets[] = {
    SUSP_OPT_TARGET(gmls_cloud_opts, "gmls.jitter", jitter),
    SUSP_OPT_TARGET(gmls_cloud_opts, "gmls.cloud_seed", seed),
    SUSP_OPT_TARGET(gmls_cloud_opts, "gmls.gap", gap),
    SUSP_OPT_TARGET(gmls_cloud_opts, "gmls.refine_spacing", refine_h),
    SUSP_OPT_TARGET(gmls_cloud_opts, "gmls.refine_width", refine_width)};
static int gmls_stokes_defaults(susp_ctx *ctx, void *dst) {
  (void)ctx;
  gmls_stokes_opts_default(dst);
  return SUSP_OK;
}
static int gmls_cloud_defaults(susp_ctx *ctx, void *dst) {
  (void)ctx;
  gmls_cloud_opts_default(dst);
  return SUSP_OK;
}
static int gmls_solver_defaults(susp_ctx *ctx, void *dst) {
  (void)ctx;
  susp_tri_solver_params_default(dst);
  return SUSP_OK;
}
#endif

static int bindings(binding *b) {
  int n = 0;
  b[n] = (binding){"susp_contact_params", NULL,     0, sizeof(susp_contact_params),
                   contact_defaults,      "contact"};
  b[n].n = susp_contact_option_targets(&b[n].targets);
  n++;
  b[n] = (binding){"susp_packing_params", NULL,       0, sizeof(susp_packing_params),
                   packing_defaults,      "particles"};
  b[n].n = susp_packing_option_targets(&b[n].targets);
  n++;
  b[n] = (binding){"susp_scene_time", NULL, 0, sizeof(susp_scene_time), NULL, "time"};
  b[n].n = susp_scene_time_option_targets(&b[n].targets);
  n++;
#ifdef SUSP_HAVE_FCM
  b[n] = (binding){"fcm_params", NULL, 0, sizeof(fcm_params), fcm_defaults, "fcm"};
  b[n].n = fcm_option_targets(&b[n].targets);
  n++;
#endif
#ifdef SUSP_HAVE_GMLS
  b[n++] = (binding){"gmls_params",
                     gmls_params_targets,
                     sizeof gmls_params_targets / sizeof gmls_params_targets[0],
                     sizeof(gmls_params),
                     gmls_params_defaults,
                     "gmls"};
#endif
#ifdef SUSP_HAVE_GMLS_STOKES
  b[n++] = (binding){"gmls_stokes_opts",
                     gmls_stokes_targets,
                     sizeof gmls_stokes_targets / sizeof gmls_stokes_targets[0],
                     sizeof(gmls_stokes_opts),
                     gmls_stokes_defaults,
                     "gmls"};
  b[n++] = (binding){"gmls_cloud_opts",
                     gmls_cloud_targets,
                     sizeof gmls_cloud_targets / sizeof gmls_cloud_targets[0],
                     sizeof(gmls_cloud_opts),
                     gmls_cloud_defaults,
                     "gmls"};
  b[n] = (binding){"susp_tri_solver_params", NULL,  0, sizeof(susp_tri_solver_params),
                   gmls_solver_defaults,     "gmls"};
  b[n].n = gmls_solver_option_targets(&b[n].targets);
  n++;
#endif
  return n;
}

static void test_struct_defaults_are_the_tables(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const susp_opt_table *tables[MAX_TABLES];
  const int nt = susp_backend_all_option_tables(tables, MAX_TABLES);
  assert_true(nt > 0 && nt < MAX_TABLES);
  susp_options *o = NULL;
  assert_int_equal(susp_options_create(ctx, tables, nt, &o), 0);
  binding b[16];
  const int nb = bindings(b);
  int checked = 0;
  for (int k = 0; k < nb; k++) {
    assert_true(b[k].n > 0);
    assert_true(b[k].size <= STRUCT_MAX);
    char *from_options = calloc(1, STRUCT_MAX), *from_module = calloc(1, STRUCT_MAX),
         *documented = calloc(1, STRUCT_MAX);
    assert_non_null(from_options);
    assert_non_null(from_module);
    assert_non_null(documented);
    /* the registered store, nothing set: every value is its table's default */
    assert_int_equal(susp_options_fill(o, b[k].targets, b[k].n, from_options), 0);
    if (b[k].defaults) assert_int_equal(b[k].defaults(ctx, from_module), 0);
    for (int i = 0; i < b[k].n; i++) {
      const susp_opt_target *t = &b[k].targets[i];
      const char *module = NULL;
      const susp_opt_def *d = find_def(tables, nt, t->key, &module);
      if (!d) fail_msg("%s: target key %s is in no registered table", b[k].name, t->key);
      if (strcmp(module, b[k].module) != 0)
        fail_msg("%s: %s belongs to module %s, expected %s", b[k].name, t->key, module,
                 b[k].module);
      assert_true(t->offset + t->size <= b[k].size);
      documented_value(d, t, documented + t->offset);
      if (memcmp(from_options + t->offset, documented + t->offset, t->size) != 0)
        fail_msg("%s.%s: filled from the options differs from the table's default '%s'", b[k].name,
                 t->key, d->default_value);
      if (b[k].defaults && memcmp(from_module + t->offset, documented + t->offset, t->size) != 0)
        fail_msg("%s: the module's own default of %s differs from the table's '%s' (a second "
                 "default)",
                 b[k].name, t->key, d->default_value);
      checked++;
    }
    free(from_options);
    free(from_module);
    free(documented);
  }
  assert_true(checked >= 4 + 13 + 9); /* contact, packing and time keys at least */
  susp_options_destroy(&o);
  susp_ctx_destroy(&ctx);
}

/* The modules whose table lists only struct fields: every key has a target, so none is read
 * with a getter and a default elsewhere. */
static void test_tables_fully_targeted(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const susp_opt_table *tables[MAX_TABLES];
  const int nt = susp_backend_all_option_tables(tables, MAX_TABLES);
  binding b[16];
  const int nb = bindings(b);
  const char *full[] = {"contact", "time"};
  for (int f = 0; f < 2; f++) {
    int nkeys = 0, ntargeted = 0;
    for (int t = 0; t < nt; t++) {
      if (strcmp(tables[t]->module, full[f]) != 0) continue;
      for (const susp_opt_def *d = tables[t]->defs; d->key; d++) {
        nkeys++;
        int found = 0;
        for (int k = 0; k < nb && !found; k++)
          for (int i = 0; i < b[k].n && !found; i++)
            found = strcmp(b[k].targets[i].key, d->key) == 0;
        if (!found) fail_msg("module %s: key %s has no target", full[f], d->key);
        ntargeted += found;
      }
    }
    assert_true(nkeys > 0);
    assert_int_equal(ntargeted, nkeys);
  }
  susp_ctx_destroy(&ctx);
}

/* The contact choices come from the unit list: each word's index is its enum value. */
static void test_choice_enums(void **state) {
  (void)state;
  assert_int_equal(word_index(SUSP_CONTACT_UNIT_CHOICES, "6pi_mu_abar"), SUSP_CONTACT_UNIT_MU_ABAR);
  assert_int_equal(word_index(SUSP_CONTACT_UNIT_CHOICES, "6pi_abar2_mu_gammadot"),
                   SUSP_CONTACT_UNIT_MU_GAMMADOT_ABAR2);
  assert_int_equal(word_index(SUSP_CONTACT_UNIT_CHOICES, "6pi_abar2_sigma0"),
                   SUSP_CONTACT_UNIT_SIGMA0_ABAR2);
  assert_int_equal(word_index(SUSP_CONTACT_UNIT_CHOICES, "one"), SUSP_CONTACT_UNIT_CONSTANT);
  assert_int_equal(word_index(SUSP_PACKING_REGION_CHOICES, "domain"), SUSP_PACKING_WHOLE);
  assert_int_equal(word_index(SUSP_PACKING_REGION_CHOICES, "slab"), SUSP_PACKING_PLUG);
  assert_int_equal(word_index(SUSP_PACKING_REGION_CHOICES, "cylinder"), SUSP_PACKING_CYLINDER);
  assert_int_equal(word_index(SUSP_PACKING_REGION_CHOICES, "sphere"), SUSP_PACKING_SPHERE);
  /* contact.model = 1 / 2: the seed's models I and II (eqs. 2.2.1 / 2.2.2) */
  assert_int_equal(word_index("1|2", "1"), SUSP_CONTACT_MODEL_I);
  assert_int_equal(word_index("1|2", "2"), SUSP_CONTACT_MODEL_II);
}

static const struct CMUnitTest tests[] = {cmocka_unit_test(test_struct_defaults_are_the_tables),
                                          cmocka_unit_test(test_tables_fully_targeted),
                                          cmocka_unit_test(test_choice_enums)};
SUSP_TEST_MAIN(tests)
