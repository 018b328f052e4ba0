/* Exact resistance functions of two rigid spheres in Stokes flow, and their FCM counterparts.
 *
 * Conventions (docs/resistance.md): lambda = a2/a1 (any lambda > 0; the library is tested for
 * lambda in [0.25, 4]), s = 2r/(a1+a2), gap xi = s - 2 = (r - a1 - a2)/((a1+a2)/2).
 * Normalisation and signs of Jeffrey & Onishi (1984) / Jeffrey (1992) / Kim & Karrila (1991)
 * ch. 11: A by 3 pi mu (a_a+a_b), B, G by pi mu (a_a+a_b)^2, C, H by pi mu (a_a+a_b)^3,
 * M by (5/6) pi mu (a_a+a_b)^3, so X11A, X11C, X11M -> 1 as xi -> infinity.
 * Member index: 11, 12, 21, 22 with f_21(lambda) = f_12(1/lambda), f_22(lambda) = f_11(1/lambda).
 */
#ifndef SUSP_FCM_RESISTANCE_H
#define SUSP_FCM_RESISTANCE_H

#include "context.h"

/* The scalar families, in the order of the JSON output of `susp resistance`. */
typedef enum susp_res_family {
  SUSP_RES_XA,
  SUSP_RES_YA,
  SUSP_RES_YB,
  SUSP_RES_XC,
  SUSP_RES_YC,
  SUSP_RES_XG,
  SUSP_RES_YG,
  SUSP_RES_YH,
  SUSP_RES_XM,
  SUSP_RES_YM,
  SUSP_RES_ZM,
  SUSP_RES_NFAMILY
} susp_res_family;

enum { SUSP_RES_11 = 0, SUSP_RES_12 = 1, SUSP_RES_21 = 2, SUSP_RES_22 = 3, SUSP_RES_NMEMBER = 4 };

/* One value per family and member; avail[f] is 0 for a family this build cannot compute. */
typedef struct susp_res_values {
  double v[SUSP_RES_NFAMILY][SUSP_RES_NMEMBER];
  int avail[SUSP_RES_NFAMILY];
} susp_res_values;

/* Name of family f ("XA", ...), and the key of a member ("X11A"). key needs 5 bytes. */
const char *susp_res_family_name(susp_res_family f);
void susp_res_key(susp_res_family f, int member, char key[8]);

/* ---- Twin-multipole numbers (lambda independent), built once from the recurrences ---- */

/* The P, V, Q numbers of Jeffrey & Onishi (1984) eqs. 3.6-3.7 (axisymmetric), 4.x (rotation
 * about the axis), 5.x (transverse) and Jeffrey (1992) (stresslet initial conditions), kept only
 * as the polynomials f_k(lambda) they define, for k <= kmax. */
typedef struct susp_res_twin susp_res_twin;

int susp_res_twin_create(susp_ctx *ctx, int kmax, susp_res_twin **out);
void susp_res_twin_destroy(susp_res_twin **twin);
int susp_res_twin_kmax(const susp_res_twin *twin);

/* Coefficient f_k(lambda) of member 11 or 12 (the literature's series f_k, Jeffrey-Onishi
 * tables): value = pref12 * sum_k f_k(lambda) (a1/(2r))^k over the member's parity.
 * Returns NAN for an unavailable family or k > kmax. */
double susp_res_twin_fk(const susp_res_twin *twin, susp_res_family f, int member, int k,
                        double lambda);

/* ---- Exact functions for one size ratio ---- */

typedef struct susp_res_pair susp_res_pair;

/* Coefficients c_m(lambda) and c_m(1/lambda) of every family, and the order-one constants. */
int susp_res_pair_create(susp_ctx *ctx, const susp_res_twin *twin, double lambda,
                         susp_res_pair **out);
void susp_res_pair_destroy(susp_res_pair **pair);
double susp_res_pair_lambda(const susp_res_pair *pair);

/* The regularised twin-multipole sums (singular parts summed in closed form, Jeffrey & Onishi
 * 1984 eq. 3.17 and analogues) at gap xi > 0, using the first nterms terms (0: all). */
int susp_res_pair_series(susp_ctx *ctx, const susp_res_pair *pair, double xi, int nterms,
                         susp_res_values *out);

/* The plain far-field twin-multipole series truncated after k = kmax (seed App. A.3 uses
 * kmax = 10, "far-field form"): pref * sum_{k <= kmax} f_k (a_ref/(2r))^k, no regularisation. */
double susp_res_far_series(const susp_res_twin *twin, susp_res_family f, int member, double lambda,
                           double xi, int kmax);

/* Lubrication asymptotics: pref * [h1/xi + h2 log(1/xi) + h3 xi log(1/xi)] + const. */
int susp_res_pair_asymptotic(susp_ctx *ctx, const susp_res_pair *pair, double xi,
                             susp_res_values *out);

