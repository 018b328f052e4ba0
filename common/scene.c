#include "scene.h"

#include "neighbor.h"
#include "packing.h"

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

/* ---- option tables of the shared layer ---------------------------------------------------- */

#define BIG 1e12
enum { SCENE_PATH_MAX = 1023 }; /* particles.file, also once joined to the case's folder */
/* "rotation|stresslet|..." and "rotation (torques ...); stresslet (...)" from the effect list */
#define SUSP_EFFECT_CHOICE_(id, bit, name, help) "|" name
#define SUSP_EFFECT_CHOICES                                                                        \
  (&(SUSP_EFFECT_LIST(SUSP_EFFECT_CHOICE_))[1]) /* without the first '|' */
#define SUSP_EFFECT_HELP_(id, bit, name, help) name " (" help "); "
#define SUSP_EFFECT_HELP SUSP_EFFECT_LIST(SUSP_EFFECT_HELP_) "or none"
static const susp_opt_def scene_defs[] = {
    {"scene.name", SUSP_OPT_STRING, "unnamed", 0, SUSP_SCENE_NAME_MAX, NULL, 0,
     "name of the scene (for outputs)"},
    /* scene.backend is the registry's (common/backend_registry.c): its choices are the list */
    {"scene.effects", SUSP_OPT_LIST, "none", 0, 0, SUSP_EFFECT_CHOICES, 0,
     "comma-separated effects to simulate (nothing else is computed): " SUSP_EFFECT_HELP},
    {"scene.seed", SUSP_OPT_INT, "1", 0, 9.2e18, NULL, 0, "random seed (packing generator)"},
    /* the accuracy `susp plan` and scene.backend = auto choose by (app/plan.c) */
    {"scene.tolerance", SUSP_OPT_REAL, "1e-2", 1e-12, 1, NULL, 0,
     "requested relative error of the particle velocities: scene.backend = auto and `susp plan` "
     "choose the backend and settings predicted to meet it (docs/cross_validation.md)"},
    {NULL, 0, NULL, 0, 0, NULL, 0, NULL}};

static const susp_opt_def domain_defs[] = {
    {"domain.kind", SUSP_OPT_CHOICE, "periodic", 0, 0, "periodic|channel", 0,
     "triply periodic box, or channel with no-slip walls at y = 0 and y = H_y"},
    {"domain.length", SUSP_OPT_REALS, "20,20,20", 1e-6, BIG, NULL, 3,
     "L_x, H_y, L_z in units of the particle radius"},
    {NULL, 0, NULL, 0, 0, NULL, 0, NULL}};

static const susp_opt_def flow_defs[] = {
    {"flow.kind", SUSP_OPT_CHOICE, "none", 0, 0, "none|couette|poiseuille|linear", 0,
     "background flow: couette/poiseuille in a channel, linear in a box (mobility only)"},
    {"flow.viscosity", SUSP_OPT_REAL, "1", 1e-12, BIG, NULL, 0, "fluid viscosity mu"},
    {"flow.shear_rate", SUSP_OPT_REAL, "1", -BIG, BIG, NULL, 0,
     "Couette shear rate gamma (walls move at -/+ gamma H_y/2)"},
    {"flow.wall_speed", SUSP_OPT_REAL, "0", -BIG, BIG, NULL, 0,
     "Couette: speed U_w of the top wall (bottom at -U_w); if given, gamma = 2 U_w / H_y"},
    {"flow.pressure_gradient", SUSP_OPT_REAL, "0", -BIG, BIG, NULL, 0,
     "Poiseuille driving G = -dp/dz"},
    {"flow.gradient", SUSP_OPT_REALS, "0,0,0,0,0,0,0,0,0", -BIG, BIG, NULL, 9,
     "linear flow u_i = A_ij (x_j - centre_j), A row-major, traceless"},
    {"flow.schedule", SUSP_OPT_CHOICE, "steady", 0, 0, "steady|square|sine", 0,
     "time schedule multiplying the flow: steady, smoothed square wave, or sine"},
    {"flow.period", SUSP_OPT_REAL, "0", 0, BIG, NULL, 0, "oscillation period T"},
    {"flow.smoothing", SUSP_OPT_REAL, "0", 0, BIG, NULL, 0,
     "square wave: width of the smoothed transition at each reversal (seed §3.3: 2)"},
    {"flow.normalise_strain", SUSP_OPT_BOOL, "true", 0, 0, NULL, 0,
     "scale the peak so each half period accumulates exactly rate * T/2"},
    {NULL, 0, NULL, 0, 0, NULL, 0, NULL}};

#define SUSP_PACKING_DEF_(key, type, def, min, max, choices, count, help, field)                   \
  {key, type, def, min, max, choices, count, help},
