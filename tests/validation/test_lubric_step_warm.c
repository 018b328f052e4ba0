/* The saddle route's start and fixed passes in time stepping (fcm.lubrication_warm_start,
 * fcm/lubrication/lub_solve.c, docs/lubrication.md): a time-stepped run (two RK3 start-up steps,
 * then AB3) of six spheres in simple shear u_z = y with external forces, in a periodic box, with
 * rotation, stresslets and lubrication (nearest gaps 2e-2 a, 4e-2 a, 5e-2 a), with
 * - the previous-solve start and all fixed passes (`previous`, the code before 2026-12-18),
 * - the extrapolated start and the lean passes of docs/accuracy_cost_fcm_lubrication.md section 10
 *   (`lean` with LEAN10: the quadratic in time through the last 3 solves, a check solve with the
 *   |b| and physical passes every 8th),
 * - the start of section 11 (`lean` with LEAN11, the defaults since: the history corrected by one
 *   preconditioned step on each solve's final residual and extrapolated in the near-field loads
 *   K u + f0; check solves every 16th with the physical pass only),
 * - a reference: `previous` at tolerances 1e-10.
 * All at tol = fcm.lubrication_tol = fcm.stresslet_tol = 1e-8 except the reference.
 *
 * Asserted:
 * - every run converges every solve, and the trajectories agree to the solver tolerance: lean
 *   (section 10) with previous, and both lean runs with the 1e-10 reference. Bound: each solve
 *   stops at |r| <= tol |b|, and the velocities of the lubricated system then sit within
 *   kappa tol max|U| of the exact discrete solution, kappa the conditioning, ~1/xi_min for a
 *   pair at gap xi_min (tests/validation/test_lubric_saddle.c: 1e-10 gives 1e-7 at xi = 1e-3);
 *   two runs differ by twice that, and positions integrated over the time T by at most
 *   T 2 kappa tol max|U|: asserted max |x_a - x_b| <= 2 T tol max|U| / xi_min (measured: lean
 *   - previous 1.5e-11, against the reference lean (section 10) 1.3e-11 and lean (section 11)
 *   1.2e-11, all against the bound 2.9e-8; the margin is the conditioning estimate's, which
 *   bounds the worst direction, not the typical one);
 * - Stokes solves (the count of the periodic solver's timer fcm.solve) summed over the AB3 steps:
 *   lean (section 10) fewer than previous, lean (section 11) fewer than lean (section 10)
 *   (measured 14 / 3.7 / 2.3 per AB3 step): counts, not times;
 * - a run restarted after the sixth step (a new backend and integrator given the state and the
 *   backend warm start, as `susp run --restart` does: the extrapolation history is not in the
 *   checkpoint, so the restarted run's first solve starts from (0, S_warm)) agrees with the
 *   uninterrupted section-11 run within the same bound (measured 1.4e-11). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "susp_test.h"

#include "backend.h"
#include "fcm.h"
#include "integrate.h"
#include "options.h"
#include "scene.h"

enum { NS = 6, STEPS = 12, RESTART_AT = 6 };

typedef struct run {
  char dir[128];
  susp_options *opts;
  susp_scene *scene;
  susp_backend *b;
  susp_integrator *it;
} run;

static long timer_count(const susp_ctx *ctx, const char *name) {
  for (int i = 0; i < susp_timer_count(ctx); i++) {
    const susp_timer_entry e = susp_timer_get(ctx, i);
    if (strcmp(e.phase, name) == 0) return e.count;
  }
  return 0;
}

/* The section-10 lean start (docs/accuracy_cost_fcm_lubrication.md) and the start of section 11
 * (the defaults since then), spelt out so that the test does not follow the defaults. */
static const char LEAN10[] = "lubrication_history_nodes = 3\nlubrication_history_degree = 2\n"
                             "lubrication_history_correct = false\n"
                             "lubrication_history_force = false\nlubrication_check_b = always\n"
                             "lubrication_check_every = 8\n";
static const char LEAN11[] = "lubrication_history_nodes = 3\nlubrication_history_degree = 2\n"
                             "lubrication_history_correct = true\n"
                             "lubrication_history_force = true\nlubrication_check_b = moved\n"
                             "lubrication_check_every = 16\n";

