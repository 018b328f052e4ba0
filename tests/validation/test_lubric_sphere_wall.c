/* Exact sphere-wall resistance (fcm/lubrication/wall.h) against the published tables, the
 * near-wall and far-field forms, its own series convergence, the table interpolation and the
 * positive definiteness of the resistance over the table.
 *
 * Published values (read from the papers' own tables):
 * - Brenner (1961), Chem. Eng. Sci. 16, 242, Table 1: lambda (= f_n) at alpha = 0.5 .. 3,
 *   8 significant digits;
 * - Goldman, Cox & Brenner (1967), Chem. Eng. Sci. 22, 637, Table 1 (translating sphere:
 *   F_x^t* = -f_tt, T_y^t* = f_rt) and Table 2 (rotating sphere, their corrected Dean-O'Neill
 *   values: F_x^r* = (4/3) f_rt, T_y^r* = -f_rr), alpha = 3 .. 0.08;
 * - O'Neill (1964), Mathematika 11, 67, table of sec. 9: F* (= f_tt), G* (= f_rt) down to
 *   alpha = 0.02 (his F and G columns are Dean & O'Neill's uncorrected rotation values, which
 *   GCB 1967 sec. 3.2 showed to be wrong; printed, not asserted). */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>

#include "susp_test.h"

#include "wall.h"

/* relative difference against max(|ref|, floor) */
static double rdiff(double x, double ref, double floor) {
  return fabs(x - ref) / fmax(fabs(ref), floor);
}

static void exact(susp_ctx *ctx, double delta, susp_wall_values *v, susp_wall_exact_info *info) {
  assert_int_equal(susp_wall_exact(ctx, delta, 0, v, info), 0);
}

/* Brenner (1961) Table 1 (8 digits, computed by hand from tables of hyperbolic functions).
 * Measured: alpha = 1, 1.5, 2.5, 3 agree to <= 3e-7, alpha = 0.5 to 1.4e-6 (1.5e-7 relative);
 * alpha = 2 differs by 1.1e-5 (table 1.4128629, series 1.4128741), an error of the 1961
 * table (the same series reproduces the other five entries, GCB's and O'Neill's tables and
 * the far field). Asserted: 2e-7 relative, and 1e-5 relative at alpha = 2. */
static void test_brenner_table(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double al[6] = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  const double lam[6] = {9.2517663, 3.0360641, 1.8374749, 1.4128629, 1.2219882, 1.1252465};
  for (int i = 0; i < 6; i++) {
    susp_wall_values v;
    exact(ctx, cosh(al[i]) - 1.0, &v, NULL);
    const double e = rdiff(v.f[SUSP_WALL_FN], lam[i], 0.0);
    print_message("Brenner alpha %.1f: f_n %.9f table %.7f (%.1e relative)\n", al[i],
                  v.f[SUSP_WALL_FN], lam[i], e);
    assert_true(e < (al[i] == 2.0 ? 1e-5 : 2e-7));
  }
  susp_ctx_destroy(&ctx);
}

/* GCB (1967) Tables 1 and 2. Tolerances: F_x^t* and T_y^r* are printed to 4 decimals, the
 * others to 5 significant digits. GCB's own tables disagree by more than half a unit: at
 * alpha = 3 their T_y^t* = 8.7744e-6 and F_x^r* = 1.1699e-5 must satisfy F = (4/3) T (their
 * sec. 3.2) but give 8.7744e-6 vs 8.77425e-6; at alpha = 0.5 their F_x^t* = 2.1514 against
 * O'Neill's 2.1515 for the same quantity. So: 1.5 units of the last printed digit
 * (1.5e-4 absolute; 1.5e-4 relative for the mantissa-exponent columns). */
