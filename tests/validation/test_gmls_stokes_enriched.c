/* GMLS Stokes with the Stokes-singularity enrichment (gmls_stokes_opts.enrich = stokes, the
 * default; gmls/enrich.c): a sphere of radius a = l R at the centre of a fixed spherical container
 * R = 1/2 (tst_container), mu = 1, free under F = 6 pi mu a e_x and T = 8 pi mu a^3 e_z
 * together, N = 12 points per unit length (h = 1/12), m = 2, band 3 h, seed 1.
 *
 * References: K = F / (6 pi mu a U) = (1 - l^5) / (1 - 9/4 l + 5/2 l^3 - 9/4 l^5 + l^6)
 * (Haberman & Sayre 1958; Happel & Brenner 1965 sec. 4-21; tst_container_k_exact), K(0.5) =
 * 7.2941, K(0.25) = 2.1049; rotation Omega = T (1 - l^3) / (8 pi mu a^3) (the exact rotating
 * concentric-sphere flow u_phi = (A r + B / r^2) sin theta).
 *
 * l = 0.5: the exact flow is the Stokeslet and potential dipole at the centre plus a div-free
 * field of degree 2 (psi = sin^2 theta (A/r + B r + C r^2 + D r^4)), its pressure the Stokeslet
 * pressure plus a linear one, and the rotation the rotlet plus a linear field; the band 3 h = a
 * covers the whole container at N = 12, so every local space holds the exact solution and the
 * discrete solution is exact to round-off. Measured (2026-12-17): K_h error -1.3e-15 relative,
 * Omega error 2.2e-16 (without the enrichment K_h is off by -62.5 %). Asserted: both below 1e-9
 * (round-off of the direct solve, with room for other BLAS builds).
 * l = 0.25 (sphere 1.5 h in radius): the band ends inside the container, the outer stencils are
 * polynomial only, so the result is an approximation: measured K_h error +2.04 %, Omega error
 * -1.1e-4 (without the enrichment K_h is off by -55.0 %). Asserted: |K_h / K - 1| < 3 % and
 * |Omega / Omega_exact - 1| < 5e-4 (the measured values with a margin for other clouds and
 * BLAS builds: the accuracy claimed for this resolution, docs/accuracy_cost_gmls_stokes.md,
 * "Enrichment"). */
#include "gmls_stokes_testing.h"

static void enriched_run(double l, double *ek, double *ew) {
  susp_ctx *ctx = susp_test_ctx();
  const double R = 0.5, a = l * R;
  tst_container sc;
  tst_container_init(ctx, R, a, &sc);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / 12;
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &sc.box, &sc.body, 1, &co, &cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.enrich = GMLS_ENRICH_STOKES;
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, &sc.body, 1, &o), 0);
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  in.f[0] = 6.0 * M_PI * a;
  in.t[2] = 8.0 * M_PI * a * a * a;
  assert_int_equal(gmls_stokes_solve(st, &in), 0);
  gmls_body_result res;
  assert_int_equal(gmls_stokes_body(st, 0, &res), 0);
  gmls_stokes_info info;
  gmls_stokes_get_info(st, &info);
  for (int c = 0; c < 3; c++) { /* the free-body rows */
    assert_true(fabs(res.f[c] + in.f[c]) < 1e-9 * in.f[0]);
    assert_true(fabs(res.t[c] + in.t[c]) < 1e-9 * in.t[2]);
  }
  const double K = tst_container_k_exact(l), wex = 1.0 - l * l * l;
  *ek = 1.0 / (res.v[0] * K) - 1.0;
  *ew = res.w[2] / wex - 1.0;
  printf("enriched container l = %.2f, N = 12, m = 2: K_h = %.6f (exact %.6f, error %+.2e), "
         "Omega_z = %.6f (exact %.6f, error %+.2e)\n  V = (%.3e, %.1e, %.1e), points %d, max "
         "cond %.2e, time %.2f s\n",
         l, 1.0 / res.v[0], K, *ek, res.w[2], wex, *ew, res.v[0], res.v[1], res.v[2], info.npoints,
         info.max_cond, info.time.total);
  assert_true(fabs(res.v[1]) < 1e-2 * res.v[0] && fabs(res.v[2]) < 1e-2 * res.v[0]);
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

static void test_enriched_exact(void **state) {
  (void)state;
  double ek, ew;
  enriched_run(0.5, &ek, &ew);
  assert_true(fabs(ek) < 1e-9);
  assert_true(fabs(ew) < 1e-9);
}

static void test_enriched_small(void **state) {
  (void)state;
  double ek, ew;
  enriched_run(0.25, &ek, &ew);
  assert_true(fabs(ek) < 0.03);
  assert_true(fabs(ew) < 5e-4);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_enriched_exact),
      cmocka_unit_test(test_enriched_small),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
