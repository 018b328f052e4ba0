/* Channel Stokes solver internals. Private to fcm/channel/ (only its objects have this folder
 * on their include path). */
#ifndef SUSP_FCM_CHANNEL_IMPL_H
#define SUSP_FCM_CHANNEL_IMPL_H

#include <stdint.h>

#include "channel.h"
#include "kernels_impl.h"

/* A particle's place on the visiting curve of spreading and interpolation (channel_fcm.c). */
typedef struct {
  uint64_t key;
  int index;
} susp_channel_order_key;

struct fcm_channel {
  susp_ctx *ctx;
  susp_domain dom;
  double mu;
  int set_up;
  int n[3];    /* Nx, Ny (= N + 1 Chebyshev points), Nz */
  int N;       /* Chebyshev degree Ny - 1 */
  double h[3]; /* L_x / Nx, 0, L_z / Nz */
  int nzp;     /* 2 (Nz / 2 + 1): padded z length of the real array */
  /* 2D r2c / c2r in (x, z), howmany = 3 Ny: real slab x in [fft.n0_start, + fft.n0_local),
   * transposed Fourier slab in the kz index (0..Nz/2) [fft.n1_start, + fft.n1_local);
   * fft.grid [n0_local][nzp][Ny][3] real, FFTW-owned */
  fcm_fft fft;
  fftw_plan dct; /* REDFT00 (DCT-I) in y of all local modes, in place on fft.grid; NULL when
                    this rank holds no Fourier mode */
  double *col;   /* [6][Ny] one mode: (component, re/im) columns; FFTW-owned */
  double *work;  /* [24 Ny + FCM_CHEB_HELM_WORK(N)] mode-solve scratch */
  double *helm;  /* [FCM_CHEB_HELM_PLAN(N)] the current mode's factored Helmholtz operator */
  double *y;     /* [Ny] nodes, ascending */
  double *w;     /* [Ny] Clenshaw-Curtis weights on [0, H] */
  int zero_flux; /* cancel the flow rate driven by the mean body force */
  double *hom;   /* [nk_local][Nx][2 Ny + 2] per mode: v_e, v_o, Dv_e(1), Dv_o(1)
                    of the influence matrix, filled by the first solve */
  int hom_ready;
  int narrow_dipoles; /* dipole-only passes use the dipole's support (channel.h) */
  /* Particle envelopes (channel_fcm.c). */
  double env_tol; /* Gaussians cut where exp(-r^2 / (2 sigma^2)) < env_tol */
  int ax_cap;     /* entries per axis in the scratch below */
  int *ax_idx;    /* [3][ax_cap] grid indices (x local to the slab) */
  double *ax_val; /* [3][3][ax_cap] per axis: monopole, dipole, dipole slope; then [4][3 ax_cap]
                     interpolation scratch (the row sums of one support, channel_fcm.c) */
  int ax_m[3];    /* entries in use per axis */
  int mom_cap;
  double *mom;                   /* [mom_cap][12] per particle: V (3), <grad u> (9) */
  susp_channel_order_key *order; /* [mom_cap] the visiting order of the particles */
};

/* Channel envelope scratch release (channel_fcm.c). */
void fcm_channel_envelope_free(fcm_channel *ch);

#endif
