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

/* Solver outcomes: X(enum suffix, value, name, meaning). The one list (enum and names). */
#define SUSP_SOLVER_REASON_LIST(X)                                                                 \
  X(CONVERGED, 0, "converged", "the iterative solve reached its tolerance")                        \
  X(MAX_ITERATIONS, 1, "max_iterations", "maximum iterations")                                     \
  X(BREAKDOWN, 2, "breakdown", "breakdown")                                                        \
  X(DIVERGED, 3, "diverged", "diverged")                                                           \
  X(NOT_RUN, 4, "not_run", "no iterative solve was needed")

typedef enum susp_solver_reason {
#define SUSP_SOLVER_REASON_ENUM_(id, value, name, meaning) SUSP_SOLVER_##id = value,
  SUSP_SOLVER_REASON_LIST(SUSP_SOLVER_REASON_ENUM_)
#undef SUSP_SOLVER_REASON_ENUM_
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
  /* [n][5] the lubrication part of stresslet (seed eq. 2.1.17), or NULL when not asked for;
   * the caller zeroes it, and a backend without lubrication leaves it so */
  double *stresslet_lub;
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
  /* Optional (NULL: spheres of the particles' radii, no box walls): the bodies' shapes and the
   * walls of the domain box for the contact layer (contact.h); the shapes stay owned by the
   * backend and valid until destroy. */
  int (*contact_geometry)(void *data, susp_contact_geometry *geo);
  /* Optional (NULL if none): the backend's own entries of summary.json, under the keys
   * "backend.<name>." (what it computed and what it cost beyond the shared timers, e.g. the GMLS
   * rebuilds and the gaps its cloud could not resolve). Called once, at the end of a run. */
  int (*summary)(void *data, susp_summary *sm);
} susp_backend_ops;

/* The free-draining backend of the shared layer (no hydrodynamic interactions):
 * V = F / (6 pi mu a) + u_inf(Y), Omega = T / (8 pi mu a^3) + (1/2) curl u_inf(Y). */
const susp_backend_ops *susp_backend_self(void);

/* ---- the registry -------------------------------------------------------------------------
 * One row per (backend, domain kind) it serves. THE list is SUSP_BACKEND_LIST in
 * common/backend_registry.c, the only place that names backends. That file is compiled into
 * its own small library, susp_registry, linked after the backend libraries (susp_common is
 * linked before them and never refers to a backend), so the row for a built backend resolves
 * its getter and a row for a backend not compiled in holds NULL and a hint. The functions in
 * this section live in that library (link susp_registry, or susp_registry_test which adds the
 * test-only toy backend). */

/* Bit of a domain kind in susp_backend_entry.domains. */
#define SUSP_DOMAIN_BIT(kind) (1u << (kind))

/* A backend's documented single-sphere mobility and accuracy, which the conformance suite
 * (tests/conformance) checks every registered, built row against. One sphere of radius 1 in a
 * fluid of viscosity 1, in a domain of `length` (kind from the row), centre at `centre`; a
 * force along `force_axis` and a torque about `torque_axis`. */
typedef struct susp_backend_doc {
  double length[3];            /* domain of the single-sphere check */
  double length_small[3];      /* domain of the small-N checks (matrix, linearity, ranks) */
  double centre[3];            /* where the sphere sits */
  int force_axis, torque_axis; /* 0, 1, 2 */
  double drag;                 /* documented 6 pi mu a V / F along force_axis */
  double rotation;             /* documented 8 pi mu a^3 Omega / T about torque_axis */
  double tol_single;           /* relative accuracy of drag and rotation */
  double tol_symmetry;         /* max |M - M^T| / max |M| of the small-N mobility matrix */
  const char *source;          /* where drag, rotation and the tolerances are documented */
  /* Case keys the checks set on top of the defaults, "key = value; key = value" (NULL: none):
   * settings for the single-sphere check, settings_small for the small-N checks (e.g. a
   * resolution or a container that a backend's documented value needs). */
  const char *settings, *settings_small;
  /* relative accuracy of the drag when it differs from tol_single (0: the same); < 0: the
   * backend's drag is known to be wrong (a documented open defect, named in source): it is
   * printed and NOT asserted, so the row does not pass the drag check */
  double tol_drag;
} susp_backend_doc;

