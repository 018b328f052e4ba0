/* What `susp compare` and `susp verify` share (issue 14, docs/cross_validation.md): one solve of
 * a case's mobility problem by a named backend with its own settings (a "run"), the refined
 * reference settings of a backend, the gap of each body to its nearest neighbour or wall, and
 * the per-body differences of two runs (velocity, angular velocity, stresslet; worst and RMS).
 *
 * A run that cannot be made by its backend (not built, a domain it does not serve, an effect
 * or shape it does not support, any input error of its check or set-up) is marked skipped with
 * the reason; one that fails while solving is marked failed with the reason and error code. */
#ifndef SUSP_APP_CROSSVAL_H
#define SUSP_APP_CROSSVAL_H

#include <jansson.h>

#include "commands.h"

enum {
  CROSSVAL_MAX_RUN_SETS = 16, /* settings of one run (--run-set and refinement) */
  CROSSVAL_SET_LEN = 256,     /* one key=value */
  CROSSVAL_NQ = 3,            /* compared quantities: velocity, angular velocity, stresslet */
  CROSSVAL_NQ_STEPPED = 4,    /* and the displacement (q = 3) of runs with steps (compare) */
  CROSSVAL_REASON_LEN = 1024, /* why a run was skipped or failed */
  CROSSVAL_LABEL_LEN = 48,    /* run label */
  CROSSVAL_PROBLEM_LEN = 160  /* what the run solves ("periodic box", ...) */
};

typedef enum crossval_status {
  CROSSVAL_RUN_OK,
  CROSSVAL_RUN_SKIPPED,
  CROSSVAL_RUN_FAILED
} crossval_status;

/* "ok", "skipped", "failed". */
const char *crossval_status_name(crossval_status s);

/* One solve of the comparison (or stored velocities standing for one). */
typedef struct crossval_run {
  char label[CROSSVAL_LABEL_LEN];
  char backend[16]; /* registry name */
  int item;         /* 1-based position in --backends (compare) */
  int reference;    /* 1: a refined reference run */
  int nsets;
  char sets[CROSSVAL_MAX_RUN_SETS][CROSSVAL_SET_LEN]; /* this run's own key=value settings */
  crossval_status status;
  int code; /* the error code of a failed run */
  char reason[CROSSVAL_REASON_LEN];
  char problem[CROSSVAL_PROBLEM_LEN];
  char effects[256];
  int shifted;           /* 1: velocities shifted to the zero whole-box mean frame */
  double frame_shift[3]; /* what was subtracted from every velocity */
  double *vel;           /* [n][3], owned */
  double *omega;         /* [n][3], owned (zero when rotation is not simulated) */
  double *stresslet;     /* [n][5] (S11, S12, S13, S22, S23), owned, or NULL */
  int has_omega;         /* the rotation effect was on */
  long steps;            /* time steps to take before the velocities are read (0: none) */
  double *disp;          /* [n][3] displacement over the steps (minimum image), owned, or NULL */
  double t_end;          /* the clock after the steps */
  double setup_s, mobility_s;
  susp_solver_stats stats;
} crossval_run;

/* Free the run's arrays (the struct itself is the caller's). */
void crossval_run_free(crossval_run *r);

/* Per body: the gap to the nearest neighbour, own image or wall. */
typedef struct crossval_body {
  double gap;       /* surface distance (length units); INFINITY when nothing is near */
  char nearest[48]; /* "particle 3", "own image", "wall y = 0", "none" */
} crossval_body;

/* A stored configuration to solve at instead of the case's initial one (susp verify): the
 * positions and orientations of a frame of run.h5 and its time (the background flow's clock). */
typedef struct crossval_frame {
  int n;
  const double *pos;  /* [n][3], borrowed */
  const double *quat; /* [n][4], borrowed, or NULL (the case's orientations) */
  long step;
  double time;
} crossval_frame;

/* Add "key=value" (value printed with fmt, "%s=%.17g") to run r's settings. */
int crossval_add_set(susp_ctx *ctx, crossval_run *r, const char *fmt, const char *key, double v);

/* The refined reference settings of run r (backend r->backend) from the resolved options o of
 * its base run: grid spacing / f, envelope tolerance 1e-12 and the solver tolerances x
 * tol_factor (fcm); spacing / f and the solver tolerance x tol_factor (gmls). *none = 1 when
 * the backend has no resolution setting (nothing added). */
int crossval_refine_sets(susp_ctx *ctx, const susp_options *o, double f, double tol_factor,
                         crossval_run *r, int *none);

/* Solve run r: the case of app (file or app->case_text), then r's settings, then
 * scene.backend = r->backend; at frame (NULL: the case's initial configuration). With
 * r->steps > 0 the run first takes that many time steps of time.dt (the shared integrator, as
 * `susp run` does) and records each body's displacement; its velocities are then those of the
 * final configuration. Input problems
 * in r's own settings (and unused keys with --strict) are returned (exit 2); a backend that
 * cannot run the scene marks r skipped; a failure while solving marks it failed. A GMLS run in
 * a triply periodic box is shifted to FCM's zero-mean-box frame (crossval_frame_shift).
 * keep_opts (may be NULL) receives the run's resolved options. */
int crossval_solve(susp_ctx *ctx, const susp_app_args *app, const crossval_frame *frame,
                   crossval_run *r, susp_options **keep_opts);

/* Describe the boundary problem run r solves (r->problem) with the scene s and options o of
 * its backend, and set *hasimoto when its velocities are in the GMLS zero-mean-fluid frame. */
void crossval_problem(const susp_scene *s, const susp_options *o, crossval_run *r, int *hasimoto);

/* Shift the velocities of r (a GMLS run in a triply periodic box) from the zero-mean-fluid
 * frame to the zero-mean-box frame: subtract the box mean of the disturbance,
 * sum_j vol_j (V_j - u_inf(x_j, t)) / L^3 (stored in frame_shift), with the bodies at pos [n][3]
 * and the background flow of s at time t. */
void crossval_frame_shift(const susp_scene *s, const susp_options *o, const double *pos, double t,
                          crossval_run *r);

/* Gap of every body of s to its nearest neighbour (minimum image), own image or wall. b: [n]. */
void crossval_gaps(const susp_scene *s, crossval_body *b);

/* Name of quantity q (0 velocity, 1 angular_velocity, 2 stresslet) and run r's values of it
 * (NULL when r does not have it). */
const char *crossval_quantity_name(int q);
const double *crossval_quantity(const crossval_run *r, int q);

/* Summary of one quantity of a pair (filled by crossval_diff). */
typedef struct crossval_diff_summary {
  double scale, worst_abs, worst_rel, rms_abs, rms_rel;
  int worst_body;
} crossval_diff_summary;

/* Per-body differences of quantity q between runs A and B (n bodies) as a JSON object (abs,
 * rel, rel_own arrays, worst, RMS, scale); sum receives the summary. */
json_t *crossval_diff(int q, const crossval_run *A, const crossval_run *B, int n,
                      crossval_diff_summary *sum);

/* Run r as JSON (label, backend, status, settings; for a solved run its motion, stresslet,
 * problem, frame shift, seconds and solver statistics). */
json_t *crossval_run_json(const crossval_run *r, int n);

/* The runs as a table on stdout (rank 0's caller). */
void crossval_print_runs(const crossval_run *runs, int nruns);

/* Write root as JSON to path (17 significant digits; SUSP_ERR_SYSTEM naming the file). */
int crossval_json_write(susp_ctx *ctx, json_t *root, const char *path);

#endif
