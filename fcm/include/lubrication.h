/* Lubrication in the FCM mobility problem (METHOD.md sec. 1c-1d; seed sec. 2.1 eqs.
 * 2.1.12-2.1.16, sec. 6.2.1, eq. 6.2.7): the sparse pairwise correction R^L = taper (R_exact -
 * R_FCM) over neighbour pairs below the cut-off, the sphere-wall correction of a channel, and
 * the coupled solve
 *     u = M (F - R^L_UU u - f_0) + u_E,
 * u the disturbance velocities (U - U_inf, Omega - Omega_inf) [n][nd] (nd = 6 with rotation,
 * 3 without: then only the force-velocity blocks are used), M the FCM mobility with the
 * rigidity constraint eliminated (one stresslet CG per application), F the non-hydrodynamic
 * loads, f_0 the lubrication loads of the background flow (R^L_UE E_inf for pairs, R^L_w
 * (u_inf(Y) - U_wall) for walls) and u_E the FCM response to the flow. Route (docs/
 * lubrication.md): restarted GMRES on (I + M R^L) u = b, right-preconditioned by
 * (I + M_self R^L)^-1 = (M_self^-1 + R^L)^-1 M_self^-1, the sparse SPD matrix
 * M_self^-1 + R^L factored once per solve by CHOLMOD (fcm.lubrication_route = nested); or
 * the same problem as one GMRES over (u, S) together, one Stokes solve per iteration
 * (fcm.lubrication_route = saddle, fcm/lubrication/lub_solve.c, docs/accuracy_cost_fcm_
 * lubrication.md sec. 8); or the dense reference (LAPACK dgesv on the assembled (I + M R^L),
 * 6n mobility applications).
 *
 * Gaps: xi = (r - a_i - a_j) / abar, abar = (a_i + a_j)/2 (docs/conventions.md); pairs with
 * xi < xi_c are corrected. Unequal sizes: the pair's functions are those of size ratio
 * lambda = a_small / a_large (a table per distinct ratio, built on first use), and the
 * cut-off must satisfy xi_c abar <= 2 a_small, i.e. xi_c <= 4 lambda / (1 + lambda) (the
 * corrected gap never exceeds the small sphere's diameter: lambda = 0.25 allows 0.8).
 *
 * Sign convention (fcm/include/resistance.h): (F, T, S) on the fluid = R (U - U_inf,
 * Omega - Omega_inf, E_inf); E, S of the 22 x 22 pair blocks in the orthonormal basis.
 * Particles are replicated on every rank and every rank does the same work (same results).
 */
#ifndef SUSP_FCM_LUBRICATION_H
#define SUSP_FCM_LUBRICATION_H

#include "backend.h"
#include "channel.h"
#include "domain.h"

typedef struct fcm_lub fcm_lub;

typedef struct fcm_lub_params {
  double xi_c;         /* pair cut-off (seed 0.8) */
  double xi_p;         /* preconditioner's pair cut-off (> 0): only the pairs with xi < xi_p
                          enter K = M_self^-1 + R^L_UU, the operator keeps every pair below xi_c
                          (docs/lubrication.md); xi_p >= xi_c: every pair (the default, INFINITY;
                          the option fcm.lubrication_precond_cutoff sets it) */
  int table_nodes;     /* nodes of each size ratio's table (400) */
  int twin_kmax;       /* twin-multipole order of the exact functions (200) */
  double wall_delta_c; /* sphere-wall cut-off in (h - a)/a (0.8) */
  int wall_nodes;      /* FCM sphere-wall table nodes on [0, wall_delta_c] (9) */
  double tol;          /* GMRES: stop at |r| <= tol |b| */
  int max_iterations;  /* GMRES iterations (all restarts) */
  int restart;         /* GMRES restart length */
  int dense;           /* 1: the dense direct reference path instead of GMRES */
  int saddle;          /* 1: the one-level saddle-point GMRES (fcm_lub_solve); 0: nested */
  /* saddle route's start and fixed passes (fcm_lub_solve; docs/lubrication.md): */
  int warm_start;  /* FCM_LUB_WARM_* (fcm_lub_params_default: PREVIOUS; the option: LEAN) */
  int check_every; /* lean: a check solve (|b| and true-residual passes) at least every this many */
  int check_b;     /* lean: 1: |b| re-measured on every check solve; 0: only when the drive
                      changed or a particle moved by 0.1 radius since (docs/lubrication.md) */
  int hist_correct; /* 1: the history holds x + P^-1 r (r the residual GMRES stopped at) */
  int hist_force;   /* 1: the history holds K u (K = M_self^-1 + R^L of its configuration) and
                       the start is u0 = K^-1 y0 in the new one (y0 the extrapolated K u) */
  int hist_nodes;   /* extrapolate, lean: distinct solve times the start is fitted to (3) */
  int hist_degree;  /* its least-squares polynomial degree (2; nodes - 1 or more: interpolation) */
  int final_pass;   /* 1: every solve ends with the physical pass (a backend reading its grid) */
  int factor_reuse; /* 1: K's symbolic analysis is kept while its sparsity pattern (the pair list)
                       is unchanged; only the numeric factorisation is redone (the same factor) */
} fcm_lub_params;

