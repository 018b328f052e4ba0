#include "options.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

enum { OPT_SRC_DEFAULT = 0, OPT_SRC_FILE = 1, OPT_SRC_OVERRIDE = 2 };

typedef struct opt_entry {
  const susp_opt_def *def;
  char *text;     /* value as given (normalised), NULL when unset; owned */
  int source;     /* OPT_SRC_* */
  char file[256]; /* source file when OPT_SRC_FILE */
  int line;       /* source line when OPT_SRC_FILE */
  int bval;
  long ival;
  double rval;
  int choice;
  int nreals;
  double *reals; /* [nreals], owned */
} opt_entry;

struct susp_options {
  susp_ctx *ctx;
  int n;
  opt_entry *entries; /* [n], owned */
};

susp_ctx *susp_options_ctx(const susp_options *opts) {
  return opts->ctx;
}

static opt_entry *opt_find(const susp_options *opts, const char *key) {
  for (int i = 0; i < opts->n; i++)
    if (strcmp(opts->entries[i].def->key, key) == 0) return &opts->entries[i];
  return NULL;
}

int susp_edit_distance(const char *a, const char *b) {
  size_t la = strlen(a), lb = strlen(b);
  if (la > 63 || lb > 63) return (int)(la > lb ? la : lb);
  int prev[64], cur[64];
  for (size_t j = 0; j <= lb; j++)
    prev[j] = (int)j;
  for (size_t i = 1; i <= la; i++) {
    cur[0] = (int)i;
    for (size_t j = 1; j <= lb; j++) {
      int sub = prev[j - 1] + (a[i - 1] != b[j - 1]);
      int del = prev[j] + 1, ins = cur[j - 1] + 1;
      cur[j] = sub < del ? (sub < ins ? sub : ins) : (del < ins ? del : ins);
    }
    memcpy(prev, cur, sizeof(int) * (lb + 1));
  }
  return prev[lb];
}

/* Closest key to `key`; compares whole keys and, within the same section, names. */
static const char *opt_closest(const susp_options *opts, const char *key) {
  const char *best = NULL;
  int bestd = 1 << 30;
  for (int i = 0; i < opts->n; i++) {
    const char *k = opts->entries[i].def->key;
    int d = susp_edit_distance(key, k);
    if (d < bestd) {
      bestd = d;
      best = k;
    }
  }
  return bestd <= (int)strlen(key) / 2 + 2 ? best : NULL;
}

static int choice_index(const char *choices, const char *word, size_t wlen) {
  int idx = 0;
  const char *s = choices;
  while (*s) {
    const char *bar = strchr(s, '|');
    size_t len = bar ? (size_t)(bar - s) : strlen(s);
    if (len == wlen && strncmp(s, word, wlen) == 0) return idx;
    idx++;
    if (!bar) break;
    s = bar + 1;
  }
  return -1;
}

static void trim_copy(char *dst, size_t cap, const char *src, size_t len) {
  while (len > 0 && isspace((unsigned char)*src)) {
    src++;
    len--;
  }
  while (len > 0 && isspace((unsigned char)src[len - 1]))
    len--;
  if (len >= cap) len = cap - 1;
  memcpy(dst, src, len);
  dst[len] = '\0';
}

static int parse_real(const char *s, double *v) {
  char *end = NULL;
  errno = 0;
  *v = strtod(s, &end);
  if (end == s || errno == ERANGE || !isfinite(*v)) return 0;
  while (isspace((unsigned char)*end))
    end++;
  return *end == '\0';
}

