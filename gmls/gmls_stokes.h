/* Staggered GMLS Stokes flow with rigid bodies (seed §7.1.2, eqs. 7.1.5-7.1.7; METHOD.md §2).
 *
 * Point clouds: a box with no-slip walls on chosen faces (periodic in a direction with no wall
 * on either face) or a closed container shape (gmls_box.container), a jittered lattice of fluid
 * points, wall points with outward normals and
 * midpoint-rule weights, each body's surface from common/shape.h, fluid points inside a body or
 * closer than gap * h to a surface removed, optional refinement near bodies.
 *
 * Discretisation (unknowns u (3) and p at every point, V and Omega per body, one multiplier):
 *  fluid point i:   mu curlcurl_h u + grad_h p = f                (eq. 7.1.5; curl curl on the
 *                   div-free basis of degree m, grad p by scalar GMLS of degree m)
 *                   lap_h p + lambda = div f                       (eq. 7.1.6; staggered
 *                   Laplacian div_h grad_h of eqs. 7.1.3-7.1.4)
 *  wall point:      u = w(x) (background flow), and lap q* + lambda = div f where q* fits
 *                   the neighbours' p and the Neumann datum n . grad p = n . f - mu n .
 *                   curlcurl_h u (eq. 7.1.6) in one local least-squares problem
 *                   (gmls/stokes_neumann.c: plain collocation of the Neumann condition was
 *                   unstable, docs/gmls_stokes.md)
 *  body surface:    u = V + Omega x (x - X)                        (eq. 7.1.7) and the same
 *  free body:       sum_q w_q t_q + F = 0, sum_q w_q (x_q - X) x t_q + T = 0, with the
 *                   traction t = -p n + mu (grad u + grad u^T) n (pressure included; grad u on
 *                   the div-free basis), q over concentric control spheres in the fluid where
 *                   they fit, else over the body points (gmls/stokes.c, control_setup); held
 *                   body: V, Omega given.
 *  sum_i p_i = 0:   fixes the pressure constant (the exact null vector of the pressure rows);
 *                   its multiplier lambda absorbs the discrete Neumann incompatibility.
 * Global numbering: u of point i at 4 i + c, p at 4 i + 3, body b at 4 n + 6 b (V, Omega),
 * lambda at 4 n + 6 nb, and in the Hasimoto frame G at 4 n + 6 nb + 1 + c. Rows are numbered
 * like the unknowns.
 *
 * Hasimoto frame (a box without walls: periodic in x, y and z; seed §7.1.2 has walls only): u
 * is the periodic disturbance of the background flow (u0 + grad_u x, or wall_fn, evaluated at
 * the body points: u - V - Omega x r = -u_background), the total pressure is p + G . x with
 * the mean pressure gradient G as 3 more unknowns (+G in the momentum rows, -n . G in the
 * Neumann datum, -(G . r) n in each body's force and torque), and 3 more rows ask for zero mean
 * fluid velocity, sum over the fluid points of u_i / nfluid = 0 (equal weights: one lattice cell
 * per fluid point). V and Omega are then relative to the mean fluid velocity; the body force
 * is the total one (the -(G . r) n part included), so the fluid's momentum balance gives
 * G L^3 = sum of the applied forces. The stresslet is the disturbance's (the background
 * stress adds 2 mu E vol(body), which the backend adds).
 *
 * Usage: gmls_stokes_cloud_build(ctx, &box, bodies, nb, &copts, &cl);
 *        gmls_stokes_create(ctx, &st); gmls_stokes_setup(st, &cl, bodies, nb, &opts);
 *        gmls_stokes_solve(st, loads); gmls_stokes_body(st, b, &res); gmls_stokes_field(...);
 *        gmls_stokes_destroy(&st); gmls_stokes_cloud_free(&cl);
 */
#ifndef SUSP_GMLS_STOKES_H
#define SUSP_GMLS_STOKES_H

#include <stdio.h>

#include "backend.h"
#include "gmls.h"
#include "shape.h"

/* ---------------------------------------------------------------------------------------
 * Geometry */

