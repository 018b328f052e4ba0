/* Input hardening (issue 10, items 8, 10, 14): integers are whole and in range, text is valid
 * UTF-8 without control characters, nothing is cut silently, case files are regular and
 * non-empty, indented lines are lines, CSV particles keep their file line, a sphere wider than
 * its periodic box is rejected. Every expected value below is exact (the inputs are chosen so),
 * not a tolerance. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "options.h"
#include "scene.h"
#include "susp_test.h"

static const susp_opt_def defs[] = {
    {"time.steps", SUSP_OPT_INT, "10", 0, 1e15, NULL, 0, "steps"},
    {"scene.seed", SUSP_OPT_INT, "1", 0, 9.2e18, NULL, 0, "seed"},
    {"scene.name", SUSP_OPT_STRING, "x", 0, 5, NULL, 0, "name (at most 5 characters)"},
    {"scene.note", SUSP_OPT_STRING, "", 0, 0, NULL, 0, "unlimited text"},
    {"scene.effects", SUSP_OPT_LIST, "none", 0, 0, "rotation|contact", 0, "effects"},
    {"domain.length", SUSP_OPT_REALS, "1,2,3", 0, 1e300, NULL, 3, "lengths"},
    {NULL, 0, NULL, 0, 0, NULL, 0, NULL}};
static const susp_opt_table table = {"test", defs};

static susp_options *make(susp_ctx *ctx) {
  const susp_opt_table *t[] = {&table};
  susp_options *o = NULL;
  assert_int_equal(susp_options_create(ctx, t, 1, &o), 0);
  return o;
}

/* susp_options_set(key, value) from the command line: its return code. */
static int set(susp_options *o, const char *key, const char *value) {
  int rc = susp_options_set(o, key, value, NULL, 0);
  susp_error_clear(susp_options_ctx(o));
  return rc;
}

static void test_integers(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_options *o = make(ctx);
  assert_int_equal(set(o, "time.steps", "2.7"), SUSP_ERR_INPUT); /* was truncated? no: refused */
  assert_int_equal(set(o, "time.steps", "1e30"), SUSP_ERR_INPUT);
  assert_int_equal(set(o, "time.steps", "0x10"), SUSP_ERR_INPUT);
  assert_int_equal(set(o, "time.steps", "nan"), SUSP_ERR_INPUT);
  assert_int_equal(set(o, "time.steps", "-1"), SUSP_ERR_INPUT);
  assert_int_equal(set(o, "scene.seed", "99999999999999999999"), SUSP_ERR_INPUT); /* > LONG_MAX */
  assert_int_equal(set(o, "scene.seed", "1.5e17"), SUSP_ERR_INPUT); /* beyond 2^53: inexact */
  assert_int_equal(susp_options_get_int(o, "time.steps"), 10);      /* untouched by the above */
  assert_int_equal(set(o, "time.steps", "2e3"), SUSP_OK);
  assert_int_equal(susp_options_get_int(o, "time.steps"), 2000);
  assert_int_equal(set(o, "time.steps", "100.0"), SUSP_OK);
  assert_int_equal(susp_options_get_int(o, "time.steps"), 100);
  assert_int_equal(set(o, "scene.seed", "9199999999999999999"), SUSP_OK); /* exact, by strtol */
  assert_true(susp_options_get_int(o, "scene.seed") == 9199999999999999999L);
  susp_options_destroy(&o);
  susp_ctx_destroy(&ctx);
}

