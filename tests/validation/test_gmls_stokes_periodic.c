/* GMLS Stokes in the Hasimoto frame (gmls_stokes.h): one sphere in a triply periodic unit box
 * (no walls) under a force F = 6 pi mu a e_x, mu = 1: the periodic disturbance, the mean
 * pressure gradient G and zero mean fluid velocity (equal weights over the fluid points).
 *
 * Reference: the drag of a simple cubic array, K = F / (6 pi mu a U) with U the superficial
 * velocity of the fluid relative to the spheres, here (1 - phi) |V| (V is relative to the mean
 * fluid velocity, the mean over the whole cell counts the sphere's volume phi moving with it):
 * Zick & Homsy 1982 (J. Fluid Mech. 115, 13), Table 2, simple cubic: phi = 0.125 (a/L = 0.3102)
 * K = 4.292, phi = 0.027 (a/L = 0.1861) K = 2.008 (as tabulated in the Basilisk test
 * src/test/spheres.c, "adapted from Table 2 of Zick and Homsy 1982"). Cross-check: Hasimoto's
 * series with the higher terms of Sangani & Acrivos 1982 (Int. J. Multiphase Flow 8, 343),
 * 1/K = 1 - 1.7601 phi^(1/3) + phi - 1.5593 phi^2 + 3.9799 phi^(8/3) - 3.0734 phi^(10/3)
 * (coefficients as recalled, not read from the paper here), gives 2.0077 and 4.289 there; at
 * a/L = 0.1 it gives 1.388 (not run: the sphere needs N > 30 for a = 3 h).
 *
 * Asserted here (N = 8, m = 2, a/L = 0.3102; a few seconds):
 *  - the frame's exact constraints: mean fluid velocity 0 to 1e-12 |V|, the free body's force
 *    balance F_h = -F (the -(G . r) n part included) to 1e-9 |F|; symmetry: |V_y|, |V_z| < 2e-2
 *    |V_x| (the cloud breaks the cubic symmetry);
 *  - momentum balance of the fluid, G L^3 = F in the continuum: measured G L^3 / F = 1.195 at
 *    N = 8 (1.041 at N = 12, 1.032 at N = 12 m = 3), asserted within 0.3;
 *  - the periodic wrap: the sphere moved across the box faces (centre (0.05, 0.5, 0.95)) gives
 *    the same drag within 5 % (another cloud around the body; measured +4.5 %);
 *  - drag: NOT converged, K = 1.978 at N = 8, m = 2 against 4.292 (-54 %); the slow study
 *    (tests/slow/test_gmls_stokes_periodic_long.c) has N = 8, 12 at m = 2, 3: 2.190, 3.047 at
 *    m = 3 (-49 %, -29 %), rising towards the reference (the traction near the body is
 *    under-resolved, as for the walled cases in docs/gmls_stokes.md). Asserted only as the
 *    documented bound 0.35 < K / K_ZH < 1.1. */
#include "gmls_stokes_testing.h"

typedef struct per_run {
  gmls_body_result res;
  gmls_stokes_info info;
  double mean[3]; /* mean fluid velocity */
} per_run;

static void per_sphere_flow(int N, int m, double a, const double centre[3], const double *grad,
                            const gmls_body_input *in, per_run *out) {
  susp_ctx *ctx = susp_test_ctx();
  gmls_box box;
  tst_box(&box, 0.0, 1.0, 0);
  susp_shape sph;
  assert_int_equal(susp_shape_sphere(ctx, a, &sph), 0);
  gmls_body body;
  memset(&body, 0, sizeof(body));
  body.shape = &sph;
  memcpy(body.centre, centre, sizeof(body.centre));
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / N;
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &body, 1, &co, &cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = m;
  if (grad) tst_unit_box_background(&o, grad); /* u_background = A (x - centre of the box) */
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, &body, 1, &o), 0);
  assert_int_equal(gmls_stokes_solve(st, in), 0);
  assert_int_equal(gmls_stokes_body(st, 0, &out->res), 0);
  gmls_stokes_get_info(st, &out->info);
  const double *u;
  gmls_stokes_field(st, &u, NULL);
  memset(out->mean, 0, sizeof(out->mean));
  for (int i = 0; i < cl.nfluid; i++)
    for (int c = 0; c < 3; c++)
      out->mean[c] += u[3 * i + c] / cl.nfluid;
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

