/* Seed §2.2.1 (Table 2.2, runs A-F) and §6.2.3 (Table 6.1): two rough spheres colliding in
 * simple shear u_z = gamma (y - c) (c the box centre), FCM periodic box with rotation,
 * stresslets, lubrication and the contact force (seed eqs. 2.2.1 / 2.2.2, F_ref = 200 in units
 * 6 pi mu abar^2 gamma, R_ref = rho_1 + rho_2).
 *
 * The run is driven here through the integrator (common/integrate.h) because `susp run`
 * refuses a linear flow in a periodic box for time stepping (no Lees-Edwards images): the
 * pair's periodic images across y stay where they are instead of being carried by the shear.
 * Over one collision near the box centre this is an (a/L)^3 effect; it is measured below by
 * changing L. A channel is no substitute: its walls turn this pair onto swapping trajectories
 * (docs/lubrication_seed_studies.md, scripts/study_seed_collisions).
 *
 * Set-up (seed: a = 1, gamma = 1, Delta_y(0) = 0.2 a, F_ref = 200, R_ref; ours: the rest):
 * the pair starts at Delta_z = -dz0 (dz0 = 6 a: half the period of the L = 12 box, where a
 * sphere is as far from its partner as from the partner's image) and the run stops when the
 * minimum-image Delta_z has reached +dz0 on the other side (one collision per run; a longer
 * run meets the partner's periodic image). Box L^3 with L = 16 (and 12), dt = 0.05 (and 0.1),
 * 2 FCM grid points per (smallest) radius, the step controller with time.max_gap_fraction =
 * 0.3 (the library default 0.1 binds on the pair's tangential sliding at contact, |dr| <=
 * 0.1 x 0.01 a per sub-step, and costs 5x more sub-steps for changes below 0.3 % in |F|_max;
 * 1.0 lets model II's stiff contact oscillate: measured, docs/lubrication_seed_studies.md).
 * For lambda = 0.5 (Table 6.1) the small sphere is the upper one and R_ref is read as the
 * contact distance R_ref abar, abar = (a_l + a_s) / 2 (the reading a_l + a_s + (R_ref - 2) a_l
 * is 33 % off the seed's eps_min on run L2; SUSP_SEED_RREF=al selects it).
 *
 * Measured: eps_min = min (r - a_1 - a_2) / a_l and |F|_max (units mu a_l^2 gamma) over whole
 * steps, and, independent of where the steps fall, eps_min from the parabola through the three
 * whole-step gaps around the minimum with |F|_max = the contact law at that separation;
 * Delta_y(T) at the end. Environment: SUSP_SEED_RUNS (default "B"), SUSP_SEED_BOXES ("16,12"),
 * SUSP_SEED_DTS ("0.05,0.1"), SUSP_SEED_CAP (0.3), SUSP_SEED_PPR (2), SUSP_SEED_DZ0 (6),
 * SUSP_SEED_LUBTOL (fcm.lubrication_tol: 1e-6, the default; 1e-9 for the smooth run S,
 * whose reversibility at a minimum gap of 6e-5 a needs the tiny normal relative velocity
 * there resolved: at 1e-6 it ends 12-28 % off, at 1e-9 within 8e-4; rough runs: B identical,
 * C and F within 1.5 % in Delta_y(T)), SUSP_SEED_TRACE (set: one line per whole step below
 * a gap of 1 a): scripts/study_seed_collisions --periodic sets them. Asserted: see the tolerances
 * in test_seed_collisions. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "susp_test.h"

#include "backend.h"
#include "fcm.h"
#include "integrate.h"
#include "options.h"
#include "scene.h"

typedef struct seed_run {
  const char *name;
  int model;
  double lambda, rref;        /* R_ref in units of abar */
  double eps_s, fmax_s, dy_s; /* seed Table 2.2 / 6.1 (NAN where it gives none) */
} seed_run;

static const seed_run RUNS[] = {
    {"A", 1, 1.0, 2.01, 0.00585, 19.485, 1.168},
    {"B", 1, 1.0, 2.001, 0.000584, 19.520, 0.833},
    {"C", 1, 1.0, 2.0001, 0.0000598, 15.810, 0.490},
    {"D", 2, 1.0, 2.01, 0.00928, 19.545, 1.215},
    {"E", 2, 1.0, 2.001, 0.000928, 19.723, 0.875},
    {"F", 2, 1.0, 2.0001, 0.0000927, 19.845, 0.539},
    {"L1", 1, 0.5, 2.1, 0.0488, NAN, NAN},
    {"L2", 1, 0.5, 2.01, 0.00462, NAN, NAN},
    {"L3", 1, 0.5, 2.001, 0.000358, NAN, NAN},
    {"L4", 1, 0.5, 2.0004, 0.0001158, NAN, NAN},
    /* smooth spheres (no roughness shell, no contact force): the collision is reversible
       (da Cunha & Hinch 1996, J. Fluid Mech. 309: the pair returns to its initial streamlines),
       so Delta_y(T) = Delta_y(0) = 0.2 a: a check of the trajectory machinery itself */
    {"S", 1, 1.0, 2.0, NAN, NAN, 0.2},
};

