/* The particle stress of seed eqs. 2.1.19-2.1.21 (susp_diag_particle_stress) from the FCM
 * solve's stresslets, in simple shear u_z = gamma y (gamma = 1, mu = 1), periodic box:
 *
 * (1) dilute limit: one force- and torque-free sphere (a = 1) in boxes of side 12 and 16. The
 *     stresslet of an isolated rigid sphere is S = (20/3) pi mu a^3 E (Batchelor 1970), so
 *     sigma^p_yz = (5/2) phi mu gamma and mu_r = 1 + (5/2) phi (Einstein 1906). A periodic
 *     array adds O(phi) to (mu_r - 1) / (5/2 phi) (the images' strain at the sphere: (a/L)^3);
 *     measured (mu_r - 1)/(5/2 phi) - 1 = -0.81 phi (box 12), -0.83 phi (box 16). Asserted:
 *     the deviation is below 2 phi in both boxes and falls with the volume fraction as phi
 *     (ratio of the two boxes' deviations within 10 % of (16/12)^3; measured 2.315 / 2.370).
 * (2) lubrication stresslets: two force- and torque-free equal spheres at gaps xi = 1e-1, 1e-2
 *     (rotation + stresslets + lubrication), box 12^3. Reference: the exact pair stresslets
 *     S = R_SU u + R_SE E_inf of the free pair, u = -R_FU^-1 R_FE E_inf (22 x 22 exact grand
 *     resistance, Jeffrey & Onishi 1984 / Jeffrey 1992 functions, as test_lubric_shear.c), which
 *     grow beyond twice the isolated sphere's as the gap closes. What FCM + correction leave:
 *     the periodic images of the pair's stresslets ((a/L)^3 relative, as (1)) and the pair
 *     response errors of test_lubric_shear.c. Measured: sigma_yz 4.2e-3, 4.3e-3 relative (the exact
 *     pair's is 1.47 and 1.63 times two isolated spheres'), whole tensor 4.8e-3, 5.1e-3;
 *     tolerance 1e-2 on both (about twice). */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "susp_test.h"

#include "diagnostics.h"
#include "fcm.h"
#include "flow.h"
#include "resistance.h"

enum { LB = SUSP_RES_MAT_N, LH = SUSP_RES_MAT_N / 2 };
/* twin-multipole terms of the backend's table and of the reference (set-up ~K^4; 100 terms
 * change the exact stresslets by 1.2e-5 relative against the default 200 at xi = 1e-2) */
enum { SERIES_TERMS = 100 };

typedef struct shear_case {
  susp_options *opts;
  susp_scene sc;
  const susp_backend_ops *ops;
  void *data;
} shear_case;

static void case_open(susp_ctx *ctx, shear_case *c, double L, int n, unsigned effects) {
  const susp_opt_table *tables[1] = {fcm_option_table()};
  assert_int_equal(susp_options_create(ctx, tables, 1, &c->opts), 0);
  char terms[16];
  snprintf(terms, sizeof terms, "%d", SERIES_TERMS);
  assert_int_equal(susp_options_set(c->opts, "fcm.lubrication_series_terms", terms, NULL, 0), 0);
  memset(&c->sc, 0, sizeof c->sc);
  snprintf(c->sc.backend, sizeof c->sc.backend, "fcm");
  const double Ls[3] = {L, L, L};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, Ls, &c->sc.domain), 0);
  c->sc.viscosity = 1.0;
  c->sc.flow.kind = SUSP_FLOW_LINEAR; /* u_z = y */
  c->sc.flow.schedule = SUSP_SCHEDULE_STEADY;
  c->sc.flow.gradient[7] = 1.0;
  c->sc.effects = effects;
  assert_int_equal(susp_particles_create(ctx, n, &c->sc.particles), 0);
  c->ops = fcm_backend_periodic();
  assert_int_equal(c->ops->setup(ctx, &c->sc, c->opts, &c->data), 0);
}

static void case_close(shear_case *c) {
  c->ops->destroy(&c->data);
  susp_particles_destroy(&c->sc.particles);
  susp_options_destroy(&c->opts);
}