static const susp_opt_def particles_defs[] = {
    {"particles.source", SUSP_OPT_CHOICE, "generate", 0, 0, "generate|csv|lattice|hdf5", 0,
     "generate a random packing, read a CSV file, place a simple cubic lattice, or read a run.h5"},
    {"particles.frame", SUSP_OPT_INT, "-1", -1e9, 1e9, NULL, 0,
     "hdf5: output frame of the run.h5 to start from (-1: the last)"},
    {"particles.file", SUSP_OPT_STRING, "", 0, SCENE_PATH_MAX, NULL, 0,
     "CSV (header x,y,z,radius[,rho,species,qw..qz,fx..fz,tx..tz]) or run.h5, relative to the "
     "case"},
    {"particles.count", SUSP_OPT_INT, "0", 0, 1e9, NULL, 0, "number of particles of a lattice"},
    /* the generator's keys: the rows of common/packing.h (default and target in one place) */
    SUSP_PACKING_OPTIONS(SUSP_PACKING_DEF_){
        "particles.force", SUSP_OPT_REALS, "0,0,0", -BIG, BIG, NULL, 3,
        "uniform external force on every particle (needs effect external_force)"},
    {"particles.torque", SUSP_OPT_REALS, "0,0,0", -BIG, BIG, NULL, 3,
     "uniform external torque on every particle (needs effects external_force, rotation)"},
    {NULL, 0, NULL, 0, 0, NULL, 0, NULL}};
#undef SUSP_PACKING_DEF_

/* contact.*: the rows of common/contact.h (key, default and target field in one place) */
#define SUSP_CONTACT_DEF_(key, type, def, min, max, choices, help, field)                          \
  {key, type, def, min, max, choices, 0, help},
static const susp_opt_def contact_defs[] = {
    SUSP_CONTACT_OPTIONS(SUSP_CONTACT_DEF_){NULL, 0, NULL, 0, 0, NULL, 0, NULL}};
#undef SUSP_CONTACT_DEF_

/* time.*: each key with its target field of susp_scene_time (the default lives here only).
 * X(key, type, default, min, max, help, field) */
#define SUSP_TIME_OPTIONS(X)                                                                       \
  X("time.dt", SUSP_OPT_REAL, "0.005", 1e-15, BIG, "time step", dt)                                \
  X("time.steps", SUSP_OPT_INT, "100", 0, 1e15, "number of time steps", steps)                     \
  X("time.output_every", SUSP_OPT_INT, "10", 0, 1e15,                                              \
    "steps between particle outputs (0: first and last only)", output_every)                       \
  X("time.checkpoint_every", SUSP_OPT_INT, "0", 0, 1e15,                                           \
    "steps between checkpoints (0: only at the end and on failure)", checkpoint_every)             \
  X("time.progress_seconds", SUSP_OPT_REAL, "10", 0, BIG,                                          \
    "seconds between progress log lines when stderr is not a terminal", progress_seconds)          \
  X("time.min_gap", SUSP_OPT_REAL, "0", 0, 1,                                                      \
    "gap floor (normalised by the pair's mean radius): below it the step is too large", min_gap)   \
  X("time.max_gap_fraction", SUSP_OPT_REAL, "0.1", 0, 1,                                           \
    "a step is rejected if a pair (or a particle and a wall) moves relative to each other by "     \
    "more than this fraction of their gap (at least the contact shell); 0: no cap",                \
    max_gap_fraction)                                                                              \
  X("time.max_halvings", SUSP_OPT_INT, "12", 0, 40,                                                \
    "a rejected step is retried with dt halved, down to dt 2^-max_halvings (then exit 3)",         \
    max_halvings)                                                                                  \
  X("time.grow_after", SUSP_OPT_INT, "20", 1, 1e9,                                                 \
    "accepted steps at a reduced dt before it doubles back towards time.dt", grow_after)

#define SUSP_TIME_DEF_(key, type, def, min, max, help, field)                                      \
  {key, type, def, min, max, NULL, 0, help},
static const susp_opt_def time_defs[] = {
    SUSP_TIME_OPTIONS(SUSP_TIME_DEF_){NULL, 0, NULL, 0, 0, NULL, 0, NULL}};
#undef SUSP_TIME_DEF_
#define SUSP_TIME_TARGET_(key, type, def, min, max, help, field)                                   \
  SUSP_OPT_TARGET(susp_scene_time, key, field),
static const susp_opt_target time_targets[] = {SUSP_TIME_OPTIONS(SUSP_TIME_TARGET_)};
#undef SUSP_TIME_TARGET_
/* each target field has the C form of its key's option type (options.h) */
#define SUSP_TIME_TYPE_CHECK_(key, type, def, min, max, help, field)                               \
  _Static_assert(SUSP_OPT_FIELD_OK(susp_scene_time, type, field),                                  \
                 "the field of " key " does not have its option's type");