static void run_open(susp_ctx *ctx, const char *warm, const char *tol, const char *extra, run *r) {
  char path[256], text[3072];
  susp_test_tmpdir_make(r->dir, sizeof r->dir, "lubric_step_warm");
  /* two pairs along x (gaps 2e-2, 5e-2) and one along y (gap 4e-2), spread in the box */
  snprintf(path, sizeof path, "%s/spheres.csv", r->dir);
  susp_test_write_text(path, "x,y,z,radius,fx,fy,fz\n"
                             "3.0,3.0,3.0,1,0.4,0,0\n"
                             "5.02,3.0,3.0,1,-0.4,0.2,0\n"
                             "3.0,7.0,7.0,1,0,0,0.3\n"
                             "5.05,7.0,7.0,1,0,-0.3,0\n"
                             "8.0,3.5,7.0,1,0.2,0,0\n"
                             "8.0,5.54,7.0,1,0,-0.2,0.1\n");
  snprintf(text, sizeof text,
           "[scene]\nbackend = fcm\neffects = rotation, stresslet, lubrication, external_force\n"
           "[domain]\nkind = periodic\nlength = 11, 11, 11\n"
           "[flow]\nkind = linear\ngradient = 0, 0, 0, 0, 0, 0, 0, 1, 0\n"
           "[particles]\nsource = csv\nfile = spheres.csv\n"
           "[time]\ndt = 0.001\nsteps = 0\n"
           "[fcm]\nfft_planner = estimate\npoints_per_radius = 2\nlubrication_tol = %s\n"
           "stresslet_tol = %s\nlubrication_series_terms = 60\nlubrication_table_nodes = 50\n"
           "lubrication_warm_start = %s\n%s",
           tol, tol, warm, extra);
  snprintf(path, sizeof path, "%s/case.ini", r->dir);
  susp_test_write_text(path, text);
  const susp_opt_table *tables[32];
  const int nt = susp_backend_all_option_tables(tables, 32);
  assert_int_equal(susp_options_create(ctx, tables, nt, &r->opts), 0);
  assert_int_equal(susp_options_read_file(r->opts, path), 0);
  assert_int_equal(susp_scene_create(ctx, r->opts, &r->scene), 0);
  assert_int_equal(susp_backend_setup(ctx, fcm_backend_periodic(), r->scene, r->opts, &r->b), 0);
  assert_int_equal(susp_integrator_create(ctx, r->scene, r->b, &r->it), 0);
}

static void run_close(run *r) {
  susp_integrator_destroy(&r->it);
  susp_backend_destroy(&r->b);
  susp_scene_destroy(&r->scene);
  susp_options_destroy(&r->opts);
  susp_test_tmpdir_remove(r->dir);
}

/* Steps from the run's current step to `to`; Stokes solves of the AB3 steps (those that make one
 * mobility solve: the integrator's cumulative count between two evaluations) into *ab3_stokes,
 * their number into *ab3_steps; the largest speed into *umax. */
static void run_steps(susp_ctx *ctx, run *r, long to, long *ab3_stokes, long *ab3_steps,
                      double *umax) {
  const susp_integrator_state *st = susp_integrator_get_state(r->it);
  long s_prev = -1, k_prev = 0;
  for (;;) {
    assert_int_equal(susp_integrator_evaluate(r->it), 0);
    const susp_step_report *rep = susp_integrator_report(r->it);
    assert_int_equal(rep->stats.reason, SUSP_SOLVER_CONVERGED);
    for (int i = 0; i < 3 * NS; i++)
      *umax = fmax(*umax, fabs(rep->vel[i]));
    const long k = timer_count(ctx, "fcm.solve");
    if (s_prev >= 0 && rep->stats.solves - s_prev == 1) {
      *ab3_stokes += k - k_prev;
      (*ab3_steps)++;
    }
    s_prev = rep->stats.solves;
    k_prev = k;
    if (st->step >= to) break;
    assert_int_equal(susp_integrator_step(r->it), 0);
  }
}

