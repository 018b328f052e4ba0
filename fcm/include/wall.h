/* Resistance of one rigid sphere near one no-slip plane wall (exact bispherical solutions,
 * their near-wall and far-field forms, a table), the FCM channel's own sphere-wall
 * resistance, and the sphere-wall lubrication correction (exact - FCM, tapered) for both walls
 * of a channel. Forms, sources and measured errors: docs/lubrication_wall.md.
 *
 * Sphere radius a, centre at height h above the wall, gap delta = (h - a) / a, viscosity mu.
 * n = unit wall normal pointing into the fluid (towards the sphere); U_par = U - (U.n) n.
 * Force F and torque T (about the centre) exerted by the fluid at rest on the sphere moving with
 * velocity U and angular velocity Omega:
 *   F = -6 pi mu a [f_n (U.n) n + f_tt U_par] - 8 pi mu a^2 f_rt (n x Omega),
 *   T = +8 pi mu a^2 f_rt (n x U) - 8 pi mu a^3 [f_nr (Omega.n) n + f_rr Omega_par],
 * i.e. (F, T) = -R (U, Omega) with R symmetric positive definite (susp_wall_matrix). In the
 * notation of Goldman, Cox & Brenner (1967, Chem. Eng. Sci. 22, 637; wall z = 0, motion along
 * x): f_tt = -F_x^t*, f_rt = T_y^t*, (4/3) f_rt = F_x^r* (reciprocity), f_rr = -T_y^r*;
 * O'Neill (1964): f_tt = F*, f_rt = G*; Brenner (1961): f_n = lambda; Jeffery (1915): f_nr.
 * All f -> 1 (f_rt -> 0) far from the wall. */
#ifndef SUSP_FCM_LUBRICATION_WALL_H
#define SUSP_FCM_LUBRICATION_WALL_H

#include "channel.h"
#include "context.h"

typedef enum susp_wall_func {
  SUSP_WALL_FN,  /* translation normal to the wall (Brenner 1961) */
  SUSP_WALL_FTT, /* translation parallel, drag (O'Neill 1964) */
  SUSP_WALL_FRT, /* translation-rotation coupling (O'Neill 1964 G*) */
  SUSP_WALL_FRR, /* rotation about an axis parallel to the wall (Dean & O'Neill 1963, corr.) */
  SUSP_WALL_FNR, /* rotation about the wall normal (Jeffery 1915) */
  SUSP_WALL_NFUNC
} susp_wall_func;

typedef struct susp_wall_values {
  double f[SUSP_WALL_NFUNC];
} susp_wall_values;

/* Name of function k ("f_n", ...). */
const char *susp_wall_func_name(susp_wall_func k);

/* ---- Exact solutions (fcm/lubrication/wall_exact.c) ---- */

/* Diagnostics of one exact evaluation. */
typedef struct susp_wall_exact_info {
  int nterms;    /* series terms / unknowns A_1..A_N of the parallel problems */
  double f_tr;   /* force coefficient of the rotating sphere, F_x^r* (3/4): equals f_rt by the
                    reciprocal theorem (GCB 1967 sec. 3.2); an independent check of both solves */
  double a1_rot; /* A_1 of the rotation problem (Dean & O'Neill 1963 eq. 27) */
} susp_wall_exact_info;

/* All five functions at gap delta > 0 from the bispherical series: Brenner's sum, O'Neill's
 * and Dean & O'Neill's three-term recurrences for A_n (solved with LAPACK dgtsv, A_{N+1} = 0)
 * and Jeffery's sum. nterms = 0: the default N = 40 / alpha + 40 (cosh alpha = 1 + delta),
 * enough for 1e-13 (docs/lubrication_wall.md, series convergence). info may be NULL. */
int susp_wall_exact(susp_ctx *ctx, double delta, int nterms, susp_wall_values *out,
                    susp_wall_exact_info *info);

/* Near-wall forms: the singular parts of Cox & Brenner (1967; f_n = 1/delta + (1/5) ln(1/delta)
 * + const) and GCB (1967 eqs. 2.65, 3.6, 3.7: -(8/15), -(1/10), -(2/5) ln delta), with the
 * order-one constants read from our series (the limit of exact - singular as delta -> 0,
 * converged to 1e-6 at delta = 1e-7; remainder O(delta ln delta)):
 *   f_n: 0.971281 (Cox & Brenner: 0.971264), f_tt: 0.954294 (GCB: 0.9588), f_rt: -0.192953
 *   (GCB: -0.1895), f_rr: 0.370892. GCB's constants are the regular parts at their matching
 *   point delta = 0.003202 (alpha = 0.08), not the limit (tests/validation/
 *   test_lubric_sphere_wall.c). f_nr = zeta(3) + (1/2) delta ln delta (from Jeffery's sum). */
