/* Outputs of `susp run` (see run_io.h and docs/output.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "checkpoint.h"
#include "diagnostics.h"
#include "output.h"
#include "run_io.h"
#include "susp_version.h"

struct susp_run_io {
  susp_ctx *ctx;
  const susp_options *opts;
  const susp_scene *scene;
  susp_backend *backend; /* borrowed; called through the front end */
  susp_output *out;
  char *case_text; /* resolved options, owned */
  uint64_t seed;
  char checkpoint_path[1100];
  char summary_path[1100];
  double *profile; /* [nbins][4]: phi, then <u>, <v>, <w> phasic means; owned */
  double *edges;   /* [nbins + 1] */
  long first_step; /* step the run (or restart) began at */
  /* time averages of the particle stress over this run's output frames (docs/output.md) */
  long nstress;              /* frames summed */
  double stress_sum[9];      /* sum of sigma^p [3][3] */
  double hydro_sum[9];       /* sum of its hydrodynamic part */
  double visc_num, visc_den; /* sum sigma_yz gamma, sum mu gamma^2 (frames with gamma != 0) */
  long nvisc;
};

static void run_io_meta(const susp_run_io *io, susp_output_meta *meta) {
  meta->code_version = SUSP_VERSION_STRING;
  meta->git_hash = SUSP_GIT_HASH;
  meta->build_flags = SUSP_BUILD_FLAGS;
  meta->case_text = io->case_text;
  meta->nseeds = 1;
  meta->seeds = &io->seed;
}

int susp_run_io_create(susp_ctx *ctx, const susp_options *opts, const susp_scene *scene,
                       susp_backend *backend, susp_run_io **out) {
  susp_run_io *io = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *io, &io));
  io->ctx = ctx;
  io->opts = opts;
  io->scene = scene;
  io->backend = backend;
  io->seed = scene->seed;
  snprintf(io->checkpoint_path, sizeof io->checkpoint_path, "%s/checkpoint.h5", scene->out_dir);
  snprintf(io->summary_path, sizeof io->summary_path, "%s/summary.json", scene->out_dir);
  io->case_text = susp_options_resolved_text(opts);
  int rc = io->case_text ? SUSP_OK : SUSP_ERR_MEMORY;
  const int nb = scene->profile_bins;
  if (!rc) rc = susp_calloc(ctx, 4 * (size_t)nb, sizeof(double), &io->profile);
  if (!rc) rc = susp_calloc(ctx, (size_t)nb + 1, sizeof(double), &io->edges);
  susp_output_meta meta;
  run_io_meta(io, &meta);
  if (!rc) rc = susp_output_create(ctx, scene->out_dir, &meta, &io->out);
  if (!rc) rc = susp_output_particle_info(io->out, scene->particles);
  if (rc) {
    susp_run_io_destroy(&io);
    return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, "creating the run's outputs");
  }
  susp_diag_profile_edges(&scene->domain, nb, io->edges);
  *out = io;
  return SUSP_OK;
}

void susp_run_io_destroy(susp_run_io **io) {
  if (!io || !*io) return;
  susp_output_close(&(*io)->out);
  free((*io)->case_text);
  susp_free(&(*io)->profile);
  susp_free(&(*io)->edges);
  susp_free(io);
}

const char *susp_run_io_checkpoint_path(const susp_run_io *io) {
  return io->checkpoint_path;
}

/* Volume fraction (seed eq. 5.1.1) and phasic mean velocity (eqs. 2.1.22-23) across y. */
static int output_profiles(susp_run_io *io, const susp_integrator *integ, long step, double t) {
  const susp_scene *s = io->scene;
  const susp_integrator_state *st = susp_integrator_get_state(integ);
  const susp_step_report *rep = susp_integrator_report(integ);
  const int nb = s->profile_bins;
  double *phi = io->profile, *gchi = io->profile + nb; /* [nb] and [nb][3] */
  SUSP_CALL(io->ctx, susp_diag_volume_fraction(io->ctx, &s->domain, st->n, st->pos,
                                               s->particles->radius, nb, phi));
  SUSP_CALL(io->ctx,
            susp_output_profile(io->out, "volume_fraction", "1", step, t, nb, 1, io->edges, phi));
  if (!rep->vel) return SUSP_OK;
  double *mean = NULL;
  SUSP_CALL(io->ctx, susp_calloc(io->ctx, 3 * (size_t)nb, sizeof(double), &mean));
  int rc = susp_diag_phasic_average(io->ctx, &s->domain, st->n, st->pos, s->particles->radius, 3,
                                    rep->vel, nb, gchi, mean, phi);
  if (!rc)
    rc = susp_output_profile(io->out, "particle_velocity", "a/time", step, t, nb, 3, io->edges,
                             mean);
  susp_free(&mean);
  return rc;
}

