/* Progress reporting for long runs: a live line on a terminal, periodic log lines otherwise. */
#ifndef SUSP_APP_PROGRESS_H
#define SUSP_APP_PROGRESS_H

#include "context.h"

typedef struct susp_progress {
  const susp_ctx *ctx;
  int tty; /* stderr is a terminal */
  long first_step, total_steps;
  double started, last_print, interval; /* seconds */
  long accepted, rejected;              /* sub-steps of the step controller (caller sets) */
} susp_progress;

void susp_progress_begin(susp_progress *p, const susp_ctx *ctx, long first_step, long total_steps,
                         double interval);
/* Report step `step` at simulated time t (prints when due). */
void susp_progress_update(susp_progress *p, long step, double t);
void susp_progress_end(susp_progress *p, long step, double t);

#endif
