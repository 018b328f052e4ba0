#include "integrate.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "neighbor.h"
#include "partition.h"

/* Verlet skin of the displacement cap's pair list (units of a): the cap's search extents
 * a_i + D / f change every step; the list is rebuilt when they or the particles move by more
 * than half of it (neighbor.h). */
static const double CAP_SKIN = 0.5;

enum { LOG_REJECTIONS = 20 }; /* rejections logged one by one; later ones every 1000th */

struct susp_integrator {
  susp_ctx *ctx;
  const susp_scene *scene;
  susp_backend *backend; /* set up, borrowed; called through the front end (backend.h) */
  susp_contact *contact; /* contact forces and overlap detection, owned */
  susp_neighbor *cap_nb; /* pair list of the displacement cap, owned */
  int n;
  int rotation;
  susp_integrator_state st;
  /* work arrays, all owned */
  double *force, *torque;        /* [n][3] loads at the evaluation point */
  double *contact_force;         /* [n][3] contact part of force */
  double *contact_torque;        /* [n][3] contact part of torque (shaped bodies), or NULL */
  double *vel, *omega;           /* [n][3] velocities at the evaluation point */
  double *qdot;                  /* [n][4] dq/dt at the evaluation point */
  double *stresslet;             /* [n][5] or NULL */
  double *stresslet_lub;         /* [n][5] its lubrication part, or NULL (no lubrication) */
  double *stage_pos;             /* [n][3] RK stage positions */
  double *stage_quat;            /* [n][4] */
  double *k1v, *k2v, *k3v;       /* [n][3] RK stage velocities */
  double *k1q, *k2q, *k3q;       /* [n][4] */
  double *new_pos, *new_quat;    /* candidate state of a step */
  double *rep_omega, *rep_force; /* [n][3] copies at the start of the step, for the report */
  double *rep_stresslet;         /* [n][5] or NULL */
  double *rep_stresslet_lub;     /* [n][5] or NULL */
  double *cap_ext;               /* [n] query extents of the displacement cap */
  double *warm, *warm_try;       /* backend warm start before the evaluation of the current
                                    state / of the candidate; [warm_cap], owned */
  int nwarm, nwarm_try, warm_cap;
  int k1_valid; /* k1v/k1q/report hold the velocities at the current state */
  susp_step_report report;
  susp_solver_stats stats;
};

/* ---- loads and velocities ------------------------------------------------------------------ */

/* Contact forces (and, for shaped bodies, torques) at positions pos and orientations quat
 * (overlaps are detected even without the contact effects). */
static int integrate_contact(susp_integrator *it, const double *pos, const double *quat) {
  susp_particles view = *it->scene->particles; /* same particles at the stage positions */
  view.pos = (double *)pos;
  view.quat = (double *)quat;
  susp_contact_stats cs;
  susp_timer_start(it->ctx, "contact");
  int rc =
      susp_contact_compute_torque(it->contact, &view, it->contact_force, it->contact_torque, &cs);
  susp_timer_stop(it->ctx, "contact");
  if (rc) return susp_error_trace(it->ctx, rc, __FILE__, __LINE__, __func__, "contact forces");
  it->report.contacts = (int)cs.npairs;
  it->report.min_gap = cs.min_gap;
  it->report.contact_pressure = cs.pressure;
  memcpy(it->report.contact_stress, cs.stress, sizeof cs.stress);
  const double floor_gap = it->scene->time.min_gap;
  if (floor_gap > 0.0 && cs.min_gap < floor_gap) {
    int code = susp_error_raise(it->ctx, SUSP_ERR_STEP, __FILE__, __LINE__, __func__,
                                "a pair gap of %.3g (normalised) fell below time.min_gap = %g at "
                                "step %ld: the step is too large for the contact stiffness",
                                cs.min_gap, floor_gap, it->st.step);
    susp_error_hint(it->ctx, "reduce time.dt (or allow more halvings, time.max_halvings); a "
                             "softer contact (smaller contact.F_ref) allows larger steps, and a "
                             "lower time.min_gap accepts closer pairs");
    return code;
  }
  return SUSP_OK;
}