/* Shear rate du_z/dy of the background flow at the domain centre at time t (Couette, linear
 * flows; 0 for Poiseuille, whose shear rate vanishes there, and for no flow). */
static double run_io_shear_rate(const susp_scene *s, double t) {
  const double c[3] = {0.5 * s->domain.length[0], 0.5 * s->domain.length[1],
                       0.5 * s->domain.length[2]};
  double g[9];
  susp_flow_gradient(&s->flow, &s->domain, t, c, g);
  return g[7]; /* du_z/dy */
}

/* Particle stress of the frame (seed eqs. 2.1.19-2.1.21, susp_diag_particle_stress): the
 * tensors, the relative viscosity (eq. 2.2.5) where the flow has a shear rate, and the sums of
 * the run's time averages. */
static int output_stress(susp_run_io *io, const susp_step_report *rep, long step, double t) {
  const susp_scene *s = io->scene;
  susp_diag_stress ds;
  SUSP_CALL(io->ctx, susp_diag_particle_stress(io->ctx, &s->domain, s->particles->n, rep->stresslet,
                                               rep->stresslet_lub, rep->contact_stress, &ds));
  const size_t d33[2] = {3, 3};
  SUSP_CALL(io->ctx, susp_output_tensor(io->out, "particle_stress", "force/area", step, t, 2, d33,
                                        ds.total));
  SUSP_CALL(io->ctx, susp_output_tensor(io->out, "particle_stress_hydrodynamic", "force/area", step,
                                        t, 2, d33, ds.hydro));
  if (rep->stresslet_lub) /* runs with stresslets and lubrication: the part of hydro it holds */
    SUSP_CALL(io->ctx, susp_output_tensor(io->out, "particle_stress_lubrication", "force/area",
                                          step, t, 2, d33, ds.lubrication));
  for (int q = 0; q < 9; q++) {
    io->stress_sum[q] += ds.total[q];
    io->hydro_sum[q] += ds.hydro[q];
  }
  io->nstress++;
  const double gamma = run_io_shear_rate(s, t), mu = s->viscosity;
  const double mur = susp_diag_relative_viscosity(&ds, mu, gamma);
  if (isfinite(mur)) {
    SUSP_CALL(io->ctx, susp_output_scalar(io->out, "relative_viscosity", "1", step, t, mur));
    io->visc_num += ds.total[5] * gamma;
    io->visc_den += mu * gamma * gamma;
    io->nvisc++;
  }
  return SUSP_OK;
}

int susp_run_io_output(susp_run_io *io, const susp_integrator *integ) {
  const susp_integrator_state *st = susp_integrator_get_state(integ);
  const susp_step_report *rep = susp_integrator_report(integ);
  const double t = susp_integrator_time(integ);
  susp_timer_start(io->ctx, "output");
  /* the report holds velocities at the start of the last step; positions are after it, so a
   * frame pairs each configuration with the velocities evaluated there only at step 0. */
  susp_output_frame fr = {st->step, t,          st->n,      st->pos,       st->quat,
                          rep->vel, rep->omega, rep->force, rep->stresslet};
  int rc = susp_output_frame_write(io->out, &fr);
  const size_t d33[2] = {3, 3};
  if (!rc)
    rc = susp_output_scalar(io->out, "contact_pressure", "force/area", st->step, t,
                            rep->contact_pressure);
  if (!rc)
    rc = susp_output_tensor(io->out, "contact_stress", "force/area", st->step, t, 2, d33,
                            rep->contact_stress);
  if (!rc)
    rc = susp_output_scalar(io->out, "coordination_number", "1", st->step, t,
                            st->n ? 2.0 * rep->contacts / st->n : 0.0);
  if (!rc)
    rc = susp_output_scalar(io->out, "min_gap", "abar", st->step, t,
                            rep->contacts || rep->min_gap < 1e300 ? rep->min_gap : -1.0);
  if (!rc) rc = output_stress(io, rep, st->step, t);
  if (!rc && io->scene->domain.kind == SUSP_DOMAIN_CHANNEL)
    rc = output_profiles(io, integ, st->step, t);
  if (!rc && io->scene->fields_stride > 0) /* the fields of the solve that gave this frame */
    rc = susp_backend_write_fields(io->backend, io->out, st->step, t, io->scene->fields_stride);
  if (!rc) rc = susp_output_flush(io->out); /* this output step's diagnostics survive a kill */
  susp_timer_stop(io->ctx, "output");
  if (rc) return susp_error_trace(io->ctx, rc, __FILE__, __LINE__, __func__, "writing run.h5");
  return SUSP_OK;
}