typedef struct susp_backend_entry {
  const char *name;    /* user-facing scene.backend value: "self", "fcm", "gmls", "toy" */
  const char *variant; /* which of a backend's rows: "any", "periodic", "channel" */
  unsigned domains;    /* bit set of SUSP_DOMAIN_BIT(kind) this row serves */
  const susp_backend_ops *(*ops)(void);   /* NULL when the backend is not compiled in */
  const susp_opt_table *(*options)(void); /* the backend's option table, or NULL */
  const char *enable_hint;                /* not compiled in: how to enable it */
  int test_only;                          /* 1: exists only in the test build (toy) */
  const susp_backend_doc *doc;            /* documented accuracy (NULL: not documented yet) */
} susp_backend_entry;

/* All rows, built or not (*rows borrowed; returns the count). */
int susp_backend_registry(const susp_backend_entry **rows);

/* "auto|self|fcm|gmls|..." for the scene.backend option (static text from the list). */
const char *susp_backend_choices(void);

/* Option table of the registry itself (scene.backend, whose choices come from the list). */
const susp_opt_table *susp_backend_option_table(void);

/* Write the distinct names of the built rows ("self fcm"), space separated, into buf. */
void susp_backend_built_names(char *buf, int len);

/* Option tables of every module that is built: the shared layer's, the registry's, and each
 * built backend's (once). tables must hold cap entries; returns the count. */
int susp_backend_all_option_tables(const susp_opt_table **tables, int cap);

/* Resolve scene->backend ("auto" or a name) and the scene's domain kind to a registry row:
 * `auto` picks among the built rows and writes the reason into scene->backend_reason; a row
 * that is not compiled in or a domain the backend does not serve is SUSP_ERR_INPUT citing
 * scene.backend and the enable hint. */
int susp_backend_select(susp_ctx *ctx, const susp_options *opts, susp_scene *scene,
                        const susp_backend_entry **row);

/* ---- the front end ------------------------------------------------------------------------
 * What app/ and the integrator call; nothing else calls an ops table. Each call checks its
 * arguments, times its phase as "backend.<phase>" (backend.setup, backend.mobility,
 * backend.write_fields, backend.warm_start) and, for mobility, turns a solver outcome that is
 * not converged into SUSP_ERR_NOT_CONVERGED with the reason (exit 3 after the last good state
 * is saved). */

/* A set-up backend: the registry row's name, its ops and the data it owns. */
typedef struct susp_backend {
  susp_ctx *ctx;
  const char *name; /* user-facing name (the row's, or ops->name) */
  const susp_backend_ops *ops;
  void *data; /* owned by the backend; freed by susp_backend_destroy */
} susp_backend;

/* Check the scene's effects against a backend (SUSP_ERR_INPUT naming what is unsupported and
 * what is), that it can write fields if asked, then the backend's own check. */
int susp_backend_check(susp_ctx *ctx, const susp_backend_ops *ops, const susp_scene *scene,
                       const susp_options *opts);

/* Check then set up a backend for the scene into a new handle *b (free: susp_backend_destroy). */
int susp_backend_setup(susp_ctx *ctx, const susp_backend_ops *ops, const susp_scene *scene,
                       const susp_options *opts, susp_backend **b);

/* Velocities for a state and loads. out->vel/omega must be sized state->n; a solver that did
 * not converge is SUSP_ERR_NOT_CONVERGED naming the backend, the reason and the time. */
int susp_backend_mobility(susp_backend *b, const susp_state *state, const susp_loads *loads,
                          susp_motion *out);

/* Fields of the last mobility solve (SUSP_ERR_INTERNAL if the backend has none: the check
 * refuses output.fields for such backends). */
int susp_backend_write_fields(susp_backend *b, susp_output *out, long long step, double time,
                              int stride);

/* Warm-start state saved in checkpoints: *n = 0 when the backend keeps none. */
int susp_backend_warm_start_get(susp_backend *b, int *n, const double **values);
/* Restore it; a backend that keeps no warm start ignores the values (logged). */
int susp_backend_warm_start_set(susp_backend *b, int n, const double *values);

/* The backend's contact geometry (geo zeroed first: spheres and no box walls when it has none). */
int susp_backend_contact_geometry(susp_backend *b, susp_contact_geometry *geo);
/* The backend's summary.json entries (its ops' summary; nothing when it has none). */
int susp_backend_summary(susp_backend *b, susp_summary *sm);

/* Free the backend's data and the handle (NULL-safe). */
void susp_backend_destroy(susp_backend **b);

/* Name of a solver reason ("converged", "max_iterations", ...). */
const char *susp_solver_reason_name(susp_solver_reason r);

#endif
