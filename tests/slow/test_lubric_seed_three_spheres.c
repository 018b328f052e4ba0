/* Seed §2.2.2.1 (Fig. 2.5 - 2.7, eq. 2.2.3): three rough spheres at the corners of an equilateral
 * triangle of side R_ref + (R_ref - 2a)/5 in the plane x = const, one period T = 8 / gamma of
 * oscillating simple shear u_z = s(t) gamma (y - c), contact force I with F_ref = 200 (units
 * 6 pi mu a^2 gamma) and R_ref = 2.01, 2.001, 2.0001 a; FCM periodic box with rotation,
 * stresslets and lubrication. The set-up is cases/ch2_three_spheres_oscillating.ini (read here;
 * per run particles.file, particles.rho_ratio, domain.length and time.dt are overridden) and
 * every choice the seed leaves open is stated there and in docs/lubrication_seed_studies.md.
 *
 * Driven through the integrator (common/integrate.h) because `susp run` refuses to time-step a
 * linear flow in a periodic box (the images across y are not carried by the shear: an (a/L)^3
 * effect near the box centre, measured below by changing L). The periodic backend evaluates
 * the scheduled gradient at each stage's time, so the flow reverses at t = T/2.
 *
 * Measured, over whole steps: the minimum centre distance of each pair (and, independent of
 * where the steps fall, the parabola through the three distances around it), the largest
 * contact force on a sphere, and the mean displacement of seed eq. 2.2.3 read as
 *   D(t') = 1/3 sum_i |(y, z)_i(T/2 + t') - (y, z)_i(T/2 - t')|,   0 <= t' <= T/2,
 * the distance between each sphere's positions at the same accumulated strain on the back and
 * the forward half cycle (D(T/2): final against initial positions). A smooth control (no
 * contact force, no shell, the R_ref = 2.001 a triangle, fcm.lubrication_tol = 1e-9) gives the
 * reversibility floor of the machinery: Stokes flow is reversible, so D(T/2) = 0 up to the
 * time-stepping and solver errors.
 *
 * Environment: SUSP_THREE_RREFS (default "2.01,2.001,2.0001"; add "0" for the smooth control,
 * left out of the default for its cost at lubrication_tol 1e-9),
 * SUSP_THREE_VARY (the R_ref whose box and dt are varied, default 2.001), SUSP_THREE_BOXES
 * ("16,12"), SUSP_THREE_DTS ("0.05,0.1"), SUSP_THREE_ANGLE (rotation of the triangle in the y-z
 * plane, degrees, default 0: one side along z), SUSP_THREE_SET (";"-separated key=value overrides
 * of the case, e.g. "flow.schedule=sine"). scripts/study_seed_collisions --three sets them. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "susp_test.h"

#include "backend.h"
#include "fcm.h"
#include "flow.h"
#include "integrate.h"
#include "options.h"
#include "scene.h"

enum { NSPH = 3, NPAIR = 3 };
static const int PAIR[NPAIR][2] = {{0, 1}, {0, 2}, {1, 2}};

typedef struct three_result {
  double rmin[NPAIR];  /* minimum centre distance of pairs 12, 13, 23 over whole steps (a) */
  double rfit[NPAIR];  /* the same from the parabola through the three around the minimum */
  double r_end[NPAIR]; /* centre distances at t = T */
  double fmax;         /* largest |F| on a sphere (units mu a^2 gamma) */
  double d_final;      /* D(T/2) of seed eq. 2.2.3 (a) */
  double d_at[3];      /* D(t') at t' = 1, 2, 3 / gamma */
  double disp[NSPH];   /* |(y, z)_i(T) - (y, z)_i(0)| */
  double dx_max;       /* max_i |x_i(T) - x_i(0)| (0 by the flow's symmetry) */
  double seconds;
  long accepted, rejected, solves, iterations;
} three_result;

