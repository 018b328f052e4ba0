/* Checkpoints: bit-exact round trip, atomic replacement surviving a simulated crash. */
#include "susp_test.h"

#include <float.h>
#include <ftw.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "checkpoint.h"

typedef struct tmpdir {
  char path[64];
} tmpdir;

static void tmpdir_make(tmpdir *t) {
  susp_test_tmpdir_make(t->path, sizeof t->path, "ckpt");
}
static void tmpdir_remove(tmpdir *t) {
  susp_test_tmpdir_remove(t->path);
}

enum { NP = 7 };

/* A state like the integrator's: positions [NP][3] with awkward values (-0, subnormal, max,
 * values whose decimal form does not round-trip in 15 digits), AB3 history [3][NP][3],
 * species [NP], PRNG state (uint64 [4]), step, time, a string. `salt` makes states differ. */
typedef struct state {
  double pos[NP][3];
  double hist[3][NP][3];
  int species[NP];
  uint64_t rng[4];
  int64_t step;
  double time;
} state;

static void state_fill(state *s, int salt) {
  for (int i = 0; i < NP; i++)
    for (int d = 0; d < 3; d++)
      s->pos[i][d] = (i + 1) * 0.1 + d / 3.0 + salt * M_PI;
  s->pos[0][0] = -0.0;
  s->pos[1][1] = 4.9e-324;
  s->pos[2][2] = DBL_MAX;
  s->pos[3][0] = nextafter(1.0, 2.0);
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < NP; i++)
      for (int d = 0; d < 3; d++)
        s->hist[k][i][d] = sin(1.0 + k + 3 * i + d + salt);
  for (int i = 0; i < NP; i++)
    s->species[i] = (i + salt) % 3;
  s->rng[0] = 0x9E3779B97F4A7C15ull + (uint64_t)salt;
  s->rng[1] = UINT64_MAX;
  s->rng[2] = 0;
  s->rng[3] = 1ull << 63;
  s->step = 123456789012ll + salt;
  s->time = 0.1 * (1 + salt);
}

static susp_checkpoint *state_pack(susp_ctx *ctx, const state *s) {
  susp_checkpoint *ck = NULL;
  assert_int_equal(susp_checkpoint_create(ctx, &ck), 0);
  assert_int_equal(susp_checkpoint_set_double(ck, "state/pos", 2, (size_t[]){NP, 3}, &s->pos[0][0]),
                   0);
  assert_int_equal(
      susp_checkpoint_set_double(ck, "ab3/history", 3, (size_t[]){3, NP, 3}, &s->hist[0][0][0]), 0);
  assert_int_equal(susp_checkpoint_set_int(ck, "state/species", 1, (size_t[]){NP}, s->species), 0);
  assert_int_equal(susp_checkpoint_set(ck, "rng.state", SUSP_H5_UINT64, 1, (size_t[]){4}, s->rng),
                   0);
  assert_int_equal(susp_checkpoint_set_long(ck, "step", s->step), 0);
  assert_int_equal(susp_checkpoint_set_real(ck, "time", s->time), 0);
  assert_int_equal(susp_checkpoint_set_string(ck, "backend", "fcm"), 0);
  return ck;
}