/* Checkpoint layout (see docs/output.md): state/{step,step0,time0,nhist,pos,quat,hist_vel,
 * hist_qdot}, the step controller state/{substep,level,since_change,accepted,rejected},
 * run/{dt,n,case,git}, the case fingerprint case/{domain_kind,domain_length,radius} (what a
 * restart must match), backend/warm_start (if the backend has one: the one the evaluation of
 * the saved state started from, susp_integrator_warm_start). */
static int checkpoint_fill(susp_run_io *io, const susp_integrator *integ, susp_checkpoint *ck) {
  susp_ctx *ctx = io->ctx;
  const susp_integrator_state *st = susp_integrator_get_state(integ);
  const size_t n = (size_t)st->n;
  const size_t d3[2] = {n, 3}, d4[2] = {n, 4}, h3[3] = {2, n, 3}, h4[3] = {2, n, 4};
  SUSP_CALL(ctx, susp_checkpoint_set_long(ck, "state/step", st->step));
  SUSP_CALL(ctx, susp_checkpoint_set_long(ck, "state/step0", st->step0));
  SUSP_CALL(ctx, susp_checkpoint_set_real(ck, "state/time0", st->time0));
  SUSP_CALL(ctx, susp_checkpoint_set_long(ck, "state/nhist", st->nhist));
  SUSP_CALL(ctx, susp_checkpoint_set_double(ck, "state/pos", 2, d3, st->pos));
  SUSP_CALL(ctx, susp_checkpoint_set_double(ck, "state/quat", 2, d4, st->quat));
  SUSP_CALL(ctx, susp_checkpoint_set_double(ck, "state/hist_vel", 3, h3, st->hist_vel));
  SUSP_CALL(ctx, susp_checkpoint_set_double(ck, "state/hist_qdot", 3, h4, st->hist_qdot));
  SUSP_CALL(ctx, susp_checkpoint_set_long(ck, "state/substep", st->substep));
  SUSP_CALL(ctx, susp_checkpoint_set_long(ck, "state/level", st->level));
  SUSP_CALL(ctx, susp_checkpoint_set_long(ck, "state/since_change", st->since_change));
  SUSP_CALL(ctx, susp_checkpoint_set_long(ck, "state/accepted", st->accepted));
  SUSP_CALL(ctx, susp_checkpoint_set_long(ck, "state/rejected", st->rejected));
  const susp_domain *dom = &io->scene->domain;
  const size_t d1[1] = {3}, dn[1] = {n};
  SUSP_CALL(ctx, susp_checkpoint_set_long(ck, "case/domain_kind", (int64_t)dom->kind));
  SUSP_CALL(ctx, susp_checkpoint_set_double(ck, "case/domain_length", 1, d1, dom->length));
  SUSP_CALL(ctx,
            susp_checkpoint_set_double(ck, "case/radius", 1, dn, io->scene->particles->radius));
  SUSP_CALL(ctx, susp_checkpoint_set_real(ck, "run/dt", io->scene->time.dt));
  SUSP_CALL(ctx, susp_checkpoint_set_long(ck, "run/n", st->n));
  SUSP_CALL(ctx, susp_checkpoint_set_string(ck, "run/git", SUSP_GIT_HASH));
  char *text = susp_options_resolved_text(io->opts);
  SUSP_CHECK(ctx, text, SUSP_ERR_MEMORY, "out of memory");
  int rc = susp_checkpoint_set_string(ck, "run/case", text);
  free(text);
  SUSP_CALL(ctx, rc);
  int nw = 0;
  const double *w = NULL;
  /* the warm start the saved state's evaluation started from (bit-identical restarts) */
  susp_integrator_warm_start(integ, &nw, &w);
  if (nw == 0) SUSP_CALL(ctx, susp_backend_warm_start_get(io->backend, &nw, &w));
  const size_t dw[1] = {(size_t)nw};
  if (nw > 0) SUSP_CALL(ctx, susp_checkpoint_set_double(ck, "backend/warm_start", 1, dw, w));
  return SUSP_OK;
}

