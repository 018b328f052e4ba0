/* susp errors: one error type (int codes), three macros.
 *
 * Every fallible function returns int: SUSP_OK (0) or a code below. The message is written
 * once, where the problem is found (SUSP_CHECK / susp_error_raise); callers propagate with
 * SUSP_CALL, which adds a traceback line. The error state lives in the context (no globals).
 */
#ifndef SUSP_ERROR_H
#define SUSP_ERROR_H

#include <stddef.h>

typedef struct susp_ctx susp_ctx;

typedef enum susp_error_code {
  SUSP_OK = 0,
  /* exit code 1: anything else */
  SUSP_ERR_SYSTEM = 10,   /* I/O, file system, a library call that failed */
  SUSP_ERR_MEMORY = 11,   /* allocation failed */
  SUSP_ERR_INTERNAL = 12, /* a bug: an invariant that should hold does not */
  /* exit code 2: bad input, found before any work starts */
  SUSP_ERR_INPUT = 20,
  /* exit code 3: failure while running (after saving the last good state) */
  SUSP_ERR_NOT_CONVERGED = 30,
  SUSP_ERR_OVERLAP = 31,   /* particles overlap / a particle crossed a wall */
  SUSP_ERR_NONFINITE = 32, /* a NaN or Inf appeared */
  SUSP_ERR_STEP = 33       /* the time step is too large for the contact stiffness */
} susp_error_code;

/* Exit code of the program for an error code: 0, 1, 2 or 3 (see docs/conventions.md). */
int susp_error_exit_code(int code);

/* Short name of an error code ("input", "overlap", ...). */
const char *susp_error_name(int code);

/* Record an error (message formatted printf-style) in ctx and return code. Use SUSP_CHECK. */
int susp_error_raise(susp_ctx *ctx, int code, const char *file, int line, const char *func,
                     const char *fmt, ...) __attribute__((format(printf, 6, 7)));

/* Add a traceback line for a propagated error and return code. Use SUSP_CALL. */
int susp_error_trace(susp_ctx *ctx, int code, const char *file, int line, const char *func,
                     const char *expr);

/* Attach a hint (what the user should change) to the current error. */
void susp_error_hint(susp_ctx *ctx, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The current error: code (0 if none), message, hint ("" if none). */
int susp_error_code_get(const susp_ctx *ctx);
const char *susp_error_message(const susp_ctx *ctx);
const char *susp_error_hint_get(const susp_ctx *ctx);

/* Print the error, its hint and its traceback to stderr. */
void susp_error_print(const susp_ctx *ctx);

/* Forget the current error (after it has been handled). */
void susp_error_clear(susp_ctx *ctx);

/* Raise `code` with a message unless `cond` holds. */
#define SUSP_CHECK(ctx, cond, code, ...)                                                           \
  do {                                                                                             \
    if (!(cond))                                                                                   \
      return susp_error_raise((ctx), (code), __FILE__, __LINE__, __func__, __VA_ARGS__);           \
  } while (0)

/* Call a fallible function; on failure add a traceback line and return its code. */
#define SUSP_CALL(ctx, expr)                                                                       \
  do {                                                                                             \
    int susp_call_rc_ = (expr);                                                                    \
    if (susp_call_rc_)                                                                             \
      return susp_error_trace((ctx), susp_call_rc_, __FILE__, __LINE__, __func__, #expr);          \
  } while (0)

/* Call an MPI function; a failure becomes SUSP_ERR_SYSTEM with MPI's message. */
#define SUSP_CALL_MPI(ctx, expr)                                                                   \
  do {                                                                                             \
    int susp_mpi_rc_ = (expr);                                                                     \
    if (susp_mpi_rc_ != 0)                                                                         \
      return susp_error_raise((ctx), SUSP_ERR_SYSTEM, __FILE__, __LINE__, __func__,                \
                              "MPI call failed (%d): %s", susp_mpi_rc_, #expr);                    \
  } while (0)

/* Allocate n elements of type-size `size` into *ptr (zeroed); SUSP_ERR_MEMORY on failure. */
int susp_calloc(susp_ctx *ctx, size_t n, size_t size, void *ptr);
/* Resize *ptr to n elements of `size` bytes, keeping the contents (the new tail is not
 * zeroed); on failure *ptr is unchanged and SUSP_ERR_MEMORY is raised. n = 0 frees. */
int susp_realloc(susp_ctx *ctx, size_t n, size_t size, void *ptr);
/* A copy of the string s into *out (free with susp_free); SUSP_ERR_MEMORY on failure. */
int susp_strdup(susp_ctx *ctx, const char *s, char **out);
/* Free *ptr and set it to NULL (ptr is a pointer to a pointer). */
void susp_free(void *ptr);

#endif
