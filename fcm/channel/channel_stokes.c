/* Channel Stokes solver (fcm/channel.h): set-up, FFTs and the per-mode solves.
 * Wall-normal coordinate eta = 2 y / H - 1 in [-1, 1]; D_y = (2 / H) D_eta, so
 * (D_y^2 - k^2) = (2 / H)^2 (D_eta^2 - lam) with lam = k^2 (H / 2)^2. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "channel_impl.h"
#include "error.h"

int fcm_channel_create(susp_ctx *ctx, fcm_channel **ch) {
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof(fcm_channel), ch));
  (*ch)->ctx = ctx;
  return SUSP_OK;
}

static int plan_ffts(fcm_channel *ch, int measure) {
  susp_ctx *ctx = ch->ctx;
  const int Ny = ch->n[1], nxz[2] = {ch->n[0], ch->n[2]};
  char what[64];
  snprintf(what, sizeof what, "channel grid %d x %d x %d", ch->n[0], Ny, ch->n[2]);
  SUSP_CALL(ctx, fcm_fft_plan(ctx, &ch->fft, 2, nxz, 3 * Ny, measure, what));
  ch->nzp = ch->fft.nlast_padded;
  ch->col = fftw_alloc_real(6 * (size_t)Ny);
  SUSP_CHECK(ctx, ch->col, SUSP_ERR_MEMORY, "cannot allocate the %s", what);
  /* The Chebyshev transforms in y of every local Fourier mode in one plan, in place on the
   * transposed slab: per mode [Ny][3] complex = [Ny][6] doubles, so a column (component,
   * re/im) has stride 6 and the modes stride 6 Ny. DCT-I (REDFT00) is its own inverse up to
   * the scale 2 N, so one plan serves both directions. Planned before the grid holds data
   * (FFTW_MEASURE overwrites it). */
  const ptrdiff_t modes = ch->fft.n1_local * (ptrdiff_t)ch->n[0];
  if (modes > 0) {
    const fftw_iodim64 dim = {Ny, 6, 6};
    const fftw_iodim64 many[2] = {{modes, 6 * (ptrdiff_t)Ny, 6 * (ptrdiff_t)Ny}, {6, 1, 1}};
    const fftw_r2r_kind kind = FFTW_REDFT00;
    ch->dct = fftw_plan_guru64_r2r(1, &dim, 2, many, ch->fft.grid, ch->fft.grid, &kind,
                                   measure ? FFTW_MEASURE : FFTW_ESTIMATE);
    SUSP_CHECK(ctx, ch->dct, SUSP_ERR_SYSTEM, "FFTW could not plan the y transforms of the %s",
               what);
  }
  return SUSP_OK;
}

static int setup_nodes(fcm_channel *ch) {
  const int Ny = ch->n[1], N = ch->N;
  const double H = ch->dom.length[1];
  SUSP_CALL(ch->ctx, susp_calloc(ch->ctx, (size_t)Ny, sizeof(double), &ch->y));
  SUSP_CALL(ch->ctx, susp_calloc(ch->ctx, (size_t)Ny, sizeof(double), &ch->w));
  SUSP_CALL(ch->ctx, susp_calloc(ch->ctx, 24 * (size_t)Ny + FCM_CHEB_HELM_WORK(N), sizeof(double),
                                 &ch->work));
  SUSP_CALL(ch->ctx, susp_calloc(ch->ctx, FCM_CHEB_HELM_PLAN(N), sizeof(double), &ch->helm));
  fcm_cheb_helm_factor(N, 0.0, ch->helm); /* the lam-independent bands; modes refactor */
  fcm_cheb_cc_weights(N, ch->w);
  for (int j = 0; j < Ny; j++) {
    /* y_j = (H/2)(1 - cos(pi j / N)), written with a sine so that the centre is exact */
    const double s = sin(0.5 * M_PI * j / N);
    ch->y[j] = j == N ? H : H * s * s;
    ch->w[j] *= 0.5 * H;
  }
  return SUSP_OK;
}