static void set_key(susp_options *opts, const char *key, const char *value) {
  assert_int_equal(susp_options_set(opts, key, value, "test_lubric_seed_three_spheres", 0), 0);
}

/* Minimum-image difference a - b along one axis of a periodic box of side L. */
static double min_image(double a, double b, double L) {
  const double d = a - b;
  return d - L * nearbyint(d / L);
}

/* The case cases/ch2_three_spheres_oscillating.ini with this run's particles (csv), rho_ratio,
 * box side L, dt, and optionally scene.effects and fcm.lubrication_tol, then SUSP_THREE_SET. */
static susp_options *open_case(susp_ctx *ctx, const char *csv, double rho_ratio, double L,
                               double dt, const char *effects, const char *lubtol) {
  char value[128];
  const susp_opt_table *tables[32];
  const int nt = susp_backend_all_option_tables(tables, 32);
  susp_options *opts = NULL;
  assert_int_equal(susp_options_create(ctx, tables, nt, &opts), 0);
  const char *src = getenv("SUSP_SOURCE_DIR");
  char ini[512];
  snprintf(ini, sizeof ini, "%s/cases/ch2_three_spheres_oscillating.ini", src ? src : ".");
  assert_int_equal(susp_options_read_file(opts, ini), 0);
  set_key(opts, "particles.file", csv);
  snprintf(value, sizeof value, "%.17g", rho_ratio);
  set_key(opts, "particles.rho_ratio", value);
  snprintf(value, sizeof value, "%.17g, %.17g, %.17g", L, L, L);
  set_key(opts, "domain.length", value);
  snprintf(value, sizeof value, "%.17g", dt);
  set_key(opts, "time.dt", value);
  if (effects) set_key(opts, "scene.effects", effects);
  if (lubtol) set_key(opts, "fcm.lubrication_tol", lubtol);
  const char *extra = getenv("SUSP_THREE_SET");
  if (extra && *extra) {
    char buf[512];
    snprintf(buf, sizeof buf, "%s", extra);
    for (char *tok = strtok(buf, ";"); tok; tok = strtok(NULL, ";"))
      assert_int_equal(susp_options_set_override(opts, tok), 0);
  }
  return opts;
}

