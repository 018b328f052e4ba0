/* Batchelor & Green's (1972) A(r) and B(r): the relative velocity of two force- and
 * torque-free spheres in a linear flow u_inf = E.x (+ rotation),
 *     V = E.r + Omega x r - r [A(r) (e.E.e) e + B(r) (E.e - (e.E.e) e)],   e = r / |r|,
 * i.e. the disturbance part of the relative velocity along e is -A r (e.E.e), across e
 * -B r (E.e - (e.E.e) e) (seed sec. 6.2.3, eq. 6.2.10, Fig. 6.3).
 *
 * 1. The exact two-sphere functions of fcm/lubrication/ (Jeffrey & Onishi 1984 / Jeffrey 1992,
 *    regularised twin-multipole sums, 200 terms; u = -R_FU^-1 R_FE E_inf of the 22 x 22 exact
 *    grand resistance, stresslets free) against Batchelor & Green's published asymptotic forms
 *    for equal spheres (lambda = 1, r in units of a):
 *    - far field (B&G 1972, their far-field series in 1/r):
 *        A = 5/r^3 - 8/r^5 + 25/r^6 - 35/r^8 + 125/r^9 - 102/r^10 + 12.5/r^11 + 430/r^12,
 *        B = 16/(3 r^5) + 10/(3 r^8) + O(r^-10)
 *      at r = 4 .. 12: the remainders r^14 (A - series) and r^10 (B - series) are printed and
 *      must stay bounded (measured -780..-1550 and -12.8..-13.5; bounds 3000 and 25). B's
 *      further published terms are not used (the coefficients the session had for them did not
 *      match the exact functions at r^-10; docs/accuracy_cost_fcm_lubrication.md);
 *    - near contact (B&G 1972): 1 - A = 4.077 xi + o(xi), xi = r/a - 2: (1 - A)/xi at
 *      xi = 1e-5 within 1e-3 of 4.077 (the constant's 4 figures and the o(xi) remainder;
 *      the values at 1e-1 .. 1e-4 are printed).
 * 2. The coupled FCM solve with lubrication (periodic box 12^3, 3 points per smallest radius,
 *    tolerances 1e-6; the backend's tables use 100 series terms) against the exact A, B, for
 *    lambda = 1 and lambda = 0.5 (sphere 1 of radius 1, sphere 2 of radius lambda), gaps
 *    xi = 1e-1, 1e-2, 1e-3 (of the mean radius): error of 1 - A relative to 1 - A (the part
 *    that vanishes at contact, i.e. the relative velocity along e), and of B relative to B.
 *    Expected error as in test_lubric_pair.c and test_lubric_shear.c: what the pair correction
 *    does not remove, here mostly the periodic images (measured at L = 12, 16, 24: 1 - A falls
 *    like (a/L)^3, B like (a/L)^2), about 3e-3 on 1 - A and 2e-2 on B for lambda = 1, 2e-3 and
 *    1e-3 for lambda = 0.5 (measured values printed; tolerances about twice them).
 *    About 11 s of CPU, mostly the 200-term twin-multipole set-up of the reference. */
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

/* Strain of u_z = y: E_yz = E_zy = 1/2; in the orthonormal basis (xy, xz, yz, ...) of
 * resistance.h its yz coefficient is t_yz : E = 1/sqrt2. */
static const double E_BASIS[5] = {0.0, 0.0, M_SQRT1_2, 0.0, 0.0};

/* A and B from the disturbance relative velocity rel = u2 - u1 of a pair with line of
 * centres d (1 to 2) and centre distance r in the strain E_yz = 1/2. */
static void read_AB(const double rel[3], const double d[3], double r, double *A, double *B) {
  const double Ee[3] = {0.0, 0.5 * d[2], 0.5 * d[1]}; /* E.e */
  const double eEe = d[1] * d[2];
  double rn = 0.0, ep[3], rp = 0.0, pp = 0.0;
  for (int k = 0; k < 3; k++)
    rn += rel[k] * d[k];
  for (int k = 0; k < 3; k++) {
    ep[k] = Ee[k] - eEe * d[k];
    rp += (rel[k] - rn * d[k]) * ep[k];
    pp += ep[k] * ep[k];
  }
  *A = -rn / (r * eEe);
  *B = -rp / (r * pp);
}