/* Faces of the box, in the order of gmls_box.wall. */
enum {
  GMLS_FACE_XLO = 0,
  GMLS_FACE_XHI,
  GMLS_FACE_YLO,
  GMLS_FACE_YHI,
  GMLS_FACE_ZLO,
  GMLS_FACE_ZHI
};

typedef struct gmls_box {
  double lo[3], hi[3];
  int wall[6]; /* 1: no-slip wall on face 2k (lo) / 2k+1 (hi); a direction without walls is
                * periodic; a wall on one face only is an input error */
  /* A closed container instead of the box's faces (NULL: none): the fluid is the inside of this
   * shape placed at container_centre (its signed distance function decides inside, and the gap
   * to its wall), the wall points sample its surface (outward normals, i.e. out of the fluid,
   * and the shape's quadrature weights, about area / h^2 of them). wall[] must be all 0 and
   * [lo, hi] must contain the container; no direction is periodic. Borrowed. */
  const susp_shape *container;
  double container_centre[3];
  /* The container's wall points from this shape's surface sampling instead of the container's
   * own (NULL: the container's): for a container shape without a sampling, e.g. a user signed
   * distance (susp_shape_sdf) paired with a point set of its wall (susp_shape_point_set: exactly
   * its points, in the container's frame, i.e. relative to container_centre, normals out of the
   * fluid; docs/gmls_domains.md). Its points must lie on the container's zero level set (to
   * 1e-6 of the container's size: checked). Borrowed. */
  const susp_shape *container_surface;
  /* A pipe (gmls_box_pipe; NULL: none): the container is then the cylinder of this radius about
   * the line through container_centre along pipe->axis, and that direction is periodic (the
   * others are not); wall points are rings on the cylinder (gmls/stokes_domain_pipe.c).
   * Borrowed. */
  const struct gmls_pipe *pipe;
} gmls_box;

/* A circular pipe: axis 0, 1, 2 (x, y, z) and radius R. */
typedef struct gmls_pipe {
  int axis;
  double radius;
} gmls_pipe;

/* Make *box the pipe's periodic cell: [0, length] along the axis, [0, 2R] across, no walls,
 * the container (filled here: a signed-distance shape of the cylinder, rho - R) centred in the
 * box. pipe and container are borrowed by the box and must outlive every cloud built from it.
 * The pressure is periodic along the axis (zero pressure drop per period); drive a flow with a
 * body force (gmls_stokes_opts.force_fn). */
int gmls_box_pipe(susp_ctx *ctx, const gmls_pipe *pipe, double length, gmls_box *box,
                  susp_shape *container);

typedef struct gmls_body {
  const susp_shape *shape; /* body frame (borrowed) */
  double centre[3];        /* X */
  double rot[9];           /* body-to-world rotation, row-major; all zero means identity */
  int held;                /* 0: free (force and torque given), 1: held (velocity given) */
  int nsurf;               /* surface points; 0: about area / h_s^2 with h_s the surface spacing */
} gmls_body;

typedef struct gmls_cloud_opts {
  double h;            /* target spacing away from bodies */
  double jitter;       /* lattice jitter as a fraction of the spacing, in [0, 0.9) */
  unsigned long seed;  /* jitter seed */
  double gap;          /* remove fluid points closer than gap * (local spacing) to a surface */
  double refine_h;     /* spacing at the body surfaces (0 or >= h: no refinement) */
  double refine_width; /* spacing grows linearly from refine_h at a surface to h at this
                        * distance from it */
  int symmetric;       /* 1: the jitter is a function of the cell, symmetric under the rotation
                        * by pi about the z axis through the box centre (gmls/stokes_cloud.c,
                        * cell_jitter; with two bodies that the rotation swaps, and their frames
                        * turned alike, the cloud is symmetric); 0 (default): sequential draws */
} gmls_cloud_opts;

/* h = 0.1, jitter 0.3, seed 1, gap 0.5, no refinement. */
void gmls_cloud_opts_default(gmls_cloud_opts *o);

typedef enum gmls_point_kind {
  GMLS_PT_FLUID = 0,
  GMLS_PT_WALL = 1,
  GMLS_PT_BODY = 2
} gmls_point_kind;

