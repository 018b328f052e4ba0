/* The FCM backend in a channel (fcm/channel_backend.c): effects, warm start, timers, the
 * symmetry of the stresslet operator K, the wall-stress momentum identity for a random
 * suspension in Couette flow, and grid-field output.
 *
 * Momentum identity (exact derivation; seed eq. 2.2.5 in our axes, x vorticity, y across,
 * z streamwise). The FCM fluid fills the channel: div sigma + f = 0 with the force density
 * f = sum_n F^n Delta_M + G^n_ij d_j Delta_D (seed eq. 2.1.1), G = S + (1/2) eps . T.
 * Multiply the z component by y and integrate over the periodic channel (area A, height H,
 * V = A H); with sigma_zy = mu d_y u_z at the walls (u_y = 0 there) and no mean pressure
 * gradient:  A H tau_top = int sigma_zy dV - int y f_z dV = mu A dU - int y f_z dV, so
 *     tau_top = mu dU / H - (1/H) int_0^H y <f_z>(y) dy                        (1)
 *             = mu dU / H + (1/V) sum_n (S^n_yz - T^n_x / 2 - F^n_z Y^n)        (2)
 * (<.> the x-z mean; int y d_y Delta_D dy = -1, int Delta_M = 1), and without the y weight
 *     tau_top - tau_bottom = -int_0^H <f_z> dy = -(1/A) sum_n F^n_z.           (3)
 * Discrete forms checked:
 * (1d) the mean mode is solved by the Chebyshev tau method, mu D^2 U = -P_{N-2} I_N <f_z>
 *      (I_N the interpolant on the nodes, P_{N-2} its truncation to degree N - 2), so (1) and
 *      (3) hold to round-off with the exact integral of P_{N-2} I_N <f_z>: the solver's
 *      momentum balance, whatever the stresslets (CG tolerance included);
 * (1q) the Clenshaw-Curtis sum sum_j w_j y_j <f_z>_j in place of that integral, and (2),
 *      the particle stress from the particles' own F, T, S: (1q) differs from (1d) by the
 *      resolution of <f_z> (its top Chebyshev coefficients); (2) also by the first moment of
 *      the monopole factor renormalised at a wall (mass kept, first moment shifted: F_z Y
 *      becomes F_z (Y + m1), m1 != 0 within the cut radius 3.4a of a wall; with all centres
 *      3.5a from the walls (2) measured 3.2e-7 at N_y = 49 and 7.9e-10 at 97). Measured at
 *      two N_y and asserted to the measured level with the N_y dependence. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "susp_test.h"

#include "channel_backend_testing.h"
#include "h5io.h"

static const double L_BOX[3] = {12.0, 10.0, 12.0};
enum { NP = 12 };

static fcm_chan_backend *make(susp_ctx *ctx, susp_scene *sc, unsigned effects, int cheb,
                              susp_options **opts) {
  *opts = cbt_options(ctx);
  if (cheb > 0) {
    char v[32];
    snprintf(v, sizeof v, "%d", cheb);
    assert_int_equal(susp_options_set(*opts, "fcm.chebyshev_points", v, NULL, 0), 0);
  }
  cbt_scene(ctx, sc, L_BOX, 1.0, NP, 1.1, 7);
  sc->effects = effects;
  fcm_chan_backend *b = NULL;
  if (fcm_chan_backend_setup(ctx, sc, *opts, &b)) {
    susp_error_print(ctx);
    fail_msg("setup");
  }
  return b;
}

static void random_loads(double *F, double *T, int n) {
  uint64_t s = 11;
  for (int k = 0; k < 3 * n; k++) {
    F[k] = 2.0 * cbt_rand(&s) - 1.0;
    T[k] = 2.0 * cbt_rand(&s) - 1.0;
  }
}

static int has_timer(const susp_ctx *ctx, const char *phase) {
  for (int i = 0; i < susp_timer_count(ctx); i++)
    if (strcmp(susp_timer_get(ctx, i).phase, phase) == 0) return 1;
  return 0;
}

static void test_grid_rule(void **state) {
  (void)state;
  /* N even, (H/2) sin(pi/N) <= h: H = 24, h = 1/3 gives sin(pi/N) <= 1/36, N >= 113.08. */
  assert_int_equal(fcm_chan_default_points(24.0, 1.0 / 3.0), 115);
  assert_int_equal(fcm_chan_default_points(10.0, 1.0 / 3.0), 49);
}

