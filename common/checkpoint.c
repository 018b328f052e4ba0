/* Checkpoints (see checkpoint.h): an in-memory list of typed entries, written to
 * `<path>.tmp` with h5io, made durable (fsync file and directory) and renamed over `<path>`. */
#include "checkpoint.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct ck_entry {
  char *name;        /* owned */
  susp_h5_type type; /* numeric type or SUSP_H5_STRING */
  int rank;
  size_t dims[SUSP_H5_MAX_RANK];
  void *data; /* [prod dims] elements of type, or a NUL-terminated string; owned */
} ck_entry;

struct susp_checkpoint {
  susp_ctx *ctx;
  ck_entry *e; /* [n], capacity cap, owned */
  int n, cap;
  susp_checkpoint_fault fault;
  char *source; /* file read from, or NULL; owned */
};

static size_t ck_elem_size(susp_h5_type t) {
  switch (t) {
  case SUSP_H5_INT:
    return sizeof(int);
  case SUSP_H5_INT64:
    return sizeof(int64_t);
  case SUSP_H5_UINT64:
    return sizeof(uint64_t);
  case SUSP_H5_STRING:
    return 1;
  default:
    return sizeof(double);
  }
}

static const char *ck_type_name(susp_h5_type t) {
  static const char *const names[] = {"double", "int", "int64", "uint64", "string"};
  return (unsigned)t < 5 ? names[t] : "?";
}

static size_t ck_count(int rank, const size_t *dims) {
  size_t n = 1;
  for (int d = 0; d < rank; d++)
    n *= dims[d];
  return n;
}

int susp_checkpoint_create(susp_ctx *ctx, susp_checkpoint **ck) {
  *ck = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof **ck, ck));
  (*ck)->ctx = ctx;
  return SUSP_OK;
}

static void ck_entry_free(ck_entry *e) {
  free(e->name);
  free(e->data);
  memset(e, 0, sizeof *e);
}

void susp_checkpoint_destroy(susp_checkpoint **ck) {
  if (!ck || !*ck) return;
  for (int k = 0; k < (*ck)->n; k++)
    ck_entry_free(&(*ck)->e[k]);
  free((*ck)->e);
  free((*ck)->source);
  free(*ck);
  *ck = NULL;
}

void susp_checkpoint_set_fault(susp_checkpoint *ck, susp_checkpoint_fault fault) {
  ck->fault = fault;
}

int susp_checkpoint_count(const susp_checkpoint *ck) {
  return ck->n;
}

static int ck_find(const susp_checkpoint *ck, const char *name) {
  for (int k = 0; k < ck->n; k++)
    if (strcmp(ck->e[k].name, name) == 0) return k;
  return -1;
}

int susp_checkpoint_has(const susp_checkpoint *ck, const char *name) {
  return ck_find(ck, name) >= 0;
}

