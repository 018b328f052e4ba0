/* GMLS Stokes, sphere in shear (seed §7.1.3.1) at the default-suite size: a free sphere of radius
 * a = 0.25 at the centre of the closed box [-1/2, 1/2]^3 whose walls carry u = (0, 0, y); exact
 * Omega_x = 1/2 and V = 0 by the cubic symmetry (METHOD.md §2). N = 12, m = 2, jittered cloud
 * (jitter 0.3 h, seed 1), direct solve, a few seconds.
 * The force and torque rows use the control spheres of gmls/stokes.c (radii 0.34 .. 0.41 here).
 * Measured (commit of this test): |Omega_x - 0.5| = 1.5e-4, |Omega_y|, |Omega_z| = 2.7e-4,
 * 2.9e-4, |V| = 1.1e-3 (the seed's Table 7.1 had 6.8e-4 at N = 12; before the fixes of
 * gmls/stokes_neumann.c and the control spheres this cloud gave 2.3e-2). Asserted:
 * |Omega_x - 0.5| < 3e-4, |Omega_y|, |Omega_z| < 1e-3 (symmetry, broken only by the cloud),
 * |V| < 2e-3, and the free-body rows at the solver tolerance. A regression bound for this one
 * cloud: seeds 2, 3, 4 give 4.6e-4, 1.3e-3, 8.5e-4 at N = 12 (docs/accuracy_cost_gmls_stokes.md).
 * test_shear_n12_enriched: the same cloud with gmls.enrich = stokes (band 3 h), the mode of the
 * convergence table of slow.test_gmls_stokes_shear_long. Measured (2026-12-18): |Omega_x - 0.5|
 * = 3.28e-4, |Omega_y|, |Omega_z| = 3.8e-4, 3.8e-7, |V| = 1.1e-3, 8 s on the loaded machine
 * (seeds 2, 3, 4: 8.6e-6, 5.7e-4, 8.7e-5; docs/accuracy_cost_gmls_stokes.md, "Sphere in shear and
 * settling with enrichment (2026-12-18)"). Asserted, as a regression bound for this one cloud:
 * |Omega_x - 0.5| < 5e-4, |Omega_y|, |Omega_z| < 1e-3, |V| < 2e-3, the free-body rows.
 */
#include "gmls_stokes_testing.h"

static void shear_n12(gmls_enrich_mode enrich, double bound) {
  const double G[9] = {0, 0, 0, 0, 0, 0, 0, 1, 0}; /* u_z = y */
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  tst_sphere_run r;
  tst_sphere_ex(12, 2, 0.25, G, 0, &in, enrich, 0.0, 1, &r);
  tst_print_run(enrich ? "shear (enriched)" : "shear", 12, 2, &r);
  const double err = fabs(r.res.w[0] - 0.5);
  const double v =
      sqrt(r.res.v[0] * r.res.v[0] + r.res.v[1] * r.res.v[1] + r.res.v[2] * r.res.v[2]);
  printf("  |Omega_x - 0.5| = %.3e, |V| = %.3e\n", err, v);
  for (int c = 0; c < 3; c++) {
    assert_close(r.res.f[c], 0.0, 1e-9);
    assert_close(r.res.t[c], 0.0, 1e-9);
  }
  assert_true(err < bound);
  assert_true(fabs(r.res.w[1]) < 1e-3 && fabs(r.res.w[2]) < 1e-3);
  assert_true(v < 2e-3);
}

static void test_shear_n12(void **state) {
  (void)state;
  shear_n12(GMLS_ENRICH_NONE, 3e-4);
}

static void test_shear_n12_enriched(void **state) {
  (void)state;
  shear_n12(GMLS_ENRICH_STOKES, 5e-4);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_shear_n12),
      cmocka_unit_test(test_shear_n12_enriched),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