static int integrate_loads(susp_integrator *it, const double *pos, const double *quat, double t) {
  const susp_particles *p = it->scene->particles;
  const int n = it->n;
  (void)t;
  SUSP_CALL(it->ctx, integrate_contact(it, pos, quat));
  susp_timer_start(it->ctx, "forces");
  const int external = (it->scene->effects & SUSP_EFFECT_EXTERNAL_FORCE) != 0;
  for (int m = 0; m < 3 * n; m++)
    it->force[m] = (external ? p->force_ext[m] : 0.0) + it->contact_force[m];
  if (it->rotation)
    for (int m = 0; m < 3 * n; m++)
      it->torque[m] = external ? p->torque_ext[m] : 0.0;
  if (it->rotation && it->contact_torque) /* shaped bodies: r x F about each centre */
    for (int m = 0; m < 3 * n; m++)
      it->torque[m] += it->contact_torque[m];
  susp_timer_stop(it->ctx, "forces");
  return SUSP_OK;
}

/* dq/dt = (1/2) (0, Omega) * q (quaternion product), q = (w, v). */
static void quat_rate(const double omega[3], const double q[4], double dq[4]) {
  const double w = q[0], *v = q + 1;
  dq[0] = -0.5 * (omega[0] * v[0] + omega[1] * v[1] + omega[2] * v[2]);
  dq[1] = 0.5 * (w * omega[0] + omega[1] * v[2] - omega[2] * v[1]);
  dq[2] = 0.5 * (w * omega[1] + omega[2] * v[0] - omega[0] * v[2]);
  dq[3] = 0.5 * (w * omega[2] + omega[0] * v[1] - omega[1] * v[0]);
}

static int check_finite(susp_ctx *ctx, const double *a, int n, int stride, const char *what,
                        long step) {
  for (int i = 0; i < n; i++)
    for (int k = 0; k < stride; k++)
      SUSP_CHECK(ctx, isfinite(a[stride * i + k]), SUSP_ERR_NONFINITE,
                 "non-finite %s of particle %d at step %ld", what, i, step);
  return SUSP_OK;
}

/* Velocities (vel, omega, qdot) at configuration (pos, quat) and time t. */
static int integrate_velocities(susp_integrator *it, const double *pos, const double *quat,
                                double t) {
  SUSP_CALL(it->ctx, integrate_loads(it, pos, quat, t));
  susp_state state = {it->n, t, pos, quat, it->scene->particles->radius};
  susp_loads loads = {it->force, it->rotation ? it->torque : NULL};
  susp_motion motion = {it->vel, it->omega, it->stresslet, it->stats, it->stresslet_lub};
  if (it->stresslet_lub) memset(it->stresslet_lub, 0, 5 * (size_t)it->n * sizeof(double));
  int rc = susp_backend_mobility(it->backend, &state, &loads, &motion);
  it->stats = motion.stats;
  if (rc) return susp_error_trace(it->ctx, rc, __FILE__, __LINE__, __func__, "backend mobility");
  SUSP_CALL(it->ctx, check_finite(it->ctx, it->vel, it->n, 3, "velocity", it->st.step));
  SUSP_CALL(it->ctx, check_finite(it->ctx, it->omega, it->n, 3, "angular velocity", it->st.step));
  for (int i = 0; i < it->n; i++)
    quat_rate(&it->omega[3 * i], &quat[4 * i], &it->qdot[4 * i]);
  return SUSP_OK;
}

/* ---- the update ------------------------------------------------------------------------------ */

static void normalise_quats(double *q, int n) {
  for (int i = 0; i < n; i++) {
    double *qi = &q[4 * i];
    const double norm = sqrt(qi[0] * qi[0] + qi[1] * qi[1] + qi[2] * qi[2] + qi[3] * qi[3]);
    for (int k = 0; k < 4; k++)
      qi[k] /= norm;
  }
}

/* y_out = y + dt * sum_s c_s k_s over up to three stages (NULL stages skipped). */
static void combine(double *out, const double *y, double dt, int len, double c1, const double *k1,
                    double c2, const double *k2, double c3, const double *k3) {
  for (int m = 0; m < len; m++) {
    double s = c1 * k1[m];
    if (k2) s += c2 * k2[m];
    if (k3) s += c3 * k3[m];
    out[m] = y[m] + dt * s;
  }
}

/* Velocities at (pos, quat, t) into stage buffers kv, kq. */
static int integrate_stage(susp_integrator *it, const double *pos, const double *quat, double t,
                           double *kv, double *kq) {
  SUSP_CALL(it->ctx, integrate_velocities(it, pos, quat, t));
  memcpy(kv, it->vel, 3 * (size_t)it->n * sizeof(double));
  memcpy(kq, it->qdot, 4 * (size_t)it->n * sizeof(double));
  return SUSP_OK;
}