/* The order-one constants of the asymptotic forms (as in seed Tables A.7-A.16, but in the
 * Jeffrey-Onishi normalisation and sign). */
void susp_res_pair_constants(const susp_res_pair *pair, susp_res_values *out);

/* Singular coefficients (h1, h2, h3) multiplying 1/xi, log(1/xi), xi log(1/xi) (prefactor
 * included) of family f, member m. */
void susp_res_singular(susp_res_family f, int member, double lambda, double h[3]);

/* Truncation estimate: |sum of the last 20 retained residual terms| at xi. */
double susp_res_pair_tail(const susp_res_pair *pair, susp_res_family f, int member, double xi);

/* Residual coefficient r_m = c_m - a_m of the regularised sum (0 off the member's parity). */
double susp_res_pair_residual(const susp_res_pair *pair, susp_res_family f, int member, int m);

/* ---- FCM counterparts (fcm/resistance_fcm.c) ---- */

/* FCM two-body resistance functions of spheres 1 (radius 1) and 2 (radius lambda) at gap xi
 * from the Gaussian closed forms, in the same normalisation and members as the exact ones.
 * stresslets = 1: with the rigidity (stresslet) constraint, as the solver; 0: monopole and
 * rotlet terms only (then G, H, M are unavailable and the stresslet rows are left out). */
int susp_res_fcm(susp_ctx *ctx, double lambda, double xi, int stresslets, susp_res_values *out);

/* ---- Two-body grand resistance matrix (fcm/resistance_matrix.c) ---- */

enum { SUSP_RES_MAT_N = 22 };

/* Assemble the grand resistance r [22][22] (row-major, mu = 1) of spheres 1 (radius a1) and
 * 2 (radius a2, lambda = a2/a1 as in v) with line of centres d (unit, from 1 to 2) from the
 * scalar functions v (Kim & Karrila tensor forms, METHOD.md sec. 1c). Unknowns per sphere
 * (U 3, Omega 3, E 5) -> (F 3, T 3, S 5); E is the imposed strain and E, S are coefficients
 * in the orthonormal basis (xy, xz, yz, (xx-yy)/sqrt2, (2zz-xx-yy)/sqrt6) (symmetric traceless,
 * Frobenius norm 1). Symmetric by construction. */
void susp_res_matrix(const susp_res_values *v, double a1, double a2, const double d[3], double *r);

/* The FCM grand resistance r [22][22] of radii 1 and lambda at gap xi, d = e_z, obtained
 * directly by inverting the 22 x 22 FCM pair mobility (same layout as susp_res_matrix). */
int susp_res_fcm_matrix(susp_ctx *ctx, double lambda, double xi, double *r);

/* The scalar functions read from a grand resistance r [22][22] (layout of susp_res_matrix,
 * radii 1 and lambda, d = e_z): the inverse of susp_res_matrix on its tensor forms. */
void susp_res_matrix_readout(const double *r, double lambda, susp_res_values *out);

/* Eigenvalues w [22] (ascending) of D r D, D = diag(ref)^(-1/2) (ref = NULL: r itself), and,
 * if z is not NULL, the eigenvectors z [22][22] (column k belongs to w[k], in the scaled
 * variables D^-1 x). r is symmetrised first. */
int susp_res_matrix_eig(susp_ctx *ctx, const double *r, const double *ref, double *w, double *z);

/* ---- Per-size-ratio tables and the lubrication correction (fcm/resistance_table.c) ---- */

typedef struct susp_res_table susp_res_table;

/* Tabulate the exact (regular part) and FCM functions of size ratio lambda on `nodes` points
 * uniform in ln(xi) over [1e-6, 4] (400 nodes: interpolation error in docs/resistance.md),
 * with lubrication cut-off xi_c for the correction. Built once per size ratio. */
int susp_res_table_create(susp_ctx *ctx, const susp_res_twin *twin, double lambda, double xi_c,
                          int nodes, susp_res_table **out);
void susp_res_table_destroy(susp_res_table **t);
double susp_res_table_lambda(const susp_res_table *t);
double susp_res_table_xi_max(const susp_res_table *t);

/* Interpolated exact and FCM functions and the correction taper(xi) (exact - FCM) at gap
 * 0 < xi <= 4 (below 1e-6 the regular part is held at its first node); any output may be NULL. */
int susp_res_table_lookup(susp_ctx *ctx, const susp_res_table *t, double xi, susp_res_values *exact,
                          susp_res_values *fcm, susp_res_values *corr);

/* Seed eq. 6.2.7 taper: 1 for xi <= 0.9 xi_c, 0 for xi >= xi_c, 1 - (3t^2 - 2t^3) between. */
double susp_res_taper(double xi, double xi_c);

#endif
