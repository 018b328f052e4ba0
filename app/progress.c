#include "progress.h"

#include <stdio.h>
#include <unistd.h>

void susp_progress_begin(susp_progress *p, const susp_ctx *ctx, long first_step, long total_steps,
                         double interval) {
  p->ctx = ctx;
  p->tty = isatty(fileno(stderr));
  p->first_step = first_step;
  p->total_steps = total_steps;
  p->started = p->last_print = susp_wtime();
  p->interval = p->tty ? 0.5 : interval;
  p->accepted = p->rejected = 0;
}

static void progress_print(susp_progress *p, long step, double t, int final) {
  const double now = susp_wtime(), elapsed = now - p->started;
  const long done = step - p->first_step;
  const double rate = elapsed > 0 ? (double)done / elapsed : 0.0;
  const double left = rate > 0 ? (double)(p->total_steps - step) / rate : 0.0;
  if (susp_ctx_rank(p->ctx) != 0) return;
  fprintf(stderr,
          "%sstep %ld/%ld  t = %.6g  %.3g steps/s  %s %.0f s  (%ld accepted, %ld rejected)%s",
          p->tty ? "\r" : "susp: ", step, p->total_steps, t, rate, final ? "elapsed" : "ETA",
          final ? elapsed : left, p->accepted, p->rejected, p->tty && !final ? "   " : "\n");
  fflush(stderr);
  p->last_print = now;
}

void susp_progress_update(susp_progress *p, long step, double t) {
  if (p->interval <= 0.0 && !p->tty) return;
  if (susp_wtime() - p->last_print >= p->interval) progress_print(p, step, t, 0);
}

void susp_progress_end(susp_progress *p, long step, double t) {
  progress_print(p, step, t, 1);
}
