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

/* THE list of error codes: X(enum suffix, value, short name, exit code, meaning). The enum,
 * susp_error_name, susp_error_exit_code and docs/conventions.md's table follow it. Exit codes:
 * 1 anything else, 2 bad input found before any work starts, 3 failure while running (after
 * saving the last good state). */
#define SUSP_ERROR_LIST(X)                                                                         \
  X(OK, 0, "ok", 0, "success")                                                                     \
  X(ERR_SYSTEM, 10, "system", 1, "I/O, file system, a library call that failed")                   \
  X(ERR_MEMORY, 11, "memory", 1, "allocation failed")                                              \
  X(ERR_INTERNAL, 12, "internal", 1, "a bug: an invariant that should hold does not")              \
  X(ERR_INPUT, 20, "input", 2, "bad input, found before any work starts")                          \
  X(ERR_NOT_CONVERGED, 30, "not-converged", 3, "an iterative solver did not converge")             \
  X(ERR_OVERLAP, 31, "overlap", 3, "particles overlap / a particle crossed a wall")                \
  X(ERR_NONFINITE, 32, "non-finite", 3, "a NaN or Inf appeared")                                   \
  X(ERR_STEP, 33, "step-too-large", 3, "the time step is too large for the contact stiffness")

typedef enum susp_error_code {
#define SUSP_ERROR_ENUM_(id, value, name, exit_code, meaning) SUSP_##id = value,
  SUSP_ERROR_LIST(SUSP_ERROR_ENUM_)
#undef SUSP_ERROR_ENUM_
} susp_error_code;

/* Exit code of the program for an error code: 0, 1, 2 or 3 (see docs/conventions.md). */
int susp_error_exit_code(int code);

/* Short name of an error code ("input", "overlap", ...), and its meaning. */
const char *susp_error_name(int code);
const char *susp_error_meaning(int code);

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
