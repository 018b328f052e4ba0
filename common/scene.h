/* Scene: what a case asks for, resolved from the options and checked before any work.
 * The scene owns its particles; the domain and flow are plain values. */
#ifndef SUSP_SCENE_H
#define SUSP_SCENE_H

#include "contact.h"
#include "domain.h"
#include "flow.h"
#include "options.h"
#include "particles.h"

/* Effects vocabulary (DESIGN.md): a scene lists what it needs, a backend what it supports.
 * THE list: X(enum suffix, bit, name in scene.effects, help). The enum, the names, the
 * choices of scene.effects and its help text are all generated from it. */
#define SUSP_EFFECT_LIST(X)                                                                        \
  X(ROTATION, 0, "rotation", "torques and angular velocities")                                     \
  X(STRESSLET, 1, "stresslet", "rigidity constraint (stresslets)")                                 \
  X(LUBRICATION, 2, "lubrication", "pairwise lubrication corrections")                             \
  X(CONTACT, 3, "contact", "particle-particle contact (roughness) forces")                         \
  X(WALL_CONTACT, 4, "wall_contact", "particle-wall contact forces")                               \
  X(EXTERNAL_FORCE, 5, "external_force", "gravity or given forces / torques")

typedef enum susp_effect {
#define SUSP_EFFECT_ENUM_(id, bit, name, help) SUSP_EFFECT_##id = 1u << (bit),
  SUSP_EFFECT_LIST(SUSP_EFFECT_ENUM_)
#undef SUSP_EFFECT_ENUM_
} susp_effect;
enum {
#define SUSP_EFFECT_COUNT_(id, bit, name, help) +1
  SUSP_NEFFECTS = 0 SUSP_EFFECT_LIST(SUSP_EFFECT_COUNT_)
#undef SUSP_EFFECT_COUNT_
};

/* Name of effect bit i (0..SUSP_NEFFECTS-1), and its one-line help. */
const char *susp_effect_name(int i);
const char *susp_effect_help(int i);
/* Write "rotation,contact" (or "none") for an effect set into buf. */
void susp_effects_format(unsigned effects, char *buf, int len);

typedef struct susp_scene_time {
  double dt;
  long steps;              /* number of steps to take */
  long output_every;       /* steps between particle outputs (0: only first and last) */
  long checkpoint_every;   /* steps between checkpoints (0: only at the end) */
  double progress_seconds; /* seconds between progress lines when not on a terminal */
  double min_gap;          /* gap floor (normalised) below which the step is declared too large */
  /* step acceptance (integrate.h, docs/time_stepping.md); all 0 in a zeroed scene: no cap, no
   * retry (the first rejection is the error) */
  double max_gap_fraction; /* cap f on relative motion per step, as a fraction of the gap */
  long max_halvings;       /* dt floor = dt 2^-max_halvings */
  long grow_after;         /* accepted sub-steps before dt doubles back */
} susp_scene_time;

/* Longest scene.name and output.dir (the buffers below; output.dir leaves room for the
 * "/restart-<step>" folder of a continuation and the file names inside it). */
enum { SUSP_SCENE_NAME_MAX = 127, SUSP_SCENE_OUT_DIR_MAX = 480 };

typedef struct susp_scene {
  char name[SUSP_SCENE_NAME_MAX + 1];
  char backend[16];         /* backend name, resolved by susp_backend_select ("self", "fcm") */
  char backend_reason[160]; /* why `auto` chose it */
  double tolerance;         /* scene.tolerance: requested relative error of the velocities */
  /* what `auto` predicted for the chosen backend at the case's settings (app/plan.h; 0: not
   * predicted): relative error of the velocities, seconds per step, memory in bytes */
  double predicted_error, predicted_seconds, predicted_memory;
  unsigned effects;
  susp_domain domain;
  susp_flow flow;
  susp_contact_params contact; /* contact forces and overlap detection */
  susp_scene_time time;
  double viscosity;
  double gravity[3];       /* uniform external force on every particle (external_force) */
  unsigned long long seed; /* random seed (packing, jitter) */
  char out_dir[512];
  int profile_bins;          /* bins across the channel for profiles */
  int fields_stride;         /* write grid fields every `stride` points at output frames; 0: none */
  susp_particles *particles; /* owned */
  double generated_phi;      /* volume fraction reached by the packing generator (0 if read) */
  char *particle_file;       /* CSV or run.h5 the particles were read from, or NULL; owned */
  int *particle_line;        /* [n] line of each particle in the CSV, or NULL; owned */
  int particle_source;       /* 0 generate, 1 csv, 2 lattice, 3 hdf5 (particles.source) */
} susp_scene;

/* The option tables of the shared layer (scene, domain, flow, particles, contact, time,
 * output). */
int susp_scene_option_tables(const susp_opt_table *const **tables);
/* The targets of the time.* keys in susp_scene_time (n returned). */
int susp_scene_time_option_targets(const susp_opt_target **targets);

/* Resolve and check a scene from options. Every problem found here is SUSP_ERR_INPUT. */
int susp_scene_create(susp_ctx *ctx, const susp_options *opts, susp_scene **scene);
void susp_scene_destroy(susp_scene **scene);

/* Where particle i came from, for messages: "parts.csv:12" (its CSV line), "run.h5 particle 3",
 * "lattice particle 4" or "generated particle 4" (1-based). Returns buf. */
const char *susp_scene_particle_where(const susp_scene *scene, int i, char *buf, int len);

/* Check particles against the domain: inside, not larger than a periodic box side (a sphere
 * would overlap its own images), volume fraction <= 1, no overlaps (SUSP_ERR_INPUT naming them
 * by susp_scene_particle_where). */
int susp_scene_check_particles(susp_ctx *ctx, const susp_scene *scene);

/* Print the resolved scene and what would be computed (rank 0). */
void susp_scene_print(const susp_scene *scene, FILE *f);

#endif