int fcm_channel_setup(fcm_channel *ch, const susp_domain *dom, double viscosity, const int n[3],
                      int fft_measure) {
  susp_ctx *ctx = ch->ctx;
  SUSP_CHECK(ctx, !ch->set_up, SUSP_ERR_INTERNAL, "fcm_channel_setup called twice");
  SUSP_CHECK(ctx, dom->kind == SUSP_DOMAIN_CHANNEL, SUSP_ERR_INPUT,
             "the channel Stokes solver needs a channel domain (walls at y = 0 and H_y)");
  SUSP_CHECK(ctx, n[0] >= 2 && n[2] >= 2 && n[1] >= 5, SUSP_ERR_INPUT,
             "channel grid %d x %d x %d: need Nx, Nz >= 2 and at least 5 Chebyshev points", n[0],
             n[1], n[2]);
  SUSP_CHECK(ctx, viscosity > 0.0, SUSP_ERR_INPUT, "viscosity %g must be positive", viscosity);
  ch->dom = *dom;
  ch->mu = viscosity;
  for (int d = 0; d < 3; d++)
    ch->n[d] = n[d];
  ch->N = n[1] - 1;
  ch->h[0] = dom->length[0] / n[0];
  ch->h[1] = 0.0;
  ch->h[2] = dom->length[2] / n[2];
  SUSP_CALL(ctx, plan_ffts(ch, fft_measure));
  SUSP_CALL(ctx, setup_nodes(ch));
  fcm_channel_zero(ch);
  ch->env_tol = 1e-12;
  ch->set_up = 1;
  return SUSP_OK;
}

/* ---- one mode: columns of Chebyshev data ------------------------------------------- */

/* Per k: the factor from the DCT-I output to Chebyshev coefficients, to[k], and back, from[k]
 * (both [Ny]). Values at the ascending nodes -> coefficients in eta, after the DCT-I of the
 * whole slab: Y_k = 2 sum'' v_j cos(pi j k / N) over descending nodes; a_k = Y_k / (N cbar_k)
 * (cbar = 2 at k = 0, N), and ascending order flips the sign of odd k. Back: v_j = sum'' over
 * k with the half weights at the ends. */
static void cheb_factors(const fcm_channel *ch, double *to, double *from) {
  const int N = ch->N;
  for (int k = 0; k <= N; k++) {
    const double cb = (k == 0 || k == N) ? 2.0 : 1.0, h = (k == 0 || k == N) ? 1.0 : 0.5;
    to[k] = ((k & 1) ? -1.0 : 1.0) / (N * cb);
    from[k] = (k & 1) ? -h : h;
  }
}

/* col[2c + r][k] = (scale * mode[k][c][r]) to[k] (mode: [Ny][3][2], complex as re/im pairs):
 * one mode's columns of Chebyshev coefficients. */
static void cols_gather(fcm_channel *ch, const double *mode, double scale, const double *to) {
  const int Ny = ch->n[1];
  for (int k = 0; k < Ny; k++)
    for (int q = 0; q < 6; q++) /* q = 2 c + r */
      ch->col[q * Ny + k] = scale * mode[6 * k + q] * to[k];
}

/* mode[k][c][r] = col[2c + r][k] from[k]: the input of the DCT-I back to values (applied to
 * the whole slab after the mode loop). */
static void cols_scatter(const fcm_channel *ch, double *mode, const double *from) {
  const int Ny = ch->n[1];
  for (int k = 0; k < Ny; k++)
    for (int q = 0; q < 6; q++)
      mode[6 * k + q] = ch->col[q * Ny + k] * from[k];
}

/* int_-1^1 of a Chebyshev series: sum over even n of 2 a_n / (1 - n^2). */
static double cheb_integral(int N, const double *a) {
  double s = 0.0;
  for (int n = 0; n <= N; n += 2)
    s += 2.0 * a[n] / (1.0 - (double)n * n);
  return s;
}