/* Every entry of ck equals s bit for bit (memcmp), with the same shapes. */
static void state_check(const susp_checkpoint *ck, const state *s) {
  assert_int_equal(susp_checkpoint_count(ck), 7);
  const double *d = NULL;
  int rank = -1;
  size_t dims[SUSP_H5_MAX_RANK];
  assert_int_equal(susp_checkpoint_get_double(ck, "state/pos", &rank, dims, &d), 0);
  assert_true(rank == 2 && dims[0] == NP && dims[1] == 3);
  assert_memory_equal(d, s->pos, sizeof s->pos);
  assert_int_equal(susp_checkpoint_get_double(ck, "ab3/history", &rank, dims, &d), 0);
  assert_true(rank == 3 && dims[0] == 3 && dims[1] == NP && dims[2] == 3);
  assert_memory_equal(d, s->hist, sizeof s->hist);
  const int *iv = NULL;
  assert_int_equal(susp_checkpoint_get_int(ck, "state/species", &rank, dims, &iv), 0);
  assert_memory_equal(iv, s->species, sizeof s->species);
  const void *u = NULL;
  assert_int_equal(susp_checkpoint_get(ck, "rng.state", SUSP_H5_UINT64, &rank, dims, &u), 0);
  assert_memory_equal(u, s->rng, sizeof s->rng);
  int64_t step = 0;
  double t = 0;
  const char *b = NULL;
  assert_int_equal(susp_checkpoint_get_long(ck, "step", &step), 0);
  assert_true(step == s->step);
  assert_int_equal(susp_checkpoint_get_real(ck, "time", &t), 0);
  assert_memory_equal(&t, &s->time, sizeof t);
  assert_int_equal(susp_checkpoint_get_string(ck, "backend", &b), 0);
  assert_string_equal(b, "fcm");
}

/* Write, read back: identical bits and shapes for every type. */
static void test_roundtrip_bits(void **st) {
  (void)st;
  susp_ctx *ctx = susp_test_ctx();
  tmpdir t;
  tmpdir_make(&t);
  char path[128];
  snprintf(path, sizeof path, "%s/ck.h5", t.path);
  state s;
  state_fill(&s, 0);
  susp_checkpoint *ck = state_pack(ctx, &s);
  assert_int_equal(susp_checkpoint_write(ck, path), 0);
  susp_checkpoint_destroy(&ck);
  assert_null(ck);
  assert_int_equal(access(path, F_OK), 0);
  char tmp[160];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  assert_int_not_equal(access(tmp, F_OK), 0); /* renamed away */
  assert_int_equal(susp_checkpoint_read(ctx, path, &ck), 0);
  state_check(ck, &s);
  double out[NP * 3];
  assert_int_equal(susp_checkpoint_copy_double(ck, "state/pos", NP * 3, out), 0);
  assert_memory_equal(out, s.pos, sizeof out);
  susp_checkpoint_destroy(&ck);
  tmpdir_remove(&t);
  susp_ctx_destroy(&ctx);
}

/* A crash after the temp file is complete but before the rename, and a crash that leaves a
 * truncated temp file: the previous checkpoint stays readable and bit-identical; the next
 * normal write replaces it and removes the temp file. */
static void test_crash_keeps_previous(void **st) {
  (void)st;
  susp_ctx *ctx = susp_test_ctx();
  tmpdir t;
  tmpdir_make(&t);
  char path[128], tmp[160];
  snprintf(path, sizeof path, "%s/ck.h5", t.path);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  state s0, s1;
  state_fill(&s0, 0);
  state_fill(&s1, 1);
  susp_checkpoint *ck0 = state_pack(ctx, &s0), *ck1 = state_pack(ctx, &s1), *rd = NULL;
  assert_int_equal(susp_checkpoint_write(ck0, path), 0);

  susp_checkpoint_fault faults[2] = {SUSP_CHECKPOINT_FAULT_BEFORE_RENAME,
                                     SUSP_CHECKPOINT_FAULT_TRUNCATED};
  for (int k = 0; k < 2; k++) {
    susp_checkpoint_set_fault(ck1, faults[k]);
    assert_int_equal(susp_checkpoint_write(ck1, path), SUSP_ERR_SYSTEM);
    assert_non_null(strstr(susp_error_message(ctx), "simulated crash"));
    susp_error_clear(ctx);
    assert_int_equal(access(tmp, F_OK), 0);
    assert_int_equal(susp_checkpoint_read(ctx, path, &rd), 0);
    state_check(rd, &s0);
    susp_checkpoint_destroy(&rd);
  }
  /* the truncated temp file is an error on reading, not a crash */
  assert_int_equal(susp_checkpoint_read(ctx, tmp, &rd), SUSP_ERR_SYSTEM);
  assert_null(rd);
  susp_error_clear(ctx);

  susp_checkpoint_set_fault(ck1, SUSP_CHECKPOINT_FAULT_NONE);
  assert_int_equal(susp_checkpoint_write(ck1, path), 0);
  assert_int_not_equal(access(tmp, F_OK), 0);
  assert_int_equal(susp_checkpoint_read(ctx, path, &rd), 0);
  state_check(rd, &s1);
  susp_checkpoint_destroy(&rd);
  susp_checkpoint_destroy(&ck0);
  susp_checkpoint_destroy(&ck1);
  tmpdir_remove(&t);
  susp_ctx_destroy(&ctx);
}