/* Parse `value` for entry e into its typed slots. On failure write the reason into why. */
static int opt_parse(opt_entry *e, const char *value, char *why, size_t cap) {
  const susp_opt_def *d = e->def;
  switch (d->type) {
  case SUSP_OPT_BOOL: {
    static const char *const yes[] = {"true", "yes", "on", "1"}, *const no[] = {"false", "no",
                                                                                "off", "0"};
    for (int i = 0; i < 4; i++) {
      if (strcmp(value, yes[i]) == 0) {
        e->bval = 1;
        return 1;
      }
      if (strcmp(value, no[i]) == 0) {
        e->bval = 0;
        return 1;
      }
    }
    snprintf(why, cap, "expected true or false, got '%s'", value);
    return 0;
  }
  case SUSP_OPT_INT: {
    char *end = NULL;
    errno = 0;
    long v = strtol(value, &end, 10);
    if (end == value || *end != '\0' || errno == ERANGE) {
      snprintf(why, cap, "expected an integer, got '%s'", value);
      return 0;
    }
    if ((double)v < d->min || (double)v > d->max) {
      snprintf(why, cap, "%ld is out of range [%g, %g]", v, d->min, d->max);
      return 0;
    }
    e->ival = v;
    return 1;
  }
  case SUSP_OPT_REAL: {
    double v;
    if (!parse_real(value, &v)) {
      snprintf(why, cap, "expected a finite real number, got '%s'", value);
      return 0;
    }
    if (v < d->min || v > d->max) {
      snprintf(why, cap, "%g is out of range [%g, %g]", v, d->min, d->max);
      return 0;
    }
    e->rval = v;
    return 1;
  }
  case SUSP_OPT_STRING:
    return 1;
  case SUSP_OPT_CHOICE: {
    int c = choice_index(d->choices, value, strlen(value));
    if (c < 0) {
      snprintf(why, cap, "'%s' is not one of %s", value, d->choices);
      return 0;
    }
    e->choice = c;
    return 1;
  }
  case SUSP_OPT_LIST: {
    if (strcmp(value, "none") == 0 || value[0] == '\0') return 1;
    const char *s = value;
    while (1) {
      const char *comma = strchr(s, ',');
      size_t len = comma ? (size_t)(comma - s) : strlen(s);
      char word[64];
      trim_copy(word, sizeof word, s, len);
      if (choice_index(d->choices, word, strlen(word)) < 0) {
        snprintf(why, cap, "'%s' is not one of %s", word, d->choices);
        return 0;
      }
      if (!comma) break;
      s = comma + 1;
    }
    return 1;
  }
  case SUSP_OPT_REALS: {
    int n = 1;
    for (const char *s = value; *s; s++)
      n += (*s == ',');
    if (d->count > 0 && n != d->count) {
      snprintf(why, cap, "expected %d comma-separated numbers, got %d", d->count, n);
      return 0;
    }
    double *vals = NULL;
    if (susp_calloc(NULL, (size_t)n, sizeof *vals, &vals)) {
      snprintf(why, cap, "out of memory");
      return 0;
    }
    const char *s = value;
    for (int i = 0; i < n; i++) {
      const char *comma = strchr(s, ',');
      size_t len = comma ? (size_t)(comma - s) : strlen(s);
      char word[64];
      trim_copy(word, sizeof word, s, len);
      if (!parse_real(word, &vals[i]) || vals[i] < d->min || vals[i] > d->max) {
        snprintf(why, cap, "value %d ('%s') is not a real number in [%g, %g]", i + 1, word, d->min,
                 d->max);
        free(vals);
        return 0;
      }
      s = comma ? comma + 1 : s + len;
    }
    free(e->reals);
    e->reals = vals;
    e->nreals = n;
    return 1;
  }
  }
  snprintf(why, cap, "unknown option type");
  return 0;
}

static const char *opt_type_name(susp_opt_type t) {
  switch (t) {
  case SUSP_OPT_BOOL:
    return "bool";
  case SUSP_OPT_INT:
    return "int";
  case SUSP_OPT_REAL:
    return "real";
  case SUSP_OPT_STRING:
    return "string";
  case SUSP_OPT_CHOICE:
    return "choice";
  case SUSP_OPT_LIST:
    return "list";
  case SUSP_OPT_REALS:
    return "reals";
  }
  return "?";
}

static void opt_location(const char *file, int line, char *buf, size_t cap) {
  if (file && line > 0)
    snprintf(buf, cap, "%s:%d: ", file, line);
  else if (file)
    snprintf(buf, cap, "%s: ", file);
  else
    buf[0] = '\0';
}

