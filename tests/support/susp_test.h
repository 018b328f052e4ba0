/* Test support: MPI set-up around cmocka groups and small numeric helpers. */
#ifndef SUSP_TEST_H
#define SUSP_TEST_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "context.h"

/* Run a cmocka group inside MPI_Init/MPI_Finalize; returns the number of failures. */
int susp_test_run(int argc, char **argv, const char *group, const struct CMUnitTest *tests,
                  size_t ntests);

#define SUSP_TEST_MAIN(tests)                                                                      \
  int main(int argc, char **argv) {                                                                \
    return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));           \
  }

/* A fresh directory /tmp/susp_<tag>_XXXXXX (path: at least 64 chars); fails the test if it
 * cannot be made. susp_test_tmpdir_remove deletes it with everything inside. */
void susp_test_tmpdir_make(char *path, size_t cap, const char *tag);
void susp_test_tmpdir_remove(const char *path);

/* Write text to the file path (replaced), failing the test if it cannot. */
void susp_test_write_text(const char *path, const char *text);

/* The environment variable name as a real number (atof), or dflt when unset or empty: the knobs
 * of the slow studies. */
double susp_test_env_real(const char *name, double dflt);

/* A context on MPI_COMM_WORLD with quiet logging; destroy with susp_ctx_destroy. */
susp_ctx *susp_test_ctx(void);

/* Assert |a - b| <= tol (absolute), with a message giving both values. */
#define assert_close(a, b, tol)                                                                    \
  do {                                                                                             \
    double a_ = (a), b_ = (b), t_ = (tol);                                                         \
    if (!(fabs(a_ - b_) <= t_))                                                                    \
      fail_msg("%s = %.17g, %s = %.17g, |diff| = %.3g > %.3g", #a, a_, #b, b_, fabs(a_ - b_), t_); \
  } while (0)

/* Assert |a - b| <= rtol * |b|. */
#define assert_rel_close(a, b, rtol)                                                               \
  do {                                                                                             \
    double a_ = (a), b_ = (b), t_ = (rtol);                                                        \
    if (!(fabs(a_ - b_) <= t_ * fabs(b_)))                                                         \
      fail_msg("%s = %.17g, %s = %.17g, rel diff = %.3g > %.3g", #a, a_, #b, b_,                   \
               fabs(a_ - b_) / fabs(b_), t_);                                                      \
  } while (0)

#endif