int susp_run_io_checkpoint(susp_run_io *io, const susp_integrator *integ) {
  susp_checkpoint *ck = NULL;
  susp_timer_start(io->ctx, "checkpoint");
  SUSP_CALL(io->ctx, susp_checkpoint_create(io->ctx, &ck));
  int rc = checkpoint_fill(io, integ, ck);
  if (!rc) rc = susp_checkpoint_write(ck, io->checkpoint_path);
  susp_checkpoint_destroy(&ck);
  susp_timer_stop(io->ctx, "checkpoint");
  if (rc) return susp_error_trace(io->ctx, rc, __FILE__, __LINE__, __func__, io->checkpoint_path);
  return SUSP_OK;
}

/* The checkpoint must come from this case's geometry: domain kind and size, particle count and
 * radii (a restart may change dt, forces, steps..., not the particles or the box). */
static int restart_fingerprint(susp_run_io *io, const susp_checkpoint *ck, const char *path) {
  susp_ctx *ctx = io->ctx;
  const susp_scene *s = io->scene;
  const char *hint = "restart with the case (domain, particles) that wrote the checkpoint";
  int64_t kind = -1;
  int rank = 0;
  size_t dims[SUSP_H5_MAX_RANK];
  const double *len = NULL, *radius = NULL;
  int rc = susp_checkpoint_get_long(ck, "case/domain_kind", &kind);
  if (!rc) rc = susp_checkpoint_get_double(ck, "case/domain_length", &rank, dims, &len);
  if (!rc && (rank != 1 || dims[0] != 3))
    rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                          "checkpoint entry case/domain_length is not 3 numbers");
  if (!rc) rc = susp_checkpoint_get_double(ck, "case/radius", &rank, dims, &radius);
  if (rc) {
    susp_error_hint(ctx, "the checkpoint has no case fingerprint (case/*): it was not written by "
                         "this version of susp run");
    return rc;
  }
  if (kind != (int64_t)s->domain.kind) {
    rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                          "'%s' was written for a %s domain, the case is a %s", path,
                          kind == SUSP_DOMAIN_CHANNEL ? "channel" : "periodic",
                          s->domain.kind == SUSP_DOMAIN_CHANNEL ? "channel" : "periodic box");
    susp_error_hint(ctx, "%s", hint);
    return rc;
  }
  for (int k = 0; k < 3; k++)
    if (len[k] != s->domain.length[k]) {
      rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                            "'%s' was written for domain.length = %g, %g, %g, the case has "
                            "%g, %g, %g",
                            path, len[0], len[1], len[2], s->domain.length[0], s->domain.length[1],
                            s->domain.length[2]);
      susp_error_hint(ctx, "%s", hint);
      return rc;
    }
  SUSP_CHECK(ctx, rank == 1 && dims[0] == (size_t)s->particles->n, SUSP_ERR_INPUT,
             "'%s': case/radius holds %zu radii, the case %d particles", path,
             rank == 1 ? dims[0] : 0, s->particles->n);
  for (int i = 0; i < s->particles->n; i++)
    if (radius[i] != s->particles->radius[i]) {
      rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                            "'%s': particle %d has radius %.17g in the checkpoint, %.17g in the "
                            "case",
                            path, i, radius[i], s->particles->radius[i]);
      susp_error_hint(ctx, "%s", hint);
      return rc;
    }
  return SUSP_OK;
}

