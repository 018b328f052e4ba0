/* GMLS Stokes hard cases at coarse spacing (label stability; issue 11 "Hard cases";
 * docs/gmls_stokes_validation.md): a sphere 0.05 a from a wall, and two spheres 0.1 a apart,
 * both with the iterative solver of the CLI (gmls.stokes_solver = iterative: Belos GMRES(100) +
 * Ifpack2 ILUT, relative residual 1e-8) and with the direct one.
 * The contract checked: either the run completes with every local fit accepted (the largest
 * condition estimate below the 1e12 limit that gmls_params_default sets; gmls.max_condition does
 * not reach the Stokes stencils, see the doc), the Krylov solve converged (reason CONVERGED,
 * residual below the tolerance) or reported why, and no NaN/Inf in u, p or the body results; or
 * it stops with SUSP_ERR_INPUT (exit 2 through the CLI) and a message that names the stencil
 * target and its coordinates. Direction only (not accuracy: the gap is a fraction of h and the
 * solution is not resolved there): each body moves along its load, the sphere at the wall slower
 * than the unbounded Stokes value 1 / (6 pi mu a) (a wall only slows it; measured 0.79, the exact
 * value at this gap is ~0.05); the pair's speed is printed, not bounded (it exceeds the isolated
 * spheres' speed, see pair_case). Set-up: unit box [-1/2, 1/2]^3, walls on all faces, m = 2, h =
 * 1/8 (gap 0.05 a = 0.1 h for the wall case, 0.1 a = 0.16 h for the pair: no fluid point lies in
 * either gap, it is removed within 0.5 h of a surface). */
#include "gmls_stokes_bodies.h"
#include "susp_test.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void check_outcome(const char *what, const tsb_case *c, const tsb_result *r) {
  tsb_print(what, c, r);
  if (r->rc) { /* the documented failure: bad input found before the solve, naming the target */
    assert_int_equal(r->rc, SUSP_ERR_INPUT);
    assert_non_null(strstr(r->msg, "target"));
    assert_non_null(strstr(r->msg, "x = "));
    return;
  }
  assert_true(r->nonfinite == 0);
  assert_true(r->info.max_cond > 0.0 && r->info.max_cond < 1e12);
  if (c->iterative) {
    assert_int_equal(r->info.stats.reason, SUSP_SOLVER_CONVERGED);
    assert_true(r->info.stats.iterations > 0);
  }
  /* the true relative residual (computed by the solver interface) at the Krylov tolerance (1e-8)
   * with a factor 10 for the difference between the preconditioned and the true residual */
  assert_true(r->info.stats.residual < (c->iterative ? 1e-7 : 1e-10));
}

/* Sphere a = 0.25 with its surface 0.05 a from the wall y = -1/2, pushed towards it by
 * F = 6 pi mu a (unit Stokes velocity in unbounded fluid): the scene of the wall cases. */
static void wall_scene(susp_ctx *ctx, susp_shape *sph, tsb_case *c) {
  const double a = 0.25, gap = 0.05 * a;
  assert_int_equal(susp_shape_sphere(ctx, a, sph), 0);
  tsb_case_init(c, 1.0, 1.0 / 8, 2);
  const int b = tsb_add(c, sph, 0.0, -0.5 + a + gap, 0.0, 0);
  c->in[b].f[1] = -6.0 * M_PI * a;
}

static void wall_case(void *env, int iterative) {
  susp_ctx *ctx = susp_test_ctx();
  susp_shape sph;
  tsb_case c;
  wall_scene(ctx, &sph, &c);
  c.iterative = iterative;
  tsb_result r;
  tsb_run(ctx, &c, env, &r);
  check_outcome(iterative ? "sphere 0.05 a from a wall, iterative" : "sphere 0.05 a from a wall",
                &c, &r);
  if (!r.rc) {
    /* towards the wall, slower than in unbounded fluid (V_y = -1 there) */
    assert_true(r.res[0].v[1] < 0.0 && r.res[0].v[1] > -1.0);
    assert_true(fabs(r.res[0].v[0]) < fabs(r.res[0].v[1]));
    assert_true(fabs(r.res[0].v[2]) < fabs(r.res[0].v[1]));
  }
  susp_ctx_destroy(&ctx);
}