/* Free spheres at pos: the particle stress of their FCM stresslets. */
static void free_stress(susp_ctx *ctx, shear_case *c, int n, const double *pos,
                        susp_diag_stress *ds, int *its) {
  double vel[6], om[6], S[10], zero[6] = {0, 0, 0, 0, 0, 0};
  const susp_state st = {n, 0.0, pos, NULL, c->sc.particles->radius};
  const susp_loads ld = {zero, zero};
  susp_motion out = {vel, om, S, {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
  assert_int_equal(c->ops->mobility(c->data, &st, &ld, &out), 0);
  assert_true(out.stats.reason == SUSP_SOLVER_CONVERGED || out.stats.reason == SUSP_SOLVER_NOT_RUN);
  *its = out.stats.iterations;
  assert_int_equal(susp_diag_particle_stress(ctx, &c->sc.domain, n, S, NULL, NULL, ds), 0);
}

static void test_einstein_dilute(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double Ls[2] = {12.0, 16.0};
  double dev[2], phi[2];
  for (int b = 0; b < 2; b++) {
    shear_case c;
    case_open(ctx, &c, Ls[b], 1, SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET);
    const double pos[3] = {0.37 * Ls[b], 0.51 * Ls[b], 0.46 * Ls[b]};
    susp_diag_stress ds;
    int its = 0;
    free_stress(ctx, &c, 1, pos, &ds, &its);
    phi[b] = 4.0 / 3.0 * M_PI / (Ls[b] * Ls[b] * Ls[b]);
    const double mur = susp_diag_relative_viscosity(&ds, 1.0, 1.0);
    dev[b] = (mur - 1.0) / (2.5 * phi[b]) - 1.0;
    print_message("one sphere, box %g: phi %.3e, mu_r - 1 = %.6e, Einstein 5/2 phi = %.6e, "
                  "(mu_r - 1)/(5/2 phi) - 1 = %.3e (%.2f phi); S_yz / (20/3 pi E_yz) = %.6f\n",
                  Ls[b], phi[b], mur - 1.0, 2.5 * phi[b], dev[b], dev[b] / phi[b],
                  ds.hydro[5] * Ls[b] * Ls[b] * Ls[b] / (20.0 / 3.0 * M_PI * 0.5));
    assert_true(fabs(dev[b]) < 2.0 * phi[b]);
    /* traceless, symmetric, and only the yz shear component in simple shear */
    assert_true(fabs(ds.hydro[0] + ds.hydro[4] + ds.hydro[8]) < 1e-14);
    assert_true(ds.hydro[5] == ds.hydro[7]);
    case_close(&c);
  }
  const double ratio = dev[0] / dev[1], expect = pow(16.0 / 12.0, 3);
  print_message("deviation ratio (box 12 / box 16) %.3f, phi ratio %.3f\n", ratio, expect);
  assert_true(fabs(ratio / expect - 1.0) < 0.10);
  susp_ctx_destroy(&ctx);
}

/* Exact free-pair motion u [12] and stresslets s [2][5] (orthonormal basis of resistance.h)
 * in strain e, radii 1 and 1, line of centres d. */
static void exact_pair(susp_ctx *ctx, const susp_res_pair *pair, double xi, const double d[3],
                       const double e[5], double s[10]) {
  susp_res_values v;
  assert_int_equal(susp_res_pair_series(ctx, pair, xi, 0, &v), 0);
  static double R[LB * LB];
  double A[144], u[12];
  susp_res_matrix(&v, 1.0, 1.0, d, R);
  for (int r = 0; r < 12; r++) {
    const int br = (r / 6) * LH + r % 6;
    double f = 0.0;
    for (int sp = 0; sp < 2; sp++)
      for (int k = 0; k < 5; k++)
        f += R[br * LB + sp * LH + 6 + k] * e[k];
    u[r] = -f;
    for (int c = 0; c < 12; c++)
      A[12 * r + c] = R[br * LB + (c / 6) * LH + c % 6];
  }
  lapack_int piv[12];
  assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, 12, 1, A, 12, piv, u, 1), 0);
  for (int i = 0; i < 2; i++)
    for (int k = 0; k < 5; k++) {
      const int row = i * LH + 6 + k;
      double t = 0.0;
      for (int c = 0; c < 12; c++)
        t += R[row * LB + (c / 6) * LH + c % 6] * u[c];
      for (int sp = 0; sp < 2; sp++)
        for (int q = 0; q < 5; q++)
          t += R[row * LB + sp * LH + 6 + q] * e[q];
      s[5 * i + k] = t;
    }
}

