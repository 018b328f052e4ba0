/* GMLS Stokes in a spherical container with near-body refinement (slow; the set-up and the
 * references of tests/validation/test_gmls_stokes_container.c): a sphere of radius a = l R at the
 * centre of a fixed container R = 1/2 (mu = 1), free under F = 6 pi mu a e_x and
 * T = 8 pi mu a^3 e_z together (the two problems decouple by symmetry), h = 1/12, m = 3, fluid
 * spacing refine_h = h, h/2, h/3 at the body surface growing back to h over 3 h (gmls_cloud_opts).
 * Exact: translation K = F / (6 pi mu a U) = (1 - l^5) / (1 - 9/4 l + 5/2 l^3 - 9/4 l^5 + l^6)
 * (Haberman & Sayre 1958; Happel & Brenner 1965 §4-21; checked in
 * tests/slow/test_gmls_stokes_exact_container.c against the exact concentric-sphere flow),
 * rotation Omega / (T / 8 pi mu a^3) = 1 - l^3 (u_phi = (A r + B / r^2) sin theta, T = 8 pi mu B).
 * What sets the error: the pressure rows of the body points need one-sided second derivatives
 * (their Neumann datum n . curlcurl_h u) on a sphere only a few spacings in radius; refinement at
 * the surface is what converges (docs/accuracy_cost_gmls_stokes.md, "Container": the other
 * boundary treatments tried did worse or cost more).
 * Measured (2026-12-17, seed 1; the table this test prints, in docs/accuracy_cost_gmls_stokes.md,
 * "Boundary treatments"): K_h error l = 0.5: -54.7, -24.5, -9.0 % (h, h/2, h/3; -2.6 % at h/4,
 * 5892 points, 200 s, left out here for time); l = 0.25 (a = 1.5 h): -57.4, -40.7, -20.2 %;
 * rotation error l = 0.5: +1.76 % at h/2, +0.13 % at h/3; l = 0.25: +60.0, +17.6, +5.6 %.
 * Asserted: for each l both errors shrink at every refinement step, and at h/3 the measured
 * accuracy as bounds (fixed seed, deterministic): l = 0.5 |K_h / K - 1| < 0.10, rotation < 0.01;
 * l = 0.25 < 0.22 and < 0.06. */
#include "gmls_stokes_testing.h"

static void run(double l, double refine, double *k, double *w) {
  susp_ctx *ctx = susp_test_ctx();
  const double R = 0.5, a = l * R, h = 1.0 / 12.0;
  tst_container sc;
  tst_container_init(ctx, R, a, &sc);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = h;
  if (refine < 1.0) {
    co.refine_h = refine * h;
    co.refine_width = 3.0 * h;
  }
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &sc.box, &sc.body, 1, &co, &cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = 3;
  gmls_body_input in;
  gmls_body_result r;
  gmls_stokes_info info;
  gmls_stokes *st = tst_container_solve(ctx, &sc, &cl, &o, a, &in, &r, &info);
  /* the free-body rows hold */
  assert_true(fabs(r.f[0] + in.f[0]) < 1e-8 * in.f[0]);
  assert_true(fabs(r.t[2] + in.t[2]) < 1e-8 * in.t[2]);
  *k = 1.0 / r.v[0];
  *w = r.w[2];
  const double K = tst_container_k_exact(l), W = 1.0 - l * l * l;
  printf("| %.2f | h/%.0f | %d | %d | %.4f | %+.1f %% | %.4f | %+.2f %% | %.1f |\n", l,
         1.0 / refine, info.npoints, info.nsurface, *k, 100.0 * (*k / K - 1.0), *w,
         100.0 * (*w / W - 1.0), info.time.total);
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

static void test_container_refined(void **state) {
  (void)state;
  const double ls[2] = {0.5, 0.25}, refs[3] = {1.0, 0.5, 1.0 / 3.0};
  printf("| l = a/R | surface spacing | points | surface points | K_h | K error | Omega ratio | "
         "error | s |\n");
  for (int il = 0; il < 2; il++) {
    const double l = ls[il], K = tst_container_k_exact(l), W = 1.0 - l * l * l;
    double ek[3], ew[3];
    for (int n = 0; n < 3; n++) {
      double k, w;
      run(l, refs[n], &k, &w);
      ek[n] = fabs(k / K - 1.0);
      ew[n] = fabs(w / W - 1.0);
    }
    assert_true(ek[1] < ek[0] && ek[2] < ek[1]);
    assert_true(ew[1] < ew[0] && ew[2] < ew[1]);
    const double kmax[2] = {0.10, 0.22}, wmax[2] = {0.01, 0.06}; /* measured 0.090, 0.202;
                                                                  * 0.0013, 0.056 */
    assert_true(ek[2] < kmax[il]);
    assert_true(ew[2] < wmax[il]);
  }
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_container_refined),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
