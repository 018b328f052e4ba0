/* susp run CASE [--set key=value ...] [--out DIR] [--restart CHECKPOINT] */
#include <stdio.h>
#include <string.h>

#include "commands.h"
#include "integrate.h"
#include "progress.h"
#include "run_io.h"

typedef struct run_objects {
  susp_options *opts;
  susp_scene *scene;
  const susp_backend_ops *ops; /* the registry row's, chosen by susp_app_load */
  susp_backend *backend;       /* set up through the front end (backend.h) */
  susp_integrator *integ;
  susp_run_io *io;
} run_objects;

static void run_cleanup(run_objects *r) {
  susp_run_io_destroy(&r->io);
  susp_integrator_destroy(&r->integ);
  susp_backend_destroy(&r->backend);
  susp_scene_destroy(&r->scene);
  susp_options_destroy(&r->opts);
}

/* The time loop. Each step: velocities at the current state, an output of that state if due
 * (configuration and velocities together), the step, a checkpoint if due (written before the
 * next evaluation, so a continuation repeats exactly what the uninterrupted run does). */
static int run_loop(susp_ctx *ctx, run_objects *r) {
  const susp_scene_time *T = &r->scene->time;
  const susp_integrator_state *st = susp_integrator_get_state(r->integ);
  const long first = st->step;
  susp_progress prog;
  susp_progress_begin(&prog, ctx, first, T->steps, T->progress_seconds);
  while (st->step < T->steps) {
    /* timer "step": the whole iteration (velocities, output, the step, checkpoint), so every
     * phase timed inside (mobility, output, ...) is part of it; the integrator's own "step"
     * timer nests inside and is not counted twice (common/context.h) */
    susp_timer_start(ctx, "step");
    int rc = susp_integrator_evaluate(r->integ);
    if (!rc && (st->step == first || (T->output_every > 0 && st->step % T->output_every == 0)))
      rc = susp_run_io_output(r->io, r->integ);
    if (!rc) rc = susp_integrator_step(r->integ);
    if (!rc && st->step < T->steps && T->checkpoint_every > 0 &&
        st->step % T->checkpoint_every == 0)
      rc = susp_run_io_checkpoint(r->io, r->integ);
    susp_timer_stop(ctx, "step");
    SUSP_CALL(ctx, rc);
    prog.accepted = st->accepted;
    prog.rejected = st->rejected;
    susp_progress_update(&prog, st->step, susp_integrator_time(r->integ));
  }
  SUSP_CALL(ctx, susp_run_io_checkpoint(r->io, r->integ));
  susp_timer_start(ctx, "step"); /* the closing evaluation and frame count as one more */
  int rc = susp_integrator_evaluate(r->integ);
  if (!rc) rc = susp_run_io_output(r->io, r->integ);
  susp_timer_stop(ctx, "step");
  SUSP_CALL(ctx, rc);
  prog.accepted = st->accepted;
  prog.rejected = st->rejected;
  susp_progress_end(&prog, st->step, susp_integrator_time(r->integ));
  return SUSP_OK;
}

static int run_setup(susp_ctx *ctx, const susp_app_args *args, run_objects *r) {
  SUSP_CALL(ctx, susp_app_load(ctx, args, &r->opts, &r->scene, &r->ops));
  if (args->restart) { /* a continuation writes beside, never over, the run it continues */
    long step = 0;
    SUSP_CALL(ctx, susp_run_io_checkpoint_step(ctx, args->restart, &step));
    char dir[sizeof r->scene->out_dir];
    snprintf(dir, sizeof dir, "%s", r->scene->out_dir);
    snprintf(r->scene->out_dir, sizeof r->scene->out_dir, "%.480s/restart-%ld", dir, step);
  }
  SUSP_CALL(ctx, susp_app_make_dir(ctx, r->scene->out_dir));
  susp_timer_start(ctx, "setup");
  SUSP_CALL(ctx, susp_backend_setup(ctx, r->ops, r->scene, r->opts, &r->backend));
  SUSP_CALL(ctx, susp_integrator_create(ctx, r->scene, r->backend, &r->integ));
  SUSP_CALL(ctx, susp_run_io_create(ctx, r->opts, r->scene, r->backend, &r->io));
  if (args->restart) SUSP_CALL(ctx, susp_run_io_restart(r->io, args->restart, r->integ));
  susp_timer_stop(ctx, "setup");
  return SUSP_OK;
}

int susp_cmd_run(susp_ctx *ctx, int argc, char **argv) {
  susp_app_args args;
  if (susp_app_parse_args(ctx, argc, argv, 1, &args)) return susp_app_fail(ctx);
  run_objects r = {0};
  if (run_setup(ctx, &args, &r)) {
    const int code = susp_app_fail(ctx);
    run_cleanup(&r);
    return code;
  }
  if (susp_ctx_rank(ctx) == 0) susp_scene_print(r.scene, stderr);
  const susp_integrator_state *st = susp_integrator_get_state(r.integ);
  int rc = run_loop(ctx, &r);
  int exit_code = 0;
  if (rc) {
    /* The integrator holds the last accepted state: verify it (the state a run starts from was
     * never accepted by a step), save it and say how to continue. */
    exit_code = susp_app_fail(ctx);
    if (exit_code == 3) {
      susp_error_clear(ctx);
      if (susp_integrator_verify(r.integ, st) != SUSP_OK) {
        if (susp_ctx_rank(ctx) == 0)
          fprintf(stderr, "susp: the state at step %ld is not clean: no checkpoint written\n",
                  st->step);
        susp_app_fail(ctx);
      } else if (susp_run_io_checkpoint(r.io, r.integ) == SUSP_OK && susp_ctx_rank(ctx) == 0)
        fprintf(stderr,
                "susp: the last good state (step %ld) is saved in %s\n"
                "susp: after changing the case as suggested, continue with:\n"
                "  susp run %s --restart %s\n",
                st->step, susp_run_io_checkpoint_path(r.io), args.case_path,
                susp_run_io_checkpoint_path(r.io));
      else
        susp_app_fail(ctx);
    }
    susp_run_io_finish(r.io, r.integ, exit_code);
  } else {
    rc = susp_run_io_finish(r.io, r.integ, 0);
    if (rc) exit_code = susp_app_fail(ctx);
    if (!rc) susp_timer_print(ctx, stderr); /* collective */
  }
  run_cleanup(&r);
  return exit_code;
}
