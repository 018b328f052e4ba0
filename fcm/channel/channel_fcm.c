/* FCM particles in the channel (fcm/channel.h): Gaussian envelopes on the uniform x, z grid
 * and the Chebyshev y grid, wall treatment by moment renormalisation, spreading and
 * envelope-weighted interpolation (seed eqs. 2.1.1, 2.1.3-2.1.10; METHOD.md §1, §1b). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "channel_impl.h"
#include "error.h"

enum { ENV_M = 0, ENV_D = 1, ENV_S = 2 }; /* monopole, dipole value, dipole slope */

static int *ax_idx(fcm_channel *ch, int d) {
  return ch->ax_idx + (size_t)d * ch->ax_cap;
}
static double *ax_val(fcm_channel *ch, int d, int kind) {
  return ch->ax_val + ((size_t)3 * d + kind) * ch->ax_cap;
}

void fcm_channel_set_narrow_dipoles(fcm_channel *ch, int on) {
  ch->narrow_dipoles = on != 0;
}

int fcm_channel_set_envelope_tol(fcm_channel *ch, double tol) {
  SUSP_CHECK(ch->ctx, tol > 0.0 && tol < 1.0, SUSP_ERR_INPUT,
             "envelope tolerance %g must lie in (0, 1)", tol);
  ch->env_tol = tol;
  return SUSP_OK;
}

static int reserve(fcm_channel *ch, int n) {
  susp_ctx *ctx = ch->ctx;
  if (!ch->ax_idx) {
    int cap = ch->n[0];
    for (int d = 1; d < 3; d++)
      cap = cap > ch->n[d] ? cap : ch->n[d];
    ch->ax_cap = cap;
    SUSP_CALL(ctx, susp_calloc(ctx, 3 * (size_t)cap, sizeof(int), &ch->ax_idx));
    SUSP_CALL(ctx, susp_calloc(ctx, 21 * (size_t)cap, sizeof(double), &ch->ax_val));
  }
  if (n > ch->mom_cap) {
    susp_free(&ch->mom);
    susp_free(&ch->order);
    SUSP_CALL(ctx, susp_calloc(ctx, 12 * (size_t)n, sizeof(double), &ch->mom));
    SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n, sizeof(susp_channel_order_key), &ch->order));
    ch->mom_cap = n;
  }
  return SUSP_OK;
}

void fcm_channel_envelope_free(fcm_channel *ch) {
  susp_free(&ch->ax_idx);
  susp_free(&ch->ax_val);
  susp_free(&ch->mom);
  susp_free(&ch->order);
  ch->ax_cap = ch->mom_cap = 0;
}

/* Support radius: the monopole's, or the (narrower) dipole's when only dipoles are spread or
 * read (stresslet iterations), as in the periodic solver (fcm_envelope.c). */
static double cut_radius(const fcm_channel *ch, double a, int mono) {
  const double sg = mono ? fcm_sigma_monopole(a) : fcm_sigma_dipole(a);
  return sg * sqrt(2.0 * log(1.0 / ch->env_tol));
}

static int wrap_index(long i, int n) {
  const long r = i % n;
  return (int)(r < 0 ? r + n : r);
}

/* Periodic axis d (0 or 2): factors at the grid points within the monopole cut radius of X,
 * folded onto the grid when the support is wider than the period. */
static void axis_periodic(fcm_channel *ch, int d, double X, double a, double rc) {
  const int n = ch->n[d];
  const double h = ch->h[d];
  const double sm = fcm_sigma_monopole(a), sd = fcm_sigma_dipole(a);
  int *idx = ax_idx(ch, d);
  double *gm = ax_val(ch, d, ENV_M), *gd = ax_val(ch, d, ENV_D), *sl = ax_val(ch, d, ENV_S);
  const int P = (int)ceil(2.0 * rc / h) + 1, fold = P >= n;
  const long i0 = (long)ceil((X - rc) / h);
  const int m = fold ? n : P;
  for (int p = 0; p < m; p++) {
    idx[p] = fold ? p : wrap_index(i0 + p, n);
    gm[p] = gd[p] = sl[p] = 0.0;
  }
  for (int p = 0; p < P; p++) {
    const double r = (double)(i0 + p) * h - X;
    const double vm = exp(-0.5 * r * r / (sm * sm)) / sqrt(2.0 * M_PI * sm * sm);
    const double vd = exp(-0.5 * r * r / (sd * sd)) / sqrt(2.0 * M_PI * sd * sd);
    const int k = fold ? wrap_index(i0 + p, n) : p;
    gm[k] += vm;
    gd[k] += vd;
    sl[k] -= r * vd / (sd * sd);
  }
  ch->ax_m[d] = m;
}