/* Keep the report of the first stage (the state at the start of the step). */
static void integrate_fill_report(susp_integrator *it) {
  const size_t n3 = 3 * (size_t)it->n;
  memcpy(it->rep_omega, it->omega, n3 * sizeof(double));
  memcpy(it->rep_force, it->force, n3 * sizeof(double));
  if (it->stresslet) memcpy(it->rep_stresslet, it->stresslet, 5 * (size_t)it->n * sizeof(double));
  if (it->stresslet_lub)
    memcpy(it->rep_stresslet_lub, it->stresslet_lub, 5 * (size_t)it->n * sizeof(double));
  it->report.vel = it->k1v;
  it->report.omega = it->rep_omega;
  it->report.force = it->rep_force;
  it->report.stresslet = it->rep_stresslet;
  it->report.stresslet_lub = it->rep_stresslet_lub;
  it->report.stats = it->stats;
}

/* Kutta's third-order method: k1 = f(y), k2 = f(y + dt/2 k1), k3 = f(y - dt k1 + 2 dt k2),
 * y+ = y + dt/6 (k1 + 4 k2 + k3). */
static int integrate_rk3(susp_integrator *it, double t, double dt) {
  const int nv = 3 * it->n, nq = 4 * it->n;
  const double *y = it->st.pos, *q = it->st.quat;
  combine(it->stage_pos, y, dt, nv, 0.5, it->k1v, 0, NULL, 0, NULL);
  combine(it->stage_quat, q, dt, nq, 0.5, it->k1q, 0, NULL, 0, NULL);
  SUSP_CALL(it->ctx,
            integrate_stage(it, it->stage_pos, it->stage_quat, t + 0.5 * dt, it->k2v, it->k2q));
  combine(it->stage_pos, y, dt, nv, -1.0, it->k1v, 2.0, it->k2v, 0, NULL);
  combine(it->stage_quat, q, dt, nq, -1.0, it->k1q, 2.0, it->k2q, 0, NULL);
  SUSP_CALL(it->ctx, integrate_stage(it, it->stage_pos, it->stage_quat, t + dt, it->k3v, it->k3q));
  combine(it->new_pos, y, dt, nv, 1.0 / 6.0, it->k1v, 4.0 / 6.0, it->k2v, 1.0 / 6.0, it->k3v);
  combine(it->new_quat, q, dt, nq, 1.0 / 6.0, it->k1q, 4.0 / 6.0, it->k2q, 1.0 / 6.0, it->k3q);
  return SUSP_OK;
}

/* AB3: y+ = y + dt (23 f_n - 16 f_{n-1} + 5 f_{n-2}) / 12. */
static int integrate_ab3(susp_integrator *it, double t, double dt) {
  const int nv = 3 * it->n, nq = 4 * it->n;
  (void)t;
  const double *v1 = it->st.hist_vel, *v2 = it->st.hist_vel + nv;
  const double *q1 = it->st.hist_qdot, *q2 = it->st.hist_qdot + nq;
  combine(it->new_pos, it->st.pos, dt, nv, 23.0 / 12.0, it->k1v, -16.0 / 12.0, v1, 5.0 / 12.0, v2);
  combine(it->new_quat, it->st.quat, dt, nq, 23.0 / 12.0, it->k1q, -16.0 / 12.0, q1, 5.0 / 12.0,
          q2);
  return SUSP_OK;
}

/* ---- the sub-step clock ----------------------------------------------------------------- */

static const long long TICKS_PER_STEP = 1LL << SUSP_INTEGRATOR_TICK_BITS;

static double clock_time(const susp_integrator_state *st, double dt) {
  return st->time0 +
         ((double)(st->step - st->step0) + ldexp((double)st->substep, -SUSP_INTEGRATOR_TICK_BITS)) *
             dt;
}

/* Advance the clock (step, substep) by one sub-step of level `level`. */
static void clock_advance(long *step, long long *substep, int level) {
  *substep += 1LL << (SUSP_INTEGRATOR_TICK_BITS - level);
  if (*substep >= TICKS_PER_STEP) {
    *substep -= TICKS_PER_STEP;
    (*step)++;
  }
}

/* ---- acceptance checks ------------------------------------------------------------------- */

