/* Domain: a triply periodic box [0,L)^3, or a channel with no-slip walls at y = 0 and y = H_y,
 * periodic in x and z. Axes: x = vorticity (1), y = wall-normal (2), z = streamwise (3). */
#ifndef SUSP_DOMAIN_H
#define SUSP_DOMAIN_H

#include "context.h"

typedef enum susp_domain_kind {
  SUSP_DOMAIN_PERIODIC = 0,
  SUSP_DOMAIN_CHANNEL = 1
} susp_domain_kind;

typedef struct susp_domain {
  susp_domain_kind kind;
  double length[3]; /* L_x, H_y (channel height or box side), L_z */
  int periodic[3];  /* 1 where periodic: all three for a box; x and z for a channel */
} susp_domain;

/* Make a domain; lengths must be positive. */
int susp_domain_init(susp_ctx *ctx, susp_domain_kind kind, const double length[3],
                     susp_domain *dom);

/* Minimum-image displacement: d <- d shifted by whole periods into [-L/2, L/2] where periodic. */
void susp_domain_min_image(const susp_domain *dom, double d[3]);

/* Wrap a position into [0, L) in the periodic directions. */
void susp_domain_wrap(const susp_domain *dom, double x[3]);

/* Distance of a sphere centre y to the nearest wall (infinity for a periodic box). */
double susp_domain_wall_distance(const susp_domain *dom, const double x[3]);

/* 1 if a sphere of radius a at x lies inside (does not cross a wall); positions in the
 * periodic directions may be anywhere (they are wrapped). */
int susp_domain_contains(const susp_domain *dom, const double x[3], double a);

/* Volume of the domain. */
double susp_domain_volume(const susp_domain *dom);

#endif
