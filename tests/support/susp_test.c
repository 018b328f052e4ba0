#include "susp_test.h"

#include <ftw.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>

int susp_test_run(int argc, char **argv, const char *group, const struct CMUnitTest *tests,
                  size_t ntests) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int failures = _cmocka_run_group_tests(group, tests, ntests, NULL, NULL);
  /* A test fails if it fails on any rank. */
  int total = 0;
  MPI_Allreduce(&failures, &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  MPI_Finalize();
  return total ? 1 : 0;
}

susp_ctx *susp_test_ctx(void) {
  susp_ctx *ctx = NULL;
  if (susp_ctx_create(MPI_COMM_WORLD, &ctx)) abort();
  susp_ctx_set_log_level(ctx, SUSP_LOG_WARN);
  return ctx;
}

void susp_test_tmpdir_make(char *path, size_t cap, const char *tag) {
  snprintf(path, cap, "/tmp/susp_%s_XXXXXX", tag);
  if (!mkdtemp(path)) fail_msg("cannot create a temporary directory for %s", tag);
}

static int tmpdir_remove_entry(const char *p, const struct stat *sb, int flag, struct FTW *ftw) {
  (void)sb;
  (void)flag;
  (void)ftw;
  return remove(p);
}

void susp_test_tmpdir_remove(const char *path) {
  nftw(path, tmpdir_remove_entry, 8, FTW_DEPTH | FTW_PHYS);
}

void susp_test_write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

double susp_test_env_real(const char *name, double dflt) {
  const char *v = getenv(name);
  return v && *v ? atof(v) : dflt;
}