/* Names: '/'-separated segments of [A-Za-z0-9_.-], each starting with [A-Za-z0-9_]. */
static int ck_name_ok(const char *name) {
  if (!name || !name[0]) return 0;
  int seg_start = 1;
  for (const char *c = name; *c; c++) {
    int word = (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
               *c == '_';
    if (*c == '/') {
      if (seg_start) return 0;
      seg_start = 1;
    } else if (seg_start) {
      if (!word) return 0;
      seg_start = 0;
    } else if (!word && *c != '.' && *c != '-') {
      return 0;
    }
  }
  return !seg_start;
}

/* Take ownership of (name copy, data) as entry `name`, replacing an old one. */
static int ck_put(susp_checkpoint *ck, const char *name, susp_h5_type type, int rank,
                  const size_t *dims, void *data) {
  int k = ck_find(ck, name);
  if (k < 0 && ck->n == ck->cap) {
    int cap = ck->cap ? 2 * ck->cap : 16;
    if (susp_realloc(ck->ctx, (size_t)cap, sizeof *ck->e, &ck->e)) {
      free(data);
      return susp_error_trace(ck->ctx, SUSP_ERR_MEMORY, __FILE__, __LINE__, __func__, name);
    }
    ck->cap = cap;
  }
  char *copy = NULL;
  if (susp_strdup(ck->ctx, name, &copy)) {
    free(data);
    return susp_error_trace(ck->ctx, SUSP_ERR_MEMORY, __FILE__, __LINE__, __func__, name);
  }
  if (k >= 0)
    ck_entry_free(&ck->e[k]);
  else
    k = ck->n++;
  ck_entry *e = &ck->e[k];
  e->name = copy;
  e->type = type;
  e->rank = rank;
  for (int d = 0; d < SUSP_H5_MAX_RANK; d++)
    e->dims[d] = d < rank ? dims[d] : 0;
  e->data = data;
  return SUSP_OK;
}

int susp_checkpoint_set(susp_checkpoint *ck, const char *name, susp_h5_type type, int rank,
                        const size_t *dims, const void *data) {
  susp_ctx *ctx = ck->ctx;
  SUSP_CHECK(ctx, ck_name_ok(name), SUSP_ERR_INTERNAL, "bad checkpoint entry name '%s'",
             name ? name : "(null)");
  SUSP_CHECK(ctx, type >= SUSP_H5_DOUBLE && type <= SUSP_H5_UINT64, SUSP_ERR_INTERNAL,
             "checkpoint entry '%s': type %d is not numeric", name, (int)type);
  SUSP_CHECK(ctx, rank >= 0 && rank <= SUSP_H5_MAX_RANK && (rank == 0 || dims), SUSP_ERR_INTERNAL,
             "checkpoint entry '%s': bad shape (rank %d)", name, rank);
  size_t n = ck_count(rank, dims), bytes = n * ck_elem_size(type);
  SUSP_CHECK(ctx, n == 0 || data, SUSP_ERR_INTERNAL, "checkpoint entry '%s': no data", name);
  if (type == SUSP_H5_DOUBLE) {
    char what[300];
    snprintf(what, sizeof what, "checkpoint entry '%s'", name);
    SUSP_CALL(ctx, susp_h5_check_finite(ctx, what, n, data, rank, dims));
  }
  void *copy = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, bytes ? bytes : 1, 1, &copy));
  if (bytes) memcpy(copy, data, bytes);
  SUSP_CALL(ctx, ck_put(ck, name, type, rank, dims, copy));
  return SUSP_OK;
}

int susp_checkpoint_set_double(susp_checkpoint *ck, const char *name, int rank, const size_t *dims,
                               const double *data) {
  return susp_checkpoint_set(ck, name, SUSP_H5_DOUBLE, rank, dims, data);
}

int susp_checkpoint_set_int(susp_checkpoint *ck, const char *name, int rank, const size_t *dims,
                            const int *data) {
  return susp_checkpoint_set(ck, name, SUSP_H5_INT, rank, dims, data);
}

int susp_checkpoint_set_real(susp_checkpoint *ck, const char *name, double value) {
  return susp_checkpoint_set(ck, name, SUSP_H5_DOUBLE, 0, NULL, &value);
}

int susp_checkpoint_set_long(susp_checkpoint *ck, const char *name, int64_t value) {
  return susp_checkpoint_set(ck, name, SUSP_H5_INT64, 0, NULL, &value);
}

int susp_checkpoint_set_string(susp_checkpoint *ck, const char *name, const char *value) {
  SUSP_CHECK(ck->ctx, ck_name_ok(name), SUSP_ERR_INTERNAL, "bad checkpoint entry name '%s'",
             name ? name : "(null)");
  SUSP_CHECK(ck->ctx, value, SUSP_ERR_INTERNAL, "checkpoint entry '%s': no string", name);
  char *copy = NULL;
  SUSP_CALL(ck->ctx, susp_strdup(ck->ctx, value, &copy));
  SUSP_CALL(ck->ctx, ck_put(ck, name, SUSP_H5_STRING, 0, NULL, copy));
  return SUSP_OK;
}

