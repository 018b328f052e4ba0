#include "context_impl.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

int susp_ctx_create(MPI_Comm comm, susp_ctx **ctx) {
  *ctx = NULL;
  susp_ctx *c = NULL;
  if (susp_calloc(NULL, 1, sizeof *c, &c)) return SUSP_ERR_MEMORY;
  if (MPI_Comm_dup(comm, &c->comm) != MPI_SUCCESS) {
    susp_free(&c);
    return SUSP_ERR_SYSTEM;
  }
  /* MPI's default handler aborts the job on any error; returning the code instead lets the
   * SUSP_CALL_MPI checks report it (exit 1 with the failing call). Communicators derived from
   * this one (FFTW's, HDF5's duplicates) inherit the handler. */
  if (MPI_Comm_set_errhandler(c->comm, MPI_ERRORS_RETURN) != MPI_SUCCESS) {
    MPI_Comm_free(&c->comm);
    susp_free(&c);
    return SUSP_ERR_SYSTEM;
  }
  *ctx = c;
  MPI_Comm_rank(c->comm, &c->rank);
  MPI_Comm_size(c->comm, &c->size);
  c->log_level = SUSP_LOG_INFO;
  return SUSP_OK;
}

void susp_ctx_destroy(susp_ctx **ctx) {
  if (!ctx || !*ctx) return;
  MPI_Comm_free(&(*ctx)->comm);
  susp_free(ctx);
}

MPI_Comm susp_ctx_comm(const susp_ctx *ctx) {
  return ctx->comm;
}
int susp_ctx_rank(const susp_ctx *ctx) {
  return ctx->rank;
}
int susp_ctx_size(const susp_ctx *ctx) {
  return ctx->size;
}
void susp_ctx_set_log_level(susp_ctx *ctx, susp_log_level level) {
  ctx->log_level = level;
}
susp_log_level susp_ctx_log_level(const susp_ctx *ctx) {
  return ctx->log_level;
}

static void log_line(const susp_ctx *ctx, susp_log_level level, const char *tag, const char *fmt,
                     va_list ap) {
  if (!ctx || ctx->rank != 0 || ctx->log_level < level) return;
  fprintf(stderr, "susp: %s", tag);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
}

void susp_log_info(const susp_ctx *ctx, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  log_line(ctx, SUSP_LOG_INFO, "", fmt, ap);
  va_end(ap);
}

void susp_log_warn(const susp_ctx *ctx, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  log_line(ctx, SUSP_LOG_WARN, "warning: ", fmt, ap);
  va_end(ap);
}

void susp_log_debug(const susp_ctx *ctx, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  log_line(ctx, SUSP_LOG_DEBUG, "debug: ", fmt, ap);
  va_end(ap);
}

double susp_wtime(void) {
  return MPI_Wtime();
}

double susp_cpu_time(void) {
  struct timespec ts;
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0) return 0.0;
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double susp_mem_available(void) {
  FILE *f = fopen("/proc/meminfo", "r");
  char line[256];
  double kb = 0.0;
  while (f && fgets(line, sizeof line, f))
    if (sscanf(line, "MemAvailable: %lf kB", &kb) == 1) break;
  if (f) fclose(f);
  if (kb > 0.0) return kb * 1024.0;
  const long pages = sysconf(_SC_AVPHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  return pages > 0 && size > 0 ? (double)pages * (double)size : 0.0;
}

static susp_timer *timer_find(susp_ctx *ctx, const char *phase) {
  for (int i = 0; i < ctx->ntimers; i++)
    if (strcmp(ctx->timers[i].phase, phase) == 0) return &ctx->timers[i];
  if (ctx->ntimers == SUSP_MAX_TIMERS) return NULL;
  susp_timer *t = &ctx->timers[ctx->ntimers++];
  snprintf(t->phase, sizeof t->phase, "%s", phase);
  t->started = -1.0;
  t->depth = 0;
  return t;
}

/* A phase started again while running (e.g. "step" around the time loop's body and inside the
 * integrator's step) nests: only the outermost start/stop pair is timed and counted. */
void susp_timer_start(susp_ctx *ctx, const char *phase) {
  susp_timer *t = timer_find(ctx, phase);
  if (t && t->depth++ == 0) {
    t->started = MPI_Wtime();
    t->cpu_started = susp_cpu_time();
  }
}

void susp_timer_stop(susp_ctx *ctx, const char *phase) {
  susp_timer *t = timer_find(ctx, phase);
  if (!t || t->depth == 0) return;
  if (--t->depth > 0 || t->started < 0) return;
  t->seconds += MPI_Wtime() - t->started;
  t->cpu_seconds += susp_cpu_time() - t->cpu_started;
  t->started = -1.0;
  t->count++;
}

int susp_timer_count(const susp_ctx *ctx) {
  return ctx->ntimers;
}

susp_timer_entry susp_timer_get(const susp_ctx *ctx, int i) {
  susp_timer_entry e = {.phase = ctx->timers[i].phase,
                        .seconds = ctx->timers[i].seconds,
                        .count = ctx->timers[i].count,
                        .cpu_seconds = ctx->timers[i].cpu_seconds};
  return e;
}

void susp_timer_reset(susp_ctx *ctx) {
  for (int i = 0; i < ctx->ntimers; i++) {
    ctx->timers[i].seconds = 0.0;
    ctx->timers[i].cpu_seconds = 0.0;
    ctx->timers[i].count = 0;
    ctx->timers[i].started = -1.0;
    ctx->timers[i].depth = 0;
  }
}

void susp_timer_print(const susp_ctx *ctx, FILE *f) {
  int n = ctx->ntimers;
  double local[SUSP_MAX_TIMERS] = {0}, global[SUSP_MAX_TIMERS] = {0};
  for (int i = 0; i < n; i++)
    local[i] = ctx->timers[i].seconds;
  /* All ranks register the same phases in the same order (replicated control flow). */
  MPI_Reduce(local, global, n, MPI_DOUBLE, MPI_MAX, 0, ctx->comm);
  if (ctx->rank != 0) return;
  fprintf(f, "%-28s %12s %10s\n", "phase", "seconds(max)", "count");
  for (int i = 0; i < n; i++)
    fprintf(f, "%-28s %12.4f %10ld\n", ctx->timers[i].phase, global[i], ctx->timers[i].count);
}