int susp_options_set(susp_options *opts, const char *key, const char *value, const char *file,
                     int line) {
  susp_ctx *ctx = opts->ctx;
  char where[300];
  opt_location(file, line, where, sizeof where);
  opt_entry *e = opt_find(opts, key);
  if (!e) {
    const char *best = opt_closest(opts, key);
    int rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                              "%sunknown key '%s'%s%s%s", where, key,
                              best ? " (did you mean '" : "", best ? best : "", best ? "'?)" : "");
    susp_error_hint(ctx, "'susp help %.*s' lists the valid keys", (int)strcspn(key, "."), key);
    return rc;
  }
  char val[1024];
  trim_copy(val, sizeof val, value, strlen(value));
  char why[512];
  if (!opt_parse(e, val, why, sizeof why)) {
    int rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                              "%skey '%s' (%s): %s", where, key, opt_type_name(e->def->type), why);
    susp_error_hint(ctx, "%s", e->def->help);
    return rc;
  }
  free(e->text);
  e->text = NULL;
  SUSP_CALL(ctx, susp_strdup(ctx, val, &e->text));
  e->source = file ? OPT_SRC_FILE : OPT_SRC_OVERRIDE;
  snprintf(e->file, sizeof e->file, "%s", file ? file : "");
  e->line = line;
  return SUSP_OK;
}

int susp_options_create(susp_ctx *ctx, const susp_opt_table *const *tables, int ntables,
                        susp_options **out) {
  susp_options *o = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *o, &o));
  o->ctx = ctx;
  int n = 0;
  for (int t = 0; t < ntables; t++)
    for (const susp_opt_def *d = tables[t]->defs; d->key; d++)
      n++;
  if (susp_calloc(ctx, (size_t)n, sizeof *o->entries, &o->entries)) {
    free(o);
    return SUSP_ERR_MEMORY;
  }
  for (int t = 0; t < ntables; t++)
    for (const susp_opt_def *d = tables[t]->defs; d->key; d++) {
      if (opt_find(o, d->key)) { /* two modules claiming one key is a bug */
        susp_options_destroy(&o);
        return susp_error_raise(ctx, SUSP_ERR_INTERNAL, __FILE__, __LINE__, __func__,
                                "option key '%s' defined twice", d->key);
      }
      opt_entry *e = &o->entries[o->n++];
      e->def = d;
      if (d->default_value) {
        char why[512];
        if (!opt_parse(e, d->default_value, why, sizeof why)) {
          susp_options_destroy(&o);
          return susp_error_raise(ctx, SUSP_ERR_INTERNAL, __FILE__, __LINE__, __func__,
                                  "default of '%s' is invalid: %s", d->key, why);
        }
        if (susp_strdup(ctx, d->default_value, &e->text)) {
          susp_options_destroy(&o);
          return SUSP_ERR_MEMORY;
        }
      }
    }
  *out = o;
  return SUSP_OK;
}

void susp_options_destroy(susp_options **opts) {
  if (!opts || !*opts) return;
  for (int i = 0; i < (*opts)->n; i++) {
    free((*opts)->entries[i].text);
    free((*opts)->entries[i].reals);
  }
  free((*opts)->entries);
  free(*opts);
  *opts = NULL;
}

/* ---- case file reading (libinih with a line-counting reader) --------------------------- */

typedef struct ini_reader_state {
  FILE *f;
  int line;     /* number of the line last handed to the parser */
  int too_long; /* line number of a line longer than the parser's buffer, or 0 */
} ini_reader_state;

/* fgets-like reader that counts lines, so the handler knows where each key came from. The
 * packaged libinih has a fixed line buffer: a longer line is reported, not silently split. */
static char *ini_counting_reader(char *str, int num, void *stream) {
  ini_reader_state *s = stream;
  if (!fgets(str, num, s->f)) return NULL;
  s->line++;
  size_t len = strlen(str);
  if (len == (size_t)num - 1 && str[len - 1] != '\n' && !feof(s->f)) {
    if (!s->too_long) s->too_long = s->line;
    int c;
    while ((c = fgetc(s->f)) != EOF && c != '\n') {
    }
  }
  return str;
}

typedef struct ini_handler_state {
  susp_options *opts;
  ini_reader_state *reader;
  const char *path;
  int rc;
  int err_line; /* line of the first handler error */
} ini_handler_state;

