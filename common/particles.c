#include "particles.h"

#include "h5io.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int susp_particles_create(susp_ctx *ctx, int n, susp_particles **out) {
  SUSP_CHECK(ctx, n >= 0, SUSP_ERR_INPUT, "particle count %d must not be negative", n);
  susp_particles *p = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *p, &p));
  p->n = n;
  size_t m = n > 0 ? (size_t)n : 1;
  if (susp_calloc(ctx, 3 * m, sizeof(double), &p->pos) ||
      susp_calloc(ctx, 4 * m, sizeof(double), &p->quat) ||
      susp_calloc(ctx, m, sizeof(double), &p->radius) ||
      susp_calloc(ctx, m, sizeof(double), &p->rho) ||
      susp_calloc(ctx, m, sizeof(int), &p->species) ||
      susp_calloc(ctx, 3 * m, sizeof(double), &p->force_ext) ||
      susp_calloc(ctx, 3 * m, sizeof(double), &p->torque_ext)) {
    susp_particles_destroy(&p);
    return SUSP_ERR_MEMORY;
  }
  for (int i = 0; i < n; i++) {
    p->quat[4 * i] = 1.0;
    p->radius[i] = 1.0;
    p->rho[i] = 1.0;
  }
  *out = p;
  return SUSP_OK;
}

void susp_particles_destroy(susp_particles **p) {
  if (!p || !*p) return;
  susp_free(&(*p)->pos);
  susp_free(&(*p)->quat);
  susp_free(&(*p)->radius);
  susp_free(&(*p)->rho);
  susp_free(&(*p)->species);
  susp_free(&(*p)->force_ext);
  susp_free(&(*p)->torque_ext);
  free(*p);
  *p = NULL;
}

int susp_particles_copy(susp_ctx *ctx, const susp_particles *src, susp_particles **dst) {
  SUSP_CALL(ctx, susp_particles_create(ctx, src->n, dst));
  susp_particles *d = *dst;
  size_t n = (size_t)src->n;
  memcpy(d->pos, src->pos, 3 * n * sizeof(double));
  memcpy(d->quat, src->quat, 4 * n * sizeof(double));
  memcpy(d->radius, src->radius, n * sizeof(double));
  memcpy(d->rho, src->rho, n * sizeof(double));
  memcpy(d->species, src->species, n * sizeof(int));
  memcpy(d->force_ext, src->force_ext, 3 * n * sizeof(double));
  memcpy(d->torque_ext, src->torque_ext, 3 * n * sizeof(double));
  return SUSP_OK;
}

double susp_particles_volume(const susp_particles *p) {
  double v = 0.0;
  for (int i = 0; i < p->n; i++)
    v += 4.0 / 3.0 * M_PI * p->radius[i] * p->radius[i] * p->radius[i];
  return v;
}

double susp_particles_max_radius(const susp_particles *p) {
  double m = 0.0;
  for (int i = 0; i < p->n; i++)
    m = fmax(m, p->radius[i]);
  return m;
}

double susp_particles_min_radius(const susp_particles *p, double fallback) {
  double m = INFINITY;
  for (int i = 0; p && i < p->n; i++)
    m = fmin(m, p->radius[i]);
  return isfinite(m) ? m : fallback;
}

double susp_particles_max_rho(const susp_particles *p) {
  double m = 0.0;
  for (int i = 0; i < p->n; i++)
    m = fmax(m, p->rho[i]);
  return m;
}

/* ---- CSV reader ------------------------------------------------------------------------ */

enum { CSV_MAX_COLS = 32 };

/* Column names we understand, in the order of the destination slots below. */
static const char *const csv_names[] = {"x",  "y",  "z",  "radius", "rho", "species", "qw", "qx",
                                        "qy", "qz", "fx", "fy",     "fz",  "tx",      "ty", "tz"};
enum { CSV_NKNOWN = sizeof csv_names / sizeof csv_names[0], CSV_SPECIES = 5 };

static void csv_trim(char *s) {
  char *e = s + strlen(s);
  while (e > s && (e[-1] == '\n' || e[-1] == '\r' || e[-1] == ' ' || e[-1] == '\t'))
    *--e = '\0';
  char *b = s;
  while (*b == ' ' || *b == '\t')
    b++;
  if (b != s) memmove(s, b, strlen(b) + 1);
}

/* Split line at commas in place into at most CSV_MAX_COLS fields; returns the number of fields,
 * or CSV_MAX_COLS + 1 if there are more (never a last field holding the rest). */
