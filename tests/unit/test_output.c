/* Run output: run.h5 read back with HDF5 (values, shapes), run.xdmf well-formed and referring
 * to existing datasets, summary.json parsed with jansson, non-finite data refused.
 * With SUSP_TEST_KEEP_OUTPUT=<dir> the small run is written to <dir> and kept (the meshio
 * check in tests/cli/output.cmake reads it). */
#include "susp_test.h"

#include <ftw.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "h5io.h"
#include "output.h"

typedef struct tmpdir {
  char path[512];
  int keep;
} tmpdir;

static void tmpdir_make(tmpdir *t) {
  const char *keep = getenv("SUSP_TEST_KEEP_OUTPUT");
  t->keep = keep && keep[0];
  if (t->keep) {
    snprintf(t->path, sizeof t->path, "%s", keep);
    return;
  }
  susp_test_tmpdir_make(t->path, sizeof t->path, "output");
}

static void tmpdir_remove(tmpdir *t) {
  if (!t->keep) susp_test_tmpdir_remove(t->path);
}

enum { N = 4, NF = 3, NB = 5 };

static double val(int f, int i, int c, int which) {
  return which + 0.1 * f + 0.01 * i + 0.001 * c;
}

static susp_output_meta test_meta(void) {
  static const uint64_t seeds[2] = {42, 18446744073709551615ull};
  susp_output_meta m = {"0.1.0", "abc123def456", "Release -O2", "[time]\ndt = 0.01\n", 2, seeds};
  return m;
}

/* Field values on a GX x GY x GZ grid: u_c = x + 10 y + 100 z + 1000 c + frame, p = x y z. */
enum { GX = 4, GY = 3, GZ = 5 };
static double field_u(int f, double x, double y, double z, int c) {
  return x + 10 * y + 100 * z + 1000 * c + f;
}

static void write_fields(susp_output *out) {
  double x[GX], y[GY], z[GZ], u[GX][GY][GZ][3], p[GX][GY][GZ];
  for (int i = 0; i < GX; i++)
    x[i] = 0.5 * i;
  for (int j = 0; j < GY; j++)
    y[j] = j * j; /* non-uniform, like a Chebyshev grid */
  for (int k = 0; k < GZ; k++)
    z[k] = 2.0 * k;
  for (int f = 0; f < 2; f++) {
    for (int i = 0; i < GX; i++)
      for (int j = 0; j < GY; j++)
        for (int k = 0; k < GZ; k++) {
          for (int c = 0; c < 3; c++)
            u[i][j][k][c] = field_u(f, x[i], y[j], z[k], c);
          p[i][j][k] = x[i] * y[j] * z[k];
        }
    const susp_output_field fl[2] = {{"velocity", 3, &u[0][0][0][0]}, {"pressure", 1, &p[0][0][0]}};
    const susp_output_fields fs = {10 * f, 0.5 * f, {GX, GY, GZ}, {x, y, z}, 2, fl};
    assert_int_equal(susp_output_fields_write(out, &fs), 0);
  }
}

static void write_run(susp_ctx *ctx, const char *dir);

/* Fields are stored x fastest ([nz][ny][nx][c]) with their coordinates. */
static void test_fields_layout(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  tmpdir t;
  tmpdir_make(&t);
  write_run(ctx, t.path);
  char path[600];
  snprintf(path, sizeof path, "%s/run.h5", t.path);
  susp_h5 *f = NULL;
  assert_int_equal(susp_h5_open(ctx, path, SUSP_H5_READ, &f), 0);
  double u[GZ][GY][GX][3], y[GY];
  assert_int_equal(
      susp_h5_read_double(f, "/fields/frame_000001/velocity", GX * GY * GZ * 3, &u[0][0][0][0]), 0);
  assert_int_equal(susp_h5_read_double(f, "/fields/frame_000001/y", GY, y), 0);
  for (int k = 0; k < GZ; k++)
    for (int j = 0; j < GY; j++)
      for (int i = 0; i < GX; i++)
        for (int c = 0; c < 3; c++)
          assert_close(u[k][j][i][c], field_u(1, 0.5 * i, y[j], 2.0 * k, c), 0.0);
  assert_int_equal(susp_h5_close(&f), 0);
  snprintf(path, sizeof path, "%s/fields.xdmf", t.path);
  FILE *x = fopen(path, "r");
  assert_non_null(x);
  char buf[8192];
  size_t len = fread(buf, 1, sizeof buf - 1, x);
  buf[len] = '\0';
  fclose(x);
  assert_non_null(strstr(buf, "3DRectMesh\" Dimensions=\"5 3 4\""));
  assert_non_null(strstr(buf, "</Xdmf>"));
  tmpdir_remove(&t);
  susp_ctx_destroy(&ctx);
}