/* Backend warm start into buf (the pair it->warm / it->warm_try share one capacity). */
static int warm_snapshot(susp_integrator *it, double **buf, int *nbuf) {
  *nbuf = 0;
  int nw = 0;
  const double *w = NULL;
  SUSP_CALL(it->ctx, susp_backend_warm_start_get(it->backend, &nw, &w));
  if (nw <= 0 || !w) return SUSP_OK;
  if (nw > it->warm_cap) {
    susp_free(&it->warm);
    susp_free(&it->warm_try);
    it->warm_cap = it->nwarm = it->nwarm_try = 0;
    SUSP_CALL(it->ctx, susp_calloc(it->ctx, (size_t)nw, sizeof(double), &it->warm));
    SUSP_CALL(it->ctx, susp_calloc(it->ctx, (size_t)nw, sizeof(double), &it->warm_try));
    it->warm_cap = nw;
  }
  memcpy(*buf, w, (size_t)nw * sizeof(double));
  *nbuf = nw;
  return SUSP_OK;
}

/* The displacement cap (integrate.h (b)): the largest ratio of a relative displacement to its
 * allowance f max(g, g*), over walls and pairs, with the particle it belongs to. Pairs are
 * searched only where the allowance can be exceeded: relative motion <= 2 D (D the largest
 * displacement) exceeds f g only for g < 2 D / f, i.e. centre distance < a_i + a_j + 2 D / f. */
static int cap_ratio(susp_integrator *it, double f, double *worst_out, int *who_out) {
  const susp_particles *p = it->scene->particles;
  const susp_domain *dom = &it->scene->domain;
  const int n = it->n;
  const double *x0 = it->st.pos, *x1 = it->new_pos; /* x1 not yet wrapped */
  double dmax = 0.0, amax = 0.0;
  for (int i = 0; i < n; i++) {
    const double dx = x1[3 * i] - x0[3 * i], dy = x1[3 * i + 1] - x0[3 * i + 1],
                 dz = x1[3 * i + 2] - x0[3 * i + 2];
    dmax = fmax(dmax, sqrt(dx * dx + dy * dy + dz * dz));
    amax = fmax(amax, p->radius[i]);
  }
  double worst = 0.0;
  int who = -1;
  if (dom->kind == SUSP_DOMAIN_CHANNEL)
    for (int i = 0; i < n; i++) {
      const double y = x0[3 * i + 1], a = p->radius[i];
      const double g = fmin(y - a, dom->length[1] - y - a), gs = fmax(p->rho[i] - a, 0.01 * a);
      const double r = fabs(x1[3 * i + 1] - y) / (f * fmax(g, gs));
      if (r > worst) worst = r, who = i;
    }
  const double reach = dmax / f;
  if (n > 1 && reach > 0.0) {
    /* only the minimum image is searched: the search radius must stay below L/2 */
    for (int k = 0; k < 3; k++)
      if (dom->periodic[k]) {
        const double room = 0.5 * dom->length[k] - 2.0 * amax;
        const double r = room > 0.0 ? 2.0 * reach / room : INFINITY;
        if (r > worst) worst = r, who = 0;
      }
    if (worst <= 1.0) {
      for (int i = 0; i < n; i++)
        it->cap_ext[i] = p->radius[i] + reach;
      int lo, hi;
      susp_partition_local(it->ctx, n, &lo, &hi);
      susp_row_list rl;
      SUSP_CALL(it->ctx, susp_neighbor_update(it->cap_nb, n, x0, it->cap_ext, NULL));
      SUSP_CALL(it->ctx, susp_neighbor_rows(it->cap_nb, lo, hi, &rl));
      for (int i = lo; i < hi; i++)
        for (long t = rl.offset[i - lo]; t < rl.offset[i - lo + 1]; t++) {
          const int j = rl.j[t];
          if (j < i) continue; /* each pair once */
          double d2 = 0.0;
          for (int k = 0; k < 3; k++) {
            const double dk = (x1[3 * j + k] - x0[3 * j + k]) - (x1[3 * i + k] - x0[3 * i + k]);
            d2 += dk * dk;
          }
          const double touch = p->radius[i] + p->radius[j], abar = 0.5 * touch;
          const double g = rl.dist[t] - touch,
                       gs = fmax(p->rho[i] + p->rho[j] - touch, 0.01 * abar);
          const double r = sqrt(d2) / (f * fmax(g, gs));
          if (r > worst) worst = r, who = i;
        }
    }
  }
  struct {
    double v;
    int i;
  } loc = {worst, who}, all;
  SUSP_CALL_MPI(it->ctx,
                MPI_Allreduce(&loc, &all, 1, MPI_DOUBLE_INT, MPI_MAXLOC, susp_ctx_comm(it->ctx)));
  *worst_out = all.v;
  *who_out = all.i;
  return SUSP_OK;
}