static int csv_split(char *line, char *fields[CSV_MAX_COLS]) {
  int n = 0;
  char *s = line;
  while (1) {
    if (n == CSV_MAX_COLS) return CSV_MAX_COLS + 1;
    fields[n++] = s;
    char *c = strchr(s, ',');
    if (!c) break;
    *c = '\0';
    s = c + 1;
  }
  for (int i = 0; i < n; i++)
    csv_trim(fields[i]);
  return n;
}

static int csv_is_blank_or_comment(const char *line) {
  while (*line == ' ' || *line == '\t')
    line++;
  return *line == '\0' || *line == '\n' || *line == '\r' || *line == '#';
}

static int csv_map_header(susp_ctx *ctx, const char *path, int lineno, char *header,
                          int col_of[CSV_NKNOWN], int *ncols) {
  char *fields[CSV_MAX_COLS];
  *ncols = csv_split(header, fields);
  SUSP_CHECK(ctx, *ncols <= CSV_MAX_COLS, SUSP_ERR_INPUT,
             "%s:%d: more than %d columns in the header", path, lineno, CSV_MAX_COLS);
  for (int k = 0; k < CSV_NKNOWN; k++)
    col_of[k] = -1;
  for (int c = 0; c < *ncols; c++) {
    int known = -1;
    for (int k = 0; k < CSV_NKNOWN; k++)
      if (strcmp(fields[c], csv_names[k]) == 0) known = k;
    SUSP_CHECK(ctx, known >= 0, SUSP_ERR_INPUT,
               "%s:%d: unknown particle column '%.64s' (known: x,y,z,radius,rho,species,qw,qx,qy,"
               "qz,fx,fy,fz,tx,ty,tz)",
               path, lineno, fields[c]);
    SUSP_CHECK(ctx, col_of[known] < 0, SUSP_ERR_INPUT,
               "%s:%d: particle column '%s' given twice (columns %d and %d)", path, lineno,
               csv_names[known], col_of[known] + 1, c + 1);
    col_of[known] = c;
  }
  for (int k = 0; k < 4; k++)
    SUSP_CHECK(ctx, col_of[k] >= 0, SUSP_ERR_INPUT, "%s:%d: required particle column '%s' missing",
               path, lineno, csv_names[k]);
  const int nq = (col_of[6] >= 0) + (col_of[7] >= 0) + (col_of[8] >= 0) + (col_of[9] >= 0);
  SUSP_CHECK(ctx, nq == 0 || nq == 4, SUSP_ERR_INPUT,
             "%s:%d: an orientation needs all four columns qw,qx,qy,qz (%d given)", path, lineno,
             nq);
  return SUSP_OK;
}

static int csv_parse_row(susp_ctx *ctx, const char *path, int lineno, char *line,
                         const int col_of[CSV_NKNOWN], int ncols, double values[CSV_NKNOWN]) {
  char *fields[CSV_MAX_COLS];
  int n = csv_split(line, fields);
  SUSP_CHECK(ctx, n == ncols, SUSP_ERR_INPUT, "%s:%d: expected %d columns, found %s%d", path,
             lineno, ncols, n > CSV_MAX_COLS ? "more than " : "",
             n > CSV_MAX_COLS ? CSV_MAX_COLS : n);
  for (int k = 0; k < CSV_NKNOWN; k++) {
    if (col_of[k] < 0) continue;
    const char *f = fields[col_of[k]];
    char *end = NULL;
    errno = 0;
    double v = strtod(f, &end);
    SUSP_CHECK(ctx, end != f && *end == '\0' && errno == 0 && isfinite(v), SUSP_ERR_INPUT,
               "%s:%d: column '%s': '%.64s' is not a finite number", path, lineno, csv_names[k], f);
    values[k] = v;
  }
  /* species is a label: a whole number in [0, INT_MAX], never rounded or wrapped */
  const double sp = values[CSV_SPECIES];
  SUSP_CHECK(ctx,
             col_of[CSV_SPECIES] < 0 || (sp == floor(sp) && sp >= 0.0 && sp <= (double)INT_MAX),
             SUSP_ERR_INPUT, "%s:%d: column 'species': '%.64s' is not a whole number in [0, %d]",
             path, lineno, col_of[CSV_SPECIES] >= 0 ? fields[col_of[CSV_SPECIES]] : "", INT_MAX);
  if (col_of[6] >= 0) {
    double m = 0.0;
    for (int d = 0; d < 4; d++)
      m = fmax(m, fabs(values[6 + d]));
    SUSP_CHECK(ctx, m > 0.0, SUSP_ERR_INPUT, "%s:%d: zero quaternion", path, lineno);
    /* |q|^2 of components near 1e200 (or 1e-200) would overflow (underflow): scale those */
    if (m > 1e100 || m < 1e-100)
      for (int d = 0; d < 4; d++)
        values[6 + d] /= m;
  }
  SUSP_CHECK(ctx, values[3] > 0.0, SUSP_ERR_INPUT, "%s:%d: radius %g must be positive", path,
             lineno, values[3]);
  return SUSP_OK;
}