/* Keep the x entries of this rank's slab, as local indices. */
static void axis_restrict_slab(fcm_channel *ch) {
  int *idx = ax_idx(ch, 0);
  double *v[3] = {ax_val(ch, 0, 0), ax_val(ch, 0, 1), ax_val(ch, 0, 2)};
  const int lo = (int)ch->fft.n0_start, hi = lo + (int)ch->fft.n0_local;
  int m = 0;
  for (int p = 0; p < ch->ax_m[0]; p++) {
    if (idx[p] < lo || idx[p] >= hi) continue;
    idx[m] = idx[p] - lo;
    for (int q = 0; q < 3; q++)
      v[q][m] = v[q][p];
    m++;
  }
  ch->ax_m[0] = m;
}

/* Wall-normal axis: nodes within the cut radius of Y, factors renormalised so that their
 * Clenshaw-Curtis moments are exact (see channel.h). Returns the number of nodes. */
static int axis_wall(fcm_channel *ch, double Y, double a, double rc) {
  const int Ny = ch->n[1];
  const double sm = fcm_sigma_monopole(a), sd = fcm_sigma_dipole(a);
  const double *y = ch->y, *w = ch->w;
  int *idx = ax_idx(ch, 1);
  double *gm = ax_val(ch, 1, ENV_M), *gd = ax_val(ch, 1, ENV_D), *sl = ax_val(ch, 1, ENV_S);
  int m = 0;
  double sM = 0.0, sD = 0.0;
  for (int j = 0; j < Ny; j++) {
    const double r = y[j] - Y;
    if (fabs(r) > rc) continue;
    idx[m] = j;
    gm[m] = exp(-0.5 * r * r / (sm * sm));
    gd[m] = exp(-0.5 * r * r / (sd * sd));
    sl[m] = -r * gd[m] / (sd * sd);
    sM += w[j] * gm[m];
    sD += w[j] * gd[m];
    m++;
  }
  double t0 = 0.0, t1 = 0.0, g1 = 0.0;
  for (int p = 0; p < m; p++) {
    const double r = y[idx[p]] - Y, wp = w[idx[p]];
    gm[p] /= sM;
    gd[p] /= sD;
    sl[p] /= sD;
    t0 += wp * sl[p];
    t1 += wp * r * sl[p];
    g1 += wp * r * gd[p];
  }
  /* dD = alpha sl + beta gD with sum w dD = 0 and sum w (y - Y) dD = -1 */
  const double alpha = -1.0 / (t1 - t0 * g1), beta = -alpha * t0;
  for (int p = 0; p < m; p++)
    sl[p] = alpha * sl[p] + beta * gd[p];
  ch->ax_m[1] = m;
  return m;
}

/* Build the three axes for one particle (monopole support, or the dipole's if !mono: then
 * the monopole factors are cut short and must not be used); 0 if it does not touch this
 * rank's slab. */
static int support_build(fcm_channel *ch, const double pos[3], double a, int mono) {
  const double rc = cut_radius(ch, a, mono);
  axis_periodic(ch, 0, pos[0], a, rc);
  axis_restrict_slab(ch);
  if (ch->ax_m[0] == 0) return 0;
  axis_wall(ch, pos[1], a, rc);
  axis_periodic(ch, 2, pos[2], a, rc);
  return 1;
}

/* The grid row (ix_local, iz): [Ny][3] values (fcm_channel_index, inlined here). */
static double *grid_row(const fcm_channel *ch, int ix_local, int iz) {
  return ch->fft.grid + ((size_t)ix_local * ch->nzp + (size_t)iz) * 3 * (size_t)ch->n[1];
}

/* A support's row run is short (3 ny doubles, ~8 cache lines) and the next row's starts
 * 3 Ny doubles on: the hardware prefetchers do not see far enough, so each run began with
 * demand misses. The kernels ask for the run PREFETCH_ROWS rows ahead in their (x, z) order
 * (a hint only: no effect on the results). */
enum { PREFETCH_ROWS = 4, LINE_DOUBLES = 8 };
#if defined(__GNUC__)
#define SUSP_PREFETCH(p, write) __builtin_prefetch((p), (write), 3)
#else
#define SUSP_PREFETCH(p, write) ((void)(p))
#endif