/* fcm.lubrication_warm_start (the order of its choices). PREVIOUS: x0 = the previous solve's
 * (u, S); passes |b| + r0 + GMRES + physical. EXTRAPOLATE: x0 = the fit in time of the last
 * (hist_nodes) solves (lub_solve.c: degree hist_degree, the history corrected with hist_correct,
 * extrapolated in near-field loads with hist_force); the same passes. LEAN: that x0, and the
 * physical pass only on check solves (every check_every-th, and when the history or the drive
 * changed), the |b| pass there only when b_ref may be stale (check_b = 0) or on every check
 * (check_b = 1): otherwise GMRES stops at |r| <= tol |b_ref| and the motion is the iterate u. */
enum { FCM_LUB_WARM_PREVIOUS = 0, FCM_LUB_WARM_EXTRAPOLATE = 1, FCM_LUB_WARM_LEAN = 2 };
/* lean: the default check_every (fcm_lub_params_default; the cost model of fcm_resolution.c) */
enum { FCM_LUB_CHECK_EVERY = 16 };

void fcm_lub_params_default(fcm_lub_params *p);

/* The constrained FCM mobility the solve calls: loads [n][nd] (force, then torque when nd = 6;
 * on the fluid) -> disturbance velocities u [n][nd]. background = 1: with the case's flow
 * (strain, moving walls) and the stresslet warm start (the physical problem); 0: the
 * homogeneous linear map, fluid and walls at rest (the solver's own warm start untouched).
 * S (may be NULL) receives the FCM stresslets [n][5] (components), st the CG stats. */
typedef int (*fcm_lub_mobility_fn)(void *user, int background, const double *load, double *u,
                                   double *S, susp_solver_stats *st);

/* One Stokes solve of the grand FCM mobility, no rigidity constraint (the saddle route):
 * loads [n][nd] (force, then torque when nd = 6; on the fluid) and stresslets S [n][5]
 * (components; NULL: zero) -> disturbance velocities u [n][nd] and the envelope-averaged strain
 * rates E [n][5] (components). background = 1: with the case's flow and moving walls, E
 * including the background strain E_inf (so that E = 0 is the rigidity constraint); 0: fluid
 * and walls at rest. */
typedef int (*fcm_lub_pass_fn)(void *user, int background, const double *load, const double *S,
                               double *u, double *E);

/* What fcm_lub_solve calls: the constrained mobility (nested route, dense reference, no pair
 * active), the single pass (saddle route; NULL: the nested route whatever the parameter), their
 * user pointer, and the stresslets [n][5] (components) the saddle route starts from (NULL: 0;
 * the backends pass their solver's warm-start stresslets). */
typedef struct fcm_lub_fcm {
  fcm_lub_mobility_fn mob;
  fcm_lub_pass_fn pass;
  void *user;
  const double *S_warm;
  double time;       /* the state's time (the saddle route's extrapolation in time) */
  const double *pos; /* [n][3] positions (NULL: no extrapolation, the previous solve's x0) */
} fcm_lub_fcm;

int fcm_lub_create(susp_ctx *ctx, const fcm_lub_params *p, const susp_domain *dom, double mu,
                   fcm_lub **out);
void fcm_lub_destroy(fcm_lub **l);

/* Channel only: build the sphere-wall tables (exact, and the FCM one from the solver ch: 11
 * channel solves per node) for each distinct radius in radius [n]. Collective. */
int fcm_lub_setup_walls(fcm_lub *l, fcm_channel *ch, int n, const double *radius);

/* The correction for a configuration: neighbour pairs (minimum image in periodic directions),
 * their 22 x 22 blocks and, in a channel with walls set up, each particle's wall blocks.
 * einf [n][5] (components, NULL: none): background strain at each centre (a pair uses the
 * mean of its two). dwall [n][6] (NULL: walls at rest): u_inf(Y) - U_wall (and Omega_inf) the
 * wall blocks act on, bottom wall then top wall interleaved as [n][2][6]. gwall [n][2][3]
 * (NULL: no shear coupling): the shear vector A n of each wall (bottom, top; A_ij = du_i/dx_j
 * of the undisturbed flow at the wall point below / above the centre, n into the fluid), which
 * scales the sphere-wall shear coupling (Goldman, Cox & Brenner 1967b: exact - FCM, tapered;
 * susp_wall_shear_correction_side) added to the background loads. Gap <= 0: SUSP_ERR_OVERLAP. */