/* ---- lookup ------------------------------------------------------------------------------- */

static int ck_lookup(const susp_checkpoint *ck, const char *name, susp_h5_type type,
                     const ck_entry **out) {
  int k = ck_find(ck, name);
  const char *src = ck->source ? ck->source : "(in memory)";
  SUSP_CHECK(ck->ctx, k >= 0, SUSP_ERR_INPUT, "checkpoint '%s' has no entry '%s'", src, name);
  SUSP_CHECK(ck->ctx, ck->e[k].type == type, SUSP_ERR_INPUT,
             "checkpoint '%s': entry '%s' holds %s, expected %s", src, name,
             ck_type_name(ck->e[k].type), ck_type_name(type));
  *out = &ck->e[k];
  return SUSP_OK;
}

int susp_checkpoint_get(const susp_checkpoint *ck, const char *name, susp_h5_type type, int *rank,
                        size_t dims[SUSP_H5_MAX_RANK], const void **data) {
  const ck_entry *e = NULL;
  SUSP_CALL(ck->ctx, ck_lookup(ck, name, type, &e));
  if (rank) *rank = e->rank;
  if (dims) memcpy(dims, e->dims, sizeof e->dims);
  *data = e->data;
  return SUSP_OK;
}

int susp_checkpoint_get_double(const susp_checkpoint *ck, const char *name, int *rank,
                               size_t dims[SUSP_H5_MAX_RANK], const double **data) {
  const void *p = NULL;
  SUSP_CALL(ck->ctx, susp_checkpoint_get(ck, name, SUSP_H5_DOUBLE, rank, dims, &p));
  *data = p;
  return SUSP_OK;
}

int susp_checkpoint_get_int(const susp_checkpoint *ck, const char *name, int *rank,
                            size_t dims[SUSP_H5_MAX_RANK], const int **data) {
  const void *p = NULL;
  SUSP_CALL(ck->ctx, susp_checkpoint_get(ck, name, SUSP_H5_INT, rank, dims, &p));
  *data = p;
  return SUSP_OK;
}

int susp_checkpoint_copy_double(const susp_checkpoint *ck, const char *name, size_t count,
                                double *out) {
  const ck_entry *e = NULL;
  SUSP_CALL(ck->ctx, ck_lookup(ck, name, SUSP_H5_DOUBLE, &e));
  size_t n = ck_count(e->rank, e->dims);
  SUSP_CHECK(ck->ctx, n == count, SUSP_ERR_INPUT,
             "checkpoint '%s': entry '%s' has %zu values, expected %zu",
             ck->source ? ck->source : "(in memory)", name, n, count);
  if (n) memcpy(out, e->data, n * sizeof(double));
  return SUSP_OK;
}

static int ck_get_scalar(const susp_checkpoint *ck, const char *name, susp_h5_type type,
                         void *value) {
  const ck_entry *e = NULL;
  SUSP_CALL(ck->ctx, ck_lookup(ck, name, type, &e));
  SUSP_CHECK(ck->ctx, e->rank == 0, SUSP_ERR_INPUT,
             "checkpoint '%s': entry '%s' is an array, expected a scalar",
             ck->source ? ck->source : "(in memory)", name);
  memcpy(value, e->data, ck_elem_size(type));
  return SUSP_OK;
}

int susp_checkpoint_get_real(const susp_checkpoint *ck, const char *name, double *value) {
  return ck_get_scalar(ck, name, SUSP_H5_DOUBLE, value);
}

int susp_checkpoint_get_long(const susp_checkpoint *ck, const char *name, int64_t *value) {
  return ck_get_scalar(ck, name, SUSP_H5_INT64, value);
}

