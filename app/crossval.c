/* What `susp compare` and `susp verify` share (crossval.h; docs/cross_validation.md). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crossval.h"
#include "integrate.h"

const char *crossval_status_name(crossval_status s) {
  static const char *const names[] = {"ok", "skipped", "failed"};
  return s >= CROSSVAL_RUN_OK && s <= CROSSVAL_RUN_FAILED ? names[s] : "?";
}

void crossval_run_free(crossval_run *r) {
  susp_free(&r->disp);
  susp_free(&r->vel);
  susp_free(&r->omega);
  susp_free(&r->stresslet);
}

const char *crossval_quantity_name(int q) {
  static const char *const names[CROSSVAL_NQ_STEPPED] = {"velocity", "angular_velocity",
                                                         "stresslet", "displacement"};
  return q >= 0 && q < CROSSVAL_NQ_STEPPED ? names[q] : "?";
}

int crossval_json_write(susp_ctx *ctx, json_t *root, const char *path) {
  FILE *f = fopen(path, "w");
  SUSP_CHECK(ctx, f, SUSP_ERR_SYSTEM, "cannot write '%s': %s", path, strerror(errno));
  const int bad = json_dumpf(root, f, JSON_INDENT(1) | JSON_REAL_PRECISION(17));
  const int closed = fclose(f);
  SUSP_CHECK(ctx, bad == 0 && closed == 0, SUSP_ERR_SYSTEM, "cannot write '%s'", path);
  return SUSP_OK;
}

/* ---- refinement rules (per backend name; a candidate for a registry hook) ---------------- */

int crossval_add_set(susp_ctx *ctx, crossval_run *r, const char *fmt, const char *key, double v) {
  SUSP_CHECK(ctx, r->nsets < CROSSVAL_MAX_RUN_SETS, SUSP_ERR_INPUT,
             "run %s: too many settings (%d at most)", r->label, CROSSVAL_MAX_RUN_SETS);
  snprintf(r->sets[r->nsets++], CROSSVAL_SET_LEN, fmt, key, v);
  return SUSP_OK;
}

int crossval_refine_sets(susp_ctx *ctx, const susp_options *o, double f, double tol_factor,
                         crossval_run *r, int *none) {
  *none = 0;
  if (strcmp(r->backend, "fcm") == 0) {
    const double gs = susp_options_get_real(o, "fcm.grid_spacing");
    if (gs > 0)
      SUSP_CALL(ctx, crossval_add_set(ctx, r, "%s=%.17g", "fcm.grid_spacing", gs / f));
    else
      SUSP_CALL(ctx, crossval_add_set(ctx, r, "%s=%.17g", "fcm.points_per_radius",
                                      susp_options_get_real(o, "fcm.points_per_radius") * f));
    const long cp = susp_options_get_int(o, "fcm.chebyshev_points");
    if (cp > 0)
      SUSP_CALL(ctx, crossval_add_set(ctx, r, "%s=%.0f", "fcm.chebyshev_points", ceil(cp * f)));
    SUSP_CALL(ctx, crossval_add_set(ctx, r, "%s=%.17g", "fcm.envelope_tol",
                                    fmin(susp_options_get_real(o, "fcm.envelope_tol"), 1e-12)));
    SUSP_CALL(ctx, crossval_add_set(
                       ctx, r, "%s=%.17g", "fcm.stresslet_tol",
                       fmax(susp_options_get_real(o, "fcm.stresslet_tol") * tol_factor, 1e-14)));
    SUSP_CALL(ctx, crossval_add_set(
                       ctx, r, "%s=%.17g", "fcm.lubrication_tol",
                       fmax(susp_options_get_real(o, "fcm.lubrication_tol") * tol_factor, 1e-14)));
  } else if (strcmp(r->backend, "gmls") == 0) {
    const double sp = susp_options_get_real(o, "gmls.spacing");
    if (sp > 0)
      SUSP_CALL(ctx, crossval_add_set(ctx, r, "%s=%.17g", "gmls.spacing", sp / f));
    else
      SUSP_CALL(ctx, crossval_add_set(
                         ctx, r, "%s=%.0f", "gmls.points_per_side",
                         round((double)susp_options_get_int(o, "gmls.points_per_side") * f)));
    const double rs = susp_options_get_real(o, "gmls.refine_spacing");
    if (rs > 0) SUSP_CALL(ctx, crossval_add_set(ctx, r, "%s=%.17g", "gmls.refine_spacing", rs / f));
    SUSP_CALL(ctx, crossval_add_set(
                       ctx, r, "%s=%.17g", "gmls.solver.tol",
                       fmax(susp_options_get_real(o, "gmls.solver.tol") * tol_factor, 1e-15)));
  } else {
    *none = 1;
  }
  return SUSP_OK;
}

