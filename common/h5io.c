/* h5io: thin HDF5 helpers (see h5io.h). Every public function silences HDF5's automatic error
 * printing while it runs (saving and restoring the handler) and turns a failure into one
 * SUSP_ERR_SYSTEM message with HDF5's innermost reason. */
#include "h5io.h"

#include <errno.h>
#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct susp_h5 {
  susp_ctx *ctx;
  hid_t fid;  /* -1 on inactive ranks */
  int active; /* this rank does the I/O */
  int writable;
  char *path; /* owned */
};

/* Run expr with HDF5's error printing off, then restore the previous handler. */
#define H5_QUIET(expr)                                                                             \
  do {                                                                                             \
    H5E_auto2_t quiet_fn_ = NULL;                                                                  \
    void *quiet_data_ = NULL;                                                                      \
    H5Eget_auto2(H5E_DEFAULT, &quiet_fn_, &quiet_data_);                                           \
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);                                                         \
    int quiet_rc_ = (expr);                                                                        \
    H5Eset_auto2(H5E_DEFAULT, quiet_fn_, quiet_data_);                                             \
    return quiet_rc_;                                                                              \
  } while (0)

/* ---- error reporting ---------------------------------------------------------------------- */

typedef struct h5_reason {
  char text[512];
  int found;
} h5_reason;

/* The walk goes upward: the first entry is the most specific one. */
static herr_t h5_reason_cb(unsigned n, const H5E_error2_t *e, void *arg) {
  h5_reason *r = arg;
  (void)n;
  if (!r->found && e->desc) {
    snprintf(r->text, sizeof r->text, "%s (in %s)", e->desc, e->func_name ? e->func_name : "?");
    r->found = 1;
  }
  return 0;
}

static int h5_fail(const susp_h5 *f, const char *file, int line, const char *func, const char *what,
                   const char *obj) {
  h5_reason r = {.text = "no reason given by HDF5", .found = 0};
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, h5_reason_cb, &r);
  H5Eclear2(H5E_DEFAULT);
  return susp_error_raise(f->ctx, SUSP_ERR_SYSTEM, file, line, func,
                          "HDF5: cannot %s '%s' in file '%s': %s", what, obj, f->path, r.text);
}
#define H5_FAIL(f, what, obj) h5_fail((f), __FILE__, __LINE__, __func__, (what), (obj))

/* ---- types and shapes --------------------------------------------------------------------- */

static hid_t h5_mem_type(susp_h5_type t) {
  switch (t) {
  case SUSP_H5_INT:
    return H5T_NATIVE_INT;
  case SUSP_H5_INT64:
    return H5T_NATIVE_INT64;
  case SUSP_H5_UINT64:
    return H5T_NATIVE_UINT64;
  default:
    return H5T_NATIVE_DOUBLE;
  }
}

static hid_t h5_file_type(susp_h5_type t) {
  switch (t) {
  case SUSP_H5_INT:
    return H5T_STD_I32LE;
  case SUSP_H5_INT64:
    return H5T_STD_I64LE;
  case SUSP_H5_UINT64:
    return H5T_STD_U64LE;
  default:
    return H5T_IEEE_F64LE;
  }
}

static size_t h5_type_size(susp_h5_type t) {
  switch (t) {
  case SUSP_H5_INT:
    return sizeof(int);
  case SUSP_H5_INT64:
    return sizeof(int64_t);
  case SUSP_H5_UINT64:
    return sizeof(uint64_t);
  default:
    return sizeof(double);
  }
}

static size_t h5_count(int rank, const size_t *dims) {
  size_t n = 1;
  for (int d = 0; d < rank; d++)
    n *= dims[d];
  return n;
}

static int h5_check_shape(susp_ctx *ctx, const char *path, int rank, const size_t *dims,
                          int maxrank) {
  SUSP_CHECK(ctx, rank >= 0 && rank <= maxrank, SUSP_ERR_INTERNAL,
             "dataset '%s': rank %d outside [0, %d]", path, rank, maxrank);
  SUSP_CHECK(ctx, rank == 0 || dims, SUSP_ERR_INTERNAL, "dataset '%s': dims missing", path);
  SUSP_CHECK(ctx, path && path[0] == '/', SUSP_ERR_INTERNAL, "HDF5 path '%s' must be absolute",
             path ? path : "(null)");
  return SUSP_OK;
}

static int h5_need_active(const susp_h5 *f, const char *path) {
  SUSP_CHECK(f->ctx, f->active, SUSP_ERR_INTERNAL,
             "'%s' in '%s': this rank does not hold the file (open it with SUSP_H5_READ)", path,
             f->path);
  return SUSP_OK;
}

static int h5_need_writable(const susp_h5 *f, const char *path) {
  SUSP_CHECK(f->ctx, f->writable, SUSP_ERR_INTERNAL, "'%s': file '%s' is open read-only", path,
             f->path);
  return SUSP_OK;
}

/* ---- finite check ------------------------------------------------------------------------- */