int susp_checkpoint_get_string(const susp_checkpoint *ck, const char *name, const char **value) {
  const ck_entry *e = NULL;
  SUSP_CALL(ck->ctx, ck_lookup(ck, name, SUSP_H5_STRING, &e));
  *value = e->data;
  return SUSP_OK;
}

/* ---- writing ------------------------------------------------------------------------------ */

static int ck_write_entries(const susp_checkpoint *ck, susp_h5 *f) {
  SUSP_CALL(ck->ctx, susp_h5_attr_set_string(f, "/", "format", "susp-checkpoint"));
  SUSP_CALL(ck->ctx, susp_h5_attr_set_int(f, "/", "checkpoint_version", SUSP_CHECKPOINT_VERSION));
  char path[1024];
  for (int k = 0; k < ck->n; k++) {
    const ck_entry *e = &ck->e[k];
    snprintf(path, sizeof path, "/%s", e->name);
    if (e->type == SUSP_H5_STRING)
      SUSP_CALL(ck->ctx, susp_h5_write_string(f, path, e->data));
    else
      SUSP_CALL(ck->ctx, susp_h5_write(f, path, e->type, e->rank, e->dims, e->data));
  }
  return SUSP_OK;
}

/* fsync a file or directory by path. */
static int ck_fsync_path(susp_ctx *ctx, const char *path, int dir) {
  int fd = open(path, dir ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  SUSP_CHECK(ctx, fd >= 0, SUSP_ERR_SYSTEM, "cannot open '%s' to sync it: %s", path,
             strerror(errno));
  int rc = fsync(fd), err = errno;
  close(fd);
  SUSP_CHECK(ctx, rc == 0, SUSP_ERR_SYSTEM, "cannot sync '%s' to disk: %s", path, strerror(err));
  return SUSP_OK;
}

static void ck_dirname(const char *path, char *dir, size_t len) {
  const char *slash = strrchr(path, '/');
  if (!slash)
    snprintf(dir, len, ".");
  else if (slash == path)
    snprintf(dir, len, "/");
  else
    snprintf(dir, len, "%.*s", (int)(slash - path), path);
}

static int ck_truncate_half(susp_ctx *ctx, const char *tmp) {
  struct stat st;
  SUSP_CHECK(ctx, stat(tmp, &st) == 0 && truncate(tmp, st.st_size / 2) == 0, SUSP_ERR_SYSTEM,
             "test fault: cannot truncate '%s'", tmp);
  return SUSP_OK;
}

/* Rank 0's part of the write: temp file, sync, rename, sync directory. */
static int ck_write_local(const susp_checkpoint *ck, const char *path) {
  susp_ctx *ctx = ck->ctx;
  size_t len = strlen(path) + 5;
  char *tmp = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, len, 1, &tmp));
  snprintf(tmp, len, "%s.tmp", path);
  susp_h5 *f = NULL;
  int rc = susp_h5_open(ctx, tmp, SUSP_H5_CREATE, &f);
  if (rc == SUSP_OK) rc = ck_write_entries(ck, f);
  int rc_close = susp_h5_close(&f); /* flushes; always release the handle */
  if (rc == SUSP_OK) rc = rc_close;
  if (rc == SUSP_OK) rc = ck_fsync_path(ctx, tmp, 0);
  if (rc == SUSP_OK && ck->fault == SUSP_CHECKPOINT_FAULT_TRUNCATED)
    rc = ck_truncate_half(ctx, tmp);
  if (rc == SUSP_OK && ck->fault != SUSP_CHECKPOINT_FAULT_NONE)
    rc = susp_error_raise(ctx, SUSP_ERR_SYSTEM, __FILE__, __LINE__, __func__,
                          "simulated crash while writing checkpoint '%s' (test fault %d)", path,
                          (int)ck->fault);
  if (rc == SUSP_OK && rename(tmp, path) != 0)
    rc = susp_error_raise(ctx, SUSP_ERR_SYSTEM, __FILE__, __LINE__, __func__,
                          "cannot rename checkpoint '%s' to '%s': %s", tmp, path, strerror(errno));
  if (rc == SUSP_OK) {
    char dir[1024];
    ck_dirname(path, dir, sizeof dir);
    rc = ck_fsync_path(ctx, dir, 1);
  }
  susp_free(&tmp);
  return rc;
}