/* ---- what a run solves ------------------------------------------------------------------ */

void crossval_problem(const susp_scene *s, const susp_options *o, crossval_run *r, int *hasimoto) {
  *hasimoto = 0;
  const int channel = s->domain.kind == SUSP_DOMAIN_CHANNEL;
  char where[CROSSVAL_PROBLEM_LEN], shape[CROSSVAL_PROBLEM_LEN] = "";
  snprintf(where, sizeof where, "%s",
           channel ? "channel (no-slip walls at y = 0 and y = H_y, periodic in x and z)"
                   : "triply periodic box");
  const int gmls = strcmp(r->backend, "gmls") == 0;
  if (gmls && susp_options_choice_is(o, "gmls.body_shape", "ellipsoid")) {
    const double *ax = NULL;
    susp_options_get_reals(o, "gmls.body_semi_axes", &ax);
    snprintf(shape, sizeof shape, "; ellipsoids (%g, %g, %g) x radius (gmls.body_shape)", ax[0],
             ax[1], ax[2]);
  } else if (gmls && !susp_options_choice_is(o, "gmls.body_shape", "sphere")) {
    /* the frame shift (crossval_body_volume) still uses the particle sphere's volume */
    snprintf(shape, sizeof shape, "; %s bodies (gmls.body_shape)",
             susp_options_get_choice_word(o, "gmls.body_shape"));
  }
  if (gmls && susp_options_choice_is(o, "gmls.container", "pipe")) {
    snprintf(where, sizeof where, "pipe (gmls.container) of radius %g along %s",
             susp_options_get_real(o, "gmls.container_radius"),
             susp_options_get_choice_word(o, "gmls.pipe_axis"));
  } else if (gmls && !susp_options_choice_is(o, "gmls.container", "none")) {
    snprintf(where, sizeof where, "spherical container (gmls.container), radius %g",
             susp_options_get_real(o, "gmls.container_radius"));
  } else if (gmls) {
    static const char *const faces[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
    const int all = susp_options_list_has(o, "gmls.walls", "all");
    if (susp_options_list_has(o, "gmls.walls", "domain") && !all) {
      *hasimoto = !channel; /* the Hasimoto frame: zero mean fluid velocity */
    } else {
      int w = snprintf(where, sizeof where, "box with no-slip walls on");
      for (int k = 0; k < 6 && w < (int)sizeof where; k++)
        if (all || susp_options_list_has(o, "gmls.walls", faces[k]))
          w += snprintf(where + w, sizeof where - (size_t)w, " %s", faces[k]);
      if (w < (int)sizeof where) snprintf(where + w, sizeof where - (size_t)w, " (gmls.walls)");
    }
  }
  snprintf(r->problem, sizeof r->problem, "%.100s%.58s", where, shape);
}

/* Volume of body i as the run models it: a sphere, or the GMLS ellipsoid radius^3 x a b c. */
static double crossval_body_volume(const susp_scene *s, const susp_options *o,
                                   const crossval_run *r, int i) {
  const double a = s->particles->radius[i];
  double v = 4.0 / 3.0 * M_PI * a * a * a;
  if (strcmp(r->backend, "gmls") == 0 &&
      susp_options_choice_is(o, "gmls.body_shape", "ellipsoid")) {
    const double *ax = NULL;
    susp_options_get_reals(o, "gmls.body_semi_axes", &ax);
    v *= ax[0] * ax[1] * ax[2];
  }
  return v;
}

/* ---- one run ---------------------------------------------------------------------------- */

/* Record the current error as the run's reason (message and hint) and clear it. */
static void crossval_take_reason(susp_ctx *ctx, crossval_run *r, crossval_status st) {
  r->code = susp_error_code_get(ctx);
  const char *hint = susp_error_hint_get(ctx);
  snprintf(r->reason, sizeof r->reason, "%s%s%s", susp_error_message(ctx),
           hint && *hint ? "; hint: " : "", hint ? hint : "");
  r->status = st;
  susp_error_clear(ctx);
}

/* The app arguments of run r: the global ones, then its own settings, then its backend. */
static void crossval_run_args(const susp_app_args *app, const crossval_run *r, char *backend_set,
                              size_t len, susp_app_args *out) {
  *out = *app;
  for (int k = 0; k < r->nsets && out->nsets < 63; k++)
    out->sets[out->nsets++] = r->sets[k];
  snprintf(backend_set, len, "scene.backend=%s", r->backend);
  if (out->nsets < 64) out->sets[out->nsets++] = backend_set;
}

static double crossval_timer(const susp_ctx *ctx, const char *phase) {
  for (int i = 0; i < susp_timer_count(ctx); i++) {
    const susp_timer_entry e = susp_timer_get(ctx, i);
    if (strcmp(e.phase, phase) == 0) return e.seconds;
  }
  return 0.0;
}

/* Put the frame's configuration into the scene (before the backend and the integrator read
 * it); the clock is set on the integrator (crossval_frame_clock). */
static int crossval_frame_place(susp_ctx *ctx, const crossval_frame *fr, susp_scene *scene) {
  susp_particles *p = scene->particles;
  SUSP_CHECK(ctx, fr->n == p->n, SUSP_ERR_INPUT,
             "the frame holds %d particles but the run's case gives %d", fr->n, p->n);
  memcpy(p->pos, fr->pos, 3 * (size_t)p->n * sizeof(double));
  if (fr->quat) memcpy(p->quat, fr->quat, 4 * (size_t)p->n * sizeof(double));
  return SUSP_OK;
}

/* The integrator's clock at the frame's step and time (a fresh start there: no history). */
static int crossval_frame_clock(susp_ctx *ctx, const crossval_frame *fr, const susp_scene *scene,
                                susp_integrator *integ) {
  const size_t n = (size_t)(fr->n > 0 ? fr->n : 1);
  susp_integrator_state st;
  memset(&st, 0, sizeof st);
  st.n = fr->n;
  st.step = st.step0 = fr->step;
  st.time0 = fr->time;
  int rc = susp_calloc(ctx, 6 * n, sizeof(double), &st.hist_vel);
  if (!rc) rc = susp_calloc(ctx, 8 * n, sizeof(double), &st.hist_qdot);
  st.pos = scene->particles->pos;
  st.quat = scene->particles->quat;
  if (!rc) rc = susp_integrator_set_state(integ, &st, scene->time.dt);
  susp_free(&st.hist_vel);
  susp_free(&st.hist_qdot);
  return rc;
}

/* Take r->steps time steps from the evaluated initial state and store each body's
 * displacement (minimum image in periodic directions: a step moves a body far less than half a
 * period) and the clock; the integrator's report is then that of the final state. */
static int crossval_steps(susp_ctx *ctx, const susp_scene *scene, susp_integrator *integ,
                          crossval_run *r) {
  const int n = scene->particles->n;
  double *start = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n * 3 + 1, sizeof(double), &start));
  memcpy(start, susp_integrator_get_state(integ)->pos, (size_t)n * 3 * sizeof(double));
  int rc = SUSP_OK;
  for (long k = 0; !rc && k < r->steps; k++)
    rc = susp_integrator_step(integ);
  if (!rc) rc = susp_integrator_evaluate(integ);
  if (!rc) rc = susp_calloc(ctx, (size_t)n * 3 + 1, sizeof(double), &r->disp);
  if (!rc) {
    const double *pos = susp_integrator_get_state(integ)->pos;
    for (int i = 0; i < n; i++)
      for (int c = 0; c < 3; c++) {
        double d = pos[3 * i + c] - start[3 * i + c];
        const double L = scene->domain.length[c];
        if (scene->domain.periodic[c] && L > 0) d -= L * round(d / L);
        r->disp[3 * i + c] = d;
      }
    r->t_end = susp_integrator_time(integ);
  }
  susp_free(&start);
  return rc;
}