/* Exact A, B of the free pair (radii 1, lambda) at gap xi (of the mean radius). */
static void exact_AB(susp_ctx *ctx, const susp_res_pair *pair, double lambda, double xi,
                     const double d[3], double *A, double *B) {
  susp_res_values v;
  assert_int_equal(susp_res_pair_series(ctx, pair, xi, 0, &v), 0);
  double R[LB * LB], M[144], u[12];
  susp_res_matrix(&v, 1.0, lambda, d, R);
  for (int r = 0; r < 12; r++) {
    const int br = (r / 6) * LH + r % 6;
    double f = 0.0;
    for (int s = 0; s < 2; s++)
      for (int k = 0; k < 5; k++)
        f += R[br * LB + s * LH + 6 + k] * E_BASIS[k];
    u[r] = -f;
    for (int c = 0; c < 12; c++)
      M[12 * r + c] = R[br * LB + (c / 6) * LH + c % 6];
  }
  lapack_int piv[12];
  assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, 12, 1, M, 12, piv, u, 1), 0);
  const double rel[3] = {u[6] - u[0], u[7] - u[1], u[8] - u[2]};
  read_AB(rel, d, (1.0 + lambda) * (1.0 + 0.5 * xi), A, B);
}

static void tilted(double d[3]) {
  d[0] = 0.2;
  d[1] = 0.7;
  d[2] = 0.68;
  unit(d);
}

/* Part 1: exact functions against B&G's asymptotic forms (lambda = 1). */
static void exact_vs_published(susp_ctx *ctx, const susp_res_pair *pair) {
  double d[3];
  tilted(d);
  static const double rs[6] = {4.0, 5.0, 6.0, 8.0, 10.0, 12.0};
  for (int q = 0; q < 6; q++) {
    const double r = rs[q], xi = r - 2.0;
    double A = 0.0, B = 0.0;
    exact_AB(ctx, pair, 1.0, xi, d, &A, &B);
    const double Aff = 5 / pow(r, 3) - 8 / pow(r, 5) + 25 / pow(r, 6) - 35 / pow(r, 8) +
                       125 / pow(r, 9) - 102 / pow(r, 10) + 12.5 / pow(r, 11) + 430 / pow(r, 12);
    const double Bff = 16.0 / (3.0 * pow(r, 5)) + 10.0 / (3.0 * pow(r, 8));
    /* remainders: A - Aff = c14 / r^14 with |c14| <= 1.6e3 measured (r = 4..12); B - Bff =
     * c10 / r^10, c10 = -12.3..-13.2 measured: tolerances 3e3 / r^14 and 25 / r^10, plus
     * round-off */
    const double tolA = 3e3 / pow(r, 14) + 1e-12 * Aff, tolB = 25.0 / pow(r, 10);
    print_message("far field r = %4.1f: A exact %.10e B&G %.10e, r^14 (A - B&G) %8.1f (tol %.0f); "
                  "B exact %.10e B&G %.10e, r^10 (B - B&G) %6.2f (tol %.0f)\n",
                  r, A, Aff, pow(r, 14) * (A - Aff), pow(r, 14) * tolA, B, Bff,
                  pow(r, 10) * (B - Bff), pow(r, 10) * tolB);
    assert_true(fabs(A - Aff) < tolA && fabs(B - Bff) < tolB);
  }
  static const double xis[5] = {1e-1, 1e-2, 1e-3, 1e-4, 1e-5};
  for (int q = 0; q < 5; q++) {
    double A = 0.0, B = 0.0;
    exact_AB(ctx, pair, 1.0, xis[q], d, &A, &B);
    const double c = (1.0 - A) / xis[q];
    print_message("near contact xi = %.0e: (1 - A)/xi = %.5f (B&G 4.077 as xi -> 0), B = %.5f\n",
                  xis[q], c, B);
    /* at xi = 1e-5: the 4-figure constant (+-5e-4) and the O(xi log xi) correction */
    if (q == 4) assert_true(fabs(c - 4.077) < 1e-3 * 4.077);
  }
}

/* Part 2: the FCM solve with lubrication against the exact functions. tol_n: on 1 - A,
 * tol_t: on B (relative). */