/* Zero-flux mode: the flow rate driven by the mean body force alone (D^2 U_f = s <f>,
 * U_f(+-1) = 0) is cancelled by a mean pressure gradient, i.e. by subtracting q_f / q_P times
 * the Poiseuille profile P (D^2 P = s, P(+-1) = 0), so that a net force on the particles
 * drives no net flow rate, as for particles in an unbounded slit. The walls and the imposed
 * G(t) are untouched. rhs: [N+1] the force part s <f_c> (overwritten). */
static void remove_force_flux(fcm_channel *ch, double s, double *rhs, double *col) {
  const int Ny = ch->n[1], N = ch->N;
  double *uf = ch->work + 8 * Ny, *P = ch->work + 9 * Ny, *hw = ch->work + 24 * Ny;
  fcm_cheb_helmholtz(N, 0.0, rhs, 0.0, 0.0, uf, hw);
  memset(rhs, 0, (size_t)Ny * sizeof(double));
  rhs[0] = s;
  fcm_cheb_helmholtz(N, 0.0, rhs, 0.0, 0.0, P, hw);
  const double r = cheb_integral(N, uf) / cheb_integral(N, P);
  for (int k = 0; k <= N; k++)
    col[k] -= r * P[k];
}

/* Mean mode: mu (2/H)^2 D_eta^2 U_c = -<f_c> - G delta_cz, U_z(+1) = u_top,
 * U_z(-1) = u_bottom, U_x = 0 at the walls; U_y = 0 (continuity and the walls). */
static void mode_mean(fcm_channel *ch, double ub, double ut, double G) {
  const int Ny = ch->n[1], N = ch->N;
  const double H = ch->dom.length[1], s = -0.25 * H * H / ch->mu;
  double *rhs = ch->work, *frc = ch->work + Ny, *hw = ch->work + 24 * Ny;
  for (int c = 0; c < 3; c += 2)
    for (int r = 0; r < 2; r++) {
      double *col = ch->col + (2 * c + r) * Ny;
      for (int k = 0; k <= N; k++)
        frc[k] = rhs[k] = s * col[k];
      const int moving = c == 2 && r == 0;
      if (moving) rhs[0] += s * G;
      fcm_cheb_helmholtz(N, 0.0, rhs, moving ? ut : 0.0, moving ? ub : 0.0, col, hw);
      if (ch->zero_flux) remove_force_flux(ch, s, frc, col);
    }
  memset(ch->col + 2 * Ny, 0, 2 * (size_t)Ny * sizeof(double));
}

/* Dv(+1) = sum n^2 v_n, Dv(-1) = sum (-1)^(n+1) n^2 v_n (d/deta). */
static void end_slopes(int N, const double *v, double *top, double *bottom) {
  double t = 0.0, b = 0.0;
  for (int n = 1; n <= N; n++) {
    const double d = (double)n * n * v[n];
    t += d;
    b += (n & 1) ? d : -d;
  }
  *top = t;
  *bottom = b;
}

/* Homogeneous pair for the influence matrix: phi_e (phi = 1 at both walls) and phi_o
 * (+1 / -1), with v_e, v_o from (D^2 - lam) v = phi, v = 0; returns D v_e(1) and D v_o(1)
 * (by parity D v_e(-1) = -D v_e(1), D v_o(-1) = D v_o(1)). ve, vo: [N+1]. ch->helm holds
 * the mode's factored operator. */
static void homogeneous(fcm_channel *ch, double *ve, double *vo, double *de, double *dd) {
  const int N = ch->N, Ny = ch->n[1];
  double *zero = ch->work + 20 * Ny, *phi = ch->work + 21 * Ny, *hw = ch->work + 24 * Ny;
  double t, b;
  memset(zero, 0, (size_t)Ny * sizeof(double));
  fcm_cheb_helm_solve(N, ch->helm, zero, 1.0, 1.0, phi, hw);
  fcm_cheb_helm_solve(N, ch->helm, phi, 0.0, 0.0, ve, hw);
  end_slopes(N, ve, de, &b);
  fcm_cheb_helm_solve(N, ch->helm, zero, 1.0, -1.0, phi, hw);
  fcm_cheb_helm_solve(N, ch->helm, phi, 0.0, 0.0, vo, hw);
  end_slopes(N, vo, dd, &t);
}