int crossval_solve(susp_ctx *ctx, const susp_app_args *app, const crossval_frame *frame,
                   crossval_run *r, susp_options **keep_opts) {
  char backend_set[64];
  susp_app_args args;
  crossval_run_args(app, r, backend_set, sizeof backend_set, &args);
  susp_options *opts = NULL;
  susp_scene *scene = NULL;
  const susp_backend_entry *row = NULL;
  susp_backend *backend = NULL;
  susp_integrator *integ = NULL;
  SUSP_CALL(ctx, susp_app_load_scene(ctx, &args, &opts, &scene));
  int rc = frame ? crossval_frame_place(ctx, frame, scene) : SUSP_OK;
  if (!rc) rc = susp_backend_select(ctx, opts, scene, &row);
  if (rc && rc == SUSP_ERR_INPUT) {
    crossval_take_reason(ctx, r, CROSSVAL_RUN_SKIPPED);
    rc = 0;
    goto done;
  }
  if (!rc) rc = susp_app_check_unused(&args, opts, row);
  if (!rc) {
    rc = susp_backend_check(ctx, row->ops(), scene, opts);
    if (rc == SUSP_ERR_INPUT) {
      crossval_take_reason(ctx, r, CROSSVAL_RUN_SKIPPED);
      rc = 0;
      goto done;
    }
  }
  if (rc) goto done;
  susp_effects_format(scene->effects, r->effects, sizeof r->effects);
  int hasimoto = 0;
  crossval_problem(scene, opts, r, &hasimoto);
  susp_timer_reset(ctx);
  int srun = susp_backend_setup(ctx, row->ops(), scene, opts, &backend);
  if (!srun) srun = susp_integrator_create(ctx, scene, backend, &integ);
  if (!srun && frame) srun = crossval_frame_clock(ctx, frame, scene, integ);
  if (!srun) srun = susp_integrator_evaluate(integ);
  if (!srun && r->steps > 0) srun = crossval_steps(ctx, scene, integ, r);
  r->setup_s = crossval_timer(ctx, "backend.setup");
  r->mobility_s = crossval_timer(ctx, "backend.mobility");
  if (srun) {
    /* an input error found by the backend's set-up (e.g. memory) still means it cannot run it */
    crossval_take_reason(ctx, r,
                         srun == SUSP_ERR_INPUT ? CROSSVAL_RUN_SKIPPED : CROSSVAL_RUN_FAILED);
    goto done;
  }
  const int n = scene->particles->n;
  const susp_step_report *rep = susp_integrator_report(integ);
  rc = susp_calloc(ctx, (size_t)n * 3, sizeof(double), &r->vel);
  if (!rc) rc = susp_calloc(ctx, (size_t)n * 3, sizeof(double), &r->omega);
  if (!rc && rep->stresslet) rc = susp_calloc(ctx, (size_t)n * 5, sizeof(double), &r->stresslet);
  if (rc) goto done;
  memcpy(r->vel, rep->vel, (size_t)n * 3 * sizeof(double));
  memcpy(r->omega, rep->omega, (size_t)n * 3 * sizeof(double));
  if (rep->stresslet) memcpy(r->stresslet, rep->stresslet, (size_t)n * 5 * sizeof(double));
  r->has_omega = (scene->effects & SUSP_EFFECT_ROTATION) != 0;
  r->stats = rep->stats;
  r->status = CROSSVAL_RUN_OK;
  if (hasimoto)
    crossval_frame_shift(scene, opts, susp_integrator_get_state(integ)->pos,
                         susp_integrator_time(integ), r);
done:
  susp_integrator_destroy(&integ);
  susp_backend_destroy(&backend);
  susp_scene_destroy(&scene);
  if (!rc && keep_opts)
    *keep_opts = opts;
  else
    susp_options_destroy(&opts);
  return rc;
}