static void csv_store(susp_particles *p, int i, const int col_of[CSV_NKNOWN],
                      const double v[CSV_NKNOWN], double rho_ratio) {
  for (int d = 0; d < 3; d++)
    p->pos[3 * i + d] = v[d];
  p->radius[i] = v[3];
  p->rho[i] = col_of[4] >= 0 ? v[4] : rho_ratio * v[3];
  p->species[i] = col_of[CSV_SPECIES] >= 0 ? (int)v[CSV_SPECIES] : 0; /* checked integral */
  if (col_of[6] >= 0) {
    double nq = sqrt(v[6] * v[6] + v[7] * v[7] + v[8] * v[8] + v[9] * v[9]);
    for (int d = 0; d < 4; d++)
      p->quat[4 * i + d] = v[6 + d] / nq;
  }
  for (int d = 0; d < 3; d++) {
    p->force_ext[3 * i + d] = col_of[10 + d] >= 0 ? v[10 + d] : 0.0;
    p->torque_ext[3 * i + d] = col_of[13 + d] >= 0 ? v[13 + d] : 0.0;
  }
}

/* Read one line of any length into *buf (getline); *got = 1 for a line, 0 at the end. NUL
 * bytes are an error, since the rest of the line would be ignored. */
static int csv_getline(susp_ctx *ctx, FILE *f, const char *path, int lineno, char **buf,
                       size_t *cap, int *got) {
  errno = 0;
  const ssize_t len = getline(buf, cap, f);
  *got = len >= 0;
  if (len < 0) {
    SUSP_CHECK(ctx, !ferror(f), SUSP_ERR_INPUT, "%s:%d: read error: %s", path, lineno,
               strerror(errno ? errno : EIO));
    return SUSP_OK;
  }
  SUSP_CHECK(ctx, strlen(*buf) == (size_t)len, SUSP_ERR_INPUT,
             "%s:%d: NUL byte in the line (a particle file is text)", path, lineno);
  /* a UTF-8 byte order mark at the start of the file is not part of the header */
  if (lineno == 1 && len >= 3 && memcmp(*buf, "\xef\xbb\xbf", 3) == 0)
    memmove(*buf, *buf + 3, (size_t)len - 2);
  return SUSP_OK;
}

int susp_particles_read_csv_stream(susp_ctx *ctx, FILE *f, const char *path, double rho_ratio,
                                   susp_particles **out, int **line_of) {
  *out = NULL;
  if (line_of) *line_of = NULL;
  char *line = NULL;
  size_t cap = 0;
  int rc = SUSP_OK, rows = 0, lineno = 0, got = 0;
  /* first pass: count the rows (every non-blank, non-comment line after the header) */
  while (!(rc = csv_getline(ctx, f, path, lineno + 1, &line, &cap, &got)) && got) {
    lineno++;
    if (!csv_is_blank_or_comment(line)) {
      if (rows == INT_MAX) {
        rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                              "%s:%d: more than %d particles", path, lineno, INT_MAX - 1);
        break;
      }
      rows++;
    }
  }
  rows--; /* header */
  susp_particles *p = NULL;
  int *lines = NULL;
  if (rc) goto done;
  if (rows <= 0) {
    rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                          "%s: no particles (a header line and at least one row are needed)", path);
    goto done;
  }
  if (fseek(f, 0, SEEK_SET) != 0) {
    rc = susp_error_raise(ctx, SUSP_ERR_SYSTEM, __FILE__, __LINE__, __func__,
                          "%s: cannot rewind: %s", path, strerror(errno));
    goto done;
  }
  if ((rc = susp_particles_create(ctx, rows, &p))) goto done;
  if ((rc = susp_calloc(ctx, (size_t)rows, sizeof *lines, &lines))) goto done;
  int col_of[CSV_NKNOWN], ncols = 0, have_header = 0, i = 0;
  lineno = 0;
  while (i < rows && !(rc = csv_getline(ctx, f, path, lineno + 1, &line, &cap, &got)) && got) {
    lineno++;
    if (csv_is_blank_or_comment(line)) continue;
    if (!have_header) {
      if ((rc = csv_map_header(ctx, path, lineno, line, col_of, &ncols))) goto done;
      have_header = 1;
      continue;
    }
    double v[CSV_NKNOWN] = {0};
    if ((rc = csv_parse_row(ctx, path, lineno, line, col_of, ncols, v))) goto done;
    lines[i] = lineno;
    csv_store(p, i++, col_of, v, rho_ratio);
  }
  if (!rc && i < rows) /* the file changed between the two passes */
    rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                          "%s: %d particle rows on the second reading, %d on the first", path, i,
                          rows);