SUSP_TIME_OPTIONS(SUSP_TIME_TYPE_CHECK_)
#undef SUSP_TIME_TYPE_CHECK_

static const susp_opt_def output_defs[] = {
    {"output.dir", SUSP_OPT_STRING, "out", 0, SUSP_SCENE_OUT_DIR_MAX, NULL, 0,
     "output directory (run.h5, run.xdmf, summary.json, checkpoint.h5)"},
    {"output.fields", SUSP_OPT_INT, "0", 0, 1024, NULL, 0,
     "write the fluid velocity at output frames, every N-th grid point (0: no fields)"},
    {"output.profile_bins", SUSP_OPT_INT, "48", 1, 1e6, NULL, 0,
     "bins across the channel for volume-fraction and velocity profiles (seed eq. 5.1.1)"},
    {NULL, 0, NULL, 0, 0, NULL, 0, NULL}};

static const susp_opt_table scene_table = {"scene", scene_defs};
static const susp_opt_table domain_table = {"domain", domain_defs};
static const susp_opt_table flow_table = {"flow", flow_defs};
static const susp_opt_table particles_table = {"particles", particles_defs};
static const susp_opt_table contact_table = {"contact", contact_defs};
static const susp_opt_table time_table = {"time", time_defs};
static const susp_opt_table output_table = {"output", output_defs};
static const susp_opt_table *const common_tables[] = {&scene_table,     &domain_table,  &flow_table,
                                                      &particles_table, &contact_table, &time_table,
                                                      &output_table};

int susp_scene_option_tables(const susp_opt_table *const **tables) {
  *tables = common_tables;
  return (int)(sizeof common_tables / sizeof common_tables[0]);
}

int susp_scene_time_option_targets(const susp_opt_target **targets) {
  *targets = time_targets;
  return (int)(sizeof time_targets / sizeof time_targets[0]);
}

/* ---- effects ----------------------------------------------------------------------------- */

#define SUSP_EFFECT_NAME_(id, bit, name, help) [bit] = name,
static const char *const effect_names[SUSP_NEFFECTS] = {SUSP_EFFECT_LIST(SUSP_EFFECT_NAME_)};
#undef SUSP_EFFECT_NAME_
#define SUSP_EFFECT_HELP_TEXT_(id, bit, name, help) [bit] = help,
static const char *const effect_helps[SUSP_NEFFECTS] = {SUSP_EFFECT_LIST(SUSP_EFFECT_HELP_TEXT_)};
#undef SUSP_EFFECT_HELP_TEXT_

const char *susp_effect_name(int i) {
  return i >= 0 && i < SUSP_NEFFECTS ? effect_names[i] : "?";
}

const char *susp_effect_help(int i) {
  return i >= 0 && i < SUSP_NEFFECTS ? effect_helps[i] : "?";
}

void susp_effects_format(unsigned effects, char *buf, int len) {
  int w = 0;
  buf[0] = '\0';
  for (int i = 0; i < SUSP_NEFFECTS; i++)
    if (effects & (1u << i))
      w +=
          snprintf(buf + w, (size_t)(len > w ? len - w : 0), "%s%s", w ? "," : "", effect_names[i]);
  if (w == 0) snprintf(buf, (size_t)len, "none");
}

/* ---- resolving the scene ------------------------------------------------------------------ */

/* An input error about `key` that `cause` made necessary (lattice -> particles.count): it cites
 * the line of `key` when the case sets it, else the line of `cause`, so the message never points
 * at "default" while the case has a line to change. Also used by scene_particles.c, which
 * declares it (an internal of the scene module, as susp_scene_generate_particles is). */
int susp_scene_error(const susp_options *o, const char *key, const char *cause, const char *fmt,
                     ...) __attribute__((format(printf, 4, 5)));
int susp_scene_error(const susp_options *o, const char *key, const char *cause, const char *fmt,
                     ...) {
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (susp_options_is_set(o, key) || !susp_options_is_set(o, cause))
    return susp_options_error(o, key, "%s", msg);
  return susp_options_error(o, cause, "%s (%s is not set)", msg, key);
}

/* The conditions susp_flow_check enforces, with the key to change and its line (the flow module
 * knows no keys); susp_flow_check stays the guard of the flow module itself. */