/* A run of N particles, NF frames (stresslets in the last), a scalar, a tensor, a 1- and a
 * 3-component profile. */
static void write_run(susp_ctx *ctx, const char *dir) {
  susp_output_meta meta = test_meta();
  susp_output *out = NULL;
  assert_int_equal(susp_output_create(ctx, dir, &meta, &out), 0);
  susp_particles *p = NULL;
  assert_int_equal(susp_particles_create(ctx, N, &p), 0);
  for (int i = 0; i < N; i++) {
    p->radius[i] = 1.0 + 0.1 * i;
    p->rho[i] = 1.1 * p->radius[i];
    p->species[i] = i % 2;
  }
  assert_int_equal(susp_output_particle_info(out, p), 0);
  double a[6][N][5]; /* per array kind: [N][up to 5] */
  for (int f = 0; f < NF; f++) {
    for (int w = 0; w < 6; w++)
      for (int i = 0; i < N; i++)
        for (int c = 0; c < 5; c++)
          a[w][i][c] = val(f, i, c, w);
    double pos[N][3], quat[N][4], v[N][3], om[N][3], fo[N][3], st[N][5];
    for (int i = 0; i < N; i++)
      for (int c = 0; c < 5; c++) {
        if (c < 3)
          pos[i][c] = a[0][i][c], v[i][c] = a[2][i][c], om[i][c] = a[3][i][c],
          fo[i][c] = a[4][i][c];
        if (c < 4) quat[i][c] = a[1][i][c];
        st[i][c] = a[5][i][c];
      }
    susp_output_frame fr = {10 * f,     0.5 * f,     N,
                            &pos[0][0], &quat[0][0], &v[0][0],
                            &om[0][0],  &fo[0][0],   f == NF - 1 ? &st[0][0] : NULL};
    assert_int_equal(susp_output_frame_write(out, &fr), 0);
    assert_int_equal(susp_output_scalar(out, "mean_velocity", "a gamma", 10 * f, 0.5 * f, 1.5 * f),
                     0);
    if (f < 2) {
      double stress[3][3] = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9.0 + f}};
      assert_int_equal(susp_output_tensor(out, "particle_stress", "mu gamma", 10 * f, 0.5 * f, 2,
                                          (size_t[]){3, 3}, &stress[0][0]),
                       0);
      double edges[NB + 1], phi[NB], u[NB][3];
      for (int k = 0; k <= NB; k++)
        edges[k] = 2.0 * k;
      for (int k = 0; k < NB; k++) {
        phi[k] = 0.1 * k + f;
        for (int c = 0; c < 3; c++)
          u[k][c] = k + c + 10.0 * f;
      }
      assert_int_equal(susp_output_profile(out, "phi", "", 10 * f, 0.5 * f, NB, 1, edges, phi), 0);
      assert_int_equal(susp_output_profile(out, "velocity_profile", "a gamma", 10 * f, 0.5 * f, NB,
                                           3, edges, &u[0][0]),
                       0);
    }
  }
  write_fields(out);
  assert_int_equal(susp_output_frame_count(out), NF);
  assert_int_equal(susp_output_flush(out), 0);
  assert_int_equal(susp_output_close(&out), 0);
  assert_null(out);
  susp_particles_destroy(&p);
}

