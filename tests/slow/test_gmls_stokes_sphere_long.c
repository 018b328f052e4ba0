/* GMLS Stokes, one sphere at the centre of the closed box [-1/2, 1/2]^3 (label slow, several
 * minutes with the direct solver): the tables of docs/gmls_stokes.md.
 *  - Shear (seed §7.1.3.1): walls carry u = (0, 0, y), radius a = 0.25 (the seed's 1/2 would
 *    touch the walls), exact Omega_x = 1/2 by the cubic symmetry (METHOD.md §2); N = 12, 16,
 *    m = 2, 3, 4. Seed Table 7.1: |Omega_x - 0.5| = 6.8e-4 (N = 12), 3.2e-3 (24), 1.5e-4 (32).
 *    Asserted: m = 3 at N = 12 below the seed's 6.8e-4 at the same N.
 *  - Settling (seed §7.1.3.2): a = 0.25, F = (0, -6 pi mu a U0, 0), N = 8, 12, 16, m = 3; the
 *    wall-correction factor U0 / |V_y| and the momentum balance of the fluid (wall force vs the
 *    body force, equal for the exact solution) are printed, not asserted (not converged: see
 *    docs/gmls_stokes.md).
 * Every run asserts the free-body rows at the solver tolerance: |F_h + F|, |T_h + T| < 1e-9. */
#include "gmls_stokes_testing.h"

static void check_free(const tst_sphere_run *r, const gmls_body_input *in, double scale) {
  for (int c = 0; c < 3; c++) {
    assert_close(r->res.f[c], -in->f[c], 1e-9 * scale);
    assert_close(r->res.t[c], -in->t[c], 1e-9 * scale);
  }
}

static void test_shear(void **state) {
  (void)state;
  const double G[9] = {0, 0, 0, 0, 0, 0, 0, 1, 0}; /* u_z = y */
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  const int Ns[] = {12, 16};
  printf("shear: N, m, |Omega_x - 0.5|, |V|, points, unknowns, nonzeros, total time\n");
  for (int q = 0; q < 2; q++)
    for (int m = 2; m <= 4; m++) {
      tst_sphere_run r;
      tst_sphere(Ns[q], m, 0.25, G, 0, &in, &r);
      tst_print_run("shear", Ns[q], m, &r);
      const double err = fabs(r.res.w[0] - 0.5);
      const double v =
          sqrt(r.res.v[0] * r.res.v[0] + r.res.v[1] * r.res.v[1] + r.res.v[2] * r.res.v[2]);
      printf("| %d | %d | %.2e | %.1e | %d | %lld | %lld | %.1f s |\n", Ns[q], m, err, v,
             r.info.npoints, r.info.unknowns, r.info.nonzeros, r.info.time.total);
      check_free(&r, &in, 1.0);
      if (Ns[q] == 12 && m == 3) assert_true(err < 6.8e-4);
    }
}

static void test_settling(void **state) {
  (void)state;
  const double a = 0.25, F = 6.0 * M_PI * a;
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  in.f[1] = -F;
  const int Ns[] = {8, 12, 16};
  for (int q = 0; q < 3; q++) {
    tst_sphere_run r;
    tst_sphere(Ns[q], 3, a, NULL, 0, &in, &r);
    tst_print_run("settling", Ns[q], 3, &r);
    printf("| %d | 3 | %.4f | %.4f | %.4f | %d | %lld |\n", Ns[q], 1.0 / fabs(r.res.v[1]),
           r.res.f[1], r.info.wall_force[1], r.info.npoints, r.info.unknowns);
    check_free(&r, &in, F);
  }
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_shear),
      cmocka_unit_test(test_settling),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