static int case_ini_handler(void *user, const char *section, const char *name, const char *value) {
  ini_handler_state *h = user;
  if (h->rc) return 0;
  char key[256];
  if (section[0])
    snprintf(key, sizeof key, "%s.%s", section, name);
  else
    snprintf(key, sizeof key, "%s", name);
  opt_entry *e = opt_find(h->opts, key);
  if (e && e->source == OPT_SRC_FILE) {
    h->rc = susp_error_raise(h->opts->ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                             "%s:%d: key '%s' given twice (first at line %d)", h->path,
                             h->reader->line, key, e->line);
    h->err_line = h->reader->line;
    return 0;
  }
  h->rc = susp_options_set(h->opts, key, value, h->path, h->reader->line);
  if (h->rc) h->err_line = h->reader->line;
  return h->rc == SUSP_OK;
}

int susp_options_read_file(susp_options *opts, const char *path) {
  susp_ctx *ctx = opts->ctx;
  FILE *f = fopen(path, "r");
  SUSP_CHECK(ctx, f, SUSP_ERR_INPUT, "cannot open case file '%s': %s", path, strerror(errno));
  ini_reader_state rs = {f, 0, 0};
  ini_handler_state hs = {opts, &rs, path, SUSP_OK, 0};
  int r = ini_parse_stream(ini_counting_reader, &rs, case_ini_handler, &hs);
  fclose(f);
  /* inih returns the first bad line, a syntax error or a key the handler refused: report the
   * earlier of the two, since a broken section header makes the keys after it look unknown */
  if (hs.rc && !(r > 0 && r < hs.err_line))
    return susp_error_trace(ctx, hs.rc, __FILE__, __LINE__, __func__, path);
  if (hs.rc) susp_error_clear(ctx);
  SUSP_CHECK(ctx, rs.too_long == 0, SUSP_ERR_INPUT,
             "%s:%d: line longer than %d characters (put long data in a separate file)", path,
             rs.too_long, INI_MAX_LINE - 1);
  SUSP_CHECK(ctx, r == 0, SUSP_ERR_INPUT,
             "%s:%d: syntax error (expected '[section]', 'key = value' or a comment)", path, r);
  return SUSP_OK;
}

int susp_options_set_override(susp_options *opts, const char *assignment) {
  const char *eq = strchr(assignment, '=');
  SUSP_CHECK(opts->ctx, eq && eq != assignment, SUSP_ERR_INPUT, "--set '%s': expected key=value",
             assignment);
  char key[256];
  trim_copy(key, sizeof key, assignment, (size_t)(eq - assignment));
  return susp_options_set(opts, key, eq + 1, NULL, 0);
}

/* ---- getters --------------------------------------------------------------------------- */

static const opt_entry *opt_get(const susp_options *opts, const char *key, susp_opt_type type) {
  const opt_entry *e = opt_find(opts, key);
  if (!e || e->def->type != type) {
    susp_error_raise(opts->ctx, SUSP_ERR_INTERNAL, __FILE__, __LINE__, __func__, "option '%s' %s",
                     key, e ? "read with the wrong type" : "does not exist");
    return NULL;
  }
  return e;
}

int susp_options_get_bool(const susp_options *o, const char *key) {
  const opt_entry *e = opt_get(o, key, SUSP_OPT_BOOL);
  return e ? e->bval : 0;
}
long susp_options_get_int(const susp_options *o, const char *key) {
  const opt_entry *e = opt_get(o, key, SUSP_OPT_INT);
  return e ? e->ival : 0;
}
double susp_options_get_real(const susp_options *o, const char *key) {
  const opt_entry *e = opt_get(o, key, SUSP_OPT_REAL);
  return e ? e->rval : 0.0;
}
const char *susp_options_get_string(const susp_options *o, const char *key) {
  const opt_entry *e = opt_get(o, key, SUSP_OPT_STRING);
  return e && e->text ? e->text : "";
}
int susp_options_get_choice(const susp_options *o, const char *key) {
  const opt_entry *e = opt_get(o, key, SUSP_OPT_CHOICE);
  return e ? e->choice : 0;
}
int susp_options_get_reals(const susp_options *o, const char *key, const double **values) {
  const opt_entry *e = opt_get(o, key, SUSP_OPT_REALS);
  *values = e ? e->reals : NULL;
  return e && e->text ? e->nreals : 0;
}

