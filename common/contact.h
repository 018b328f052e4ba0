/* Contact (roughness) forces: short-range repulsion along the line of centres.
 * Seed §2.2 eqs. 2.2.1 (model I, exponent 6) / 2.2.2 (model II, exponent 2), §3.3 eq. 3.3.1,
 * §4.2 eq. 4.2.1, §6.2.2 eq. 6.2.8, with METHOD.md §1e's choices:
 *
 *   F_ij = U F_ref ((R^2 - r^2) / (R^2 - (a_i + a_j)^2))^p  r_ij / |r_ij|   for r < R, else 0,
 *
 * the force on particle j from particle i, r_ij = x_j - x_i (minimum image), r = |r_ij|, so it
 * is repulsive; p = 6 (model I) or 2 (model II); R = rho_i + rho_j (roughness radii
 * rho_i >= a_i; rho = 1.005 a gives the seed's R_ref = 2.01 a); U the force unit below with
 * abar = (a_i + a_j)/2 (seed eq. 6.2.9; the pair's own radii replace 2a and <a>, METHOD §1e).
 * The seed writes eqs. 3.3.1/4.2.1/6.2.8 as the force on alpha from beta with a minus sign and
 * r = Y^beta - Y^alpha: the same repulsion.
 *
 * Wall contact (channel, walls y = 0 and y = H_y): the same form with the centre's distance h
 * to the wall, cut-off rho_i, ((rho_i^2 - h^2)/(rho_i^2 - a_i^2))^p, abar = a_i, pushing the
 * particle away from the wall; both walls are tested.
 *
 * Errors: a pair with r < a_i + a_j or a particle with h < a_i is SUSP_ERR_OVERLAP (message
 * names the particles and the gap; the same message on every rank); non-finite positions
 * SUSP_ERR_NONFINITE; bad radii or a cut-off >= L/2 in a periodic direction SUSP_ERR_INPUT.
 *
 * Parallel work: each rank sums the forces on its owned particles (susp_partition_local) over
 * their neighbour rows in ascending j, then the rows are gathered (susp_partition_allgather):
 * forces, stress and statistics are bit-identical for any number of ranks.
 */
#ifndef SUSP_CONTACT_H
#define SUSP_CONTACT_H

#include "domain.h"
#include "options.h"
#include "particles.h"
#include "shape.h"

/* contact.model's words "1" and "2" (the seed's models I and II) in this order: a choice's
 * index is its enum value (zero-initialised parameters are model I). */
typedef enum susp_contact_model {
  SUSP_CONTACT_MODEL_I = 0, /* "1": exponent 6, seed eq. 2.2.1 */
  SUSP_CONTACT_MODEL_II = 1 /* "2": exponent 2, seed eq. 2.2.2 */
} susp_contact_model;

/* The force unit U, one row each: X(id, word of contact.force_unit, what unit_scale holds). The
 * enum and the option's choices come from this list, so a choice's index is its enum value. */
#define SUSP_CONTACT_UNIT_LIST(X)                                                                  \
  X(SUSP_CONTACT_UNIT_MU_ABAR, "6pi_mu_abar", "U = 6 pi mu abar, scale = mu (eq. 2.2.1)")          \
  X(SUSP_CONTACT_UNIT_MU_GAMMADOT_ABAR2, "6pi_abar2_mu_gammadot",                                  \
    "U = 6 pi abar^2 mu gammadot, scale = mu gammadot (eqs. 4.2.1, 6.2.8)")                        \
  X(SUSP_CONTACT_UNIT_SIGMA0_ABAR2, "6pi_abar2_sigma0",                                            \
    "U = 6 pi abar^2 sigma0, scale = sigma0 (eq. 3.3.1)")                                          \
  X(SUSP_CONTACT_UNIT_CONSTANT, "one", "U = scale")

#define SUSP_CONTACT_UNIT_ENUM_(id, word, what) id,
typedef enum susp_contact_unit {
  SUSP_CONTACT_UNIT_LIST(SUSP_CONTACT_UNIT_ENUM_)
} susp_contact_unit;
#undef SUSP_CONTACT_UNIT_ENUM_
/* "6pi_mu_abar|..." (the first '|' skipped) */
#define SUSP_CONTACT_UNIT_CHOICE_(id, word, what) "|" word
#define SUSP_CONTACT_UNIT_CHOICES (&(SUSP_CONTACT_UNIT_LIST(SUSP_CONTACT_UNIT_CHOICE_))[1])

typedef struct susp_contact_params {
  susp_contact_model model;
  double f_ref; /* F_ref >= 0 */
  susp_contact_unit unit;
  double unit_scale; /* mu, mu gammadot, sigma0 or U itself (see the unit) */
  int pair_contact;  /* 1: particle-particle forces (overlaps are detected either way) */
  int wall_contact;  /* 1: particle-wall contact (channel only) */
  double wall_f_ref; /* F_ref of the particle-wall force (same unit) */
  double skin;       /* Verlet skin of the neighbour list (units of a) */
} susp_contact_params;

