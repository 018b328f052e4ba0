/* GMLS Stokes in a spherical container (gmls_box.container, the first non-box domain): the cloud
 * from the container's signed distance function and a sphere of radius a at its centre, R = 1/2,
 * l = a / R, mu = 1, free under F = 6 pi mu a e_x and T = 8 pi mu a^3 e_z together (the two
 * problems decouple by symmetry).
 *
 * References (concentric spheres, outer one at rest):
 *  - translation: F = 6 pi mu a U K, K = (1 - l^5) / (1 - 9/4 l + 5/2 l^3 - 9/4 l^5 + l^6)
 *    (Haberman & Sayre 1958, David Taylor Model Basin report 1143; Happel & Brenner 1965,
 *    Low Reynolds number hydrodynamics, §4.22, the sphere at the centre of a spherical
 *    container; the source was not found here: the formula was checked against the exact
 *    concentric-sphere solution psi = sin^2(theta) (A/r + B r + C r^2 + D r^4), no slip on both
 *    spheres, F = 8 pi mu B, solved numerically: equal to 1e-15): K(0.5) = 7.2941,
 *    K(0.25) = 2.1049;
 *  - rotation: T = 8 pi mu a^3 Omega / (1 - l^3) (the exact solution u_phi = (A r + B / r^2)
 *    sin(theta) for a sphere rotating inside a fixed concentric shell, T = 8 pi mu B), so
 *    Omega / (T / 8 pi mu a^3) = 1 - l^3.
 *
 * Asserted (the cloud): every fluid point is inside the container at least gap h from its wall,
 * the wall points lie on it with the outward unit normal and weights summing to its area 4 pi R^2
 * (to 1e-12), their count is ceil(area / h^2). (The solve, l = 0.5, m = 3, N = 8 and 12, a few
 * seconds): the free-body rows hold (F_h = -F, T_h = -T to 1e-9), |V_y|, |V_z| < 0.1 |V_x|
 * (the cloud breaks the symmetry: measured 0.08 at N = 8, 2e-3 at N = 12), and
 * both errors shrink from N = 8 to N = 12. NOT converged: measured K_h = U0 / V = 1.582, 3.302
 * (N = 8, 12; 2026-12-17 on branch gmlsbc; an earlier version read 1.477, 3.042) and 3.851 at
 * N = 16 against 7.294; Omega ratio 1.320, 0.970 (earlier 1.030), 0.957 against 0.875
 * (tests/slow/test_gmls_stokes_container_long.c adds N = 16 and l = 0.25, whose body has 2 h at
 * N = 16: K_h = 0.820 against 2.105). Asserted at N = 12 only as the documented bounds
 * K_h / K > 0.3 and |Omega / Omega_exact - 1| < 0.3 (the body traction is under-resolved, as in
 * docs/gmls_stokes.md). With gmls_stokes_opts.bc_kernel_power = 8 at N = 12 the drag error is
 * -21.9 % (asserted < 25 % and below the default's); what converges is near-body refinement
 * (tests/slow/test_gmls_stokes_container_refined.c). */
#include "gmls_stokes_testing.h"

typedef struct cont_run {
  gmls_body_result res;
  gmls_stokes_info info;
} cont_run;

static double k_exact(double l) {
  return (1.0 - pow(l, 5)) / (1.0 - 2.25 * l + 2.5 * pow(l, 3) - 2.25 * pow(l, 5) + pow(l, 6));
}

static void container_cloud(susp_ctx *ctx, int N, double l, susp_shape *cont, susp_shape *sph,
                            gmls_body *body, gmls_stokes_cloud *cl) {
  const double R = 0.5;
  assert_int_equal(susp_shape_sphere(ctx, R, cont), 0);
  assert_int_equal(susp_shape_sphere(ctx, l * R, sph), 0);
  gmls_box box;
  tst_box(&box, -R, R, 0);
  box.container = cont;
  memset(body, 0, sizeof(*body));
  body->shape = sph;
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / N;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, body, 1, &co, cl), 0);
}