int fcm_lub_update(fcm_lub *l, int n, int nd, const double *pos, const double *radius,
                   const double *einf, const double *dwall, const double *gwall);

/* Pairs below the cut-off at the last update, and the smallest gap (pairs and walls). */
long fcm_lub_npairs(const fcm_lub *l);
double fcm_lub_min_gap(const fcm_lub *l);

/* 1 when the last update found a pair below the cut-off or a sphere near a wall. */
int fcm_lub_active(const fcm_lub *l);

/* f = R^L_UU u ([n][nd]). */
void fcm_lub_apply(const fcm_lub *l, const double *u, double *f);
/* f0 [n][nd]: the loads of the background flow (R^L_UE E_inf + wall terms, the walls' shear
 * coupling included). */
void fcm_lub_background(const fcm_lub *l, double *f0);
/* S^L [n][5] (components): lubrication stresslets R^L_SU u + R^L_SE E_inf (pairs). */
void fcm_lub_stresslets(const fcm_lub *l, const double *u, double *S);
/* The dense R^L_UU [n nd][n nd] (row-major), for tests and the dense path. */
void fcm_lub_dense(const fcm_lub *l, double *R);

/* The per-particle buffers of a backend's lubrication solve, views [cap][.] into one
 * allocation *buf that fcm_lub_buffers_reserve grows to n particles (*cap: particles it holds;
 * with_wall must be the same on every call for one *buf): F, u [6], force, torque, vel, omg [3],
 * S, SL, einf, warm [5], and dwall [12], gwall [6] when with_wall (else NULL). */
typedef struct fcm_lub_buffers {
  double *F, *u, *force, *torque, *vel, *omg, *S, *SL, *einf, *warm, *dwall, *gwall;
} fcm_lub_buffers;
int fcm_lub_buffers_reserve(susp_ctx *ctx, double **buf, int *cap, int n, int with_wall,
                            fcm_lub_buffers *v);

/* The coupled solve for the configuration of the last update: loads F [n][nd] (may be NULL:
 * zero) -> u [n][nd] (disturbance motion, consistent with the FCM solve of the final loads,
 * whose stresslets go to S [n][5] if not NULL) and the lubrication stresslets SL [n][5] (may be
 * NULL). st: GMRES iterations and reason.
 * Nested route (par.saddle = 0): GMRES on (I + M R^L) u = b, every application of M one
 * stresslet CG; residual = |u - M(F - R^L u - f0) - u_E| / |u| from the last, physical FCM
 * solve; cg_iterations (may be NULL): stresslet CG iterations of all the FCM solves.
 * Saddle route (par.saddle = 1 and fcm->pass): one GMRES over (u, S) together, each iteration
 * one Stokes solve (lub_solve.c); residual = the true relative residual of that system from the
 * last pass (par.warm_start = LEAN, on the solves that skip that pass: GMRES's own residual,
 * relative to |b_ref|, and u = the iterate instead of the pass's velocities); cg_iterations: 0
 * (no CG). passes (may be NULL): Stokes solves made (both routes:
 * the nested route's are counted from the CG iterations, 2 + iterations per CG that iterates).
 * Not converging is reported in st. */
int fcm_lub_solve(fcm_lub *l, const fcm_lub_fcm *fcm, const double *F, double *u, double *S,
                  double *SL, susp_solver_stats *st, long *cg_iterations, long *passes);

/* Smallest eigenvalue, over the table nodes below the cut-off and the size ratio lambda, of
 * D (M_self^-1 + R^L_UU) D for one pair (12 x 12, D = diag(M_self)^1/2; xi_c of l): the matrix
 * the preconditioner factors. Used by the positive-definiteness test. */
int fcm_lub_pair_precond_min_eig(fcm_lub *l, double lambda, double *min_eig, double *at_xi);

/* Smallest eigenvalue of D K D for the configuration of the last update (dense, m = n nd; small
 * n only), K = M_self^-1 + the pair blocks with xi < xi_p + the wall blocks: the matrix the
 * preconditioner factors; *nfactored: the pairs in it (of fcm_lub_npairs). Used by the
 * positive-definiteness test of the preconditioner's pair subset. */
int fcm_lub_precond_min_eig(fcm_lub *l, double *min_eig, long *nfactored);

#endif
