#include "error.h"
#include "context_impl.h"

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int susp_error_exit_code(int code) {
  switch (code) {
#define SUSP_ERROR_EXIT_(id, value, name, exit_code, meaning)                                      \
  case SUSP_##id:                                                                                  \
    return exit_code;
    SUSP_ERROR_LIST(SUSP_ERROR_EXIT_)
#undef SUSP_ERROR_EXIT_
  }
  return code >= 30 && code < 40 ? 3 : 1; /* a code outside the list: by its decade */
}

const char *susp_error_name(int code) {
  switch (code) {
#define SUSP_ERROR_NAME_(id, value, name, exit_code, meaning)                                      \
  case SUSP_##id:                                                                                  \
    return name;
    SUSP_ERROR_LIST(SUSP_ERROR_NAME_)
#undef SUSP_ERROR_NAME_
  }
  return "unknown";
}

const char *susp_error_meaning(int code) {
  switch (code) {
#define SUSP_ERROR_MEANING_(id, value, name, exit_code, meaning)                                   \
  case SUSP_##id:                                                                                  \
    return meaning;
    SUSP_ERROR_LIST(SUSP_ERROR_MEANING_)
#undef SUSP_ERROR_MEANING_
  }
  return "unknown error";
}

static void error_push_trace(susp_ctx *ctx, const char *file, int line, const char *func,
                             const char *what) {
  susp_error_state *e = &ctx->err;
  if (e->ntrace >= SUSP_MAX_TRACE) return;
  const char *base = strrchr(file, '/');
  snprintf(e->trace[e->ntrace++], sizeof e->trace[0], "%s:%d in %s(): %s", base ? base + 1 : file,
           line, func, what);
}

int susp_error_raise(susp_ctx *ctx, int code, const char *file, int line, const char *func,
                     const char *fmt, ...) {
  if (!ctx) return code;
  susp_error_state *e = &ctx->err;
  e->code = code;
  e->ntrace = 0;
  e->hint[0] = '\0';
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(e->message, sizeof e->message, fmt, ap);
  va_end(ap);
  error_push_trace(ctx, file, line, func, "raised here");
  return code;
}

int susp_error_trace(susp_ctx *ctx, int code, const char *file, int line, const char *func,
                     const char *expr) {
  if (!ctx) return code;
  if (ctx->err.code == SUSP_OK) { /* a code returned without a message: still say something */
    ctx->err.code = code;
    snprintf(ctx->err.message, sizeof ctx->err.message, "%s failed (%s)", expr,
             susp_error_name(code));
  }
  error_push_trace(ctx, file, line, func, expr);
  return code;
}

void susp_error_hint(susp_ctx *ctx, const char *fmt, ...) {
  if (!ctx) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(ctx->err.hint, sizeof ctx->err.hint, fmt, ap);
  va_end(ap);
}

int susp_error_code_get(const susp_ctx *ctx) {
  return ctx ? ctx->err.code : SUSP_OK;
}
const char *susp_error_message(const susp_ctx *ctx) {
  return ctx ? ctx->err.message : "";
}
const char *susp_error_hint_get(const susp_ctx *ctx) {
  return ctx ? ctx->err.hint : "";
}

void susp_error_print(const susp_ctx *ctx) {
  if (!ctx || ctx->err.code == SUSP_OK) return;
  const susp_error_state *e = &ctx->err;
  fprintf(stderr, "susp: error (%s): %s\n", susp_error_name(e->code), e->message);
  if (e->hint[0]) fprintf(stderr, "susp: hint: %s\n", e->hint);
  if (ctx->log_level >= SUSP_LOG_DEBUG || e->code == SUSP_ERR_INTERNAL ||
      e->code == SUSP_ERR_SYSTEM) {
    for (int i = 0; i < e->ntrace; i++)
      fprintf(stderr, "  at %s\n", e->trace[i]);
  }
}

void susp_error_clear(susp_ctx *ctx) {
  if (!ctx) return;
  memset(&ctx->err, 0, sizeof ctx->err);
}

int susp_calloc(susp_ctx *ctx, size_t n, size_t size, void *ptr) {
  void **p = (void **)ptr;
  *p = NULL;
  if (n == 0) return SUSP_OK;
  *p = calloc(n, size);
  SUSP_CHECK(ctx, *p != NULL, SUSP_ERR_MEMORY, "out of memory allocating %zu x %zu bytes", n, size);
  return SUSP_OK;
}

int susp_realloc(susp_ctx *ctx, size_t n, size_t size, void *ptr) {
  void **p = (void **)ptr;
  if (n == 0) {
    susp_free(ptr);
    return SUSP_OK;
  }
  SUSP_CHECK(ctx, size == 0 || n <= SIZE_MAX / size, SUSP_ERR_MEMORY,
             "allocation of %zu x %zu bytes overflows", n, size);
  void *q = realloc(*p, n * size);
  SUSP_CHECK(ctx, q != NULL, SUSP_ERR_MEMORY, "out of memory allocating %zu x %zu bytes", n, size);
  *p = q;
  return SUSP_OK;
}

int susp_strdup(susp_ctx *ctx, const char *s, char **out) {
  *out = NULL;
  const size_t len = strlen(s) + 1;
  SUSP_CALL(ctx, susp_calloc(ctx, len, 1, out));
  memcpy(*out, s, len);
  return SUSP_OK;
}

void susp_free(void *ptr) {
  void **p = (void **)ptr;
  if (!p) return;
  free(*p);
  *p = NULL;
}