void crossval_frame_shift(const susp_scene *scene, const susp_options *opts, const double *pos,
                          double t, crossval_run *r) {
  /* zero mean over the fluid -> zero mean over the box: subtract the box mean of the
   * disturbance, sum_j vol_j (V_j - u_inf(x_j, t)) / L^3 (inside a rigid body the disturbance
   * is V_j - u_inf(x_j) plus terms linear in x - x_j, whose mean over a centred body is zero;
   * before 2026-12-18 the background u_inf(x_j) was left in, wrong in a linear flow by
   * phi times the bodies' mean background velocity) */
  const int n = scene->particles->n;
  const double box = scene->domain.length[0] * scene->domain.length[1] * scene->domain.length[2];
  memset(r->frame_shift, 0, sizeof r->frame_shift);
  for (int i = 0; i < n; i++) {
    const double v = crossval_body_volume(scene, opts, r, i) / box;
    double u[3];
    susp_flow_velocity(&scene->flow, &scene->domain, t, pos + 3 * i, u);
    for (int c = 0; c < 3; c++)
      r->frame_shift[c] += v * (r->vel[3 * i + c] - u[c]);
  }
  for (int i = 0; i < n; i++)
    for (int c = 0; c < 3; c++)
      r->vel[3 * i + c] -= r->frame_shift[c];
  /* the displacement is a linear combination of the steps' velocities, each in the same frame
   * (the bodies' volumes do not change): its shift is the same sum over the displacements */
  if (r->disp) {
    double dshift[3] = {0, 0, 0};
    for (int i = 0; i < n; i++) {
      const double v = crossval_body_volume(scene, opts, r, i) / box;
      for (int c = 0; c < 3; c++)
        dshift[c] += v * r->disp[3 * i + c];
    }
    for (int i = 0; i < n; i++)
      for (int c = 0; c < 3; c++)
        r->disp[3 * i + c] -= dshift[c];
  }
  r->shifted = 1;
}

