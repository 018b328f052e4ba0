/* The timers' CPU seconds (common/context.c, susp_cpu_time): a CPU-bound phase accumulates at
 * least the CPU time it burnt and no more than its wall time (one computing thread), a sleeping
 * phase accumulates wall time but almost no CPU time, a reset zeroes both. */
#include "susp_test.h"

#include <math.h>
#include <string.h>
#include <time.h>

/* The entry of phase name (fails the test when there is none). */
static susp_timer_entry entry(const susp_ctx *ctx, const char *name) {
  for (int i = 0; i < susp_timer_count(ctx); i++) {
    const susp_timer_entry e = susp_timer_get(ctx, i);
    if (strcmp(e.phase, name) == 0) return e;
  }
  fail_msg("no timer %s", name);
  return (susp_timer_entry){.phase = NULL};
}

/* Spin until this process has used `sec` more CPU seconds; returns a value the compiler must
 * keep. */
static double burn(double sec) {
  const double c0 = susp_cpu_time();
  double x = 0.0;
  while (susp_cpu_time() - c0 < sec)
    for (int k = 0; k < 1000; k++)
      x += sin(x + k);
  return x;
}

static void test_busy_and_sleep(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_timer_start(ctx, "busy");
  susp_timer_start(ctx, "busy"); /* nested: timed once, outermost */
  const double x = burn(0.05);
  susp_timer_stop(ctx, "busy");
  susp_timer_stop(ctx, "busy");
  assert_true(isfinite(x));
  const susp_timer_entry b = entry(ctx, "busy");
  assert_int_equal(b.count, 1);
  /* the loop ran until 0.05 s of CPU time had passed inside the timed interval */
  assert_true(b.cpu_seconds >= 0.05);
  /* one computing thread cannot use more CPU time than wall time; 5 % + 10 ms for the idle MPI
     threads and the clocks' granularity */
  if (!(b.cpu_seconds <= 1.05 * b.seconds + 0.01))
    fail_msg("busy: CPU %.4f s against wall %.4f s", b.cpu_seconds, b.seconds);

  susp_timer_start(ctx, "sleep");
  const struct timespec ts = {.tv_sec = 0, .tv_nsec = 100000000};
  nanosleep(&ts, NULL);
  susp_timer_stop(ctx, "sleep");
  const susp_timer_entry s = entry(ctx, "sleep");
  assert_true(s.seconds >= 0.099);
  /* a sleeping process is not scheduled: its CPU time is the two clock reads and the sleep's
     system calls, far below 20 ms (a fifth of the sleep) */
  if (!(s.cpu_seconds >= 0.0 && s.cpu_seconds < 0.02))
    fail_msg("sleep: CPU %.4f s over a 0.1 s sleep (wall %.4f s)", s.cpu_seconds, s.seconds);

  print_message("busy: CPU %.4f s, wall %.4f s; sleep: CPU %.5f s, wall %.4f s\n", b.cpu_seconds,
                b.seconds, s.cpu_seconds, s.seconds);
  susp_timer_reset(ctx);
  const susp_timer_entry r = entry(ctx, "busy");
  assert_true(r.cpu_seconds == 0.0 && r.seconds == 0.0 && r.count == 0);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_busy_and_sleep)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof tests / sizeof tests[0]);
}