static int scene_check_flow_keys(const susp_options *o, const susp_flow *f,
                                 const susp_domain *dom) {
  const int channel = dom->kind == SUSP_DOMAIN_CHANNEL;
  char src[300];
  if ((f->kind == SUSP_FLOW_COUETTE || f->kind == SUSP_FLOW_POISEUILLE) && !channel)
    return susp_options_error(o, "flow.kind",
                              "%s needs a channel (domain.kind = channel; it is periodic, from %s)",
                              f->kind == SUSP_FLOW_COUETTE ? "couette" : "poiseuille",
                              susp_options_source(o, "domain.kind", src, sizeof src));
  if (f->kind == SUSP_FLOW_LINEAR && channel)
    return susp_options_error(o, "flow.kind",
                              "linear is for periodic boxes; in a channel use couette or "
                              "poiseuille (domain.kind = channel from %s)",
                              susp_options_source(o, "domain.kind", src, sizeof src));
  if (f->kind == SUSP_FLOW_LINEAR) {
    const double tr = f->gradient[0] + f->gradient[4] + f->gradient[8];
    if (!(fabs(tr) <= 1e-12 * (1.0 + susp_flow_rate_scale(f, dom))))
      return susp_scene_error(o, "flow.gradient", "flow.kind",
                              "flow.gradient must be traceless (incompressible): trace = %g", tr);
  }
  if (f->schedule != SUSP_SCHEDULE_STEADY) {
    if (!(f->period > 0.0))
      return susp_scene_error(o, "flow.period", "flow.schedule",
                              "an oscillating schedule needs flow.period > 0");
    if (!(f->smoothing >= 0.0 && f->smoothing <= 0.5 * f->period))
      return susp_scene_error(o, "flow.smoothing", "flow.period",
                              "flow.smoothing = %g must lie in [0, period/2 = %g]", f->smoothing,
                              0.5 * f->period);
  }
  return SUSP_OK;
}

static int scene_read_domain(susp_ctx *ctx, const susp_options *o, susp_scene *s) {
  const double *len = NULL;
  susp_options_get_reals(o, "domain.length", &len);
  susp_domain_kind kind = susp_options_choice_is(o, "domain.kind", "channel")
                              ? SUSP_DOMAIN_CHANNEL
                              : SUSP_DOMAIN_PERIODIC;
  SUSP_CALL(ctx, susp_domain_init(ctx, kind, len, &s->domain));
  return SUSP_OK;
}

/* Choices by name, not by their index in the choices text. */
static susp_flow_kind scene_flow_kind(const susp_options *o) {
  if (susp_options_choice_is(o, "flow.kind", "couette")) return SUSP_FLOW_COUETTE;
  if (susp_options_choice_is(o, "flow.kind", "poiseuille")) return SUSP_FLOW_POISEUILLE;
  if (susp_options_choice_is(o, "flow.kind", "linear")) return SUSP_FLOW_LINEAR;
  return SUSP_FLOW_NONE;
}

static susp_schedule_kind scene_schedule(const susp_options *o) {
  if (susp_options_choice_is(o, "flow.schedule", "square")) return SUSP_SCHEDULE_SQUARE;
  if (susp_options_choice_is(o, "flow.schedule", "sine")) return SUSP_SCHEDULE_SINE;
  return SUSP_SCHEDULE_STEADY;
}

static int scene_read_flow(susp_ctx *ctx, const susp_options *o, susp_scene *s) {
  susp_flow *f = &s->flow;
  f->kind = scene_flow_kind(o);
  f->viscosity = susp_options_get_real(o, "flow.viscosity");
  f->shear_rate = susp_options_get_real(o, "flow.shear_rate");
  if (susp_options_is_set(o, "flow.wall_speed")) {
    if (susp_options_is_set(o, "flow.shear_rate"))
      return susp_options_error(o, "flow.wall_speed",
                                "give flow.shear_rate or flow.wall_speed, not both");
    f->shear_rate = 2.0 * susp_options_get_real(o, "flow.wall_speed") / s->domain.length[1];
  }
  f->pressure_gradient = susp_options_get_real(o, "flow.pressure_gradient");
  const double *g = NULL;
  susp_options_get_reals(o, "flow.gradient", &g);
  for (int k = 0; k < 9; k++)
    f->gradient[k] = g[k];
  f->schedule = scene_schedule(o);
  f->period = susp_options_get_real(o, "flow.period");
  f->smoothing = susp_options_get_real(o, "flow.smoothing");
  f->normalise_strain = susp_options_get_bool(o, "flow.normalise_strain");
  s->viscosity = f->viscosity;
  SUSP_CALL(ctx, scene_check_flow_keys(o, f, &s->domain));
  int rc = susp_flow_check(ctx, f, &s->domain);
  if (rc) { /* say which keys to change, with their source */
    char src_flow[300], src_domain[300];
    susp_error_hint(ctx, "flow.kind is set at %s, domain.kind at %s",
                    susp_options_source(o, "flow.kind", src_flow, sizeof src_flow),
                    susp_options_source(o, "domain.kind", src_domain, sizeof src_domain));
    return rc;
  }
  return SUSP_OK;
}