int susp_checkpoint_write(const susp_checkpoint *ck, const char *path) {
  susp_ctx *ctx = ck->ctx;
  int rc = SUSP_OK;
  /* Non-finite values were refused by set; check the path on every rank alike. */
  if (!path || !path[0])
    rc = susp_error_raise(ctx, SUSP_ERR_INTERNAL, __FILE__, __LINE__, __func__,
                          "checkpoint path is empty");
  else if (susp_ctx_rank(ctx) == 0)
    rc = ck_write_local(ck, path);
  return susp_h5_agree(ctx, rc);
}

/* ---- reading ------------------------------------------------------------------------------ */

static int ck_read_entry(susp_h5 *f, const char *path, void *arg) {
  susp_checkpoint *ck = arg;
  susp_ctx *ctx = ck->ctx;
  susp_h5_type type;
  int rank;
  size_t dims[SUSP_H5_MAX_RANK];
  SUSP_CALL(ctx, susp_h5_info(f, path, &type, &rank, dims));
  const char *name = path + 1; /* drop the leading '/' */
  if (type == SUSP_H5_STRING) {
    char *s = NULL;
    SUSP_CALL(ctx, susp_h5_read_string(f, path, &s));
    SUSP_CALL(ctx, ck_put(ck, name, SUSP_H5_STRING, 0, NULL, s));
    return SUSP_OK;
  }
  size_t n = ck_count(rank, dims);
  void *data = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, n ? n : 1, ck_elem_size(type), &data));
  int rc = susp_h5_read(f, path, type, n, data);
  if (rc) {
    free(data);
    SUSP_CALL(ctx, rc);
  }
  SUSP_CALL(ctx, ck_put(ck, name, type, rank, dims, data));
  return SUSP_OK;
}

static int ck_read_file(susp_checkpoint *ck, const char *path) {
  susp_ctx *ctx = ck->ctx;
  susp_h5 *f = NULL;
  int rc = susp_h5_open(ctx, path, SUSP_H5_READ, &f);
  if (rc) {
    char tmp[1024];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    if (access(tmp, F_OK) == 0)
      susp_error_hint(ctx, "'%s' is left from an interrupted checkpoint write: it is incomplete",
                      tmp);
    return rc;
  }
  char *format = NULL;
  long long version = 0;
  rc = susp_h5_attr_get_string(f, "/", "format", &format);
  if (rc == SUSP_OK) rc = susp_h5_attr_get_int(f, "/", "checkpoint_version", &version);
  if (rc == SUSP_OK &&
      (strcmp(format, "susp-checkpoint") != 0 || version != SUSP_CHECKPOINT_VERSION))
    rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                          "'%s' is not a susp checkpoint of version %d (format '%s', version %lld)",
                          path, SUSP_CHECKPOINT_VERSION, format, version);
  if (rc == SUSP_OK) rc = susp_h5_visit_datasets(f, "/", ck_read_entry, ck);
  susp_free(&format);
  int rc_close = susp_h5_close(&f);
  return rc ? rc : rc_close;
}

int susp_checkpoint_read(susp_ctx *ctx, const char *path, susp_checkpoint **out) {
  *out = NULL;
  susp_checkpoint *ck = NULL;
  int rc = susp_checkpoint_create(ctx, &ck);
  if (rc == SUSP_OK) {
    rc = susp_strdup(ctx, path, &ck->source);
    if (rc == SUSP_OK) rc = ck_read_file(ck, path);
  }
  rc = susp_h5_agree(ctx, rc);
  if (rc) {
    susp_checkpoint_destroy(&ck);
    return rc;
  }
  *out = ck;
  return SUSP_OK;
}