/* The run of row r + PREFETCH_ROWS (r = a m_z + k over the support's m_x x m_z rows), if any:
 * its first value and length, else NULL. */
static const double *ahead_run(const fcm_channel *ch, int r, int *len) {
  const int mz = ch->ax_m[2], next = r + PREFETCH_ROWS;
  if (next >= ch->ax_m[0] * mz) return NULL;
  const int *ix = ch->ax_idx, *iy = ch->ax_idx + ch->ax_cap, *iz = ch->ax_idx + 2 * ch->ax_cap;
  *len = 3 * ch->ax_m[1];
  return grid_row(ch, ix[next / mz], iz[next % mz]) + 3 * (size_t)iy[0];
}

/* GCC on x86-64: an AVX2 (x86-64-v3) clone of the two particle kernels beside the baseline
 * one, chosen when the program loads (the build targets baseline x86-64). Contraction to
 * fused multiply-adds is off in ISO C mode, so both clones give the same results. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define SUSP_KERNEL_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
#endif
#ifndef SUSP_KERNEL_CLONES
#define SUSP_KERNEL_CLONES
#endif

/* f_c += F_c gM + G_cj dD_j over the support (loops x, z, y with y innermost). Per (x, z)
 * row the x and z factors are folded into the load first, dD_j = (s_x d_z d_y, d_x d_z s_y,
 * d_x s_z d_y): f_c += A_c m_y + B_c d_y + C_c s_y, three multiply-adds per component. */
SUSP_KERNEL_CLONES
static void spread_particle(fcm_channel *ch, const double F[3], const double G[9]) {
  if (ch->ax_m[1] == 0) return;
  const int *ix = ax_idx(ch, 0), *iy = ax_idx(ch, 1), *iz = ax_idx(ch, 2);
  const double *mx = ax_val(ch, 0, 0), *dx = ax_val(ch, 0, 1), *sx = ax_val(ch, 0, 2);
  const double *my = ax_val(ch, 1, 0), *dy = ax_val(ch, 1, 1), *sy = ax_val(ch, 1, 2);
  const double *mz = ax_val(ch, 2, 0), *dz = ax_val(ch, 2, 1), *sz = ax_val(ch, 2, 2);
  for (int a = 0; a < ch->ax_m[0]; a++)
    for (int k = 0; k < ch->ax_m[2]; k++) {
      double *row = grid_row(ch, ix[a], iz[k]);
      int len = 0;
      const double *ahead = ahead_run(ch, a * ch->ax_m[2] + k, &len);
      for (int q = 0; ahead && q < len + LINE_DOUBLES - 1; q += LINE_DOUBLES)
        SUSP_PREFETCH(ahead + (q < len ? q : len - 1), 1);
      const double am = mx[a] * mz[k], w0 = sx[a] * dz[k], w1 = dx[a] * dz[k], w2 = dx[a] * sz[k];
      double A[3], B[3], C[3];
      for (int c = 0; c < 3; c++) {
        A[c] = F[c] * am;
        B[c] = G[3 * c] * w0 + G[3 * c + 2] * w2;
        C[c] = G[3 * c + 1] * w1;
      }
      double *restrict p = row + 3 * (size_t)iy[0]; /* the y nodes are consecutive */
      for (int b = 0; b < ch->ax_m[1]; b++)
        for (int c = 0; c < 3; c++)
          p[3 * b + c] += A[c] * my[b] + B[c] * dy[b] + C[c] * sy[b];
    }
}

/* out[0..2] += sum w u_c gM, out[3 + 3c + j] += -sum w u_c dD_j (= <d_j u_c>), with the
 * quadrature weights h_x h_z w_y. The (x, z) sums come first, per value j = 3 b + c of the
 * support's y run: Q_m[j] = sum am u, Q_0 = sum w0 u, Q_1 = sum w1 u, Q_2 = sum w2 u over the
 * rows, with the row factors am = m_x m_z, w0 = s_x d_z, w1 = d_x d_z, w2 = d_x s_z (four
 * multiply-adds per value, independent across j, so they vectorise; per-row y sums would be
 * nine serial reductions); then the y sums with w_y m_y, w_y d_y, w_y s_y.
 * q: [4][3 ny] scratch for the Q. */