static int scene_read_effects(susp_ctx *ctx, const susp_options *o, susp_scene *s) {
  s->effects = 0;
  for (int i = 0; i < SUSP_NEFFECTS; i++)
    if (susp_options_list_has(o, "scene.effects", effect_names[i])) s->effects |= 1u << i;
  if ((s->effects & SUSP_EFFECT_WALL_CONTACT) && s->domain.kind != SUSP_DOMAIN_CHANNEL)
    return susp_options_error(o, "scene.effects",
                              "wall_contact needs walls: set domain.kind = channel or drop it");
  const double *F = NULL, *T = NULL;
  susp_options_get_reals(o, "particles.force", &F);
  susp_options_get_reals(o, "particles.torque", &T);
  const int has_force = F[0] != 0.0 || F[1] != 0.0 || F[2] != 0.0;
  const int has_torque = T[0] != 0.0 || T[1] != 0.0 || T[2] != 0.0;
  if ((has_force || has_torque) && !(s->effects & SUSP_EFFECT_EXTERNAL_FORCE))
    return susp_options_error(o, has_force ? "particles.force" : "particles.torque",
                              "an external load is given but scene.effects lacks external_force");
  if (has_torque && !(s->effects & SUSP_EFFECT_ROTATION))
    return susp_options_error(o, "particles.torque",
                              "a torque needs the effect rotation in scene.effects");
  for (int k = 0; k < 3; k++)
    s->gravity[k] = F[k];
  (void)ctx;
  return SUSP_OK;
}

static int scene_read_contact(susp_ctx *ctx, const susp_options *o, susp_scene *s) {
  susp_contact_params *c = &s->contact;
  SUSP_CALL(ctx, susp_contact_params_from_options(o, c));
  c->pair_contact = (s->effects & SUSP_EFFECT_CONTACT) != 0;
  c->wall_contact = (s->effects & SUSP_EFFECT_WALL_CONTACT) != 0;
  const int active = c->pair_contact || c->wall_contact;
  switch (c->unit) {
  case SUSP_CONTACT_UNIT_MU_ABAR:
    c->unit_scale = s->viscosity;
    break;
  case SUSP_CONTACT_UNIT_MU_GAMMADOT_ABAR2: {
    const double rate = susp_flow_rate_scale(&s->flow, &s->domain);
    if (active && rate == 0.0)
      return susp_options_error(o, "contact.force_unit",
                                "6pi_abar2_mu_gammadot needs a flow with a nonzero shear rate");
    c->unit_scale = s->viscosity * rate;
    break;
  }
  case SUSP_CONTACT_UNIT_SIGMA0_ABAR2:
    /* sigma_0 = h (-dp/dz) with h = H_y / 2 (seed §3.3) */
    if (active && !(s->flow.kind == SUSP_FLOW_POISEUILLE && s->flow.pressure_gradient != 0.0))
      return susp_options_error(
          o, "contact.force_unit",
          "6pi_abar2_sigma0 needs a Poiseuille flow with a pressure gradient");
    c->unit_scale = 0.5 * s->domain.length[1] * fabs(s->flow.pressure_gradient);
    break;
  case SUSP_CONTACT_UNIT_CONSTANT:
    c->unit_scale = 1.0;
    break;
  }
  return SUSP_OK;
}

static int scene_read_time(susp_ctx *ctx, const susp_options *o, susp_scene *s) {
  susp_scene_time *t = &s->time;
  SUSP_CALL(ctx, susp_options_fill(o, time_targets,
                                   (int)(sizeof time_targets / sizeof time_targets[0]), t));
  if (s->flow.kind == SUSP_FLOW_LINEAR && t->steps > 0)
    return susp_scene_error(o, "time.steps", "flow.kind",
                            "a linear background flow in a periodic box is for instantaneous "
                            "mobility problems only (no Lees-Edwards advection): set time.steps "
                            "= 0 or use a channel with couette flow");
  if (s->flow.schedule != SUSP_SCHEDULE_STEADY && s->flow.period < 4.0 * t->dt) {
    char src[300];
    return susp_scene_error(o, "flow.period", "flow.schedule",
                            "period %g is shorter than 4 time steps (dt = %g, from %s)",
                            s->flow.period, t->dt,
                            susp_options_source(o, "time.dt", src, sizeof src));
  }
  (void)ctx;
  return SUSP_OK;
}

