/* The FCM backend in a channel (domain.kind = channel): fcm_backend.c dispatches here on the
 * domain kind. Internal to fcm/ (and its tests).
 *
 * Grid: x, z uniform with the periodic backend's spacing rule (h = fcm.grid_spacing, or
 * a_min / fcm.points_per_radius; N_d = the smallest even 2^a 3^b 5^c 7^d >= L_d / h);
 * y: fcm.chebyshev_points Gauss-Lobatto points, or by default N + 1 with N the smallest even
 * degree whose centre spacing (H_y / 2) sin(pi / N) is at most h (the channel centre then
 * samples a Gaussian as finely as x and z do; the walls are sampled more finely still).
 *
 * Mobility (fcm/channel.h for the operator): the background Couette / Poiseuille flow and its
 * schedule enter through the mean mode (wall speeds, G(t)), so the velocities returned include
 * it. Rigidity constraint (SUSP_EFFECT_STRESSLET): preconditioned CG on K S = e0 exactly as in
 * the periodic solver (fcm/fcm_stresslet.c), with K = -dE/dS the channel's strain response to
 * stresslets (walls at rest); the residual is the strain rate of the full solve. K is
 * symmetric up to the Clenshaw-Curtis quadrature of the readback (measured:
 * tests/validation/test_channel_backend.c), so plain CG is used. Warm-started from the
 * previous solve's stresslets. Timers: fcm.channel.spread, .solve, .interpolate,
 * .stresslet_cg. */
#ifndef SUSP_FCM_CHANNEL_BACKEND_H
#define SUSP_FCM_CHANNEL_BACKEND_H

#include "backend.h"
#include "channel.h"
#include "fcm.h"

typedef struct fcm_chan_backend fcm_chan_backend;

/* Checks of a channel scene (flow kinds, viscosity, fcm.* options). SUSP_ERR_INPUT. */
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
/* The strain response q = K p of stresslets p [n][5] (basis coordinates of fcm_sym_to_basis)
 * at positions pos, for tests of K's symmetry. Collective. */
int fcm_chan_backend_apply_K(fcm_chan_backend *b, int n, const double *pos, const double *radius,
                             const double *p, double *q);

#endif