static void h5_multi_index(size_t flat, int rank, const size_t *dims, char *buf, size_t len) {
  size_t idx[SUSP_H5_MAX_RANK + 1] = {0};
  if (rank <= 0 || !dims || rank > SUSP_H5_MAX_RANK + 1) {
    snprintf(buf, len, "[%zu]", flat);
    return;
  }
  for (int d = rank - 1; d >= 0; d--) {
    size_t m = dims[d] ? dims[d] : 1;
    idx[d] = flat % m;
    flat /= m;
  }
  size_t used = 0;
  buf[0] = '\0';
  for (int d = 0; d < rank && used < len; d++) {
    int w = snprintf(buf + used, len - used, "[%zu]", idx[d]);
    if (w < 0) break;
    used += (size_t)w;
  }
}

int susp_h5_check_finite(susp_ctx *ctx, const char *what, size_t n, const double *x, int rank,
                         const size_t *dims) {
  for (size_t k = 0; k < n; k++) {
    if (isfinite(x[k])) continue;
    char idx[128];
    h5_multi_index(k, rank, dims, idx, sizeof idx);
    return susp_error_raise(ctx, SUSP_ERR_NONFINITE, __FILE__, __LINE__, __func__,
                            "non-finite value %g in %s at index %s (element %zu of %zu)", x[k],
                            what, idx, k, n);
  }
  return SUSP_OK;
}

static int h5_check_data(const susp_h5 *f, const char *kind, const char *path, susp_h5_type type,
                         size_t n, const void *data, int rank, const size_t *dims) {
  if (type != SUSP_H5_DOUBLE || n == 0) return SUSP_OK;
  char what[1024];
  snprintf(what, sizeof what, "%s '%s' of '%s'", kind, path, f->path);
  SUSP_CALL(f->ctx, susp_h5_check_finite(f->ctx, what, n, data, rank, dims));
  return SUSP_OK;
}

/* ---- files -------------------------------------------------------------------------------- */

static int h5_open_impl(susp_ctx *ctx, const char *path, susp_h5_mode mode, susp_h5 **out) {
  *out = NULL;
  SUSP_CHECK(ctx, path && path[0], SUSP_ERR_INTERNAL, "HDF5 file path is empty");
  susp_h5 *f = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *f, &f));
  f->ctx = ctx;
  f->fid = -1;
  if (susp_strdup(ctx, path, &f->path)) {
    susp_free(&f);
    return susp_error_trace(ctx, SUSP_ERR_MEMORY, __FILE__, __LINE__, __func__, path);
  }
  f->writable = mode != SUSP_H5_READ;
  f->active = mode == SUSP_H5_READ || susp_ctx_rank(ctx) == 0;
  if (f->active) {
    hid_t fapl = H5P_DEFAULT;
    if (mode == SUSP_H5_MEMORY) { /* core driver, 1 MiB increments, no backing store */
      fapl = H5Pcreate(H5P_FILE_ACCESS);
      if (fapl >= 0 && H5Pset_fapl_core(fapl, (size_t)1 << 20, 0) < 0) {
        H5Pclose(fapl);
        fapl = -1;
      }
    }
    if (fapl < 0)
      f->fid = -1;
    else if (mode == SUSP_H5_CREATE || mode == SUSP_H5_MEMORY)
      f->fid = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    else
      f->fid = H5Fopen(path, mode == SUSP_H5_READ ? H5F_ACC_RDONLY : H5F_ACC_RDWR, H5P_DEFAULT);
    if (fapl >= 0 && fapl != H5P_DEFAULT) H5Pclose(fapl);
    if (f->fid < 0) {
      int rc = H5_FAIL(
          f, mode == SUSP_H5_READ || mode == SUSP_H5_APPEND ? "open file" : "create file", path);
      free(f->path);
      free(f);
      return rc;
    }
  }
  *out = f;
  return SUSP_OK;
}

int susp_h5_open(susp_ctx *ctx, const char *path, susp_h5_mode mode, susp_h5 **f) {
  H5_QUIET(h5_open_impl(ctx, path, mode, f));
}

static int h5_close_impl(susp_h5 **pf) {
  if (!pf || !*pf) return SUSP_OK;
  susp_h5 *f = *pf;
  int rc = SUSP_OK;
  if (f->fid >= 0 && f->writable && H5Fflush(f->fid, H5F_SCOPE_GLOBAL) < 0)
    rc = H5_FAIL(f, "flush file", f->path);
  if (f->fid >= 0 && H5Fclose(f->fid) < 0 && rc == SUSP_OK) rc = H5_FAIL(f, "close file", f->path);
  free(f->path);
  free(f);
  *pf = NULL;
  return rc;
}

int susp_h5_close(susp_h5 **f) {
  H5_QUIET(h5_close_impl(f));
}

static int h5_flush_impl(susp_h5 *f) {
  if (!f->active || !f->writable) return SUSP_OK;
  if (H5Fflush(f->fid, H5F_SCOPE_GLOBAL) < 0) return H5_FAIL(f, "flush file", f->path);
  return SUSP_OK;
}

int susp_h5_flush(susp_h5 *f) {
  H5_QUIET(h5_flush_impl(f));
}

/* ---- whole-file copies and external links ---------------------------------------------- */

static hid_t h5_lcpl(void);

/* The file's image (after a flush: every cached object written into it) written to
 * path.tmp in one go, then renamed over path. For the in-memory files of SUSP_H5_MEMORY this is
 * a copy of memory: far cheaper than copying object by object. */