/* An optional int64 entry (checkpoints without the step controller's entries: 0). */
static int get_long_or(const susp_checkpoint *ck, const char *name, int64_t dflt, int64_t *v) {
  *v = dflt;
  return susp_checkpoint_has(ck, name) ? susp_checkpoint_get_long(ck, name, v) : SUSP_OK;
}

static int restart_read(susp_run_io *io, const susp_checkpoint *ck, const char *path,
                        susp_integrator *integ) {
  susp_ctx *ctx = io->ctx;
  int64_t n = 0, step = 0, step0 = 0, nhist = 0, substep = 0, level = 0, since = 0, acc = 0,
          rej = 0;
  double dt = 0.0, time0 = 0.0;
  SUSP_CALL(ctx, susp_checkpoint_get_long(ck, "run/n", &n));
  SUSP_CHECK(
      ctx, n == io->scene->particles->n, SUSP_ERR_INPUT,
      "the checkpoint holds %lld particles, the case %d: restart with the case that wrote it",
      (long long)n, io->scene->particles->n);
  SUSP_CALL(ctx, restart_fingerprint(io, ck, path));
  SUSP_CALL(ctx, susp_checkpoint_get_long(ck, "state/step", &step));
  SUSP_CALL(ctx, susp_checkpoint_get_long(ck, "state/step0", &step0));
  SUSP_CALL(ctx, susp_checkpoint_get_long(ck, "state/nhist", &nhist));
  SUSP_CALL(ctx, susp_checkpoint_get_real(ck, "state/time0", &time0));
  SUSP_CALL(ctx, susp_checkpoint_get_real(ck, "run/dt", &dt));
  SUSP_CALL(ctx, get_long_or(ck, "state/substep", 0, &substep));
  SUSP_CALL(ctx, get_long_or(ck, "state/level", 0, &level));
  SUSP_CALL(ctx, get_long_or(ck, "state/since_change", 0, &since));
  SUSP_CALL(ctx, get_long_or(ck, "state/accepted", 0, &acc));
  SUSP_CALL(ctx, get_long_or(ck, "state/rejected", 0, &rej));
  SUSP_CHECK(ctx, isfinite(dt) && dt > 0.0 && isfinite(time0), SUSP_ERR_INPUT,
             "'%s' holds run/dt = %g and state/time0 = %g: not a valid state", path, dt, time0);
  SUSP_CHECK(ctx, level >= 0 && level <= SUSP_INTEGRATOR_TICK_BITS && nhist >= 0 && nhist <= 2,
             SUSP_ERR_INPUT, "'%s' holds state/level = %lld, state/nhist = %lld: not a valid state",
             path, (long long)level, (long long)nhist);
  const long steps = io->scene->time.steps;
  if (step > steps || (step == steps && substep == 0)) {
    int rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                              "'%s' is at step %lld, the case ends at time.steps = %ld: nothing "
                              "to do",
                              path, (long long)step, steps);
    susp_error_hint(ctx, "raise time.steps (e.g. --set time.steps=%lld) to continue the run",
                    (long long)step + steps);
    return rc;
  }
  const susp_integrator_state *cur = susp_integrator_get_state(integ);
  susp_integrator_state st = *cur; /* borrow the integrator's arrays' shapes, fill copies */
  const size_t m = (size_t)n;
  double *buf = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 22 * m + 1, sizeof(double), &buf));
  st.pos = buf;
  st.quat = buf + 3 * m;
  st.hist_vel = buf + 7 * m;
  st.hist_qdot = buf + 13 * m;
  st.step = (long)step;
  st.step0 = (long)step0;
  st.time0 = time0;
  st.nhist = (int)nhist;
  st.substep = substep;
  st.level = (int)level;
  st.since_change = (long)since;
  st.accepted = (long)acc;
  st.rejected = (long)rej;
  int rc = susp_checkpoint_copy_double(ck, "state/pos", 3 * m, st.pos);
  if (!rc) rc = susp_checkpoint_copy_double(ck, "state/quat", 4 * m, st.quat);
  if (!rc) rc = susp_checkpoint_copy_double(ck, "state/hist_vel", 6 * m, st.hist_vel);
  if (!rc) rc = susp_checkpoint_copy_double(ck, "state/hist_qdot", 8 * m, st.hist_qdot);
  for (size_t k = 0; !rc && k < 14 * m; k++) /* history (positions: verify below) */
    if (!isfinite(st.hist_vel[k]))
      rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                            "'%s': the velocity history holds a non-finite value", path);
  if (!rc) { /* the state must be a valid configuration: finite, inside, no overlap */
    rc = susp_integrator_verify(integ, &st);
    if (rc) {
      char why[900];
      snprintf(why, sizeof why, "%s", susp_error_message(ctx));
      rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                            "'%s' is not a valid state of the case: %s", path, why);
      susp_error_hint(ctx, "a checkpoint written by susp run is verified clean: this one is "
                           "damaged or edited");
    }
  }
  if (!rc) rc = susp_integrator_set_state(integ, &st, dt);
  susp_free(&buf);
  SUSP_CALL(ctx, rc);
  if (susp_checkpoint_has(ck, "backend/warm_start")) {
    int rank = 0;
    size_t dims[SUSP_H5_MAX_RANK];
    const double *w = NULL;
    SUSP_CALL(ctx, susp_checkpoint_get_double(ck, "backend/warm_start", &rank, dims, &w));
    for (size_t k = 0; k < dims[0]; k++)
      SUSP_CHECK(ctx, isfinite(w[k]), SUSP_ERR_INPUT,
                 "'%s': backend/warm_start holds a non-finite value", path);
    if (dt == io->scene->time.dt)
      SUSP_CALL(ctx, susp_backend_warm_start_set(io->backend, (int)dims[0], w));
  }
  susp_log_info(ctx, "restarting at step %ld (t = %g)", st.step, susp_integrator_time(integ));
  return SUSP_OK;
}

