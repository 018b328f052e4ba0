/* Lubrication in the coupled FCM solve (fcm/include/lubrication.h), periodic box: two spheres
 * under equal and opposite forces (squeeze along the line of centres, sliding across it) and
 * torques, at gaps 1e-1 .. 1e-4 (of the mean radius), lambda = 1 and 0.5, against the exact
 * two-sphere mobility: the 12 x 12 force-velocity block of the exact grand resistance
 * (Jeffrey & Onishi 1984 / Jeffrey 1992 functions, regularised twin-multipole sums of
 * fcm/lubrication/, validated in test_resistance_exact.c; stresslets free), inverted.
 *
 * Set-up: box 12 x 12 x 12 (a = 1), grid 3 points per smallest radius, stresslet and GMRES
 * tolerances 1e-6, pair along a tilted axis. Expected error of the
 * relative motion: what the correction does not remove, i.e. the difference between the
 * FCM solver's pair response and the Gaussian closed forms the correction tables subtract
 * (grid discretisation at 3 points per radius, periodic images: Hasimoto 2.837 a/L acts on
 * the pair's mean motion, the force dipole's images on the relative motion as (a/L)^3), plus
 * the table interpolation error (4.5e-7). That difference is an O(1) part of the FCM pair
 * resistance, so its relative effect on the relative velocity falls like the gap as the
 * exact 1/xi (squeeze) part takes over: squeeze tolerance c xi (c = 0.07 at lambda = 1, 0.02
 * at 0.5; measured errors 3.4e-3, 4.5e-4, 4.7e-5, 7e-7 and 8.8e-4, 1.2e-4, 1.3e-5, 4e-8), with
 * a floor of 1e-5 (the solver tolerances, 1e-6 of the mean motion, on a relative velocity
 * 1e-5 of it at xi = 1e-4). Sliding resistance grows only like log(1/xi), so its error stays
 * at the level of the periodic images of the sliding pair: measured 7.9e-3..8.6e-3 (lambda 1)
 * and 2.7e-3..3.2e-3 (0.5) in this box, 3.3e-3..3.6e-3 (lambda 1) in a 16^3 box, i.e. scaling
 * as (a/L)^3; tolerance 1.5e-2 and 6e-3. Rotation (torques): measured 2.7e-5..4.5e-5,
 * tolerance 1e-4. GMRES iterations (printed) are bounded by 10. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "susp_test.h"

#include "fcm.h"
#include "flow.h"
#include "lubrication.h"
#include "resistance.h"

enum { LB = SUSP_RES_MAT_N, LH = SUSP_RES_MAT_N / 2 };

static susp_options *make_options(susp_ctx *ctx, const char *solver) {
  const susp_opt_table *tables[1] = {fcm_option_table()};
  susp_options *opts = NULL;
  assert_int_equal(susp_options_create(ctx, tables, 1, &opts), 0);
  assert_int_equal(susp_options_set(opts, "fcm.stresslet_tol", "1e-6", NULL, 0), 0);
  assert_int_equal(susp_options_set(opts, "fcm.lubrication_tol", "1e-6", NULL, 0), 0);
  assert_int_equal(susp_options_set(opts, "fcm.lubrication_solver", solver, NULL, 0), 0);
  return opts;
}

/* Exact mobility of the free pair: U [12] for loads F [12] (F1, T1, F2, T2). */
static void exact_motion(susp_ctx *ctx, const susp_res_pair *pair, double lambda, double xi,
                         const double d[3], const double *F, double *U) {
  susp_res_values v;
  assert_int_equal(susp_res_pair_series(ctx, pair, xi, 0, &v), 0);
  double R[LB * LB], A[144];
  susp_res_matrix(&v, 1.0, lambda, d, R);
  for (int r = 0; r < 12; r++)
    for (int c = 0; c < 12; c++)
      A[12 * r + c] = R[((r / 6) * LH + r % 6) * LB + (c / 6) * LH + c % 6];
  lapack_int piv[12];
  memcpy(U, F, 12 * sizeof(double));
  assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, 12, 1, A, 12, piv, U, 1), 0);
}

/* One periodic backend with lubrication for radii 1 and lambda (positions come with each
 * mobility call). */
typedef struct rig {
  susp_ctx *ctx;
  susp_options *opts;
  susp_scene sc;
  const susp_backend_ops *ops;
  void *data;
  double lambda;
} rig;

static void rig_open(rig *g, const char *solver, double lambda) {
  memset(g, 0, sizeof *g);
  g->ctx = susp_test_ctx();
  g->lambda = lambda;
  g->opts = make_options(g->ctx, solver);
  susp_scene *sc = &g->sc;
  snprintf(sc->backend, sizeof sc->backend, "fcm");
  const double L[3] = {12.0, 12.0, 12.0};
  assert_int_equal(susp_domain_init(g->ctx, SUSP_DOMAIN_PERIODIC, L, &sc->domain), 0);
  sc->viscosity = 1.0;
  sc->flow.kind = SUSP_FLOW_NONE;
  sc->effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION;
  assert_int_equal(susp_particles_create(g->ctx, 2, &sc->particles), 0);
  sc->particles->radius[0] = 1.0;
  sc->particles->radius[1] = lambda;
  g->ops = fcm_backend_periodic();
  assert_int_equal(g->ops->setup(g->ctx, sc, g->opts, &g->data), 0);
}

