/* Two force- and torque-free spheres in simple shear u_z = gamma y (periodic box, linear
 * flow, rotation + stresslets + lubrication): relative velocity of the pair against the exact
 * two-sphere functions, u = -R_FU^-1 R_FE E_inf (the 22 x 22 exact grand resistance of
 * fcm/lubrication/, Jeffrey & Onishi 1984 / Jeffrey 1992 functions, stresslets free), plus the
 * background A r. For lambda = 1 this relative velocity is Batchelor & Green's (1972)
 * V = A r + r [A(r) (e.E.e) e + B(r) (E.e - (e.E.e) e)] expressed through the same exact
 * functions (the published A(r), B(r) tables are not used here). This checks the strain
 * coupling of the correction (the loads f0 = R^L_UE E_inf), which the dense-vs-GMRES test checks
 * only for consistency. Box 12^3, 3 points per radius, tolerances 1e-6; pair along a tilted
 * axis in the shear plane's neighbourhood. Error expected as in test_lubric_pair.c (what the
 * correction does not remove: the FCM pair response against the Gaussian closed forms, and the
 * periodic images of the stresslet pair): the relative error along d stays at 3e-3 as the
 * exact relative velocity falls like xi (both parts scale alike), across d at 1e-3;
 * tolerances about twice the measured values (printed), 7e-3 and 2.5e-3. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "susp_test.h"

#include "fcm.h"
#include "flow.h"
#include "lubric_shear_pair.h"
#include "resistance.h"

enum { LB = SUSP_RES_MAT_N, LH = SUSP_RES_MAT_N / 2 };

static void unit(double *v) {
  const double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int k = 0; k < 3; k++)
    v[k] /= n;
}

/* Exact disturbance motion u [12] of the free pair in strain e (basis coordinates). */
static void exact_free(susp_ctx *ctx, const susp_res_pair *pair, double lambda, double xi,
                       const double d[3], const double e[5], double *u) {
  susp_res_values v;
  assert_int_equal(susp_res_pair_series(ctx, pair, xi, 0, &v), 0);
  double R[LB * LB], A[144];
  susp_res_matrix(&v, 1.0, lambda, d, R);
  for (int r = 0; r < 12; r++) {
    const int br = (r / 6) * LH + r % 6;
    double f = 0.0;
    for (int s = 0; s < 2; s++)
      for (int k = 0; k < 5; k++)
        f += R[br * LB + s * LH + 6 + k] * e[k];
    u[r] = -f;
    for (int c = 0; c < 12; c++)
      A[12 * r + c] = R[br * LB + (c / 6) * LH + c % 6];
  }
  lapack_int piv[12];
  assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, 12, 1, A, 12, piv, u, 1), 0);
}

static void test_shear_equal(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double lambda = 1.0;
  const susp_opt_table *tables[1] = {fcm_option_table()};
  susp_options *opts = NULL;
  assert_int_equal(susp_options_create(ctx, tables, 1, &opts), 0);
  susp_scene sc;
  void *data = NULL;
  const susp_backend_ops *ops = lubric_shear_pair_setup(ctx, opts, lambda, &sc, &data);
  const double cen[3] = {6.1, 5.9, 6.05};
  susp_res_twin *twin = NULL;
  susp_res_pair *pair = NULL;
  assert_int_equal(susp_res_twin_create(ctx, 200, &twin), 0);
  assert_int_equal(susp_res_pair_create(ctx, twin, lambda, &pair), 0);
  double d[3] = {0.2, 0.7, 0.68};
  unit(d);
  /* E_yz = E_zy = 1/2 in the orthonormal basis (xy, xz, yz, ...) of resistance.h: t_yz : E */
  const double e[5] = {0.0, 0.0, M_SQRT1_2, 0.0, 0.0};
  static const double xis[3] = {1e-1, 1e-2, 1e-3};
  /* measured: along d 3.2e-3, 3.0e-3, 3.0e-3; across 7.6e-4, 1.1e-3, 1.1e-3 */
  static const double tol_n = 7e-3, tol_t = 2.5e-3;
  for (int q = 0; q < 3; q++) {
    const double r = (1.0 + lambda) * (1.0 + 0.5 * xis[q]);
    double pos[6], u[12];
    const double rad[2] = {1.0, lambda}, zero[6] = {0, 0, 0, 0, 0, 0};
    for (int k = 0; k < 3; k++) {
      pos[k] = cen[k] - 0.5 * r * d[k];
      pos[3 + k] = cen[k] + 0.5 * r * d[k];
    }
    exact_free(ctx, pair, lambda, xis[q], d, e, u);
    double vel[6], om[6], S[10];
    const susp_state st = {2, 0.0, pos, NULL, rad};
    const susp_loads ld = {zero, zero};
    susp_motion out = {vel, om, S, {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
    assert_int_equal(ops->mobility(data, &st, &ld, &out), 0);
    assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
    /* relative velocity: exact = u2 - u1 + A r (A r = (0, 0, r_y)), FCM = vel2 - vel1 */
    double ex[3], fc[3], ar[3] = {0.0, 0.0, r * d[1]};
    for (int k = 0; k < 3; k++) {
      ex[k] = u[6 + k] - u[k] + ar[k];
      fc[k] = vel[3 + k] - vel[k];
    }
    /* components along d (A(r) part) and across it (B(r) part) */
    const double exn = ex[0] * d[0] + ex[1] * d[1] + ex[2] * d[2];
    const double fcn = fc[0] * d[0] + fc[1] * d[1] + fc[2] * d[2];
    double ext = 0.0, dt = 0.0;
    for (int k = 0; k < 3; k++) {
      const double a = ex[k] - exn * d[k], b = fc[k] - fcn * d[k];
      ext += a * a;
      dt += (a - b) * (a - b);
    }
    const double en = fabs(fcn - exn) / fabs(exn), et = sqrt(dt / ext);
    print_message("shear lambda %.2f xi %.0e: along d exact %.6e fcm %.6e err %.2e; across d "
                  "|exact| %.6e err %.2e; GMRES %d\n",
                  lambda, xis[q], exn, fcn, en, sqrt(ext), et, out.stats.iterations);
    assert_true(en < tol_n && et < tol_t);
  }
  susp_res_pair_destroy(&pair);
  susp_res_twin_destroy(&twin);
  ops->destroy(&data);
  susp_particles_destroy(&sc.particles);
  susp_options_destroy(&opts);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_shear_equal)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