static void test_effects_and_warm_start(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_scene sc;
  susp_options *opts = NULL;
  fcm_chan_backend *b = make(ctx, &sc, SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET, 0, &opts);
  double F[3 * NP], T[3 * NP], V[3 * NP], W[3 * NP], S[5 * NP];
  random_loads(F, T, NP);
  const susp_state st = {NP, 0.0, sc.particles->pos, NULL, sc.particles->radius};
  const susp_loads ld = {F, T};
  susp_motion out = {V, W, S, {0}, NULL};
  assert_int_equal(fcm_chan_backend_mobility(b, &st, &ld, &out), 0);
  assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
  print_message("12 spheres, Couette + random F, T: CG %d iterations, residual %.2e\n",
                out.stats.iterations, out.stats.residual);
  assert_true(out.stats.iterations >= 1 && out.stats.residual <= 1e-6);
  /* The same problem again starts from the converged stresslets. */
  double V2[3 * NP];
  susp_motion out2 = {V2, W, S, out.stats, NULL};
  assert_int_equal(fcm_chan_backend_mobility(b, &st, &ld, &out2), 0);
  assert_int_equal(out2.stats.iterations, 0);
  assert_int_equal(out2.stats.solves, 2);
  for (int k = 0; k < 3 * NP; k++)
    assert_close(V2[k], V[k], 1e-12);
  const char *phases[] = {"fcm.channel.spread", "fcm.channel.solve", "fcm.channel.interpolate",
                          "fcm.channel.stresslet_cg"};
  for (int q = 0; q < 4; q++)
    assert_true(has_timer(ctx, phases[q]));
  fcm_chan_backend_destroy(&b);
  assert_null(b);
  susp_particles_destroy(&sc.particles);
  susp_options_destroy(&opts);
  /* Without rotation and stresslets: Omega = 0, S = 0, no iterative solve. */
  b = make(ctx, &sc, 0u, 0, &opts);
  for (int k = 0; k < 3 * NP; k++)
    W[k] = 1.0;
  susp_motion out3 = {V, W, S, {0}, NULL};
  const susp_state st3 = {NP, 0.0, sc.particles->pos, NULL, sc.particles->radius};
  assert_int_equal(fcm_chan_backend_mobility(b, &st3, &ld, &out3), 0);
  assert_int_equal(out3.stats.reason, SUSP_SOLVER_NOT_RUN);
  for (int k = 0; k < 3 * NP; k++)
    assert_true(W[k] == 0.0);
  for (int k = 0; k < 5 * NP; k++)
    assert_true(S[k] == 0.0);
  fcm_chan_backend_destroy(&b);
  susp_particles_destroy(&sc.particles);
  susp_options_destroy(&opts);
  susp_ctx_destroy(&ctx);
}

static double dotv(const double *a, const double *c, int m) {
  double s = 0.0;
  for (int k = 0; k < m; k++)
    s += a[k] * c[k];
  return s;
}

/* K is symmetric up to the quadrature: |q.Kp - p.Kq| / sqrt(p.Kp q.Kq), for random p, q,
 * measured: 6.3e-10 at N_y = 49, far below the CG tolerance (1e-6), so plain CG is safe;
 * bound 16x the measured value. */
static void test_K_symmetry(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_scene sc;
  susp_options *opts = NULL;
  fcm_chan_backend *b = make(ctx, &sc, SUSP_EFFECT_STRESSLET, 0, &opts);
  enum { M = 5 * NP };
  double p[M], q[M], Kp[M], Kq[M];
  uint64_t s = 5;
  for (int k = 0; k < M; k++) {
    p[k] = cbt_rand(&s) - 0.5;
    q[k] = cbt_rand(&s) - 0.5;
  }
  const double *pos = sc.particles->pos, *rad = sc.particles->radius;
  assert_int_equal(fcm_chan_backend_apply_K(b, NP, pos, rad, p, Kp), 0);
  assert_int_equal(fcm_chan_backend_apply_K(b, NP, pos, rad, q, Kq), 0);
  const double pKp = dotv(p, Kp, M), qKq = dotv(q, Kq, M);
  const double asym = fabs(dotv(q, Kp, M) - dotv(p, Kq, M)) / sqrt(pKp * qKq);
  print_message("K asymmetry |q.Kp - p.Kq| / sqrt(p.Kp q.Kq) = %.3e (p.Kp = %.4g)\n", asym, pKp);
  assert_true(pKp > 0.0 && qKq > 0.0);
  assert_true(asym < 1e-8);
  fcm_chan_backend_destroy(&b);
  susp_particles_destroy(&sc.particles);
  susp_options_destroy(&opts);
  susp_ctx_destroy(&ctx);
}

