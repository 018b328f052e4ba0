/* Internal layout of the context; included only by common/ sources. */
#ifndef SUSP_CONTEXT_IMPL_H
#define SUSP_CONTEXT_IMPL_H

#include "context.h"

enum { SUSP_MAX_TRACE = 32 };

typedef struct susp_error_state {
  int code;
  char message[2048];
  char hint[1024];
  int ntrace;
  char trace[SUSP_MAX_TRACE][256];
} susp_error_state;

typedef struct susp_timer {
  char phase[48];
  double seconds;
  double cpu_seconds; /* process CPU time (all threads) over the same start/stop pairs */
  double started;     /* < 0 when not running */
  double cpu_started;
  long count;
  int depth; /* starts not yet stopped: a phase nested in itself is timed once, outermost */
} susp_timer;

struct susp_ctx {
  MPI_Comm comm;
  int rank, size;
  susp_log_level log_level;
  susp_error_state err;
  int ntimers;
  susp_timer timers[SUSP_MAX_TIMERS];
};

#endif