done:
  free(line);
  if (rc) {
    susp_particles_destroy(&p);
    susp_free(&lines);
    return rc;
  }
  *out = p;
  if (line_of)
    *line_of = lines;
  else
    susp_free(&lines);
  return SUSP_OK;
}

int susp_particles_read_csv(susp_ctx *ctx, const char *path, double rho_ratio, susp_particles **out,
                            int **line_of) {
  FILE *f = fopen(path, "r");
  SUSP_CHECK(ctx, f, SUSP_ERR_INPUT, "cannot open particle file '%s': %s", path, strerror(errno));
  struct stat st;
  if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
    fclose(f);
    return susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                            "particle file '%s' is not a regular file", path);
  }
  int rc = susp_particles_read_csv_stream(ctx, f, path, rho_ratio, out, line_of);
  fclose(f);
  return rc;
}

/* ---- run.h5 reader ---------------------------------------------------------------------- */

static int h5_count_frames(susp_h5 *f, int *nframes) {
  *nframes = 0;
  for (int k = 0;; k++) {
    char grp[64];
    snprintf(grp, sizeof grp, "/particles/frame_%06d/position", k);
    int exists = 0;
    SUSP_CALL(susp_h5_ctx(f), susp_h5_exists(f, grp, &exists));
    if (!exists) break;
    *nframes = k + 1;
  }
  return SUSP_OK;
}

static int h5_read_particles(susp_ctx *ctx, susp_h5 *f, const char *path, int frame,
                             susp_particles **out) {
  susp_h5_type type;
  int rank = 0;
  size_t dims[SUSP_H5_MAX_RANK];
  SUSP_CALL(ctx, susp_h5_info(f, "/particles/radius", &type, &rank, dims));
  SUSP_CHECK(ctx, rank == 1 && dims[0] > 0, SUSP_ERR_INPUT, "%s: /particles/radius is not [n]",
             path);
  const int n = (int)dims[0];
  int nframes = 0;
  SUSP_CALL(ctx, h5_count_frames(f, &nframes));
  SUSP_CHECK(ctx, nframes > 0, SUSP_ERR_INPUT, "%s holds no particle frames", path);
  const int k = frame < 0 ? nframes + frame : frame;
  SUSP_CHECK(ctx, k >= 0 && k < nframes, SUSP_ERR_INPUT, "%s: frame %d does not exist (%d frames)",
             path, frame, nframes);
  SUSP_CALL(ctx, susp_particles_create(ctx, n, out));
  susp_particles *p = *out;
  char ds[96];
  int rc = susp_h5_read_double(f, "/particles/radius", (size_t)n, p->radius);
  if (!rc) rc = susp_h5_read_double(f, "/particles/rho", (size_t)n, p->rho);
  if (!rc) rc = susp_h5_read_int(f, "/particles/species", (size_t)n, p->species);
  snprintf(ds, sizeof ds, "/particles/frame_%06d/position", k);
  if (!rc) rc = susp_h5_read_double(f, ds, 3 * (size_t)n, p->pos);
  snprintf(ds, sizeof ds, "/particles/frame_%06d/orientation", k);
  int has_quat = 0;
  if (!rc) rc = susp_h5_exists(f, ds, &has_quat);
  if (!rc && has_quat) rc = susp_h5_read_double(f, ds, 4 * (size_t)n, p->quat);
  if (rc) susp_particles_destroy(out);
  return rc;
}

int susp_particles_read_h5(susp_ctx *ctx, const char *path, int frame, susp_particles **out) {
  susp_h5 *f = NULL;
  *out = NULL;
  int rc = susp_h5_open(ctx, path, SUSP_H5_READ, &f);
  if (rc) {
    char why[1024];
    snprintf(why, sizeof why, "%s", susp_error_message(ctx));
    return susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                            "cannot read particle file '%s': %s", path, why);
  }
  rc = h5_read_particles(ctx, f, path, frame, out);
  susp_h5_close(&f);
  if (rc && susp_error_code_get(ctx) != SUSP_ERR_INPUT) { /* a damaged file is bad input */
    char why[1024];
    snprintf(why, sizeof why, "%s", susp_error_message(ctx));
    return susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                            "cannot read particles from '%s': %s", path, why);
  }
  return rc;
}