typedef struct gmls_stokes_cloud {
  gmls_cloud pts; /* all points: fluid [0, nfluid), walls [nfluid, nfluid + nwall), then
                   * body b's surface at [body_ptr[b], body_ptr[b+1]); normal and area are
                   * zero for fluid points */
  int nfluid, nwall, nbodies;
  int *body_ptr;   /* [nbodies + 1] */
  int nremoved;    /* lattice points removed inside or too close to a body */
  int nrefined;    /* fluid points added by the refinement */
  susp_domain dom; /* periodic directions (kind PERIODIC with periodic[k] = 0 along walls) */
  int periodic;    /* 1 if any direction is periodic (dom applies) */
  gmls_box box;
} gmls_stokes_cloud;

/* Build the cloud. Errors (SUSP_ERR_INPUT): a wall on one face only, a body crossing a wall,
 * too few points. Deterministic for a given seed. */
int gmls_stokes_cloud_build(susp_ctx *ctx, const gmls_box *box, const gmls_body *bodies, int nb,
                            const gmls_cloud_opts *o, gmls_stokes_cloud *cl);
void gmls_stokes_cloud_free(gmls_stokes_cloud *cl);
gmls_point_kind gmls_stokes_point_kind(const gmls_stokes_cloud *cl, int i);

/* ---------------------------------------------------------------------------------------
 * Linear systems: the assembly hands its local rows to a solver behind this interface. */

/* Rows [row0, row0 + nlocal) of an nglobal x nglobal system, CSR with global columns (sorted,
 * no duplicates within a row), and the right-hand side of those rows. field[r] tags each local
 * row/unknown (GMLS_FIELD_*) for block preconditioners (same numbering for rows and unknowns). */
enum {
  GMLS_FIELD_VELOCITY = 0,
  GMLS_FIELD_PRESSURE = 1,
  GMLS_FIELD_BODY = 2,
  GMLS_FIELD_MULTIPLIER = 3
};

typedef struct gmls_linsys {
  long long nglobal, row0;
  int nlocal;
  long long nnz_local;
  long long *rowptr; /* [nlocal + 1] */
  long long *col;    /* [rowptr[nlocal]] global column indices */
  double *val;       /* [rowptr[nlocal]] */
  double *rhs;       /* [nlocal] */
  int *field;        /* [nlocal] GMLS_FIELD_* */
  /* The geometry behind the numbering, for the iterative solver's coordinate partition
   * (gmls.solver.partition; borrowed from the cloud, the same on every rank; xyz NULL: not
   * given): unknowns 4 i .. 4 i + 3 are point i's (i < npoints), 4 npoints + 6 b .. + 5 body b's,
   * the rest (the multiplier, the Hasimoto frame) global. */
  int npoints;
  const double *xyz; /* [npoints][3] point positions */
  int nbodies;
  const int *body_ptr; /* [nbodies + 1] body b's surface points [body_ptr[b], body_ptr[b+1]) */
} gmls_linsys;

typedef struct gmls_solve_stats {
  int iterations;  /* 0 for a direct solve */
  double residual; /* ||b - A x|| / ||b|| of the returned solution (computed here) */
  susp_solver_reason reason;
  double t_setup; /* factorisation / preconditioner set-up, s */
  double t_solve; /* solve, s */
} gmls_solve_stats;

/* A linear solver: solve the distributed system, writing the local part of x [nlocal]
 * (collective over the context's communicator). */
typedef int (*gmls_linsolve_fn)(susp_ctx *ctx, const gmls_linsys *sys, double *x, void *user,
                                gmls_solve_stats *stats);

typedef enum gmls_solver_kind {
  GMLS_SOLVER_DIRECT = 0,   /* UMFPACK on rank 0 (rows gathered, solution broadcast) */
  GMLS_SOLVER_ITERATIVE = 1 /* the solver set by gmls_stokes_set_solver (Trilinos bridge) */
} gmls_solver_kind;

/* The serial direct reference solver (SuiteSparse UMFPACK), as a gmls_linsolve_fn. user: NULL,
 * or a gmls_umfpack_cache that keeps the LU factors between calls: a call whose gathered matrix
 * equals the kept one (size and a 64-bit checksum of its arrays) only solves (t_setup = 0). */
