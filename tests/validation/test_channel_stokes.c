/* Channel Stokes solver (fcm/channel.h) against exact solutions.
 * References (exact derivations):
 * - no forcing: Couette u_z = s(t) gamma (y - H/2), Poiseuille u_z = s(t) G / (2 mu) y (H - y)
 *   (docs/conventions.md, common/flow.h), flow rate Q = s(t) G H^3 / (12 mu);
 * - the manufactured solution of tests/support/channel_testing.h (smooth, non-polynomial in y):
 *   spectral convergence in N_y; divergence of the computed field to round-off. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "susp_test.h"

#include "channel_testing.h"

static fcm_channel *make_channel(susp_ctx *ctx, const double L[3], double mu, int nx, int ny,
                                 int nz) {
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, L, &dom), 0);
  fcm_channel *ch = NULL;
  assert_int_equal(fcm_channel_create(ctx, &ch), 0);
  const int n[3] = {nx, ny, nz};
  assert_int_equal(fcm_channel_setup(ch, &dom, mu, n, 0), 0);
  return ch;
}

/* Max over the local grid of |u - u_ref(y)| for a profile u_ref (z component) and
 * |u_x|, |u_y|. */
static double profile_error(fcm_channel *ch, const susp_flow *fl, const susp_domain *dom,
                            double t) {
  int n[3], nxl, x0;
  fcm_channel_sizes(ch, n, NULL);
  fcm_channel_slab(ch, &nxl, &x0);
  const double *g = fcm_channel_grid(ch);
  double err = 0.0;
  for (int i = 0; i < nxl; i++)
    for (int k = 0; k < n[2]; k++)
      for (int j = 0; j < n[1]; j++) {
        double x[3], u[3];
        chan_point(ch, i, j, k, x);
        susp_flow_velocity(fl, dom, t, x, u);
        const double *p = g + fcm_channel_index(ch, i, j, k);
        for (int c = 0; c < 3; c++)
          err = fmax(err, fabs(p[c] - u[c]));
      }
  return err;
}

static susp_flow make_flow(susp_flow_kind kind, susp_schedule_kind sched, double mu) {
  susp_flow f = {0};
  f.kind = kind;
  f.viscosity = mu;
  f.shear_rate = 0.7;
  f.pressure_gradient = 1.3;
  f.schedule = sched;
  f.period = 4.0;
  f.smoothing = 0.5;
  return f;
}

/* Steady Couette and Poiseuille with no body force: exact to round-off. */
static void test_couette_poiseuille(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double L[3] = {3.0, 2.5, 4.0}, mu = 0.9;
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, L, &dom), 0);
  fcm_channel *ch = make_channel(ctx, L, mu, 8, 17, 8);
  const susp_flow_kind kinds[2] = {SUSP_FLOW_COUETTE, SUSP_FLOW_POISEUILLE};
  for (int q = 0; q < 2; q++) {
    const susp_flow fl = make_flow(kinds[q], SUSP_SCHEDULE_STEADY, mu);
    fcm_channel_zero(ch);
    assert_int_equal(fcm_channel_solve(ch, &fl, 0.0), 0);
    const double err = profile_error(ch, &fl, &dom, 0.0);
    print_message("%s: max |u - exact| = %.3g\n", q ? "Poiseuille" : "Couette", err);
    assert_true(err < 1e-14);
  }
  fcm_channel_destroy(&ch);
  assert_null(ch);
  susp_ctx_destroy(&ctx);
}

/* Oscillating schedules (smoothed square wave, sine): the wall speed history (Couette) and
 * the flow rate history (Poiseuille, Clenshaw-Curtis quadrature of the computed profile) at
 * sampled times equal the imposed ones. */