static void test_text(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_options *o = make(ctx);
  assert_int_equal(set(o, "scene.name", "abcdef"), SUSP_ERR_INPUT); /* 6 > 5: never cut */
  assert_string_equal(susp_options_get_string(o, "scene.name"), "x");
  assert_int_equal(set(o, "scene.name", "abcde"), SUSP_OK);
  assert_int_equal(set(o, "scene.note", "caf\xe9"), SUSP_ERR_INPUT);          /* Latin-1 */
  assert_int_equal(set(o, "scene.note", "a\xc0\xaf"), SUSP_ERR_INPUT);        /* overlong '/' */
  assert_int_equal(set(o, "scene.note", "\xed\xa0\x80"), SUSP_ERR_INPUT);     /* surrogate */
  assert_int_equal(set(o, "scene.note", "\xf4\x90\x80\x80"), SUSP_ERR_INPUT); /* > U+10FFFF */
  assert_int_equal(set(o, "scene.note", "a\nb"), SUSP_ERR_INPUT);             /* control */
  assert_int_equal(set(o, "scene.note", "caf\xc3\xa9 \xe2\x98\x95"), SUSP_OK);
  assert_string_equal(susp_options_get_string(o, "scene.note"), "caf\xc3\xa9 \xe2\x98\x95");
  char big[5000];
  memset(big, 'v', sizeof big - 1);
  big[sizeof big - 1] = '\0';
  assert_int_equal(set(o, "scene.note", big), SUSP_ERR_INPUT); /* over 4095 */
  big[4095] = '\0';
  assert_int_equal(set(o, "scene.note", big), SUSP_OK); /* exactly the limit, kept whole */
  assert_int_equal((int)strlen(susp_options_get_string(o, "scene.note")), 4095);
  /* items of lists: 63 characters at most; a longer number is not read as a shorter one */
  char item[128];
  snprintf(item, sizeof item, "1%063d,1,1", 0); /* 1e63 written out: 64 characters */
  assert_int_equal(set(o, "domain.length", item), SUSP_ERR_INPUT);
  snprintf(item, sizeof item, "1%062d,1,1", 0); /* 1e62: 63 characters */
  assert_int_equal(set(o, "domain.length", item), SUSP_OK);
  const double *L = NULL;
  assert_int_equal(susp_options_get_reals(o, "domain.length", &L), 3);
  assert_true(L[0] == 1e62);
  susp_options_destroy(&o);
  susp_ctx_destroy(&ctx);
}

static int read_text(susp_options *o, const char *text, size_t len) {
  FILE *f = fmemopen((void *)text, len, "r");
  assert_non_null(f);
  int rc = susp_options_read_stream(o, f, "mem/case.ini");
  fclose(f);
  return rc;
}

static void test_case_text(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_options *o = make(ctx);
  /* an indented line is a line of its own (libinih would take it as a continuation of the
   * value above it and report "given twice") */
  const char indented[] = "[time]\n  steps = 7\n[scene]\n\tseed = 3\n    name = ab\n";
  assert_int_equal(read_text(o, indented, strlen(indented)), SUSP_OK);
  assert_int_equal(susp_options_get_int(o, "time.steps"), 7);
  assert_int_equal(susp_options_get_int(o, "scene.seed"), 3);
  char src[64];
  assert_string_equal(susp_options_source(o, "scene.name", src, sizeof src), "mem/case.ini:5");
  susp_options_destroy(&o);
  /* a NUL byte is reported with its line, not read as the end of the line */
  o = make(ctx);
  const char nul[] = "[scene]\nname = ab\0cd\n";
  assert_int_equal(read_text(o, nul, sizeof nul - 1), SUSP_ERR_INPUT);
  assert_non_null(strstr(susp_error_message(ctx), "mem/case.ini:2: NUL byte"));
  susp_error_clear(ctx);
  susp_options_destroy(&o);
  /* comments and section headers only: no settings */
  o = make(ctx);
  const char none[] = "; nothing\n[time]\n";
  assert_int_equal(read_text(o, none, strlen(none)), SUSP_ERR_INPUT);
  susp_error_clear(ctx);
  susp_options_destroy(&o);
  /* not a regular file, or empty */
  o = make(ctx);
  assert_int_equal(susp_options_read_file(o, "/dev/null"), SUSP_ERR_INPUT);
  assert_int_equal(susp_options_read_file(o, "/tmp"), SUSP_ERR_INPUT);
  char dir[128], path[192];
  susp_test_tmpdir_make(dir, sizeof dir, "hardening");
  snprintf(path, sizeof path, "%s/empty.ini", dir);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fclose(f);
  assert_int_equal(susp_options_read_file(o, path), SUSP_ERR_INPUT);
  assert_non_null(strstr(susp_error_message(ctx), "is empty"));
  susp_error_clear(ctx);
  susp_test_tmpdir_remove(dir);
  susp_options_destroy(&o);
  susp_ctx_destroy(&ctx);
}