int susp_run_io_restart(susp_run_io *io, const char *path, susp_integrator *integ) {
  susp_checkpoint *ck = NULL;
  int rc = susp_checkpoint_read(io->ctx, path, &ck);
  if (rc) { /* a missing or unreadable checkpoint is bad input, found before any work */
    char why[1024];
    snprintf(why, sizeof why, "%s", susp_error_message(io->ctx));
    rc = susp_error_raise(io->ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                          "cannot restart from '%s': %s", path, why);
    susp_error_hint(io->ctx, "--restart needs a checkpoint.h5 written by susp run");
    return rc;
  }
  rc = restart_read(io, ck, path, integ);
  susp_checkpoint_destroy(&ck);
  io->first_step = susp_integrator_get_state(integ)->step;
  if (rc) return susp_error_trace(io->ctx, rc, __FILE__, __LINE__, __func__, path);
  return SUSP_OK;
}

int susp_run_io_checkpoint_step(susp_ctx *ctx, const char *path, long *step) {
  susp_checkpoint *ck = NULL;
  int rc = susp_checkpoint_read(ctx, path, &ck);
  int64_t s = 0;
  if (!rc) rc = susp_checkpoint_get_long(ck, "state/step", &s);
  susp_checkpoint_destroy(&ck);
  if (rc) {
    char why[1024];
    snprintf(why, sizeof why, "%s", susp_error_message(ctx));
    rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                          "cannot restart from '%s': %s", path, why);
    susp_error_hint(ctx, "--restart needs a checkpoint.h5 written by susp run");
    return rc;
  }
  *step = (long)s;
  return SUSP_OK;
}

