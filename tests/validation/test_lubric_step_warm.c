/* The saddle route's start and fixed passes in time stepping (fcm.lubrication_warm_start,
 * fcm/lubrication/lub_solve.c, docs/lubrication.md): a time-stepped run (two RK3 start-up steps,
 * then AB3) of six spheres in simple shear u_z = y with external forces, in a periodic box, with
 * rotation, stresslets and lubrication (nearest gaps 2e-2 a, 4e-2 a, 5e-2 a), once with the
 * previous-solve start and all fixed passes (`previous`, the code before 2026-12-18) and once
 * with the extrapolated start and the lean passes (`lean`, the default).
 *
 * Asserted:
 * - both runs converge every solve, and the lean run's trajectory equals the previous one's to
 *   the solver tolerance. Bound: each solve stops at |r| <= tol |b|, and the velocities of the
 *   lubricated system then sit within kappa tol max|U| of the exact discrete solution, kappa the
 *   conditioning, ~1/xi_min for a pair at gap xi_min (tests/validation/test_lubric_saddle.c: 1e-10
 *   gives 1e-7 at xi = 1e-3); two runs differ by twice that, and positions integrated over the
 *   time T by at most T 2 kappa tol max|U|: asserted max |x_lean - x_previous| <= 2 T tol
 *   max|U| / xi_min, with tol = fcm.lubrication_tol = fcm.stresslet_tol = 1e-8 (measured:
 *   1.5e-11 against the bound 2.9e-8; the margin is the conditioning estimate's, which bounds
 *   the worst direction, not the typical one);
 * - the lean run makes fewer Stokes solves (the count of the periodic solver's timer fcm.solve)
 *   per AB3 step than the previous one, summed over the AB3 steps: a count, not a time;
 * - a run restarted after the sixth step (a new backend and integrator given the state and the
 *   backend warm start, as `susp run --restart` does: the extrapolation history is not in the
 *   checkpoint, so the restarted run's first solve starts from (0, S_warm)) agrees with the
 *   uninterrupted lean run within the same bound. */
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

static void run_open(susp_ctx *ctx, const char *warm, run *r) {
  char path[256], text[2048];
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
           "[fcm]\nfft_planner = estimate\npoints_per_radius = 2\nlubrication_tol = 1e-8\n"
           "stresslet_tol = 1e-8\nlubrication_series_terms = 60\nlubrication_table_nodes = 50\n"
           "lubrication_warm_start = %s\n",
           warm);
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

static void test_step_warm(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  run prev, lean, part, rest;
  double umax = 0.0, xp[3 * NS], xl[3 * NS];
  long prev_stokes = 0, prev_steps = 0, lean_stokes = 0, lean_steps = 0, dummy = 0;
  run_open(ctx, "previous", &prev);
  run_steps(ctx, &prev, STEPS, &prev_stokes, &prev_steps, &umax);
  memcpy(xp, susp_integrator_get_state(prev.it)->pos, sizeof xp);
  run_close(&prev);
  run_open(ctx, "lean", &lean);
  run_steps(ctx, &lean, STEPS, &lean_stokes, &lean_steps, &umax);
  memcpy(xl, susp_integrator_get_state(lean.it)->pos, sizeof xl);
  run_close(&lean);
  /* restarted after RESTART_AT steps: state and backend warm start into a new backend */
  long ds = 0;
  run_open(ctx, "lean", &part);
  run_steps(ctx, &part, RESTART_AT, &dummy, &ds, &umax);
  run_open(ctx, "lean", &rest);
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
  const double dr = max_diff(susp_integrator_get_state(rest.it)->pos, xl, 3 * NS);
  run_close(&rest);

  const double tol = 1e-8, xi_min = 2e-2, T = STEPS * 0.001;
  const double bound = 2.0 * T * tol * umax / xi_min, dx = max_diff(xl, xp, 3 * NS);
  print_message("%d steps (%ld AB3): Stokes solves per AB3 step previous %.2f, lean %.2f; "
                "max |x_lean - x_previous| %.2e, restarted - uninterrupted %.2e, bound %.2e "
                "(max|U| %.3f)\n",
                STEPS, lean_steps, (double)prev_stokes / (double)prev_steps,
                (double)lean_stokes / (double)lean_steps, dx, dr, bound, umax);
  assert_true(prev_steps == STEPS - 2 && lean_steps == STEPS - 2);
  assert_true(dx <= bound);
  assert_true(dr <= bound);
  assert_true(lean_stokes < prev_stokes);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_step_warm)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