/* The contact.* keys, one row each with its field of susp_contact_params:
 * X(key, type, default, min, max, choices, help, field). common/scene.c expands the rows into
 * the registered option table; the defaults written here are the only ones (also those of
 * susp_contact_params_default). F_ref = 100 is the seed's value for Poiseuille flows (§2.2;
 * Couette runs there use 200, as cases/couette_channel_contacts.ini sets). */
#define SUSP_CONTACT_OPTIONS(X)                                                                    \
  X("contact.model", SUSP_OPT_CHOICE, "1", 0, 0, "1|2",                                            \
    "1: exponent 6 (seed eq. 2.2.1), 2: exponent 2 (eq. 2.2.2)", model)                            \
  X("contact.F_ref", SUSP_OPT_REAL, "100", 0, 1e12, NULL, "contact strength F_ref", f_ref)         \
  X("contact.force_unit", SUSP_OPT_CHOICE, "6pi_mu_abar", 0, 0, SUSP_CONTACT_UNIT_CHOICES,         \
    "force unit multiplying F_ref (seed eqs. 2.2.1, 4.2.1/6.2.8, 3.3.1, or none)", unit)           \
  X("contact.wall_F_ref", SUSP_OPT_REAL, "100", 0, 1e12, NULL,                                     \
    "particle-wall contact strength (same unit, cut-off rho_i from the wall)", wall_f_ref)

/* The targets of the contact.* keys (n returned). */
int susp_contact_option_targets(const susp_opt_target **targets);

/* Defaults: the contact.* table's values (model I, F_ref = wall F_ref = 100, U = 6 pi mu abar)
 * with unit_scale 1 (mu = 1), pair and wall contact on, skin 0.2. SUSP_ERR_INTERNAL only for a
 * broken table (tests/unit/test_options_defaults.c). */
int susp_contact_params_default(susp_ctx *ctx, susp_contact_params *par);

/* The defaults above with the contact.* keys of opts (unit_scale, pair_contact and
 * wall_contact are the scene's to set). */
int susp_contact_params_from_options(const susp_options *opts, susp_contact_params *par);

/* Exponent p of a model (6 or 2). */
int susp_contact_exponent(susp_contact_model model);

/* The force unit U for mean radius abar. */
double susp_contact_unit_value(const susp_contact_params *par, double abar);

/* |F_ij| for centre distance r (0 for r >= rho_i + rho_j). Assumes r >= a_i + a_j. */
double susp_contact_pair_magnitude(const susp_contact_params *par, double r, double a_i, double a_j,
                                   double rho_i, double rho_j);

/* |F| of a wall on a particle whose centre is at distance h from it (0 for h >= rho).
 * Assumes h >= a. */
double susp_contact_wall_magnitude(const susp_contact_params *par, double h, double a, double rho);

typedef struct susp_contact_stats {
  long npairs;         /* pairs with r < R (each once) */
  long nwall;          /* particle-wall contacts with h < rho_i */
  double min_gap;      /* min over pairs within the cut-off of (r - a_i - a_j)/abar;
                          INFINITY if none */
  double min_wall_gap; /* min over wall contacts of (h - a_i)/a_i; INFINITY if none */
  double max_force;    /* largest |F| of one pair or wall contact */
  double stress[9];    /* sigma^C [3][3], row-major, seed eq. 2.1.20 (sign: see contact.c) */
  double pressure;     /* Pi = -(1/3) tr sigma^C, > 0 for repulsive contacts */
  int rebuilt;         /* 1 if the neighbour list was rebuilt for this call */
} susp_contact_stats;

typedef struct susp_contact susp_contact;

/* ---- shaped bodies and box walls (issue 13; docs/shapes.md, "Contact of shaped bodies") ------
 *
 * A body in the world frame: its shape in the body frame (common/shape.h), centre x_c and
 * rotation R (body to world, row-major [3][3]), so its signed distance is
 * phi(x) = phi_body(R^T (x - x_c)).
 *
 * Gap of two bodies A, B: delta = min over the surface of A of phi_B, found by a damped Newton
 * minimisation on A's surface (tangent-plane coordinates, finite-difference gradient and
 * Hessian of phi_B at the landed points, landing x -= phi_A grad phi_A / |grad phi_A|^2), seeded
 * by the point of A closest to B's centre. For convex bodies with exact signed distances
 * (sphere, ellipsoid outside, capsule, mesh of a convex body) it is the exact distance of the
 * surfaces; delta < 0 means the bodies overlap (a point of A inside B; then delta is an estimate
 * of the depth, not the depth). Closest points: a on A (the minimiser), b on B (a landed on B);
 * normal u = -grad phi_B(a) / |grad phi_B(a)| points from A to B. Gap of a body and a plane
 * {x . m = off} (m the unit normal into the fluid): min over the surface of x . m - off, the same
 * minimisation (exact for any shape). */
typedef struct susp_contact_body {
  const susp_shape *shape; /* borrowed */
  double centre[3];
  double rot[9]; /* body to world, row-major */
} susp_contact_body;