static void test_gcb_tables(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  enum { NR = 8 };
  const double al[NR] = {3.0, 2.0, 1.5, 1.0, 0.5, 0.3, 0.1, 0.08};
  const double ha[NR] = {10.0677, 3.7622, 2.3524, 1.5431, 1.1276, 1.0453, 1.005004, 1.003202};
  const double ft[NR] = {1.0591, 1.1738, 1.3079, 1.5675, 2.1514, 2.6475, 3.7863, 4.0223};
  const double tt[NR] = {8.7744e-6, 4.2160e-4, 2.6423e-3, 1.4649e-2,
                         7.3718e-2, 1.4552e-1, 3.4187e-1, 3.8494e-1};
  const double fr[NR] = {1.1699e-5, 5.6214e-4, 3.5231e-3, 1.9532e-2,
                         9.8291e-2, 1.9403e-1, 4.5582e-1, 5.1326e-1};
  const double tr[NR] = {1.0003, 1.0059, 1.0250, 1.0998, 1.3877, 1.6996, 2.5056, 2.6793};
  double worst[4] = {0, 0, 0, 0};
  for (int i = 0; i < NR; i++) {
    susp_wall_values v;
    susp_wall_exact_info info;
    exact(ctx, cosh(al[i]) - 1.0, &v, &info);
    assert_close(cosh(al[i]), ha[i], 5e-5);
    const double e[4] = {fabs(v.f[SUSP_WALL_FTT] - ft[i]), rdiff(v.f[SUSP_WALL_FRT], tt[i], 0.0),
                         rdiff(4.0 / 3.0 * v.f[SUSP_WALL_FRT], fr[i], 0.0),
                         fabs(v.f[SUSP_WALL_FRR] - tr[i])};
    print_message("GCB alpha %.2f: f_tt %.6f (%.4f) f_rt %.6e (%.4e) 4/3 f_rt %.6e (%.4e) "
                  "f_rr %.6f (%.4f); N = %d\n",
                  al[i], v.f[SUSP_WALL_FTT], ft[i], v.f[SUSP_WALL_FRT], tt[i],
                  4.0 / 3.0 * v.f[SUSP_WALL_FRT], fr[i], v.f[SUSP_WALL_FRR], tr[i], info.nterms);
    for (int k = 0; k < 4; k++) {
      worst[k] = fmax(worst[k], e[k]);
      assert_true(e[k] <= 1.5e-4);
    }
  }
  print_message("GCB worst: f_tt %.1e abs, T_y^t* %.1e rel, F_x^r* %.1e rel, f_rr %.1e abs\n",
                worst[0], worst[1], worst[2], worst[3]);
  susp_ctx_destroy(&ctx);
}

/* O'Neill (1964) sec. 9 table, the rows beyond GCB's (alpha = 0.06 .. 0.02). O'Neill solved
 * the same recurrence by successive approximation; at alpha = 0.08, where GCB also tabulate,
 * his G* = 0.38496 is 2 units off GCB's 0.38494 (ours 0.384943), so his small-alpha digits
 * carry a truncation error of a few units: tolerance 1e-4 relative (measured worst 7e-5). */
static void test_oneill_table(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double al[4] = {0.06, 0.04, 0.03, 0.02};
  const double fs[4] = {4.3275, 4.7587, 5.0651, 5.4973};
  const double gs[4] = {0.44116, 0.52120, 0.57834, 0.65912};
  for (int i = 0; i < 4; i++) {
    susp_wall_values v;
    exact(ctx, cosh(al[i]) - 1.0, &v, NULL);
    const double e1 = rdiff(v.f[SUSP_WALL_FTT], fs[i], 0.0),
                 e2 = rdiff(v.f[SUSP_WALL_FRT], gs[i], 0.0);
    print_message("O'Neill alpha %.2f: F* %.6f (%.4f, %.1e) G* %.6f (%.5f, %.1e)\n", al[i],
                  v.f[SUSP_WALL_FTT], fs[i], e1, v.f[SUSP_WALL_FRT], gs[i], e2);
    assert_true(e1 < 1e-4);
    assert_true(e2 < 1e-4);
  }
  susp_ctx_destroy(&ctx);
}

/* The rotating sphere's force equals the translating sphere's torque (reciprocal theorem):
 * two different right-hand sides of the recurrence and two different force/torque formulas.
 * Also Dean & O'Neill's published A_1 at alpha = 1 (-0.71814) is twice ours: the factor of
 * GCB's correction. */
