/* A full Jeffery orbit of a force- and torque-free prolate spheroid (r = a / b = 2, a = 0.24,
 * b = 0.12) at the centre of the triply periodic unit box in the shear u = (0, 0, y - 1/2)
 * (flow z, gradient y, vorticity x; tests/support/gmls_spheroid.h), enriched (gmls.enrich =
 * stokes_strain), N = 12, m = 2. At a fixed centre in Stokes flow the rotation rate depends
 * only on the orientation p = (0, cos phi, sin phi), so the orbit is the ODE dphi/dt =
 * Omega_x(phi): Omega_x is solved at K = 8 orientations phi_k = k pi / K (period pi: p and -p
 * are the same body), interpolated by the trigonometric polynomial of period pi through them,
 * and the orbit integrated by RK4 (scripts/study_jeffery_orbit does the same through `susp
 * mobility`; docs/accuracy_cost_gmls_geometry.md, "Full Jeffery orbit in the periodic box").
 * Reference (Jeffery, Proc. R. Soc. A 102 (1922) 161, unbounded fluid):
 *   Omega_x = (r^2 cos^2 phi + sin^2 phi) / (r^2 + 1),  tan phi = r tan(t / (r + 1/r)),
 *   period T = 2 pi (r + 1/r) = 15.708.
 * The box's correction is O(phi_v) (rotlet and stresslet lattices decay as 1/L^3), phi_v =
 * 4/3 pi a b^2 = 0.0145: the floor of the comparison. Asserted, with 2 % as the allowance for
 * the floor and the discretisation (as validation.test_gmls_geom_spheroid_jeffery: three times
 * its largest measured error, the floor included): every rate within 2 % of Jeffery's; the times
 * t(phi) = int_0^phi dphi / Omega_x of each quarter orbit (phi = pi/2, pi, 3 pi/2, 2 pi; the last
 * is the period) within 2 % of Jeffery's j T / 4 (integrals of rates that are within 2 %); and the
 * orientation over the orbit within 0.02 T Omega_max = 0.25 rad of Jeffery's (a 2 % error of the
 * time at the fastest rate r^2 / (r^2 + 1) = 0.8; the RK4 error on the interpolant is below
 * 1e-9, checked in the script against Jeffery's own rates). Measured (2026-12-18, N = 12): rates
 * -0.66 .. +1.63 %, period -0.41 %, orientation 0.051 rad. About 8 solves of 25-100 s. */
#include "gmls_spheroid.h"

enum { ORBIT_K = 8, ORBIT_STEPS = 2000 };

static double jeffery_rate(double r, double phi) {
  return (r * r * cos(phi) * cos(phi) + sin(phi) * sin(phi)) / (r * r + 1.0);
}

/* The continuous branch of tan phi = r tan(t / (r + 1/r)), phi(0) = 0. */
static double jeffery_phi(double r, double t) {
  const double s = t / (r + 1.0 / r), k = floor(s / M_PI + 0.5);
  return atan(r * tan(s - k * M_PI)) + k * M_PI;
}

/* The trigonometric interpolant of period pi through w[k] at phi_k = k pi / K (K even: the
 * Nyquist cosine halved): w(phi) = sum_j c_j cos(2 j phi) + s_j sin(2 j phi). */
static double orbit_rate(const double w[ORBIT_K], double phi) {
  double sum = 0.0;
  for (int j = 0; j <= ORBIT_K / 2; j++) {
    double c = 0.0, s = 0.0;
    for (int k = 0; k < ORBIT_K; k++) {
      const double x = 2.0 * j * k * M_PI / ORBIT_K;
      c += w[k] * cos(x);
      s += w[k] * sin(x);
    }
    const double wt = (j == 0 || j == ORBIT_K / 2) ? 1.0 / ORBIT_K : 2.0 / ORBIT_K;
    sum += wt * (c * cos(2.0 * j * phi) + s * sin(2.0 * j * phi));
  }
  return sum;
}

static void test_jeffery_orbit(void **state) {
  (void)state;
  const double a = 0.24, b = 0.12, r = a / b, G[9] = {0, 0, 0, 0, 0, 0, 0, 1, 0};
  double w[ORBIT_K], worst_rate = 0.0;
  for (int k = 0; k < ORBIT_K; k++) {
    const double phi = k * M_PI / ORBIT_K, p[3] = {0.0, cos(phi), sin(phi)};
    gmls_body_input in;
    memset(&in, 0, sizeof(in));
    spheroid_run run;
    spheroid_solve(12, 2, GMLS_ENRICH_STOKES_STRAIN, a, b, p, G, &in, &run);
    w[k] = run.res.w[0];
    const double e = w[k] / jeffery_rate(r, phi) - 1.0;
    worst_rate = fmax(worst_rate, fabs(e));
    printf("phi = %.4f: Omega_x = %.5f (Jeffery %.5f, %+.2f %%), %.1f s\n", phi, w[k],
           jeffery_rate(r, phi), 100.0 * e, run.info.time.total);
  }
  /* t(j pi / 2) = int_0^(j pi/2) dphi / Omega_x, j = 1 .. 4, the midpoint rule (spectral over a
   * whole period, second order on a quarter: 1024 points, below 1e-6); t(2 pi) is the period T */
  const int nq = 1024;
  const double TJ = 2.0 * M_PI * (r + 1.0 / r);
  double t = 0.0, worst_quarter = 0.0;
  for (int j = 1; j <= 4; j++) {
    for (int q = 0; q < nq; q++)
      t += 1.0 / orbit_rate(w, (j - 1 + (q + 0.5) / nq) * 0.5 * M_PI);
    const double tj = t * 0.5 * M_PI / nq, e = tj / (j * TJ / 4.0) - 1.0;
    worst_quarter = fmax(worst_quarter, fabs(e));
    printf("t(%d pi / 2) = %.4f (Jeffery %.4f: %+.2f %%)\n", j, tj, j * TJ / 4.0, 100.0 * e);
  }
  const double T = t * 0.5 * M_PI / nq;
  /* the orbit over one Jeffery period, RK4 */
  const double dt = TJ / ORBIT_STEPS;
  double phi = 0.0, worst_phi = 0.0;
  for (int n = 1; n <= ORBIT_STEPS; n++) {
    const double k1 = orbit_rate(w, phi), k2 = orbit_rate(w, phi + 0.5 * dt * k1),
                 k3 = orbit_rate(w, phi + 0.5 * dt * k2), k4 = orbit_rate(w, phi + dt * k3);
    phi += dt * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
    worst_phi = fmax(worst_phi, fabs(phi - jeffery_phi(r, n * dt)));
  }
  printf("period %.4f (Jeffery %.4f: %+.2f %%); largest |phi - phi_J| over the orbit %.4f rad; "
         "phi(T_J) = %.4f pi; largest rate error %.2f %%\n",
         T, TJ, 100.0 * (T / TJ - 1.0), worst_phi, phi / M_PI, 100.0 * worst_rate);
  assert_true(worst_rate < 0.02);
  assert_true(worst_quarter < 0.02);
  assert_true(worst_phi < 0.02 * TJ * r * r / (r * r + 1.0));
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_jeffery_orbit),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