/* Checks (a) and (b) on the candidate (new_pos, new_quat); wraps it into the periodic box. */
static int candidate_check(susp_integrator *it, double dt) {
  const susp_scene *s = it->scene;
  const int n = it->n;
  const long step = it->st.step;
  SUSP_CALL(it->ctx, check_finite(it->ctx, it->new_pos, n, 3, "position", step));
  SUSP_CALL(it->ctx, check_finite(it->ctx, it->new_quat, n, 4, "orientation", step));
  const double f = s->time.max_gap_fraction;
  if (f > 0.0) {
    double worst = 0.0;
    int who = -1;
    SUSP_CALL(it->ctx, cap_ratio(it, f, &worst, &who));
    SUSP_CHECK(it->ctx, worst <= 1.0, SUSP_ERR_STEP,
               "a step of dt = %g at step %ld moves particle %d by %.3g times the allowed "
               "fraction time.max_gap_fraction = %g of its gap",
               dt, step, who, worst, f);
  }
  for (int i = 0; i < n; i++) {
    double *x = &it->new_pos[3 * i];
    susp_domain_wrap(&s->domain, x);
    if (!susp_domain_contains(&s->domain, x, s->particles->radius[i])) {
      int rc = susp_error_raise(it->ctx, SUSP_ERR_OVERLAP, __FILE__, __LINE__, __func__,
                                "particle %d crossed a wall at step %ld (y = %.6g, radius %g, "
                                "H_y = %g)",
                                i, step, x[1], s->particles->radius[i], s->domain.length[1]);
      susp_error_hint(it->ctx, "add wall_contact to scene.effects, or reduce time.dt");
      return rc;
    }
  }
  if (it->rotation) normalise_quats(it->new_quat, n);
  return SUSP_OK;
}

/* Accept the checked and evaluated candidate: history, state, clock, cached velocities. */
static void candidate_commit(susp_integrator *it) {
  const size_t nv = 3 * (size_t)it->n, nq = 4 * (size_t)it->n;
  /* history: level 1 <- level 0 <- velocities at the start of this step */
  memmove(it->st.hist_vel + nv, it->st.hist_vel, nv * sizeof(double));
  memmove(it->st.hist_qdot + nq, it->st.hist_qdot, nq * sizeof(double));
  memcpy(it->st.hist_vel, it->k1v, nv * sizeof(double));
  memcpy(it->st.hist_qdot, it->k1q, nq * sizeof(double));
  if (it->st.nhist < 2) it->st.nhist++;
  memcpy(it->st.pos, it->new_pos, nv * sizeof(double));
  memcpy(it->st.quat, it->new_quat, nq * sizeof(double));
  clock_advance(&it->st.step, &it->st.substep, it->st.level);
  /* the candidate's velocities (in k2v/k2q, the last evaluation) start the next step */
  memcpy(it->k1v, it->k2v, nv * sizeof(double));
  memcpy(it->k1q, it->k2q, nq * sizeof(double));
  integrate_fill_report(it);
  double *w = it->warm;
  it->warm = it->warm_try;
  it->warm_try = w;
  it->nwarm = it->nwarm_try;
  it->k1_valid = 1;
  it->st.accepted++;
  it->st.since_change++;
  /* grow back: after grow_after accepted sub-steps, when the clock is on the doubled grid */
  const int L = it->st.level;
  if (L > 0 && it->st.since_change >= it->scene->time.grow_after &&
      it->st.substep % (1LL << (SUSP_INTEGRATOR_TICK_BITS - L + 1)) == 0) {
    it->st.level--;
    it->st.since_change = 0;
    it->st.nhist = 0;
  }
}

/* One sub-step at the current level: candidate, checks, evaluation at the candidate. On
 * failure nothing of the accepted state changed (the report is restored). */