/* ---- gaps and differences --------------------------------------------------------------- */

void crossval_gaps(const susp_scene *s, crossval_body *b) {
  const susp_particles *p = s->particles;
  const susp_domain *dom = &s->domain;
  for (int i = 0; i < p->n; i++) {
    b[i].gap = INFINITY;
    snprintf(b[i].nearest, sizeof b[i].nearest, "none");
    for (int j = 0; j < p->n; j++) {
      if (j == i) continue;
      double d[3] = {p->pos[3 * j] - p->pos[3 * i], p->pos[3 * j + 1] - p->pos[3 * i + 1],
                     p->pos[3 * j + 2] - p->pos[3 * i + 2]};
      susp_domain_min_image(dom, d);
      const double g = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - p->radius[i] - p->radius[j];
      if (g < b[i].gap) {
        b[i].gap = g;
        snprintf(b[i].nearest, sizeof b[i].nearest, "particle %d", j + 1);
      }
    }
    for (int k = 0; k < 3; k++) /* own periodic image one period away */
      if (dom->periodic[k] && dom->length[k] - 2 * p->radius[i] < b[i].gap) {
        b[i].gap = dom->length[k] - 2 * p->radius[i];
        snprintf(b[i].nearest, sizeof b[i].nearest, "own image along %c", "xyz"[k]);
      }
    if (dom->kind == SUSP_DOMAIN_CHANNEL) {
      const double y = p->pos[3 * i + 1], a = p->radius[i];
      if (y - a < b[i].gap) {
        b[i].gap = y - a;
        snprintf(b[i].nearest, sizeof b[i].nearest, "wall y = 0");
      }
      if (dom->length[1] - y - a < b[i].gap) {
        b[i].gap = dom->length[1] - y - a;
        snprintf(b[i].nearest, sizeof b[i].nearest, "wall y = H_y");
      }
    }
  }
}

/* Norm of quantity q of body i: |v| for vectors, the Frobenius norm of the symmetric traceless
 * stresslet (S33 = -S11 - S22, off-diagonals twice). */
static double crossval_norm(int q, const double *x) {
  if (q != 2) return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  const double s33 = -x[0] - x[3];
  return sqrt(x[0] * x[0] + x[3] * x[3] + s33 * s33 +
              2 * (x[1] * x[1] + x[2] * x[2] + x[4] * x[4]));
}

const double *crossval_quantity(const crossval_run *r, int q) {
  if (q == 3) return r->disp;
  return q == 0 ? r->vel : q == 1 ? (r->has_omega ? r->omega : NULL) : r->stresslet;
}

