/* slow.test_gmls_geom_pipe_sphere_long: the wall-correction factor of a sphere on the axis of a
 * pipe (tests/support/gmls_pipe_sphere.h has the scene, the references and the zero-flux
 * superposition) over the table of a/R and N.
 *
 * The solves use the Stokes-singularity enrichment (gmls_stokes_opts.enrich = stokes,
 * gmls/enrich.c), which the case cases/gmls_pipe_sphere.ini also sets. Label slow: the table of K_h
 * against the references for lambda = 0.1 .. 0.5 at N = 12 and lambda = 0.1, 0.3, 0.4, 0.5 at N =
 * 16 points across the diameter (m = 3; about 9 minutes on the loaded 2-core machine;
 * SUSP_PIPE_ROWS="4 8" runs only the listed rows). Measured 2026-12-18 (K_h / K_HS - 1): N = 12:
 * -0.4, -0.4, +0.8, +1.8, +4.8 %; N = 16: -0.2, -0.1, +0.6, +3.4 % (unenriched, K_h / K was 0.28 ..
 * 0.45 on the rows measured then). Asserted: the free-body rows (force balance to 1e-8); the flux
 * fit of solve B against its exact value (Poiseuille, c_B = g R^2 / (4 mu) up to the sphere's
 * disturbance: 10 %); K_h within 2 % of Haberman & Sayre for lambda <= 0.4, and at lambda = 0.5
 * within 6 % (N = 12) and 4 % (N = 16), the bounds set after measuring; and at lambda = 0.4 and 0.5
 * a smaller error at N = 16 than at N = 12. The figures are in docs/gmls_domains.md. */
#include "gmls_pipe_sphere.h"

#include <stdlib.h>

/* 1 when row i is listed in the blank-separated list s. */
static int row_selected(const char *s, int i) {
  char *end = NULL;
  for (long v = strtol(s, &end, 10); end != s; v = strtol(s, &end, 10)) {
    if (v == i) return 1;
    s = end;
  }
  return 0;
}

static void test_pipe_sphere_table(void **state) {
  (void)state;
  enum { NROWS = 9 };
  const double ls[NROWS] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.1, 0.3, 0.4, 0.5};
  const int Ns[NROWS] = {12, 12, 12, 12, 12, 16, 16, 16, 16};
  const char *only = getenv("SUSP_PIPE_ROWS"); /* e.g. "3 6": run only these rows (studies) */
  print_message(
      "| a/R | N | a/h | fluid pts | surface pts | U_A | U_B | c_A | c_B | K_h | K Haberman-"
      "Sayre | K Bohlin | K_h / K_HS | F_wall,A / F0 | s |\n|---|---|---|---|---|---|---|---|---|"
      "---|---|---|---|---|---|\n");
  double err[NROWS];
  for (int i = 0; i < NROWS; i++) {
    err[i] = NAN;
    if (only && !row_selected(only, i)) continue;
    pipe_sphere_run r;
    pipe_sphere(Ns[i], 3, ls[i], GMLS_ENRICH_STOKES, &r);
    const double khs = k_haberman(ls[i]);
    err[i] = r.kh / khs - 1.0;
    print_message("| %.1f | %d | %.2f | %d | %d | %.4f | %.4f | %.4f | %.4f | %.3f | %.3f | %.3f "
                  "| %.3f | %.3f | %.0f |\n",
                  ls[i], Ns[i], ls[i] * 0.5 * Ns[i], r.nfluid, r.nsurf, r.ua, r.ub, r.ca, r.cb,
                  r.kh, khs, k_bohlin(ls[i]), r.kh / khs, r.wall_a, r.seconds);
    assert_true(r.balance < 1e-8);
    assert_true(fabs(r.cb / (0.25 * 0.25) - 1.0) < 0.1); /* g R^2 / (4 mu) = 1/16 */
    /* bounds set after measuring (2026-12-18, see the header): 2 % for lambda <= 0.4, and at
     * lambda = 0.5 (a sphere 0.5 a from the wall) 6 % at N = 12, 4 % at N = 16 */
    const double bound = ls[i] <= 0.4 + 1e-12 ? 0.02 : (Ns[i] == 12 ? 0.06 : 0.04);
    assert_true(fabs(err[i]) < bound);
  }
  /* the error shrinks from N = 12 to N = 16 where it is above the references' own spread
   * (lambda = 0.4: rows 3, 7; lambda = 0.5: rows 4, 8) */
  if (!only) {
    assert_true(fabs(err[7]) < fabs(err[3]));
    assert_true(fabs(err[8]) < fabs(err[4]));
  }
}

static const struct CMUnitTest tests[] = {cmocka_unit_test(test_pipe_sphere_table)};

SUSP_TEST_MAIN(tests)