/* rref = 0: the smooth control (the 2.001 a triangle, no contact force, no shell). */
static void run_three(double rref, double L, double dt, three_result *res) {
  susp_ctx *ctx = susp_test_ctx();
  char dir[128], path[256], text[1024];
  susp_test_tmpdir_make(dir, sizeof dir, "seed_three");
  const int smooth = rref == 0.0;
  const double rr = smooth ? 2.001 : rref, side = rr + (rr - 2.0) / 5.0, c = 0.5 * L,
               h = side * sqrt(3.0) / 2.0,
               th = susp_test_env_real("SUSP_THREE_ANGLE", 0.0) * M_PI / 180.0;
  /* corners (y, z) about the centroid: the base along z, the apex at +y; rotated by th */
  const double yz[NSPH][2] = {
      {-h / 3.0, -0.5 * side}, {-h / 3.0, 0.5 * side}, {2.0 * h / 3.0, 0.0}};
  int len = snprintf(text, sizeof text, "x,y,z,radius\n");
  for (int i = 0; i < NSPH; i++)
    len += snprintf(text + len, sizeof text - (size_t)len, "%.17g,%.17g,%.17g,1\n", c,
                    c + cos(th) * yz[i][0] - sin(th) * yz[i][1],
                    c + sin(th) * yz[i][0] + cos(th) * yz[i][1]);
  snprintf(path, sizeof path, "%s/three.csv", dir);
  susp_test_write_text(path, text);

  susp_options *opts =
      open_case(ctx, path, smooth ? 1.0 : 0.5 * rref, L, dt,
                smooth ? "rotation, stresslet, lubrication" : NULL, smooth ? "1e-9" : NULL);
  const double period = susp_options_get_real(opts, "flow.period");
  susp_scene *scene = NULL;
  assert_int_equal(susp_scene_create(ctx, opts, &scene), 0);
  susp_backend *b = NULL;
  assert_int_equal(susp_backend_setup(ctx, fcm_backend_periodic(), scene, opts, &b), 0);
  susp_integrator *it = NULL;
  assert_int_equal(susp_integrator_create(ctx, scene, b, &it), 0);
  const long nsteps = lround(period / dt), half = nsteps / 2;
  assert_true(nsteps == 2 * half && fabs(nsteps * dt - period) < 1e-9 * period);
  double *hist = malloc((size_t)(nsteps + 1) * 3 * NSPH * sizeof(double)); /* [nsteps+1][3][3] */
  assert_non_null(hist);
  const susp_integrator_state *st = susp_integrator_get_state(it);
  res->fmax = 0.0;
  const double t0 = susp_wtime();
  for (long s = 0; s <= nsteps; s++) {
    assert_int_equal(susp_integrator_evaluate(it), 0);
    const susp_step_report *rep = susp_integrator_report(it);
    memcpy(hist + (size_t)s * 3 * NSPH, st->pos, 3 * NSPH * sizeof(double));
    for (int i = 0; i < NSPH; i++) {
      const double *f = rep->force + 3 * i;
      res->fmax = fmax(res->fmax, sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]));
    }
    if (s % 40 == 0)
      print_message(
          "   R_ref %g L %g dt %g: step %ld t %.2f, %ld sub-steps (%ld rejected), %.0f s\n", rref,
          L, dt, s, susp_integrator_time(it), st->accepted, st->rejected, susp_wtime() - t0);
    if (s < nsteps) assert_int_equal(susp_integrator_step(it), 0);
  }
  const susp_step_report *rep = susp_integrator_report(it);
  res->accepted = st->accepted;
  res->rejected = st->rejected;
  res->solves = rep->stats.solves;
  res->iterations = rep->stats.total_iterations;
  res->seconds = susp_wtime() - t0;

  /* pair distances over whole steps, their minima, and the parabola through the three around
     each minimum (the distance is smooth there) */
  for (int p = 0; p < NPAIR; p++) {
    long kmin = 0;
    double rmin = INFINITY, r3[3] = {0};
    for (long s = 0; s <= nsteps; s++) {
      const double *x = hist + (size_t)s * 3 * NSPH;
      double d2 = 0.0;
      for (int k = 0; k < 3; k++) {
        const double d = min_image(x[3 * PAIR[p][1] + k], x[3 * PAIR[p][0] + k], L);
        d2 += d * d;
      }
      const double r = sqrt(d2);
      if (r < rmin) {
        rmin = r;
        kmin = s;
      }
      if (s == nsteps) res->r_end[p] = r;
    }
    res->rmin[p] = res->rfit[p] = rmin;
    if (kmin > 0 && kmin < nsteps) {
      for (int q = 0; q < 3; q++) {
        const double *x = hist + (size_t)(kmin - 1 + q) * 3 * NSPH;
        double d2 = 0.0;
        for (int k = 0; k < 3; k++) {
          const double d = min_image(x[3 * PAIR[p][1] + k], x[3 * PAIR[p][0] + k], L);
          d2 += d * d;
        }
        r3[q] = sqrt(d2);
      }
      const double curv = r3[0] - 2.0 * r3[1] + r3[2];
      if (curv > 0.0) res->rfit[p] = r3[1] - (r3[2] - r3[0]) * (r3[2] - r3[0]) / (8.0 * curv);
    }
  }
  /* seed eq. 2.2.3 at t' = k dt: positions at T/2 + t' against T/2 - t' */
  for (long k = 0; k <= half; k++) {
    const double *xb = hist + (size_t)(half + k) * 3 * NSPH,
                 *xf = hist + (size_t)(half - k) * 3 * NSPH;
    double D = 0.0;
    for (int i = 0; i < NSPH; i++) {
      const double dy = min_image(xb[3 * i + 1], xf[3 * i + 1], L),
                   dz = min_image(xb[3 * i + 2], xf[3 * i + 2], L);
      D += sqrt(dy * dy + dz * dz) / NSPH;
    }
    for (int q = 0; q < 3; q++)
      if (k == lround((q + 1.0) / dt)) res->d_at[q] = D;
    if (k == half) res->d_final = D;
  }
  res->dx_max = 0.0;
  for (int i = 0; i < NSPH; i++) {
    const double *x0 = hist, *x1 = hist + (size_t)nsteps * 3 * NSPH;
    const double dy = min_image(x1[3 * i + 1], x0[3 * i + 1], L),
                 dz = min_image(x1[3 * i + 2], x0[3 * i + 2], L);
    res->disp[i] = sqrt(dy * dy + dz * dz);
    res->dx_max = fmax(res->dx_max, fabs(min_image(x1[3 * i], x0[3 * i], L)));
  }
  free(hist);
  susp_integrator_destroy(&it);
  susp_backend_destroy(&b);
  susp_scene_destroy(&scene);
  susp_options_destroy(&opts);
  susp_test_tmpdir_remove(dir);
  susp_ctx_destroy(&ctx);
}

