/* GMLS Stokes internals shared by gmls/stokes*.c. Never included from outside gmls/. */
#ifndef SUSP_GMLS_STOKES_IMPL_H
#define SUSP_GMLS_STOKES_IMPL_H

#include "gmls_stokes.h"

/* Weights of the boundary Poisson row (stokes_neumann.c): lap q*(x_i) = sum_k alpha[k] p_{nbr[k]}
 * + beta g for the fit of degree deg to the cnt neighbours nbr (self included) of boundary point
 * target and its Neumann datum g = n . grad p (n = pts->normal of target); self: the factor on
 * the square root of the kernel weight of the target's own sample. alpha: [cnt]. */
int gmls_stokes_neumann_weights(susp_ctx *ctx, const gmls_cloud *pts, const susp_domain *dom,
                                int deg, gmls_kernel kernel, int kpow, int target, const int *nbr,
                                int cnt, double eps, double self, const gmls_enrich *en,
                                double *alpha, double *beta);

/* The pipe domain (gmls/stokes_domain_pipe.c), called by gmls/stokes_cloud.c when box->pipe is
 * set: the geometry check, the wall-point count for spacing h and the wall points themselves
 * ([n][3] positions, [n][3] normals out of the fluid, [n] area weights). */
int gmls_pipe_check(susp_ctx *ctx, const gmls_box *box);
int gmls_pipe_wall_count(const gmls_box *box, double h);
int gmls_pipe_wall_points(susp_ctx *ctx, const gmls_box *box, double h, int n, double *x,
                          double *nrm, double *w);

/* A closed container (gmls_box.container, not a pipe; gmls/stokes_cloud.c): its wall points at
 * spacing h lie in the box and on the container's surface (SUSP_ERR_INPUT otherwise: the
 * container leaves the box, or its container_surface is not its wall). For the backend's options
 * (gmls/stokes_domain_shape.c), before any work. */
int gmls_container_check(susp_ctx *ctx, const gmls_box *box, double h);
/* gmls.container_radius of a pipe or vessel (what) across a cross-section whose half shorter
 * side is half: 0 gives half; larger is an input error naming the key (stokes_domain_shape.c). */
int gmls_container_radius(const susp_options *opts, double half, const char *what, double *R);

/* gmls.container = mesh | constriction (gmls/stokes_domain_shape.c): fill box (its container,
 * centred in the domain box) and *container from the case keys; h is the cloud spacing. Bad
 * input is an error naming the key (susp_options_error). The container shape owns memory for a
 * mesh: release it with susp_shape_release. */
int gmls_container_from_options(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                                double h, gmls_box *box, susp_shape *container);

#endif