static void test_oscillating_schedules(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double L[3] = {3.0, 2.5, 4.0}, mu = 0.9, H = L[1];
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, L, &dom), 0);
  fcm_channel *ch = make_channel(ctx, L, mu, 4, 9, 4);
  const susp_schedule_kind sch[2] = {SUSP_SCHEDULE_SQUARE, SUSP_SCHEDULE_SINE};
  int nxl, x0, n[3];
  fcm_channel_slab(ch, &nxl, &x0);
  fcm_channel_sizes(ch, n, NULL);
  const double *w = fcm_channel_weights(ch);
  for (int s = 0; s < 2; s++) {
    const susp_flow co = make_flow(SUSP_FLOW_COUETTE, sch[s], mu);
    const susp_flow po = make_flow(SUSP_FLOW_POISEUILLE, sch[s], mu);
    for (int it = 0; it <= 40; it++) {
      const double t = 0.1 * it + 0.013;
      fcm_channel_zero(ch);
      assert_int_equal(fcm_channel_solve(ch, &co, t), 0);
      assert_true(profile_error(ch, &co, &dom, t) < 1e-14);
      if (nxl > 0) {
        const double *g = fcm_channel_grid(ch);
        const double top = g[fcm_channel_index(ch, 0, n[1] - 1, 0) + 2];
        assert_close(top, susp_flow_schedule(&co, t) * co.shear_rate * H / 2.0, 1e-14);
      }
      fcm_channel_zero(ch);
      assert_int_equal(fcm_channel_solve(ch, &po, t), 0);
      assert_true(profile_error(ch, &po, &dom, t) < 1e-14);
      if (nxl > 0) {
        const double *g = fcm_channel_grid(ch);
        double Q = 0.0;
        for (int j = 0; j < n[1]; j++)
          Q += w[j] * g[fcm_channel_index(ch, 0, j, 0) + 2];
        const double Qref =
            susp_flow_schedule(&po, t) * po.pressure_gradient * H * H * H / (12 * mu);
        assert_close(Q, Qref, 1e-14);
      }
    }
  }
  fcm_channel_destroy(&ch);
  susp_ctx_destroy(&ctx);
}

/* Solve the manufactured case on an 8 x ny x 8 grid; max error relative to max |u|. */
static double mms_error(susp_ctx *ctx, int ny, double *umax_out) {
  const chan_mms m = chan_mms_default();
  fcm_channel *ch = make_channel(ctx, m.L, m.mu, 8, ny, 8);
  int n[3], nxl, x0;
  fcm_channel_sizes(ch, n, NULL);
  fcm_channel_slab(ch, &nxl, &x0);
  double *g = fcm_channel_grid(ch);
  for (int i = 0; i < nxl; i++)
    for (int k = 0; k < n[2]; k++)
      for (int j = 0; j < n[1]; j++) {
        double x[3], u[3], f[3];
        chan_point(ch, i, j, k, x);
        chan_mms_eval(&m, x, u, f);
        for (int c = 0; c < 3; c++)
          g[fcm_channel_index(ch, i, j, k) + c] = f[c];
      }
  assert_int_equal(fcm_channel_solve(ch, NULL, 0.0), 0);
  double err = 0.0, umax = 0.0;
  for (int i = 0; i < nxl; i++)
    for (int k = 0; k < n[2]; k++)
      for (int j = 0; j < n[1]; j++) {
        double x[3], u[3], f[3];
        chan_point(ch, i, j, k, x);
        chan_mms_eval(&m, x, u, f);
        for (int c = 0; c < 3; c++) {
          err = fmax(err, fabs(g[fcm_channel_index(ch, i, j, k) + c] - u[c]));
          umax = fmax(umax, fabs(u[c]));
        }
      }
  MPI_Allreduce(MPI_IN_PLACE, &err, 1, MPI_DOUBLE, MPI_MAX, susp_ctx_comm(ctx));
  MPI_Allreduce(MPI_IN_PLACE, &umax, 1, MPI_DOUBLE, MPI_MAX, susp_ctx_comm(ctx));
  fcm_channel_destroy(&ch);
  if (umax_out) *umax_out = umax;
  return err / umax;
}

/* Spectral convergence in N_y: every step of 4 points gains at least a factor 10 until
 * round-off (an algebraic rate p would give (N / (N + 4))^p, i.e. p > 25 at N = 25). */
static void test_manufactured_convergence(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const int nys[] = {9, 13, 17, 21, 25, 29, 33, 41};
  const int m = (int)(sizeof nys / sizeof nys[0]);
  double e[8];
  for (int i = 0; i < m; i++) {
    e[i] = mms_error(ctx, nys[i], NULL);
    print_message("N_y = %2d: max |u - u_exact| / max |u| = %.3e\n", nys[i], e[i]);
  }
  for (int i = 1; i < m && e[i - 1] > 1e-12; i++)
    assert_true(e[i] < 0.1 * e[i - 1]);
  assert_true(e[m - 1] < 1e-13);
  susp_ctx_destroy(&ctx);
}