/* The case's flow on one sphere (no lubrication, no contact): the periodic backend follows
 * flow.schedule, so a force-free sphere at y = c + dy moves with the background flow at its
 * centre (the periodic lattice of its stresslet images adds no velocity there, by symmetry):
 * z(t) - z(0) = gamma dy S(t), S the schedule's integral (common/flow.h; S(T/2) = T/2 with
 * normalise_strain), and it returns at t = T. Measured (L = 12, dt = 0.05): see the message. */
/* One period of the one-sphere run at time step dt: the largest |z - z_expected| over the whole
 * steps, and z(T/2) - z(0), z(T) - z(0). */
static void one_sphere(double dt, double *err, double *z_half, double *z_end, double *expect_half) {
  susp_ctx *ctx = susp_test_ctx();
  char dir[128], path[256], text[256];
  susp_test_tmpdir_make(dir, sizeof dir, "seed_three_one");
  const double L = 12.0, dy = 1.0, c = 0.5 * L; /* |z - c| <= 4 < L / 2 */
  snprintf(path, sizeof path, "%s/one.csv", dir);
  snprintf(text, sizeof text, "x,y,z,radius\n%.17g,%.17g,%.17g,1\n", c, c + dy, c);
  susp_test_write_text(path, text);
  susp_options *opts = open_case(ctx, path, 1.0, L, dt, "rotation, stresslet", NULL);
  susp_scene *scene = NULL;
  assert_int_equal(susp_scene_create(ctx, opts, &scene), 0);
  susp_backend *b = NULL;
  assert_int_equal(susp_backend_setup(ctx, fcm_backend_periodic(), scene, opts, &b), 0);
  susp_integrator *it = NULL;
  assert_int_equal(susp_integrator_create(ctx, scene, b, &it), 0);
  const susp_integrator_state *st = susp_integrator_get_state(it);
  const long nsteps = lround(scene->flow.period / dt);
  *err = 0.0;
  *expect_half = dy * susp_flow_schedule_integral(&scene->flow, 0.5 * scene->flow.period);
  for (long s = 1; s <= nsteps; s++) {
    assert_int_equal(susp_integrator_step(it), 0);
    const double expect = dy * susp_flow_schedule_integral(&scene->flow, susp_integrator_time(it)),
                 dz = min_image(st->pos[2], c, L);
    *err = fmax(*err, fabs(dz - expect));
    if (s == nsteps / 2) *z_half = dz;
  }
  *z_end = min_image(st->pos[2], c, L);
  susp_integrator_destroy(&it);
  susp_backend_destroy(&b);
  susp_scene_destroy(&scene);
  susp_options_destroy(&opts);
  susp_test_tmpdir_remove(dir);
  susp_ctx_destroy(&ctx);
}