static void check_shape(susp_h5 *f, const char *path, int rank, size_t d0, size_t d1, size_t d2) {
  susp_h5_type type;
  int r;
  size_t dims[SUSP_H5_MAX_RANK];
  if (susp_h5_info(f, path, &type, &r, dims)) fail_msg("no dataset %s", path);
  size_t want[3] = {d0, d1, d2};
  if (r != rank) fail_msg("%s: rank %d, expected %d", path, r, rank);
  for (int d = 0; d < rank; d++)
    if (dims[d] != want[d]) fail_msg("%s: dims[%d] = %zu, expected %zu", path, d, dims[d], want[d]);
}

static void check_meta(susp_h5 *f) {
  long long v = 0;
  char *s = NULL;
  assert_int_equal(susp_h5_attr_get_int(f, "/meta", "schema_version", &v), 0);
  assert_int_equal(v, SUSP_OUTPUT_SCHEMA_VERSION);
  assert_int_equal(susp_h5_attr_get_string(f, "/meta", "git_hash", &s), 0);
  assert_string_equal(s, "abc123def456");
  susp_free(&s);
  assert_int_equal(susp_h5_read_string(f, "/meta/case", &s), 0);
  assert_string_equal(s, "[time]\ndt = 0.01\n");
  susp_free(&s);
  uint64_t seeds[2];
  assert_int_equal(susp_h5_read(f, "/meta/seeds", SUSP_H5_UINT64, 2, seeds), 0);
  assert_true(seeds[0] == 42 && seeds[1] == 18446744073709551615ull);
}

static void check_particles(susp_h5 *f) {
  double r[N], x[N][3];
  int sp[N];
  assert_int_equal(susp_h5_read_double(f, "/particles/radius", N, r), 0);
  assert_int_equal(susp_h5_read_int(f, "/particles/species", N, sp), 0);
  assert_true(r[3] == 1.0 + 0.1 * 3 && sp[3] == 1);
  check_shape(f, "/particles/step", 1, NF, 0, 0);
  check_shape(f, "/particles/frame_000001/orientation", 2, N, 4, 0);
  check_shape(f, "/particles/frame_000002/stresslet", 2, N, 5, 0);
  int exists = 1;
  assert_int_equal(susp_h5_exists(f, "/particles/frame_000001/stresslet", &exists), 0);
  assert_int_equal(exists, 0);
  assert_int_equal(susp_h5_read_double(f, "/particles/frame_000001/velocity", 3 * N, &x[0][0]), 0);
  for (int i = 0; i < N; i++)
    for (int c = 0; c < 3; c++)
      assert_true(x[i][c] == val(1, i, c, 2));
  int64_t steps[NF];
  double times[NF];
  assert_int_equal(susp_h5_read(f, "/particles/step", SUSP_H5_INT64, NF, steps), 0);
  assert_int_equal(susp_h5_read_double(f, "/particles/time", NF, times), 0);
  assert_true(steps[2] == 20 && times[2] == 1.0);
}

static void check_diagnostics(susp_h5 *f) {
  check_shape(f, "/diagnostics/mean_velocity/value", 1, NF, 0, 0);
  check_shape(f, "/diagnostics/mean_velocity/time", 1, NF, 0, 0);
  check_shape(f, "/diagnostics/particle_stress/value", 3, 2, 3, 3);
  check_shape(f, "/diagnostics/phi/value", 2, 2, NB, 0);
  check_shape(f, "/diagnostics/phi/edges", 1, NB + 1, 0, 0);
  check_shape(f, "/diagnostics/velocity_profile/value", 3, 2, NB, 3);
  double ms[NF], st[2][3][3], u[2][NB][3];
  assert_int_equal(susp_h5_read_double(f, "/diagnostics/mean_velocity/value", NF, ms), 0);
  assert_true(ms[2] == 3.0);
  assert_int_equal(susp_h5_read_double(f, "/diagnostics/particle_stress/value", 18, &st[0][0][0]),
                   0);
  assert_true(st[1][2][2] == 10.0 && st[0][0][1] == 2.0);
  assert_int_equal(
      susp_h5_read_double(f, "/diagnostics/velocity_profile/value", 2 * NB * 3, &u[0][0][0]), 0);
  assert_true(u[1][4][2] == 4 + 2 + 10.0);
  char *s = NULL;
  assert_int_equal(susp_h5_attr_get_string(f, "/diagnostics/particle_stress", "units", &s), 0);
  assert_string_equal(s, "mu gamma");
  susp_free(&s);
  assert_int_equal(susp_h5_attr_get_string(f, "/diagnostics/phi", "kind", &s), 0);
  assert_string_equal(s, "profile");
  susp_free(&s);
}

