/* fcm.lubrication_precond_cutoff changes the preconditioner only, never the operator: the
 * lubricated mobility solve (saddle route, cold) with only the pairs below xi_p = 0.1 in the
 * factored K against the same solve with every pair in it (xi_p = 0.8 = xi_c), periodic box (the
 * chain of test_lubric_mpi.c: gaps 1e-4, 0.035 in K; 0.17, 0.28 left out) and channel (a sphere
 * 1e-2 a from the bottom wall, a pair at gap 4e-3 in K, the pair between them at 0.63 left out;
 * the wall blocks always in K), on all ranks.
 * Both solves converge to the solution x* of the same system A x = b, each to |b - A x| <=
 * tol |b|, so |x - x*| <= kappa tol |x*| (kappa the condition number of A) and the two differ by
 * at most 2 kappa tol: a difference that falls with tol is solver error, not a changed problem.
 * Asserted, max relative difference d of U, Omega, S (max |a - b| / max |b|):
 *  - at the default tol 1e-6, xi_p = 0.1 against 0.8 and against the default 0.2 (in the chain
 *    the pair at 0.17 is in K with 0.2 only): d < 2 kappa tol with kappa = 1 / (4 xi_min), the
 *    scaled squeeze resistance of the closest pair (its lubrication resistance ~ 6 pi mu a /
 *    (4 xi), Jeffrey & Onishi 1984, against M's O(1 / (6 pi mu a)): the largest eigenvalue of
 *    A = I + M R^L, the smallest ~1): 2500 for the periodic chain (xi_min 1e-4), 62.5 for the
 *    channel (the pair at 4e-3); measured 2026-12-18: periodic 1.5e-5 (0.1 vs 0.8) and 3.5e-4
 *    (0.1 vs 0.2: the 0.2 solve stopped one iteration earlier, at 13) against 5e-3, channel
 *    4.1e-7 and 0 against 1.25e-4;
 *  - at tol 1e-10: d falls by at least 100x from the tol 1e-6 value (a changed operator would
 *    leave it where it is; 2 kappa tol would have it fall 1e4x, but GMRES stops anywhere below
 *    tol, so the ratio of two solves' errors is not that of their tolerances): measured 3.1e-8
 *    and 2.5e-11, i.e. 470x and 16000x;
 *  - the xi_p = 0.1 solve on all ranks against one rank (MPI_COMM_SELF): the same GMRES count
 *    and below 1e-10 (round-off, as the other lubrication MPI tests; measured 2.2e-12, 1e-14).
 * Run on 1 and 2 ranks. */
#include <math.h>
#include <string.h>

#include "lubric_mpi_scene.h"

enum { NP = LUBRIC_MPI_NP };

typedef struct result {
  double V[3 * NP], W[3 * NP], S[5 * NP];
  int it;
} result;

/* xi_p NULL: the option's default (0.2) */
static void run(susp_ctx *ctx, int channel, const char *xi_p, const char *tol, int n,
                const double *pos, result *r) {
  const char *const keys[] = {"fcm.lubrication_tol", tol,
                              xi_p ? "fcm.lubrication_precond_cutoff" : NULL, xi_p, NULL};
  lubric_mpi_scene s;
  lubric_mpi_scene_setup_keys(ctx, channel, "saddle", keys, n, &s);
  const susp_state st = {n, 0.0, pos, NULL, s.rad};
  const susp_loads ld = {s.F, s.T};
  susp_motion out = {r->V, r->W, r->S, {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
  assert_int_equal(s.ops->mobility(s.data, &st, &ld, &out), 0);
  assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
  r->it = out.stats.iterations;
  lubric_mpi_scene_free(&s);
}

static double diff(const result *a, const result *b, int n) {
  return fmax(fmax(lubric_mpi_max_rel(a->V, b->V, 3 * n), lubric_mpi_max_rel(a->W, b->W, 3 * n)),
              lubric_mpi_max_rel(a->S, b->S, 5 * n));
}

static void compare(int channel, int n, const double *pos, double xi_min) {
  susp_ctx *world = susp_test_ctx(), *self = NULL;
  assert_int_equal(susp_ctx_create(MPI_COMM_SELF, &self), 0);
  static result all6, sub6, all10, sub10, self6, def6;
  run(world, channel, "0.8", "1e-6", n, pos, &all6);
  run(world, channel, NULL, "1e-6", n, pos, &def6);
  run(world, channel, "0.1", "1e-6", n, pos, &sub6);
  run(world, channel, "0.8", "1e-10", n, pos, &all10);
  run(world, channel, "0.1", "1e-10", n, pos, &sub10);
  run(self, channel, "0.1", "1e-6", n, pos, &self6);
  const double d6 = diff(&sub6, &all6, n), d10 = diff(&sub10, &all10, n);
  const double e_sub = diff(&sub6, &all10, n), e_all = diff(&all6, &all10, n);
  const double dr = diff(&sub6, &self6, n), dd = diff(&sub6, &def6, n);
  print_message(
      "%s, %d ranks: GMRES xi_p 0.8 / 0.1: %d / %d (tol 1e-6), %d / %d (tol 1e-10); "
      "max rel diff 0.1 vs 0.8: %.2e (tol 1e-6), %.2e (tol 1e-10); against the 1e-10 "
      "solve: 0.1 %.2e, 0.8 %.2e; 0.1 vs the default 0.2: %.2e (GMRES %d); %d ranks vs 1 (0.1): "
      "GMRES %d vs %d, %.2e\n",
      channel ? "channel" : "periodic", susp_ctx_size(world), all6.it, sub6.it, all10.it, sub10.it,
      d6, d10, e_sub, e_all, dd, def6.it, susp_ctx_size(world), sub6.it, self6.it, dr);
  const double kappa = 1.0 / (4.0 * xi_min); /* the comment above */
  assert_true(d6 < 2.0 * kappa * 1e-6);
  assert_true(dd < 2.0 * kappa * 1e-6);
  assert_true(d10 < d6 / 100.0);
  assert_int_equal(sub6.it, self6.it);
  assert_true(dr < 1e-10);
  susp_ctx_destroy(&self);
  susp_ctx_destroy(&world);
}

static void test_periodic_precond_cutoff(void **state) {
  (void)state;
  const double *pos = LUBRIC_MPI_PERIODIC_POS;
  compare(0, NP, pos, 1e-4);
}

static void test_channel_precond_cutoff(void **state) {
  (void)state;
  const double *pos = LUBRIC_MPI_CHANNEL_POS;
  compare(1, 3, pos, 4e-3);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_periodic_precond_cutoff),
                                     cmocka_unit_test(test_channel_precond_cutoff)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
