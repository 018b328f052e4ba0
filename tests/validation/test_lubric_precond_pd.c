/* The matrix the lubrication preconditioner factors (CHOLMOD), K = M_self^-1 + R^L_UU
 * (fcm/include/lubrication.h, METHOD.md sec. 1d), is positive definite for a pair at every
 * node of the correction table below the cut-off xi_c = 0.8 and every size ratio tested
 * (lambda = 1, 0.9, 0.75, 0.6, 0.5, 0.35, 0.25): smallest eigenvalue of D K D,
 * D = diag(6 pi a, 8 pi a^3)^(-1/2) (1 = the isolated spheres). R^L alone is indefinite below the
 * cut-off (docs/resistance.md: its most negative scaled eigenvalue is -1.9e-2 at lambda =
 * 0.25), so the assertion is not trivial; the bound 0.9 leaves room for the same negative part
 * summed over up to 5 neighbours of one sphere before K could lose definiteness.
 *
 * The preconditioner's pair subset (fcm.lubrication_precond_cutoff xi_p: only the pairs with
 * xi < xi_p enter K). Per block: with w <= 1 a lower bound of the pair scan above, every pair block
 * satisfies D B_q D >= -(1 - w) I on its 12 coordinates, so for any subset P of the pairs
 *     D K_P D = I + sum_{q in P} D B_q D >= (1 - (1 - w) deg_P) I,
 * deg_P the most pairs of P at one sphere (Gershgorin-free: a sum of bounded-below blocks, each
 * acting on 2 of the spheres). Leaving pairs out can lower deg_P only, so K_P is positive
 * definite whenever the full K's bound is; it is checked on a cluster of 9 unit spheres with
 * gaps from 1e-4 to 0.6 (the centre sphere has 6 pairs, some above and some below each xi_p):
 * the smallest eigenvalue of the dense D K_P D (fcm_lub_precond_min_eig) for xi_p = 0.8 (every
 * pair), 0.4, 0.2, 0.1, 0.05, 0.01 and 1e-6 (no pair: D K D = I, eigenvalue 1 to round-off)
 * must be positive and at least the bound with the per-pair bound asserted above, w = 0.9:
 * 1 - 0.1 deg_P. Measured (2026-12-18, 60 series terms): 1 + 2.0e-3 with every pair, 1 - 1e-12 ..
 * 1 - 7e-14 for the subsets (round-off about 1: the blocks here are PSD), 1 with none; bounds
 * 0.4-1. */
#include <math.h>
#include <stdio.h>

#include "susp_test.h"

#include "lubrication.h"

static void test_precond_pd(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  fcm_lub_params p;
  fcm_lub_params_default(&p);
  susp_domain dom;
  const double L[3] = {20.0, 20.0, 20.0};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &dom), 0);
  fcm_lub *l = NULL;
  assert_int_equal(fcm_lub_create(ctx, &p, &dom, 1.0, &l), 0);
  static const double lambdas[] = {1.0, 0.9, 0.75, 0.6, 0.5, 0.35, 0.25};
  double worst = INFINITY;
  for (size_t k = 0; k < sizeof lambdas / sizeof lambdas[0]; k++) {
    double w = 0.0, xi = 0.0;
    assert_int_equal(fcm_lub_pair_precond_min_eig(l, lambdas[k], &w, &xi), 0);
    print_message("lambda %.2f: min eig of D (M_self^-1 + R^L) D = %.6f at xi = %.3e\n", lambdas[k],
                  w, xi);
    assert_true(isfinite(w));
    assert_true(w > 0.9);
    worst = fmin(worst, w);
  }
  print_message("smallest over all: %.6f\n", worst);
  fcm_lub_destroy(&l);
  assert_null(l);
  susp_ctx_destroy(&ctx);
}

enum { NC = 9 };

/* The cluster: sphere 0 at the centre, 6 neighbours along +-x, +-y, +-z at gaps 1e-4, 0.05,
 * 0.15, 0.3, 0.6, 0.01, and 2 more touching the +x neighbour's far side at gaps 0.08, 0.5. */
