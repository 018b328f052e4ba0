/* Sphere-wall lubrication correction for the FCM channel (fcm/lubrication/wall.h): a sphere
 * near a wall of the channel, FCM resistance (rigidity constraint imposed) plus the tapered
 * correction, against the exact single-wall resistance (Brenner 1961; O'Neill 1964; Dean &
 * O'Neill 1963 as corrected by Goldman, Cox & Brenner 1967; Jeffery 1915: the series of
 * fcm/lubrication/wall_exact.c, checked against their tables in test_lubric_sphere_wall.c).
 *
 * Set-up: channel 9a x 6a x 9a (x, y, z), a = 1, grid h = a/3 (27 x 33 x 27 points),
 * fixed-pressure-gradient mode (the backend's), envelope tolerance 1e-12 (default). FCM table:
 * 9 nodes on delta = 0 .. 0.8 (the seed's cut-off) at (x, z) = (3.1, 5.3). The test sphere
 * sits elsewhere, (x, z) = (6.37, 2.46), at gaps 1e-1, 1e-2, 1e-3 from the bottom wall and
 * 1e-2 from the top wall. The correction removes the FCM channel's own sphere-wall response
 * (far wall and periodic images included) at the sphere's gap and replaces it by the exact
 * single-wall one, so the expected difference is the FCM table's interpolation error in delta
 * and the FCM's dependence on the lateral position on the grid; both are measured here. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "susp_test.h"

#include "channel.h"
#include "wall.h"

typedef struct fixture {
  susp_ctx *ctx;
  fcm_channel *ch;
  susp_wall_table *ex;
  susp_wall_fcm *fcm;
} fixture;

static const double A = 1.0, DELTA_C = 0.8;
static const double XZ_TABLE[2] = {3.1, 5.3}, XZ_TEST[2] = {6.37, 2.46};

/* The fixture, built by the first test that needs it (11 x 9 channel solves). */
static fixture *get(void **state) {
  fixture *f = *state;
  if (f->fcm) return f;
  f->ctx = susp_test_ctx();
  const double L[3] = {9.0, 6.0, 9.0};
  const int n[3] = {27, 33, 27};
  susp_domain dom;
  assert_int_equal(susp_domain_init(f->ctx, SUSP_DOMAIN_CHANNEL, L, &dom), 0);
  assert_int_equal(fcm_channel_create(f->ctx, &f->ch), 0);
  assert_int_equal(fcm_channel_setup(f->ch, &dom, 1.0, n, 0), 0);
  assert_int_equal(susp_wall_table_create(f->ctx, 0, &f->ex), 0);
  assert_int_equal(susp_wall_fcm_create(f->ctx, f->ch, A, DELTA_C, 9, XZ_TABLE, 1, &f->fcm), 0);
  return f;
}

/* Register last: frees the fixture. */
static void test_cleanup(void **state) {
  fixture *f = *state;
  susp_wall_fcm_destroy(&f->fcm);
  susp_wall_table_destroy(&f->ex);
  fcm_channel_destroy(&f->ch);
  susp_ctx_destroy(&f->ctx);
}

/* inverse of a 6 x 6 (row-major) */
static void inv6(const double *r, double *m) {
  double a[36];
  lapack_int piv[6];
  memcpy(a, r, sizeof a);
  assert_int_equal(LAPACKE_dgetrf(LAPACK_ROW_MAJOR, 6, 6, a, 6, piv), 0);
  assert_int_equal(LAPACKE_dgetri(LAPACK_ROW_MAJOR, 6, a, 6, piv), 0);
  memcpy(m, a, sizeof a);
}

/* max_ij |m_ij - e_ij| / sqrt(e_ii e_jj): the error of a mobility (or resistance) relative
 * to its diagonal */
static double merr(const double *m, const double *e) {
  double w = 0.0;
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++)
      w = fmax(w, fabs(m[6 * i + j] - e[6 * i + j]) / sqrt(e[7 * i] * e[7 * j]));
  return w;
}

/* The table's interpolation error at the midpoints of the first and a middle interval:
 * lookup against a direct measurement at the table's own lateral position. */
static void test_fcm_table_interpolation(void **state) {
  fixture *f = get(state);
  const double ds[2] = {0.05, 0.45};
  for (int q = 0; q < 2; q++) {
    const double pos[3] = {XZ_TABLE[0], A * (1.0 + ds[q]), XZ_TABLE[1]};
    double rd[36], rl[36], md[36], ml[36];
    assert_int_equal(susp_wall_fcm_measure(f->ctx, f->ch, A, pos, 1, rd), 0);
    assert_int_equal(susp_wall_fcm_lookup(f->ctx, f->fcm, ds[q], rl), 0);
    inv6(rd, md);
    inv6(rl, ml);
    const double e = merr(ml, md);
    print_message("FCM table, delta %.2f: interpolated vs measured mobility %.1e\n", ds[q], e);
    /* 4-point Lagrange, d delta = 0.1 against the Gaussian scale sigma_M = 0.56a:
     * (0.1/0.56)^4 / 24 ~ 4e-5 times the derivative scale; asserted 1e-3 */
    assert_true(e < 1e-3);
  }
}

