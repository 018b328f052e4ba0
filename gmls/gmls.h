/* GMLS: generalized moving least squares stencils on point clouds (METHOD.md §2, seed §7.1).
 *
 * For a target x_i with neighbours x_j (within the support radius eps_i) GMLS fits
 *   q* = argmin_{q in V} sum_j (u_j - lambda_j(q))^2 W(|x_j - x_i| / eps_i)      (seed §7.1)
 * over a polynomial space V and returns stencil weights alpha_ij with  L u (x_i) ~ sum_j
 * alpha_ij u_j  for a target operator L applied to q*. The local problem is solved by
 * Householder QR of sqrt(W) P in coordinates scaled by eps_i (never normal equations); its
 * condition number is estimated from R and a badly conditioned stencil is an error.
 *
 * Usage:
 *   gmls_cloud src;  gmls_cloud_jittered(ctx, 3, n, lo, hi, 0.3, seed, &src);
 *   gmls_params p;   gmls_params_default(3, GMLS_BASIS_SCALAR, 2, &p);
 *   gmls_stencils *s; gmls_stencils_compute(ctx, &p, &src, src.n, src.x, NULL, ops, 2, &s);
 *   const gmls_csr *lap = gmls_stencils_op(s, GMLS_OP_LAPLACIAN);   ... gmls_stencils_destroy(&s);
 *
 * Layout of the weights (gmls_csr): row r = t * nout + o (target t, output component o),
 * column c = j * ncomp + d (source point j, data component d). Within a row, columns follow
 * the neighbour order of the target (nearest first) and are not sorted by index.
 */
#ifndef SUSP_GMLS_H
#define SUSP_GMLS_H

#include "context.h"
#include "domain.h"
#include "options.h"

/* ---------------------------------------------------------------------------------------
 * Point clouds */

typedef struct gmls_cloud {
  int dim;        /* 2 or 3 */
  int n;          /* number of points */
  double *x;      /* [n][dim] positions, owned */
  double *normal; /* [n][dim] unit outward normals, owned; NULL for volume clouds */
  double *area;   /* [n] area weights (surface quadrature), owned; NULL for volume clouds */
} gmls_cloud;

/* Cartesian lattice with np[k] points in direction k, cell-centred in [lo, hi] (spacing
 * h_k = (hi_k - lo_k) / np_k, first point at lo_k + h_k / 2), so that it tiles a periodic box. */
int gmls_cloud_cartesian(susp_ctx *ctx, int dim, const int np[3], const double lo[3],
                         const double hi[3], gmls_cloud *c);
/* The same lattice, each point moved by jitter * h_k * U(-1/2, 1/2) per direction
 * (jitter in [0, 1)); deterministic for a given seed. */
int gmls_cloud_jittered(susp_ctx *ctx, int dim, const int np[3], const double lo[3],
                        const double hi[3], double jitter, unsigned long seed, gmls_cloud *c);
/* n quasi-uniform random points in the box [lo, hi]: dart throwing with a minimum separation
 * of 0.6 (volume/n)^(1/dim) (uniform random points rejected if closer than that to an
 * accepted point). Deterministic for a given seed. */
int gmls_cloud_random(susp_ctx *ctx, int dim, int n, const double lo[3], const double hi[3],
                      unsigned long seed, gmls_cloud *c);
/* n points on the sphere |x - centre| = radius (3D): the surface sampling of the sphere shape
 * of common/shape.h (Fibonacci set, outward normals, equal area weights 4 pi radius^2 / n),
 * shifted to centre. Other shapes: susp_shape_sample_surface into a cloud of dim 3. */
int gmls_cloud_sphere(susp_ctx *ctx, int n, const double centre[3], double radius, gmls_cloud *c);
/* Free the arrays of a cloud and zero it; accepts a zeroed cloud. */
void gmls_cloud_free(gmls_cloud *c);

/* ---------------------------------------------------------------------------------------
 * Parameters */