/* Write the run, read run.h5 back: metadata, particle arrays (values and shapes), series. */
static void test_run_h5_readback(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  tmpdir t;
  tmpdir_make(&t);
  write_run(ctx, t.path);
  char path[600];
  snprintf(path, sizeof path, "%s/run.h5", t.path);
  susp_h5 *f = NULL;
  assert_int_equal(susp_h5_open(ctx, path, SUSP_H5_READ, &f), 0);
  check_meta(f);
  check_particles(f);
  check_diagnostics(f);
  assert_int_equal(susp_h5_close(&f), 0);
  tmpdir_remove(&t);
  susp_ctx_destroy(&ctx);
}

static char *slurp(const char *path) {
  FILE *fp = fopen(path, "rb");
  assert_non_null(fp);
  fseek(fp, 0, SEEK_END);
  long len = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  char *buf = calloc((size_t)len + 1, 1);
  assert_non_null(buf);
  assert_int_equal(fread(buf, 1, (size_t)len, fp), (size_t)len);
  fclose(fp);
  return buf;
}

/* Minimal well-formedness check: every start tag is closed in order (a stack of names);
 * processing instructions and self-closing tags are skipped. Returns the number of elements. */
static int xml_balanced(const char *s) {
  char stack[32][32];
  int depth = 0, elements = 0;
  for (const char *c = strchr(s, '<'); c; c = strchr(c + 1, '<')) {
    const char *end = strchr(c, '>');
    if (!end) fail_msg("unterminated tag");
    if (c[1] == '?') continue;
    int closing = c[1] == '/';
    const char *name = c + 1 + closing;
    size_t len = strcspn(name, " />\n");
    if (len == 0 || len >= 32) fail_msg("bad tag name");
    if (closing) {
      if (depth == 0 || strncmp(stack[depth - 1], name, len) != 0 || stack[depth - 1][len])
        fail_msg("closing tag </%.*s> does not match", (int)len, name);
      depth--;
    } else {
      elements++;
      if (end[-1] == '/') continue;
      if (depth == 32) fail_msg("too deep");
      snprintf(stack[depth++], 32, "%.*s", (int)len, name);
    }
  }
  if (depth != 0) fail_msg("%d elements left open", depth);
  return elements;
}

/* run.xdmf: XDMF 3 temporal collection of NF Polyvertex grids, well-formed, every HDF
 * reference names a dataset that exists in run.h5 with the stated first dimension. */
static void test_xdmf_wellformed(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  tmpdir t;
  tmpdir_make(&t);
  write_run(ctx, t.path);
  char path[600];
  snprintf(path, sizeof path, "%s/run.xdmf", t.path);
  char *x = slurp(path);
  assert_true(xml_balanced(x) > 0);
  assert_non_null(strstr(x, "<Xdmf Version=\"3.0\""));
  assert_non_null(strstr(x, "CollectionType=\"Temporal\""));
  int grids = 0, polys = 0, refs = 0;
  for (const char *c = x; (c = strstr(c, "GridType=\"Uniform\"")); c++)
    grids++;
  for (const char *c = x; (c = strstr(c, "TopologyType=\"Polyvertex\"")); c++)
    polys++;
  assert_int_equal(grids, NF);
  assert_int_equal(polys, NF);
  snprintf(path, sizeof path, "%s/run.h5", t.path);
  susp_h5 *f = NULL;
  assert_int_equal(susp_h5_open(ctx, path, SUSP_H5_READ, &f), 0);
  for (const char *c = x; (c = strstr(c, ">run.h5:")); c++) {
    char ds[256];
    size_t len = strcspn(c + 8, "<");
    snprintf(ds, sizeof ds, "%.*s", (int)len, c + 8);
    const char *dim = c;
    while (dim > x && strncmp(dim, "Dimensions=\"", 12) != 0)
      dim--;
    susp_h5_type type;
    int rank;
    size_t dims[SUSP_H5_MAX_RANK];
    if (susp_h5_info(f, ds, &type, &rank, dims)) fail_msg("XDMF refers to missing %s", ds);
    assert_int_equal(strtol(dim + 12, NULL, 10), (long)dims[0]);
    refs++;
  }
  assert_true(refs >= NF * 9);
  assert_int_equal(susp_h5_close(&f), 0);
  free(x);
  tmpdir_remove(&t);
  susp_ctx_destroy(&ctx);
}