int susp_options_list_has(const susp_options *o, const char *key, const char *word) {
  const opt_entry *e = opt_get(o, key, SUSP_OPT_LIST);
  if (!e || !e->text) return 0;
  const char *s = e->text;
  while (*s) {
    const char *comma = strchr(s, ',');
    size_t len = comma ? (size_t)(comma - s) : strlen(s);
    char w[64];
    trim_copy(w, sizeof w, s, len);
    if (strcmp(w, word) == 0) return 1;
    if (!comma) break;
    s = comma + 1;
  }
  return 0;
}

int susp_options_is_set(const susp_options *o, const char *key) {
  const opt_entry *e = opt_find(o, key);
  return e && e->source != OPT_SRC_DEFAULT;
}

const char *susp_options_source(const susp_options *o, const char *key, char *buf, int len) {
  const opt_entry *e = opt_find(o, key);
  if (!e || e->source == OPT_SRC_DEFAULT)
    snprintf(buf, (size_t)len, "default");
  else if (e->source == OPT_SRC_OVERRIDE)
    snprintf(buf, (size_t)len, "--set");
  else
    snprintf(buf, (size_t)len, "%s:%d", e->file, e->line);
  return buf;
}

int susp_options_error(const susp_options *o, const char *key, const char *fmt, ...) {
  char src[300], msg[1024];
  susp_options_source(o, key, src, sizeof src);
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return susp_error_raise(o->ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__, "%s: key '%s': %s",
                          src, key, msg);
}

/* ---- printing -------------------------------------------------------------------------- */

char *susp_options_resolved_text(const susp_options *o) {
  size_t cap = 4096, len = 0;
  char *buf = NULL;
  if (susp_calloc(o->ctx, cap, 1, &buf)) return NULL;
  buf[0] = '\0';
  char section[64] = "";
  for (int i = 0; i < o->n; i++) {
    const opt_entry *e = &o->entries[i];
    const char *key = e->def->key, *dot = strchr(key, '.');
    size_t slen = dot ? (size_t)(dot - key) : 0;
    char line[1600], src[300];
    int w = 0;
    if (slen && (strlen(section) != slen || strncmp(section, key, slen) != 0)) {
      snprintf(section, sizeof section, "%.*s", (int)slen, key);
      w = snprintf(line, sizeof line, "\n[%s]\n", section);
    }
    susp_options_source(o, key, src, sizeof src);
    snprintf(line + w, sizeof line - (size_t)w, "%s = %s ; %s\n", dot ? dot + 1 : key,
             e->text ? e->text : "", src);
    size_t l = strlen(line);
    if (len + l + 1 > cap) {
      cap = 2 * (len + l + 1);
      if (susp_realloc(o->ctx, cap, 1, &buf)) {
        free(buf);
        return NULL;
      }
    }
    memcpy(buf + len, line, l + 1);
    len += l;
  }
  return buf;
}

void susp_options_print_help(const susp_options *o, const char *prefix, FILE *f) {
  size_t pl = prefix ? strlen(prefix) : 0;
  for (int i = 0; i < o->n; i++) {
    const susp_opt_def *d = o->entries[i].def;
    if (pl && strncmp(d->key, prefix, pl) != 0) continue;
    fprintf(f, "%-28s %-7s default: %s", d->key, opt_type_name(d->type),
            d->default_value ? (d->default_value[0] ? d->default_value : "\"\"") : "(none)");
    if (d->type == SUSP_OPT_INT || d->type == SUSP_OPT_REAL || d->type == SUSP_OPT_REALS)
      fprintf(f, "  range: [%g, %g]", d->min, d->max);
    if (d->type == SUSP_OPT_REALS && d->count > 0) fprintf(f, "  count: %d", d->count);
    if (d->type == SUSP_OPT_CHOICE || d->type == SUSP_OPT_LIST)
      fprintf(f, "  one of: %s", d->choices);
    fprintf(f, "\n    %s\n", d->help);
  }
}
