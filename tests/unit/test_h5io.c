/* h5io: round trips of numeric/string datasets, series and attributes; error messages. */
#include "susp_test.h"

#include <ftw.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "h5io.h"

typedef struct tmpdir {
  char path[64];
} tmpdir;

static void tmpdir_make(tmpdir *t) {
  susp_test_tmpdir_make(t->path, sizeof t->path, "h5io");
}
static void tmpdir_remove(tmpdir *t) {
  susp_test_tmpdir_remove(t->path);
}

static void file_in(const tmpdir *t, const char *name, char *buf, size_t len) {
  snprintf(buf, len, "%s/%s", t->path, name);
}

/* Datasets of rank 1, 2 and 3 (double, int, int64, uint64) read back with the same shape and
 * the same bits (exact: HDF5 stores native IEEE doubles without conversion on x86-64). */
static void test_roundtrip_shapes(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  tmpdir t;
  tmpdir_make(&t);
  char path[128];
  file_in(&t, "a.h5", path, sizeof path);
  double d3[2][3][4]; /* [2][3][4] */
  int i2[3][2];       /* [3][2] */
  for (int a = 0; a < 2; a++)
    for (int b = 0; b < 3; b++)
      for (int c = 0; c < 4; c++)
        d3[a][b][c] = 1.0 / (1 + a + 7 * b + 13 * c) - 0.1 * M_PI;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 2; b++)
      i2[a][b] = -1000 * a + b;
  int64_t l1[2] = {INT64_MIN, INT64_MAX};
  uint64_t u1[2] = {UINT64_MAX, 0x9E3779B97F4A7C15ull};
  double s0 = 0.1;
  susp_h5 *f = NULL;
  assert_int_equal(susp_h5_open(ctx, path, SUSP_H5_CREATE, &f), SUSP_OK);
  assert_int_equal(susp_h5_write_double(f, "/g/d3", 3, (size_t[]){2, 3, 4}, &d3[0][0][0]), 0);
  assert_int_equal(susp_h5_write_int(f, "/g/h/i2", 2, (size_t[]){3, 2}, &i2[0][0]), 0);
  assert_int_equal(susp_h5_write(f, "/l1", SUSP_H5_INT64, 1, (size_t[]){2}, l1), 0);
  assert_int_equal(susp_h5_write(f, "/u1", SUSP_H5_UINT64, 1, (size_t[]){2}, u1), 0);
  assert_int_equal(susp_h5_write_double(f, "/s0", 0, NULL, &s0), 0);
  assert_int_equal(susp_h5_write_double(f, "/empty", 2, (size_t[]){0, 3}, NULL), 0);
  assert_int_equal(susp_h5_close(&f), 0);
  assert_null(f);

  assert_int_equal(susp_h5_open(ctx, path, SUSP_H5_READ, &f), SUSP_OK);
  susp_h5_type type;
  int rank;
  size_t dims[SUSP_H5_MAX_RANK];
  assert_int_equal(susp_h5_info(f, "/g/d3", &type, &rank, dims), 0);
  assert_int_equal(type, SUSP_H5_DOUBLE);
  assert_int_equal(rank, 3);
  assert_true(dims[0] == 2 && dims[1] == 3 && dims[2] == 4);
  double r3[2][3][4];
  assert_int_equal(susp_h5_read_double(f, "/g/d3", 24, &r3[0][0][0]), 0);
  assert_memory_equal(r3, d3, sizeof d3);
  assert_int_equal(susp_h5_info(f, "/g/h/i2", &type, &rank, dims), 0);
  assert_int_equal(type, SUSP_H5_INT);
  assert_true(rank == 2 && dims[0] == 3 && dims[1] == 2);
  int ri[3][2];
  assert_int_equal(susp_h5_read_int(f, "/g/h/i2", 6, &ri[0][0]), 0);
  assert_memory_equal(ri, i2, sizeof i2);
  int64_t rl[2];
  uint64_t ru[2];
  assert_int_equal(susp_h5_info(f, "/l1", &type, &rank, dims), 0);
  assert_int_equal(type, SUSP_H5_INT64);
  assert_int_equal(susp_h5_read(f, "/l1", SUSP_H5_INT64, 2, rl), 0);
  assert_memory_equal(rl, l1, sizeof l1);
  assert_int_equal(susp_h5_info(f, "/u1", &type, &rank, dims), 0);
  assert_int_equal(type, SUSP_H5_UINT64);
  assert_int_equal(susp_h5_read(f, "/u1", SUSP_H5_UINT64, 2, ru), 0);
  assert_memory_equal(ru, u1, sizeof u1);
  double r0 = 0;
  assert_int_equal(susp_h5_info(f, "/s0", &type, &rank, dims), 0);
  assert_int_equal(rank, 0);
  assert_int_equal(susp_h5_read_double(f, "/s0", 1, &r0), 0);
  assert_memory_equal(&r0, &s0, sizeof s0);
  assert_int_equal(susp_h5_info(f, "/empty", &type, &rank, dims), 0);
  assert_true(rank == 2 && dims[0] == 0 && dims[1] == 3);
  /* wrong count: an error, not an overrun */
  assert_int_equal(susp_h5_read_double(f, "/g/d3", 23, &r3[0][0][0]), SUSP_ERR_SYSTEM);
  assert_non_null(strstr(susp_error_message(ctx), "/g/d3"));
  susp_error_clear(ctx);
  assert_int_equal(susp_h5_close(&f), 0);
  tmpdir_remove(&t);
  susp_ctx_destroy(&ctx);
}