static double max_diff(const double *a, const double *b, int m) {
  double d = 0.0;
  for (int k = 0; k < m; k++)
    d = fmax(d, fabs(a[k] - b[k]));
  return d;
}

/* One run from the start to STEPS: final positions into x, the AB3 steps' Stokes solves. */
static void run_whole(susp_ctx *ctx, const char *warm, const char *tol, const char *extra,
                      double *x, long *ab3_stokes, long *ab3_steps, double *umax) {
  run r;
  run_open(ctx, warm, tol, extra, &r);
  run_steps(ctx, &r, STEPS, ab3_stokes, ab3_steps, umax);
  memcpy(x, susp_integrator_get_state(r.it)->pos, 3 * NS * sizeof(double));
  run_close(&r);
}

static void test_step_warm(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  run part, rest;
  double umax = 0.0, xp[3 * NS], xl[3 * NS], xn[3 * NS], xt[3 * NS];
  long prev_stokes = 0, prev_steps = 0, lean_stokes = 0, lean_steps = 0, new_stokes = 0;
  long new_steps = 0, tight_stokes = 0, tight_steps = 0, dummy = 0;
  run_whole(ctx, "previous", "1e-8", LEAN10, xp, &prev_stokes, &prev_steps, &umax);
  run_whole(ctx, "lean", "1e-8", LEAN10, xl, &lean_stokes, &lean_steps, &umax);
  run_whole(ctx, "lean", "1e-8", LEAN11, xn, &new_stokes, &new_steps, &umax);
  run_whole(ctx, "previous", "1e-10", LEAN10, xt, &tight_stokes, &tight_steps, &umax);
  /* restarted after RESTART_AT steps (the section-11 start): state and backend warm start into a
     new backend */
  long ds = 0;
  run_open(ctx, "lean", "1e-8", LEAN11, &part);
  run_steps(ctx, &part, RESTART_AT, &dummy, &ds, &umax);
  run_open(ctx, "lean", "1e-8", LEAN11, &rest);
  assert_int_equal(
      susp_integrator_set_state(rest.it, susp_integrator_get_state(part.it), rest.scene->time.dt),
      0);
  int nw = 0;
  const double *w = NULL;
  susp_integrator_warm_start(part.it, &nw, &w);
  assert_true(nw == 5 * NS);
  assert_int_equal(susp_backend_warm_start_set(rest.b, nw, w), 0);
  run_close(&part);
  run_steps(ctx, &rest, STEPS, &dummy, &ds, &umax);
  const double dr = max_diff(susp_integrator_get_state(rest.it)->pos, xn, 3 * NS);
  run_close(&rest);

  const double tol = 1e-8, xi_min = 2e-2, T = STEPS * 0.001;
  const double bound = 2.0 * T * tol * umax / xi_min, dx = max_diff(xl, xp, 3 * NS);
  const double dlt = max_diff(xl, xt, 3 * NS), dnt = max_diff(xn, xt, 3 * NS);
  print_message("%d steps (%ld AB3): Stokes solves per AB3 step previous %.2f, lean (sec. 10) "
                "%.2f, lean (sec. 11) %.2f, previous at 1e-10 %.2f; max |x_lean - x_previous| "
                "%.2e; against the 1e-10 run: lean (sec. 10) %.2e, lean (sec. 11) %.2e; "
                "restarted - uninterrupted (sec. 11) %.2e; bound %.2e (max|U| %.3f)\n",
                STEPS, lean_steps, (double)prev_stokes / (double)prev_steps,
                (double)lean_stokes / (double)lean_steps, (double)new_stokes / (double)new_steps,
                (double)tight_stokes / (double)tight_steps, dx, dlt, dnt, dr, bound, umax);
  assert_true(prev_steps == STEPS - 2 && lean_steps == STEPS - 2 && new_steps == STEPS - 2);
  assert_true(dx <= bound);
  assert_true(dlt <= bound);
  assert_true(dnt <= bound);
  assert_true(dr <= bound);
  assert_true(lean_stokes < prev_stokes);
  assert_true(new_stokes < lean_stokes);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_step_warm)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