/* v for the two parts (re, im) of the fourth-order problem (D^2 - lam)^2 v = rhs with
 * v = Dv = 0 at eta = +-1: particular solution with v = 0, phi = (D^2 - lam) v = 0 at the
 * walls, plus the homogeneous pair that cancels the slopes (influence matrix). rhs, v: [2][Ny]
 * (re, im). */
static void solve_v(fcm_channel *ch, const double *rhs, const double *ve, const double *vo,
                    double de, double dd, double *v) {
  const int N = ch->N, Ny = ch->n[1];
  double *phi = ch->work + 21 * Ny, *hw = ch->work + 24 * Ny;
  const double g0[2] = {0.0, 0.0};
  fcm_cheb_helm_solve2(N, ch->helm, rhs, rhs + Ny, g0, g0, phi, phi + Ny, hw);
  fcm_cheb_helm_solve2(N, ch->helm, phi, phi + Ny, g0, g0, v, v + Ny, hw);
  for (int r = 0; r < 2; r++) {
    double top, bottom, *vr = v + r * Ny;
    end_slopes(N, vr, &top, &bottom);
    const double alpha = -(top - bottom) / (2.0 * de), beta = -(top + bottom) / (2.0 * dd);
    for (int k = 0; k <= N; k++)
      vr[k] += alpha * ve[k] + beta * vo[k];
  }
}

/* Mode k = (kx, kz) != 0. Coefficients in col on entry (force), velocity on exit.
 * hm: this mode's cached homogeneous pair [2 Ny + 2] (ve, vo, de, dd), computed when fill. */
