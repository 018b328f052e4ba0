/* Kernels shared by the FCM solvers (fcm/kernels_impl.h): envelope widths, FFT sizes and
 * plans, the dipole tensor and the basis of symmetric traceless tensors. */
#include <math.h>

#include "kernels_impl.h"

double fcm_sigma_monopole(double a) {
  return a / sqrt(M_PI);
} /* eq. 2.1.5 */
double fcm_sigma_dipole(double a) {
  return a / cbrt(6.0 * sqrt(M_PI));
} /* eq. 2.1.6 */

int fcm_fft_good_size(int target) {
  for (int m = target < 4 ? 4 : target;; m++) {
    if (m % 2) continue;
    int r = m;
    for (int f = 2; f <= 7; f++)
      while (r % f == 0)
        r /= f;
    if (r == 1) return m;
  }
}

int fcm_fft_plan(susp_ctx *ctx, fcm_fft *f, int rank, const int *n, int howmany, int measure,
                 const char *what) {
  SUSP_CHECK(ctx, rank == 2 || rank == 3, SUSP_ERR_INTERNAL, "FFT of rank %d", rank);
  MPI_Comm comm = susp_ctx_comm(ctx);
  fftw_mpi_init(); /* idempotent */
  ptrdiff_t nr[3], nc[3];
  for (int d = 0; d < rank; d++)
    nr[d] = nc[d] = n[d];
  nc[rank - 1] = n[rank - 1] / 2 + 1;
  f->alloc_local = fftw_mpi_local_size_many_transposed(rank, nc, howmany, FFTW_MPI_DEFAULT_BLOCK,
                                                       FFTW_MPI_DEFAULT_BLOCK, comm, &f->n0_local,
                                                       &f->n0_start, &f->n1_local, &f->n1_start);
  f->nlast_padded = 2 * (n[rank - 1] / 2 + 1);
  f->grid = fftw_alloc_real(2 * (size_t)(f->alloc_local > 0 ? f->alloc_local : 1));
  SUSP_CHECK(ctx, f->grid, SUSP_ERR_MEMORY, "cannot allocate the %s", what);
  const unsigned flags = measure ? FFTW_MEASURE : FFTW_ESTIMATE;
  fftw_complex *c = (fftw_complex *)f->grid;
  f->fwd =
      fftw_mpi_plan_many_dft_r2c(rank, nr, howmany, FFTW_MPI_DEFAULT_BLOCK, FFTW_MPI_DEFAULT_BLOCK,
                                 f->grid, c, comm, flags | FFTW_MPI_TRANSPOSED_OUT);
  f->bwd =
      fftw_mpi_plan_many_dft_c2r(rank, nr, howmany, FFTW_MPI_DEFAULT_BLOCK, FFTW_MPI_DEFAULT_BLOCK,
                                 c, f->grid, comm, flags | FFTW_MPI_TRANSPOSED_IN);
  SUSP_CHECK(ctx, f->fwd && f->bwd, SUSP_ERR_SYSTEM, "FFTW could not plan the %s", what);
  return SUSP_OK;
}

void fcm_fft_destroy(fcm_fft *f) {
  if (f->fwd) fftw_destroy_plan(f->fwd);
  if (f->bwd) fftw_destroy_plan(f->bwd);
  f->fwd = f->bwd = NULL;
  if (f->grid) fftw_free(f->grid);
  f->grid = NULL;
}

/* G = S + (1/2) eps . T (seed eq. 2.1.8 and METHOD.md §1): G_ij = S_ij + (1/2) eps_ijk T_k. */
void fcm_dipole_tensor(const double *T, const double *S, double G[9]) {
  for (int c = 0; c < 9; c++)
    G[c] = 0.0;
  if (S) {
    G[0] = S[0];
    G[1] = G[3] = S[1];
    G[2] = G[6] = S[2];
    G[4] = S[3];
    G[5] = G[7] = S[4];
    G[8] = -S[0] - S[3];
  }
  if (T) {
    G[1] += 0.5 * T[2];
    G[3] -= 0.5 * T[2];
    G[2] -= 0.5 * T[1];
    G[6] += 0.5 * T[1];
    G[5] += 0.5 * T[0];
    G[7] -= 0.5 * T[0];
  }
}

/* Coordinates c_a = T : B_a with T33 = -(T11 + T22) (basis in kernels_impl.h). */
void fcm_sym_to_basis(const double t[5], double c[5]) {
  c[0] = (t[0] - t[3]) / M_SQRT2;
  c[1] = 3.0 * (t[0] + t[3]) / sqrt(6.0);
  c[2] = M_SQRT2 * t[1];
  c[3] = M_SQRT2 * t[2];
  c[4] = M_SQRT2 * t[4];
}

void fcm_basis_to_sym(const double c[5], double t[5]) {
  const double r6 = sqrt(6.0);
  t[0] = c[0] / M_SQRT2 + c[1] / r6;
  t[3] = -c[0] / M_SQRT2 + c[1] / r6;
  t[1] = c[2] / M_SQRT2;
  t[2] = c[3] / M_SQRT2;
  t[4] = c[4] / M_SQRT2;
}
