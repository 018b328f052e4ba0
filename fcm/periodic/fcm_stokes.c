/* Stokes solve on the triply periodic grid (METHOD.md §1a): FFTW-MPI r2c / c2r on x-slabs,
 * three components interleaved (howmany = 3), transposed Fourier layout (ky slabs) so that
 * each solve costs one transpose each way. */
#include <math.h>

#include "fcm_impl.h"

int fcm_stokes_plan(fcm_solver *s) {
  susp_ctx *ctx = s->ctx;
  MPI_Comm comm = susp_ctx_comm(ctx);
  fftw_mpi_init(); /* idempotent */
  const ptrdiff_t nr[3] = {s->n[0], s->n[1], s->n[2]};
  const ptrdiff_t nc[3] = {s->n[0], s->n[1], s->n[2] / 2 + 1};
  s->alloc_local = fftw_mpi_local_size_many_transposed(3, nc, 3, FFTW_MPI_DEFAULT_BLOCK,
                                                       FFTW_MPI_DEFAULT_BLOCK, comm, &s->nx_local,
                                                       &s->x_start, &s->ny_local, &s->y_start);
  s->nzp = 2 * (s->n[2] / 2 + 1);
  s->grid = fftw_alloc_real(2 * (size_t)(s->alloc_local > 0 ? s->alloc_local : 1));
  SUSP_CHECK(ctx, s->grid, SUSP_ERR_MEMORY, "cannot allocate the FCM grid (%d x %d x %d)", s->n[0],
             s->n[1], s->n[2]);
  const unsigned flags = s->par.fft_measure ? FFTW_MEASURE : FFTW_ESTIMATE;
  fftw_complex *c = (fftw_complex *)s->grid;
  s->fwd = fftw_mpi_plan_many_dft_r2c(3, nr, 3, FFTW_MPI_DEFAULT_BLOCK, FFTW_MPI_DEFAULT_BLOCK,
                                      s->grid, c, comm, flags | FFTW_MPI_TRANSPOSED_OUT);
  s->bwd = fftw_mpi_plan_many_dft_c2r(3, nr, 3, FFTW_MPI_DEFAULT_BLOCK, FFTW_MPI_DEFAULT_BLOCK, c,
                                      s->grid, comm, flags | FFTW_MPI_TRANSPOSED_IN);
  SUSP_CHECK(ctx, s->fwd && s->bwd, SUSP_ERR_SYSTEM, "FFTW could not plan the %d x %d x %d grid",
             s->n[0], s->n[1], s->n[2]);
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
  fftw_complex *c = (fftw_complex *)s->grid;
  const int nx = s->n[0], ny = s->n[1], nz = s->n[2], nzc = nz / 2 + 1;
  const double scale = 1.0 / ((double)nx * (double)ny * (double)nz * s->mu);
  for (ptrdiff_t jy = 0; jy < s->ny_local; jy++) {
    const double ky = wavenumber((int)(s->y_start + jy), ny, s->dom.length[1]);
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
  fftw_mpi_execute_dft_r2c(s->fwd, s->grid, (fftw_complex *)s->grid);
  susp_timer_stop(s->ctx, "fcm.fft");
  susp_timer_start(s->ctx, "fcm.solve");
  stokes_project(s);
  susp_timer_stop(s->ctx, "fcm.solve");
  susp_timer_start(s->ctx, "fcm.fft");
  fftw_mpi_execute_dft_c2r(s->bwd, (fftw_complex *)s->grid, s->grid);
  susp_timer_stop(s->ctx, "fcm.fft");
}

void fcm_stokes_destroy(fcm_solver *s) {
  if (s->fwd) fftw_destroy_plan(s->fwd);
  if (s->bwd) fftw_destroy_plan(s->bwd);
  s->fwd = s->bwd = NULL;
  if (s->grid) fftw_free(s->grid);
  s->grid = NULL;
}

double fcm_solver_time_bare_fft(fcm_solver *s, int pairs) {
  /* Zeros: the unnormalised round trips would otherwise grow the data by Nx Ny Nz each. */
  const size_t len = 2 * (size_t)(s->alloc_local > 0 ? s->alloc_local : 1);
  for (size_t i = 0; i < len; i++)
    s->grid[i] = 0.0;
  MPI_Barrier(susp_ctx_comm(s->ctx));
  const double t0 = susp_wtime();
  for (int i = 0; i < pairs; i++) {
    fftw_mpi_execute_dft_r2c(s->fwd, s->grid, (fftw_complex *)s->grid);
    fftw_mpi_execute_dft_c2r(s->bwd, (fftw_complex *)s->grid, s->grid);
  }
  MPI_Barrier(susp_ctx_comm(s->ctx));
  return susp_wtime() - t0;
}
