/* Stokes flow in a channel: periodic in x and z, no-slip walls at y = 0 and y = H_y
 * (METHOD.md §1b; seed §2.1). Axes as in docs/conventions.md: x vorticity, y wall-normal,
 * z streamwise.
 *
 * Solves  mu lap u - grad p = -f,  div u = 0,  u = (0, 0, U_bottom(t)) at y = 0 and
 * (0, 0, U_top(t)) at y = H_y, with a mean pressure gradient G(t) = -dp/dz (Poiseuille), for a
 * body force f given on the grid. Discretisation: Fourier in x and z (FFTW r2c / c2r, planned
 * once at setup; FFTW-MPI slabs in x under MPI, transposed Fourier layout), Chebyshev in y on
 * the Gauss-Lobatto points y_j = (H_y / 2)(1 - cos(pi j / N)), j = 0..N (ascending).
 *
 * Per Fourier mode k = (kx, kz) != 0: velocity-vorticity form
 *   mu (D^2 - k^2)^2 v = i kx D f_x + i kz D f_z + k^2 f_y,   v = Dv = 0 at both walls,
 *   mu (D^2 - k^2) omega_y = -(i kz f_x - i kx f_z),           omega_y = 0 at both walls,
 * then u, w from continuity and omega_y (exactly divergence free). Each second-order
 * Helmholtz problem is solved by the Chebyshev integration method (unknowns: coefficients of
 * u''; Greengard 1991, SIAM J. Numer. Anal. 28, 1071): a diagonally dominant tridiagonal
 * system per parity plus one bordering unknown, so O(N) work and O(1)-conditioned for any k.
 * The fourth-order problem is two such solves with an influence matrix (Kleiser & Schumann
 * 1980) for the conditions Dv = 0: 6 Helmholtz solves per mode in all, O(N) per mode.
 * Mode k = 0 (mean flow): mu D^2 U = -<f> - G(t) e_z with the wall velocities as boundary
 * values, V = 0. Nyquist modes (kx = Nx/2, kz = Nz/2 for even sizes) are set to zero: their
 * odd-in-k couplings (i kx) have no real-valued representation.
 *
 * Grid layout (real, in place; force on entry to fcm_channel_solve, velocity on exit):
 *   grid[ix_local][iz][iy][c], ix_local < nx_local, iz < nzp = 2 (Nz / 2 + 1) (entries iz >= Nz
 *   are FFT padding), iy < Ny = N + 1, c < 3. Use fcm_channel_index for offsets.
 *
 * Lifecycle: fcm_channel_create -> fcm_channel_setup -> fcm_channel_solve (many) ->
 * fcm_channel_destroy(&ch). Collective over the context's communicator.
 */
#ifndef SUSP_FCM_CHANNEL_H
#define SUSP_FCM_CHANNEL_H

#include <stddef.h>

#include "backend.h"
#include "domain.h"
#include "fcm.h"
#include "flow.h"

typedef struct fcm_channel fcm_channel;

int fcm_channel_create(susp_ctx *ctx, fcm_channel **ch);

/* Grid sizes n = {Nx, Ny, Nz}: Nx, Nz Fourier points (>= 2), Ny Chebyshev-Gauss-Lobatto
 * points (>= 5). dom must be a channel. fft_measure: FFTW_MEASURE (1) or FFTW_ESTIMATE (0).
 * SUSP_ERR_INPUT for a periodic box or bad sizes. Collective. */
int fcm_channel_setup(fcm_channel *ch, const susp_domain *dom, double viscosity, const int n[3],
                      int fft_measure);

/* Solve in place: the grid holds f on entry and u on exit. flow (may be NULL: walls at rest,
 * no pressure gradient) gives the wall speeds susp_flow_wall_speeds(flow, dom, t) and the mean
 * pressure gradient susp_flow_pressure_gradient(flow, t). Collective. */
int fcm_channel_solve(fcm_channel *ch, const susp_flow *flow, double t);

/* Zero-flux option (default off): the mean pressure gradient is adjusted so that the mean
 * body force drives no net flow rate (x and z), as for particles in an unbounded slit; the
 * walls and the imposed schedule G(t) still act. Off: the mean force drives a flow rate
 * (fixed pressure gradient G(t)). */
void fcm_channel_set_zero_flux(fcm_channel *ch, int on);

/* The grid array (FFTW-owned) and its local slab: x indices [x_start, x_start + nx_local). */
double *fcm_channel_grid(fcm_channel *ch);
void fcm_channel_slab(const fcm_channel *ch, int *nx_local, int *x_start);
/* Global sizes {Nx, Ny, Nz}, spacings {L_x / Nx, -, L_z / Nz} (h[1] = 0: non-uniform). */
void fcm_channel_sizes(const fcm_channel *ch, int n[3], double h[3]);
/* Offset of component 0 of point (ix_local, iy, iz) in the grid. */
size_t fcm_channel_index(const fcm_channel *ch, int ix_local, int iy, int iz);
/* Zero the whole local grid (padding included). */
void fcm_channel_zero(fcm_channel *ch);
/* Wall-normal nodes y_j [Ny] (ascending, y_0 = 0, y_N = H_y) and Clenshaw-Curtis weights
 * [Ny] (sum_j w_j g(y_j) = int_0^H g dy, exact for polynomials of degree <= N). */
