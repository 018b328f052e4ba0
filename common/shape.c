#include "shape.h"

#include <math.h>

/* ---- sphere ------------------------------------------------------------------------------ */

static double sphere_signed_distance(const susp_shape *s, const double x[3]) {
  return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) - s->param[0];
}

/* Fibonacci (golden spiral) points: z_k = 1 - (2k + 1)/n, azimuth k * golden angle. The points
 * are equal-area to O(1/n) (Swinbank & Purser 2006), so every point carries weight 4 pi a^2/n;
 * smooth integrands converge at about O(n^-1) for odd moments and faster for even ones. */
static int sphere_sample(const susp_shape *s, int n, double *pts, double *nrm, double *w) {
  SUSP_CHECK(s->ctx, n >= 1, SUSP_ERR_INPUT, "surface sampling needs at least one point");
  const double a = s->param[0], golden = M_PI * (3.0 - sqrt(5.0));
  for (int k = 0; k < n; k++) {
    const double z = 1.0 - (2.0 * k + 1.0) / n, r = sqrt(fmax(0.0, 1.0 - z * z));
    const double phi = golden * k;
    const double u[3] = {r * cos(phi), r * sin(phi), z};
    for (int d = 0; d < 3; d++) {
      nrm[3 * k + d] = u[d];
      pts[3 * k + d] = a * u[d];
    }
    w[k] = 4.0 * M_PI * a * a / n;
  }
  return SUSP_OK;
}

static double sphere_volume(const susp_shape *s) {
  return 4.0 / 3.0 * M_PI * s->param[0] * s->param[0] * s->param[0];
}
static double sphere_area(const susp_shape *s) {
  return 4.0 * M_PI * s->param[0] * s->param[0];
}
static double sphere_bounding_radius(const susp_shape *s) {
  return s->param[0];
}

static const susp_shape_ops sphere_ops = {"sphere",      sphere_signed_distance,
                                          sphere_sample, sphere_volume,
                                          sphere_area,   sphere_bounding_radius};

int susp_shape_sphere(susp_ctx *ctx, double a, susp_shape *shape) {
  SUSP_CHECK(ctx, a > 0.0 && isfinite(a), SUSP_ERR_INPUT, "sphere radius %g must be positive", a);
  shape->ops = &sphere_ops;
  shape->ctx = ctx;
  shape->param[0] = a;
  shape->param[1] = shape->param[2] = shape->param[3] = 0.0;
  return SUSP_OK;
}

/* ---- dispatch ----------------------------------------------------------------------------- */

double susp_shape_signed_distance(const susp_shape *s, const double x[3]) {
  return s->ops->signed_distance(s, x);
}
int susp_shape_sample_surface(const susp_shape *s, int n, double *points, double *normals,
                              double *weights) {
  return s->ops->sample_surface(s, n, points, normals, weights);
}
double susp_shape_volume(const susp_shape *s) {
  return s->ops->volume(s);
}
double susp_shape_area(const susp_shape *s) {
  return s->ops->area(s);
}