static int integrate_substep(susp_integrator *it) {
  const double dt = susp_integrator_dt(it);
  const double t = susp_integrator_time(it);
  const susp_step_report saved = it->report;
  int rc = it->st.nhist < 2 ? integrate_rk3(it, t, dt) : integrate_ab3(it, t, dt);
  if (!rc) {
    susp_timer_start(it->ctx, "update");
    rc = candidate_check(it, dt);
    susp_timer_stop(it->ctx, "update");
  }
  if (!rc) {
    susp_integrator_state next = it->st;
    clock_advance(&next.step, &next.substep, next.level);
    rc = warm_snapshot(it, &it->warm_try, &it->nwarm_try);
    if (!rc)
      rc = integrate_stage(it, it->new_pos, it->new_quat, clock_time(&next, it->scene->time.dt),
                           it->k2v, it->k2q);
  }
  if (rc) {
    it->report = saved;
    return rc;
  }
  candidate_commit(it);
  return SUSP_OK;
}

static int retryable(int code) {
  return code == SUSP_ERR_OVERLAP || code == SUSP_ERR_NONFINITE || code == SUSP_ERR_NOT_CONVERGED ||
         code == SUSP_ERR_STEP;
}

int susp_integrator_step(susp_integrator *it) {
  const long target = it->st.step + 1;
  const int floor_level = it->scene->time.max_halvings;
  susp_timer_start(it->ctx, "step");
  int rc = SUSP_OK;
  while (!rc && it->st.step < target) {
    rc = susp_integrator_evaluate(it); /* k1 at the accepted state (cached) */
    if (rc) break;
    rc = integrate_substep(it);
    if (!rc || !retryable(rc)) continue;
    it->st.rejected++;
    char why[700], why_hint[400];
    snprintf(why, sizeof why, "%s", susp_error_message(it->ctx));
    snprintf(why_hint, sizeof why_hint, "%s", susp_error_hint_get(it->ctx));
    const double dt = susp_integrator_dt(it), t = susp_integrator_time(it);
    if (it->st.level >= floor_level) {
      rc = susp_error_raise(it->ctx, SUSP_ERR_STEP, __FILE__, __LINE__, __func__,
                            "a step was rejected at the smallest allowed dt = %g (time.dt 2^-%d, "
                            "time.max_halvings) at t = %.9g, step %ld: %s",
                            dt, floor_level, t, it->st.step, why);
      /* the hint of the cause (contact.c: what helps against an overlap) comes first */
      susp_error_hint(it->ctx,
                      "%s%sthe step is too large even at the floor dt: lower time.dt or "
                      "raise time.max_halvings",
                      why_hint, why_hint[0] ? "; " : "");
      break;
    }
    if (it->st.rejected <= LOG_REJECTIONS || it->st.rejected % 1000 == 0)
      susp_log_info(
          it->ctx, "step %ld (t = %.9g) rejected with dt = %g, retried with dt = %g%s: %s",
          it->st.step, t, dt, 0.5 * dt,
          it->st.rejected == LOG_REJECTIONS ? " (further rejections: every 1000th)" : "", why);
    susp_error_clear(it->ctx);
    rc = SUSP_OK;
    it->st.level++;
    it->st.since_change = 0;
    it->st.nhist = 0; /* RK3 start at the new step size */
  }
  susp_timer_stop(it->ctx, "step");
  if (rc) return susp_error_trace(it->ctx, rc, __FILE__, __LINE__, __func__, "time step");
  return SUSP_OK;
}

int susp_integrator_evaluate(susp_integrator *it) {
  if (it->k1_valid) return SUSP_OK;
  const double t = susp_integrator_time(it);
  SUSP_CALL(it->ctx, warm_snapshot(it, &it->warm, &it->nwarm));
  SUSP_CALL(it->ctx, integrate_stage(it, it->st.pos, it->st.quat, t, it->k1v, it->k1q));
  integrate_fill_report(it);
  it->k1_valid = 1;
  return SUSP_OK;
}

/* ---- lifecycle ---------------------------------------------------------------------------- */