const double *fcm_channel_nodes(const fcm_channel *ch);
const double *fcm_channel_weights(const fcm_channel *ch);

void fcm_channel_destroy(fcm_channel **ch);

/* ---- FCM particles in the channel (channel_fcm.c) ------------------------------------
 * Gaussian envelopes Delta_M (sigma_M = a / sqrt(pi)) and Delta_D (sigma_D =
 * a / (6 sqrt(pi))^(1/3)) as products of 1D factors, cut where exp(-r^2 / (2 sigma^2)) <
 * envelope_tol (default 1e-12). In x and z: plain Gaussians on the uniform periodic grid.
 * In y (Chebyshev nodes, Clenshaw-Curtis weights w_j), wall treatment by renormalisation:
 * the part of a Gaussian beyond a wall is dropped and the 1D factors are corrected so that
 * their discrete moments are exact:
 *   monopole  sum_j w_j gM_j = 1 (the whole force reaches the fluid),
 *   dipole    sum_j w_j gD_j = 1,  sum_j w_j dD_j = 0,  sum_j w_j (y_j - Y) dD_j = -1,
 * where dD replaces the slope -(y - Y) gD / sigma_D^2 by alpha (that slope) + beta gD:
 * a dipole then exerts no net force and exactly its first moment G. Plain truncation would
 * lose up to 3.8% of a force at contact (the mass of a Gaussian beyond sqrt(pi) sigma) and
 * give a dipole a net force. Interpolation uses the same factors (V = int u Delta_M,
 * <grad u>_cj = int d_j u_c Delta_D = -int u_c d_j Delta_D, exact by parts since u = 0 on
 * the walls), so the mobility is the adjoint of spreading up to the quadrature.
 * With fcm_channel_set_narrow_dipoles(ch, 1) (default off), a spread without forces (force
 * NULL) or an interpolation without velocities (vel NULL) uses the narrower dipole support
 * (cut where the dipole Gaussian falls below the tolerance; a dipole's net force is then zero
 * only to that tolerance in x and z), as the periodic solver does in its stresslet
 * iterations. */
void fcm_channel_set_narrow_dipoles(fcm_channel *ch, int on);
/* Set the envelope truncation (0 < tol < 1). */
int fcm_channel_set_envelope_tol(fcm_channel *ch, double tol);
/* Add to the grid the force density of n particles: F Delta_M + G_cj d_j Delta_D with
 * G = S + (1/2) eps . T (seed eq. 2.1.1; G_xy += T_z / 2 ...). pos [n][3], radius [n],
 * force [n][3], torque [n][3], stresslet [n][5] (11, 12, 13, 22, 23); any load may be NULL.
 * Particles must lie inside the channel (a <= y <= H - a is not required here; 0 <= y <= H
 * is). SUSP_ERR_INPUT otherwise. */
int fcm_channel_spread(fcm_channel *ch, int n, const double *pos, const double *radius,
                       const double *force, const double *torque, const double *stresslet);
/* Envelope averages of the grid velocity: vel [n][3] = int u Delta_M, omega [n][3] =
 * (1/2) int (curl u) Delta_D, strain [n][5] = int e(u) Delta_D (deviatoric, components as
 * above); any output may be NULL. Reduced over ranks: the same on every rank. Collective. */
int fcm_channel_interp(fcm_channel *ch, int n, const double *pos, const double *radius, double *vel,
                       double *omega, double *strain);
/* Zero the grid, spread, solve with the flow at time t (flow may be NULL), interpolate. */
int fcm_channel_mobility(fcm_channel *ch, const susp_flow *flow, double t, int n, const double *pos,
                         const double *radius, const double *force, const double *torque,
                         const double *stresslet, double *vel, double *omega, double *strain);

/* ---- Chebyshev building blocks (exposed for tests) ---------------------------------- */
/* Solve (D^2 - lam) u = f on [-1, 1], u(1) = g_top, u(-1) = g_bottom, lam >= 0, by the
 * Chebyshev integration (tau) method: f [N+1] Chebyshev coefficients (0..N-2 used), u [N+1]
 * coefficients (degree N). work: [FCM_CHEB_HELM_WORK(N)] doubles. N >= 3. */
void fcm_cheb_helmholtz(int N, double lam, const double *f, double g_top, double g_bottom,
                        double *u, double *work);
/* The same in two parts, for many solves with one lam (one Fourier mode): factor the operator
 * into plan [FCM_CHEB_HELM_PLAN(N)] once (O(N)), then solve with work [N + 1] as scratch. */