/* Resolve a path relative to the folder of the case file the key came from (a --set value is
 * relative to the working directory). The joined path must fit out[SCENE_PATH_MAX + 1]. */
static int scene_resolve_path(const susp_options *o, const char *key, char *out) {
  const char *v = susp_options_get_string(o, key);
  const char *file = susp_options_source_file(o, key);
  const char *slash = file ? strrchr(file, '/') : NULL;
  int len;
  if (v[0] != '/' && slash)
    len = snprintf(out, SCENE_PATH_MAX + 1, "%.*s/%s", (int)(slash - file), file, v);
  else
    len = snprintf(out, SCENE_PATH_MAX + 1, "%s", v);
  if (len > SCENE_PATH_MAX)
    return susp_options_error(o, key,
                              "the path joined to the case file's folder is %d characters long, "
                              "over the limit of %d",
                              len, SCENE_PATH_MAX);
  return SUSP_OK;
}

static int scene_lattice(susp_ctx *ctx, const susp_options *o, susp_scene *s) {
  /* simple cubic lattice filling the domain with `count` particles, spacing from the box */
  long count = susp_options_get_int(o, "particles.count");
  if (count <= 0)
    return susp_scene_error(o, "particles.count", "particles.source",
                            "a lattice needs particles.count > 0");
  const double *L = s->domain.length;
  const double a = susp_options_get_real(o, "particles.radius");
  int m = (int)ceil(cbrt((double)count));
  double h[3];
  for (int k = 0; k < 3; k++)
    h[k] = L[k] / m;
  const double spacing = fmin(h[0], fmin(h[1], h[2]));
  if (spacing < 2.0 * a * susp_options_get_real(o, "particles.rho_ratio"))
    return susp_options_error(o, "particles.count",
                              "%ld particles of radius %g do not fit a simple cubic lattice in "
                              "this domain (spacing %g)",
                              count, a, spacing);
  SUSP_CALL(ctx, susp_particles_create(ctx, (int)count, &s->particles));
  for (long i = 0; i < count; i++) {
    long ix = i % m, iy = (i / m) % m, iz = i / ((long)m * m);
    double *x = &s->particles->pos[3 * i];
    x[0] = (ix + 0.5) * h[0];
    x[1] = (iy + 0.5) * h[1];
    x[2] = (iz + 0.5) * h[2];
    s->particles->radius[i] = a;
  }
  return SUSP_OK;
}

/* Defined in scene_particles.c: generate a packing per the particles.* keys. */
int susp_scene_generate_particles(susp_ctx *ctx, const susp_options *o, susp_scene *s);

static int scene_read_particles(susp_ctx *ctx, const susp_options *o, susp_scene *s) {
  const int csv = susp_options_choice_is(o, "particles.source", "csv");
  const int lattice = susp_options_choice_is(o, "particles.source", "lattice");
  const int hdf5 = susp_options_choice_is(o, "particles.source", "hdf5");
  const double rho_ratio = susp_options_get_real(o, "particles.rho_ratio");
  s->particle_source = csv ? 1 : lattice ? 2 : hdf5 ? 3 : 0; /* as scene.h documents */
  if (csv || hdf5) {
    if (!susp_options_is_set(o, "particles.file"))
      return susp_options_error(o, "particles.source", "%s needs particles.file",
                                csv ? "csv" : "hdf5");
    char path[SCENE_PATH_MAX + 1];
    SUSP_CALL(ctx, scene_resolve_path(o, "particles.file", path));
    s->particle_file = strdup(path);
    SUSP_CHECK(ctx, s->particle_file, SUSP_ERR_MEMORY, "out of memory");
  }
  if (csv) {
    SUSP_CALL(ctx, susp_particles_read_csv(ctx, s->particle_file, rho_ratio, &s->particles,
                                           &s->particle_line));
  } else if (lattice) {
    SUSP_CALL(ctx, scene_lattice(ctx, o, s));
  } else if (hdf5) { /* a frame of an earlier run, its own rho kept */
    SUSP_CALL(ctx, susp_particles_read_h5(ctx, s->particle_file,
                                          (int)susp_options_get_int(o, "particles.frame"),
                                          &s->particles));
  } else {
    SUSP_CALL(ctx, susp_scene_generate_particles(ctx, o, s));
  }
  susp_particles *p = s->particles;
  for (int i = 0; i < p->n; i++) {
    if (!csv && !hdf5) p->rho[i] = rho_ratio * p->radius[i]; /* generated or lattice */
    char where[SCENE_PATH_MAX + 64];
    SUSP_CHECK(ctx, p->rho[i] >= p->radius[i], SUSP_ERR_INPUT,
               "%s has a roughness radius rho = %g smaller than its radius %g",
               susp_scene_particle_where(s, i, where, sizeof where), p->rho[i], p->radius[i]);
    for (int k = 0; k < 3; k++)
      p->force_ext[3 * i + k] += s->gravity[k];
  }
  const double *T = NULL;
  susp_options_get_reals(o, "particles.torque", &T);
  for (int i = 0; i < p->n; i++)
    for (int k = 0; k < 3; k++)
      p->torque_ext[3 * i + k] += T[k];
  return SUSP_OK;
}