/* x-z mean of component c on the nodes: prof [Ny] (reduced over ranks). */
static void mean_profile(fcm_channel *ch, int c, double *prof) {
  int n[3], nxl, x0;
  double h[3];
  fcm_channel_sizes(ch, n, h);
  fcm_channel_slab(ch, &nxl, &x0);
  const double *g = fcm_channel_grid(ch);
  for (int j = 0; j < n[1]; j++)
    prof[j] = 0.0;
  for (int i = 0; i < nxl; i++)
    for (int k = 0; k < n[2]; k++)
      for (int j = 0; j < n[1]; j++)
        prof[j] += g[fcm_channel_index(ch, i, j, k) + c];
  MPI_Allreduce(MPI_IN_PLACE, prof, n[1], MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  for (int j = 0; j < n[1]; j++)
    prof[j] /= (double)n[0] * n[2];
}

/* Chebyshev coefficients a [Ny] in eta = 2y/H - 1 of the interpolant of v at the ascending
 * nodes (eta_j = -cos(pi j / N)): a_k = (2 / (N cbar_k)) sum'' v_j T_k(eta_j). */
static void cheb_coeffs(int Ny, const double *v, double *a) {
  const int N = Ny - 1;
  for (int k = 0; k <= N; k++) {
    double s = 0.0;
    for (int j = 0; j <= N; j++) {
      const double wj = (j == 0 || j == N) ? 0.5 : 1.0;
      s += wj * v[j] * cos(k * (M_PI - M_PI * j / N)); /* T_k(-cos t) = cos(k (pi - t)) */
    }
    a[k] = 2.0 * s / (N * ((k == 0 || k == N) ? 2.0 : 1.0));
  }
}

/* int_-1^1 T_n and int_-1^1 eta T_n. */
static double int_t(int n) {
  return n % 2 ? 0.0 : 2.0 / (1.0 - (double)n * n);
}
static double int_eta_t(int n) {
  return n % 2 ? 0.5 * (int_t(n + 1) + int_t(n - 1)) : 0.0;
}

typedef struct balance {
  double tau_top, tau_bot; /* mu dU/dy at the walls, from the grid velocity */
  double m0_tau, m1_tau;   /* int <f_z> dy, int y <f_z> dy of P_{N-2} I_N <f_z> (exact) */
  double m1_cc;            /* Clenshaw-Curtis sum w_j y_j <f_z>_j */
  double part, fsum;       /* (1/V) sum (S_yz - T_x/2 - F_z Y), (1/A) sum F_z */
  int iterations;
} balance;

static void wall_stress(fcm_channel *ch, double H, double *prof, double *a, balance *bl) {
  int n[3];
  fcm_channel_sizes(ch, n, NULL);
  mean_profile(ch, 2, prof);
  cheb_coeffs(n[1], prof, a);
  double t = 0.0, bo = 0.0;
  for (int k = 1; k < n[1]; k++) {
    t += (double)k * k * a[k];
    bo += (k % 2 ? 1.0 : -1.0) * k * k * a[k];
  }
  bl->tau_top = 2.0 / H * t; /* mu = 1 */
  bl->tau_bot = 2.0 / H * bo;
}

static void force_moments(fcm_channel *ch, double H, double *prof, double *a, balance *bl) {
  int n[3];
  fcm_channel_sizes(ch, n, NULL);
  const int N = n[1] - 1;
  const double *y = fcm_channel_nodes(ch), *w = fcm_channel_weights(ch);
  mean_profile(ch, 2, prof);
  bl->m1_cc = 0.0;
  for (int j = 0; j <= N; j++)
    bl->m1_cc += w[j] * y[j] * prof[j];
  cheb_coeffs(n[1], prof, a);
  bl->m0_tau = bl->m1_tau = 0.0;
  for (int k = 0; k <= N - 2; k++) { /* y = (H/2)(1 + eta), dy = (H/2) deta */
    bl->m0_tau += 0.5 * H * a[k] * int_t(k);
    bl->m1_tau += 0.25 * H * H * a[k] * (int_t(k) + int_eta_t(k));
  }
}

static void balance_run(susp_ctx *ctx, int cheb, balance *bl) {
  susp_scene sc;
  susp_options *opts = NULL;
  fcm_chan_backend *b = make(ctx, &sc, SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET, cheb, &opts);
  double F[3 * NP], T[3 * NP], V[3 * NP], W[3 * NP], S[5 * NP];
  random_loads(F, T, NP);
  const double *pos = sc.particles->pos, *rad = sc.particles->radius;
  const susp_state st = {NP, 0.0, pos, NULL, rad};
  const susp_loads ld = {F, T};
  susp_motion out = {V, W, S, {0}, NULL};
  assert_int_equal(fcm_chan_backend_mobility(b, &st, &ld, &out), 0);
  assert_int_equal(out.stats.reason, SUSP_SOLVER_CONVERGED);
  bl->iterations = out.stats.iterations;
  fcm_channel *ch = fcm_chan_backend_channel(b);
  int n[3];
  fcm_channel_sizes(ch, n, NULL);
  double *prof = calloc(2 * (size_t)n[1], sizeof(double));
  assert_non_null(prof);
  const double H = L_BOX[1], A = L_BOX[0] * L_BOX[2];
  wall_stress(ch, H, prof, prof + n[1], bl); /* the grid holds the last (full) solve */
  fcm_channel_zero(ch);                      /* the force density of that solve */
  assert_int_equal(fcm_channel_spread(ch, NP, pos, rad, F, T, S), 0);
  force_moments(ch, H, prof, prof + n[1], bl);
  bl->part = bl->fsum = 0.0;
  for (int i = 0; i < NP; i++) {
    bl->part += (S[5 * i + 4] - 0.5 * T[3 * i] - F[3 * i + 2] * pos[3 * i + 1]) / (A * H);
    bl->fsum += F[3 * i + 2] / A;
  }
  free(prof);
  fcm_chan_backend_destroy(&b);
  susp_particles_destroy(&sc.particles);
  susp_options_destroy(&opts);
}

static void test_momentum_balance(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double H = L_BOX[1], fluid = 1.0; /* mu dU / H = mu gamma */
  balance b1, b2;
  balance_run(ctx, 0, &b1);  /* default N_y = 49 (h = a/3) */
  balance_run(ctx, 97, &b2); /* twice the resolution across */
  const balance *bs[2] = {&b1, &b2};
  const int ny[2] = {49, 97};
  double e_cc[2], e_part[2];
  for (int r = 0; r < 2; r++) {
    const balance *b = bs[r];
    const double pw = b->tau_top - fluid; /* particle part of the wall stress */
    const double e1 = fabs(b->tau_top - (fluid - b->m1_tau / H)) / fabs(pw);
    const double e3 = fabs(b->tau_top - b->tau_bot + b->m0_tau) / fabs(pw);
    e_cc[r] = fabs(b->tau_top - (fluid - b->m1_cc / H)) / fabs(pw);
    e_part[r] = fabs(b->tau_top - (fluid + b->part)) / fabs(pw);
    const double e_f = fabs(b->tau_top - b->tau_bot + b->fsum) / fabs(pw);
    print_message("N_y = %d: tau_top = %.10f (particles %.6f), CG %d it; rel. errors: "
                  "(1d) %.2e  (3d) %.2e  (1q) %.2e  (2) %.2e  (3) %.2e\n",
                  ny[r], b->tau_top, pw, b->iterations, e1, e3, e_cc[r], e_part[r], e_f);
    /* the discrete identity holds to round-off, amplified by the wall derivative of the
     * Chebyshev series: ~ N^2 eps max|u| / H (max|u| = gamma H / 2); bound 256 times that */
    const double N = ny[r] - 1, ro = 256.0 * N * N * DBL_EPSILON * 0.5 / fabs(pw);
    assert_true(e1 < ro && e3 < ro);
  }
  /* The quadrature and particle forms: at the envelope resolution (header), and not worse
   * with more Chebyshev points (the x, z grid sums then dominate (2)). Bounds: 3x the
   * measured values at N_y = 49 (3.4e-7 and 1.70e-4). */
  assert_true(e_cc[0] < 1e-6 && e_part[0] < 5e-4);
  assert_true(e_cc[1] <= e_cc[0] && e_part[1] <= 1.5 * e_part[0]);
  susp_ctx_destroy(&ctx);
}

/* write_fields: the decimated grid lands in run.h5 /fields/frame_000000 exactly. */
static void test_write_fields(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_scene sc;
  susp_options *opts = NULL;
  fcm_chan_backend *b = make(ctx, &sc, SUSP_EFFECT_ROTATION, 0, &opts);
  char dir[128], path[256];
  susp_test_tmpdir_make(dir, sizeof dir, "chanfields");
  susp_output_meta meta = {0};
  susp_output *out = NULL;
  assert_int_equal(susp_output_create(ctx, dir, &meta, &out), 0);
  double F[3 * NP], T[3 * NP], V[3 * NP], W[3 * NP];
  random_loads(F, T, NP);
  const susp_state st = {NP, 0.0, sc.particles->pos, NULL, sc.particles->radius};
  const susp_loads ld = {F, T};
  susp_motion mo = {V, W, NULL, {0}, NULL};
  assert_int_equal(fcm_chan_backend_mobility(b, &st, &ld, &mo), 0);
  const int stride = 2;
  assert_int_equal(fcm_chan_backend_write_fields(b, out, 0, 0.0, stride), 0);
  assert_int_equal(susp_output_close(&out), 0);
  fcm_channel *ch = fcm_chan_backend_channel(b);
  int n[3], nxl, x0;
  fcm_channel_sizes(ch, n, NULL);
  fcm_channel_slab(ch, &nxl, &x0);
  /* x: 0, 2, ..; y: 0, 2, .., N (N = 48 even: included); z: 0, 2, .. */
  const int m[3] = {(n[0] + 1) / 2, (n[1] + 1) / 2, (n[2] + 1) / 2};
  snprintf(path, sizeof path, "%s/run.h5", dir);
  susp_h5 *f = NULL;
  assert_int_equal(susp_h5_open(ctx, path, SUSP_H5_READ, &f), 0);
  const size_t npts = (size_t)m[0] * m[1] * m[2];
  double *v = calloc(3 * npts, sizeof(double)), *yy = calloc((size_t)m[1], sizeof(double));
  assert_non_null(v);
  assert_non_null(yy);
  assert_int_equal(susp_h5_read_double(f, "/fields/frame_000000/velocity", 3 * npts, v), 0);
  assert_int_equal(susp_h5_read_double(f, "/fields/frame_000000/y", (size_t)m[1], yy), 0);
  susp_h5_close(&f);
  const double *g = fcm_channel_grid(ch), *y = fcm_channel_nodes(ch);
  for (int j = 0; j < m[1]; j++)
    assert_true(yy[j] == y[stride * j]);
  assert_true(yy[m[1] - 1] == L_BOX[1]);
  long checked = 0;
  for (int i = 0; i < m[0]; i++) {
    const int il = stride * i - x0;
    if (il < 0 || il >= nxl) continue;
    for (int j = 0; j < m[1]; j++)
      for (int k = 0; k < m[2]; k++)
        for (int c = 0; c < 3; c++) { /* file: [nz][ny][nx][3] */
          const double fv = v[(((size_t)k * m[1] + j) * m[0] + i) * 3 + c];
          assert_true(fv == g[fcm_channel_index(ch, il, stride * j, stride * k) + c]);
          checked++;
        }
  }
  assert_true(checked > 0);
  /* The walls move at -/+ gamma H / 2 (Couette, docs/conventions.md). */
  assert_close(v[2], -0.5 * L_BOX[1], 1e-12);
  snprintf(path, sizeof path, "%s/fields.xdmf", dir);
  FILE *x = fopen(path, "r");
  assert_non_null(x);
  fclose(x);
  free(v);
  free(yy);
  susp_test_tmpdir_remove(dir);
  fcm_chan_backend_destroy(&b);
  susp_particles_destroy(&sc.particles);
  susp_options_destroy(&opts);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_grid_rule),    cmocka_unit_test(test_effects_and_warm_start),
      cmocka_unit_test(test_K_symmetry),   cmocka_unit_test(test_momentum_balance),
      cmocka_unit_test(test_write_fields),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
