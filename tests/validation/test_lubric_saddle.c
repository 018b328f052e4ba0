/* The saddle-point route of the lubricated solve (fcm.lubrication_route = saddle: one GMRES over
 * the velocities and the stresslets together, one Stokes solve per iteration,
 * fcm/lubrication/lub_solve.c) against the nested route (GMRES over (I + M R^L) u = b, every M
 * a stresslet CG) and the dense direct reference (fcm.lubrication_solver = dense: I + M R^L
 * assembled column by column from 6n constrained FCM solves, LAPACK dgesv), on small dense
 * clusters with stresslets on: a periodic box in simple shear (12 spheres on a 2 x 2 x 3
 * lattice, gaps 1e-3 a, 2e-2 a and 0.3 a along the three axes, so that every sphere has a pair
 * at 1e-3) and a channel in Couette flow (8 spheres, a 2 x 2 x 2 lattice with gaps 1e-3 and
 * 5e-2, the lower layer 2e-2 a above the bottom wall and the upper 0.1 a below the top, so both
 * walls' blocks act), random forces and torques.
 *
 * Tolerances: every solve to 1e-10 (GMRES relative residual and stresslet CG). The three routes
 * solve the same linear problem (the saddle system's Schur complement in the stresslets is the
 * nested route's I + M R^L), so they differ by the solver tolerance times the conditioning of
 * the lubricated system, whose resistances grow like 1/xi: ~1e3 at xi = 1e-3, i.e. ~1e-7 in
 * the velocities; asserted max |U - U_dense| / max |U_dense| < 1e-7 for both iterative routes
 * (as tests/validation/test_lubric_dense.c for the nested one). The stresslets include the
 * lubrication stresslets R^L_SU u, which amplify a pair's velocity difference by another
 * 1/xi: asserted to 1e-5 (the same test's bound). Also asserted: the saddle route makes fewer
 * Stokes solves than the nested one (counted by the solvers' timers, fcm.solve /
 * fcm.channel.solve). Measured values and the counts are printed. */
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

/* solver (gmres | dense) on route (saddle | nested), on a coarse grid (a/h = 2) and table (50
 * nodes): the routes are compared on the same discrete operator, whatever its accuracy */
static void solve(susp_ctx *ctx, susp_scene *sc, const char *solver, const char *route, int n,
                  const double *pos, const double *rad, const double *F, const double *T,
                  lubric_result *r) {
  const char *const set[] = {"fcm.lubrication_solver",
                             solver,
                             "fcm.lubrication_route",
                             route,
                             "fcm.lubrication_table_nodes",
                             "50",
                             "fcm.points_per_radius",
                             "2",
                             NULL};
  lubric_solve(ctx, sc, set, n, pos, rad, F, T, r);
}

/* nx x ny x nz spheres of radius 1 from corner c0, neighbours gap[d] apart along axis d;
 * random loads. */
static int lattice(const int nn[3], const double gap[3], const double c0[3],
                   unsigned long long seed, double *pos, double *F, double *T) {
  unsigned long long s = seed;
  int n = 0;
  for (int i = 0; i < nn[0]; i++)
    for (int j = 0; j < nn[1]; j++)
      for (int k = 0; k < nn[2]; k++) {
        const int ijk[3] = {i, j, k};
        for (int d = 0; d < 3; d++)
          pos[3 * n + d] = c0[d] + ijk[d] * (2.0 + gap[d]);
        for (int d = 0; d < 3; d++) {
          F[3 * n + d] = rnd(&s) - 0.5;
          T[3 * n + d] = rnd(&s) - 0.5;
        }
        n++;
      }
  return n;
}

static void check(susp_ctx *ctx, susp_scene *sc, const char *what, int n, const double *pos,
                  const double *rad, const double *F, const double *T) {
  static lubric_result sa, ne, de; /* static: three results of up to LUBRIC_NMAX spheres each */
  solve(ctx, sc, "gmres", "saddle", n, pos, rad, F, T, &sa);
  solve(ctx, sc, "gmres", "nested", n, pos, rad, F, T, &ne);
  solve(ctx, sc, "dense", "nested", n, pos, rad, F, T, &de);
  const double sv = lubric_max_rel(sa.vel, de.vel, 3 * n), so = lubric_max_rel(sa.om, de.om, 3 * n);
  const double ss = lubric_max_rel(sa.S, de.S, 5 * n);
  const double nv = lubric_max_rel(ne.vel, de.vel, 3 * n), no = lubric_max_rel(ne.om, de.om, 3 * n);
  const double ns = lubric_max_rel(ne.S, de.S, 5 * n);
  print_message("%s, %d spheres: saddle %d GMRES iterations, %ld Stokes solves; nested %d "
                "iterations, %ld solves; dense %ld solves\n"
                "  saddle - dense: |dU| %.2e |dOmega| %.2e |dS| %.2e; nested - dense: %.2e %.2e "
                "%.2e (relative to max)\n",
                what, n, sa.iterations, sa.stokes, ne.iterations, ne.stokes, de.stokes, sv, so, ss,
                nv, no, ns);
  assert_true(sv < 1e-7 && so < 1e-7 && ss < 1e-5);
  assert_true(nv < 1e-7 && no < 1e-7 && ns < 1e-5);
  assert_true(sa.stokes > 0 && sa.stokes < ne.stokes);
}

static void test_saddle_periodic(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const int nn[3] = {2, 2, 3};
  const double gap[3] = {1e-3, 2e-2, 0.3}, c0[3] = {2.0, 2.0, 2.0};
  double pos[3 * LUBRIC_NMAX], F[3 * LUBRIC_NMAX], T[3 * LUBRIC_NMAX], rad[LUBRIC_NMAX];
  const int n = lattice(nn, gap, c0, 5, pos, F, T);
  for (int i = 0; i < n; i++)
    rad[i] = 1.0;
  susp_scene sc;
  const double L[3] = {8.0, 8.0, 10.0};
  lubric_sheared_box(ctx, L, n, rad, &sc);
  check(ctx, &sc, "periodic, shear, gaps 1e-3 / 2e-2 / 0.3", n, pos, rad, F, T);
  susp_particles_destroy(&sc.particles);
  susp_ctx_destroy(&ctx);
}

static void test_saddle_channel(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const int nn[3] = {2, 2, 2};
  const double gap[3] = {1e-3, 5e-2, 1e-3}, c0[3] = {2.0, 1.02, 2.0};
  /* heights 1.02 (wall gap 2e-2) and 3.07; top wall at 4.17: gap 0.1 */
  const double L[3] = {8.0, 1.02 + 2.05 + 1.1, 8.0};
  double pos[3 * LUBRIC_NMAX], F[3 * LUBRIC_NMAX], T[3 * LUBRIC_NMAX], rad[LUBRIC_NMAX];
  const int n = lattice(nn, gap, c0, 9, pos, F, T);
  for (int i = 0; i < n; i++)
    rad[i] = 1.0;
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
  assert_int_equal(susp_particles_create(ctx, n, &sc.particles), 0);
  memcpy(sc.particles->radius, rad, sizeof(double) * (size_t)n);
  check(ctx, &sc, "channel, Couette, both walls, gaps 1e-3 / 5e-2", n, pos, rad, F, T);
  susp_particles_destroy(&sc.particles);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_saddle_periodic),
                                     cmocka_unit_test(test_saddle_channel)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