static void test_reciprocity(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  double worst = 0.0;
  for (double d = 1e-5; d < 20.0; d *= 3.0) {
    susp_wall_values v;
    susp_wall_exact_info info;
    exact(ctx, d, &v, &info);
    worst = fmax(worst, rdiff(info.f_tr, v.f[SUSP_WALL_FRT], 0.0));
  }
  print_message("reciprocity f_tr vs f_rt, delta 1e-5 .. 20: worst relative %.1e\n", worst);
  assert_true(worst < 1e-11);
  susp_wall_values v;
  susp_wall_exact_info info;
  exact(ctx, cosh(1.0) - 1.0, &v, &info);
  print_message("rotation A_1 at alpha = 1: %.6f (Dean & O'Neill 1963: -0.71814)\n", info.a1_rot);
  assert_close(2.0 * info.a1_rot, -0.71814, 1e-5);
  susp_ctx_destroy(&ctx);
}

/* Default truncation N = 40/alpha + 40 against 2N: every function to 1e-12 relative. */
static void test_series_convergence(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double ds[6] = {1e-5, 1e-3, 1e-1, 1.0, 10.0, 100.0};
  double worst = 0.0;
  for (int i = 0; i < 6; i++) {
    susp_wall_values v1, v2, vh;
    susp_wall_exact_info info;
    exact(ctx, ds[i], &v1, &info);
    assert_int_equal(susp_wall_exact(ctx, ds[i], 2 * info.nterms, &v2, NULL), 0);
    assert_int_equal(susp_wall_exact(ctx, ds[i], info.nterms / 4, &vh, NULL), 0);
    double e = 0.0, eh = 0.0;
    for (int k = 0; k < SUSP_WALL_NFUNC; k++) {
      e = fmax(e, rdiff(v1.f[k], v2.f[k], 1e-3));
      eh = fmax(eh, rdiff(vh.f[k], v2.f[k], 1e-3));
    }
    print_message("delta %.0e: N = %d vs 2N %.1e, N/4 vs 2N %.1e\n", ds[i], info.nterms, e, eh);
    worst = fmax(worst, e);
  }
  assert_true(worst < 1e-12);
  susp_ctx_destroy(&ctx);
}

/* Near-wall forms (susp_wall_asymptotic: published singular parts, constants from the
 * series). The remainder is O(delta ln(1/delta)) (f_nr: O(delta)); asserted
 * |exact - form| <= 2e-6 + 2 delta ln(1/delta) (f_nr: 2 delta) at delta = 1e-3 .. 1e-7 (f_n:
 * to 1e-6; below, Brenner's sum loses digits: 4 sinh^2 - (2n+1)^2 sinh^2 alpha cancels to
 * (n alpha)^2 even in long double). Published constants: Cox & Brenner's 0.971264 within
 * 3e-5 of the series' limit; GCB's 0.9588 and -0.1895 (eq. 2.65) equal the series' regular
 * parts at their matching point delta = 0.003202 (alpha = 0.08) to their 4 decimals
 * (5e-5), and differ from the limit by 4.5e-3 and 3.5e-3. */
