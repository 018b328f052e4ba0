/* Diagnostics of the particle phase: coordination number, wall-normal profiles of volume
 * fraction and phasic averages, mean displacement, radius of gyration.
 *
 * Profiles are over y in [0, L_y] (the wall-normal direction of a channel, or the box side of a
 * periodic domain, where spheres crossing y = 0 or L_y wrap around) in nbins bins of width
 * dy = L_y / nbins, edges y_k = k L_y / nbins. Bin values are EXACT bin averages: the area of the
 * cross-section of sphere i with the plane y, pi (a_i^2 - (y - y_i)^2) for |y - y_i| < a_i, is
 * integrated analytically over each bin, so sum_k phi_k dy / L_y equals the mean volume fraction
 * sum_i 4/3 pi a_i^3 / V to round-off. In a channel, the part of a sphere beyond a wall is not
 * counted (spheres should not cross walls). Time/ensemble averages <.> are the caller's: sum
 * the instantaneous profiles of phi and <g chi_p> separately, then divide (seed eq. 2.1.23).
 */
#ifndef SUSP_DIAGNOSTICS_H
#define SUSP_DIAGNOSTICS_H

#include "context.h"
#include "domain.h"

/* ---- contacts -------------------------------------------------------------------------------
 * Coordination number, seed section 5.1: C = (1/N_p) sum_i #{j : |x_i - x_j| < R_ref}.
 * Pairs come from a neighbour list: each unordered pair (i, j), i != j, listed once, with its
 * distance (or any separation measure, e.g. a gap) in dist; a pair is a contact when
 * dist < cutoff. dist == NULL: every listed pair is a contact. */

/* counts[i] = number of contacts of particle i. counts: [n], written. */
int susp_diag_contacts(susp_ctx *ctx, int n, int npairs, const int *pairs /* [npairs][2] */,
                       const double *dist /* [npairs] or NULL */, double cutoff,
                       int *counts /* [n] */);

/* Mean number of contacts per particle (0 for n == 0); counts ([n], may be NULL) as above. */
int susp_diag_coordination(susp_ctx *ctx, int n, int npairs, const int *pairs, const double *dist,
                           double cutoff, int *counts, double *mean);

/* Distribution of contact counts: hist[k] = number of particles with k contacts, k < maxc;
 * hist[maxc] = number with maxc or more. hist: [maxc + 1], written. */
int susp_diag_contact_histogram(susp_ctx *ctx, int n, const int *counts /* [n] */, int maxc,
                                int *hist /* [maxc + 1] */);

/* Brute-force pair list (O(n^2), small sets and tests): all pairs i < j with minimum-image
 * centre distance < cutoff. *pairs [*npairs][2] and *dist [*npairs] are allocated (susp_free). */
int susp_diag_pairs_brute(susp_ctx *ctx, const susp_domain *dom, int n,
                          const double *pos /* [n][3] */, double cutoff, int *npairs, int **pairs,
                          double **dist);

/* Smallest normalised gap over ALL pairs i < j (minimum image in the periodic directions):
 *   *gap = min (r_ij - a_i - a_j) / abar_ij,  abar_ij = (a_i + a_j) / 2
 * (the normalisation of the contact model, contact.h; negative for an overlap). Exact, as brute
 * force: a cell-list search lists the pairs with gap < g, g = 1, 4, 16, ... until one is found.
 * *found = 0 (and *gap = 0) when there is no pair (n < 2). pos: [n][3], radius: [n]. */
int susp_diag_min_gap(susp_ctx *ctx, const susp_domain *dom, int n, const double *pos,
                      const double *radius, double *gap, int *found);

/* ---- profiles across y ------------------------------------------------------------------- */

/* Volume fraction profile, seed eq. 5.1.1: phi_k = (1 / (L_x L_z dy)) sum_i
 * int_{bin k} pi (a_i^2 - (y - y_i)^2)_+ dy. phi: [nbins], written. */
int susp_diag_volume_fraction(susp_ctx *ctx, const susp_domain *dom, int n,
                              const double *pos /* [n][3] */, const double *radius /* [n] */,
                              int nbins, double *phi /* [nbins] */);

/* Phasic averages, seed eqs. 2.1.22-2.1.23, with the same exact bin integrals:
 * gchi[k][c] = (1 / (L_x L_z dy)) sum_i g[i][c] int_{bin k} area_i(y) dy  (<g chi_p>),
 * and, if gmean != NULL, gmean[k][c] = gchi[k][c] / phi_k where phi_k > 0, else 0  (<g>).
 * phi ([nbins], may be NULL) receives the volume fraction profile. Example: g = C^i (contact
 * counts) gives the coordination profile <C>(y) of seed section 3 (Fig. 3.13). */
int susp_diag_phasic_average(susp_ctx *ctx, const susp_domain *dom, int n,
                             const double *pos /* [n][3] */, const double *radius /* [n] */,
                             int ncomp, const double *g /* [n][ncomp] */, int nbins,
                             double *gchi /* [nbins][ncomp] */, double *gmean /* or NULL */,
                             double *phi /* [nbins] or NULL */);

/* gmean[k][c] = gchi[k][c] / phi[k] where phi[k] > 0, else 0 (for time-averaged sums). */
void susp_diag_phasic_divide(int nbins, int ncomp, const double *gchi /* [nbins][ncomp] */,
                             const double *phi /* [nbins] */, double *gmean /* [nbins][ncomp] */);

/* Bin edges y_k = k L_y / nbins, k = 0..nbins. edges: [nbins + 1], written. */
void susp_diag_profile_edges(const susp_domain *dom, int nbins, double *edges);

/* ---- displacements --------------------------------------------------------------------------
 * Positions must be unwrapped (not folded back into the periodic box). */

/* mean[d] = (1/n) sum_i (x_i - x0_i)_d; *msd = (1/n) sum_i |x_i - x0_i|^2 (zeros for n == 0). */
void susp_diag_displacement(int n, const double *pos0 /* [n][3] */, const double *pos /* [n][3] */,
                            double mean[3], double *msd);

/* Radius of gyration of the centres: sqrt((1/n) sum_i |x_i - x_c|^2), x_c the mean centre. */
double susp_diag_gyration_radius(int n, const double *pos /* [n][3] */);

#endif
