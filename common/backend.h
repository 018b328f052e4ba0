/* The backend interface: how the shared layer asks a solver for particle velocities.
 *
 * A backend is a static const table of functions plus a `void *data` it owns. The scene is
 * checked against the backend (`check`) before any work starts, so an impossible request is
 * an input error naming the alternative. Lifecycle: check -> setup -> mobility (many) ->
 * destroy(&data).
 */
#ifndef SUSP_BACKEND_H
#define SUSP_BACKEND_H

#include "options.h"
#include "output.h"
#include "scene.h"

/* Particle configuration handed to a mobility solve (borrowed pointers). */
typedef struct susp_state {
  int n;
  double time;
  const double *pos;    /* [n][3] */
  const double *quat;   /* [n][4] */
  const double *radius; /* [n] */
} susp_state;

/* Non-hydrodynamic forces and torques on the particles (external + contact), which the
 * particles pass on to the fluid (borrowed). */
typedef struct susp_loads {
  const double *force;  /* [n][3] total non-hydrodynamic force on each particle */
  const double *torque; /* [n][3] total non-hydrodynamic torque, or NULL when rotation is off */
} susp_loads;

typedef enum susp_solver_reason {
  SUSP_SOLVER_CONVERGED = 0,
  SUSP_SOLVER_MAX_ITERATIONS = 1,
  SUSP_SOLVER_BREAKDOWN = 2,
  SUSP_SOLVER_DIVERGED = 3,
  SUSP_SOLVER_NOT_RUN = 4 /* no iterative solve was needed */
} susp_solver_reason;

typedef struct susp_solver_stats {
  susp_solver_reason reason;
  int iterations;        /* iterations of the last solve */
  double residual;       /* final relative residual */
  long total_iterations; /* accumulated over the run */
  long solves;
} susp_solver_stats;

/* Output of a mobility solve (arrays owned by the caller, sized n). */
typedef struct susp_motion {
  double *vel;       /* [n][3] translational velocity, background flow included */
  double *omega;     /* [n][3] angular velocity (zero when rotation is not simulated) */
  double *stresslet; /* [n][5] (S11, S12, S13, S22, S23) or NULL when not asked for */
  susp_solver_stats stats;
} susp_motion;

typedef struct susp_backend_ops {
  const char *name;
  const char *description;    /* one line for `susp version` / `susp check` */
  unsigned supported_effects; /* bit set of SUSP_EFFECT_* */
  /* Input checks beyond the effects (domain kind, particle shapes, options): SUSP_ERR_INPUT. */
  int (*check)(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts);
  int (*setup)(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts, void **data);
  int (*mobility)(void *data, const susp_state *state, const susp_loads *loads, susp_motion *out);
  /* Optional (NULL if none): write the fluid velocity (and other fields) of the last mobility
   * solve, decimated by `stride` grid points, with susp_output_fields_write. Called at output
   * frames when output.fields is on. */
  int (*write_fields)(void *data, susp_output *out, long long step, double time, int stride);
  /* Optional warm-start state saved in checkpoints (NULL if none): n counts doubles. */
  int (*warm_start_get)(void *data, int *n, const double **values);
  int (*warm_start_set)(void *data, int n, const double *values);
  void (*destroy)(void **data);
} susp_backend_ops;

/* The free-draining backend of the shared layer (no hydrodynamic interactions):
 * V = F / (6 pi mu a) + u_inf(Y), Omega = T / (8 pi mu a^3) + (1/2) curl u_inf(Y). */
const susp_backend_ops *susp_backend_self(void);

/* Check the scene's effects against a backend (SUSP_ERR_INPUT naming what is unsupported),
 * then the backend's own check. */
int susp_backend_check(susp_ctx *ctx, const susp_backend_ops *ops, const susp_scene *scene,
                       const susp_options *opts);

#endif