/* Appending rows of shape [2][3] three times gives [3][2][3]; a row of another shape is refused. */
static void test_series_append(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  tmpdir t;
  tmpdir_make(&t);
  char path[128];
  file_in(&t, "s.h5", path, sizeof path);
  susp_h5 *f = NULL;
  assert_int_equal(susp_h5_open(ctx, path, SUSP_H5_CREATE, &f), 0);
  double row[6]; /* [2][3] */
  for (int r = 0; r < 3; r++) {
    for (int k = 0; k < 6; k++)
      row[k] = 10.0 * r + k + 0.25;
    assert_int_equal(susp_h5_append_double(f, "/ts/x", 2, (size_t[]){2, 3}, row), 0);
    double tr = 0.5 * r;
    assert_int_equal(susp_h5_append_double(f, "/ts/t", 0, NULL, &tr), 0);
    int64_t st = 100 * r;
    assert_int_equal(susp_h5_append(f, "/ts/step", SUSP_H5_INT64, 0, NULL, &st), 0);
  }
  size_t nrows = 0;
  assert_int_equal(susp_h5_rows(f, "/ts/x", &nrows), 0);
  assert_int_equal(nrows, 3);
  assert_int_equal(susp_h5_rows(f, "/ts/none", &nrows), 0);
  assert_int_equal(nrows, 0);
  assert_int_equal(susp_h5_append_double(f, "/ts/x", 1, (size_t[]){6}, row), SUSP_ERR_INTERNAL);
  assert_non_null(strstr(susp_error_message(ctx), "/ts/x"));
  susp_error_clear(ctx);
  assert_int_equal(susp_h5_close(&f), 0);

  assert_int_equal(susp_h5_open(ctx, path, SUSP_H5_READ, &f), 0);
  susp_h5_type type;
  int rank;
  size_t dims[SUSP_H5_MAX_RANK];
  assert_int_equal(susp_h5_info(f, "/ts/x", &type, &rank, dims), 0);
  assert_true(rank == 3 && dims[0] == 3 && dims[1] == 2 && dims[2] == 3);
  double all[18]; /* [3][2][3] */
  assert_int_equal(susp_h5_read_double(f, "/ts/x", 18, all), 0);
  for (int r = 0; r < 3; r++)
    for (int k = 0; k < 6; k++)
      assert_true(all[6 * r + k] == 10.0 * r + k + 0.25);
  double tt[3];
  int64_t ss[3];
  assert_int_equal(susp_h5_read_double(f, "/ts/t", 3, tt), 0);
  assert_int_equal(susp_h5_read(f, "/ts/step", SUSP_H5_INT64, 3, ss), 0);
  assert_true(tt[2] == 1.0 && ss[2] == 200);
  assert_int_equal(susp_h5_close(&f), 0);
  tmpdir_remove(&t);
  susp_ctx_destroy(&ctx);
}

/* String datasets and string/int/double attributes read back equal (including "" and UTF-8);
 * an attribute set twice holds the last value. */