static void rig_close(rig *g) {
  g->ops->destroy(&g->data);
  susp_particles_destroy(&g->sc.particles);
  susp_options_destroy(&g->opts);
  susp_ctx_destroy(&g->ctx);
}

typedef struct fcm_run {
  double U[12];
  int iterations;
  susp_solver_reason reason;
} fcm_run;

/* Sphere 1 (radius 1) at c - (r/2) d, sphere 2 (radius lambda) at c + (r/2) d, loads F [12]. */
static void fcm_motion(rig *g, double xi, const double d[3], const double *F, fcm_run *run) {
  const double cen[3] = {6.1, 5.9, 6.05}, r = (1.0 + g->lambda) * (1.0 + 0.5 * xi);
  double pos[6], rad[2] = {1.0, g->lambda};
  for (int k = 0; k < 3; k++) {
    pos[k] = cen[k] - 0.5 * r * d[k];
    pos[3 + k] = cen[k] + 0.5 * r * d[k];
  }
  const double force[6] = {F[0], F[1], F[2], F[6], F[7], F[8]};
  const double torque[6] = {F[3], F[4], F[5], F[9], F[10], F[11]};
  double vel[6], om[6], S[10];
  const susp_state st = {2, 0.0, pos, NULL, rad};
  const susp_loads ld = {force, torque};
  susp_motion out = {vel, om, S, {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
  assert_int_equal(g->ops->mobility(g->data, &st, &ld, &out), 0);
  for (int s = 0; s < 2; s++)
    for (int k = 0; k < 3; k++) {
      run->U[6 * s + k] = vel[3 * s + k];
      run->U[6 * s + 3 + k] = om[3 * s + k];
    }
  run->iterations = out.stats.iterations;
  run->reason = out.stats.reason;
}

static void unit(double *v) {
  const double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int k = 0; k < 3; k++)
    v[k] /= n;
}

/* Relative motion (2 - 1) projected on e, of translation (rot = 0) or rotation (rot = 1). */
static double relative(const double *U, const double *e, int rot) {
  double s = 0.0;
  for (int k = 0; k < 3; k++)
    s += (U[6 + 3 * rot + k] - U[3 * rot + k]) * e[k];
  return s;
}

static const double XIS[4] = {1e-1, 1e-2, 1e-3, 1e-4};

/* Modes 0: squeeze (F along d), 1: sliding (F across d), 2: rotation (T across d); tol
 * [3][4] per mode and gap. */
static void run_lambda(double lambda, const double tol[3][4]) {
  rig g;
  rig_open(&g, "gmres", lambda);
  susp_res_twin *twin = NULL;
  susp_res_pair *pair = NULL;
  assert_int_equal(susp_res_twin_create(g.ctx, 200, &twin), 0);
  assert_int_equal(susp_res_pair_create(g.ctx, twin, lambda, &pair), 0);
  double d[3] = {0.3, -0.2, 0.93}, e[3] = {1.0, 0.4, 0.0};
  unit(d);
  const double de = e[0] * d[0] + e[1] * d[1] + e[2] * d[2];
  for (int k = 0; k < 3; k++)
    e[k] -= de * d[k];
  unit(e);
  static const char *names[3] = {"squeeze", "sliding", "rotation"};
  for (int mode = 0; mode < 3; mode++) {
    const double *dir = mode == 0 ? d : e;
    double F[12] = {0};
    for (int k = 0; k < 3; k++) { /* equal and opposite: sphere 1 pushed towards sphere 2 */
      F[(mode == 2 ? 3 : 0) + k] = dir[k];
      F[(mode == 2 ? 9 : 6) + k] = -dir[k];
    }
    for (int q = 0; q < 4; q++) {
      double Ue[12];
      exact_motion(g.ctx, pair, lambda, XIS[q], d, F, Ue);
      fcm_run run;
      fcm_motion(&g, XIS[q], d, F, &run);
      assert_int_equal(run.reason, SUSP_SOLVER_CONVERGED);
      const double re = relative(Ue, dir, mode == 2), rf = relative(run.U, dir, mode == 2);
      const double err = fabs(rf - re) / fabs(re);
      print_message("%-8s lambda %.2f xi %.0e: relative %s exact %.6e fcm %.6e err %.2e "
                    "(tol %.1e), GMRES %d\n",
                    names[mode], lambda, XIS[q], mode == 2 ? "Omega" : "U", re, rf, err,
                    tol[mode][q], run.iterations);
      assert_true(err < tol[mode][q]);
      assert_true(run.iterations <= 10);
    }
  }
  susp_res_pair_destroy(&pair);
  susp_res_twin_destroy(&twin);
  rig_close(&g);
}

static void test_pair_equal(void **state) {
  (void)state;
  const double tol[3][4] = {
      {7e-3, 7e-4, 7e-5, 1e-5}, {1.5e-2, 1.5e-2, 1.5e-2, 1.5e-2}, {1e-4, 1e-4, 1e-4, 1e-4}};
  run_lambda(1.0, tol);
}

static void test_pair_half(void **state) {
  (void)state;
  const double tol[3][4] = {
      {2e-3, 2e-4, 2e-5, 1e-5}, {6e-3, 6e-3, 6e-3, 6e-3}, {1e-4, 1e-4, 1e-4, 1e-4}};
  run_lambda(0.5, tol);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_pair_equal),
      cmocka_unit_test(test_pair_half),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