/* summary.json parses with jansson and holds what was added: schema_version, code, seeds
 * (decimal strings), nested keys, effects, validation with error and passed, timers; numbers
 * round-trip exactly (17 significant digits). */
static void test_summary_json(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  tmpdir t;
  tmpdir_make(&t);
  susp_output_meta meta = test_meta();
  susp_summary *s = NULL;
  assert_int_equal(susp_summary_create(ctx, &meta, &s), 0);
  assert_int_equal(susp_summary_append_string(s, "effects", "hydrodynamics"), 0);
  assert_int_equal(susp_summary_append_string(s, "effects", "contact"), 0);
  assert_int_equal(susp_summary_set_int(s, "solver.fcm.iterations", 17), 0);
  assert_int_equal(susp_summary_set_number(s, "solver.fcm.residual", 0.1 / 3.0), 0);
  assert_int_equal(susp_summary_set_string(s, "backend", "fcm"), 0);
  assert_int_equal(susp_summary_set_bool(s, "solver.fcm.converged", 1), 0);
  assert_int_equal(susp_summary_set_numbers(s, "diagnostics.phi_mean", 2, (double[]){0.3, 0.31}),
                   0);
  susp_summary_check chk = {"stokes_drag", "Stokes (1851): F = 6 pi mu a U", 6 * M_PI, 18.9, 0,
                            1e-2};
  int passed = -1;
  assert_int_equal(susp_summary_add_validation(s, &chk, &passed), 0);
  assert_int_equal(passed, 1);
  susp_timer_start(ctx, "spread");
  susp_timer_stop(ctx, "spread");
  assert_int_equal(susp_summary_add_timers(s, ctx), 0);
  /* errors: NaN, a key through a non-object */
  assert_int_equal(susp_summary_set_number(s, "bad", NAN), SUSP_ERR_NONFINITE);
  assert_non_null(strstr(susp_error_message(ctx), "bad"));
  susp_error_clear(ctx);
  assert_int_equal(susp_summary_set_int(s, "backend.x", 1), SUSP_ERR_INTERNAL);
  susp_error_clear(ctx);
  char path[600];
  snprintf(path, sizeof path, "%s/summary.json", t.path);
  assert_int_equal(susp_summary_write(s, path), 0);
  susp_summary_destroy(&s);
  assert_null(s);

  json_error_t err;
  json_t *root = json_load_file(path, 0, &err);
  if (!root) fail_msg("summary.json does not parse: %s (line %d)", err.text, err.line);
  assert_int_equal(json_integer_value(json_object_get(root, "schema_version")), 1);
  assert_string_equal(json_string_value(json_object_get(json_object_get(root, "code"), "git_hash")),
                      "abc123def456");
  assert_string_equal(json_string_value(json_array_get(json_object_get(root, "seeds"), 1)),
                      "18446744073709551615");
  json_t *fcm = json_object_get(json_object_get(root, "solver"), "fcm");
  assert_int_equal(json_integer_value(json_object_get(fcm, "iterations")), 17);
  assert_true(json_real_value(json_object_get(fcm, "residual")) == 0.1 / 3.0);
  assert_true(json_is_true(json_object_get(fcm, "converged")));
  assert_int_equal(json_array_size(json_object_get(root, "effects")), 2);
  json_t *v = json_object_get(json_object_get(root, "validation"), "stokes_drag");
  assert_true(json_real_value(json_object_get(v, "reference")) == 6 * M_PI);
  assert_true(json_real_value(json_object_get(v, "error")) == fabs(18.9 - 6 * M_PI));
  assert_non_null(json_object_get(v, "rel_error"));
  assert_true(json_is_true(json_object_get(v, "passed")));
  assert_non_null(json_object_get(v, "source"));
  json_t *tm = json_object_get(json_object_get(root, "timers"), "spread");
  assert_int_equal(json_integer_value(json_object_get(tm, "count")), 1);
  assert_true(json_real_value(json_object_get(tm, "seconds")) >= 0);
  assert_null(json_object_get(root, "bad"));
  json_decref(root);
  tmpdir_remove(&t);
  susp_ctx_destroy(&ctx);
}

