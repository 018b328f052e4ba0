/* Backend choice by accuracy and cost (issue 14; docs/cross_validation.md "susp plan"):
 * predicted error, memory and seconds per step of the FCM and GMLS backends for a scene at
 * given settings, from the measured accuracy-vs-cost tables (compiled in, sources in plan.c),
 * the cheapest settings of each backend that meet scene.tolerance, and the `auto` choice.
 *
 * The predicted error is the relative error of the particle velocities against the exact
 * Stokes solution of the case: for FCM its discretisation error (fcm_resolution_estimate,
 * docs/validation.md) plus its modelling error at the smallest gap (Gaussian envelopes, and the
 * lubrication correction when the case has it: docs/cross_validation.md study 3); for GMLS the
 * drag error of a sphere against the surface resolution a / h_surface
 * (docs/accuracy_cost_gmls_stokes.md), 1 (100 %) when the smallest gap is below the spacing. */
#ifndef SUSP_APP_PLAN_H
#define SUSP_APP_PLAN_H

#include <stdio.h>

#include "backend.h"
#include "options.h"
#include "scene.h"

/* The GMLS cloud, memory, cost and predicted error of a scene at the case's gmls.* settings
 * (a closed-form count: nothing is built). */
typedef struct susp_plan_gmls_estimate {
  double h;         /* lattice spacing */
  double h_surface; /* spacing at the body surfaces (gmls.refine_spacing, else h) */
  int order;        /* gmls.order */
  double points;    /* fluid + wall + surface points */
  double unknowns;  /* 4 per point, 6 per body, 1 (+3 in a triply periodic box) */
  double memory;    /* bytes, direct or iterative solver (the model in plan.c) */
  double available; /* MemAvailable of this node (0: unknown) */
  double seconds_per_step;
  double predicted; /* relative error of the velocities (model) */
  double min_gap;   /* smallest surface gap between bodies, images or walls (length) */
  int enriched;     /* gmls.enrich on sphere bodies: the [GE] error model (plan.c) */
  double clearance; /* enriched: smallest gap to a wall, container or body (length) */
} susp_plan_gmls_estimate;

int susp_plan_gmls_estimate_compute(susp_ctx *ctx, const susp_scene *scene,
                                    const susp_options *opts, susp_plan_gmls_estimate *est);

/* One backend's prediction: at the case's settings and at the cheapest settings that meet the
 * tolerance (or, when none does, the most accurate that fits in memory). */
typedef struct susp_plan_backend {
  char name[16];
  int runnable;        /* built, serves the domain, supports the effects and shapes */
  char why_not[256];   /* when not runnable */
  double case_error;   /* at the case's settings */
  double case_seconds; /* per step */
  double case_memory;  /* bytes */
  int meets;           /* the cheapest setting below meets the tolerance */
  char settings[256];  /* that setting, as --set key=value ... */
  double error, seconds, memory;
  char detail[400]; /* the error's terms */
} susp_plan_backend;

enum { SUSP_PLAN_MAX_BACKENDS = 2 };

typedef struct susp_plan {
  double tolerance;
  int n;
  double phi;
  double min_gap_over_radius; /* smallest gap of the scene / the body's radius */
  int needs_gmls;             /* non-sphere bodies or a curved container */
  int nbackends;
  susp_plan_backend b[SUSP_PLAN_MAX_BACKENDS]; /* fcm, gmls */
  int choice;                                  /* index into b, -1: neither */
  char reason[160];
} susp_plan;

/* The plan of a resolved scene (its options o; scene->backend may still be empty). */
int susp_plan_make(susp_ctx *ctx, const susp_scene *scene, const susp_options *o, susp_plan *plan);
/* The plan as text (rank 0's caller). */
void susp_plan_print(const susp_plan *plan, FILE *f);

/* scene.backend = auto: choose by susp_plan_make, write scene->backend, backend_reason and the
 * predicted figures of the chosen backend at the case's settings; log the reason. A scene
 * that does not name auto is left alone. */
int susp_plan_auto(susp_ctx *ctx, const susp_options *o, susp_scene *scene);

#endif
