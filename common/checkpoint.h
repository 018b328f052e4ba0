/* Checkpoints: a container of named arrays (double, int, int64, uint64 with shapes), scalars and
 * strings, written atomically to one HDF5 file and read back bit for bit.
 *
 * The caller (the time integrator) decides the contents: positions, AB3 history, step, time,
 * PRNG state (uint64 arrays), backend warm starts. Names are HDF5-style relative paths
 * ("state/pos", "fcm/warm_start"): segments of [A-Za-z0-9_.-] starting with a letter, digit or
 * '_', separated by single '/'. A name holds one entry; setting it again replaces it.
 *
 * Writing (collective): rank 0 writes `<path>.tmp`, flushes and closes it, fsyncs it, renames it
 * over `<path>` and fsyncs the directory, so `<path>` is always either the previous complete
 * checkpoint or the new one. Non-finite doubles are refused (SUSP_ERR_NONFINITE): a checkpoint
 * is the last good state. Every rank returns the same result.
 * Reading (collective): every rank opens the file read-only and gets the full contents.
 * File layout: root attributes format = "susp-checkpoint", checkpoint_version = 1; one dataset
 * per entry at "/<name>" (scalars are rank-0 datasets; strings fixed-length UTF-8).
 */
#ifndef SUSP_CHECKPOINT_H
#define SUSP_CHECKPOINT_H

#include <stddef.h>
#include <stdint.h>

#include "context.h"
#include "h5io.h"

enum { SUSP_CHECKPOINT_VERSION = 1 };

typedef struct susp_checkpoint susp_checkpoint;

int susp_checkpoint_create(susp_ctx *ctx, susp_checkpoint **ck);
void susp_checkpoint_destroy(susp_checkpoint **ck);

/* Store a copy of an array of `type` (SUSP_H5_DOUBLE/INT/INT64/UINT64) with shape
 * dims[rank] (rank 0..SUSP_H5_MAX_RANK; rank 0 = one element). */
int susp_checkpoint_set(susp_checkpoint *ck, const char *name, susp_h5_type type, int rank,
                        const size_t *dims, const void *data);
int susp_checkpoint_set_double(susp_checkpoint *ck, const char *name, int rank, const size_t *dims,
                               const double *data);
int susp_checkpoint_set_int(susp_checkpoint *ck, const char *name, int rank, const size_t *dims,
                            const int *data);
/* Scalars and strings. */
int susp_checkpoint_set_real(susp_checkpoint *ck, const char *name, double value);
int susp_checkpoint_set_long(susp_checkpoint *ck, const char *name, int64_t value);
int susp_checkpoint_set_string(susp_checkpoint *ck, const char *name, const char *value);

/* Number of entries, and 1 if an entry exists. */
int susp_checkpoint_count(const susp_checkpoint *ck);
int susp_checkpoint_has(const susp_checkpoint *ck, const char *name);

/* Look up an entry; a missing entry or one of another type is SUSP_ERR_INPUT naming the entry
 * (and the file it was read from). *data points into the container (valid until it is
 * destroyed or the entry replaced); rank/dims may be NULL. */
int susp_checkpoint_get(const susp_checkpoint *ck, const char *name, susp_h5_type type, int *rank,
                        size_t dims[SUSP_H5_MAX_RANK], const void **data);
int susp_checkpoint_get_double(const susp_checkpoint *ck, const char *name, int *rank,
                               size_t dims[SUSP_H5_MAX_RANK], const double **data);
int susp_checkpoint_get_int(const susp_checkpoint *ck, const char *name, int *rank,
                            size_t dims[SUSP_H5_MAX_RANK], const int **data);
/* Copy an array into out, which must hold exactly `count` elements (else SUSP_ERR_INPUT). */
int susp_checkpoint_copy_double(const susp_checkpoint *ck, const char *name, size_t count,
                                double *out);
int susp_checkpoint_get_real(const susp_checkpoint *ck, const char *name, double *value);
int susp_checkpoint_get_long(const susp_checkpoint *ck, const char *name, int64_t *value);
/* *value points into the container. */
int susp_checkpoint_get_string(const susp_checkpoint *ck, const char *name, const char **value);

/* Write atomically to path (collective). */
int susp_checkpoint_write(const susp_checkpoint *ck, const char *path);
/* Read path into a new container (collective). */
int susp_checkpoint_read(susp_ctx *ctx, const char *path, susp_checkpoint **ck);

/* ---- for tests only: stop a write part-way, as a crash would -------------------------------
 * The write returns SUSP_ERR_SYSTEM ("simulated crash") at the chosen point, leaving the
 * temporary file behind and `<path>` untouched. */
typedef enum susp_checkpoint_fault {
  SUSP_CHECKPOINT_FAULT_NONE = 0,
  SUSP_CHECKPOINT_FAULT_BEFORE_RENAME = 1, /* complete temp file written, not renamed */
  SUSP_CHECKPOINT_FAULT_TRUNCATED = 2      /* temp file cut to half its size, not renamed */
} susp_checkpoint_fault;
void susp_checkpoint_set_fault(susp_checkpoint *ck, susp_checkpoint_fault fault);

#endif
