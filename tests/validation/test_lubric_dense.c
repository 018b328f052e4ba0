/* The production lubrication solve (CHOLMOD-preconditioned GMRES, fcm.lubrication_solver =
 * gmres) against the dense direct reference (fcm.lubrication_solver = dense: I + M R^L
 * assembled from 6n homogeneous FCM solves, LAPACK dgesv) on small clusters, periodic box (with
 * a background shear, so the strain-driven lubrication forces are exercised) and channel
 * (Couette flow, spheres near both walls: the wall blocks and the moving-wall terms).
 * Both paths use the same FCM mobility (stresslet CG to 1e-10) and end with the same
 * physical solve, so they differ by the GMRES tolerance (1e-10) times the conditioning:
 * asserted max |U_gmres - U_dense| / max |U_dense| < 1e-7 (measured values printed); the
 * stresslets, which include the lubrication stresslets R^L_SU u whose 1/xi resistances
 * amplify the velocity difference of a pair at gap 1e-4, to 1e-5. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "susp_test.h"

#include "fcm.h"
#include "flow.h"
#include "lubric_solver_compare.h"

static double rnd(unsigned long long *st) {
  *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*st >> 11) * (1.0 / 9007199254740992.0);
}

/* The solver (gmres or dense) on the nested route: its stresslet CG and the dense reference
 * truncate the stresslet envelope alike, so the two agree to the solver tolerance (the saddle
 * route, which does not, differs by 3.6e-7 here and is checked against the dense reference in
 * test_lubric_saddle.c). */
static void solve(susp_ctx *ctx, susp_scene *sc, const char *solver, int n, const double *pos,
                  const double *rad, const double *F, const double *T, lubric_result *r) {
  const char *const set[] = {"fcm.lubrication_solver", solver, "fcm.lubrication_route", "nested",
                             NULL};
  lubric_solve(ctx, sc, set, n, pos, rad, F, T, r);
}

/* n spheres on a jittered chain along z with gaps from gaps[], lateral offsets, radii rad;
 * y (may be NULL) fixes the heights instead of jittering them. */
static void chain(int n, const double *rad, const double *gaps, const double c0[3], const double *y,
                  unsigned long long seed, double *pos, double *F, double *T) {
  unsigned long long s = seed;
  double z = c0[2];
  for (int i = 0; i < n; i++) {
    if (i > 0) {
      const double abar = 0.5 * (rad[i - 1] + rad[i]), r = rad[i - 1] + rad[i] + gaps[i - 1] * abar;
      const double dx = 0.3 * (rnd(&s) - 0.5) * r;
      const double dy = y ? y[i] - y[i - 1] : 0.3 * (rnd(&s) - 0.5) * r;
      const double dz = sqrt(r * r - dx * dx - dy * dy);
      pos[3 * i] = pos[3 * (i - 1)] + dx;
      pos[3 * i + 1] = pos[3 * (i - 1) + 1] + dy;
      z += dz;
      pos[3 * i + 2] = z;
    } else {
      for (int k = 0; k < 3; k++)
        pos[k] = c0[k];
    }
    if (y) pos[3 * i + 1] = y[i];
    for (int k = 0; k < 3; k++) {
      F[3 * i + k] = rnd(&s) - 0.5;
      T[3 * i + k] = rnd(&s) - 0.5;
    }
  }
}

static void test_dense_periodic(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  enum { N = 6 };
  const double rad[N] = {1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  const double gaps[N - 1] = {1e-3, 0.3, 2e-2, 0.6, 1e-4};
  const double c0[3] = {3.2, 2.9, 0.3};
  double pos[3 * N], F[3 * N], T[3 * N];
  chain(N, rad, gaps, c0, NULL, 7, pos, F, T);
  susp_scene sc;
  const double L[3] = {6.0, 6.0, 14.0};
  lubric_sheared_box(ctx, L, N, rad, &sc);
  lubric_result g, d;
  solve(ctx, &sc, "gmres", N, pos, rad, F, T, &g);
  solve(ctx, &sc, "dense", N, pos, rad, F, T, &d);
  const double ev = lubric_max_rel(g.vel, d.vel, 3 * N), eo = lubric_max_rel(g.om, d.om, 3 * N);
  const double es = lubric_max_rel(g.S, d.S, 5 * N);
  print_message("periodic, %d spheres, gaps 1e-4..0.6, shear: GMRES %d iterations; "
                "|dU| %.2e |dOmega| %.2e |dS| %.2e (relative to max)\n",
                N, g.iterations, ev, eo, es);
  assert_true(ev < 1e-7 && eo < 1e-7 && es < 1e-5);
  susp_particles_destroy(&sc.particles);
  susp_ctx_destroy(&ctx);
}

static void test_dense_channel(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  enum { N = 4 };
  const double rad[N] = {1.0, 0.5, 0.5, 1.0};
  const double gaps[N - 1] = {1e-2, 1e-3, 0.05};
  const double c0[3] = {3.0, 1.05, 0.4}, L[3] = {6.0, 3.8, 7.0};
  /* heights: near the bottom wall (gaps 5e-2, 2e-2 of a), between, near the top (3e-3) */
  const double y[N] = {1.05, 0.51, 1.4, L[1] - 1.0 - 3e-3};
  double pos[3 * N], F[3 * N], T[3 * N];
  chain(N, rad, gaps, c0, y, 11, pos, F, T);
  susp_scene sc;
  memset(&sc, 0, sizeof sc);
  snprintf(sc.backend, sizeof sc.backend, "fcm");
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, L, &sc.domain), 0);
  sc.viscosity = 1.0;
  sc.flow.kind = SUSP_FLOW_COUETTE;
  sc.flow.viscosity = 1.0;
  sc.flow.shear_rate = 0.5;
  sc.flow.schedule = SUSP_SCHEDULE_STEADY;
  sc.effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION;
  assert_int_equal(susp_particles_create(ctx, N, &sc.particles), 0);
  memcpy(sc.particles->radius, rad, sizeof rad);
  lubric_result g, d;
  solve(ctx, &sc, "gmres", N, pos, rad, F, T, &g);
  solve(ctx, &sc, "dense", N, pos, rad, F, T, &d);
  const double ev = lubric_max_rel(g.vel, d.vel, 3 * N), eo = lubric_max_rel(g.om, d.om, 3 * N);
  const double es = lubric_max_rel(g.S, d.S, 5 * N);
  print_message("channel, %d spheres (lambda 0.5), near both walls, Couette: GMRES %d "
                "iterations; |dU| %.2e |dOmega| %.2e |dS| %.2e\n",
                N, g.iterations, ev, eo, es);
  assert_true(ev < 1e-7 && eo < 1e-7 && es < 1e-5);
  susp_particles_destroy(&sc.particles);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_dense_periodic),
                                     cmocka_unit_test(test_dense_channel)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