int gmls_linsolve_umfpack(susp_ctx *ctx, const gmls_linsys *sys, double *x, void *user,
                          gmls_solve_stats *stats);
typedef struct gmls_umfpack_cache gmls_umfpack_cache;
int gmls_umfpack_cache_create(susp_ctx *ctx, gmls_umfpack_cache **c);
void gmls_umfpack_cache_destroy(gmls_umfpack_cache **c);

/* ---------------------------------------------------------------------------------------
 * The Stokes object */

/* Background flow on the walls (and a body force density in the fluid). */
typedef void (*gmls_vec_fn)(const double x[3], double out[3], void *user);
/* Body force density f(x) and its divergence. */
typedef void (*gmls_force_fn)(const double x[3], double f[3], double *divf, void *user);

/* Enrichment of the stencils near sphere bodies with the Stokes singularities at their centres
 * (gmls/enrich.c, gmls.h gmls_enrich): none; velocity: the div-free fits (momentum rows, the
 * Neumann datum, the traction) get the Stokeslet, potential dipole and rotlet of the body;
 * stokes: also the pressure fits (grad p, the staggered Laplacian, the Neumann fit, the control
 * spheres' pressure) the Stokeslet pressure. Sphere and prolate-spheroid bodies are enriched
 * (gmls/enrich.c: point and line centres); other shapes keep polynomial fits. */
typedef enum gmls_enrich_mode {
  GMLS_ENRICH_NONE = 0,
  GMLS_ENRICH_VELOCITY = 1,
  GMLS_ENRICH_STOKES = 2,
  GMLS_ENRICH_STOKES_STRAIN = 3 /* stokes plus the stresslet, potential quadrupole and the
                                 * stresslet pressure (gmls_enrich.strain) */
} gmls_enrich_mode;

typedef struct gmls_stokes_opts {
  double mu;            /* viscosity */
  int degree;           /* m of all three reconstructions (div-free 1..4) */
  double support_scale; /* neighbour counts = scale x the defaults of gmls_params_default */
  gmls_kernel kernel;
  int kernel_power;
  double u0[3]; /* wall velocity u = u0 + G x, G = grad_u [3][3] row-major */
  double grad_u[9];
  gmls_vec_fn wall_fn;    /* if set, the wall velocity instead of u0 + G x */
  gmls_force_fn force_fn; /* optional body force density in the fluid */
  void *user;             /* for wall_fn, force_fn */
  gmls_solver_kind solver;
  int nthreads;            /* stencil threads (0: OpenMP default) */
  double max_cond;         /* largest accepted local condition estimate (gmls.max_condition; 0: the
                            * GMLS default of gmls_params_default); a fit above it is an input error
                            * naming the point */
  int bc_degree;           /* degree of the div-free fit of the Neumann datum n . curlcurl_h u at
                            * boundary points (0: degree) */
  int bc_kernel_power;     /* kernel power of that fit and of the boundary Neumann fit (0:
                            * kernel_power) */
  gmls_enrich_mode enrich; /* singular enrichment near sphere / prolate bodies (default none) */
  double enrich_band;      /* stencils whose target lies within enrich_band * h of a sphere's
                            * surface are enriched, h = (box volume / fluid points)^(1/3)
                            * (0: 3; default 3) */
  int enrich_nearest;      /* 0 (default): a stencil within the band of several spheres carries
                            * every such sphere's functions; 1: only its nearest sphere's (surface
                            * distance; a tie to round-off keeps all the tied spheres;
                            * docs/accuracy_cost_gmls_stokes.md,
                            * "Enrichment", "Nearest sphere only") */
} gmls_stokes_opts;

/* mu = 1, m = 2, support_scale 1.25 (with 1.0 the coupled m = 3 manufactured test jumped 20x
 * at one cloud, see docs/gmls_stokes.md), power kernel p = 2, no flow, direct solver, no
 * enrichment (band 3 h when it is switched on; docs/accuracy_cost_gmls_stokes.md,
 * "Enrichment"). */
void gmls_stokes_opts_default(gmls_stokes_opts *o);

typedef struct gmls_stokes gmls_stokes;