/* The case's flow on one sphere (no lubrication, no contact): the periodic backend follows
 * flow.schedule, so a force-free sphere at y = c + 1 a moves with the background flow at its
 * centre (its periodic stresslet images add no velocity there, by symmetry): z(t) - z(0) =
 * gamma S(t), S the schedule's integral (common/flow.h; S(T/2) = T/2 with normalise_strain),
 * back to z(0) at t = T. The error is AB3's over the smoothed reversals (third order: halving
 * dt divides it by ~8) plus the solver's tolerance. */
static void test_scheduled_flow_reverses(void **state) {
  (void)state;
  double err[2], zh[2], ze[2], expect = 0.0;
  const double dts[2] = {0.05, 0.025};
  for (int k = 0; k < 2; k++) {
    one_sphere(dts[k], &err[k], &zh[k], &ze[k], &expect);
    print_message("   one sphere at y = c + 1, dt %g: z(T/2) - z(0) = %.6f (expected %.6f), "
                  "z(T) - z(0) = %.2e, max |z - z_expected| %.2e\n",
                  dts[k], zh[k], expect, ze[k], err[k]);
  }
  assert_true(fabs(expect - 4.0) < 1e-12); /* gamma T / 2 = 4 strain units per half period */
  /* the tolerances: measured (see docs/lubrication_seed_studies.md §2.2.2) x 2-3 */
  assert_true(fabs(zh[0] - expect) < 1e-3 && fabs(ze[0]) < 3e-3 && err[0] < 5e-3);
  assert_true(err[1] < err[0] / 4.0); /* at least second order: the flow follows s(t) */
}

/* Comma-separated list from the environment (or dflt) into out[cap] strings. */
static int split_env(const char *name, const char *dflt, char *buf, size_t len, char **out,
                     int cap) {
  const char *v = getenv(name);
  snprintf(buf, len, "%s", v && *v ? v : dflt);
  int n = 0;
  for (char *tok = strtok(buf, ","); tok && n < cap; tok = strtok(NULL, ","))
    out[n++] = tok;
  return n;
}

static void print_result(double rref, double L, double dt, const three_result *r) {
  print_message("| %g | %g | %g | %.6f / %.6f / %.6f | %.6f / %.6f / %.6f | %.4g | %.4e | %.3e, "
                "%.3e, %.3e | %.4f, %.4f, %.4f | %.1e | %ld (%ld) | %ld | %ld | %.0f |\n",
                rref, L, dt, r->rfit[0], r->rfit[1], r->rfit[2], r->r_end[0], r->r_end[1],
                r->r_end[2], r->fmax, r->d_final, r->d_at[0], r->d_at[1], r->d_at[2], r->disp[0],
                r->disp[1], r->disp[2], r->dx_max, r->accepted, r->rejected, r->solves,
                r->iterations, r->seconds);
}