typedef struct seed_result {
  double eps_min, fmax, eps_fit, f_fit, dy_final, t_end, seconds;
  double shell; /* contact shell rho_1 + rho_2 - a_1 - a_2 (units a_l) */
  long rejected, accepted, solves, iterations;
} seed_result;

static void run_one(const seed_run *r, double L, double dt, seed_result *res) {
  susp_ctx *ctx = susp_test_ctx();
  char dir[128], path[256], text[2048];
  susp_test_tmpdir_make(dir, sizeof dir, "seed_collision");
  const double a1 = 1.0, a2 = r->lambda, dz0 = susp_test_env_real("SUSP_SEED_DZ0", 6.0), dy0 = 0.2,
               c = 0.5 * L;
  /* contact distance rho (a_1 + a_2) = R_ref abar, i.e. roughness radii rho_i = (R_ref / 2) a_i
     (METHOD.md 1e): Table 6.1's R_ref is in units of abar, not a_l (run L2 then gives the
     seed's eps_min to 0.02 %, and is 33 % off with a_l); SUSP_SEED_RREF=al: the contact
     distance a_1 + a_2 + (R_ref - 2) a_l instead (the same for lambda = 1) */
  const char *reading = getenv("SUSP_SEED_RREF");
  const double rho = reading && strcmp(reading, "al") == 0 ? (a1 + a2 + (r->rref - 2.0)) / (a1 + a2)
                                                           : 0.5 * r->rref;
  res->shell = (rho - 1.0) * (a1 + a2);
  snprintf(path, sizeof path, "%s/pair.csv", dir);
  snprintf(text, sizeof text,
           "x,y,z,radius,rho\n%.17g,%.17g,%.17g,%.17g,%.17g\n%.17g,%.17g,%.17g,%.17g,%.17g\n", c,
           c - 0.5 * dy0, c + 0.5 * dz0, a1, rho * a1, c, c + 0.5 * dy0, c - 0.5 * dz0, a2,
           rho * a2);
  susp_test_write_text(path, text);
  snprintf(text, sizeof text,
           "[scene]\nbackend = fcm\neffects = contact, rotation, stresslet, lubrication\n"
           "[domain]\nkind = periodic\nlength = %g, %g, %g\n"
           "[flow]\nkind = linear\ngradient = 0, 0, 0, 0, 0, 0, 0, 1, 0\n"
           "[particles]\nsource = csv\nfile = pair.csv\n"
           "[contact]\nmodel = %d\nF_ref = 200\nforce_unit = 6pi_abar2_mu_gammadot\n"
           "[time]\ndt = %g\nsteps = 0\nmax_gap_fraction = %g\n"
           "[fcm]\nfft_planner = estimate\npoints_per_radius = %g\nlubrication_tol = %g\n",
           L, L, L, r->model, dt, susp_test_env_real("SUSP_SEED_CAP", 0.3),
           susp_test_env_real("SUSP_SEED_PPR", 2.0),
           susp_test_env_real("SUSP_SEED_LUBTOL", r->rref == 2.0 ? 1e-9 : 1e-6));
  snprintf(path, sizeof path, "%s/case.ini", dir);
  susp_test_write_text(path, text);
  const susp_opt_table *tables[32];
  const int nt = susp_backend_all_option_tables(tables, 32);
  susp_options *opts = NULL;
  assert_int_equal(susp_options_create(ctx, tables, nt, &opts), 0);
  assert_int_equal(susp_options_read_file(opts, path), 0);
  susp_scene *scene = NULL;
  assert_int_equal(susp_scene_create(ctx, opts, &scene), 0);
  susp_backend *b = NULL;
  assert_int_equal(susp_backend_setup(ctx, fcm_backend_periodic(), scene, opts, &b), 0);
  susp_integrator *it = NULL;
  assert_int_equal(susp_integrator_create(ctx, scene, b, &it), 0);
  /* at most gamma t = 4 dz0 / Delta_y(0) (twice the time of a pass at the initial offset) */
  const long steps = lround(4.0 * dz0 / dy0 / dt);
  const susp_integrator_state *st = susp_integrator_get_state(it);
  res->eps_min = INFINITY;
  res->fmax = 0.0;
  const double t0 = susp_wtime();
  const int trace = getenv("SUSP_SEED_TRACE") != NULL;
  long acc0 = 0, rej0 = 0, it0 = 0, sol0 = 0;
  double w0 = t0, dz_prev = -dz0, dz_unwrapped = -dz0;
  double g3[3] = {INFINITY, INFINITY, INFINITY}; /* gaps at the minimum's step and either side */
  long s_min = -1;
  double gap_prev = INFINITY;
  long s = 0;
  for (;; s++) {
    assert_int_equal(susp_integrator_evaluate(it), 0);
    const susp_step_report *rep = susp_integrator_report(it);
    const double *x = st->pos, *f = rep->force;
    double d[3]; /* sphere 2 minus sphere 1, minimum image */
    for (int k = 0; k < 3; k++)
      d[k] = x[3 + k] - x[k] - L * nearbyint((x[3 + k] - x[k]) / L);
    const double gap = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - a1 - a2,
                 fn = sqrt(f[3] * f[3] + f[4] * f[4] + f[5] * f[5]);
    dz_unwrapped += d[2] - dz_prev - L * nearbyint((d[2] - dz_prev) / L);
    dz_prev = d[2];
    gap_prev = gap;
    if (gap < res->eps_min) {
      g3[0] = gap_prev;
      g3[1] = gap;
      g3[2] = INFINITY;
      s_min = s;
    } else if (s == s_min + 1) {
      g3[2] = gap;
    }
    res->eps_min = fmin(res->eps_min, gap);
    res->fmax = fmax(res->fmax, fn);
    res->dy_final = d[1];
    if (trace && gap < 1.0) { /* the profile: per whole step (sub-steps, their solves) */
      const double w = susp_wtime();
      print_message("   trace %s step %ld t %.3f gap %.4e dy %.5f dz %.5f |F| %.4g sub %ld rej %ld "
                    "solves %ld iters %ld last %d %.3f s\n",
                    r->name, s, susp_integrator_time(it), gap, d[1], dz_unwrapped, fn,
                    st->accepted - acc0, st->rejected - rej0, rep->stats.solves - sol0,
                    rep->stats.total_iterations - it0, rep->stats.iterations, w - w0);
    }
    acc0 = st->accepted;
    rej0 = st->rejected;
    it0 = rep->stats.total_iterations;
    sol0 = rep->stats.solves;
    w0 = susp_wtime();
    if (s % 200 == 0) /* progress: the contact phase is the costly one */
      print_message("   %s step %ld: t %.2f, gap %.3e, Delta_y %.4f, Delta_z %.3f, |F| %.3g, "
                    "%ld rejected, %.0f s\n",
                    r->name, s, susp_integrator_time(it), gap, d[1], dz_unwrapped, fn, st->rejected,
                    susp_wtime() - t0);
    /* the end: the spheres as far apart on the other side as they started */
    if (dz_unwrapped >= dz0) break;
    assert_true(s < steps);
    assert_int_equal(susp_integrator_step(it), 0);
  }
  /* The minimum between whole steps: the parabola through the three gaps around the sampled
   * minimum (the gap is smooth there: the contact lasts ~20 steps), and the largest contact
   * force as the contact law at that separation (|F| is a decreasing function of r alone,
   * common/contact.h), so that neither depends on where the steps fall. */
  res->eps_fit = res->eps_min;
  const double curv = g3[0] - 2.0 * g3[1] + g3[2];
  if (isfinite(curv) && curv > 0.0)
    res->eps_fit = g3[1] - (g3[2] - g3[0]) * (g3[2] - g3[0]) / (8.0 * curv);
  res->f_fit = susp_contact_pair_magnitude(&scene->contact, res->eps_fit + a1 + a2, a1, a2,
                                           rho * a1, rho * a2);
  res->t_end = susp_integrator_time(it);
  res->accepted = st->accepted;
  res->solves = susp_integrator_report(it)->stats.solves;
  res->iterations = susp_integrator_report(it)->stats.total_iterations;
  res->seconds = susp_wtime() - t0;
  res->rejected = st->rejected;
  susp_integrator_destroy(&it);
  susp_backend_destroy(&b);
  susp_scene_destroy(&scene);
  susp_options_destroy(&opts);
  susp_test_tmpdir_remove(dir);
  susp_ctx_destroy(&ctx);
}