typedef enum gmls_basis {
  GMLS_BASIS_SCALAR = 0,          /* scalar Taylor monomials of degree <= m (m = 1..6) */
  GMLS_BASIS_VECTOR = 1,          /* vector data, each component fitted with the scalar basis
                                   * ("vector of scalar clones": one local solve per target) */
  GMLS_BASIS_DIVFREE = 2,         /* divergence-free vector polynomials of degree <= m (m = 1..4);
                                   * 3D dimension 3 C(m+3,3) - C(m+2,3) = 11, 26, 50, 85 */
  GMLS_BASIS_STAGGERED = 3,       /* staggered scheme (seed §7.1.1): edge fluxes f_ij reconstructed
                                   * as p = grad q, q in P_{m+1} without constants, so p is a degree-m
                                   * vector field (eq. 7.1.4, restricted to gradient fields) */
  GMLS_BASIS_STAGGERED_VECTOR = 4 /* the general form of eq. 7.1.4: p in (P_m)^dim, the sample
                                   * of edge ij the edge average of p . t_ij; rank deficient
                                   * (fields with x . p = 0 have zero samples), solved by pivoted
                                   * QR (dgeqp3) with a rank tolerance: see gmls_stencils.c */
} gmls_basis;

typedef enum gmls_kernel {
  GMLS_KERNEL_POWER = 0,   /* W(r) = (1 - r/eps)^p for r < eps (Compadre's "Power") */
  GMLS_KERNEL_WENDLAND = 1 /* W(r) = (1 - r/eps)^4 (1 + 4 r/eps) (Wendland C2) */
} gmls_kernel;

typedef enum gmls_support_kind {
  GMLS_SUPPORT_COUNT = 0,  /* the k nearest sources (ties broken by index);
                            * eps_i = mult * distance to the k-th (mult > 1) */
  GMLS_SUPPORT_SPACING = 1 /* eps_i = mult * h_i with h_i the distance from x_i to its nearest
                            * other source; all sources with |x_j - x_i| < eps_i */
} gmls_support_kind;

/* Enrichment of the local spaces with the Stokes singularities of spheres and prolate spheroids
 * (gmls/enrich.c): a target whose distance to a centre's body (|x_t - X_c| - a_c for a sphere)
 * is below band gets, per such centre (at most 4, the first in order), extra columns in its
 * local problem: on the div-free basis the Stokeslet, potential dipole and rotlet about X_c (9
 * functions; 19 with strain), on the scalar and staggered bases the Stokeslet pressure
 * r_k / r^3 (3; 8 with strain); other bases: input error. 3D only. A line centre (focal != NULL,
 * focal[c] > 0: a prolate spheroid of semi-major axis a_c along axis[c], semi-minor
 * b_c = sqrt(a_c^2 - focal[c]^2)) has the same functions integrated along its focal segment
 * X_c + xi e_c, |xi| <= focal[c], with the densities of Chwang & Wu (1975) by the nquad-point
 * Gauss-Legendre rule quad (gmls_enrich_line_rule); focal[c] = 0 is the sphere's point centre.
 * Borrowed by the parameters; the weights then reproduce these functions exactly. */
typedef struct gmls_enrich {
  int n;                /* centres */
  const double *centre; /* [n][3] X_c */
  const double *radius; /* [n] a_c: the sphere's radius and the length scale of its functions; a
                         * line centre: the spheroid's semi-major axis (length scale b_c) */
  double band;          /* enrich targets with |x_t - X_c| - a_c < band (a line centre: the
                         * first-order distance to its spheroid, gmls/enrich.c) */
  int strain;           /* 1: also the stresslet and potential quadrupole (10 more velocity
                         * functions) and the stresslet pressure (5 more) */
  int nearest;          /* 1: a target within the band of several centres is enriched with the
                         * one whose sphere surface is nearest only (a tie to round-off: all
                         * the tied ones);
                         * 0: with every centre within the band (at most GMLS_ENRICH_MAXC) */
  /* line centres (prolate spheroids); focal == NULL: every centre is a point (a sphere) */
  const double *axis;  /* [n][3] unit axis e_c of centre c (read where focal[c] > 0) */
  const double *focal; /* [n] half-length c of the focal segment, sqrt(a^2 - b^2); 0: a point */
  int nquad;           /* Gauss-Legendre nodes along a segment (needed where any focal > 0) */
  const double *quad;  /* [nquad][2] nodes t_i in (-1, 1) and weights w_i (xi_i = c t_i) */
} gmls_enrich;

