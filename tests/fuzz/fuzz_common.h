/* What the fuzz targets share: MPI and one context for the whole process (libFuzzer calls
 * LLVMFuzzerTestOneInput many times in one process, so these are the harness's own state), and
 * an assertion that stays on in every build. */
#ifndef SUSP_FUZZ_COMMON_H
#define SUSP_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "context.h"

/* A property every accepted input must have; a violation is a finding (abort: libFuzzer saves
 * the input). */
#define FUZZ_ASSERT(cond)                                                                          \
  do {                                                                                             \
    if (!(cond)) {                                                                                 \
      fprintf(stderr, "fuzz: property violated at %s:%d: %s\n", __FILE__, __LINE__, #cond);        \
      abort();                                                                                     \
    }                                                                                              \
  } while (0)

/* The context of this process (MPI initialised on first use, quiet logging). */
susp_ctx *fuzz_ctx(void);

/* The input as a read-only stream (fmemopen); NULL for an empty input. */
FILE *fuzz_stream(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#endif
