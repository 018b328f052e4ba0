/* The pipe domain of the GMLS Stokes cloud (gmls_stokes.h, gmls_box_pipe): a circular cylinder
 * wall of radius R about the line through the box centre along one axis, periodic along that
 * axis. The fluid points are the box lattice inside the cylinder (gmls/stokes_cloud.c filters
 * them with the container's signed distance R - rho); the wall points are rings on the cylinder
 * (this file). */
#include "stokes_impl.h"

#include <math.h>
#include <string.h>

/* Signed distance of y (relative to the container centre) to the cylinder: rho - R, rho the
 * distance from the axis (< 0 inside the pipe, i.e. in the fluid: the container convention). */
static double pipe_sdf(const double y[3], void *user) {
  const gmls_pipe *p = user;
  const int a = (p->axis + 1) % 3, b = (p->axis + 2) % 3;
  return sqrt(y[a] * y[a] + y[b] * y[b]) - p->radius;
}

int gmls_box_pipe(susp_ctx *ctx, const gmls_pipe *pipe, double length, gmls_box *box,
                  susp_shape *container) {
  SUSP_CHECK(ctx, pipe && pipe->axis >= 0 && pipe->axis < 3, SUSP_ERR_INPUT,
             "pipe axis must be 0, 1 or 2 (x, y, z)");
  SUSP_CHECK(ctx, pipe->radius > 0.0 && isfinite(pipe->radius), SUSP_ERR_INPUT,
             "pipe radius %g must be positive", pipe->radius);
  SUSP_CHECK(ctx, length > 0.0 && isfinite(length), SUSP_ERR_INPUT,
             "pipe period %g must be positive", length);
  memset(box, 0, sizeof(*box));
  for (int k = 0; k < 3; k++) {
    box->hi[k] = k == pipe->axis ? length : 2.0 * pipe->radius;
    box->container_centre[k] = 0.5 * box->hi[k];
  }
  const double br = sqrt(pipe->radius * pipe->radius + 0.25 * length * length);
  SUSP_CALL(ctx, susp_shape_sdf(ctx, pipe_sdf, (void *)pipe, br, container));
  box->container = container;
  box->pipe = pipe;
  return SUSP_OK;
}

int gmls_pipe_check(susp_ctx *ctx, const gmls_box *box) {
  const gmls_pipe *p = box->pipe;
  SUSP_CHECK(ctx, box->container && p->axis >= 0 && p->axis < 3 && p->radius > 0.0, SUSP_ERR_INPUT,
             "a pipe needs its container shape, an axis and a positive radius");
  for (int k = 0; k < 3; k++) {
    if (k == p->axis) continue;
    SUSP_CHECK(ctx,
               box->container_centre[k] - p->radius >= box->lo[k] - 1e-12 &&
                   box->container_centre[k] + p->radius <= box->hi[k] + 1e-12,
               SUSP_ERR_INPUT, "the pipe (radius %g about %c = %g) leaves the box", p->radius,
               "xyz"[k], box -> container_centre[k]);
  }
  return SUSP_OK;
}

/* Rings along the axis: n_ax = round(L / h) rings at the cell centres of the fluid lattice's
 * axial spacing, n_th = max(8, round(2 pi R / h)) points each, every other ring turned by half a
 * point. */
static void pipe_rings(const gmls_box *box, double h, int *n_ax, int *n_th) {
  const gmls_pipe *p = box->pipe;
  const double L = box->hi[p->axis] - box->lo[p->axis];
  *n_ax = (int)fmax(1.0, nearbyint(L / h));
  *n_th = (int)fmax(8.0, nearbyint(2.0 * M_PI * p->radius / h));
}

int gmls_pipe_wall_count(const gmls_box *box, double h) {
  int n_ax, n_th;
  pipe_rings(box, h, &n_ax, &n_th);
  return n_ax * n_th;
}

/* The wall points [n][3], their normals (radial, out of the fluid) and weights: each the exact
 * area 2 pi R L / n of its cell of the ring lattice (the midpoint rule in the axial direction and
 * the trapezoid rule in the angle: exact for the area, spectral for smooth periodic integrands). */
int gmls_pipe_wall_points(susp_ctx *ctx, const gmls_box *box, double h, int n, double *x,
                          double *nrm, double *w) {
  const gmls_pipe *p = box->pipe;
  int n_ax, n_th;
  pipe_rings(box, h, &n_ax, &n_th);
  SUSP_CHECK(ctx, n == n_ax * n_th, SUSP_ERR_INTERNAL, "pipe wall: %d points asked, %d made", n,
             n_ax * n_th);
  const int ax = p->axis, a = (ax + 1) % 3, b = (ax + 2) % 3;
  const double L = box->hi[ax] - box->lo[ax], R = p->radius;
  const double wq = 2.0 * M_PI * R * L / (double)n;
  int q = 0;
  for (int j = 0; j < n_ax; j++)
    for (int i = 0; i < n_th; i++, q++) {
      const double th = 2.0 * M_PI * (i + 0.5 * (j % 2)) / n_th, c = cos(th), s = sin(th);
      double *xq = x + 3 * (size_t)q, *nq = nrm + 3 * (size_t)q;
      xq[ax] = box->lo[ax] + (j + 0.5) * L / n_ax;
      xq[a] = box->container_centre[a] + R * c;
      xq[b] = box->container_centre[b] + R * s;
      nq[ax] = 0.0;
      nq[a] = c;
      nq[b] = s;
      w[q] = wq;
    }
  return SUSP_OK;
}