static void mode_solve(fcm_channel *ch, double kx, double kz, double *hm, int fill) {
  const int N = ch->N, Ny = ch->n[1];
  const double H = ch->dom.length[1], mu = ch->mu, k2 = kx * kx + kz * kz;
  const double lam = 0.25 * H * H * k2, sy = 2.0 / H;
  const double s4 = pow(0.5 * H, 4) / mu, s2 = 0.25 * H * H / mu;
  double *wk = ch->work;
  double *dfx = wk, *dfz = wk + 2 * Ny, *rhs = wk + 4 * Ny, *v = wk + 6 * Ny, *om = wk + 8 * Ny,
         *dv = wk + 10 * Ny, *ve = hm, *vo = hm + Ny, *hw = wk + 24 * Ny;
  const double *F[3][2];
  for (int c = 0; c < 3; c++)
    for (int r = 0; r < 2; r++)
      F[c][r] = ch->col + (2 * c + r) * Ny;
  for (int r = 0; r < 2; r++) {
    fcm_cheb_derivative(N, F[0][r], dfx + r * Ny);
    fcm_cheb_derivative(N, F[2][r], dfz + r * Ny);
  }
  fcm_cheb_helm_refactor(N, lam, ch->helm); /* one factor for the mode's six solves */
  if (fill) homogeneous(ch, ve, vo, hm + 2 * Ny, hm + 2 * Ny + 1);
  const double de = hm[2 * Ny], dd = hm[2 * Ny + 1];
  /* rhs of (D^2-lam)^2 v: (H/2)^4 / mu [(2/H)(i kx D f_x + i kz D f_z) + k^2 f_y];
   * i (a + i b) = -b + i a. Then omega: (H/2)^2 / mu [-(i kz f_x - i kx f_z)]. The re and im
   * parts are solved together (fcm_cheb_helm_solve2). */
  double *ro = wk + 14 * Ny; /* [2][Ny] the omega right-hand sides */
  for (int r = 0; r < 2; r++) {
    const double sg = r == 0 ? -1.0 : 1.0; /* re(i z) = -im z, im(i z) = re z */
    const int o = 1 - r;
    double *rv = rhs + r * Ny, *rw = ro + r * Ny;
    for (int k = 0; k <= N; k++) {
      rv[k] = s4 * (sg * sy * (kx * dfx[o * Ny + k] + kz * dfz[o * Ny + k]) + k2 * F[1][r][k]);
      rw[k] = -s2 * sg * (kz * F[0][o][k] - kx * F[2][o][k]);
    }
  }
  solve_v(ch, rhs, ve, vo, de, dd, v);
  const double g0[2] = {0.0, 0.0};
  fcm_cheb_helm_solve2(N, ch->helm, ro, ro + Ny, g0, g0, om, om + Ny, hw);
  for (int r = 0; r < 2; r++) {
    fcm_cheb_derivative(N, v + r * Ny, dv + r * Ny);
    for (int k = 0; k <= N; k++)
      dv[r * Ny + k] *= sy;
  }
  /* u = i (kx Dv - kz omega) / k^2, w = i (kz Dv + kx omega) / k^2 (continuity and
   * omega_y = i kz u - i kx w). */
  for (int r = 0; r < 2; r++) {
    const double sg = r == 0 ? -1.0 : 1.0;
    const int o = 1 - r;
    double *ux = ch->col + r * Ny, *uy = ch->col + (2 + r) * Ny, *uz = ch->col + (4 + r) * Ny;
    for (int k = 0; k <= N; k++) {
      ux[k] = sg * (kx * dv[o * Ny + k] - kz * om[o * Ny + k]) / k2;
      uz[k] = sg * (kz * dv[o * Ny + k] + kx * om[o * Ny + k]) / k2;
    }
    memcpy(uy, v + r * Ny, (size_t)Ny * sizeof(double));
  }
}

/* Signed wave number of index i on an n-point periodic axis of length L. */
static double wavenumber(int i, int n, double L) {
  const int m = i <= n / 2 ? i : i - n;
  return 2.0 * M_PI * (double)m / L;
}

static int solve_modes(fcm_channel *ch, double ub, double ut, double G) {
  const int nx = ch->n[0], nz = ch->n[2], Ny = ch->n[1];
  const double scale = 1.0 / ((double)nx * (double)nz);
  fftw_complex *c = (fftw_complex *)ch->fft.grid;
  double *to = ch->work + 12 * Ny, *from = ch->work + 13 * Ny;
  cheb_factors(ch, to, from);
  if (!ch->hom) /* the homogeneous pairs depend on the mode only: kept from the first solve */
    SUSP_CALL(ch->ctx,
              susp_calloc(ch->ctx, (size_t)(ch->fft.n1_local > 0 ? ch->fft.n1_local : 1) * nx,
                          (2 * (size_t)Ny + 2) * sizeof(double), &ch->hom));
  for (ptrdiff_t jk = 0; jk < ch->fft.n1_local; jk++) {
    const int iz = (int)(ch->fft.n1_start + jk);
    const double kz = 2.0 * M_PI * (double)iz / ch->dom.length[2];
    for (int ix = 0; ix < nx; ix++) {
      fftw_complex *mode = c + ((size_t)jk * nx + (size_t)ix) * 3 * (size_t)Ny;
      const int nyq = (nx % 2 == 0 && ix == nx / 2) || (nz % 2 == 0 && iz == nz / 2);
      if (nyq) {
        memset(mode, 0, 3 * (size_t)Ny * sizeof(fftw_complex));
        continue;
      }
      cols_gather(ch, (const double *)mode, scale, to);
      if (ix == 0 && iz == 0)
        mode_mean(ch, ub, ut, G);
      else
        mode_solve(ch, wavenumber(ix, nx, ch->dom.length[0]), kz,
                   ch->hom + ((size_t)jk * nx + (size_t)ix) * (2 * (size_t)Ny + 2), !ch->hom_ready);
      cols_scatter(ch, (double *)mode, from);
    }
  }
  ch->hom_ready = 1;
  return SUSP_OK;
}

