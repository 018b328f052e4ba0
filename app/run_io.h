/* Outputs of `susp run`: particle snapshots and diagnostics (run.h5 + run.xdmf), checkpoints
 * (checkpoint.h5, written atomically) and summary.json. */
#ifndef SUSP_APP_RUN_IO_H
#define SUSP_APP_RUN_IO_H

#include "backend.h"
#include "integrate.h"

typedef struct susp_run_io susp_run_io;

int susp_run_io_create(susp_ctx *ctx, const susp_options *opts, const susp_scene *scene,
                       susp_backend *backend, susp_run_io **io);
void susp_run_io_destroy(susp_run_io **io);

/* Write a particle snapshot and diagnostics for the integrator's last report. */
int susp_run_io_output(susp_run_io *io, const susp_integrator *integ);
/* Save the integrator's current state (and backend warm start) atomically. */
int susp_run_io_checkpoint(susp_run_io *io, const susp_integrator *integ);
/* Load a checkpoint into the integrator (and backend). */
int susp_run_io_restart(susp_run_io *io, const char *path, susp_integrator *integ);
/* Write summary.json; exit_code is what the run will return. */
int susp_run_io_finish(susp_run_io *io, const susp_integrator *integ, int exit_code);
const char *susp_run_io_checkpoint_path(const susp_run_io *io);
/* The step a checkpoint file was written at (SUSP_ERR_INPUT if it cannot be read). */
int susp_run_io_checkpoint_step(susp_ctx *ctx, const char *path, long *step);

#endif