/* summary.json: what was computed, what it cost, solver statistics, final diagnostics. */
static int summary_fill(susp_run_io *io, const susp_integrator *integ, int exit_code,
                        susp_summary *sm) {
  susp_ctx *ctx = io->ctx;
  const susp_scene *s = io->scene;
  const susp_integrator_state *st = susp_integrator_get_state(integ);
  const susp_step_report *rep = susp_integrator_report(integ);
  SUSP_CALL(ctx, susp_summary_set_string(sm, "scene.name", s->name));
  SUSP_CALL(ctx, susp_summary_set_string(sm, "scene.backend", s->backend));
  SUSP_CALL(ctx, susp_summary_set_string(sm, "scene.backend_reason", s->backend_reason));
  SUSP_CALL(ctx, susp_summary_set_number(sm, "scene.tolerance", s->tolerance));
  if (s->predicted_error > 0) { /* scene.backend = auto (app/plan.h): at the case's settings */
    SUSP_CALL(ctx, susp_summary_set_number(sm, "scene.predicted_error", s->predicted_error));
    SUSP_CALL(
        ctx, susp_summary_set_number(sm, "scene.predicted_seconds_per_step", s->predicted_seconds));
    SUSP_CALL(ctx,
              susp_summary_set_number(sm, "scene.predicted_memory_bytes", s->predicted_memory));
  }
  SUSP_CALL(ctx, susp_summary_set_int(sm, "scene.particles", st->n));
  SUSP_CALL(ctx, susp_summary_set_int(sm, "scene.mpi_ranks", susp_ctx_size(ctx)));
  SUSP_CALL(ctx, susp_summary_set_numbers(sm, "scene.domain_length", 3, s->domain.length));
  for (int i = 0; i < SUSP_NEFFECTS; i++)
    if (s->effects & (1u << i))
      SUSP_CALL(ctx, susp_summary_append_string(sm, "effects", susp_effect_name(i)));
  if (!s->effects) SUSP_CALL(ctx, susp_summary_set_numbers(sm, "effects", 0, NULL));
  SUSP_CALL(ctx, susp_summary_set_int(sm, "run.exit_code", exit_code));
  SUSP_CALL(ctx, susp_summary_set_int(sm, "run.first_step", io->first_step));
  SUSP_CALL(ctx, susp_summary_set_int(sm, "run.last_step", st->step));
  SUSP_CALL(ctx, susp_summary_set_number(sm, "run.time", susp_integrator_time(integ)));
  SUSP_CALL(ctx, susp_summary_set_number(sm, "run.dt", s->time.dt));
  SUSP_CALL(ctx, susp_summary_set_number(sm, "run.dt_last", susp_integrator_dt(integ)));
  SUSP_CALL(ctx, susp_summary_set_int(sm, "run.steps_accepted", st->accepted));
  SUSP_CALL(ctx, susp_summary_set_int(sm, "run.steps_rejected", st->rejected));
  SUSP_CALL(ctx, susp_backend_summary(io->backend, sm));
  SUSP_CALL(ctx, susp_summary_set_int(sm, "solver.solves", rep->stats.solves));
  SUSP_CALL(ctx, susp_summary_set_int(sm, "solver.total_iterations", rep->stats.total_iterations));
  SUSP_CALL(ctx, susp_summary_set_int(sm, "solver.last_iterations", rep->stats.iterations));
  SUSP_CALL(ctx, susp_summary_set_number(sm, "solver.last_residual", rep->stats.residual));
  SUSP_CALL(ctx,
            susp_summary_set_number(sm, "diagnostics.contact_pressure", rep->contact_pressure));
  SUSP_CALL(ctx,
            susp_summary_set_numbers(sm, "diagnostics.contact_stress", 9, rep->contact_stress));
  SUSP_CALL(ctx, susp_summary_set_int(sm, "diagnostics.contacts", rep->contacts));
  SUSP_CALL(ctx, susp_summary_set_number(sm, "diagnostics.coordination_number",
                                         st->n ? 2.0 * rep->contacts / st->n : 0.0));
  /* over all pairs of the final state, not only those the contact search saw: null (JSON)
   * only when there is no pair at all (fewer than two particles) */
  double gap = 0.0;
  int has_gap = 0;
  SUSP_CALL(ctx, susp_diag_min_gap(ctx, &s->domain, st->n, st->pos, s->particles->radius, &gap,
                                   &has_gap));
  if (has_gap)
    SUSP_CALL(ctx, susp_summary_set_number(sm, "diagnostics.min_gap", gap));
  else
    SUSP_CALL(ctx, susp_summary_set_null(sm, "diagnostics.min_gap"));
  /* particle stress: the last frame's and the means over this run's output frames; the mean
   * relative viscosity is the least-squares fit of sigma_yz = (mu_r - 1) mu gamma over the
   * frames with a shear rate (the plain ratio in steady shear, defined in oscillating shear) */
  susp_diag_stress ds;
  SUSP_CALL(ctx, susp_diag_particle_stress(ctx, &s->domain, st->n, rep->stresslet,
                                           rep->stresslet_lub, rep->contact_stress, &ds));
  SUSP_CALL(ctx, susp_summary_set_numbers(sm, "diagnostics.particle_stress", 9, ds.total));
  SUSP_CALL(ctx,
            susp_summary_set_numbers(sm, "diagnostics.particle_stress_hydrodynamic", 9, ds.hydro));
  if (rep->stresslet_lub)
    SUSP_CALL(ctx, susp_summary_set_numbers(sm, "diagnostics.particle_stress_lubrication", 9,
                                            ds.lubrication));
  SUSP_CALL(ctx, susp_summary_set_int(sm, "diagnostics.stress_frames", io->nstress));
  double mean[9], hmean[9];
  for (int q = 0; q < 9; q++) {
    mean[q] = io->nstress ? io->stress_sum[q] / io->nstress : 0.0;
    hmean[q] = io->nstress ? io->hydro_sum[q] / io->nstress : 0.0;
  }
  SUSP_CALL(ctx, susp_summary_set_numbers(sm, "diagnostics.particle_stress_mean", 9, mean));
  SUSP_CALL(
      ctx, susp_summary_set_numbers(sm, "diagnostics.particle_stress_hydrodynamic_mean", 9, hmean));
  const double mur = susp_diag_relative_viscosity(
      &ds, s->viscosity, run_io_shear_rate(s, susp_integrator_time(integ)));
  if (isfinite(mur))
    SUSP_CALL(ctx, susp_summary_set_number(sm, "diagnostics.relative_viscosity", mur));
  else
    SUSP_CALL(ctx, susp_summary_set_null(sm, "diagnostics.relative_viscosity"));
  if (io->nvisc > 0 && io->visc_den > 0.0)
    SUSP_CALL(ctx, susp_summary_set_number(sm, "diagnostics.relative_viscosity_mean",
                                           1.0 + io->visc_num / io->visc_den));
  else
    SUSP_CALL(ctx, susp_summary_set_null(sm, "diagnostics.relative_viscosity_mean"));
  SUSP_CALL(ctx, susp_summary_add_timers(sm, ctx));
  return SUSP_OK;
}

