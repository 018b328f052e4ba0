/* susp context: owns the MPI communicator, the logger, the error state and the timers.
 * Every object is created from a context; there are no globals.
 *
 * Lifecycle: susp_ctx_create (after MPI_Init) -> use -> susp_ctx_destroy (before MPI_Finalize).
 */
#ifndef SUSP_CONTEXT_H
#define SUSP_CONTEXT_H

#include <mpi.h>
#include <stdio.h>

#include "error.h"

typedef enum susp_log_level {
  SUSP_LOG_QUIET = 0, /* errors only */
  SUSP_LOG_WARN = 1,
  SUSP_LOG_INFO = 2,
  SUSP_LOG_DEBUG = 3
} susp_log_level;

/* Create a context on communicator comm (duplicated; the caller keeps its own). */
int susp_ctx_create(MPI_Comm comm, susp_ctx **ctx);
/* Destroy a context; accepts NULL and sets *ctx to NULL. */
void susp_ctx_destroy(susp_ctx **ctx);

MPI_Comm susp_ctx_comm(const susp_ctx *ctx);
int susp_ctx_rank(const susp_ctx *ctx);
int susp_ctx_size(const susp_ctx *ctx);

void susp_ctx_set_log_level(susp_ctx *ctx, susp_log_level level);
susp_log_level susp_ctx_log_level(const susp_ctx *ctx);

/* Log a line (rank 0 only, to stderr so stdout stays machine-readable). */
void susp_log_info(const susp_ctx *ctx, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void susp_log_warn(const susp_ctx *ctx, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void susp_log_debug(const susp_ctx *ctx, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* ---- timers: one per named phase ("spread", "contact", ...), accumulated and counted ---- */
enum { SUSP_MAX_TIMERS = 64 };

/* Start / stop the timer of a phase (created on first use). Nested phases are allowed; a
 * phase started again before its stop nests (only the outermost pair is timed and counted). */
void susp_timer_start(susp_ctx *ctx, const char *phase);
void susp_timer_stop(susp_ctx *ctx, const char *phase);

typedef struct susp_timer_entry {
  const char *phase;
  double seconds;     /* accumulated wall time on this rank */
  long count;         /* number of start/stop pairs */
  double cpu_seconds; /* accumulated CPU time of this rank's process (all its threads) */
} susp_timer_entry;

/* Number of timers and the i-th one (in order of first use). */
int susp_timer_count(const susp_ctx *ctx);
susp_timer_entry susp_timer_get(const susp_ctx *ctx, int i);
/* Reset all timers to zero. */
void susp_timer_reset(susp_ctx *ctx);
/* Print the breakdown table (max over ranks) to f on rank 0. Collective. */
void susp_timer_print(const susp_ctx *ctx, FILE *f);

/* Wall clock in seconds (MPI_Wtime). */
double susp_wtime(void);
/* CPU time of this process in seconds, all its threads (CLOCK_PROCESS_CPUTIME_ID): unlike the
 * wall clock it does not grow while the process waits for a core on a shared machine. */
double susp_cpu_time(void);
/* Memory available on this node in bytes: MemAvailable from /proc/meminfo, else the free
 * physical pages (sysconf); 0 if neither is known. */
double susp_mem_available(void);

#endif