/* The n-point Gauss-Legendre rule on [-1, 1] (Golub & Welsch, Math. Comp. 23 (1969) 221: the
 * eigenvalues of the Jacobi matrix of the Legendre polynomials by LAPACK dstev, the weights
 * 2 v_0^2 from their eigenvectors) into tw [n][2] = (t_i, w_i), ascending; 1 <= n <= 256. */
int gmls_enrich_line_rule(susp_ctx *ctx, int n, double *tw);
/* The Gauss-Legendre node count for a prolate spheroid of semi-major axis a and focal
 * half-length cf (gmls/enrich.c): proportional to the aspect ratio a / b, in 16 .. 256. */
int gmls_enrich_line_nodes(double a, double cf);

typedef struct gmls_params {
  int dim; /* 2 or 3 */
  gmls_basis basis;
  int degree; /* m */
  gmls_kernel kernel;
  int kernel_power; /* p for GMLS_KERNEL_POWER */
  gmls_support_kind support;
  int k;                     /* neighbour count for GMLS_SUPPORT_COUNT */
  double mult;               /* support multiplier (see gmls_support_kind) */
  double max_cond;           /* largest accepted estimate of cond_1(R) of the local problem */
  const susp_domain *domain; /* periodic images; NULL for an open set of points */
  int nthreads;              /* OpenMP threads (0: the OpenMP default) */
  int store;                 /* GMLS_STORE_* bits: what gmls_stencils_compute keeps */
  const gmls_enrich *enrich; /* NULL (default): polynomial spaces only */
} gmls_params;

/* What a stencil computation stores: CSR matrices per operator (default) and/or the compact
 * weights of the target functionals per local sample (see gmls_stencils_functionals). */
enum { GMLS_STORE_CSR = 1, GMLS_STORE_FUNCTIONALS = 2 };

/* The GMLS option table (keys gmls.order, gmls.kernel, gmls.kernel_power, gmls.support,
 * gmls.neighbors, gmls.support_multiplier, gmls.max_condition, gmls.staggered_form). */
const susp_opt_table *gmls_option_table(void);
/* Parameters for basis (GMLS_BASIS_STAGGERED becomes GMLS_BASIS_STAGGERED_VECTOR with
 * gmls.staggered_form = vector) in dim dimensions from the options; bad combinations
 * (order too high for the basis, multiplier <= 1 with support by count) are input errors
 * citing the key. domain, nthreads and store keep their defaults. */
int gmls_params_from_options(const susp_options *opts, int dim, gmls_basis basis, gmls_params *p);

/* Dimension of the polynomial space of a basis (number of columns of the local problem). */
int gmls_basis_size(int dim, gmls_basis basis, int degree);

/* Data components per source point: dim for GMLS_BASIS_VECTOR and GMLS_BASIS_DIVFREE, else 1. */
int gmls_data_ncomp(int dim, gmls_basis basis);

/* Defaults: power kernel p = 2, support by count k = default_count, mult = 1.05,
 * max_cond = 1e12, no domain. default_count is about 2.7 x the basis size (27/52/95 for the
 * 3D scalar basis at m = 2/3/4, as in the Compadre reference runs). */
int gmls_params_default(int dim, gmls_basis basis, int degree, gmls_params *p);
int gmls_default_count(int dim, gmls_basis basis, int degree);

/* ---------------------------------------------------------------------------------------
 * Operators and stencils */

typedef enum gmls_op {
  GMLS_OP_VALUE = 0,          /* u(x_i): scalar, or vector (dim outputs) */
  GMLS_OP_GRAD = 1,           /* scalar: d_k u (dim outputs); vector: d_k u_l at o = l*dim + k */
  GMLS_OP_DIV = 2,            /* vector bases: div u */
  GMLS_OP_CURL = 3,           /* vector bases: curl u (3 outputs in 3D, 1 in 2D) */
  GMLS_OP_LAPLACIAN = 4,      /* scalar or each vector component */
  GMLS_OP_CURLCURL = 5,       /* curl curl u: GMLS_BASIS_DIVFREE (= -lap u on that basis) and
                               * GMLS_BASIS_VECTOR (grad div u - lap u from second derivatives) */
  GMLS_OP_EDGE_DIV = 6,       /* GMLS_BASIS_STAGGERED: div of the reconstruction of the edge fluxes
                               * (eq. 7.1.4); columns are edge ids (see gmls_stencils_edges) */
  GMLS_OP_STAG_LAPLACIAN = 7, /* GMLS_BASIS_STAGGERED: div_h grad_h p (eqs. 7.1.3-7.1.4) as a
                               * node-to-node stencil */
  GMLS_OP_COUNT = 8
} gmls_op;