static void cont_solve(int N, int m, int bc_kernel_power, double l, cont_run *out) {
  susp_ctx *ctx = susp_test_ctx();
  susp_shape cont, sph;
  gmls_body body;
  gmls_stokes_cloud cl;
  container_cloud(ctx, N, l, &cont, &sph, &body, &cl);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = m;
  o.bc_kernel_power = bc_kernel_power;
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, &body, 1, &o), 0);
  const double a = 0.5 * l;
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  in.f[0] = 6.0 * M_PI * a;
  in.t[2] = 8.0 * M_PI * a * a * a;
  assert_int_equal(gmls_stokes_solve(st, &in), 0);
  assert_int_equal(gmls_stokes_body(st, 0, &out->res), 0);
  gmls_stokes_get_info(st, &out->info);
  for (int c = 0; c < 3; c++) {
    assert_true(fabs(out->res.f[c] + in.f[c]) < 1e-9 * in.f[0]);
    assert_true(fabs(out->res.t[c] + in.t[c]) < 1e-9 * in.t[2]);
  }
  const double *V = out->res.v;
  printf("bc_kernel_power %d: ", bc_kernel_power);
  printf("l = %.2f, N = %d, m = %d: U0 / V_x = %.4f (exact K %.4f, %+.1f %%), Omega_z ratio %.4f "
         "(exact %.4f, %+.1f %%)\n  V = (%.5f, %.1e, %.1e), points %d (wall %d, surface %d), "
         "time %.1f s\n",
         l, N, m, 1.0 / V[0], k_exact(l), 100.0 * (1.0 / (V[0] * k_exact(l)) - 1.0), out->res.w[2],
         1.0 - l * l * l, 100.0 * (out->res.w[2] / (1.0 - l * l * l) - 1.0), V[0], V[1], V[2],
         out->info.npoints, out->info.nwall, out->info.nsurface, out->info.time.total);
  assert_true(fabs(V[1]) < 0.1 * V[0] && fabs(V[2]) < 0.1 * V[0]);
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

static void test_cloud(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_shape cont, sph;
  gmls_body body;
  gmls_stokes_cloud cl;
  const int N = 12;
  const double R = 0.5, h = 1.0 / N;
  container_cloud(ctx, N, 0.5, &cont, &sph, &body, &cl);
  assert_int_equal(cl.periodic, 0);
  for (int i = 0; i < cl.nfluid; i++) {
    const double *x = cl.pts.x + 3 * i;
    assert_true(R - sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) >= 0.5 * h);
  }
  double area = 0.0;
  for (int i = cl.nfluid; i < cl.nfluid + cl.nwall; i++) {
    const double *x = cl.pts.x + 3 * i, *n = cl.pts.normal + 3 * i;
    assert_int_equal(gmls_stokes_point_kind(&cl, i), GMLS_PT_WALL);
    const double r = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    assert_true(fabs(r - R) < 1e-12);
    for (int k = 0; k < 3; k++)
      assert_true(fabs(n[k] - x[k] / r) < 1e-12);
    area += cl.pts.area[i];
  }
  printf("container N = %d: %d fluid, %d wall, %d surface points; wall area %.15f (4 pi R^2 = "
         "%.15f)\n",
         N, cl.nfluid, cl.nwall, cl.pts.n - cl.nfluid - cl.nwall, area, 4.0 * M_PI * R * R);
  assert_true(fabs(area - 4.0 * M_PI * R * R) < 1e-12);
  assert_int_equal(cl.nwall, (int)ceil(4.0 * M_PI * R * R / (h * h)));
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

static void test_solve(void **state) {
  (void)state;
  const double l = 0.5, K = k_exact(l), W = 1.0 - l * l * l;
  cont_run r8, r12;
  cont_solve(8, 3, 0, l, &r8);
  cont_solve(12, 3, 0, l, &r12);
  const double ek8 = fabs(1.0 / (r8.res.v[0] * K) - 1.0),
               ek12 = fabs(1.0 / (r12.res.v[0] * K) - 1.0);
  const double ew8 = fabs(r8.res.w[2] / W - 1.0), ew12 = fabs(r12.res.w[2] / W - 1.0);
  assert_true(ek12 < ek8 && ew12 < ew8);
  assert_true(1.0 / (r12.res.v[0] * K) > 0.3);
  assert_true(ew12 < 0.3);
  /* gmls.bc_kernel_power = 8 (the boundary datum and Neumann fits with a sharper kernel): at
   * N = 12 K_h error -21.9 % against -54.7 % with the default (measured 2026-12-17;
   * docs/accuracy_cost_gmls_stokes.md, "Boundary treatments"): asserted below 25 % */
  cont_run rk;
  cont_solve(12, 3, 8, l, &rk);
  const double ekk = fabs(1.0 / (rk.res.v[0] * K) - 1.0);
  assert_true(ekk < 0.25 && ekk < ek12);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_cloud),
      cmocka_unit_test(test_solve),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
