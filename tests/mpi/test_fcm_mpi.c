/* FCM under MPI: the slab-decomposed solve on all ranks against the same solve on one rank
 * (MPI_COMM_SELF, computed redundantly by each rank). Reference: the one-rank answer; the
 * issue's requirement is a maximum relative difference below 1e-10. Run on 1 and 2 ranks. */
#include <math.h>
#include <stdlib.h>

#include "susp_test.h"
#include "fcm_testing.h"

static double rnd(unsigned long long *st) {
  *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*st >> 11) * (1.0 / 9007199254740992.0);
}

/* max |a - b| / max |b| */
static double max_rel(const double *a, const double *b, int m) {
  double d = 0.0, r = 0.0;
  for (int k = 0; k < m; k++) {
    d = fmax(d, fabs(a[k] - b[k]));
    r = fmax(r, fabs(b[k]));
  }
  return d / r;
}

enum { NP = 24 };

typedef struct config {
  double L[3], pos[3 * NP], rad[NP], F[3 * NP], T[3 * NP], S[5 * NP];
} config;

static void make_config(config *c) {
  unsigned long long st = 2024;
  c->L[0] = 13.0, c->L[1] = 11.0, c->L[2] = 9.0; /* uneven slabs along x */
  for (int i = 0; i < NP; i++) {
    c->rad[i] = 0.8 + 0.4 * rnd(&st);
    for (int k = 0; k < 3; k++) {
      c->pos[3 * i + k] = c->L[k] * rnd(&st);
      c->F[3 * i + k] = 2 * rnd(&st) - 1;
      c->T[3 * i + k] = 2 * rnd(&st) - 1;
    }
    for (int k = 0; k < 5; k++)
      c->S[5 * i + k] = 2 * rnd(&st) - 1;
  }
}

static void run_apply(susp_ctx *ctx, const config *c, double *V, double *W, double *E) {
  fcm_solver *s = fcm_test_solver(ctx, c->L, 0.8, 2.0, 1e-10);
  assert_int_equal(fcm_solver_apply(s, NP, c->pos, c->rad, c->F, c->T, c->S, V, W, E), 0);
  fcm_solver_destroy(&s);
}

static void run_mobility(susp_ctx *ctx, const config *c, double *V, double *W, double *S,
                         int *iterations) {
  fcm_solver *s = fcm_test_solver(ctx, c->L, 0.8, 2.0, 1e-10);
  const double A[9] = {0, 0, 0, 0, 0, 0, 0, 1, 0}; /* u_z = y (seed axes: z streamwise) */
  const fcm_problem pb = {
      NP, c->pos, c->rad, c->F, c->T, A, SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET, NULL};
  susp_motion out = {V, W, S, {0}, NULL};
  assert_int_equal(fcm_solver_mobility(s, &pb, &out), 0);
  assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
  *iterations = out.stats.iterations;
  fcm_solver_destroy(&s);
}

static void test_apply_matches_one_rank(void **state) {
  (void)state;
  susp_ctx *world = susp_test_ctx(), *self = NULL;
  assert_int_equal(susp_ctx_create(MPI_COMM_SELF, &self), 0);
  config c;
  make_config(&c);
  double V[2][3 * NP], W[2][3 * NP], E[2][5 * NP];
  run_apply(world, &c, V[0], W[0], E[0]);
  run_apply(self, &c, V[1], W[1], E[1]);
  const double dv = max_rel(V[0], V[1], 3 * NP), dw = max_rel(W[0], W[1], 3 * NP);
  const double de = max_rel(E[0], E[1], 5 * NP);
  print_message("%d ranks vs 1: grand mobility max rel diff V %.2e, Omega %.2e, E %.2e\n",
                susp_ctx_size(world), dv, dw, de);
  assert_true(dv < 1e-10 && dw < 1e-10 && de < 1e-10);
  susp_ctx_destroy(&self);
  susp_ctx_destroy(&world);
}

static void test_mobility_matches_one_rank(void **state) {
  (void)state;
  susp_ctx *world = susp_test_ctx(), *self = NULL;
  assert_int_equal(susp_ctx_create(MPI_COMM_SELF, &self), 0);
  config c;
  make_config(&c);
  double V[2][3 * NP], W[2][3 * NP], S[2][5 * NP];
  int it[2];
  run_mobility(world, &c, V[0], W[0], S[0], &it[0]);
  run_mobility(self, &c, V[1], W[1], S[1], &it[1]);
  const double dv = max_rel(V[0], V[1], 3 * NP), dw = max_rel(W[0], W[1], 3 * NP);
  const double ds = max_rel(S[0], S[1], 5 * NP);
  print_message("%d ranks vs 1: mobility with constraint, CG %d vs %d iterations, max rel diff "
                "V %.2e, Omega %.2e, S %.2e\n",
                susp_ctx_size(world), it[0], it[1], dv, dw, ds);
  assert_int_equal(it[0], it[1]);
  assert_true(dv < 1e-10 && dw < 1e-10 && ds < 1e-10);
  /* Every rank holds the same answer. */
  double mine = V[0][0], lo = 0, hi = 0;
  MPI_Allreduce(&mine, &lo, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&mine, &hi, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  assert_true(lo == hi);
  susp_ctx_destroy(&self);
  susp_ctx_destroy(&world);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_apply_matches_one_rank),
      cmocka_unit_test(test_mobility_matches_one_rank),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof tests / sizeof tests[0]);
}