typedef struct gmls_csr {
  int nrows, ncols;
  int *rowptr; /* [nrows+1] */
  int *col;    /* [rowptr[nrows]] */
  double *val; /* [rowptr[nrows]] */
} gmls_csr;

/* y[nrows] = A x[ncols]. */
void gmls_csr_apply(const gmls_csr *a, const double *x, double *y);

/* Time split of a stencil computation, seconds summed over threads. */
typedef struct gmls_timing {
  double search;   /* neighbour search (wall time) */
  double assemble; /* building sqrt(W) P and the kernel weights */
  double factor;   /* QR and condition estimate */
  double apply;    /* applying the factors to the target functionals (dtrtrs, dormqr) */
  double store;    /* writing the weights out (CSR rows and/or functional weights) */
  double total;    /* wall time of gmls_stencils_compute */
} gmls_timing;

typedef struct gmls_stencils gmls_stencils;

/* Weights at nt targets (tx: [nt][dim]) from the sources of src for the operators ops[nops].
 * For GMLS_BASIS_STAGGERED every target must coincide with a source point (its own node).
 * Errors: SUSP_ERR_INPUT for an operator the basis does not have, a support with too few
 * neighbours, or a badly conditioned local problem (the message names the target). */
int gmls_stencils_compute(susp_ctx *ctx, const gmls_params *p, const gmls_cloud *src, int nt,
                          const double *tx, const gmls_op *ops, int nops, gmls_stencils **s);
void gmls_stencils_destroy(gmls_stencils **s);

/* Weights of one operator (NULL if it was not requested). */
const gmls_csr *gmls_stencils_op(const gmls_stencils *s, gmls_op op);
/* Neighbour lists: nbr_ptr [nt+1], nbr_idx [nbr_ptr[nt]] source indices (nearest first),
 * eps [nt] support radii. The edge id of (target t, k-th neighbour) is nbr_ptr[t] + k. */
void gmls_stencils_neighbours(const gmls_stencils *s, const int **nbr_ptr, const int **nbr_idx,
                              const double **eps);
/* Edge gradient of seed eq. 7.1.3, (p_j - p_i)/|x_j - x_i| for every edge id (rows) from
 * node values (columns); the self edge (j = i) has an empty row. Staggered stencils only. */
const gmls_csr *gmls_stencils_edge_grad(const gmls_stencils *s);
gmls_timing gmls_stencils_timing(const gmls_stencils *s);
/* Compact weights (only with GMLS_STORE_FUNCTIONALS): for target t the block
 * w + off[t], [nf][nrow_t] row-major, holds the weight of functional f on local sample r
 * (r = k * ncomp + c over the neighbours k of t and sampled components c; staggered: the
 * edges k >= 1, r = k - 1). Functionals: scalar/vector bases [value, d_0 .. d_{dim-1}, lap],
 * and for the vector basis with GMLS_OP_CURLCURL requested also d_k d_l (k <= l, in the order
 * (0,0), (0,1), .. (dim-1,dim-1)) from 2 + dim on; div-free [value_c, d_k u_l at
 * dim + l*dim + k, lap_c at dim + dim^2 + c]; staggered [lap]; staggered vector [div]. */
void gmls_stencils_functionals(const gmls_stencils *s, int *nf, const long **off, const double **w);
/* Largest estimated condition number of the local problems (in scaled coordinates). */
double gmls_stencils_max_cond(const gmls_stencils *s);

/* Names for messages ("laplacian", "divfree", ...). */
const char *gmls_op_name(gmls_op op);
const char *gmls_basis_name(gmls_basis b);

#endif