static void test_near_wall_forms(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  for (double d = 1e-3; d > 0.9e-7; d /= 10.0) {
    susp_wall_values v, as;
    exact(ctx, d, &v, NULL);
    susp_wall_asymptotic(d, &as);
    for (int k = 0; k < SUSP_WALL_NFUNC; k++) {
      if (k == SUSP_WALL_FN && d < 0.9e-6) continue;
      const double e = v.f[k] - as.f[k];
      const double bound = k == SUSP_WALL_FNR ? 2.0 * d : 2e-6 + 2.0 * d * log(1.0 / d);
      print_message("delta %.0e %-4s exact %.9f form %.9f diff %+.2e (/ delta ln(1/delta) "
                    "%+.3f)\n",
                    d, susp_wall_func_name(k), v.f[k], as.f[k], e, e / (d * log(1.0 / d)));
      assert_true(fabs(e) <= bound);
    }
  }
  susp_wall_values v, sg;
  const double dm = cosh(0.08) - 1.0; /* GCB's matching point */
  exact(ctx, dm, &v, NULL);
  susp_wall_singular(dm, &sg);
  const double rtt = v.f[SUSP_WALL_FTT] - sg.f[SUSP_WALL_FTT];
  const double rrt = v.f[SUSP_WALL_FRT] - sg.f[SUSP_WALL_FRT];
  print_message("GCB constants 0.9588, -0.1895; series regular parts at delta = %.6f: %.6f, "
                "%.6f; limits %.6f, %.6f; Cox & Brenner 0.971264 vs limit %.6f\n",
                dm, rtt, rrt, SUSP_WALL_C_TT, SUSP_WALL_C_RT, SUSP_WALL_C_N);
  assert_close(rtt, 0.9588, 5e-5);
  assert_close(rrt, -0.1895, 5e-5);
  assert_close(SUSP_WALL_C_N, 0.971264, 3e-5);
  susp_ctx_destroy(&ctx);
}

/* Far field, s = a/h = 1/(1 + delta): |exact - reflection series| <= 2 s^p with p the first
 * omitted order (f_n: 4, f_tt: 6, f_rt: 5, f_rr: 5, f_nr: 6). */
static void test_far_field(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const int p[SUSP_WALL_NFUNC] = {4, 6, 5, 5, 6};
  const double ds[4] = {4.0, 9.0, 19.0, 49.0};
  for (int i = 0; i < 4; i++) {
    const double s = 1.0 / (1.0 + ds[i]);
    susp_wall_values v, fv;
    exact(ctx, ds[i], &v, NULL);
    susp_wall_far(ds[i], &fv);
    for (int k = 0; k < SUSP_WALL_NFUNC; k++) {
      const double e = v.f[k] - fv.f[k];
      print_message("h/a %.0f %-4s exact %.9f far %.9f diff %+.2e (/ s^%d %+.3f)\n", 1.0 + ds[i],
                    susp_wall_func_name(k), v.f[k], fv.f[k], e, p[k], e / pow(s, p[k]));
      assert_true(fabs(e) <= 2.0 * pow(s, p[k]));
    }
  }
  susp_ctx_destroy(&ctx);
}

/* Interpolation error of the default table at the midpoints between nodes over the whole
 * range, relative to max(|f|, 1) (f_rt ~ 1e-5 at delta = 10: absolute there). Bound 1e-7
 * (4-point Lagrange, du = ln(1e6)/240 = 0.058: measured in the doc). */
static void test_table_interpolation(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_wall_table *t = NULL;
  assert_int_equal(susp_wall_table_create(ctx, 0, &t), 0);
  const int n = susp_wall_table_nodes(t);
  const double u0 = log(SUSP_WALL_TABLE_DMIN), du = (log(SUSP_WALL_TABLE_DMAX) - u0) / (n - 1);
  double worst[SUSP_WALL_NFUNC] = {0};
  for (int i = 0; i + 1 < n; i++) {
    const double d = exp(u0 + (i + 0.5) * du);
    susp_wall_values v, e;
    assert_int_equal(susp_wall_table_lookup(ctx, t, d, &v), 0);
    exact(ctx, d, &e, NULL);
    for (int k = 0; k < SUSP_WALL_NFUNC; k++)
      worst[k] = fmax(worst[k], rdiff(v.f[k], e.f[k], 1.0));
  }
  /* below the table: singular part + first node's regular part against the series */
  susp_wall_values v, e;
  assert_int_equal(susp_wall_table_lookup(ctx, t, 1e-6, &v), 0);
  exact(ctx, 1e-6, &e, NULL);
  double below = 0.0;
  for (int k = 0; k < SUSP_WALL_NFUNC; k++)
    below = fmax(below, fabs(v.f[k] - e.f[k]));
  print_message("table (%d nodes) midpoint error: f_n %.1e f_tt %.1e f_rt %.1e f_rr %.1e f_nr "
                "%.1e; at delta = 1e-6 (below the table) %.1e abs\n",
                n, worst[0], worst[1], worst[2], worst[3], worst[4], below);
  for (int k = 0; k < SUSP_WALL_NFUNC; k++)
    assert_true(worst[k] < 1e-7);
  /* the held regular part differs from the truth by its O(delta ln delta) change: < 1e-3 */
  assert_true(below < 1e-3);
  susp_wall_table_destroy(&t);
  susp_ctx_destroy(&ctx);
}