/* Divergence of the computed field by exact spectral differentiation of the grid data
 * (DFT in x and z, Chebyshev in y; O(n^2) per line, test only), serial. */
static double line_dft_derivative(const double *v, int n, int stride, double L, int i) {
  /* derivative at point i of the trigonometric interpolant (Nyquist mode dropped; the
   * solver zeroes it) */
  double d = 0.0;
  for (int m = 1; 2 * m < n; m++) {
    double re = 0.0, im = 0.0;
    for (int j = 0; j < n; j++) {
      re += v[j * stride] * cos(2 * M_PI * m * j / n);
      im -= v[j * stride] * sin(2 * M_PI * m * j / n);
    }
    const double k = 2 * M_PI * m / L, th = 2 * M_PI * m * i / n;
    d += 2.0 / n * k * (-re * sin(th) - im * cos(th));
  }
  return d;
}

static void test_divergence(void **state) {
  (void)state;
  susp_ctx *self = NULL;
  assert_int_equal(susp_ctx_create(MPI_COMM_SELF, &self), 0);
  const chan_mms m = chan_mms_default();
  const int nx = 8, ny = 25, nz = 8;
  fcm_channel *ch = make_channel(self, m.L, m.mu, nx, ny, nz);
  double *g = fcm_channel_grid(ch);
  for (int i = 0; i < nx; i++)
    for (int k = 0; k < nz; k++)
      for (int j = 0; j < ny; j++) {
        double x[3], u[3], f[3];
        chan_point(ch, i, j, k, x);
        chan_mms_eval(&m, x, u, f);
        for (int c = 0; c < 3; c++)
          g[fcm_channel_index(ch, i, j, k) + c] = f[c];
      }
  assert_int_equal(fcm_channel_solve(ch, NULL, 0.0), 0);
  /* Chebyshev differentiation matrix entries via the barycentric formula on the nodes. */
  const double *y = fcm_channel_nodes(ch);
  const int N = ny - 1;
  double divmax = 0.0, gradmax = 0.0;
  for (int i = 0; i < nx; i++)
    for (int k = 0; k < nz; k++)
      for (int j = 0; j < ny; j++) {
        const size_t o = fcm_channel_index(ch, i, j, k);
        const size_t sx = fcm_channel_index(ch, 1, 0, 0), sz = fcm_channel_index(ch, 0, 0, 1);
        const double dux = line_dft_derivative(g + o - i * sx, nx, (int)sx, m.L[0], i);
        const double dwz = line_dft_derivative(g + o + 2 - k * sz, nz, (int)sz, m.L[2], k);
        double dvy = 0.0, wj = (j == 0 || j == N) ? 0.5 : 1.0;
        wj *= (j & 1) ? -1.0 : 1.0;
        double diag = 0.0;
        for (int l = 0; l < ny; l++) {
          if (l == j) continue;
          double wl = (l == 0 || l == N) ? 0.5 : 1.0;
          wl *= (l & 1) ? -1.0 : 1.0;
          const double Djl = (wl / wj) / (y[j] - y[l]);
          dvy += Djl * g[fcm_channel_index(ch, i, l, k) + 1];
          diag -= Djl;
        }
        dvy += diag * g[o + 1];
        divmax = fmax(divmax, fabs(dux + dvy + dwz));
        gradmax = fmax(gradmax, fmax(fabs(dux), fmax(fabs(dvy), fabs(dwz))));
      }
  print_message("max |div u| = %.3e (max velocity gradient term %.3e)\n", divmax, gradmax);
  assert_true(divmax < 1e-12 * gradmax);
  fcm_channel_destroy(&ch);
  susp_ctx_destroy(&self);
}

static void test_rejects_periodic_box(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double L[3] = {2, 2, 2};
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &dom), 0);
  fcm_channel *ch = NULL;
  assert_int_equal(fcm_channel_create(ctx, &ch), 0);
  const int n[3] = {8, 9, 8};
  assert_int_equal(fcm_channel_setup(ch, &dom, 1.0, n, 0), SUSP_ERR_INPUT);
  fcm_channel_destroy(&ch);
  fcm_channel_destroy(&ch); /* NULL accepted */
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_couette_poiseuille),       cmocka_unit_test(test_oscillating_schedules),
      cmocka_unit_test(test_manufactured_convergence), cmocka_unit_test(test_divergence),
      cmocka_unit_test(test_rejects_periodic_box),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
