/* Background flows and schedules (common/flow.h). References: exact profiles; seed §4.2
 * (gamma_0 = gammadot T / 2 for the square wave); the schedule's own closed form. */
#include <math.h>

#include "flow.h"
#include "susp_test.h"

static susp_domain channel(double H) {
  susp_domain d;
  const double L[3] = {10, H, 12};
  if (susp_domain_init(NULL, SUSP_DOMAIN_CHANNEL, L, &d)) fail();
  return d;
}

static susp_flow square_wave(double T, double delta, int normalise) {
  susp_flow f = {0};
  f.kind = SUSP_FLOW_COUETTE;
  f.viscosity = 1.0;
  f.shear_rate = 1.0;
  f.schedule = SUSP_SCHEDULE_SQUARE;
  f.period = T;
  f.smoothing = delta;
  f.normalise_strain = normalise;
  return f;
}

/* The smoothed square wave is continuous: no jump larger than the slope bound times the
 * sampling step anywhere, including at the reversals and the start. */
static void test_square_wave_continuous(void **state) {
  (void)state;
  const susp_flow f = square_wave(10.0, 2.0, 1);
  const double h = 1e-6, slope_bound = M_PI / 2.0 * 1.2; /* |s'| <= norm * pi / Delta */
  double max_jump = 0.0;
  for (double t = 0.0; t < 30.0; t += 0.001) {
    const double a = susp_flow_schedule(&f, t), b = susp_flow_schedule(&f, t + h);
    max_jump = fmax(max_jump, fabs(b - a));
  }
  if (max_jump > slope_bound * h) fail_msg("jump %g over %g", max_jump, h);
  /* exactly at the reversal the value is zero and the plateau is the normalised peak */
  assert_close(susp_flow_schedule(&f, 5.0), 0.0, 1e-15);
  const double peak = 5.0 / (5.0 - 2.0 * (1.0 - 2.0 / M_PI));
  assert_close(susp_flow_schedule(&f, 2.5), peak, 1e-14);
  assert_close(susp_flow_schedule(&f, 7.5), -peak, 1e-14);
}

/* Strain accumulated over any half period equals the nominal amplitude gammadot T/2 (seed §4.2)
 * when normalise_strain is on; check the closed-form integral against a fine quadrature too. */
static void test_square_wave_half_period_strain(void **state) {
  (void)state;
  const double T = 10.0;
  const susp_flow f = square_wave(T, 2.0, 1);
  for (int k = 0; k < 4; k++) {
    const double t0 = k * T / 2, t1 = (k + 1) * T / 2;
    const double strain = susp_flow_schedule_integral(&f, t1) - susp_flow_schedule_integral(&f, t0);
    assert_close(fabs(strain), 1.0 * T / 2, 1e-12);
    /* independent check: composite Simpson on s(t) */
    const int n = 20000;
    double sum = 0.0;
    for (int i = 0; i <= n; i++) {
      const double t = t0 + (t1 - t0) * i / n;
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      sum += w * susp_flow_schedule(&f, t);
    }
    sum *= (t1 - t0) / (3.0 * n);
    assert_close(sum, strain, 1e-9);
  }
  /* without normalisation the plateau is the nominal rate and the strain is smaller */
  const susp_flow g = square_wave(T, 2.0, 0);
  assert_close(susp_flow_schedule(&g, 2.5), 1.0, 1e-15);
  assert_close(susp_flow_schedule_integral(&g, T / 2), T / 2 - 2.0 * (1 - 2 / M_PI), 1e-12);
}

static void test_sine_schedule(void **state) {
  (void)state;
  susp_flow f = square_wave(8.0, 0.0, 1);
  f.schedule = SUSP_SCHEDULE_SINE;
  assert_close(susp_flow_schedule_integral(&f, 4.0), 4.0, 1e-12); /* normalised: gamma T/2 */
  f.normalise_strain = 0;
  assert_close(susp_flow_schedule_integral(&f, 4.0), 8.0 / M_PI, 1e-12);
}

/* Couette and Poiseuille profiles (exact): u_z = gamma (y - H/2), u_z = G/(2 mu) y (H - y). */
static void test_profiles(void **state) {
  (void)state;
  const susp_domain d = channel(24.0);
  susp_flow c = {0};
  c.kind = SUSP_FLOW_COUETTE;
  c.viscosity = 2.0;
  c.shear_rate = 0.5;
  double x[3] = {1, 6, 3}, u[3], g[9], lo, hi;
  susp_flow_velocity(&c, &d, 0.0, x, u);
  assert_close(u[2], 0.5 * (6 - 12), 1e-15);
  assert_close(u[0], 0.0, 0.0);
  susp_flow_wall_speeds(&c, &d, 0.0, &lo, &hi);
  assert_close(lo, -6.0, 1e-15);
  assert_close(hi, 6.0, 1e-15);
  susp_flow p = {0};
  p.kind = SUSP_FLOW_POISEUILLE;
  p.viscosity = 2.0;
  p.pressure_gradient = 0.08;
  susp_flow_velocity(&p, &d, 0.0, x, u);
  assert_close(u[2], 0.08 / 4.0 * 6 * 18, 1e-14);
  susp_flow_gradient(&p, &d, 0.0, x, g);
  assert_close(g[7], 0.08 / 4.0 * (24 - 12), 1e-14);
  susp_flow_wall_speeds(&p, &d, 0.0, &lo, &hi);
  assert_close(lo, 0.0, 0.0);
  assert_close(hi, 0.0, 1e-15);
}

static void test_flow_check(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_domain box;
  const double L[3] = {10, 10, 10};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &box), 0);
  susp_flow c = square_wave(10.0, 2.0, 1);
  assert_int_equal(susp_flow_check(ctx, &c, &box), SUSP_ERR_INPUT); /* Couette needs walls */
  const susp_domain ch = channel(10.0);
  assert_int_equal(susp_flow_check(ctx, &c, &ch), 0);
  c.smoothing = 6.0; /* more than half a period */
  assert_int_equal(susp_flow_check(ctx, &c, &ch), SUSP_ERR_INPUT);
  susp_ctx_destroy(&ctx);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_square_wave_continuous),
    cmocka_unit_test(test_square_wave_half_period_strain), cmocka_unit_test(test_sine_schedule),
    cmocka_unit_test(test_profiles), cmocka_unit_test(test_flow_check)};
SUSP_TEST_MAIN(tests)