/* Over every table node: the parallel translation-rotation block, scaled to
 * [[f_tt, (2/sqrt3) f_rt], [(2/sqrt3) f_rt, f_rr]] (diag(6 pi a, 8 pi a^3)^-1/2 R ...), is
 * positive definite; the full 6 x 6 susp_wall_matrix is symmetric with positive eigenvalues;
 * for n = -e_y it is the reflection Q R(e_y) Q, Q = diag(1, -1, 1, -1, 1, -1); a torque-free
 * sphere translating parallel to the wall rotates in the rolling sense. */
static void test_resistance_pd(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_wall_table *t = NULL;
  assert_int_equal(susp_wall_table_create(ctx, 0, &t), 0);
  const int n = susp_wall_table_nodes(t);
  const double u0 = log(SUSP_WALL_TABLE_DMIN), du = (log(SUSP_WALL_TABLE_DMAX) - u0) / (n - 1);
  const double a = 0.7, ny[3] = {0, 1, 0}, nm[3] = {0, -1, 0}, q[6] = {1, -1, 1, -1, 1, -1};
  double minratio = INFINITY, mineig = INFINITY;
  for (int i = 0; i < n; i++) {
    const double d = exp(u0 + i * du);
    susp_wall_values v;
    assert_int_equal(susp_wall_table_lookup(ctx, t, d, &v), 0);
    const double c = 2.0 / sqrt(3.0) * v.f[SUSP_WALL_FRT];
    const double det = v.f[SUSP_WALL_FTT] * v.f[SUSP_WALL_FRR] - c * c;
    assert_true(v.f[SUSP_WALL_FTT] > 0.0 && v.f[SUSP_WALL_FRR] > 0.0 && det > 0.0);
    minratio = fmin(minratio, det / (v.f[SUSP_WALL_FTT] * v.f[SUSP_WALL_FRR]));
    double r[36], rm[36], w[6], s[36];
    susp_wall_matrix(&v, a, ny, r);
    susp_wall_matrix(&v, a, nm, rm);
    for (int p = 0; p < 6; p++)
      for (int k = 0; k < 6; k++) {
        assert_true(r[6 * p + k] == r[6 * k + p]);
        assert_close(rm[6 * p + k], q[p] * q[k] * r[6 * p + k], 1e-12 * fabs(r[6 * p + p]));
        /* scale by the unbounded diagonal: D r D */
        const double dp = p < 3 ? 6 * M_PI * a : 8 * M_PI * a * a * a;
        const double dk = k < 3 ? 6 * M_PI * a : 8 * M_PI * a * a * a;
        s[6 * p + k] = r[6 * p + k] / sqrt(dp * dk);
      }
    assert_int_equal(LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', 6, s, 6, w), 0);
    mineig = fmin(mineig, w[0]);
    /* torque-free, U = e_z: Omega = (f_rt / (a f_rr)) n x U = + e_x * ... (rolling) */
    const double om = -r[6 * 3 + 2] / r[6 * 3 + 3];
    assert_true(om > 0.0);
  }
  print_message("over %d nodes: min det/(f_tt f_rr) = %.4f, min eigenvalue of D R D = %.4f\n", n,
                minratio, mineig);
  assert_true(mineig > 0.0);
  susp_wall_table_destroy(&t);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_brenner_table),      cmocka_unit_test(test_gcb_tables),
      cmocka_unit_test(test_oneill_table),       cmocka_unit_test(test_reciprocity),
      cmocka_unit_test(test_series_convergence), cmocka_unit_test(test_near_wall_forms),
      cmocka_unit_test(test_far_field),          cmocka_unit_test(test_table_interpolation),
      cmocka_unit_test(test_resistance_pd),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