typedef struct susp_contact_gap {
  double gap;       /* delta (< 0: overlap) */
  double pa[3];     /* closest point on A (world) */
  double pb[3];     /* closest point on B, or on the plane (world) */
  double normal[3]; /* unit, from A towards B (or the plane's m reversed: from the plane into A
                       is -normal) */
  int iterations;   /* Newton iterations on A's surface */
} susp_contact_gap;

/* R of a unit quaternion q = (w, x, y, z) (NULL: identity), row-major body to world:
 * [[1 - 2(y^2 + z^2), 2(xy - wz), 2(xz + wy)], [2(xy + wz), 1 - 2(x^2 + z^2), 2(yz - wx)],
 *  [2(xz - wy), 2(yz + wx), 1 - 2(x^2 + y^2)]] (the gmls backend's body_shape uses the same). */
void susp_contact_body_set(susp_contact_body *b, const susp_shape *shape, const double centre[3],
                           const double *quat);
/* World-frame signed distance of a body. */
double susp_contact_body_sdf(const susp_contact_body *b, const double x[3]);
/* Gap and closest points of two bodies (method above). */
void susp_contact_body_gap(const susp_contact_body *A, const susp_contact_body *B,
                           susp_contact_gap *g);
/* Gap of a body to the plane x . m = off (m unit, pointing into the fluid); g->pb is the foot of
 * g->pa on the plane, g->normal = -m. */
void susp_contact_plane_gap(const susp_contact_body *A, const double m[3], double off,
                            susp_contact_gap *g);
/* Gap of body A inside the container C (its fluid is where C's signed distance is negative):
 * the minimum over A's surface of -phi_C (the same Newton method, seeded from A's centre
 * towards C's nearest wall); g->pb is the closest point's foot on C's surface and g->normal the
 * outward normal of C there (the wall pushes A along -normal). */
void susp_contact_container_gap(const susp_contact_body *A, const susp_contact_body *C,
                                susp_contact_gap *g);

/* What the contact layer knows beyond the particles: their shapes and the walls of the domain
 * box (the gmls backend's gmls.walls on a periodic-kind domain). All zero / NULL: spheres of the
 * particles' radii and only the channel's walls, the layer's sphere path unchanged. */
typedef struct susp_contact_geometry {
  int nshapes;                 /* 0 or the number of particles */
  const susp_shape *shapes;    /* [nshapes] body-frame shapes (borrowed; the caller keeps them
                                  alive while the evaluator is used), placed by the particles'
                                  positions and quaternions; an entry that is a sphere of the
                                  particle's radius takes the sphere path */
  int box_wall[6];             /* 1: the face x_k = 0 (index 2k) or x_k = L_k (2k + 1) is a wall;
                                  pairs do not interact through it (no minimum image across) */
  int box_wall_force;          /* 1: those faces, and the container, push bodies off with the
                                  wall force law (contact.wall_F_ref); 0: overlap detection only */
  const susp_shape *container; /* NULL, or a closed container whose inside (signed distance
                                  < 0) is the fluid, placed at container_centre unrotated
                                  (borrowed): a wall like the box faces, by the shape gap */
  double container_centre[3];
} susp_contact_geometry;

/* Effective radius of shape s for the force law: the equivalent-volume radius (3 V / 4 pi)^(1/3)
 * (the radius a for a sphere); `fallback` when the volume is not known (an sdf shape). */
double susp_contact_effective_radius(const susp_shape *s, double fallback);

/* Check the parameters and create the contact evaluator (it owns a neighbour list). */
int susp_contact_create(susp_ctx *ctx, const susp_domain *dom, const susp_contact_params *par,
                        susp_contact **c);
void susp_contact_destroy(susp_contact **c);

/* Contact forces on all particles. force: [n][3], row-major, overwritten, complete on every
 * rank. stats may be NULL. Collective over the context's communicator. */
int susp_contact_compute(susp_contact *c, const susp_particles *p, double *force,
                         susp_contact_stats *stats);

/* Set (or, with NULL, clear) the shapes and box walls; copies g (the shapes stay borrowed).
 * Shaped pairs and walls use the gap above: the force law is the sphere's in terms of the gap,
 * |F| = susp_contact_pair_magnitude(a'_i + a'_j + delta, a'_i, a'_j, rho'_i, rho'_j) with a' the
 * effective radius and rho' = a' rho_i / a_i (the same roughness ratio), along the normal at
 * the closest points, applied at them (torque (a - x_i) x F_i about each centre); a wall:
 * susp_contact_wall_magnitude(a' + delta, a', rho'). Statistics use the gap over the mean
 * effective radius. SUSP_ERR_INPUT: nshapes not 0 or the particle count at compute time. */
int susp_contact_set_geometry(susp_contact *c, const susp_contact_geometry *g);
/* 1 when shapes are set (torques can be nonzero). */
int susp_contact_has_shapes(const susp_contact *c);

/* susp_contact_compute, and the contact torques about the centres: torque [n][3] (may be NULL),
 * overwritten, complete on every rank (zero for sphere pairs and walls). */
int susp_contact_compute_torque(susp_contact *c, const susp_particles *p, double *force,
                                double *torque, susp_contact_stats *stats);

#endif