static void cluster(double *pos) {
  const double c = 10.0, g[6] = {1e-4, 0.05, 0.15, 0.3, 0.6, 0.01};
  const double dir[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int k = 0; k < 3; k++)
    pos[k] = c;
  for (int i = 0; i < 6; i++)
    for (int k = 0; k < 3; k++)
      pos[3 * (i + 1) + k] = c + (2.0 + g[i]) * dir[i][k];
  const double g2[2] = {0.08, 0.5};
  for (int i = 0; i < 2; i++)
    for (int k = 0; k < 3; k++)
      pos[3 * (7 + i) + k] = pos[3 + k] + (2.0 + g2[i]) * (k == 0 ? 1.0 - i : (k == 1 ? i : 0.0));
}

/* The most pairs with xi < min(xi_p, xi_c) at one sphere (deg_P), from the positions. */
static int max_degree(const double *pos, double xi_p, double xi_c) {
  int deg[NC] = {0}, worst = 0;
  for (int i = 0; i < NC; i++)
    for (int j = i + 1; j < NC; j++) {
      double r2 = 0.0;
      for (int k = 0; k < 3; k++)
        r2 += (pos[3 * i + k] - pos[3 * j + k]) * (pos[3 * i + k] - pos[3 * j + k]);
      const double xi = sqrt(r2) - 2.0; /* unit spheres: abar = 1 */
      if (xi < xi_p && xi < xi_c) {
        deg[i]++;
        deg[j]++;
      }
    }
  for (int i = 0; i < NC; i++)
    worst = deg[i] > worst ? deg[i] : worst;
  return worst;
}

static void test_precond_subset_pd(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_domain dom;
  const double L[3] = {20.0, 20.0, 20.0};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &dom), 0);
  double pos[3 * NC], rad[NC];
  cluster(pos);
  for (int i = 0; i < NC; i++)
    rad[i] = 1.0;
  static const double xi_p[] = {0.8, 0.4, 0.2, 0.1, 0.05, 0.01, 1e-6};
  for (size_t c = 0; c < sizeof xi_p / sizeof xi_p[0]; c++) {
    fcm_lub_params p;
    fcm_lub_params_default(&p);
    p.xi_p = xi_p[c];
    p.twin_kmax = 60; /* a test of K's pair subset, not of the table's accuracy: set-up 1/100 */
    fcm_lub *l = NULL;
    assert_int_equal(fcm_lub_create(ctx, &p, &dom, 1.0, &l), 0);
    double w1 = 0.0, at = 0.0, w = 0.0;
    assert_int_equal(fcm_lub_pair_precond_min_eig(l, 1.0, &w1, &at), 0);
    assert_int_equal(fcm_lub_update(l, NC, 6, pos, rad, NULL, NULL, NULL), 0);
    long nk = 0;
    assert_int_equal(fcm_lub_precond_min_eig(l, &w, &nk), 0);
    const int deg = max_degree(pos, xi_p[c], p.xi_c);
    /* the per-pair bound asserted above at the table nodes is 0.9 (the scan's 0.998-1.0001 sits
       on nodes; between them and off the axis the 0.1 left covers the interpolation) */
    const double bound = 1.0 - (1.0 - 0.9) * deg;
    print_message("xi_p %-6g: %ld of %ld pairs factored, most at one sphere %d; min eig of D K_P D "
                  "1 %+.3e, bound %.2f (the pairs' own scan at lambda 1: 1 %+.3e)\n",
                  xi_p[c], nk, fcm_lub_npairs(l), deg, w - 1.0, bound, w1 - 1.0);
    assert_true(isfinite(w) && w > 0.0);
    assert_true(w >= bound - 1e-12);
    if (nk == 0) assert_true(fabs(w - 1.0) < 1e-12); /* K = M_self^-1: D K D = I */
    fcm_lub_destroy(&l);
  }
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_precond_pd),
                                     cmocka_unit_test(test_precond_subset_pd)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
