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

/* ---- particle stress ------------------------------------------------------------------------
 * The particle contribution to the bulk stress, seed eqs. 2.1.19-2.1.21 (Batchelor 1970):
 *   sigma^p = (1/V) sum_i S_i + sigma^C,
 * S_i the hydrodynamic stresslet particle i exerts on the fluid: the solve's FCM stresslet plus
 * the lubrication stresslet (seed eq. 2.1.17; the FCM backends' motion output holds the sum),
 * convention S = +(20/3) pi mu a^3 E for a rigid sphere in strain E (docs/conventions.md), so a
 * dilute suspension in shear has sigma^p_yz = (5/2) phi mu gamma (Einstein). sigma^C is the
 * contact stress -(1/V) sum_pairs r_ij (x) F_ij (seed eq. 2.1.20; common/contact.c states the
 * sign), Pi = -(1/3) tr sigma^C (eq. 2.1.21). V = L_x L_y L_z (the channel: L_y = H). The
 * external-force dipole -(1/V) sum x_i F_ext,i is not included (not defined in a periodic box).
 * All tensors [3][3] row-major, axes x (vorticity), y (gradient), z (flow). */
typedef struct susp_diag_stress {
  double hydro[9];       /* (1/V) sum_i S_i, lubrication part included (traceless) */
  double lubrication[9]; /* (1/V) sum_i S^L_i: the lubrication part of hydro (0 if not given) */
  double contact[9];     /* sigma^C as given */
  double total[9];       /* sigma^p = hydro + contact */
  double pressure;       /* -(1/3) tr total = the contact pressure Pi (hydro is traceless) */
} susp_diag_stress;

/* stresslet: [n][5] (S11, S12, S13, S22, S23), S33 = -S11 - S22, or NULL (no stresslets: hydro
 * 0); stresslet_lub: [n][5] the lubrication part of stresslet, or NULL; contact_stress: [3][3]
 * or NULL (0). SUSP_ERR_INPUT for n < 0 or a domain of zero volume. */
int susp_diag_particle_stress(susp_ctx *ctx, const susp_domain *dom, int n, const double *stresslet,
                              const double *stresslet_lub, const double *contact_stress,
                              susp_diag_stress *out);

/* Relative viscosity, seed eqs. 2.2.5 / 6.3.3: mu_r = 1 + sigma^p_yz / (mu gamma), gamma the
 * shear rate du_z/dy of the background flow. Undefined (NAN) for gamma == 0 or mu <= 0. */
double susp_diag_relative_viscosity(const susp_diag_stress *s, double viscosity, double shear_rate);

#endif
