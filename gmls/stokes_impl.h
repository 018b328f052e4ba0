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
                                int cnt, double eps, double self, double *alpha, double *beta);

/* Surface divergence at surface point target from its cnt surface neighbours nbr (self
 * included): div_S v(x_target) = sum_j c[j] . v(x_nbr[j]) for a vector field v sampled at the
 * neighbours, by a weighted least-squares fit of degree deg in the tangent-plane coordinates
 * (stokes_neumann.c). c: [cnt][3]. */
int gmls_stokes_surface_div_weights(susp_ctx *ctx, const gmls_cloud *pts, int deg,
                                    gmls_kernel kernel, int kpow, int target, const int *nbr,
                                    int cnt, double *c);

#endif