static void fcm_vs_exact(susp_ctx *ctx, const susp_res_twin *twin, double lambda, double tol_n,
                         double tol_t) {
  const susp_opt_table *tables[1] = {fcm_option_table()};
  susp_options *opts = NULL;
  assert_int_equal(susp_options_create(ctx, tables, 1, &opts), 0);
  /* 100 twin-multipole terms in the backend's tables (set-up ~1/16 of the default 200's;
   * against 200 the errors below change by <= 4e-5 (1 - A) and 1.6e-4 (B), relative) */
  assert_int_equal(susp_options_set(opts, "fcm.lubrication_series_terms", "100", NULL, 0), 0);
  susp_scene sc;
  void *data = NULL;
  const susp_backend_ops *ops = lubric_shear_pair_setup(ctx, opts, lambda, &sc, &data);
  const double cen[3] = {6.1, 5.9, 6.05};
  susp_res_pair *pair = NULL;
  assert_int_equal(susp_res_pair_create(ctx, twin, lambda, &pair), 0);
  double d[3];
  tilted(d);
  static const double xis[3] = {1e-1, 1e-2, 1e-3};
  for (int q = 0; q < 3; q++) {
    const double r = (1.0 + lambda) * (1.0 + 0.5 * xis[q]);
    double pos[6];
    const double rad[2] = {1.0, lambda}, zero[6] = {0, 0, 0, 0, 0, 0};
    for (int k = 0; k < 3; k++) {
      pos[k] = cen[k] - 0.5 * r * d[k];
      pos[3 + k] = cen[k] + 0.5 * r * d[k];
    }
    double Ae = 0.0, Be = 0.0, Af = 0.0, Bf = 0.0;
    exact_AB(ctx, pair, lambda, xis[q], d, &Ae, &Be);
    double vel[6], om[6], S[10];
    const susp_state st = {2, 0.0, pos, NULL, rad};
    const susp_loads ld = {zero, zero};
    susp_motion out = {vel, om, S, {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
    assert_int_equal(ops->mobility(data, &st, &ld, &out), 0);
    assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
    /* disturbance relative velocity: vel2 - vel1 minus the background's (0, 0, r d_y) */
    const double rel[3] = {vel[3] - vel[0], vel[4] - vel[1], vel[5] - vel[2] - r * d[1]};
    read_AB(rel, d, r, &Af, &Bf);
    const double en = fabs(Af - Ae) / fabs(1.0 - Ae), et = fabs(Bf - Be) / fabs(Be);
    print_message("lambda %.2f xi %.0e: 1 - A exact %.6e fcm %.6e err %.2e (tol %.1e); B exact "
                  "%.6e fcm %.6e err %.2e (tol %.1e); GMRES %d\n",
                  lambda, xis[q], 1.0 - Ae, 1.0 - Af, en, tol_n, Be, Bf, et, tol_t,
                  out.stats.iterations);
    assert_true(en < tol_n && et < tol_t);
    assert_true(out.stats.iterations <= 10);
  }
  susp_res_pair_destroy(&pair);
  ops->destroy(&data);
  susp_particles_destroy(&sc.particles);
  susp_options_destroy(&opts);
}

/* One twin-multipole set (200 terms, the reference) for all parts: its set-up dominates. */
static void test_batchelor_green(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_res_twin *twin = NULL;
  susp_res_pair *pair = NULL;
  assert_int_equal(susp_res_twin_create(ctx, 200, &twin), 0);
  assert_int_equal(susp_res_pair_create(ctx, twin, 1.0, &pair), 0);
  exact_vs_published(ctx, pair);
  susp_res_pair_destroy(&pair);
  /* lambda = 1: measured 1 - A 2.9e-3..3.2e-3, B 1.9e-2..2.2e-2 in this 12^3 box (both are the
   * box's: at 16^3 / 24^3, 1 - A 1.3e-3 / 3.2e-4 ~ (a/L)^3, B 1.1e-2 / 4.8e-3 ~ 2.8 (a/L)^2;
   * docs/accuracy_cost_fcm_lubrication.md); lambda = 0.5: 1.7e-3..1.8e-3 and 5.7e-4..1.2e-3 */
  fcm_vs_exact(ctx, twin, 1.0, 7e-3, 4.5e-2);
  fcm_vs_exact(ctx, twin, 0.5, 4e-3, 2.5e-3);
  susp_res_twin_destroy(&twin);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_batchelor_green)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