int susp_integrator_create(susp_ctx *ctx, const susp_scene *scene, susp_backend *backend,
                           susp_integrator **out) {
  susp_integrator *it = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof *it, &it));
  it->ctx = ctx;
  it->scene = scene;
  it->backend = backend;
  it->n = scene->particles->n;
  it->rotation = (scene->effects & SUSP_EFFECT_ROTATION) != 0;
  it->st.n = it->n;
  const size_t m = it->n > 0 ? (size_t)it->n : 1;
  double **v3[] = {&it->st.pos,    &it->force,     &it->torque,       &it->vel, &it->omega,
                   &it->stage_pos, &it->k1v,       &it->k2v,          &it->k3v, &it->new_pos,
                   &it->rep_omega, &it->rep_force, &it->contact_force};
  double **v4[] = {&it->st.quat, &it->qdot, &it->stage_quat, &it->k1q,
                   &it->k2q,     &it->k3q,  &it->new_quat};
  int rc = SUSP_OK;
  for (size_t k = 0; k < sizeof v3 / sizeof v3[0] && !rc; k++)
    rc = susp_calloc(ctx, 3 * m, sizeof(double), v3[k]);
  for (size_t k = 0; k < sizeof v4 / sizeof v4[0] && !rc; k++)
    rc = susp_calloc(ctx, 4 * m, sizeof(double), v4[k]);
  if (!rc) rc = susp_calloc(ctx, 6 * m, sizeof(double), &it->st.hist_vel);
  if (!rc) rc = susp_calloc(ctx, 8 * m, sizeof(double), &it->st.hist_qdot);
  if (!rc && (scene->effects & SUSP_EFFECT_STRESSLET))
    rc = susp_calloc(ctx, 5 * m, sizeof(double), &it->stresslet);
  if (!rc && (scene->effects & SUSP_EFFECT_STRESSLET))
    rc = susp_calloc(ctx, 5 * m, sizeof(double), &it->rep_stresslet);
  const unsigned lub = SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION;
  if (!rc && (scene->effects & lub) == lub)
    rc = susp_calloc(ctx, 5 * m, sizeof(double), &it->stresslet_lub);
  if (!rc && (scene->effects & lub) == lub)
    rc = susp_calloc(ctx, 5 * m, sizeof(double), &it->rep_stresslet_lub);
  if (!rc) rc = susp_contact_create(ctx, &scene->domain, &scene->contact, &it->contact);
  if (!rc) { /* the backend's body shapes and box walls (none: spheres, the channel's walls) */
    susp_contact_geometry geo;
    rc = susp_backend_contact_geometry(backend, &geo);
    int walls = 0;
    for (int f = 0; f < 6; f++)
      walls |= geo.box_wall[f];
    if (!rc && (geo.nshapes || walls)) rc = susp_contact_set_geometry(it->contact, &geo);
    if (!rc && geo.nshapes) rc = susp_calloc(ctx, 3 * m, sizeof(double), &it->contact_torque);
  }
  if (!rc) rc = susp_neighbor_create(ctx, &scene->domain, CAP_SKIN, &it->cap_nb);
  if (!rc) rc = susp_calloc(ctx, m, sizeof(double), &it->cap_ext);
  if (rc) {
    susp_integrator_destroy(&it);
    return rc;
  }
  memcpy(it->st.pos, scene->particles->pos, 3 * (size_t)it->n * sizeof(double));
  memcpy(it->st.quat, scene->particles->quat, 4 * (size_t)it->n * sizeof(double));
  *out = it;
  return SUSP_OK;
}

void susp_integrator_destroy(susp_integrator **integ) {
  if (!integ || !*integ) return;
  susp_integrator *it = *integ;
  double **all[] = {&it->st.pos,
                    &it->st.quat,
                    &it->st.hist_vel,
                    &it->st.hist_qdot,
                    &it->force,
                    &it->torque,
                    &it->vel,
                    &it->omega,
                    &it->qdot,
                    &it->stresslet,
                    &it->stage_pos,
                    &it->stage_quat,
                    &it->k1v,
                    &it->k2v,
                    &it->k3v,
                    &it->k1q,
                    &it->k2q,
                    &it->k3q,
                    &it->new_pos,
                    &it->new_quat,
                    &it->rep_omega,
                    &it->rep_force,
                    &it->rep_stresslet,
                    &it->contact_force,
                    &it->contact_torque,
                    &it->cap_ext,
                    &it->warm,
                    &it->warm_try,
                    &it->stresslet_lub,
                    &it->rep_stresslet_lub};
  for (size_t k = 0; k < sizeof all / sizeof all[0]; k++)
    susp_free(all[k]);
  susp_contact_destroy(&it->contact);
  susp_neighbor_destroy(&it->cap_nb);
  free(it);
  *integ = NULL;
}

double susp_integrator_time(const susp_integrator *it) {
  return clock_time(&it->st, it->scene->time.dt);
}

double susp_integrator_dt(const susp_integrator *it) {
  return ldexp(it->scene->time.dt, -it->st.level);
}

