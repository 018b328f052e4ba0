/* Two-body grand resistance matrices assembled from the scalar functions (fcm/resistance.h,
 * susp_res_matrix): the assembly against the directly inverted FCM pair mobility, rotation
 * invariance, and positive definiteness of every exact and FCM matrix and the sign of the
 * correction (exact - FCM) on a sample of the table range (docs/resistance.md, "Positive
 * definiteness"; the full scan over the table nodes is tests/slow/test_resistance_pd_scan.c).
 * References: the FCM matrix is its own reference (rebuilt from its scalars it must equal the
 * inverse it was read from, to round-off); the exact resistance is positive definite
 * (dissipation, Kim & Karrila 1991 sec. 7.1). */
#include <math.h>
#include <stdio.h>

#include "resistance_test.h"
#include "resistance_pd_scan.h"
#include "susp_test.h"

enum { N = SUSP_RES_MAT_N };

/* the shared fixture (tests/support/resistance_test.h) with 200 terms */
static const fixture *get(void **state) {
  return res_fixture_get(state, 200);
}

/* Rebuild the FCM matrix from the scalars read out of it: every entry (including those the
 * tensor forms say are zero) to 1e-10 of sqrt(R_ii R_jj). */
static void test_assembly_fcm(void **state) {
  const fixture *f = get(state);
  const double ls[] = {1.0, 0.75, 0.5, 0.25, 2.0}, xis[] = {1e-3, 0.05, 0.4, 1.5, 4.0};
  const double d[3] = {0.0, 0.0, 1.0};
  double worst = 0.0;
  for (int il = 0; il < 5; il++)
    for (int ix = 0; ix < 5; ix++) {
      double r[N * N], b[N * N];
      susp_res_values v;
      assert_int_equal(susp_res_fcm_matrix(f->ctx, ls[il], xis[ix], r), 0);
      assert_int_equal(susp_res_fcm(f->ctx, ls[il], xis[ix], 1, &v), 0);
      susp_res_matrix(&v, 1.0, ls[il], d, b);
      for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) {
          double sc = sqrt(r[i * N + i] * r[j * N + j]);
          double e = fabs(b[i * N + j] - r[i * N + j]) / sc;
          worst = fmax(worst, e);
          if (e > 1e-10)
            fail_msg("lambda %g xi %g entry (%d, %d): assembled %.12g, inverted %.12g", ls[il],
                     xis[ix], i, j, b[i * N + j], r[i * N + j]);
        }
    }
  print_message("FCM matrix rebuilt from its scalars: max scaled difference %.2e\n", worst);
}

/* A rotated line of centres gives an orthogonally similar matrix (U, Omega rotate with Q, the
 * strain coefficients with its 5 x 5 representation): same eigenvalues of the unscaled matrix.
 * This exercises the G, H and M forms off the axis (the FCM read-out sees only d = e_z). */
static void test_assembly_rotation(void **state) {
  const fixture *f = get(state);
  susp_res_pair *p = NULL;
  assert_int_equal(susp_res_pair_create(f->ctx, f->tw, 0.5, &p), 0);
  susp_res_values v;
  assert_int_equal(susp_res_pair_series(f->ctx, p, 0.1, 0, &v), 0);
  const double dz[3] = {0.0, 0.0, 1.0}, dr[3] = {0.48, -0.6, 0.64};
  double r0[N * N], r1[N * N], w0[N], w1[N];
  susp_res_matrix(&v, 1.0, 0.5, dz, r0);
  susp_res_matrix(&v, 1.0, 0.5, dr, r1);
  double one[N * N] = {0};
  for (int i = 0; i < N; i++)
    one[i * N + i] = 1.0;
  assert_int_equal(susp_res_matrix_eig(f->ctx, r0, one, w0, NULL), 0);
  assert_int_equal(susp_res_matrix_eig(f->ctx, r1, one, w1, NULL), 0);
  for (int i = 0; i < N; i++)
    assert_close(w1[i], w0[i], 1e-11 * w0[N - 1]);
  susp_res_pair_destroy(&p);
}

/* Sampled scan (16 gaps per lambda over the table range 1e-6..4). Exact and FCM matrices are
 * positive definite; where the correction is not positive semi-definite the scan reports it
 * (docs/resistance.md lists the findings of the full scan). */
static void test_pd_sample(void **state) {
  const fixture *f = get(state);
  const double ls[] = {1.0, 0.75, 0.5, 0.25};
  for (int il = 0; il < 4; il++) {
    res_pd_report rep;
    assert_int_equal(res_pd_scan(f->ctx, f->tw, ls[il], 16, &rep), 0);
    res_pd_print(&rep);
    assert_true(rep.min_exact > 0.0);
    assert_true(rep.min_fcm > 0.0);
    /* the correction's negative eigenvalues stay within what the documented findings say */
    assert_true(rep.min_corr > RES_PD_CORR_FLOOR);
  }
}

int main(int argc, char **argv) {
  fixture fx = {0};
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_prestate(test_assembly_fcm, &fx),
      cmocka_unit_test_prestate(test_assembly_rotation, &fx),
      cmocka_unit_test_prestate(test_pd_sample, &fx),
      cmocka_unit_test_prestate(test_cleanup, &fx),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof tests / sizeof tests[0]);
}