static int h5_save_copy_impl(susp_h5 *f, const char *path) {
  if (!f->active) return SUSP_OK;
  SUSP_CHECK(f->ctx, path && path[0], SUSP_ERR_INTERNAL, "empty copy path for '%s'", f->path);
  if (H5Fflush(f->fid, H5F_SCOPE_GLOBAL) < 0) return H5_FAIL(f, "flush file", f->path);
  const ssize_t size = H5Fget_file_image(f->fid, NULL, 0);
  if (size <= 0) return H5_FAIL(f, "get the image of", f->path);
  const size_t len = strlen(path) + 8;
  char *tmp = NULL, *img = NULL;
  SUSP_CALL(f->ctx, susp_calloc(f->ctx, len, 1, &tmp));
  int rc = susp_calloc(f->ctx, (size_t)size, 1, &img);
  if (!rc && H5Fget_file_image(f->fid, img, (size_t)size) != size)
    rc = H5_FAIL(f, "get the image of", f->path);
  snprintf(tmp, len, "%s.tmp", path);
  FILE *out = rc ? NULL : fopen(tmp, "wb");
  if (!rc && (!out || fwrite(img, 1, (size_t)size, out) != (size_t)size))
    rc = susp_error_raise(f->ctx, SUSP_ERR_SYSTEM, __FILE__, __LINE__, __func__,
                          "cannot write '%s': %s", tmp, strerror(errno));
  if (out && fclose(out) != 0 && !rc)
    rc = susp_error_raise(f->ctx, SUSP_ERR_SYSTEM, __FILE__, __LINE__, __func__,
                          "cannot write '%s': %s", tmp, strerror(errno));
  if (!rc && rename(tmp, path) != 0)
    rc = susp_error_raise(f->ctx, SUSP_ERR_SYSTEM, __FILE__, __LINE__, __func__,
                          "cannot rename '%s' to '%s': %s", tmp, path, strerror(errno));
  susp_free(&img);
  susp_free(&tmp);
  return rc;
}

int susp_h5_save_copy(susp_h5 *f, const char *path) {
  H5_QUIET(h5_save_copy_impl(f, path));
}

static int h5_link_external_impl(susp_h5 *f, const char *path, const char *file, const char *obj) {
  if (!f->active) return SUSP_OK;
  SUSP_CALL(f->ctx, h5_need_writable(f, path));
  SUSP_CALL(f->ctx, h5_check_shape(f->ctx, path, 0, NULL, 0));
  hid_t lcpl = h5_lcpl();
  herr_t e = H5Lcreate_external(file, obj, f->fid, path, lcpl, H5P_DEFAULT);
  H5Pclose(lcpl);
  if (e < 0) return H5_FAIL(f, "create the external link", path);
  return SUSP_OK;
}

int susp_h5_link_external(susp_h5 *f, const char *path, const char *file, const char *obj) {
  H5_QUIET(h5_link_external_impl(f, path, file, obj));
}

int susp_h5_active(const susp_h5 *f) {
  return f && f->active;
}
const char *susp_h5_path(const susp_h5 *f) {
  return f ? f->path : "";
}
susp_ctx *susp_h5_ctx(const susp_h5 *f) {
  return f ? f->ctx : NULL;
}

/* ---- groups and existence ----------------------------------------------------------------- */

/* 1 if every link on the way to path exists (H5Lexists fails on a missing parent). */
static int h5_exists_impl(susp_h5 *f, const char *path, int *exists) {
  *exists = 0;
  if (!f->active) return SUSP_OK;
  SUSP_CALL(f->ctx, h5_check_shape(f->ctx, path, 0, NULL, 0));
  if (strcmp(path, "/") == 0) {
    *exists = 1;
    return SUSP_OK;
  }
  size_t len = strlen(path);
  char *buf = NULL;
  SUSP_CALL(f->ctx, susp_calloc(f->ctx, len + 1, 1, &buf));
  int rc = SUSP_OK, found = 1;
  for (size_t k = 1; k <= len && found; k++) {
    if (k < len && path[k] != '/') continue;
    memcpy(buf, path, k);
    buf[k] = '\0';
    htri_t e = H5Lexists(f->fid, buf, H5P_DEFAULT);
    if (e < 0) {
      rc = H5_FAIL(f, "look up", buf);
      break;
    }
    found = e > 0;
  }
  susp_free(&buf);
  if (rc == SUSP_OK) *exists = found;
  return rc;
}

int susp_h5_exists(susp_h5 *f, const char *path, int *exists) {
  H5_QUIET(h5_exists_impl(f, path, exists));
}

static hid_t h5_lcpl(void) {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  if (lcpl >= 0) H5Pset_create_intermediate_group(lcpl, 1);
  return lcpl;
}