#define SUSP_WALL_C_N 0.971281
#define SUSP_WALL_C_TT 0.954294
#define SUSP_WALL_C_RT (-0.192953)
#define SUSP_WALL_C_RR 0.370892
void susp_wall_asymptotic(double delta, susp_wall_values *out);

/* Method-of-reflections far field in s = a/h: f_n = 1/(1 - 9/8 s + 1/2 s^3) (9/8: Lorentz
 * 1907; the s^3 term of the reflection series, as quoted in Happel & Brenner 1965 sec. 7-4;
 * remainder O(s^4)), f_tt = 1/(1 - 9/16 s + 1/8 s^3 - 45/256 s^4 - 1/16 s^5) (Faxen 1923,
 * remainder O(s^6)), f_rt = (3/32) s^4 (the leading reflection term; confirmed by the series,
 * remainder -0.036 s^5), f_rr = 1 + (5/16) s^3 (GCB eq. 3.8, after Maude; remainder O(s^5)),
 * f_nr = 1 + (1/8) s^3 (the n = 2 term of Jeffery's sum; remainder O(s^6)). */
void susp_wall_far(double delta, susp_wall_values *out);

/* The singular part of each function, subtracted before tabulating: 1/delta + (1/5) ln(1/delta),
 * -(8/15) ln delta, -(1/10) ln delta, -(2/5) ln delta, 0. */
void susp_wall_singular(double delta, susp_wall_values *out);

/* Resistance r [6][6] (row-major, mu = 1, unknowns (U, Omega), loads (F, T) = -r (U, Omega))
 * of a sphere of radius a with wall normal n (unit, into the fluid) from the functions v. */
void susp_wall_matrix(const susp_wall_values *v, double a, const double n[3], double *r);

/* ---- Table of the exact functions (fcm/lubrication/wall_table.c) ---- */

typedef struct susp_wall_table susp_wall_table;

#define SUSP_WALL_TABLE_DMIN 1e-5
#define SUSP_WALL_TABLE_DMAX 10.0

/* Regular parts (exact - singular) at `nodes` points uniform in ln delta over [1e-5, 10];
 * 4-point Lagrange interpolation in ln delta (nodes = 0: 241; error in the doc). */
int susp_wall_table_create(susp_ctx *ctx, int nodes, susp_wall_table **out);
void susp_wall_table_destroy(susp_wall_table **t);
int susp_wall_table_nodes(const susp_wall_table *t);

/* Exact functions at any delta > 0: interpolated on the table; below 1e-5 the singular part
 * plus the regular part at the first node (the near-wall form with the series' own constants);
 * above 10 the series itself. */
int susp_wall_table_lookup(susp_ctx *ctx, const susp_wall_table *t, double delta,
                           susp_wall_values *out);

/* ---- Sphere held fixed near the wall in a shear flow (fcm/lubrication/wall_shear.c) ----
 * Goldman, Cox & Brenner (1967b, Chem. Eng. Sci. 22, 653; "GCB II"): the undisturbed flow
 * u = g d (d the distance from the wall, g the wall's shear vector, tangential), the sphere at
 * rest, centre at d = h = a (1 + delta). Force and torque of the fluid on the sphere:
 *   F = 6 pi mu a F^s*(delta) g h,   T = 8 pi mu a^3 T^s*(delta) (1/2) n x g
 * ((1/2) n x g is the flow's rotation; GCB's T = 4 pi mu a^3 gamma T^s*). F^s*, T^s* -> 1 far
 * from the wall. Values: GCB II's table (alpha = 3, 2, 1.5, 1, 0.5, 0.3, 0.1, 0.08 and contact,
 * cosh alpha = h/a; contact: O'Neill 1968, 1.7005 and 0.9440) and the far-field limit 1 at
 * s = a/h = 0, interpolated by a natural cubic spline in s (LAPACK dgtsv). NOT computed from
 * the bispherical series here: published values; their leave-one-out interpolation error and
 * the check against the far field (F^s* = 1 + (9/16) s, GCB II) in docs/lubrication_wall.md. */
#define SUSP_WALL_SHEAR_NODES 9
/* The published nodes: alpha [9] (0 = contact), F^s* [9], T^s* [9] (GCB II, table 3). */
void susp_wall_shear_published(const double **alpha, const double **fs, const double **ts);
/* F^s*, T^s* at gap delta >= 0 (0: contact). skip >= 0: the spline without published node
 * `skip` (for the leave-one-out error estimate); -1: all nodes. */
int susp_wall_shear_exact(susp_ctx *ctx, double delta, int skip, double *fs, double *ts);

/* ---- FCM sphere-wall resistance and the correction (fcm/lubrication/wall_fcm.c) ---- */

typedef struct susp_wall_fcm susp_wall_fcm;

