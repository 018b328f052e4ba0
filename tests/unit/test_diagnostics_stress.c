/* Particle stress (susp_diag_particle_stress, seed eqs. 2.1.19-2.1.21) and the relative
 * viscosity (seed eq. 2.2.5) on configurations computed by hand. */
#include "susp_test.h"

#include <math.h>
#include <string.h>

#include "contact.h"
#include "diagnostics.h"

/* Two stresslets in a 2 x 3 x 4 box (V = 24) with a given contact stress:
 *   S_1 = (S11, S12, S13, S22, S23) = (1, 2, 0, -3, 6)  -> S33 = 2,
 *   S_2 = (-1, 4, 3, 1, 0)                              -> S33 = 0,
 * sum: [[0, 6, 3], [6, -2, 6], [3, 6, 2]], over V: [[0, .25, .125], [.25, -1/12, .25],
 * [.125, .25, 1/12]] (hydro, traceless). The lubrication part given as S_2 alone. Contact
 * stress diag(-3, -3, -6) + 1 in xy/yx: Pi = 4. mu_r in u_z = 2 y with mu = 0.5:
 * 1 + sigma_yz / (mu gamma) = 1 + 0.25 / 1 = 1.25. */
static void test_stress_by_hand(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, (double[]){2, 3, 4}, &dom), 0);
  const double S[10] = {1, 2, 0, -3, 6, -1, 4, 3, 1, 0};
  const double SL[10] = {0, 0, 0, 0, 0, -1, 4, 3, 1, 0}; /* lubrication part: S_2 alone */
  const double C[9] = {-3, 1, 0, 1, -3, 0, 0, 0, -6};
  susp_diag_stress ds;
  assert_int_equal(susp_diag_particle_stress(ctx, &dom, 2, S, SL, C, &ds), 0);
  const double hydro[9] = {0, 0.25, 0.125, 0.25, -2.0 / 24, 0.25, 0.125, 0.25, 2.0 / 24};
  const double lub[9] = {-1.0 / 24, 4.0 / 24, 3.0 / 24, 4.0 / 24, 1.0 / 24, 0, 3.0 / 24, 0, 0};
  for (int q = 0; q < 9; q++) {
    assert_true(fabs(ds.hydro[q] - hydro[q]) < 1e-15);
    assert_true(fabs(ds.lubrication[q] - lub[q]) < 1e-15);
    assert_true(ds.contact[q] == C[q]);
    assert_true(fabs(ds.total[q] - hydro[q] - C[q]) < 1e-15);
  }
  assert_true(fabs(ds.pressure - 4.0) < 1e-14);
  assert_true(fabs(susp_diag_relative_viscosity(&ds, 0.5, 2.0) - 1.25) < 1e-14);
  assert_true(isnan(susp_diag_relative_viscosity(&ds, 0.5, 0.0)));
  /* no stresslets, no contact: all zero */
  assert_int_equal(susp_diag_particle_stress(ctx, &dom, 2, NULL, NULL, NULL, &ds), 0);
  for (int q = 0; q < 9; q++)
    assert_true(ds.total[q] == 0.0 && ds.hydro[q] == 0.0);
  susp_ctx_destroy(&ctx);
}

/* Dilute limit by hand: N rigid spheres in strain, each S = (20/3) pi mu a^3 E (Batchelor 1970),
 * give sigma^p_yz = (5/2) phi mu gamma and mu_r = 1 + (5/2) phi (Einstein 1906) exactly. */
static void test_einstein_by_hand(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, (double[]){10, 10, 10}, &dom), 0);
  enum { N = 7 };
  const double a = 0.8, mu = 1.3, gamma = 0.7; /* u_z = gamma y: E_yz = gamma / 2 */
  double S[5 * N];
  memset(S, 0, sizeof S);
  for (int i = 0; i < N; i++)
    S[5 * i + 4] = 20.0 / 3.0 * M_PI * mu * a * a * a * 0.5 * gamma;
  susp_diag_stress ds;
  assert_int_equal(susp_diag_particle_stress(ctx, &dom, N, S, NULL, NULL, &ds), 0);
  const double phi = N * 4.0 / 3.0 * M_PI * a * a * a / 1000.0;
  assert_true(fabs(susp_diag_relative_viscosity(&ds, mu, gamma) - (1.0 + 2.5 * phi)) < 1e-14);
  susp_ctx_destroy(&ctx);
}

/* The contact part from the contact module: two spheres a = 1, rho = 1.1, along x at r = 2.1
 * with the seed's contact force (contact.h); whatever its magnitude F, the pair dipole is
 * sigma^C_xx = -(1/V) r F (repulsive, F along r), the other components 0, Pi = r F / (3 V). */
static void test_contact_dipole(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, (double[]){8, 8, 8}, &dom), 0);
  susp_particles *p = NULL;
  assert_int_equal(susp_particles_create(ctx, 2, &p), 0);
  const double x[6] = {3.0, 4.0, 4.0, 5.1, 4.0, 4.0};
  memcpy(p->pos, x, sizeof x);
  for (int i = 0; i < 2; i++) {
    p->radius[i] = 1.0;
    p->rho[i] = 1.1;
  }
  susp_contact_params cp;
  assert_int_equal(susp_contact_params_default(ctx, &cp), 0);
  susp_contact *c = NULL;
  assert_int_equal(susp_contact_create(ctx, &dom, &cp, &c), 0);
  double f[6];
  susp_contact_stats cs;
  assert_int_equal(susp_contact_compute(c, p, f, &cs), 0);
  const double F = f[3]; /* force on sphere 2, along +x */
  assert_true(F > 0.0);
  susp_diag_stress ds;
  assert_int_equal(susp_diag_particle_stress(ctx, &dom, 2, NULL, NULL, cs.stress, &ds), 0);
  const double V = 512.0;
  for (int q = 0; q < 9; q++)
    assert_true(fabs(ds.total[q] - (q == 0 ? -2.1 * F / V : 0.0)) < 1e-15 * (1.0 + F));
  assert_true(fabs(ds.pressure - 2.1 * F / (3.0 * V)) < 1e-15 * (1.0 + F));
  susp_contact_destroy(&c);
  susp_particles_destroy(&p);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_stress_by_hand),
                                     cmocka_unit_test(test_einstein_by_hand),
                                     cmocka_unit_test(test_contact_dipole)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
