/* h5io: thin, safe HDF5 helpers for run output and checkpoints.
 *
 * MPI: particles are replicated on every rank, so a file created for writing is held by rank 0
 * only (default sequential driver); on the other ranks the handle is inactive and every write is
 * a no-op that still checks its data (non-finite values are found on every rank alike). A file
 * opened read-only is opened by every rank, so reads return the data everywhere. All calls are
 * safe to make collectively; none of them communicates except susp_h5_agree.
 *
 * Errors: every HDF5 failure becomes SUSP_ERR_SYSTEM with a message naming the file, the object
 * and HDF5's innermost reason; HDF5's own error-stack printing is silenced while our calls run.
 * A non-finite double in data being written is SUSP_ERR_NONFINITE naming dataset and index.
 *
 * Paths are absolute HDF5 paths ("/particles/radius"); missing parent groups are created.
 * Shapes are given as rank (0 = scalar, up to SUSP_H5_MAX_RANK) and dims[rank] (row-major).
 */
#ifndef SUSP_H5IO_H
#define SUSP_H5IO_H

#include <stddef.h>
#include <stdint.h>

#include "context.h"

enum { SUSP_H5_MAX_RANK = 4 };

typedef enum susp_h5_mode {
  SUSP_H5_CREATE = 0, /* create or truncate; rank 0 writes, other ranks inactive */
  SUSP_H5_APPEND = 1, /* open an existing file read-write; rank 0 only */
  SUSP_H5_READ = 2,   /* open read-only on every rank */
  SUSP_H5_MEMORY = 3  /* a new file held in memory only (core driver, nothing on disk; rank 0),
                         made durable with susp_h5_save_copy */
} susp_h5_mode;

/* Element types of numeric datasets (file types: little-endian IEEE f64, i32, i64, u64). */
typedef enum susp_h5_type {
  SUSP_H5_DOUBLE = 0,
  SUSP_H5_INT = 1,    /* int (32 bit) */
  SUSP_H5_INT64 = 2,  /* int64_t */
  SUSP_H5_UINT64 = 3, /* uint64_t */
  SUSP_H5_STRING = 4  /* only reported by susp_h5_info */
} susp_h5_type;

typedef struct susp_h5 susp_h5;

/* Open path in the given mode. Collective-safe (no communication). */
int susp_h5_open(susp_ctx *ctx, const char *path, susp_h5_mode mode, susp_h5 **f);
/* Flush and close; accepts NULL and *f == NULL, sets *f to NULL. Returns an error if the final
 * flush fails (the handle is released either way). */
int susp_h5_close(susp_h5 **f);
/* Flush everything to the operating system (H5Fflush, global scope). */
int susp_h5_flush(susp_h5 *f);

/* Write a complete copy of f (its file image after a flush) to path,
 * atomically: path.tmp is written and closed, then renamed over path, so path is at every
 * moment either its previous complete version or the new one (a kill cannot tear it). Only on
 * the active rank; a no-op elsewhere. */
int susp_h5_save_copy(susp_h5 *f, const char *path);

/* Create an external link at path (missing parents created) to object obj of file `file`
 * (a name relative to the directory of f's file, or absolute). */
int susp_h5_link_external(susp_h5 *f, const char *path, const char *file, const char *obj);

/* 1 if this rank does the file's I/O (rank 0 for CREATE/APPEND, every rank for READ). */
int susp_h5_active(const susp_h5 *f);
/* The file's path as given to susp_h5_open. */
const char *susp_h5_path(const susp_h5 *f);
susp_ctx *susp_h5_ctx(const susp_h5 *f);

/* Create a group (and missing parents); an existing group is fine. */
int susp_h5_group(susp_h5 *f, const char *path);
/* *exists = 1 if an object (group or dataset) exists at path. Inactive ranks get 0. */
int susp_h5_exists(susp_h5 *f, const char *path, int *exists);

/* Write a new dataset of the given element type and shape (data: [dims[0]]...[dims[rank-1]],
 * row-major; rank 0 writes one element). Writing over an existing dataset is an error. */
int susp_h5_write(susp_h5 *f, const char *path, susp_h5_type type, int rank, const size_t *dims,
                  const void *data);
int susp_h5_write_double(susp_h5 *f, const char *path, int rank, const size_t *dims,
                         const double *data);
int susp_h5_write_int(susp_h5 *f, const char *path, int rank, const size_t *dims, const int *data);

/* Shape and element type of a dataset (rank 0 for scalars). */
int susp_h5_info(susp_h5 *f, const char *path, susp_h5_type *type, int *rank,
                 size_t dims[SUSP_H5_MAX_RANK]);
/* Read a whole numeric dataset into data, which holds `count` elements of `type`; count must be
 * the dataset's element count. Reading converts between numeric types as HDF5 does. */
int susp_h5_read(susp_h5 *f, const char *path, susp_h5_type type, size_t count, void *data);
int susp_h5_read_double(susp_h5 *f, const char *path, size_t count, double *data);
int susp_h5_read_int(susp_h5 *f, const char *path, size_t count, int *data);

/* Time series: an extendible dataset of shape [nrows][row_dims...]; each call appends one row
 * of shape row_dims[row_rank] (row_rank 0: a scalar per row). The first append creates it;
 * later rows must have the same shape and type. */
int susp_h5_append(susp_h5 *f, const char *path, susp_h5_type type, int row_rank,
                   const size_t *row_dims, const void *row);
int susp_h5_append_double(susp_h5 *f, const char *path, int row_rank, const size_t *row_dims,
                          const double *row);
/* Number of rows of a series (0 if it does not exist). */
int susp_h5_rows(susp_h5 *f, const char *path, size_t *nrows);

/* String datasets (fixed length, UTF-8, NUL-terminated). Read allocates *s (susp_free). */
int susp_h5_write_string(susp_h5 *f, const char *path, const char *s);
int susp_h5_read_string(susp_h5 *f, const char *path, char **s);

/* Attributes on the object at obj ("/" for the root); an existing attribute is replaced. */
int susp_h5_attr_set_string(susp_h5 *f, const char *obj, const char *name, const char *value);
int susp_h5_attr_set_int(susp_h5 *f, const char *obj, const char *name, long long value);
int susp_h5_attr_set_double(susp_h5 *f, const char *obj, const char *name, double value);
int susp_h5_attr_get_string(susp_h5 *f, const char *obj, const char *name, char **value);
int susp_h5_attr_get_int(susp_h5 *f, const char *obj, const char *name, long long *value);
int susp_h5_attr_get_double(susp_h5 *f, const char *obj, const char *name, double *value);

/* Visit every dataset below group (recursively), calling fn with its absolute path.
 * A non-zero return of fn stops the walk and is returned. */
typedef int (*susp_h5_visit_fn)(susp_h5 *f, const char *path, void *arg);
int susp_h5_visit_datasets(susp_h5 *f, const char *group, susp_h5_visit_fn fn, void *arg);

/* Check that n doubles are finite; else SUSP_ERR_NONFINITE naming `what` and the index.
 * rank/dims (may be 0/NULL) turn the flat index into a multi-index in the message. */
int susp_h5_check_finite(susp_ctx *ctx, const char *what, size_t n, const double *x, int rank,
                         const size_t *dims);

/* Collective: make every rank return the same result for an operation that may have failed on
 * some ranks only (I/O on rank 0). rc is this rank's result; the lowest failing rank's code and
 * message are raised on the ranks where it succeeded. Returns the agreed code. */
int susp_h5_agree(susp_ctx *ctx, int rc);

#endif