/* Orthonormal basis coefficients (xy, xz, yz, (xx-yy)/sqrt2, (2zz-xx-yy)/sqrt6) to the stored
 * components (S11, S12, S13, S22, S23). */
static void basis_to_stored(const double c[5], double out[5]) {
  const double r2 = M_SQRT1_2, r6 = 1.0 / sqrt(6.0);
  out[0] = c[3] * r2 - c[4] * r6;
  out[1] = c[0] * r2;
  out[2] = c[1] * r2;
  out[3] = -c[3] * r2 - c[4] * r6;
  out[4] = c[2] * r2;
}

static void test_lubrication_stresslets(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  shear_case c;
  const double L = 12.0;
  case_open(ctx, &c, L, 2, SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION);
  susp_res_twin *twin = NULL;
  susp_res_pair *pair = NULL;
  assert_int_equal(susp_res_twin_create(ctx, SERIES_TERMS, &twin), 0);
  assert_int_equal(susp_res_pair_create(ctx, twin, 1.0, &pair), 0);
  double d[3] = {0.1, 0.72, 0.69}; /* near the compressional axis of the shear: large S */
  const double dn = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  for (int k = 0; k < 3; k++)
    d[k] /= dn;
  const double e[5] = {0.0, 0.0, M_SQRT1_2, 0.0, 0.0}; /* E_yz = 1/2 */
  const double cen[3] = {6.1, 5.9, 6.05}, vol = L * L * L;
  static const double xis[2] = {1e-1, 1e-2};
  static const double tol = 1e-2;
  for (int q = 0; q < 2; q++) {
    const double r = 2.0 + xis[q];
    double pos[6];
    for (int k = 0; k < 3; k++) {
      pos[k] = cen[k] - 0.5 * r * d[k];
      pos[3 + k] = cen[k] + 0.5 * r * d[k];
    }
    double sb[10], ss[10];
    exact_pair(ctx, pair, xis[q], d, e, sb);
    basis_to_stored(sb, ss);
    basis_to_stored(sb + 5, ss + 5);
    susp_diag_stress ex, fc;
    assert_int_equal(susp_diag_particle_stress(ctx, &c.sc.domain, 2, ss, NULL, NULL, &ex), 0);
    int its = 0;
    free_stress(ctx, &c, 2, pos, &fc, &its);
    const double iso = 2.0 * 20.0 / 3.0 * M_PI * 0.5 / vol; /* two isolated spheres */
    double en = 0.0, nn = 0.0;
    for (int k = 0; k < 9; k++) {
      en += (fc.hydro[k] - ex.hydro[k]) * (fc.hydro[k] - ex.hydro[k]);
      nn += ex.hydro[k] * ex.hydro[k];
    }
    const double eyz = fabs(fc.hydro[5] / ex.hydro[5] - 1.0);
    print_message("pair xi %.0e: sigma_yz exact %.6e (%.4f x two isolated), fcm+lub %.6e, rel "
                  "err %.2e; tensor rel err %.2e; GMRES %d\n",
                  xis[q], ex.hydro[5], ex.hydro[5] / iso, fc.hydro[5], eyz, sqrt(en / nn), its);
    assert_true(eyz < tol);
    assert_true(sqrt(en / nn) < tol);
  }
  susp_res_pair_destroy(&pair);
  susp_res_twin_destroy(&twin);
  case_close(&c);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_einstein_dilute),
                                     cmocka_unit_test(test_lubrication_stresslets)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