/* Comma-separated list from the environment (or dflt) into out[cap] strings (static buffer). */
static int split_env(const char *name, const char *dflt, char *buf, size_t len, char **out,
                     int cap) {
  const char *v = getenv(name);
  snprintf(buf, len, "%s", v && *v ? v : dflt);
  int n = 0;
  for (char *tok = strtok(buf, ","); tok && n < cap; tok = strtok(NULL, ","))
    out[n++] = tok;
  return n;
}

static void test_seed_collisions(void **state) {
  (void)state;
  char rb[256], bb[128], db[128], *rn[16], *bn[4], *dn[4];
  const int nr = split_env("SUSP_SEED_RUNS", "B", rb, sizeof rb, rn, 16);
  const int nb = split_env("SUSP_SEED_BOXES", "16,12", bb, sizeof bb, bn, 4);
  const int nd = split_env("SUSP_SEED_DTS", "0.05,0.1", db, sizeof db, dn, 4);
  print_message("| run | lambda | model | R_ref | box | dt | eps_min / a_l (ours / seed) | "
                "|F|_max mu a_l^2 gamma (ours / seed) | fitted eps_min, |F|_max | Delta_y(T) / a_l "
                "(ours / seed) | gamma T | "
                "sub-steps | rejected | solves | GMRES its | s |\n");
  /* Spread over the boxes and time steps, relative to the first (box, dt) of each run, of the
   * fitted eps_min and |F|_max and of Delta_y(T). Measured on run B (L = 16 / 12, dt = 0.05 /
   * 0.1, cap 0.3): at most 3.7e-4, 3.2e-3 and 6.3e-4 (docs/lubrication_seed_studies.md); the
   * tolerances are 3-8x that. tol_seed: our eps_min against the seed's for the shells of 1e-3 a and
   * more (runs A, B, D, E; measured 0.06-1.05 %): the seed's eps_min and |F|_max agree with its
   * contact law to 0.3 %, and our open choices (L, dt, grid, step cap) move eps_min by < 0.1 %.
   * The thinnest shells (C, F), Table 6.1 (L1, L3, L4: see the doc) and
   * the final offsets are NOT asserted against the seed: they differ (see the doc). tol_smooth: the
   * smooth pair's return to its streamline (measured 7.9e-4 at fcm.lubrication_tol = 1e-9). */
  static const double tol_eps = 2e-3, tol_f = 1e-2, tol_dy = 5e-3, tol_seed = 2e-2,
                      tol_smooth = 1e-2;
  for (int q = 0; q < nr; q++) {
    const seed_run *r = NULL;
    for (size_t k = 0; k < sizeof RUNS / sizeof RUNS[0]; k++)
      if (strcmp(RUNS[k].name, rn[q]) == 0) r = &RUNS[k];
    assert_non_null(r);
    seed_result first = {0};
    int have_first = 0;
    for (int ib = 0; ib < nb; ib++)
      for (int id = 0; id < nd; id++) {
        if (ib > 0 && id > 0) continue; /* box and dt each changed alone */
        const double L = atof(bn[ib]), dt = atof(dn[id]);
        seed_result res = {0};
        run_one(r, L, dt, &res);
        print_message("| %s | %g | %s | %g | %g | %g | %.4g / %.4g | %.4g / %.5g | %.4g, %.4g | "
                      "%.4g / %.4g | "
                      "%.1f | %ld | %ld | %ld | %ld | %.0f |\n",
                      r->name, r->lambda, r->model == 1 ? "I" : "II", r->rref, L, dt, res.eps_min,
                      r->eps_s, res.fmax, r->fmax_s, res.eps_fit, res.f_fit, res.dy_final, r->dy_s,
                      res.t_end, res.accepted, res.rejected, res.solves, res.iterations,
                      res.seconds);
        if (r->rref == 2.0) { /* smooth: no contact, back on the initial streamline */
          print_message("   smooth pair: Delta_y(T) / Delta_y(0) - 1 = %.2e (tolerance %.0e)\n",
                        res.dy_final / 0.2 - 1.0, tol_smooth);
          assert_true(res.fmax == 0.0);
          assert_true(res.eps_min > 0.0);
          assert_true(fabs(res.dy_final / 0.2 - 1.0) < tol_smooth);
        } else {
          assert_true(res.fmax > 0.0);
          assert_true(res.eps_min > 0.0 && res.eps_min < res.shell);
          assert_true(res.dy_final > 0.2); /* the roughness moves the pair apart */
          if (r->lambda == 1.0 && r->rref - 2.0 >= 1e-3 - 1e-12) {
            const double ds = fabs(res.eps_fit / r->eps_s - 1.0);
            print_message("   eps_min against the seed's: %.2e (tolerance %.0e)\n", ds, tol_seed);
            assert_true(ds < tol_seed);
          }
        }
        if (!have_first) {
          first = res;
          have_first = 1;
          continue;
        }
        const double de = fabs(res.eps_fit / first.eps_fit - 1.0),
                     df = first.f_fit > 0.0 ? fabs(res.f_fit / first.f_fit - 1.0) : 0.0,
                     dd = fabs(res.dy_final / first.dy_final - 1.0);
        print_message("   against box %s, dt %s: eps_min %.2e, |F|_max %.2e, Delta_y(T) %.2e "
                      "(tolerances %.0e, %.0e, %.0e)\n",
                      bn[0], dn[0], de, df, dd, tol_eps, tol_f, tol_dy);
        assert_true(de < tol_eps && df < tol_f && dd < tol_dy);
      }
  }
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_seed_collisions)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