int fcm_channel_solve(fcm_channel *ch, const susp_flow *flow, double t) {
  susp_ctx *ctx = ch->ctx;
  SUSP_CHECK(ctx, ch->set_up, SUSP_ERR_INTERNAL, "fcm_channel_solve before setup");
  double ub = 0.0, ut = 0.0, G = 0.0;
  if (flow) {
    susp_flow_wall_speeds(flow, &ch->dom, t, &ub, &ut);
    G = susp_flow_pressure_gradient(flow, t);
  }
  susp_timer_start(ctx, "fcm.channel.fft");
  fftw_mpi_execute_dft_r2c(ch->fft.fwd, ch->fft.grid, (fftw_complex *)ch->fft.grid);
  susp_timer_stop(ctx, "fcm.channel.fft");
  susp_timer_start(ctx, "fcm.channel.dct");
  if (ch->dct) fftw_execute(ch->dct); /* values in y -> (unscaled) Chebyshev transforms */
  susp_timer_stop(ctx, "fcm.channel.dct");
  susp_timer_start(ctx, "fcm.channel.modes");
  const int rc = solve_modes(ch, ub, ut, G);
  susp_timer_stop(ctx, "fcm.channel.modes");
  SUSP_CALL(ctx, rc);
  susp_timer_start(ctx, "fcm.channel.dct");
  if (ch->dct) fftw_execute(ch->dct); /* coefficients (half-weighted ends) -> values */
  susp_timer_stop(ctx, "fcm.channel.dct");
  susp_timer_start(ctx, "fcm.channel.fft");
  fftw_mpi_execute_dft_c2r(ch->fft.bwd, (fftw_complex *)ch->fft.grid, ch->fft.grid);
  susp_timer_stop(ctx, "fcm.channel.fft");
  return SUSP_OK;
}

void fcm_channel_set_zero_flux(fcm_channel *ch, int on) {
  ch->zero_flux = on != 0;
}

double *fcm_channel_grid(fcm_channel *ch) {
  return ch->fft.grid;
}

void fcm_channel_slab(const fcm_channel *ch, int *nx_local, int *x_start) {
  *nx_local = (int)ch->fft.n0_local;
  *x_start = (int)ch->fft.n0_start;
}

void fcm_channel_sizes(const fcm_channel *ch, int n[3], double h[3]) {
  for (int d = 0; d < 3; d++) {
    if (n) n[d] = ch->n[d];
    if (h) h[d] = ch->h[d];
  }
}

size_t fcm_channel_index(const fcm_channel *ch, int ix_local, int iy, int iz) {
  return (((size_t)ix_local * ch->nzp + (size_t)iz) * ch->n[1] + (size_t)iy) * 3;
}

void fcm_channel_zero(fcm_channel *ch) {
  memset(ch->fft.grid, 0,
         2 * (size_t)(ch->fft.alloc_local > 0 ? ch->fft.alloc_local : 1) * sizeof(double));
}

const double *fcm_channel_nodes(const fcm_channel *ch) {
  return ch->y;
}
const double *fcm_channel_weights(const fcm_channel *ch) {
  return ch->w;
}

void fcm_channel_destroy(fcm_channel **chp) {
  if (!chp || !*chp) return;
  fcm_channel *ch = *chp;
  fcm_fft_destroy(&ch->fft);
  if (ch->dct) fftw_destroy_plan(ch->dct);
  if (ch->col) fftw_free(ch->col);
  susp_free(&ch->y);
  susp_free(&ch->w);
  susp_free(&ch->work);
  susp_free(&ch->helm);
  susp_free(&ch->hom);
  fcm_channel_envelope_free(ch);
  susp_free(chp);
}