static void per_sphere(int N, int m, double a, const double centre[3], per_run *out) {
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  in.f[0] = 6.0 * M_PI * a;
  per_sphere_flow(N, m, a, centre, NULL, &in, out);
}

/* K = F / (6 pi mu a (1 - phi) |V|) with F = 6 pi mu a. */
static double drag_k(double a, const per_run *r) {
  const double phi = 4.0 / 3.0 * M_PI * a * a * a;
  return 1.0 / ((1.0 - phi) * r->res.v[0]);
}

static void test_frame(void **state) {
  (void)state;
  const double a = 0.3102, F = 6.0 * M_PI * a, kzh = 4.292;
  const double c0[3] = {0.5, 0.5, 0.5}, c1[3] = {0.05, 0.5, 0.95};
  per_run r, s;
  per_sphere(8, 2, a, c0, &r);
  per_sphere(8, 2, a, c1, &s);
  const double *V = r.res.v, *G = r.info.mean_pressure_gradient;
  const double k0 = drag_k(a, &r), k1 = drag_k(a, &s);
  printf("a/L = %.4f, N = 8, m = 2: V = (%.5f, %.2e, %.2e), K = %.4f (Zick & Homsy %.3f, %+.1f %%)"
         "\n  G L^3 / F = %.4f, mean fluid u = (%.1e, %.1e, %.1e), F_h + F = %.1e\n"
         "  moved across the faces: K = %.4f (%+.2f %%), points %d, time %.1f s\n",
         a, V[0], V[1], V[2], k0, kzh, 100.0 * (k0 / kzh - 1.0), G[0] / F, r.mean[0], r.mean[1],
         r.mean[2], r.res.f[0] + F, k1, 100.0 * (k1 / k0 - 1.0), r.info.npoints, r.info.time.total);
  for (int c = 0; c < 3; c++) {
    assert_true(fabs(r.mean[c]) < 1e-12 * V[0]);
    assert_true(fabs(r.res.f[c] + (c == 0 ? F : 0.0)) < 1e-9 * F);
    assert_true(fabs(r.res.t[c]) < 1e-9 * F * a);
  }
  assert_true(fabs(V[1]) < 2e-2 * V[0] && fabs(V[2]) < 2e-2 * V[0]);
  assert_true(fabs(G[0] / F - 1.0) < 0.3);
  assert_true(fabs(k1 / k0 - 1.0) < 0.05);
  assert_true(k0 / kzh > 0.35 && k0 / kzh < 1.1);
}

/* The periodic disturbance of a linear background flow: simple shear u_z = y - 1/2 (vorticity
 * omega = curl u = (1, 0, 0)), a free torque-free sphere a = 0.25 at the centre: by the cubic
 * lattice's symmetry (centrosymmetric, so no rotation-strain coupling, and an isotropic
 * rotation-vorticity coupling) Omega = omega / 2 = (1/2, 0, 0) and V = 0 exactly for the array.
 * Asserted at N = 8, m = 2: |Omega_x - 1/2| < 5e-3 and |V|, |Omega_y|, |Omega_z| < 1e-2
 * (measured 1.9e-3, |V| 4.4e-4, |Omega_z| 4.1e-3); the backend adds the background stresslet
 * 2 mu E vol (cli.gmls_periodic_mobility runs such a case from the command line). */
static void test_shear(void **state) {
  (void)state;
  const double A[9] = {0, 0, 0, 0, 0, 0, 0, 1, 0}, c[3] = {0.5, 0.5, 0.5};
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  per_run r;
  per_sphere_flow(8, 2, 0.25, c, A, &in, &r);
  const double *V = r.res.v, *W = r.res.w;
  printf("periodic shear, N = 8, m = 2: V = (%.1e, %.1e, %.1e), Omega = (%.6f, %.1e, %.1e), "
         "|Omega_x - 1/2| = %.2e\n",
         V[0], V[1], V[2], W[0], W[1], W[2], fabs(W[0] - 0.5));
  assert_true(fabs(W[0] - 0.5) < 5e-3);
  for (int k = 0; k < 3; k++)
    assert_true(fabs(V[k]) < 1e-2);
  assert_true(fabs(W[1]) < 1e-2 && fabs(W[2]) < 1e-2);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_frame),
      cmocka_unit_test(test_shear),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