SUSP_KERNEL_CLONES
static void interp_particle(const fcm_channel *ch, double out[12], double *q) {
  const int *ix = ch->ax_idx, *iy = ch->ax_idx + ch->ax_cap, *iz = ch->ax_idx + 2 * ch->ax_cap;
  const size_t c3 = (size_t)ch->ax_cap;
  const double *mx = ch->ax_val, *dx = mx + c3, *sx = mx + 2 * c3;
  const double *my = mx + 3 * c3, *dy = mx + 4 * c3, *sy = mx + 5 * c3;
  const double *mz = mx + 6 * c3, *dz = mx + 7 * c3, *sz = mx + 8 * c3;
  const double hxz = ch->h[0] * ch->h[2];
  const int ny = ch->ax_m[1], n3 = 3 * ny;
  if (ny == 0) return;
  double *restrict qm = q, *restrict q0 = q + n3, *restrict q1 = q + 2 * n3,
                   *restrict q2 = q + 3 * n3;
  memset(q, 0, 4 * (size_t)n3 * sizeof(double));
  for (int a = 0; a < ch->ax_m[0]; a++)
    for (int k = 0; k < ch->ax_m[2]; k++) {
      /* the y nodes are consecutive: the row's support is one contiguous run */
      const double *restrict p = grid_row(ch, ix[a], iz[k]) + 3 * (size_t)iy[0];
      int len = 0;
      const double *ahead = ahead_run(ch, a * ch->ax_m[2] + k, &len);
      for (int l = 0; ahead && l < len + LINE_DOUBLES - 1; l += LINE_DOUBLES)
        SUSP_PREFETCH(ahead + (l < len ? l : len - 1), 0);
      const double am = mx[a] * mz[k], w0 = sx[a] * dz[k], w1 = dx[a] * dz[k], w2 = dx[a] * sz[k];
      for (int j = 0; j < n3; j++) {
        const double u = p[j];
        qm[j] += am * u;
        q0[j] += w0 * u;
        q1[j] += w1 * u;
        q2[j] += w2 * u;
      }
    }
  double acc[12] = {0};
  for (int b = 0; b < ny; b++) {
    const double w = ch->w[iy[b]], wm = w * my[b], wd = w * dy[b], ws = w * sy[b];
    for (int c = 0; c < 3; c++) {
      const int j = 3 * b + c;
      acc[c] += wm * qm[j];
      acc[3 + 3 * c] -= wd * q0[j];
      acc[4 + 3 * c] -= ws * q1[j];
      acc[5 + 3 * c] -= wd * q2[j];
    }
  }
  for (int l = 0; l < 12; l++)
    out[l] += hxz * acc[l];
}

/* Spreading and interpolation are bound by the latency of the grid rows a support touches
 * (a support is ~ 20^3 points, far larger than the caches' reach when particles come in
 * random order). Visiting the particles along a Morton (Z-order) curve of cells of the
 * support radius makes consecutive supports overlap, so most rows are still cached. */