static void test_help_topics(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_options *o = make(ctx);
  assert_int_equal(susp_options_count_prefix(o, "scene"), 4);
  assert_int_equal(susp_options_count_prefix(o, "nosuch"), 0);
  assert_int_equal(susp_options_count_prefix(o, NULL), 6);
  char near[256];
  assert_true(susp_options_suggest(o, "scen", near, sizeof near) >= 1);
  assert_non_null(strstr(near, "scene"));
  assert_true(susp_options_suggest(o, "time.stpes", near, sizeof near) >= 1);
  assert_non_null(strstr(near, "time.steps"));
  assert_int_equal(susp_options_suggest(o, "qqqqqqqqqqqq", near, sizeof near), 0);
  susp_options_destroy(&o);
  susp_ctx_destroy(&ctx);
}

static int read_csv(susp_ctx *ctx, const char *text, susp_particles **p, int **lines) {
  FILE *f = fmemopen((void *)text, strlen(text), "r");
  assert_non_null(f);
  int rc = susp_particles_read_csv_stream(ctx, f, "mem/p.csv", 1.005, p, lines);
  fclose(f);
  return rc;
}

static void test_csv(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_particles *p = NULL;
  int *lines = NULL;
  /* file lines survive comments and blank lines; 1e200-sized quaternion components give the
   * unit quaternion (their squares overflow to inf) */
  const char text[] = "# header follows\nx,y,z,radius,species,qw,qx,qy,qz\n\n5,5,5,1,3,1e200,0,0,"
                      "1e200\n# c\n9,5,9,1,0,0,0,1e-200,0\n";
  assert_int_equal(read_csv(ctx, text, &p, &lines), SUSP_OK);
  assert_int_equal(p->n, 2);
  assert_int_equal(lines[0], 4);
  assert_int_equal(lines[1], 6);
  assert_int_equal(p->species[0], 3);
  assert_close(p->quat[0], sqrt(0.5), 1e-15);
  assert_close(p->quat[3], sqrt(0.5), 1e-15);
  assert_true(p->quat[4 + 2] == 1.0);
  /* the scene names particles by file:line */
  susp_scene s;
  memset(&s, 0, sizeof s);
  const double box[3] = {1.5, 20, 20};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, box, &s.domain), 0);
  s.particles = p;
  s.particle_line = lines;
  s.particle_file = "mem/p.csv";
  s.particle_source = 1;
  char where[64];
  assert_string_equal(susp_scene_particle_where(&s, 1, where, sizeof where),
                      "mem/p.csv:6: particle");
  /* diameter 2 > L_x = 1.5: the sphere overlaps its own image */
  assert_int_equal(susp_scene_check_particles(ctx, &s), SUSP_ERR_INPUT);
  assert_non_null(strstr(susp_error_message(ctx), "mem/p.csv:4: particle with radius 1 is wider"));
  susp_error_clear(ctx);
  /* diameter = L (touching its image) is allowed; both spheres fit in 2 x 20 x 20 */
  const double box2[3] = {2, 20, 20};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, box2, &s.domain), 0);
  assert_int_equal(susp_scene_check_particles(ctx, &s), SUSP_OK);
  susp_particles_destroy(&p);
  susp_free(&lines);
  /* species must be whole and >= 0; a partial quaternion is refused */
  assert_int_equal(read_csv(ctx, "x,y,z,radius,species\n5,5,5,1,2.7\n", &p, &lines),
                   SUSP_ERR_INPUT);
  assert_int_equal(read_csv(ctx, "x,y,z,radius,species\n5,5,5,1,1e30\n", &p, &lines),
                   SUSP_ERR_INPUT);
  assert_int_equal(read_csv(ctx, "x,y,z,radius,qw\n5,5,5,1,1\n", &p, &lines), SUSP_ERR_INPUT);
  assert_null(p);
  assert_null(lines);
  susp_error_clear(ctx);
  susp_ctx_destroy(&ctx);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_integers), cmocka_unit_test(test_text), cmocka_unit_test(test_case_text),
    cmocka_unit_test(test_help_topics), cmocka_unit_test(test_csv)};
SUSP_TEST_MAIN(tests)