/* Per-body differences of quantity q between runs A and B into a JSON object. */
json_t *crossval_diff(int q, const crossval_run *A, const crossval_run *B, int n,
                      crossval_diff_summary *sum) {
  const int k = q == 2 ? 5 : 3;
  const double *x = crossval_quantity(A, q), *y = crossval_quantity(B, q);
  double scale = 0.0;
  for (int i = 0; i < n; i++)
    scale = fmax(scale, fmax(crossval_norm(q, x + k * i), crossval_norm(q, y + k * i)));
  json_t *abs_arr = json_array(), *rel_arr = json_array(), *own_arr = json_array();
  memset(sum, 0, sizeof *sum);
  sum->scale = scale;
  double ss = 0.0;
  for (int i = 0; i < n; i++) {
    double d[5];
    for (int c = 0; c < k; c++)
      d[c] = x[k * i + c] - y[k * i + c];
    const double di = crossval_norm(q, d);
    const double own = fmax(crossval_norm(q, x + k * i), crossval_norm(q, y + k * i));
    json_array_append_new(abs_arr, json_real(di));
    json_array_append_new(rel_arr, scale > 0 ? json_real(di / scale) : json_null());
    json_array_append_new(own_arr, own > 0 ? json_real(di / own) : json_null());
    if (di > sum->worst_abs || i == 0) {
      sum->worst_abs = di;
      sum->worst_body = i;
    }
    ss += di * di;
  }
  sum->rms_abs = n ? sqrt(ss / n) : 0.0;
  sum->worst_rel = scale > 0 ? sum->worst_abs / scale : 0.0;
  sum->rms_rel = scale > 0 ? sum->rms_abs / scale : 0.0;
  json_t *o = json_object();
  json_object_set_new(o, "scale", json_real(scale));
  json_object_set_new(o, "worst_abs", json_real(sum->worst_abs));
  json_object_set_new(o, "worst_rel", json_real(sum->worst_rel));
  json_object_set_new(o, "rms_abs", json_real(sum->rms_abs));
  json_object_set_new(o, "rms_rel", json_real(sum->rms_rel));
  json_object_set_new(o, "worst_body", json_integer(sum->worst_body));
  json_object_set_new(o, "abs", abs_arr);
  json_object_set_new(o, "rel", rel_arr);
  json_object_set_new(o, "rel_own", own_arr);
  return o;
}

/* ---- output ----------------------------------------------------------------------------- */

json_t *crossval_run_json(const crossval_run *r, int n) {
  json_t *o = json_object();
  json_object_set_new(o, "label", json_string(r->label));
  json_object_set_new(o, "backend", json_string(r->backend));
  json_object_set_new(o, "reference", json_boolean(r->reference));
  json_object_set_new(o, "status", json_string(crossval_status_name(r->status)));
  json_t *sets = json_array();
  for (int k = 0; k < r->nsets; k++)
    json_array_append_new(sets, json_string(r->sets[k]));
  json_object_set_new(o, "settings", sets);
  if (r->status != CROSSVAL_RUN_OK) {
    json_object_set_new(o, "reason", json_string(r->reason));
    return o;
  }
  json_object_set_new(o, "problem", json_string(r->problem));
  json_object_set_new(o, "effects", json_string(r->effects));
  json_object_set_new(
      o, "frame_shift",
      json_pack("[f,f,f]", r->frame_shift[0], r->frame_shift[1], r->frame_shift[2]));
  json_object_set_new(o, "velocity", susp_app_json_rows(r->vel, n, 3));
  json_object_set_new(o, "angular_velocity",
                      r->has_omega ? susp_app_json_rows(r->omega, n, 3) : json_null());
  json_object_set_new(o, "stresslet",
                      r->stresslet ? susp_app_json_rows(r->stresslet, n, 5) : json_null());
  if (r->disp) {
    json_object_set_new(o, "steps", json_integer(r->steps));
    json_object_set_new(o, "time_end", json_real(r->t_end));
    json_object_set_new(o, "displacement", susp_app_json_rows(r->disp, n, 3));
  }
  json_object_set_new(o, "seconds",
                      json_pack("{s:f,s:f}", "setup", r->setup_s, "mobility", r->mobility_s));
  json_object_set_new(o, "solver",
                      json_pack("{s:s,s:i,s:f}", "reason", susp_solver_reason_name(r->stats.reason),
                                "iterations", r->stats.iterations, "residual", r->stats.residual));
  return o;
}

void crossval_print_runs(const crossval_run *runs, int nruns) {
  printf("%-12s %-6s %-8s %9s %9s %6s  %s\n", "run", "status", "backend", "setup s", "solve s",
         "its", "settings / reason");
  for (int r = 0; r < nruns; r++) {
    const crossval_run *x = &runs[r];
    char sets[512] = "";
    int w = 0;
    for (int k = 0; k < x->nsets && w < (int)sizeof sets; k++)
      w += snprintf(sets + w, sizeof sets - (size_t)w, "%s%s", k ? " " : "", x->sets[k]);
    if (x->status == CROSSVAL_RUN_OK)
      printf("%-12s %-6s %-8s %9.3g %9.3g %6d  %s\n", x->label, "ok", x->backend, x->setup_s,
             x->mobility_s, x->stats.iterations, w ? sets : "(case settings)");
    else
      printf("%-12s %-6s %-8s %9s %9s %6s  %s\n", x->label, crossval_status_name(x->status),
             x->backend, "-", "-", "-", x->reason);
  }
}