#define FCM_CHEB_HELM_PLAN(N) (8 * ((size_t)(N) + 1) + 8)
#define FCM_CHEB_HELM_WORK(N) (FCM_CHEB_HELM_PLAN(N) + (size_t)(N) + 1)
void fcm_cheb_helm_factor(int N, double lam, double *plan);
void fcm_cheb_helm_solve(int N, const double *plan, const double *f, double g_top, double g_bottom,
                         double *u, double *work);
/* Refactor a plan that fcm_cheb_helm_factor filled for this N to another lam: the bands that do
 * not depend on lam are kept (the same plan as fcm_cheb_helm_factor(N, lam), bit for bit). */
void fcm_cheb_helm_refactor(int N, double lam, double *plan);
/* Two solves with one plan, f0 -> u0 and f1 -> u1, boundary values g0, g1 = {top, bottom}:
 * the same results as two fcm_cheb_helm_solve calls, the two sweeps interleaved (each is a
 * serial recurrence). work: [2 (N + 1)] doubles. u0, u1 must not overlap f0, f1. */
void fcm_cheb_helm_solve2(int N, const double *plan, const double *f0, const double *f1,
                          const double g0[2], const double g1[2], double *u0, double *u1,
                          double *work);
/* Coefficients of the derivative d/deta of the degree-N series a [N+1] into b [N+1]. */
void fcm_cheb_derivative(int N, const double *a, double *b);
/* Clenshaw-Curtis weights w [N+1] on [-1, 1] at the Gauss-Lobatto points. */
void fcm_cheb_cc_weights(int N, double *w);

/* ---- the FCM backend in a channel (channel_backend.c) ----------------------------------
 * fcm_backend_channel (fcm.h) is its ops table; the functions below are that backend's
 * operations, exposed for tests and benchmarks.
 *
 * Grid: x, z uniform with the periodic backend's spacing rule (h = fcm.grid_spacing, or
 * a_min / fcm.points_per_radius; N_d = the smallest even 2^a 3^b 5^c 7^d >= L_d / h);
 * y: fcm.chebyshev_points Gauss-Lobatto points, or by default N + 1 with N the smallest even
 * degree whose centre spacing (H_y / 2) sin(pi / N) is at most h (the channel centre then
 * samples a Gaussian as finely as x and z do; the walls are sampled more finely still).
 *
 * Mobility (the operator above): the background Couette / Poiseuille flow and its
 * schedule enter through the mean mode (wall speeds, G(t)), so the velocities returned include
 * it. Rigidity constraint (SUSP_EFFECT_STRESSLET): preconditioned CG on K S = e0 by the PCG
 * shared with the periodic solver (fcm/stresslet_pcg.c), with K = -dE/dS the channel's strain
 * response to stresslets (walls at rest); the residual is the strain rate of the full solve. K is
 * symmetric up to the Clenshaw-Curtis quadrature of the readback (measured:
 * tests/validation/test_channel_backend.c), so plain CG is used. Warm-started from the
 * previous solve's stresslets. Timers: fcm.channel.spread, .solve, .interpolate,
 * .stresslet_cg. */
typedef struct fcm_chan_backend fcm_chan_backend;

/* Checks of a channel scene (domain, flow kinds, viscosity, fcm.* options). SUSP_ERR_INPUT. */
int fcm_chan_backend_check(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts);
int fcm_chan_backend_setup(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                           fcm_chan_backend **b);
int fcm_chan_backend_mobility(fcm_chan_backend *b, const susp_state *state, const susp_loads *loads,
                              susp_motion *out);
/* Velocity of the last full solve, every stride-th point in x, y, z (the wall y = H_y always
 * included), into run.h5 /fields (susp_output_fields_write). Collective. */
int fcm_chan_backend_write_fields(fcm_chan_backend *b, susp_output *out, long long step,
                                  double time, int stride);
/* Warm-start stresslets: n counts particles ([n][5] components). */
int fcm_chan_backend_warm_get(const fcm_chan_backend *b, int *n, const double **values);
int fcm_chan_backend_warm_set(fcm_chan_backend *b, int n, const double *values);
void fcm_chan_backend_destroy(fcm_chan_backend **b);

/* The channel solver (grid of the last solve) and parameters, for tests and benchmarks. */
fcm_channel *fcm_chan_backend_channel(fcm_chan_backend *b);
/* Default Chebyshev points for a channel of height H and grid spacing h (rule above). */
int fcm_chan_default_points(double H, double h);
/* The strain response q = K p of stresslets p [n][5] (coordinates in the orthonormal basis of
 * symmetric traceless tensors, fcm/kernels_impl.h) at positions pos, for tests of K's
 * symmetry. Collective. */
int fcm_chan_backend_apply_K(fcm_chan_backend *b, int n, const double *pos, const double *radius,
                             const double *p, double *q);

#endif