/* Missing entries and wrong types are input errors naming the entry and file; a missing file
 * with a leftover temp file gets a hint; non-finite values and bad names are refused. */
static void test_errors(void **st) {
  (void)st;
  susp_ctx *ctx = susp_test_ctx();
  tmpdir t;
  tmpdir_make(&t);
  char path[128], tmp[160];
  snprintf(path, sizeof path, "%s/ck.h5", t.path);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  state s;
  state_fill(&s, 0);
  susp_checkpoint *ck = state_pack(ctx, &s), *rd = NULL;
  susp_checkpoint_set_fault(ck, SUSP_CHECKPOINT_FAULT_BEFORE_RENAME);
  assert_int_equal(susp_checkpoint_write(ck, path), SUSP_ERR_SYSTEM);
  susp_error_clear(ctx);
  assert_int_equal(susp_checkpoint_read(ctx, path, &rd), SUSP_ERR_SYSTEM);
  assert_non_null(strstr(susp_error_hint_get(ctx), ".tmp"));
  susp_error_clear(ctx);
  assert_int_equal(rename(tmp, path), 0);
  assert_int_equal(susp_checkpoint_read(ctx, path, &rd), 0);
  double v = 0;
  assert_int_equal(susp_checkpoint_get_real(rd, "nope", &v), SUSP_ERR_INPUT);
  assert_non_null(strstr(susp_error_message(ctx), "nope"));
  assert_non_null(strstr(susp_error_message(ctx), path));
  susp_error_clear(ctx);
  assert_int_equal(susp_checkpoint_get_real(rd, "step", &v), SUSP_ERR_INPUT);
  susp_error_clear(ctx);
  assert_int_equal(susp_checkpoint_get_real(rd, "state/pos", &v), SUSP_ERR_INPUT);
  susp_error_clear(ctx);
  double bad[2] = {1.0, NAN};
  assert_int_equal(susp_checkpoint_set_double(ck, "x", 1, (size_t[]){2}, bad), SUSP_ERR_NONFINITE);
  assert_non_null(strstr(susp_error_message(ctx), "[1]"));
  susp_error_clear(ctx);
  const char *names[] = {"", "/abs", "a//b", "a/", ".hidden", "a/../b", "sp ace"};
  for (int k = 0; k < 7; k++) {
    assert_int_equal(susp_checkpoint_set_real(ck, names[k], 1.0), SUSP_ERR_INTERNAL);
    susp_error_clear(ctx);
  }
  /* replacing an entry keeps one entry with the new value */
  assert_int_equal(susp_checkpoint_set_real(ck, "time", 2.5), 0);
  assert_int_equal(susp_checkpoint_count(ck), 7);
  assert_int_equal(susp_checkpoint_get_real(ck, "time", &v), 0);
  assert_true(v == 2.5);
  susp_checkpoint_destroy(&rd);
  susp_checkpoint_destroy(&ck);
  susp_checkpoint_destroy(&ck); /* NULL-safe */
  tmpdir_remove(&t);
  susp_ctx_destroy(&ctx);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_roundtrip_bits),
    cmocka_unit_test(test_crash_keeps_previous),
    cmocka_unit_test(test_errors),
};

SUSP_TEST_MAIN(tests)