static void test_strings_attributes(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  tmpdir t;
  tmpdir_make(&t);
  char path[128];
  file_in(&t, "t.h5", path, sizeof path);
  const char *text = "[time]\ndt = 0.01 ; \xc3\xa9t\xc3\xa9\n";
  susp_h5 *f = NULL;
  assert_int_equal(susp_h5_open(ctx, path, SUSP_H5_CREATE, &f), 0);
  assert_int_equal(susp_h5_group(f, "/meta"), 0);
  assert_int_equal(susp_h5_group(f, "/meta"), 0);
  assert_int_equal(susp_h5_write_string(f, "/meta/case", text), 0);
  assert_int_equal(susp_h5_write_string(f, "/meta/empty", ""), 0);
  assert_int_equal(susp_h5_attr_set_int(f, "/meta", "schema_version", 7), 0);
  assert_int_equal(susp_h5_attr_set_int(f, "/meta", "schema_version", 1), 0);
  assert_int_equal(susp_h5_attr_set_string(f, "/", "code_version", "0.1.0"), 0);
  assert_int_equal(susp_h5_attr_set_double(f, "/meta/case", "x", -2.5e-300), 0);
  assert_int_equal(susp_h5_close(&f), 0);

  assert_int_equal(susp_h5_open(ctx, path, SUSP_H5_READ, &f), 0);
  char *s = NULL;
  assert_int_equal(susp_h5_read_string(f, "/meta/case", &s), 0);
  assert_string_equal(s, text);
  susp_free(&s);
  assert_int_equal(susp_h5_read_string(f, "/meta/empty", &s), 0);
  assert_string_equal(s, "");
  susp_free(&s);
  long long v = 0;
  assert_int_equal(susp_h5_attr_get_int(f, "/meta", "schema_version", &v), 0);
  assert_int_equal(v, 1);
  assert_int_equal(susp_h5_attr_get_string(f, "/", "code_version", &s), 0);
  assert_string_equal(s, "0.1.0");
  susp_free(&s);
  double x = 0;
  assert_int_equal(susp_h5_attr_get_double(f, "/meta/case", "x", &x), 0);
  assert_true(x == -2.5e-300);
  int exists = 0;
  assert_int_equal(susp_h5_exists(f, "/meta/case", &exists), 0);
  assert_int_equal(exists, 1);
  assert_int_equal(susp_h5_exists(f, "/nope/case", &exists), 0);
  assert_int_equal(exists, 0);
  assert_int_equal(susp_h5_close(&f), 0);
  tmpdir_remove(&t);
  susp_ctx_destroy(&ctx);
}

static int count_cb(susp_h5 *f, const char *path, void *arg) {
  (void)f;
  int *n = arg;
  if (strcmp(path, "/a/b/c") == 0 || strcmp(path, "/d") == 0) (*n)++;
  return 0;
}

/* Visiting finds every dataset below a group, with absolute paths. */
static void test_visit(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  tmpdir t;
  tmpdir_make(&t);
  char path[128];
  file_in(&t, "v.h5", path, sizeof path);
  susp_h5 *f = NULL;
  int one = 1;
  assert_int_equal(susp_h5_open(ctx, path, SUSP_H5_CREATE, &f), 0);
  assert_int_equal(susp_h5_write_int(f, "/a/b/c", 0, NULL, &one), 0);
  assert_int_equal(susp_h5_write_int(f, "/d", 0, NULL, &one), 0);
  assert_int_equal(susp_h5_group(f, "/e/f"), 0);
  assert_int_equal(susp_h5_close(&f), 0);
  assert_int_equal(susp_h5_open(ctx, path, SUSP_H5_READ, &f), 0);
  int n = 0;
  assert_int_equal(susp_h5_visit_datasets(f, "/", count_cb, &n), 0);
  assert_int_equal(n, 2);
  assert_int_equal(susp_h5_close(&f), 0);
  tmpdir_remove(&t);
  susp_ctx_destroy(&ctx);
}

/* Failures are SUSP_ERR_SYSTEM naming the file and object, and HDF5 prints nothing itself:
 * stderr is redirected to a file during the failing calls and must stay empty. */