static void test_seed_three_spheres(void **state) {
  (void)state;
  char rb[128], bb[64], db[64], *rn[8], *bn[4], *dn[4];
  const int nr = split_env("SUSP_THREE_RREFS", "2.01,2.001,2.0001", rb, sizeof rb, rn, 8);
  const int nb = split_env("SUSP_THREE_BOXES", "16,12", bb, sizeof bb, bn, 4);
  const int nd = split_env("SUSP_THREE_DTS", "0.05,0.1", db, sizeof db, dn, 4);
  const double vary = susp_test_env_real("SUSP_THREE_VARY", 2.001), L0 = atof(bn[0]),
               dt0 = atof(dn[0]);
  if (strcmp(rn[0], "none") == 0) return; /* SUSP_THREE_RREFS=none: the one-sphere test only */
  print_message("| R_ref | L | dt | r_min 12 / 13 / 23 (fitted) | r(T) 12 / 13 / 23 | |F|_max | "
                "D(T/2) | D(1), D(2), D(3) | |d_i| 1, 2, 3 | max|dx| | sub-steps (rej) | solves | "
                "its | s |\n");
  /* The tolerances, from the measurements at R_ref = 2.001 a (docs/lubrication_seed_studies.md
   * §2.2.2): tol_box_dt, the relative change of D(T/2) when L (16 -> 12) or dt (0.05 -> 0.1)
   * changes alone (measured 1.9e-2 for L, 3e-10 for dt: the step controller's sub-steps, not
   * dt, resolve the contacts); tol_r, the same, absolute, on each pair's fitted minimum centre
   * distance (measured 1e-6, for a shell of 1e-3 a). */
  static const double tol_box_dt = 5e-2, tol_r = 2e-5;
  three_result res[8];
  double rrefs[8];
  for (int q = 0; q < nr; q++) {
    rrefs[q] = atof(rn[q]);
    run_three(rrefs[q], L0, dt0, &res[q]);
    print_result(rrefs[q], L0, dt0, &res[q]);
    const three_result *r = &res[q];
    for (int p = 0; p < NPAIR; p++)
      assert_true(r->rmin[p] > 2.0); /* no overlap */
    /* the flow keeps the spheres in their plane x = const up to the solver's tolerance (1e-6
       relative; measured 3e-7 a over the period at R_ref = 2.001 a) */
    assert_true(r->dx_max < 1e-5);
    if (rrefs[q] > 0.0) {
      /* contact is made, and its deepest point lies inside the shell 2 a < r < R_ref */
      double rm = INFINITY;
      for (int p = 0; p < NPAIR; p++)
        rm = fmin(rm, r->rfit[p]);
      assert_true(r->fmax > 0.0);
      assert_true(rm > 2.0 && rm < rrefs[q]);
    } else {
      assert_true(r->fmax == 0.0);
    }
  }
  /* irreversibility grows with the roughness (seed Fig. 2.6 / 2.7): D(T/2) strictly increasing
     with R_ref, and every rough run above the smooth control */
  for (int q = 0; q < nr; q++)
    for (int p = 0; p < nr; p++)
      if (rrefs[q] > rrefs[p]) {
        print_message("   D(T/2): R_ref %g %.4e > R_ref %g %.4e\n", rrefs[q], res[q].d_final,
                      rrefs[p], res[p].d_final);
        assert_true(res[q].d_final > res[p].d_final);
      }
  /* box and dt, each changed alone, for R_ref = vary */
  three_result base;
  int have_base = 0;
  for (int q = 0; q < nr; q++)
    if (rrefs[q] == vary) {
      base = res[q];
      have_base = 1;
    }
  if (!have_base) return;
  for (int ib = 0; ib < nb; ib++)
    for (int id = 0; id < nd; id++) {
      if ((ib > 0 && id > 0) || (ib == 0 && id == 0)) continue;
      const double L = atof(bn[ib]), dt = atof(dn[id]);
      three_result r;
      run_three(vary, L, dt, &r);
      print_result(vary, L, dt, &r);
      const double dd = fabs(r.d_final / base.d_final - 1.0);
      double dr = 0.0;
      for (int p = 0; p < NPAIR; p++)
        dr = fmax(dr, fabs(r.rfit[p] - base.rfit[p]));
      print_message("   against L %g, dt %g: D(T/2) %.2e (tolerance %.0e), r_min %.2e (tolerance "
                    "%.0e)\n",
                    L0, dt0, dd, tol_box_dt, dr, tol_r);
      assert_true(dd < tol_box_dt);
      assert_true(dr < tol_r);
    }
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_scheduled_flow_reverses),
                                     cmocka_unit_test(test_seed_three_spheres)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