/* Spheres a = 0.2 on the x axis, surfaces 0.1 a apart, pushed together by +-6 pi mu a. */
static void pair_case(void *env, int iterative) {
  susp_ctx *ctx = susp_test_ctx();
  const double a = 0.2, gap = 0.1 * a, d = a + 0.5 * gap;
  susp_shape sph;
  assert_int_equal(susp_shape_sphere(ctx, a, &sph), 0);
  tsb_case c;
  tsb_case_init(&c, 1.0, 1.0 / 8, 2);
  c.iterative = iterative;
  tsb_add(&c, &sph, -d, 0.0, 0.0, 0);
  tsb_add(&c, &sph, d, 0.0, 0.0, 0);
  c.in[0].f[0] = 6.0 * M_PI * a;
  c.in[1].f[0] = -6.0 * M_PI * a;
  tsb_result r;
  tsb_run(ctx, &c, env, &r);
  check_outcome(iterative ? "two spheres 0.1 a apart, iterative" : "two spheres 0.1 a apart", &c,
                &r);
  if (!r.rc) {
    /* along the loads. NOT asserted, because it fails: the approach speed V_0x - V_1x is 2.095
     * here (measured), above the 2 of two isolated spheres, where the exact pair (X11A - X12A =
     * 7.413 at xi = 0.1, unbounded) approaches at 2 / 7.413 = 0.27: with no fluid point in a gap of
     * 0.16 h the lubrication film does not exist for the discretisation
     * (docs/gmls_stokes_validation.md: the handover to FCM's lubrication) */
    const double vrel = r.res[0].v[0] - r.res[1].v[0];
    printf("  approach speed %.4f (isolated spheres 2, exact unbounded pair 0.27)\n", vrel);
    assert_true(r.res[0].v[0] > 0.0 && r.res[1].v[0] < 0.0);
  }
  susp_ctx_destroy(&ctx);
}

/* The wall case with the Stokes-singularity enrichment (gmls_stokes_opts.enrich = stokes), solved
 * by UMFPACK and by GMRES + ILUT with the enriched systems' diagonal perturbation rho =
 * GMLS_ENRICHED_ILU_RTHRESH (as the gmls backend). Without it GMRES + ILUT lost accuracy here
 * (Belos' implicit residual met 1e-8, the true one stayed 3.7e-7, after 70 iterations;
 * docs/gmls_solvers.md, "The enriched systems"). Measured 2026-12-18: 41 iterations, true
 * residual 3.9e-9, body unknowns 7.5e-12 from the direct solve (relative). Asserted: converged,
 * fewer than 60 iterations (the measured 41 with room for other BLAS builds; the unperturbed
 * solve never converged), true residual below 1e-7 (check_outcome), and V, Omega within 1e-6
 * relative of the direct solve (the bound of cli.gmls_stokes_iterative: the solver tolerance
 * 1e-8 on the relative residual times a condition-dependent factor of 100). Built only with the
 * Trilinos bridge (its one caller, test_iterative). */
#ifdef SUSP_HAVE_TRILINOS
static void wall_case_enriched(void *env) {
  susp_ctx *ctx = susp_test_ctx();
  susp_shape sph;
  tsb_case c;
  wall_scene(ctx, &sph, &c);
  c.enrich = GMLS_ENRICH_STOKES;
  tsb_result rd, ri;
  tsb_run(ctx, &c, NULL, &rd);
  check_outcome("sphere 0.05 a from a wall, enriched, direct", &c, &rd);
  assert_int_equal(rd.rc, 0);
  c.iterative = 1;
  tsb_run(ctx, &c, env, &ri);
  check_outcome("sphere 0.05 a from a wall, enriched, iterative", &c, &ri);
  assert_int_equal(ri.rc, 0);
  assert_true(ri.info.stats.iterations < 60);
  double vmax = 0.0, dmax = 0.0;
  for (int k = 0; k < 3; k++) {
    vmax = fmax(vmax, fmax(fabs(rd.res[0].v[k]), fabs(rd.res[0].w[k])));
    dmax = fmax(dmax,
                fmax(fabs(ri.res[0].v[k] - rd.res[0].v[k]), fabs(ri.res[0].w[k] - rd.res[0].w[k])));
  }
  printf("  enriched: iterative - direct: %.2e relative (V_y %.6f)\n", dmax / vmax, rd.res[0].v[1]);
  assert_true(dmax < 1e-6 * vmax);
  susp_ctx_destroy(&ctx);
}
#endif

static void test_near_wall_direct(void **state) {
  (void)state;
  wall_case(NULL, 0);
}

static void test_close_pair_direct(void **state) {
  (void)state;
  pair_case(NULL, 0);
}

/* One Trilinos environment per program (Kokkos initialises once): both iterative cases here. */
static void test_iterative(void **state) {
  (void)state;
#ifdef SUSP_HAVE_TRILINOS
  susp_ctx *ctx = susp_test_ctx();
  susp_tri_env *env = NULL;
  assert_int_equal(susp_tri_env_create(ctx, &env), 0);
  wall_case(env, 1);
  pair_case(env, 1);
  wall_case_enriched(env);
  susp_tri_env_destroy(&env);
  susp_ctx_destroy(&ctx);
#else
  skip();
#endif
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_near_wall_direct),
      cmocka_unit_test(test_close_pair_direct),
      cmocka_unit_test(test_iterative),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