static void check_gap(fixture *f, const susp_wall_fcm *tab, int stresslets, double delta, int top,
                      double tol) {
  int n[3];
  double h[3];
  fcm_channel_sizes(f->ch, n, h);
  const double H = fcm_channel_nodes(f->ch)[n[1] - 1];
  const double y = top ? H - A * (1.0 + delta) : A * (1.0 + delta);
  const double pos[3] = {XZ_TEST[0], y, XZ_TEST[1]}, nrm[3] = {0.0, top ? -1.0 : 1.0, 0.0};
  double rf[36], rc[36], re[36], mf[36], mc[36], me[36];
  assert_int_equal(susp_wall_fcm_measure(f->ctx, f->ch, A, pos, stresslets, rf), 0);
  assert_int_equal(susp_wall_correction(f->ctx, f->ex, tab, y, rc), 0);
  susp_wall_values v;
  assert_int_equal(susp_wall_table_lookup(f->ctx, f->ex, delta, &v), 0);
  susp_wall_matrix(&v, A, nrm, re);
  for (int q = 0; q < 36; q++)
    rc[q] += rf[q];
  inv6(rf, mf);
  inv6(rc, mc);
  inv6(re, me);
  const double ec = merr(mc, me), eu = merr(mf, me), er = merr(rc, re);
  /* normal and parallel mobilities, 6 pi mu a V / F */
  print_message("%s wall%s, delta %.0e: normal mobility FCM %.6f corrected %.6f exact %.6f; "
                "parallel (z) FCM %.6f corrected %.6f exact %.6f; max error FCM %.2e, "
                "corrected %.2e (resistance %.2e)\n",
                top ? "top" : "bottom", stresslets ? "" : " (no stresslets)", delta,
                6 * M_PI * mf[7], 6 * M_PI * mc[7], 6 * M_PI * me[7], 6 * M_PI * mf[14],
                6 * M_PI * mc[14], 6 * M_PI * me[14], eu, ec, er);
  assert_true(ec < tol);
  assert_true(er < 1e-3);
}

/* Tolerances. Resistance: 1e-3 of each entry relative to its diagonal, the FCM table's
 * interpolation bound above (the exact part is interpolated to 1e-8, test_lubric_sphere_wall)
 * plus the FCM's lateral-position dependence on the h = a/3 grid (the envelope samples
 * differ between (3.1, 5.3) and (6.37, 2.46); at delta = 0.1, a table node, that alone is
 * measured 9e-8). Mobility: 1e-4 relative to its diagonal: the corrected resistance is the
 * exact one plus that FCM error, and at delta <= 0.1 the exact resistance is > 2x the FCM one
 * in every direction, which scales the FCM table error (<= 3.2e-4) down. */
static void test_bottom_wall(void **state) {
  fixture *f = get(state);
  check_gap(f, f->fcm, 1, 1e-1, 0, 1e-4);
  check_gap(f, f->fcm, 1, 1e-2, 0, 1e-4);
  check_gap(f, f->fcm, 1, 1e-3, 0, 1e-4);
}

/* Top wall: the table reflected (y -> H - y) and the exact part with n = -e_y. */
static void test_top_wall(void **state) {
  fixture *f = get(state);
  check_gap(f, f->fcm, 1, 1e-2, 1, 1e-4);
}

/* A backend without the stresslet effect: table and sphere without the rigidity constraint
 * (6 solves per node), same tolerance. */
static void test_no_stresslets(void **state) {
  fixture *f = get(state);
  susp_wall_fcm *t = NULL;
  assert_int_equal(susp_wall_fcm_create(f->ctx, f->ch, A, DELTA_C, 9, XZ_TABLE, 0, &t), 0);
  check_gap(f, t, 0, 1e-2, 0, 1e-4);
  susp_wall_fcm_destroy(&t);
}

/* Beyond the cut-off the correction vanishes; in the taper it is between 0 and the full one. */
static void test_taper(void **state) {
  fixture *f = get(state);
  double r[36], rt[36], rf[36];
  assert_int_equal(susp_wall_correction(f->ctx, f->ex, f->fcm, A * (1.0 + DELTA_C), r), 0);
  for (int q = 0; q < 36; q++)
    assert_true(r[q] == 0.0);
  assert_int_equal(susp_wall_correction(f->ctx, f->ex, f->fcm, A * (1.0 + 0.95 * DELTA_C), rt), 0);
  assert_int_equal(susp_wall_correction(f->ctx, f->ex, f->fcm, A * (1.0 + 0.9 * DELTA_C), rf), 0);
  /* taper(0.95 delta_c) = 1/2 (eq. 6.2.7 at t = 1/2) */
  print_message("correction R_yy at 0.9 delta_c %.5f, at 0.95 delta_c %.5f\n", rf[7], rt[7]);
  assert_true(fabs(rt[7]) < fabs(rf[7]));
  assert_int_equal(susp_wall_correction(f->ctx, f->ex, f->fcm, A, r), SUSP_ERR_OVERLAP);
  susp_error_clear(f->ctx);
}

int main(int argc, char **argv) {
  fixture fx = {0};
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_prestate(test_fcm_table_interpolation, &fx),
      cmocka_unit_test_prestate(test_bottom_wall, &fx),
      cmocka_unit_test_prestate(test_top_wall, &fx),
      cmocka_unit_test_prestate(test_no_stresslets, &fx),
      cmocka_unit_test_prestate(test_taper, &fx),
      cmocka_unit_test_prestate(test_cleanup, &fx),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
