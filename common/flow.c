#include "flow.h"

#include <math.h>

/* ---- schedules ---------------------------------------------------------------------------
 * Square wave (seed §3.3, §4.2): the flow runs forward for half a period, then backward, and
 * each reversal at t_k = k T/2 (k = 1, 2, ...) is smoothed by a cosine transition of width
 * `smoothing` (Delta) centred on t_k. The start at t = 0 is half a transition (from rest), so
 * every half period [t_k, t_k+1] has the same shape g(u), u = t - t_k:
 *   g(u) = sin(pi u / Delta)           for 0 <= u <= Delta/2,
 *        = 1                           for Delta/2 <= u <= T/2 - Delta/2,
 *        = sin(pi (T/2 - u) / Delta)   for T/2 - Delta/2 <= u <= T/2,
 * s(t) = (-1)^k g(u): continuous, with a continuous first derivative. A half period accumulates
 * H = T/2 - Delta (1 - 2/pi); with normalise_strain the peak is raised by (T/2) / H so that
 * each half period accumulates exactly the nominal strain rate * T/2 (seed §4.2: gamma_0 =
 * gammadot T/2).
 * Sine: s(t) = sin(2 pi t / T); a half period accumulates T/pi, normalised by pi/2. */

static double square_shape(double u, double half, double delta) {
  if (delta <= 0.0) return 1.0;
  if (u < 0.5 * delta) return sin(M_PI * u / delta);
  if (u > half - 0.5 * delta) return sin(M_PI * (half - u) / delta);
  return 1.0;
}

/* Integral of g from 0 to u (0 <= u <= T/2). */
static double square_shape_integral(double u, double half, double delta) {
  if (delta <= 0.0) return u;
  const double ramp = delta / M_PI; /* integral of one smoothed ramp */
  if (u <= 0.5 * delta) return ramp * (1.0 - cos(M_PI * u / delta));
  if (u <= half - 0.5 * delta) return ramp + (u - 0.5 * delta);
  return ramp + (half - delta) + ramp * cos(M_PI * (half - u) / delta);
}

static double schedule_norm(const susp_flow *f) {
  if (!f->normalise_strain) return 1.0;
  if (f->schedule == SUSP_SCHEDULE_SQUARE) {
    const double half = 0.5 * f->period;
    return half / square_shape_integral(half, half, f->smoothing);
  }
  if (f->schedule == SUSP_SCHEDULE_SINE) return 0.5 * M_PI;
  return 1.0;
}

double susp_flow_schedule(const susp_flow *f, double t) {
  switch (f->schedule) {
  case SUSP_SCHEDULE_STEADY:
    return 1.0;
  case SUSP_SCHEDULE_SINE:
    return schedule_norm(f) * sin(2.0 * M_PI * t / f->period);
  case SUSP_SCHEDULE_SQUARE: {
    if (t < 0.0) return 0.0;
    const double half = 0.5 * f->period;
    const double k = floor(t / half);
    const double sign = fmod(k, 2.0) == 0.0 ? 1.0 : -1.0;
    return schedule_norm(f) * sign * square_shape(t - k * half, half, f->smoothing);
  }
  }
  return 1.0;
}

double susp_flow_schedule_integral(const susp_flow *f, double t) {
  switch (f->schedule) {
  case SUSP_SCHEDULE_STEADY:
    return t;
  case SUSP_SCHEDULE_SINE:
    return schedule_norm(f) * f->period / (2.0 * M_PI) * (1.0 - cos(2.0 * M_PI * t / f->period));
  case SUSP_SCHEDULE_SQUARE: {
    if (t <= 0.0) return 0.0;
    const double half = 0.5 * f->period;
    const double k = floor(t / half);
    const int odd = fmod(k, 2.0) != 0.0;
    /* complete half periods cancel in pairs: an odd count leaves one forward half period */
    const double whole = odd ? square_shape_integral(half, half, f->smoothing) : 0.0;
    const double part = square_shape_integral(t - k * half, half, f->smoothing);
    return schedule_norm(f) * (whole + (odd ? -part : part));
  }
  }
  return t;
}

/* ---- velocity fields ---------------------------------------------------------------------- */

static void box_centre(const susp_domain *dom, double c[3]) {
  for (int k = 0; k < 3; k++)
    c[k] = 0.5 * dom->length[k];
}