static uint64_t spread_bits(uint64_t v) { /* 21 bits -> every third of 63 */
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

static int cmp_order_key(const void *a, const void *b) {
  const susp_channel_order_key *p = a, *q = b;
  return p->key < q->key ? -1 : p->key > q->key ? 1 : p->index - q->index;
}

/* ch->order [n]: the particle indices in Morton order of cells of the largest support radius. */
static void visit_order(fcm_channel *ch, int n, const double *pos, const double *radius) {
  double amax = 0.0;
  for (int i = 0; i < n; i++)
    amax = radius[i] > amax ? radius[i] : amax;
  const double cell = cut_radius(ch, amax > 0.0 ? amax : 1.0, 1);
  for (int i = 0; i < n; i++) {
    uint64_t c[3];
    for (int d = 0; d < 3; d++) {
      const double q = floor(pos[3 * i + d] / cell);
      c[d] = (uint64_t)(q < 0.0 ? 0.0 : q > 2097151.0 ? 2097151.0 : q);
    }
    ch->order[i].key = spread_bits(c[0]) << 2 | spread_bits(c[2]) << 1 | spread_bits(c[1]);
    ch->order[i].index = i;
  }
  qsort(ch->order, (size_t)n, sizeof *ch->order, cmp_order_key);
}

static int check_particles(fcm_channel *ch, int n, const double *pos, const double *radius) {
  susp_ctx *ctx = ch->ctx;
  SUSP_CHECK(ctx, ch->set_up, SUSP_ERR_INTERNAL, "channel particles before setup");
  SUSP_CHECK(ctx, n >= 0, SUSP_ERR_INPUT, "negative particle count %d", n);
  for (int i = 0; i < n; i++) {
    const double y = pos[3 * i + 1];
    SUSP_CHECK(ctx, radius[i] > 0.0 && y >= 0.0 && y <= ch->dom.length[1], SUSP_ERR_INPUT,
               "particle %d (y = %g, a = %g) is not inside the channel [0, %g]", i, y, radius[i],
               ch->dom.length[1]);
  }
  SUSP_CALL(ctx, reserve(ch, n));
  return SUSP_OK;
}

int fcm_channel_spread(fcm_channel *ch, int n, const double *pos, const double *radius,
                       const double *force, const double *torque, const double *stresslet) {
  SUSP_CALL(ch->ctx, check_particles(ch, n, pos, radius));
  const double zero[3] = {0, 0, 0};
  susp_timer_start(ch->ctx, "fcm.channel.spread");
  visit_order(ch, n, pos, radius);
  for (int o = 0; o < n; o++) {
    const int i = ch->order[o].index;
    if (!support_build(ch, pos + 3 * i, radius[i], force || !ch->narrow_dipoles)) continue;
    double G[9];
    fcm_dipole_tensor(torque ? torque + 3 * i : NULL, stresslet ? stresslet + 5 * i : NULL, G);
    spread_particle(ch, force ? force + 3 * i : zero, G);
  }
  susp_timer_stop(ch->ctx, "fcm.channel.spread");
  return SUSP_OK;
}

/* V, (1/2) curl and the deviatoric strain from the reduced moments (Gr_cj = <d_j u_c>). */
static void moments_to_motion(const double *mo, double *V, double *W, double *E) {
  const double *Gr = mo + 3;
  if (V)
    for (int c = 0; c < 3; c++)
      V[c] = mo[c];
  if (W) {
    W[0] = 0.5 * (Gr[7] - Gr[5]);
    W[1] = 0.5 * (Gr[2] - Gr[6]);
    W[2] = 0.5 * (Gr[3] - Gr[1]);
  }
  if (E) {
    const double tr = (Gr[0] + Gr[4] + Gr[8]) / 3.0;
    E[0] = Gr[0] - tr;
    E[1] = 0.5 * (Gr[1] + Gr[3]);
    E[2] = 0.5 * (Gr[2] + Gr[6]);
    E[3] = Gr[4] - tr;
    E[4] = 0.5 * (Gr[5] + Gr[7]);
  }
}

int fcm_channel_interp(fcm_channel *ch, int n, const double *pos, const double *radius, double *vel,
                       double *omega, double *strain) {
  susp_ctx *ctx = ch->ctx;
  SUSP_CALL(ctx, check_particles(ch, n, pos, radius));
  susp_timer_start(ctx, "fcm.channel.interpolate");
  memset(ch->mom, 0, 12 * (size_t)n * sizeof(double));
  visit_order(ch, n, pos, radius);
  for (int o = 0; o < n; o++) {
    const int i = ch->order[o].index;
    if (support_build(ch, pos + 3 * i, radius[i], vel || !ch->narrow_dipoles))
      interp_particle(ch, ch->mom + 12 * i, ch->ax_val + 9 * (size_t)ch->ax_cap);
  }
  if (n > 0) {
    const int rc =
        MPI_Allreduce(MPI_IN_PLACE, ch->mom, 12 * n, MPI_DOUBLE, MPI_SUM, susp_ctx_comm(ctx));
    SUSP_CHECK(ctx, rc == MPI_SUCCESS, SUSP_ERR_SYSTEM, "MPI_Allreduce failed (%d)", rc);
  }
  for (int i = 0; i < n; i++)
    moments_to_motion(ch->mom + 12 * i, vel ? vel + 3 * i : NULL, omega ? omega + 3 * i : NULL,
                      strain ? strain + 5 * i : NULL);
  susp_timer_stop(ctx, "fcm.channel.interpolate");
  return SUSP_OK;
}

int fcm_channel_mobility(fcm_channel *ch, const susp_flow *flow, double t, int n, const double *pos,
                         const double *radius, const double *force, const double *torque,
                         const double *stresslet, double *vel, double *omega, double *strain) {
  fcm_channel_zero(ch);
  SUSP_CALL(ch->ctx, fcm_channel_spread(ch, n, pos, radius, force, torque, stresslet));
  SUSP_CALL(ch->ctx, fcm_channel_solve(ch, flow, t));
  SUSP_CALL(ch->ctx, fcm_channel_interp(ch, n, pos, radius, vel, omega, strain));
  return SUSP_OK;
}
