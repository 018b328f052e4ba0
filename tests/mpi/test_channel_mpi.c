/* Channel Stokes solver under MPI (1 and 2 ranks): the slab-decomposed solve on
 * MPI_COMM_WORLD equals the serial solve on MPI_COMM_SELF (max relative difference below
 * 1e-10, the requirement), for the manufactured force plus a pseudo-random force
 * (all modes, Nyquist included) and a Couette flow (tests/support/channel_testing.h); and the
 * full backend mobility (channel_backend.c: forces, torques, stresslets by CG) of a random
 * suspension in Couette flow. */
#include <math.h>
#include <stdlib.h>

#include "susp_test.h"

#include "channel_backend_testing.h"
#include "channel_testing.h"

static double rnd(uint64_t *s) { /* splitmix64 (Steele, Lea & Flood 2014) */
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53 - 0.5;
}

/* Force at a global grid point: manufactured + 1e-2 x a value hashed from the index (the
 * same on every decomposition). */
static void force_at(const chan_mms *m, const double x[3], int gi, int j, int k, double f[3]) {
  double u[3];
  chan_mms_eval(m, x, u, f);
  uint64_t s = (uint64_t)(1000003 * gi + 7919 * j + k);
  for (int c = 0; c < 3; c++)
    f[c] += 1e-2 * rnd(&s);
}

static fcm_channel *solve_on(susp_ctx *ctx, const chan_mms *m, const int n[3]) {
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, m->L, &dom), 0);
  fcm_channel *ch = NULL;
  assert_int_equal(fcm_channel_create(ctx, &ch), 0);
  assert_int_equal(fcm_channel_setup(ch, &dom, m->mu, n, 0), 0);
  int nxl, x0;
  fcm_channel_slab(ch, &nxl, &x0);
  double *g = fcm_channel_grid(ch);
  for (int i = 0; i < nxl; i++)
    for (int k = 0; k < n[2]; k++)
      for (int j = 0; j < n[1]; j++) {
        double x[3];
        chan_point(ch, i, j, k, x);
        force_at(m, x, x0 + i, j, k, g + fcm_channel_index(ch, i, j, k));
      }
  susp_flow fl = {0};
  fl.kind = SUSP_FLOW_COUETTE;
  fl.viscosity = m->mu;
  fl.shear_rate = 0.4;
  assert_int_equal(fcm_channel_solve(ch, &fl, 0.0), 0);
  return ch;
}

static void test_ranks_agree(void **state) {
  (void)state;
  susp_ctx *world = susp_test_ctx(), *self = NULL;
  assert_int_equal(susp_ctx_create(MPI_COMM_SELF, &self), 0);
  const chan_mms m = chan_mms_default();
  const int n[3] = {8, 21, 8};
  fcm_channel *cw = solve_on(world, &m, n), *cs = solve_on(self, &m, n);
  int nxl, x0, sl, s0;
  fcm_channel_slab(cw, &nxl, &x0);
  fcm_channel_slab(cs, &sl, &s0);
  assert_int_equal(sl, n[0]);
  const double *gw = fcm_channel_grid(cw), *gs = fcm_channel_grid(cs);
  double d = 0.0, umax = 0.0;
  for (int i = 0; i < nxl; i++)
    for (int k = 0; k < n[2]; k++)
      for (int j = 0; j < n[1]; j++)
        for (int c = 0; c < 3; c++) {
          const double a = gw[fcm_channel_index(cw, i, j, k) + c];
          const double b = gs[fcm_channel_index(cs, x0 + i, j, k) + c];
          d = fmax(d, fabs(a - b));
          umax = fmax(umax, fabs(b));
        }
  MPI_Allreduce(MPI_IN_PLACE, &d, 1, MPI_DOUBLE, MPI_MAX, susp_ctx_comm(world));
  MPI_Allreduce(MPI_IN_PLACE, &umax, 1, MPI_DOUBLE, MPI_MAX, susp_ctx_comm(world));
  print_message("ranks vs serial: max |diff| / max |u| = %.3e\n", d / umax);
  assert_true(d < 1e-10 * umax);
  fcm_channel_destroy(&cw);
  fcm_channel_destroy(&cs);
  susp_ctx_destroy(&self);
  susp_ctx_destroy(&world);
}

static void backend_solve(susp_ctx *ctx, const susp_scene *sc, const double *F, const double *T,
                          double *V, double *W, double *S, int *iters) {
  susp_options *opts = cbt_options(ctx);
  fcm_chan_backend *b = NULL;
  assert_int_equal(fcm_chan_backend_setup(ctx, sc, opts, &b), 0);
  const susp_state st = {sc->particles->n, 0.0, sc->particles->pos, NULL, sc->particles->radius};
  const susp_loads ld = {F, T};
  susp_motion out = {V, W, S, {0}, NULL};
  assert_int_equal(fcm_chan_backend_mobility(b, &st, &ld, &out), 0);
  assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
  *iters = out.stats.iterations;
  fcm_chan_backend_destroy(&b);
  susp_options_destroy(&opts);
}

static double max_rel_diff(const double *a, const double *b, int m) {
  double d = 0.0, s = 0.0;
  for (int k = 0; k < m; k++) {
    d = fmax(d, fabs(a[k] - b[k]));
    s = fmax(s, fabs(b[k]));
  }
  return d / s;
}

static void test_backend_ranks_agree(void **state) {
  (void)state;
  susp_ctx *world = susp_test_ctx(), *self = NULL;
  assert_int_equal(susp_ctx_create(MPI_COMM_SELF, &self), 0);
  enum { NP = 10 };
  const double L[3] = {10.0, 8.0, 10.0};
  susp_scene sc;
  cbt_scene(world, &sc, L, 1.0, NP, 1.1, 3);
  sc.effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET;
  double F[3 * NP], T[3 * NP], V[2][3 * NP], W[2][3 * NP], S[2][5 * NP];
  uint64_t seed = 9;
  for (int k = 0; k < 3 * NP; k++) {
    F[k] = cbt_rand(&seed) - 0.5;
    T[k] = cbt_rand(&seed) - 0.5;
  }
  int it[2];
  backend_solve(world, &sc, F, T, V[0], W[0], S[0], &it[0]);
  backend_solve(self, &sc, F, T, V[1], W[1], S[1], &it[1]);
  const double dv = max_rel_diff(V[0], V[1], 3 * NP), dw = max_rel_diff(W[0], W[1], 3 * NP);
  const double ds = max_rel_diff(S[0], S[1], 5 * NP);
  print_message("backend, ranks vs serial: V %.2e, Omega %.2e, S %.2e (CG %d / %d it)\n", dv, dw,
                ds, it[0], it[1]);
  assert_int_equal(it[0], it[1]);
  assert_true(dv < 1e-10 && dw < 1e-10 && ds < 1e-10);
  susp_particles_destroy(&sc.particles);
  susp_ctx_destroy(&self);
  susp_ctx_destroy(&world);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ranks_agree),
      cmocka_unit_test(test_backend_ranks_agree),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