/* Per body input of a solve: free bodies F (force), T (torque) of the non-hydrodynamic
 * loads; held bodies V, Omega. */
typedef struct gmls_body_input {
  double f[3], t[3]; /* free: force, torque */
  double v[3], w[3]; /* held: velocity, angular velocity */
} gmls_body_input;

/* Per body output: V, Omega and the hydrodynamic force and torque (about X) by quadrature of
 * the traction; for free bodies F = -(applied force) to the solver tolerance. The stresslet s
 * (S11, S12, S13, S22, S23; S33 = -S11 - S22, the order of docs/output.md) is the symmetric,
 * traceless first moment of the same traction quadrature,
 *   S_ij = sum_q w_q [ (t_i r_j + t_j r_i) / 2 - delta_ij (t . r) / 3 ],  r = x_q - X,
 * t = sigma n with n out of the body (the force of the fluid on the body): the convention of
 * FCM's stresslets, S = +(20/3) pi mu a^3 E for a rigid sphere held in a strain E (Batchelor
 * 1970; docs/conventions.md). The term -mu int (u n + n u) dA of Batchelor's definition vanishes
 * for a rigid body and is left out. */
typedef struct gmls_body_result {
  double v[3], w[3], f[3], t[3];
  double s[5];
} gmls_body_result;

typedef struct gmls_stokes_timing {
  double stencils, assemble, solver_setup, solve, total;
  double control; /* of stencils: the control spheres' stencils (control_setup) */
} gmls_stokes_timing;

typedef struct gmls_stokes_info {
  int npoints, nfluid, nwall, nsurface;
  long long unknowns, nonzeros;
  int neighbours[3]; /* div-free, scalar gradient, staggered Laplacian */
  double max_cond;   /* largest local condition estimate */
  gmls_stokes_timing time;
  gmls_solve_stats stats;
  double wall_force[3]; /* sum over the wall points of w t, t = sigma n with n out of the fluid:
                         * the force of the fluid on the walls; the momentum balance of the fluid
                         * is wall_force + sum of the body forces = int f dV */
  double mean_pressure_gradient[3]; /* Hasimoto frame (no walls): G, the total pressure being
                                     * p + G . x; the fluid's momentum balance gives G L^3 =
                                     * sum of the applied forces (+ int f dV); 0 with walls */
} gmls_stokes_info;

int gmls_stokes_create(susp_ctx *ctx, gmls_stokes **st);
/* Replace the solver of GMLS_SOLVER_ITERATIVE (the Trilinos bridge plugs in here). */
void gmls_stokes_set_solver(gmls_stokes *st, gmls_linsolve_fn fn, void *user);
/* Stencils and matrix for the cloud (borrowed until destroy) and bodies (copied). */
int gmls_stokes_setup(gmls_stokes *st, const gmls_stokes_cloud *cl, const gmls_body *bodies, int nb,
                      const gmls_stokes_opts *o);
/* Solve with in[nb] (free: loads, held: velocities). */
int gmls_stokes_solve(gmls_stokes *st, const gmls_body_input *in);
int gmls_stokes_body(const gmls_stokes *st, int b, gmls_body_result *r);
/* The fluid velocity [npoints][3] and pressure [npoints] of the last solve (owned by st). */
void gmls_stokes_field(const gmls_stokes *st, const double **u, const double **p);
/* The assembled local rows (for the bridge and for tests). */
const gmls_linsys *gmls_stokes_system(const gmls_stokes *st);
void gmls_stokes_get_info(const gmls_stokes *st, gmls_stokes_info *info);
void gmls_stokes_destroy(gmls_stokes **st);

/* The mobility problem of free spheres in a walled box, a triply periodic box (Hasimoto frame)
 * or a spherical container (scene.backend = gmls). */
const susp_backend_ops *gmls_stokes_backend(void);

/* `susp check` for scene.backend = gmls: builds the cloud of the case and prints (rank 0, to
 * f) the point counts (fluid, wall, surface per body), unknowns, an upper bound on the nonzeros
 * from the stencil sizes and a memory estimate (collective; nothing is solved). */
int gmls_stokes_check_report(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                             FILE *f);

#endif
