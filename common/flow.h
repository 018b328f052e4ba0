/* Background flows and their time schedules.
 *
 * Axes (docs/conventions.md): x vorticity, y wall-normal / gradient, z streamwise.
 * - Couette (channel): u_z(y) = s(t) * gamma * (y - H_y/2), walls moving at -/+ gamma H_y / 2.
 * - Poiseuille (channel): u_z(y) = s(t) * G / (2 mu) * y (H_y - y), G = -dp/dz.
 * - Linear (periodic box, instantaneous mobility problems only): u_i = s(t) * A_ij x_j.
 * The schedule s(t) is 1 (steady), a smoothed square wave, or a sine (see flow.c).
 */
#ifndef SUSP_FLOW_H
#define SUSP_FLOW_H

#include "domain.h"

typedef enum susp_flow_kind {
  SUSP_FLOW_NONE = 0,
  SUSP_FLOW_COUETTE = 1,
  SUSP_FLOW_POISEUILLE = 2,
  SUSP_FLOW_LINEAR = 3
} susp_flow_kind;

typedef enum susp_schedule_kind {
  SUSP_SCHEDULE_STEADY = 0,
  SUSP_SCHEDULE_SQUARE = 1, /* +1 / -1 each half period, cosine-smoothed over `smoothing` */
  SUSP_SCHEDULE_SINE = 2    /* sin(2 pi t / T) */
} susp_schedule_kind;

typedef struct susp_flow {
  susp_flow_kind kind;
  double viscosity;         /* mu */
  double shear_rate;        /* Couette: gamma (peak of the schedule) */
  double pressure_gradient; /* Poiseuille: G = -dp/dz (peak of the schedule) */
  double gradient[9];       /* Linear: A [3][3] row-major, u_i = A_ij x_j */
  susp_schedule_kind schedule;
  double period;        /* T (square, sine) */
  double smoothing;     /* square: width of the cosine transition at each reversal */
  int normalise_strain; /* square/sine: scale the peak so each half period accumulates
                           exactly the nominal strain (rate * T / 2) */
} susp_flow;

/* Check a flow against its domain (Couette/Poiseuille need a channel, linear a periodic box,
 * smoothing below half a period...). SUSP_ERR_INPUT with the reason. */
int susp_flow_check(susp_ctx *ctx, const susp_flow *flow, const susp_domain *dom);

/* Schedule value s(t) (dimensionless; includes the normalisation factor). */
double susp_flow_schedule(const susp_flow *flow, double t);
/* Integral of s from 0 to t (exact, closed form). */
double susp_flow_schedule_integral(const susp_flow *flow, double t);

/* Background velocity u(x, t) [3] and its gradient du_i/dx_j [3][3] row-major. */
void susp_flow_velocity(const susp_flow *flow, const susp_domain *dom, double t, const double x[3],
                        double u[3]);
void susp_flow_gradient(const susp_flow *flow, const susp_domain *dom, double t, const double x[3],
                        double grad[9]);

/* Wall speeds at time t (channel): u_z at y = 0 and at y = H_y. */
void susp_flow_wall_speeds(const susp_flow *flow, const susp_domain *dom, double t,
                           double *u_bottom, double *u_top);

/* Mean pressure gradient G(t) = -dp/dz driving the flow at time t (Poiseuille; 0 otherwise). */
double susp_flow_pressure_gradient(const susp_flow *flow, double t);

/* Nominal strain rate scale (gamma for Couette, wall shear rate G H / (2 mu) for Poiseuille,
 * the norm of A for linear flows; 0 for none), used for reporting and contact force units. */
double susp_flow_rate_scale(const susp_flow *flow, const susp_domain *dom);

#endif