const char *susp_scene_particle_where(const susp_scene *s, int i, char *buf, int len) {
  const int n = s->particles ? s->particles->n : 0;
  if (s->particle_line && s->particle_file && i >= 0 && i < n)
    snprintf(buf, (size_t)len, "%s:%d: particle", s->particle_file, s->particle_line[i]);
  else if (s->particle_file)
    snprintf(buf, (size_t)len, "%s: particle %d", s->particle_file, i + 1);
  else
    snprintf(buf, (size_t)len, "%s particle %d", s->particle_source == 2 ? "lattice" : "generated",
             i + 1);
  return buf;
}

/* The second particle of a pair message: "the particle on line 7" (same CSV) or "particle 8". */
static const char *scene_particle_other(const susp_scene *s, int j, char *buf, size_t len) {
  if (s->particle_line && s->particle_file && j >= 0 && j < s->particles->n)
    snprintf(buf, len, "the particle on line %d", s->particle_line[j]);
  else
    snprintf(buf, len, "particle %d", j + 1);
  return buf;
}

int susp_scene_check_particles(susp_ctx *ctx, const susp_scene *s) {
  const susp_particles *p = s->particles;
  const susp_domain *dom = &s->domain;
  char where[SCENE_PATH_MAX + 64], where2[SCENE_PATH_MAX + 64];
  for (int i = 0; i < p->n; i++) {
    const double *x = &p->pos[3 * i];
    SUSP_CHECK(ctx, susp_domain_contains(dom, x, p->radius[i]), SUSP_ERR_INPUT,
               "%s at (%g, %g, %g) with radius %g is outside the domain (walls at y = 0 and y = "
               "%g)",
               susp_scene_particle_where(s, i, where, sizeof where), x[0], x[1], x[2], p->radius[i],
               dom->length[1]);
    /* A sphere wider than a periodic side overlaps its own image (centre distance L < 2a). */
    for (int k = 0; k < 3; k++)
      SUSP_CHECK(ctx, !dom->periodic[k] || 2.0 * p->radius[i] <= dom->length[k], SUSP_ERR_INPUT,
                 "%s with radius %g is wider than the periodic domain side L_%c = %g: it overlaps "
                 "its own periodic image (the diameter must be <= L_%c)",
                 susp_scene_particle_where(s, i, where, sizeof where), p->radius[i], "xyz"[k],
                 dom -> length[k], "xyz"[k]);
  }
  /* Spheres that do not overlap fill at most pi/sqrt(18) = 0.74 of the space (Kepler, proved by
   * Hales 2005): a volume fraction above 1 is impossible input whatever else is wrong. */
  const double phi = susp_particles_volume(p) / susp_domain_volume(dom);
  SUSP_CHECK(ctx, phi <= 1.0, SUSP_ERR_INPUT,
             "%s: the particles' volume fraction is %g > 1: they cannot fit in the domain (%g x "
             "%g x %g)",
             s->particle_file ? s->particle_file : "particles", phi, dom->length[0], dom->length[1],
             dom->length[2]);
  /* No overlaps: r_ij >= a_i + a_j, found with the cell-list search (extents a_i). */
  susp_neighbor *nb = NULL;
  SUSP_CALL(ctx, susp_neighbor_create(ctx, dom, 0.0, &nb));
  susp_pair_list pl = {0};
  int rc = susp_neighbor_update(nb, p->n, p->pos, p->radius, NULL);
  if (!rc) rc = susp_neighbor_pairs(nb, &pl);
  if (!rc && pl.npairs > 0) {
    const int i = pl.i[0], j = pl.j[0];
    rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                          "%s overlaps %s: centre distance %.6g < a_i + a_j = %.6g (%ld "
                          "overlapping pairs in all)",
                          susp_scene_particle_where(s, i < j ? i : j, where, sizeof where),
                          scene_particle_other(s, i < j ? j : i, where2, sizeof where2), pl.dist[0],
                          p->radius[i] + p->radius[j], pl.npairs);
  }
  susp_neighbor_destroy(&nb);
  return rc;
}