static int h5_group_impl(susp_h5 *f, const char *path) {
  if (!f->active) return SUSP_OK;
  SUSP_CALL(f->ctx, h5_need_writable(f, path));
  int exists = 0;
  SUSP_CALL(f->ctx, h5_exists_impl(f, path, &exists));
  if (exists) return SUSP_OK;
  hid_t lcpl = h5_lcpl();
  hid_t g = H5Gcreate2(f->fid, path, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Pclose(lcpl);
  if (g < 0) return H5_FAIL(f, "create group", path);
  H5Gclose(g);
  return SUSP_OK;
}

int susp_h5_group(susp_h5 *f, const char *path) {
  H5_QUIET(h5_group_impl(f, path));
}

/* ---- numeric datasets --------------------------------------------------------------------- */

static int h5_new_dataset(susp_h5 *f, const char *path) {
  int exists = 0;
  SUSP_CALL(f->ctx, h5_exists_impl(f, path, &exists));
  SUSP_CHECK(f->ctx, !exists, SUSP_ERR_INTERNAL, "dataset '%s' already exists in '%s'", path,
             f->path);
  return SUSP_OK;
}

static hid_t h5_space(int rank, const size_t *dims, const size_t *maxdims) {
  if (rank == 0) return H5Screate(H5S_SCALAR);
  hsize_t hd[SUSP_H5_MAX_RANK], hm[SUSP_H5_MAX_RANK];
  for (int d = 0; d < rank; d++) {
    hd[d] = dims[d];
    hm[d] = maxdims ? (maxdims[d] == (size_t)-1 ? H5S_UNLIMITED : maxdims[d]) : dims[d];
  }
  return H5Screate_simple(rank, hd, hm);
}

static int h5_write_impl(susp_h5 *f, const char *path, susp_h5_type type, int rank,
                         const size_t *dims, const void *data) {
  SUSP_CALL(f->ctx, h5_check_shape(f->ctx, path, rank, dims, SUSP_H5_MAX_RANK));
  SUSP_CHECK(f->ctx, type != SUSP_H5_STRING, SUSP_ERR_INTERNAL,
             "'%s': use susp_h5_write_string for strings", path);
  size_t n = h5_count(rank, dims);
  SUSP_CHECK(f->ctx, n == 0 || data, SUSP_ERR_INTERNAL, "dataset '%s': data missing", path);
  SUSP_CALL(f->ctx, h5_check_data(f, "dataset", path, type, n, data, rank, dims));
  if (!f->active) return SUSP_OK;
  SUSP_CALL(f->ctx, h5_need_writable(f, path));
  SUSP_CALL(f->ctx, h5_new_dataset(f, path));
  hid_t space = h5_space(rank, dims, NULL), lcpl = h5_lcpl();
  hid_t dset = H5Dcreate2(f->fid, path, h5_file_type(type), space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  int rc = SUSP_OK;
  if (dset < 0)
    rc = H5_FAIL(f, "create dataset", path);
  else if (n > 0 && H5Dwrite(dset, h5_mem_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    rc = H5_FAIL(f, "write dataset", path);
  if (dset >= 0) H5Dclose(dset);
  H5Pclose(lcpl);
  H5Sclose(space);
  return rc;
}

int susp_h5_write(susp_h5 *f, const char *path, susp_h5_type type, int rank, const size_t *dims,
                  const void *data) {
  H5_QUIET(h5_write_impl(f, path, type, rank, dims, data));
}

int susp_h5_write_double(susp_h5 *f, const char *path, int rank, const size_t *dims,
                         const double *data) {
  return susp_h5_write(f, path, SUSP_H5_DOUBLE, rank, dims, data);
}

int susp_h5_write_int(susp_h5 *f, const char *path, int rank, const size_t *dims, const int *data) {
  return susp_h5_write(f, path, SUSP_H5_INT, rank, dims, data);
}

static susp_h5_type h5_classify(hid_t dtype) {
  H5T_class_t cls = H5Tget_class(dtype);
  if (cls == H5T_STRING) return SUSP_H5_STRING;
  if (cls == H5T_FLOAT) return SUSP_H5_DOUBLE;
  if (H5Tget_size(dtype) <= 4) return SUSP_H5_INT;
  return H5Tget_sign(dtype) == H5T_SGN_NONE ? SUSP_H5_UINT64 : SUSP_H5_INT64;
}

static int h5_info_open(susp_h5 *f, const char *path, hid_t dset, susp_h5_type *type, int *rank,
                        size_t dims[SUSP_H5_MAX_RANK]) {
  hid_t dtype = H5Dget_type(dset), space = H5Dget_space(dset);
  int rc = SUSP_OK;
  int r = space >= 0 ? H5Sget_simple_extent_ndims(space) : -1;
  if (dtype < 0 || r < 0) rc = H5_FAIL(f, "query dataset", path);
  if (rc == SUSP_OK && r > SUSP_H5_MAX_RANK)
    rc = susp_error_raise(f->ctx, SUSP_ERR_SYSTEM, __FILE__, __LINE__, __func__,
                          "dataset '%s' in '%s' has rank %d > %d", path, f->path, r,
                          SUSP_H5_MAX_RANK);
  if (rc == SUSP_OK) {
    hsize_t hd[SUSP_H5_MAX_RANK] = {0};
    if (H5Sget_simple_extent_dims(space, hd, NULL) < 0) rc = H5_FAIL(f, "query dataset", path);
    for (int d = 0; d < SUSP_H5_MAX_RANK; d++)
      dims[d] = d < r ? (size_t)hd[d] : 0;
    *rank = r;
    *type = h5_classify(dtype);
  }
  if (dtype >= 0) H5Tclose(dtype);
  if (space >= 0) H5Sclose(space);
  return rc;
}

static int h5_info_impl(susp_h5 *f, const char *path, susp_h5_type *type, int *rank,
                        size_t dims[SUSP_H5_MAX_RANK]) {
  SUSP_CALL(f->ctx, h5_need_active(f, path));
  SUSP_CALL(f->ctx, h5_check_shape(f->ctx, path, 0, NULL, 0));
  hid_t dset = H5Dopen2(f->fid, path, H5P_DEFAULT);
  if (dset < 0) return H5_FAIL(f, "open dataset", path);
  int rc = h5_info_open(f, path, dset, type, rank, dims);
  H5Dclose(dset);
  return rc;
}

int susp_h5_info(susp_h5 *f, const char *path, susp_h5_type *type, int *rank,
                 size_t dims[SUSP_H5_MAX_RANK]) {
  H5_QUIET(h5_info_impl(f, path, type, rank, dims));
}

static int h5_read_impl(susp_h5 *f, const char *path, susp_h5_type type, size_t count, void *data) {
  susp_h5_type ftype;
  int rank;
  size_t dims[SUSP_H5_MAX_RANK];
  SUSP_CALL(f->ctx, h5_info_impl(f, path, &ftype, &rank, dims));
  size_t n = h5_count(rank, dims);
  SUSP_CHECK(f->ctx, ftype != SUSP_H5_STRING && type != SUSP_H5_STRING, SUSP_ERR_SYSTEM,
             "dataset '%s' in '%s' is a string, not a number array", path, f->path);
  SUSP_CHECK(f->ctx, n == count, SUSP_ERR_SYSTEM,
             "dataset '%s' in '%s' has %zu elements, expected %zu", path, f->path, n, count);
  if (n == 0) return SUSP_OK;
  hid_t dset = H5Dopen2(f->fid, path, H5P_DEFAULT);
  if (dset < 0) return H5_FAIL(f, "open dataset", path);
  int rc = SUSP_OK;
  if (H5Dread(dset, h5_mem_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    rc = H5_FAIL(f, "read dataset", path);
  H5Dclose(dset);
  return rc;
}

int susp_h5_read(susp_h5 *f, const char *path, susp_h5_type type, size_t count, void *data) {
  H5_QUIET(h5_read_impl(f, path, type, count, data));
}

int susp_h5_read_double(susp_h5 *f, const char *path, size_t count, double *data) {
  return susp_h5_read(f, path, SUSP_H5_DOUBLE, count, data);
}

int susp_h5_read_int(susp_h5 *f, const char *path, size_t count, int *data) {
  return susp_h5_read(f, path, SUSP_H5_INT, count, data);
}

/* ---- time series -------------------------------------------------------------------------- */

static int h5_series_create(susp_h5 *f, const char *path, susp_h5_type type, int row_rank,
                            const size_t *row_dims) {
  size_t dims[SUSP_H5_MAX_RANK], maxdims[SUSP_H5_MAX_RANK];
  hsize_t chunk[SUSP_H5_MAX_RANK];
  size_t row_bytes = h5_type_size(type) * h5_count(row_rank, row_dims);
  size_t rows = row_bytes > 0 ? 65536 / row_bytes : 1024; /* chunks of about 64 KiB */
  rows = rows < 1 ? 1 : (rows > 1024 ? 1024 : rows);
  dims[0] = 0;
  maxdims[0] = (size_t)-1;
  chunk[0] = rows;
  for (int d = 0; d < row_rank; d++) {
    dims[d + 1] = maxdims[d + 1] = row_dims[d];
    chunk[d + 1] = row_dims[d] > 0 ? row_dims[d] : 1;
  }
  hid_t space = h5_space(row_rank + 1, dims, maxdims), lcpl = h5_lcpl();
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  /* a failed chunk layout makes the create fail below (an extendible set needs chunks) */
  const int chunked = dcpl >= 0 && H5Pset_chunk(dcpl, row_rank + 1, chunk) >= 0;
  hid_t dset =
      chunked ? H5Dcreate2(f->fid, path, h5_file_type(type), space, lcpl, dcpl, H5P_DEFAULT) : -1;
  int rc = dset < 0 ? H5_FAIL(f, "create time series", path) : SUSP_OK;
  if (dset >= 0) H5Dclose(dset);
  if (dcpl >= 0) H5Pclose(dcpl);
  H5Pclose(lcpl);
  H5Sclose(space);
  return rc;
}

static int h5_series_check(susp_h5 *f, const char *path, susp_h5_type type, int row_rank,
                           const size_t *row_dims, size_t *nrows) {
  susp_h5_type ftype;
  int rank;
  size_t dims[SUSP_H5_MAX_RANK];
  SUSP_CALL(f->ctx, h5_info_impl(f, path, &ftype, &rank, dims));
  int same = ftype == type && rank == row_rank + 1;
  for (int d = 0; same && d < row_rank; d++)
    same = dims[d + 1] == row_dims[d];
  SUSP_CHECK(f->ctx, same, SUSP_ERR_INTERNAL,
             "time series '%s' in '%s': the new row's type or shape differs from earlier rows",
             path, f->path);
  *nrows = dims[0];
  return SUSP_OK;
}

static int h5_series_write_row(susp_h5 *f, const char *path, susp_h5_type type, int row_rank,
                               const size_t *row_dims, size_t nrows, const void *row) {
  hsize_t ext[SUSP_H5_MAX_RANK], start[SUSP_H5_MAX_RANK] = {0}, cnt[SUSP_H5_MAX_RANK];
  ext[0] = nrows + 1;
  start[0] = nrows;
  cnt[0] = 1;
  for (int d = 0; d < row_rank; d++)
    ext[d + 1] = cnt[d + 1] = row_dims[d];
  hid_t dset = H5Dopen2(f->fid, path, H5P_DEFAULT);
  if (dset < 0) return H5_FAIL(f, "open time series", path);
  int rc = SUSP_OK;
  hid_t fspace = -1, mspace = -1;
  if (H5Dset_extent(dset, ext) < 0) rc = H5_FAIL(f, "extend time series", path);
  if (rc == SUSP_OK) {
    fspace = H5Dget_space(dset);
    mspace = H5Screate_simple(row_rank + 1, cnt, NULL);
    if (fspace < 0 || mspace < 0 ||
        H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, NULL, cnt, NULL) < 0 ||
        (h5_count(row_rank, row_dims) > 0 &&
         H5Dwrite(dset, h5_mem_type(type), mspace, fspace, H5P_DEFAULT, row) < 0))
      rc = H5_FAIL(f, "append a row to", path);
  }
  if (fspace >= 0) H5Sclose(fspace);
  if (mspace >= 0) H5Sclose(mspace);
  H5Dclose(dset);
  return rc;
}

static int h5_append_impl(susp_h5 *f, const char *path, susp_h5_type type, int row_rank,
                          const size_t *row_dims, const void *row) {
  SUSP_CALL(f->ctx, h5_check_shape(f->ctx, path, row_rank, row_dims, SUSP_H5_MAX_RANK - 1));
  SUSP_CHECK(f->ctx, type != SUSP_H5_STRING, SUSP_ERR_INTERNAL,
             "time series '%s': strings are not supported", path);
  size_t n = h5_count(row_rank, row_dims);
  SUSP_CHECK(f->ctx, n == 0 || row, SUSP_ERR_INTERNAL, "time series '%s': row missing", path);
  SUSP_CALL(f->ctx,
            h5_check_data(f, "the new row of time series", path, type, n, row, row_rank, row_dims));
  if (!f->active) return SUSP_OK;
  SUSP_CALL(f->ctx, h5_need_writable(f, path));
  int exists = 0;
  size_t nrows = 0;
  SUSP_CALL(f->ctx, h5_exists_impl(f, path, &exists));
  if (!exists) SUSP_CALL(f->ctx, h5_series_create(f, path, type, row_rank, row_dims));
  SUSP_CALL(f->ctx, h5_series_check(f, path, type, row_rank, row_dims, &nrows));
  SUSP_CALL(f->ctx, h5_series_write_row(f, path, type, row_rank, row_dims, nrows, row));
  return SUSP_OK;
}

int susp_h5_append(susp_h5 *f, const char *path, susp_h5_type type, int row_rank,
                   const size_t *row_dims, const void *row) {
  H5_QUIET(h5_append_impl(f, path, type, row_rank, row_dims, row));
}

int susp_h5_append_double(susp_h5 *f, const char *path, int row_rank, const size_t *row_dims,
                          const double *row) {
  return susp_h5_append(f, path, SUSP_H5_DOUBLE, row_rank, row_dims, row);
}

static int h5_rows_impl(susp_h5 *f, const char *path, size_t *nrows) {
  *nrows = 0;
  SUSP_CALL(f->ctx, h5_need_active(f, path));
  int exists = 0;
  SUSP_CALL(f->ctx, h5_exists_impl(f, path, &exists));
  if (!exists) return SUSP_OK;
  susp_h5_type type;
  int rank;
  size_t dims[SUSP_H5_MAX_RANK];
  SUSP_CALL(f->ctx, h5_info_impl(f, path, &type, &rank, dims));
  *nrows = rank > 0 ? dims[0] : 1;
  return SUSP_OK;
}

int susp_h5_rows(susp_h5 *f, const char *path, size_t *nrows) {
  H5_QUIET(h5_rows_impl(f, path, nrows));
}

/* ---- strings ------------------------------------------------------------------------------ */

static hid_t h5_string_type(size_t len) {
  hid_t t = H5Tcopy(H5T_C_S1);
  if (t < 0) return t;
  if (H5Tset_size(t, len + 1) < 0 || H5Tset_strpad(t, H5T_STR_NULLTERM) < 0 ||
      H5Tset_cset(t, H5T_CSET_UTF8) < 0) {
    H5Tclose(t);
    return -1; /* callers treat a negative id as the failure it is */
  }
  return t;
}

static int h5_write_string_impl(susp_h5 *f, const char *path, const char *s) {
  SUSP_CALL(f->ctx, h5_check_shape(f->ctx, path, 0, NULL, 0));
  SUSP_CHECK(f->ctx, s, SUSP_ERR_INTERNAL, "string dataset '%s': no string", path);
  if (!f->active) return SUSP_OK;
  SUSP_CALL(f->ctx, h5_need_writable(f, path));
  SUSP_CALL(f->ctx, h5_new_dataset(f, path));
  hid_t type = h5_string_type(strlen(s)), space = H5Screate(H5S_SCALAR), lcpl = h5_lcpl();
  hid_t dset = H5Dcreate2(f->fid, path, type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  int rc = SUSP_OK;
  if (dset < 0)
    rc = H5_FAIL(f, "create string dataset", path);
  else if (H5Dwrite(dset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, s) < 0)
    rc = H5_FAIL(f, "write string dataset", path);
  if (dset >= 0) H5Dclose(dset);
  H5Pclose(lcpl);
  H5Sclose(space);
  H5Tclose(type);
  return rc;
}

int susp_h5_write_string(susp_h5 *f, const char *path, const char *s) {
  H5_QUIET(h5_write_string_impl(f, path, s));
}

/* Read a fixed-length string from a dataset or attribute whose file type is dtype. */
static int h5_read_fixed_string(susp_h5 *f, const char *what, hid_t obj, hid_t dtype, int is_attr,
                                char **s) {
  SUSP_CHECK(f->ctx, H5Tget_class(dtype) == H5T_STRING && !H5Tis_variable_str(dtype),
             SUSP_ERR_SYSTEM, "'%s' in '%s' is not a fixed-length string", what, f->path);
  size_t len = H5Tget_size(dtype);
  char *buf = NULL;
  SUSP_CALL(f->ctx, susp_calloc(f->ctx, len + 2, 1, &buf));
  hid_t mtype = h5_string_type(len);
  herr_t e =
      is_attr ? H5Aread(obj, mtype, buf) : H5Dread(obj, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
  H5Tclose(mtype);
  if (e < 0) {
    susp_free(&buf);
    return H5_FAIL(f, "read string", what);
  }
  *s = buf;
  return SUSP_OK;
}

static int h5_read_string_impl(susp_h5 *f, const char *path, char **s) {
  *s = NULL;
  SUSP_CALL(f->ctx, h5_need_active(f, path));
  hid_t dset = H5Dopen2(f->fid, path, H5P_DEFAULT);
  if (dset < 0) return H5_FAIL(f, "open string dataset", path);
  hid_t dtype = H5Dget_type(dset);
  int rc = dtype < 0 ? H5_FAIL(f, "query dataset", path)
                     : h5_read_fixed_string(f, path, dset, dtype, 0, s);
  if (dtype >= 0) H5Tclose(dtype);
  H5Dclose(dset);
  return rc;
}

int susp_h5_read_string(susp_h5 *f, const char *path, char **s) {
  H5_QUIET(h5_read_string_impl(f, path, s));
}

/* ---- attributes --------------------------------------------------------------------------- */

static int h5_attr_write(susp_h5 *f, const char *obj, const char *name, hid_t ftype, hid_t mtype,
                         const void *value) {
  if (!f->active) return SUSP_OK;
  SUSP_CALL(f->ctx, h5_need_writable(f, obj));
  SUSP_CALL(f->ctx, h5_check_shape(f->ctx, obj, 0, NULL, 0));
  htri_t e = H5Aexists_by_name(f->fid, obj, name, H5P_DEFAULT);
  if (e < 0) return H5_FAIL(f, "look up attributes of", obj);
  if (e > 0 && H5Adelete_by_name(f->fid, obj, name, H5P_DEFAULT) < 0)
    return H5_FAIL(f, "replace attribute of", obj);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a =
      H5Acreate_by_name(f->fid, obj, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  int rc = SUSP_OK;
  if (a < 0 || H5Awrite(a, mtype, value) < 0) rc = H5_FAIL(f, "write attribute", name);
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  return rc;
}

static int h5_attr_string_impl(susp_h5 *f, const char *obj, const char *name, const char *value) {
  SUSP_CHECK(f->ctx, value, SUSP_ERR_INTERNAL, "attribute '%s' of '%s': no string", name, obj);
  hid_t t = h5_string_type(strlen(value));
  int rc = h5_attr_write(f, obj, name, t, t, value);
  H5Tclose(t);
  return rc;
}

int susp_h5_attr_set_string(susp_h5 *f, const char *obj, const char *name, const char *value) {
  H5_QUIET(h5_attr_string_impl(f, obj, name, value));
}

int susp_h5_attr_set_int(susp_h5 *f, const char *obj, const char *name, long long value) {
  H5_QUIET(h5_attr_write(f, obj, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, &value));
}

static int h5_attr_double_impl(susp_h5 *f, const char *obj, const char *name, double value) {
  char what[512];
  snprintf(what, sizeof what, "attribute '%s' of '%s' in '%s'", name, obj, f->path);
  SUSP_CALL(f->ctx, susp_h5_check_finite(f->ctx, what, 1, &value, 0, NULL));
  return h5_attr_write(f, obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

int susp_h5_attr_set_double(susp_h5 *f, const char *obj, const char *name, double value) {
  H5_QUIET(h5_attr_double_impl(f, obj, name, value));
}

static int h5_attr_read(susp_h5 *f, const char *obj, const char *name, hid_t mtype, void *value,
                        char **s) {
  SUSP_CALL(f->ctx, h5_need_active(f, obj));
  hid_t a = H5Aopen_by_name(f->fid, obj, name, H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) return H5_FAIL(f, "open attribute", name);
  int rc = SUSP_OK;
  if (s) {
    hid_t dtype = H5Aget_type(a);
    rc = dtype < 0 ? H5_FAIL(f, "query attribute", name)
                   : h5_read_fixed_string(f, name, a, dtype, 1, s);
    if (dtype >= 0) H5Tclose(dtype);
  } else if (H5Aread(a, mtype, value) < 0) {
    rc = H5_FAIL(f, "read attribute", name);
  }
  H5Aclose(a);
  return rc;
}

int susp_h5_attr_get_string(susp_h5 *f, const char *obj, const char *name, char **value) {
  *value = NULL;
  H5_QUIET(h5_attr_read(f, obj, name, -1, NULL, value));
}

int susp_h5_attr_get_int(susp_h5 *f, const char *obj, const char *name, long long *value) {
  H5_QUIET(h5_attr_read(f, obj, name, H5T_NATIVE_LLONG, value, NULL));
}

int susp_h5_attr_get_double(susp_h5 *f, const char *obj, const char *name, double *value) {
  H5_QUIET(h5_attr_read(f, obj, name, H5T_NATIVE_DOUBLE, value, NULL));
}

/* ---- visiting ----------------------------------------------------------------------------- */

typedef struct h5_names {
  char **name; /* [n], owned */
  size_t n, cap;
  int oom;
} h5_names;

static herr_t h5_names_cb(hid_t g, const char *name, const H5L_info_t *info, void *arg) {
  h5_names *l = arg;
  (void)g;
  (void)info;
  if (l->n == l->cap) {
    size_t cap = l->cap ? 2 * l->cap : 16;
    if (susp_realloc(NULL, cap, sizeof *l->name, &l->name)) {
      l->oom = 1;
      return 1;
    }
    l->cap = cap;
  }
  if (susp_strdup(NULL, name, &l->name[l->n])) {
    l->oom = 1;
    return 1;
  }
  l->n++;
  return 0;
}

static void h5_names_free(h5_names *l) {
  for (size_t k = 0; k < l->n; k++)
    free(l->name[k]);
  free(l->name);
}

static int h5_is_dataset(hid_t g, const char *name) {
  hid_t o = H5Oopen(g, name, H5P_DEFAULT);
  if (o < 0) return 0;
  int is = H5Iget_type(o) == H5I_DATASET;
  H5Oclose(o);
  return is;
}

static int h5_visit_names(susp_h5 *f, hid_t g, const char *group, const h5_names *l,
                          susp_h5_visit_fn fn, void *arg) {
  size_t glen = strlen(group);
  int slash = glen > 0 && group[glen - 1] == '/';
  for (size_t k = 0; k < l->n; k++) {
    if (!h5_is_dataset(g, l->name[k])) continue;
    size_t len = glen + strlen(l->name[k]) + 2;
    char *full = NULL;
    SUSP_CALL(f->ctx, susp_calloc(f->ctx, len, 1, &full));
    snprintf(full, len, "%s%s%s", group, slash ? "" : "/", l->name[k]);
    int rc = fn(f, full, arg);
    susp_free(&full);
    if (rc) return rc;
  }
  return SUSP_OK;
}

static int h5_visit_impl(susp_h5 *f, const char *group, susp_h5_visit_fn fn, void *arg) {
  SUSP_CALL(f->ctx, h5_need_active(f, group));
  hid_t g = H5Gopen2(f->fid, group, H5P_DEFAULT);
  if (g < 0) return H5_FAIL(f, "open group", group);
  h5_names l = {0};
  int rc = SUSP_OK;
  if (H5Lvisit(g, H5_INDEX_NAME, H5_ITER_INC, h5_names_cb, &l) < 0 || l.oom)
    rc = l.oom ? susp_error_raise(f->ctx, SUSP_ERR_MEMORY, __FILE__, __LINE__, __func__,
                                  "out of memory listing '%s'", group)
               : H5_FAIL(f, "list group", group);
  if (rc == SUSP_OK) rc = h5_visit_names(f, g, group, &l, fn, arg);
  h5_names_free(&l);
  H5Gclose(g);
  return rc;
}

int susp_h5_visit_datasets(susp_h5 *f, const char *group, susp_h5_visit_fn fn, void *arg) {
  H5_QUIET(h5_visit_impl(f, group, fn, arg));
}

/* ---- agreeing on an outcome --------------------------------------------------------------- */

int susp_h5_agree(susp_ctx *ctx, int rc) {
  MPI_Comm comm = susp_ctx_comm(ctx);
  int rank = susp_ctx_rank(ctx), size = susp_ctx_size(ctx);
  if (size == 1) return rc;
  int mine = rc ? rank : size, first = size;
  SUSP_CALL_MPI(ctx, MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm));
  if (first == size) return SUSP_OK;
  int code = rc;
  char msg[1536];
  snprintf(msg, sizeof msg, "%s", rank == first ? susp_error_message(ctx) : "");
  SUSP_CALL_MPI(ctx, MPI_Bcast(&code, 1, MPI_INT, first, comm));
  SUSP_CALL_MPI(ctx, MPI_Bcast(msg, (int)sizeof msg, MPI_CHAR, first, comm));
  if (rc) return rc;
  return susp_error_raise(ctx, code, __FILE__, __LINE__, __func__, "on rank %d: %s", first, msg);
}