static void test_errors_named_and_quiet(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  tmpdir t;
  tmpdir_make(&t);
  char path[128], errpath[128];
  file_in(&t, "missing.h5", path, sizeof path);
  file_in(&t, "stderr.txt", errpath, sizeof errpath);
  fflush(stderr);
  int saved = dup(fileno(stderr));
  assert_non_null(freopen(errpath, "w", stderr));
  susp_h5 *f = NULL;
  int rc_open = susp_h5_open(ctx, path, SUSP_H5_READ, &f);
  char msg_open[2048];
  snprintf(msg_open, sizeof msg_open, "%s", susp_error_message(ctx));
  susp_error_clear(ctx);
  char good[128];
  file_in(&t, "good.h5", good, sizeof good);
  int rc_create = susp_h5_open(ctx, good, SUSP_H5_CREATE, &f);
  int one = 1;
  int rc_w = susp_h5_write_int(f, "/x", 0, NULL, &one);
  int rc_dup = susp_h5_write_int(f, "/x", 0, NULL, &one);
  susp_error_clear(ctx);
  int rc_close = susp_h5_close(&f);
  susp_h5_open(ctx, good, SUSP_H5_READ, &f);
  double d;
  int rc_read = susp_h5_read_double(f, "/no/such", 1, &d);
  char msg_read[2048];
  snprintf(msg_read, sizeof msg_read, "%s", susp_error_message(ctx));
  susp_error_clear(ctx);
  int rc_attr = susp_h5_attr_get_int(f, "/", "nope", &(long long){0});
  susp_error_clear(ctx);
  susp_h5_close(&f);
  fflush(stderr);
  dup2(saved, fileno(stderr));
  close(saved);
  FILE *e = fopen(errpath, "r");
  assert_non_null(e);
  fseek(e, 0, SEEK_END);
  long errlen = ftell(e);
  fclose(e);
  assert_int_equal(rc_open, SUSP_ERR_SYSTEM);
  assert_null(f);
  assert_non_null(strstr(msg_open, path));
  assert_int_equal(rc_create, 0);
  assert_int_equal(rc_w, 0);
  assert_int_equal(rc_dup, SUSP_ERR_INTERNAL);
  assert_int_equal(rc_close, 0);
  assert_int_equal(rc_read, SUSP_ERR_SYSTEM);
  assert_non_null(strstr(msg_read, "/no/such"));
  assert_non_null(strstr(msg_read, good));
  assert_int_equal(rc_attr, SUSP_ERR_SYSTEM);
  assert_int_equal(errlen, 0);
  tmpdir_remove(&t);
  susp_ctx_destroy(&ctx);
}

/* A NaN or Inf is refused with SUSP_ERR_NONFINITE naming the dataset and the multi-index;
 * nothing is written. */
static void test_nonfinite_refused(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  tmpdir t;
  tmpdir_make(&t);
  char path[128];
  file_in(&t, "n.h5", path, sizeof path);
  susp_h5 *f = NULL;
  assert_int_equal(susp_h5_open(ctx, path, SUSP_H5_CREATE, &f), 0);
  double a[2][3] = {{0, 1, 2}, {3, 4, NAN}};
  assert_int_equal(susp_h5_write_double(f, "/p/vel", 2, (size_t[]){2, 3}, &a[0][0]),
                   SUSP_ERR_NONFINITE);
  assert_non_null(strstr(susp_error_message(ctx), "/p/vel"));
  assert_non_null(strstr(susp_error_message(ctx), "[1][2]"));
  susp_error_clear(ctx);
  a[1][2] = 0;
  a[0][1] = -INFINITY;
  assert_int_equal(susp_h5_append_double(f, "/p/series", 1, (size_t[]){6}, &a[0][0]),
                   SUSP_ERR_NONFINITE);
  assert_non_null(strstr(susp_error_message(ctx), "[1]"));
  susp_error_clear(ctx);
  assert_int_equal(susp_h5_attr_set_double(f, "/", "bad", NAN), SUSP_ERR_NONFINITE);
  susp_error_clear(ctx);
  int exists = 1;
  assert_int_equal(susp_h5_exists(f, "/p/vel", &exists), 0);
  assert_int_equal(exists, 0);
  assert_int_equal(susp_h5_close(&f), 0);
  tmpdir_remove(&t);
  susp_ctx_destroy(&ctx);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_roundtrip_shapes),       cmocka_unit_test(test_series_append),
    cmocka_unit_test(test_strings_attributes),     cmocka_unit_test(test_visit),
    cmocka_unit_test(test_errors_named_and_quiet), cmocka_unit_test(test_nonfinite_refused),
};

SUSP_TEST_MAIN(tests)