int susp_scene_create(susp_ctx *ctx, const susp_options *o, susp_scene **out) {
  susp_scene *s = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *s, &s));
  int rc = SUSP_OK;
  /* the option table bounds both lengths (SUSP_SCENE_NAME_MAX, SUSP_SCENE_OUT_DIR_MAX) */
  snprintf(s->name, sizeof s->name, "%s", susp_options_get_string(o, "scene.name"));
  /* s->backend is resolved from scene.backend by susp_backend_select (the registry) */
  s->seed = (unsigned long long)susp_options_get_int(o, "scene.seed");
  s->tolerance = susp_options_get_real(o, "scene.tolerance");
  snprintf(s->out_dir, sizeof s->out_dir, "%s", susp_options_get_string(o, "output.dir"));
  s->profile_bins = (int)susp_options_get_int(o, "output.profile_bins");
  s->fields_stride = (int)susp_options_get_int(o, "output.fields");
  if ((rc = scene_read_domain(ctx, o, s)) || (rc = scene_read_flow(ctx, o, s)) ||
      (rc = scene_read_effects(ctx, o, s)) || (rc = scene_read_contact(ctx, o, s)) ||
      (rc = scene_read_time(ctx, o, s)) || (rc = scene_read_particles(ctx, o, s)) ||
      (rc = susp_scene_check_particles(ctx, s))) {
    susp_scene_destroy(&s);
    return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, "resolving the scene");
  }
  *out = s;
  return SUSP_OK;
}

void susp_scene_destroy(susp_scene **s) {
  if (!s || !*s) return;
  susp_particles_destroy(&(*s)->particles);
  free((*s)->particle_file);
  susp_free(&(*s)->particle_line);
  free(*s);
  *s = NULL;
}

void susp_scene_print(const susp_scene *s, FILE *f) {
  char eff[256];
  susp_effects_format(s->effects, eff, sizeof eff);
  static const char *const flows[] = {"none", "couette", "poiseuille", "linear"};
  static const char *const schedules[] = {"steady", "square", "sine"};
  fprintf(f, "scene      %s\n", s->name);
  fprintf(f, "backend    %s%s%s\n", s->backend, s->backend_reason[0] ? " -- " : "",
          s->backend_reason);
  fprintf(f, "effects    %s\n", eff);
  fprintf(f, "domain     %s %g x %g x %g\n",
          s->domain.kind == SUSP_DOMAIN_CHANNEL ? "channel (walls at y = 0, H_y)" : "periodic box",
          s->domain.length[0], s->domain.length[1], s->domain.length[2]);
  fprintf(f, "flow       %s, schedule %s", flows[s->flow.kind], schedules[s->flow.schedule]);
  if (s->flow.kind == SUSP_FLOW_COUETTE) fprintf(f, ", shear rate %g", s->flow.shear_rate);
  if (s->flow.kind == SUSP_FLOW_POISEUILLE) fprintf(f, ", -dp/dz = %g", s->flow.pressure_gradient);
  if (s->flow.schedule != SUSP_SCHEDULE_STEADY)
    fprintf(f, ", period %g, smoothing %g", s->flow.period, s->flow.smoothing);
  fprintf(f, "\n");
  const susp_particles *p = s->particles;
  fprintf(f, "particles  %d, volume fraction %.4f of the domain", p->n,
          susp_particles_volume(p) / susp_domain_volume(&s->domain));
  if (s->generated_phi > 0) fprintf(f, " (region: %.4f)", s->generated_phi);
  fprintf(f, "\n");
  if (s->effects & (SUSP_EFFECT_CONTACT | SUSP_EFFECT_WALL_CONTACT))
    fprintf(f, "contact    model %s, F_ref %g, unit scale %g\n",
            s->contact.model == SUSP_CONTACT_MODEL_I ? "I (exponent 6)" : "II (exponent 2)",
            s->contact.f_ref, s->contact.unit_scale);
  fprintf(f, "time       %ld steps of dt = %g (t_end = %g), output every %ld\n", s->time.steps,
          s->time.dt, (double)s->time.steps * s->time.dt, s->time.output_every);
  fprintf(f, "computed   velocities from the %s backend", s->backend);
  if (s->effects & SUSP_EFFECT_CONTACT) fprintf(f, "; pair contact forces");
  if (s->effects & SUSP_EFFECT_WALL_CONTACT) fprintf(f, "; wall contact forces");
  if (s->effects & SUSP_EFFECT_EXTERNAL_FORCE) fprintf(f, "; external loads");
  if (s->effects & SUSP_EFFECT_ROTATION) fprintf(f, "; angular velocities and orientations");
  if (s->effects & SUSP_EFFECT_STRESSLET) fprintf(f, "; stresslets");
  if (s->effects & SUSP_EFFECT_LUBRICATION) fprintf(f, "; lubrication");
  fprintf(f, "\n");
}
