/* Stokes solve on the triply periodic grid (METHOD.md §1a): FFTW-MPI r2c / c2r on x-slabs,
 * three components interleaved (howmany = 3), transposed Fourier layout (ky slabs) so that
 * each solve costs one transpose each way. */
#include <math.h>
#include <stdio.h>

#include "periodic_impl.h"

int fcm_stokes_plan(fcm_solver *s) {
  char what[64];
  snprintf(what, sizeof what, "FCM grid %d x %d x %d", s->n[0], s->n[1], s->n[2]);
  SUSP_CALL(s->ctx, fcm_fft_plan(s->ctx, &s->fft, 3, s->n, 3, s->par.fft_measure, what));
  s->nzp = s->fft.nlast_padded;
  return SUSP_OK;
}

/* Signed wave number of index i on an n-point axis of length L. The Nyquist index n/2 maps
 * to -n/2 or +n/2 alike: the projector below is even in k. */
static double wavenumber(int i, int n, double L) {
  int m = i <= n / 2 ? i : i - n;
  return 2.0 * M_PI * (double)m / L;
}

/* u_hat = (I - k k^T / k^2) f_hat / (mu k^2), scaled by 1 / (Nx Ny Nz) for FFTW's
 * unnormalised inverse; u_hat(0) = 0: no mean flow (a mean pressure gradient balances the
 * net force). Transposed layout: [ny_local][Nx][Nz/2 + 1][3]. */
static void stokes_project(fcm_solver *s) {
  fftw_complex *c = (fftw_complex *)s->fft.grid;
  const int nx = s->n[0], ny = s->n[1], nz = s->n[2], nzc = nz / 2 + 1;
  const double scale = 1.0 / ((double)nx * (double)ny * (double)nz * s->mu);
  for (ptrdiff_t jy = 0; jy < s->fft.n1_local; jy++) {
    const double ky = wavenumber((int)(s->fft.n1_start + jy), ny, s->dom.length[1]);
    for (int ix = 0; ix < nx; ix++) {
      const double kx = wavenumber(ix, nx, s->dom.length[0]);
      fftw_complex *row = c + ((size_t)jy * nx + (size_t)ix) * nzc * 3;
      for (int iz = 0; iz < nzc; iz++) {
        const double kz = 2.0 * M_PI * (double)iz / s->dom.length[2];
        const double k2 = kx * kx + ky * ky + kz * kz;
        fftw_complex *f = row + 3 * iz;
        if (k2 == 0.0) {
          for (int q = 0; q < 3; q++)
            f[q][0] = f[q][1] = 0.0;
          continue;
        }
        const double inv = 1.0 / k2, w = scale * inv;
        for (int part = 0; part < 2; part++) {
          const double kf = (kx * f[0][part] + ky * f[1][part] + kz * f[2][part]) * inv;
          f[0][part] = w * (f[0][part] - kx * kf);
          f[1][part] = w * (f[1][part] - ky * kf);
          f[2][part] = w * (f[2][part] - kz * kf);
        }
      }
    }
  }
}

void fcm_stokes_solve(fcm_solver *s) {
  susp_timer_start(s->ctx, "fcm.fft");
  fftw_mpi_execute_dft_r2c(s->fft.fwd, s->fft.grid, (fftw_complex *)s->fft.grid);
  susp_timer_stop(s->ctx, "fcm.fft");
  susp_timer_start(s->ctx, "fcm.solve");
  stokes_project(s);
  susp_timer_stop(s->ctx, "fcm.solve");
  susp_timer_start(s->ctx, "fcm.fft");
  fftw_mpi_execute_dft_c2r(s->fft.bwd, (fftw_complex *)s->fft.grid, s->fft.grid);
  susp_timer_stop(s->ctx, "fcm.fft");
}

void fcm_stokes_destroy(fcm_solver *s) {
  fcm_fft_destroy(&s->fft);
}

double fcm_solver_time_bare_fft(fcm_solver *s, int pairs) {
  /* Zeros: the unnormalised round trips would otherwise grow the data by Nx Ny Nz each. */
  const size_t len = 2 * (size_t)(s->fft.alloc_local > 0 ? s->fft.alloc_local : 1);
  for (size_t i = 0; i < len; i++)
    s->fft.grid[i] = 0.0;
  MPI_Barrier(susp_ctx_comm(s->ctx));
  const double t0 = susp_wtime();
  for (int i = 0; i < pairs; i++) {
    fftw_mpi_execute_dft_r2c(s->fft.fwd, s->fft.grid, (fftw_complex *)s->fft.grid);
    fftw_mpi_execute_dft_c2r(s->fft.bwd, (fftw_complex *)s->fft.grid, s->fft.grid);
  }
  MPI_Barrier(susp_ctx_comm(s->ctx));
  return susp_wtime() - t0;
}
