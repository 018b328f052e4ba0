/* The reuse of CHOLMOD's symbolic analysis of K = M_self^-1 + R^L (fcm.lubrication_factor_reuse,
 * fcm/lubrication/lub_solve.c lub_factor): while the pair list is unchanged only the numeric
 * factorisation is redone. The symbolic analysis (fill-reducing ordering, elimination tree,
 * supernodes) is a function of the sparsity pattern alone, so the factor, and with it every
 * preconditioner application, the GMRES iterates and the motion returned, must be the same to
 * the bit as with a fresh analysis per solve: asserted as exact equality (memcmp) of the
 * velocities, rotations and stresslets of every solve.
 *
 * Scene: the periodic box of test_lubric_saddle.c (12 spheres on a 2 x 2 x 3 lattice, gaps 1e-3,
 * 2e-2, 0.3 a along the three axes, simple shear, random loads), five mobility solves of the
 * saddle route with the default lean start, at times k dt: solves 1-4 with every sphere moved
 * by at most 3e-4 a (the pair list, cut-off xi_c = 0.8, unchanged), solve 5 with the top layer
 * lifted by 0.6 a along z (its gaps 0.3 -> 0.9 > xi_c: those pairs leave the list, the pattern
 * changes). Asserted from the timers' counts: with reuse 2 analyses (the first solve and the
 * changed pattern) for 5 factorisations; without, 5 and 5. That with every pair in the factor
 * (fcm.lubrication_precond_cutoff = 0.8 = xi_c); with 0.1 (the default is 0.2) the pairs at 0.3 are
 * not in K, so lifting them leaves K's pattern as it was: 1 analysis for 5 factorisations (the
 * pattern keys are K's pairs, not the operator's), and again the same bits as reuse off. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "susp_test.h"

#include "fcm.h"
#include "flow.h"
#include "lubric_solver_compare.h"

enum { NSOLVE = 5, NS = 12 };

static double rnd(unsigned long long *st) {
  *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*st >> 11) * (1.0 / 9007199254740992.0);
}

typedef struct run_result {
  double vel[NSOLVE][3 * NS], om[NSOLVE][3 * NS], S[NSOLVE][5 * NS];
  long analyses, factors;
} run_result;

/* Positions of solve k [NS][3]: the lattice, a small k-dependent wobble, solve 4 (0-based) the
 * top layer lifted. */
static void positions(int k, double *pos) {
  const double gap[3] = {1e-3, 2e-2, 0.3}, c0[3] = {2.0, 2.0, 2.0};
  int n = 0;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++)
      for (int l = 0; l < 3; l++) {
        const int ijk[3] = {i, j, l};
        for (int d = 0; d < 3; d++)
          pos[3 * n + d] = c0[d] + ijk[d] * (2.0 + gap[d]) + 1e-4 * k * sin(1.0 + n + 2.0 * d);
        if (k == NSOLVE - 1 && l == 2) pos[3 * n + 2] += 0.6;
        n++;
      }
}

static void run(susp_ctx *ctx, susp_scene *sc, const char *reuse, const char *xi_p, run_result *r) {
  const susp_opt_table *tables[1] = {fcm_option_table()};
  susp_options *opts = NULL;
  assert_int_equal(susp_options_create(ctx, tables, 1, &opts), 0);
  const char *const set[] = {"fcm.lubrication_route",
                             "saddle",
                             "fcm.lubrication_table_nodes",
                             "50",
                             "fcm.points_per_radius",
                             "2",
                             "fcm.lubrication_series_terms",
                             "60",
                             "fcm.lubrication_factor_reuse",
                             reuse,
                             "fcm.lubrication_precond_cutoff",
                             xi_p,
                             NULL};
  for (int k = 0; set[k]; k += 2)
    assert_int_equal(susp_options_set(opts, set[k], set[k + 1], NULL, 0), 0);
  const susp_backend_ops *ops = fcm_backend_periodic();
  void *data = NULL;
  assert_int_equal(ops->setup(ctx, sc, opts, &data), 0);
  double F[3 * NS], T[3 * NS], pos[3 * NS];
  unsigned long long s = 5;
  for (int k = 0; k < 3 * NS; k++) {
    F[k] = rnd(&s) - 0.5;
    T[k] = rnd(&s) - 0.5;
  }
  const long a0 = lubric_timer_count(ctx, "fcm.lubrication.analyze");
  const long f0 = lubric_timer_count(ctx, "fcm.lubrication.factor");
  for (int k = 0; k < NSOLVE; k++) {
    positions(k, pos);
    const susp_state st = {NS, 1e-3 * k, pos, NULL, sc->particles->radius};
    const susp_loads ld = {F, T};
    susp_motion out = {r->vel[k], r->om[k], r->S[k], {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
    assert_int_equal(ops->mobility(data, &st, &ld, &out), 0);
    assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
  }
  r->analyses = lubric_timer_count(ctx, "fcm.lubrication.analyze") - a0;
  r->factors = lubric_timer_count(ctx, "fcm.lubrication.factor") - f0;
  ops->destroy(&data);
  susp_options_destroy(&opts);
}

static void test_factor_reuse(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_scene sc;
  const double L[3] = {8.0, 8.0, 10.0};
  double rad[NS];
  for (int i = 0; i < NS; i++)
    rad[i] = 1.0;
  lubric_sheared_box(ctx, L, NS, rad, &sc);
  static run_result on, off; /* static: two results of NSOLVE solves */
  const char *xi_p[2] = {"0.8", "0.1"};
  const long analyses[2] = {2, 1}; /* the pattern changes at solve 5 only with the 0.3 pairs */
  for (int c = 0; c < 2; c++) {
    run(ctx, &sc, "true", xi_p[c], &on);
    run(ctx, &sc, "false", xi_p[c], &off);
    double dmax = 0.0;
    for (int k = 0; k < NSOLVE; k++) {
      dmax = fmax(dmax, lubric_max_rel(on.vel[k], off.vel[k], 3 * NS));
      dmax = fmax(dmax, lubric_max_rel(on.om[k], off.om[k], 3 * NS));
      dmax = fmax(dmax, lubric_max_rel(on.S[k], off.S[k], 5 * NS));
    }
    print_message("precond cut-off %s: factor reuse: %ld analyses / %ld factorisations (reuse "
                  "off: %ld / %ld); max relative difference of U, Omega, S over %d solves %.3g\n",
                  xi_p[c], on.analyses, on.factors, off.analyses, off.factors, NSOLVE, dmax);
    assert_int_equal(on.factors, NSOLVE);
    assert_int_equal(on.analyses, analyses[c]);
    assert_int_equal(off.factors, NSOLVE);
    assert_int_equal(off.analyses, NSOLVE);
    assert_memory_equal(on.vel, off.vel, sizeof on.vel);
    assert_memory_equal(on.om, off.om, sizeof on.om);
    assert_memory_equal(on.S, off.S, sizeof on.S);
  }
  susp_particles_destroy(&sc.particles);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_factor_reuse)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
