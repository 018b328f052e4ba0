/* Fuzz target: the case-file parser (common/options.c over libinih) and the scene resolved from
 * it (common/scene.c). Any input must end in SUSP_OK or SUSP_ERR_INPUT with a message, never in
 * a crash, a leak, undefined behaviour, or another error code; an accepted case must give a
 * resolved text that summary.json can hold (valid UTF-8, as jansson checks it).
 *
 * The particles of an accepted case come from a fixed one-particle CSV (or a small lattice), so
 * that a fuzzed case cannot ask for a costly packing: the particle source is fuzzed by the CSV
 * target, the packing generator by its own tests. */
#include <jansson.h>
#include <string.h>
#include <unistd.h>

#include "fuzz_common.h"
#include "options.h"
#include "scene.h"

/* The fixed particle file, written once into a temporary folder (removed at exit). */
static char fuzz_csv_dir[32], fuzz_csv_path[64];

static void fuzz_particle_csv_remove(void) {
  remove(fuzz_csv_path);
  rmdir(fuzz_csv_dir);
}

static const char *fuzz_particle_csv(void) {
  if (!fuzz_csv_path[0]) {
    snprintf(fuzz_csv_dir, sizeof fuzz_csv_dir, "/tmp/susp_fuzz_XXXXXX");
    if (!mkdtemp(fuzz_csv_dir)) abort();
    snprintf(fuzz_csv_path, sizeof fuzz_csv_path, "%s/one.csv", fuzz_csv_dir);
    FILE *f = fopen(fuzz_csv_path, "w");
    if (!f) abort();
    fputs("x,y,z,radius\n0.5,0.5,0.5,0.25\n", f);
    fclose(f);
    atexit(fuzz_particle_csv_remove);
  }
  return fuzz_csv_path;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  susp_ctx *ctx = fuzz_ctx();
  const char *csv = fuzz_particle_csv();
  const susp_opt_table *const *tables = NULL;
  const int ntables = susp_scene_option_tables(&tables);
  susp_options *o = NULL;
  FUZZ_ASSERT(susp_options_create(ctx, tables, ntables, &o) == SUSP_OK);
  FILE *f = fuzz_stream(data, size);
  int rc = f ? susp_options_read_stream(o, f, "fuzz/case.ini") : SUSP_OK;
  if (f) fclose(f);
  FUZZ_ASSERT(rc == SUSP_OK || rc == SUSP_ERR_INPUT);
  if (rc) FUZZ_ASSERT(susp_error_message(ctx)[0] != '\0');
  if (!rc) {
    /* a NUL byte would cut its line short for the parser: such a file is never accepted */
    FUZZ_ASSERT(memchr(data, 0, size) == NULL);
    char *text = susp_options_resolved_text(o);
    FUZZ_ASSERT(text != NULL);
    json_t *j = json_string(text); /* what summary.json and run.h5 would hold */
    FUZZ_ASSERT(j != NULL);
    json_decref(j);
    free(text);
    /* a small lattice is cheap; any other source is replaced by the fixed CSV */
    const int lattice = susp_options_get_choice(o, "particles.source") == 2 &&
                        susp_options_get_int(o, "particles.count") <= 512;
    char set[128];
    snprintf(set, sizeof set, "particles.file=%s", csv);
    if (!lattice) {
      FUZZ_ASSERT(susp_options_set_override(o, "particles.source=csv") == SUSP_OK);
      FUZZ_ASSERT(susp_options_set_override(o, set) == SUSP_OK);
    }
    susp_scene *scene = NULL;
    rc = susp_scene_create(ctx, o, &scene);
    FUZZ_ASSERT(rc == SUSP_OK || rc == SUSP_ERR_INPUT);
    if (rc) FUZZ_ASSERT(susp_error_message(ctx)[0] != '\0');
    if (!rc) {
      FUZZ_ASSERT(scene->particles && scene->particles->n > 0);
      FUZZ_ASSERT(strlen(scene->name) <= SUSP_SCENE_NAME_MAX);
      json_t *name = json_string(scene->name);
      FUZZ_ASSERT(name != NULL);
      json_decref(name);
      FILE *null = fopen("/dev/null", "w");
      if (null) {
        susp_scene_print(scene, null);
        fclose(null);
      }
    }
    susp_scene_destroy(&scene);
  }
  susp_options_destroy(&o);
  return 0;
}
