/* Harness state of the fuzz targets (see fuzz_common.h). */
#include "fuzz_common.h"

#include <mpi.h>

static susp_ctx *fuzz_the_ctx; /* the harness's one context: libFuzzer's entry has no user data */

susp_ctx *fuzz_ctx(void) {
  if (!fuzz_the_ctx) {
    int init = 0;
    MPI_Initialized(&init);
    if (!init && MPI_Init(NULL, NULL) != MPI_SUCCESS) abort();
    if (susp_ctx_create(MPI_COMM_WORLD, &fuzz_the_ctx)) abort();
    susp_ctx_set_log_level(fuzz_the_ctx, SUSP_LOG_QUIET);
  }
  susp_error_clear(fuzz_the_ctx);
  return fuzz_the_ctx;
}

FILE *fuzz_stream(const uint8_t *data, size_t size) {
  if (size == 0) return NULL;
  return fmemopen((void *)data, size, "r");
}