void susp_flow_velocity(const susp_flow *f, const susp_domain *dom, double t, const double x[3],
                        double u[3]) {
  u[0] = u[1] = u[2] = 0.0;
  const double s = susp_flow_schedule(f, t);
  const double H = dom->length[1];
  switch (f->kind) {
  case SUSP_FLOW_NONE:
    break;
  case SUSP_FLOW_COUETTE:
    u[2] = s * f->shear_rate * (x[1] - 0.5 * H);
    break;
  case SUSP_FLOW_POISEUILLE:
    u[2] = s * f->pressure_gradient / (2.0 * f->viscosity) * x[1] * (H - x[1]);
    break;
  case SUSP_FLOW_LINEAR: {
    /* about the box centre, so the box-averaged background velocity is zero */
    double c[3];
    box_centre(dom, c);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        u[i] += s * f->gradient[3 * i + j] * (x[j] - c[j]);
    break;
  }
  }
}

void susp_flow_gradient(const susp_flow *f, const susp_domain *dom, double t, const double x[3],
                        double g[9]) {
  for (int k = 0; k < 9; k++)
    g[k] = 0.0;
  const double s = susp_flow_schedule(f, t);
  const double H = dom->length[1];
  switch (f->kind) {
  case SUSP_FLOW_NONE:
    break;
  case SUSP_FLOW_COUETTE:
    g[3 * 2 + 1] = s * f->shear_rate;
    break; /* du_z/dy */
  case SUSP_FLOW_POISEUILLE:
    g[3 * 2 + 1] = s * f->pressure_gradient / (2.0 * f->viscosity) * (H - 2.0 * x[1]);
    break;
  case SUSP_FLOW_LINEAR:
    for (int k = 0; k < 9; k++)
      g[k] = s * f->gradient[k];
    break;
  }
}

void susp_flow_wall_speeds(const susp_flow *f, const susp_domain *dom, double t, double *u_bottom,
                           double *u_top) {
  double lo[3] = {0.0, 0.0, 0.0}, hi[3] = {0.0, dom->length[1], 0.0}, u[3];
  susp_flow_velocity(f, dom, t, lo, u);
  *u_bottom = u[2];
  susp_flow_velocity(f, dom, t, hi, u);
  *u_top = u[2];
}

double susp_flow_pressure_gradient(const susp_flow *f, double t) {
  return f->kind == SUSP_FLOW_POISEUILLE ? susp_flow_schedule(f, t) * f->pressure_gradient : 0.0;
}

double susp_flow_rate_scale(const susp_flow *f, const susp_domain *dom) {
  switch (f->kind) {
  case SUSP_FLOW_NONE:
    return 0.0;
  case SUSP_FLOW_COUETTE:
    return fabs(f->shear_rate);
  case SUSP_FLOW_POISEUILLE:
    return fabs(f->pressure_gradient) * dom->length[1] / (2.0 * f->viscosity);
  case SUSP_FLOW_LINEAR: {
    double m = 0.0;
    for (int k = 0; k < 9; k++)
      m = fmax(m, fabs(f->gradient[k]));
    return m;
  }
  }
  return 0.0;
}

int susp_flow_check(susp_ctx *ctx, const susp_flow *f, const susp_domain *dom) {
  const int channel = dom->kind == SUSP_DOMAIN_CHANNEL;
  SUSP_CHECK(ctx, !(f->kind == SUSP_FLOW_COUETTE || f->kind == SUSP_FLOW_POISEUILLE) || channel,
             SUSP_ERR_INPUT, "flow.kind %s needs a channel (domain.kind = channel)",
             f->kind == SUSP_FLOW_COUETTE ? "couette" : "poiseuille");
  SUSP_CHECK(ctx, f->kind != SUSP_FLOW_LINEAR || !channel, SUSP_ERR_INPUT,
             "flow.kind = linear is for periodic boxes; in a channel use couette or poiseuille");
  SUSP_CHECK(ctx, f->viscosity > 0.0, SUSP_ERR_INPUT, "flow.viscosity must be positive");
  if (f->kind == SUSP_FLOW_LINEAR) {
    const double tr = f->gradient[0] + f->gradient[4] + f->gradient[8];
    SUSP_CHECK(ctx, fabs(tr) <= 1e-12 * (1.0 + susp_flow_rate_scale(f, dom)), SUSP_ERR_INPUT,
               "flow.gradient must be traceless (incompressible): trace = %g", tr);
  }
  if (f->schedule != SUSP_SCHEDULE_STEADY) {
    SUSP_CHECK(ctx, f->period > 0.0, SUSP_ERR_INPUT,
               "flow.period must be positive for an oscillating schedule");
    SUSP_CHECK(ctx, f->smoothing >= 0.0 && f->smoothing <= 0.5 * f->period, SUSP_ERR_INPUT,
               "flow.smoothing = %g must lie in [0, period/2 = %g]", f->smoothing, 0.5 * f->period);
  }
  return SUSP_OK;
}