void susp_integrator_warm_start(const susp_integrator *it, int *n, const double **values) {
  *n = it->k1_valid ? it->nwarm : 0;
  *values = it->warm;
}

const susp_integrator_state *susp_integrator_get_state(const susp_integrator *it) {
  return &it->st;
}

int susp_integrator_set_state(susp_integrator *it, const susp_integrator_state *st,
                              double dt_saved) {
  SUSP_CHECK(it->ctx, st->n == it->n, SUSP_ERR_INPUT,
             "checkpoint holds %d particles but the case has %d", st->n, it->n);
  const int L = st->level;
  SUSP_CHECK(it->ctx,
             st->nhist >= 0 && st->nhist <= 2 && st->step >= 0 && st->step0 >= 0 &&
                 st->step0 <= st->step && L >= 0 && L <= SUSP_INTEGRATOR_TICK_BITS &&
                 st->substep >= 0 && st->substep < TICKS_PER_STEP &&
                 st->substep % (1LL << (SUSP_INTEGRATOR_TICK_BITS - L)) == 0 &&
                 st->since_change >= 0 && st->accepted >= 0 && st->rejected >= 0 &&
                 isfinite(st->time0) && isfinite(dt_saved) && dt_saved > 0.0,
             SUSP_ERR_INPUT,
             "checkpoint state is inconsistent (step %ld from %ld, sub-step %lld at level %d, "
             "history %d, time0 %g, dt %g)",
             st->step, st->step0, st->substep, L, st->nhist, st->time0, dt_saved);
  const size_t n = (size_t)it->n;
  it->st.step = st->step;
  it->st.nhist = st->nhist;
  it->st.step0 = st->step0;
  it->st.time0 = st->time0;
  it->st.substep = st->substep;
  it->st.level = L;
  it->st.since_change = st->since_change;
  it->st.accepted = st->accepted;
  it->st.rejected = st->rejected;
  if (dt_saved != it->scene->time.dt || L > it->scene->time.max_halvings) {
    /* a new step size (or floor): re-base the clock at the saved time, restart the history */
    it->st.time0 = clock_time(st, dt_saved);
    it->st.step0 = st->step;
    it->st.substep = 0;
    it->st.level = 0;
    it->st.since_change = 0;
    it->st.nhist = 0;
    susp_log_info(it->ctx,
                  "restart with dt = %g (was %g at level %d): history dropped, RK3 start "
                  "at t = %.9g",
                  it->scene->time.dt, dt_saved, L, it->st.time0);
  }
  memcpy(it->st.pos, st->pos, 3 * n * sizeof(double));
  memcpy(it->st.quat, st->quat, 4 * n * sizeof(double));
  memcpy(it->st.hist_vel, st->hist_vel, 6 * n * sizeof(double));
  memcpy(it->st.hist_qdot, st->hist_qdot, 8 * n * sizeof(double));
  it->k1_valid = 0;
  return SUSP_OK;
}

int susp_integrator_verify(susp_integrator *it, const susp_integrator_state *st) {
  const susp_scene *s = it->scene;
  const int n = st->n;
  SUSP_CHECK(it->ctx, n == it->n, SUSP_ERR_INPUT, "state holds %d particles, the case %d", n,
             it->n);
  SUSP_CALL(it->ctx, check_finite(it->ctx, st->pos, n, 3, "position", st->step));
  SUSP_CALL(it->ctx, check_finite(it->ctx, st->quat, n, 4, "orientation", st->step));
  for (int i = 0; i < n; i++) {
    double x[3] = {st->pos[3 * i], st->pos[3 * i + 1], st->pos[3 * i + 2]};
    susp_domain_wrap(&s->domain, x);
    SUSP_CHECK(it->ctx, susp_domain_contains(&s->domain, x, s->particles->radius[i]),
               SUSP_ERR_OVERLAP,
               "particle %d is outside the domain or through a wall (y = %.9g, radius %g, "
               "H_y = %g)",
               i, x[1], s->particles->radius[i], s->domain.length[1]);
  }
  susp_particles view = *s->particles;
  view.pos = (double *)st->pos;
  view.quat = (double *)st->quat;
  SUSP_CALL(it->ctx, susp_contact_compute(it->contact, &view, it->contact_force, NULL));
  return SUSP_OK;
}

const susp_step_report *susp_integrator_report(const susp_integrator *it) {
  return &it->report;
}