/* A NaN in a frame's force ([2][1]) or a diagnostic is SUSP_ERR_NONFINITE naming the dataset
 * and index; nothing of that call is written; frames before info or of the wrong size are
 * internal errors. */
static void test_nonfinite_rejected(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  tmpdir t;
  tmpdir_make(&t);
  char dir[600];
  snprintf(dir, sizeof dir, "%s/nan", t.path);
  susp_output *out = NULL;
  assert_int_equal(susp_output_create(ctx, dir, NULL, &out), 0);
  susp_particles *p = NULL;
  assert_int_equal(susp_particles_create(ctx, N, &p), 0);
  double force[N][3] = {{0}};
  susp_output_frame fr = {0, 0.0, N, p->pos, p->quat, NULL, NULL, &force[0][0], NULL};
  assert_int_equal(susp_output_frame_write(out, &fr), SUSP_ERR_INTERNAL); /* before info */
  susp_error_clear(ctx);
  assert_int_equal(susp_output_particle_info(out, p), 0);
  assert_int_equal(susp_output_frame_write(out, &fr), 0);
  force[2][1] = NAN;
  assert_int_equal(susp_output_frame_write(out, &fr), SUSP_ERR_NONFINITE);
  assert_non_null(strstr(susp_error_message(ctx), "frame_000001/force"));
  assert_non_null(strstr(susp_error_message(ctx), "[2][1]"));
  susp_error_clear(ctx);
  assert_int_equal(susp_output_frame_count(out), 1);
  fr.n = N - 1;
  force[2][1] = 0;
  assert_int_equal(susp_output_frame_write(out, &fr), SUSP_ERR_INTERNAL);
  susp_error_clear(ctx);
  assert_int_equal(susp_output_scalar(out, "pressure", NULL, 0, 0.0, INFINITY), SUSP_ERR_NONFINITE);
  assert_non_null(strstr(susp_error_message(ctx), "pressure"));
  susp_error_clear(ctx);
  assert_int_equal(susp_output_close(&out), 0);
  char path[700];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  susp_h5 *f = NULL;
  int exists = 1;
  assert_int_equal(susp_h5_open(ctx, path, SUSP_H5_READ, &f), 0);
  assert_int_equal(susp_h5_exists(f, "/particles/frame_000001", &exists), 0);
  assert_int_equal(exists, 0);
  assert_int_equal(susp_h5_exists(f, "/diagnostics/pressure", &exists), 0);
  assert_int_equal(exists, 0);
  check_shape(f, "/particles/time", 1, 1, 0, 0);
  assert_int_equal(susp_h5_close(&f), 0);
  susp_particles_destroy(&p);
  tmpdir_remove(&t);
  susp_ctx_destroy(&ctx);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_fields_layout),      cmocka_unit_test(test_run_h5_readback),
    cmocka_unit_test(test_xdmf_wellformed),    cmocka_unit_test(test_summary_json),
    cmocka_unit_test(test_nonfinite_rejected),
};

SUSP_TEST_MAIN(tests)