/* A few lines for the terminal: where the results are and what the last state looks like. */
static void finish_print(const susp_run_io *io, const susp_integrator *integ) {
  if (susp_ctx_rank(io->ctx) != 0) return;
  const susp_integrator_state *st = susp_integrator_get_state(integ);
  const susp_step_report *rep = susp_integrator_report(integ);
  double mean[3] = {0, 0, 0};
  for (int i = 0; i < st->n; i++)
    for (int k = 0; k < 3; k++)
      mean[k] += rep->vel ? rep->vel[3 * i + k] / st->n : 0.0;
  fprintf(stderr,
          "susp: summary: %d particles, step %ld, t = %g; mean velocity (%.6g, %.6g, %.6g)\n",
          st->n, st->step, susp_integrator_time(integ), mean[0], mean[1], mean[2]);
  fprintf(stderr, "susp: summary: %d contacts (coordination %.3g), contact pressure %.6g%s",
          rep->contacts, st->n ? 2.0 * rep->contacts / st->n : 0.0, rep->contact_pressure,
          rep->min_gap < 1e300 ? "" : "\n");
  if (rep->min_gap < 1e300) fprintf(stderr, ", min gap %.3g abar\n", rep->min_gap);
  fprintf(stderr, "susp: results in %s/ (run.h5, run.xdmf, summary.json, checkpoint.h5)\n",
          io->scene->out_dir);
}

int susp_run_io_finish(susp_run_io *io, const susp_integrator *integ, int exit_code) {
  susp_output_meta meta;
  run_io_meta(io, &meta);
  susp_summary *sm = NULL;
  SUSP_CALL(io->ctx, susp_summary_create(io->ctx, &meta, &sm));
  int rc = summary_fill(io, integ, exit_code, sm);
  if (!rc) rc = susp_summary_write(sm, io->summary_path);
  susp_summary_destroy(&sm);
  if (!rc) rc = susp_output_flush(io->out);
  if (rc) return susp_error_trace(io->ctx, rc, __FILE__, __LINE__, __func__, io->summary_path);
  if (exit_code == 0) finish_print(io, integ);
  return SUSP_OK;
}