/* Tabulate the FCM resistance r [6][6] of one sphere of radius a (stresslets = 1: rigidity
 * constraint imposed, E = 0 through the 5 stresslet unknowns, as the backend with the
 * stresslet effect; 0: force and torque only) at heights a (1 + delta_j) above the bottom wall of
 * the channel ch (set up as the case: grid, envelope tolerance, zero-flux mode), delta_j uniform
 * on [0, delta_c] (nodes >= 4), lateral position (x, z) = xz. Each node is 11 channel solves.
 * Collective over ch's communicator. */
int susp_wall_fcm_create(susp_ctx *ctx, fcm_channel *ch, double a, double delta_c, int nodes,
                         const double xz[2], int stresslets, susp_wall_fcm **out);
void susp_wall_fcm_destroy(susp_wall_fcm **t);

/* FCM resistance of one sphere, measured directly: r [6][6] at centre pos [3] (11 channel
 * solves with stresslets, 6 without; collective). Used to build the table and by tests. */
int susp_wall_fcm_measure(susp_ctx *ctx, fcm_channel *ch, double a, const double pos[3],
                          int stresslets, double *r);

/* Interpolated FCM resistance r [6][6] at gap 0 <= delta <= delta_c from the bottom wall
 * (4-point Lagrange in delta). */
int susp_wall_fcm_lookup(susp_ctx *ctx, const susp_wall_fcm *t, double delta, double *r);

/* Lubrication correction r [6][6] for the sphere at height y in the channel (radius and
 * channel of the FCM table): the sum over both walls of taper(delta) (R_exact - R_FCM) with
 * delta the gap to that wall, the seed's eq. 6.2.7 taper (susp_res_taper) over
 * [0.9, 1] delta_c, zero for delta >= delta_c. The top wall's FCM part is the bottom table
 * reflected (y -> H - y; the Chebyshev grid is symmetric). Added to the FCM resistance:
 * R = M_FCM^-1 + r. delta <= 0 at either wall: SUSP_ERR_OVERLAP. */
int susp_wall_correction(susp_ctx *ctx, const susp_wall_table *ex, const susp_wall_fcm *fcm,
                         double y, double *r);

/* One wall's part of susp_wall_correction (top = 0: y = 0, 1: y = H), r [6][6] overwritten;
 * the same SUSP_ERR_OVERLAP for a gap <= 0 to that wall. */
int susp_wall_correction_side(susp_ctx *ctx, const susp_wall_table *ex, const susp_wall_fcm *fcm,
                              double y, int top, double *r);
/* The FCM channel's own response to the same fixed sphere in the shear flow, measured with a
 * unit Couette flow of the channel ch (u_z = (y - H/2)) in the bottom wall's frame: the free
 * sphere's motion u_E (rigidity constraint imposed when stresslets) combined with r = R_FCM
 * (susp_wall_fcm_measure at pos): load = r u_E, the force and torque of the fluid on the sphere
 * held at rest relative to the bottom wall; phi[0] = load_z / (6 pi mu a h), phi[1] = load_x /
 * (8 pi mu a^3 / 2) (the F^s*, T^s* of FCM). load [6] may be NULL. Collective. */
int susp_wall_fcm_measure_shear(susp_ctx *ctx, fcm_channel *ch, double a, const double pos[3],
                                int stresslets, const double *r, double *load, double phi[2]);
/* Interpolated FCM shear functions phi [2] at gap 0 <= delta <= delta_c (as the resistance). */
int susp_wall_fcm_lookup_shear(susp_ctx *ctx, const susp_wall_fcm *t, double delta, double phi[2]);
/* The shear-coupling part of the correction for one wall (top = 0: y = 0, 1: y = H): g [3] the
 * wall's shear vector (A n, A_ij = du_i/dx_j of the undisturbed flow at the wall, n into the
 * fluid; its normal part is dropped), load [6] overwritten with the force and torque of the
 * fluid on the sphere (mu = 1, as susp_wall_matrix)
 *   taper(delta) [(F^s* - phi_0) 6 pi a h g_t, (T^s* - phi_1) 8 pi a^3 (1/2) n x g],
 * the FCM phi of the bottom table for either wall (reflection symmetry). The loads of the
 * undisturbed flow on a sphere at height y are then -R (u_inf(Y) - U_wall, Omega_inf) from
 * susp_wall_correction_side plus this. delta <= 0: SUSP_ERR_OVERLAP. */
int susp_wall_shear_correction_side(susp_ctx *ctx, const susp_wall_fcm *fcm, double y, int top,
                                    const double g[3], double *load);
/* Radius and cut-off delta_c of an FCM sphere-wall table. */
double susp_wall_fcm_radius(const susp_wall_fcm *t);
double susp_wall_fcm_cutoff(const susp_wall_fcm *t);

#endif
