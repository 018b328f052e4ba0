/* GMLS options: the table the app registers (keys gmls.*) and the translation into
 * gmls_params. */
#include "gmls.h"
#include "trilinos_bridge.h"

#include <stddef.h>
#include <string.h>

static const susp_opt_def gmls_defs[] = {
    {"gmls.order", SUSP_OPT_INT, "2", 1, 6, NULL, 0,
     "polynomial degree m of the GMLS basis (div-free: 1..4, staggered: 1..5)"},
    {"gmls.kernel", SUSP_OPT_CHOICE, "power", 0, 0, "power|wendland", 0,
     "weight kernel: (1 - r/eps)^p (power) or Wendland C2 (1 - r/eps)^4 (1 + 4 r/eps)"},
    {"gmls.kernel_power", SUSP_OPT_INT, "2", 0, 16, NULL, 0, "exponent p of the power kernel"},
    {"gmls.support", SUSP_OPT_CHOICE, "count", 0, 0, "count|spacing", 0,
     "support radius from the k nearest sources (count) or the local spacing (spacing)"},
    {"gmls.neighbors", SUSP_OPT_INT, "0", 0, 100000, NULL, 0,
     "neighbour count k for gmls.support = count; 0: about 2.7 x the basis size (27/52/95 "
     "for 3D m = 2/3/4)"},
    {"gmls.support_multiplier", SUSP_OPT_REAL, "1.05", 1e-3, 100.0, NULL, 0,
     "eps = multiplier x (distance to the k-th source, > 1; or nearest spacing)"},
    {"gmls.max_condition", SUSP_OPT_REAL, "1e12", 1.0, 1e16, NULL, 0,
     "largest accepted condition estimate of a local problem (larger: an error naming it)"},
    {"gmls.staggered_form", SUSP_OPT_CHOICE, "gradient", 0, 0, "gradient|vector", 0,
     "edge-flux reconstruction of the staggered Laplacian: p = grad q (full rank) or a full "
     "degree-m vector field (pivoted QR); same divergence weights, gradient is cheaper"},
    /* The Krylov solver of the GMLS Stokes system (gmls/trilinos_bridge.h, docs/gmls_solvers.md).
     * Defaults follow the reference GMLS Stokes code (DEPENDENCIES.md): GMRES with a Teko block
     * Gauss-Seidel preconditioner, ILUT per block. */
    {"gmls.solver.krylov", SUSP_OPT_CHOICE, "gmres", 0, 0, "gmres|block_gmres|cg", 0,
     "Belos Krylov solver: gmres, block_gmres (all right-hand sides in one block space) or cg "
     "(SPD systems with a symmetric preconditioner only)"},
    /* default ilut: on the monolithic GMLS Stokes system (body and multiplier rows beside the
     * pressure) GMRES + ILUT converged in 19 iterations at N = 8 while teko (zero pivots in the
     * pressure-side block) and muelu (non-finite prolongator damping) failed (docs/gmls_stokes.md)
     */
    {"gmls.solver.preconditioner", SUSP_OPT_CHOICE, "ilut", 0, 0,
     "none|jacobi|sgs|chebyshev|ilut|riluk|muelu|teko|schwarz|schur", 0,
     "Ifpack2 relaxation (jacobi, sgs), chebyshev, ilut, riluk; MueLu smoothed aggregation; "
     "teko: 2x2 velocity-pressure block preconditioner; schwarz: Ifpack2 overlapping additive "
     "Schwarz, one subdomain per rank grown by schwarz_overlap levels, RILU(k) or ILUT on each "
     "(schwarz_inner; on one rank the same as riluk / ilut; on 2 ranks it does not make the "
     "enriched m = 3 systems converge: docs/gmls_solvers.md); schur: block factorisation with "
     "the body and multiplier unknowns g kept apart, M_A ~ A^-1 on the velocity-pressure rows "
     "(schur_inner) and the dense Schur complement S = G - C M_A B on g, LU-factored on every "
     "rank; on 2 ranks the enriched m = 3 systems converge with it only with schur_inner = "
     "schwarz and schwarz_inner = klu2, a near-direct solve dearer than UMFPACK "
     "(docs/gmls_solvers.md, \"Schur complement on the global unknowns\"); with schur_inner = "
     "block, M_A is multilevel (MueLu per velocity / pressure block): iterations grow about "
     "N^0.6 instead of ILUT's N^0.9 on m = 2 scenes; on the enriched m = 3 systems it needs a "
     "longer GMRES restart (restart = 300: 153 iterations on 1 and 2 ranks, where GMRES(100) "
     "stalls; docs/gmls_solvers.md, \"Why the field split stalls\")"},
    {"gmls.solver.tol", SUSP_OPT_REAL, "1e-8", 1e-15, 0.5, NULL, 0,
     "relative residual ||b - A x|| / ||b - A x0|| at which the Krylov solve stops"},
    {"gmls.solver.max_iterations", SUSP_OPT_INT, "1000", 1, 1000000, NULL, 0,
     "Krylov iterations at most (over all restarts); reaching it is reported, not hidden"},
    {"gmls.solver.restart", SUSP_OPT_INT, "100", 1, 10000, NULL, 0,
     "GMRES restart length (Krylov vectors kept per cycle)"},
    {"gmls.solver.ilut_fill", SUSP_OPT_REAL, "2", 1.0, 100.0, NULL, 0,
     "ILUT level of fill: entries kept per row relative to the matrix's (>= 1)"},
    {"gmls.solver.ilut_drop", SUSP_OPT_REAL, "0", 0.0, 1.0, NULL, 0,
     "ILUT drop tolerance (entries below it are dropped)"},
    {"gmls.solver.riluk_level", SUSP_OPT_INT, "0", 0, 20, NULL, 0, "RILU(k) level of fill k"},
    {"gmls.solver.ilu_absolute_threshold", SUSP_OPT_REAL, "0", 0.0, 1e6, NULL, 0,
     "ILUT / RILU(k): alpha of the diagonal perturbation a_ii -> alpha sign(a_ii) + rho a_ii "
     "applied before factoring (Ifpack2's fact: absolute threshold); 0: none"},
    {"gmls.solver.ilu_relative_threshold", SUSP_OPT_REAL, "1", 0.0, 1e6, NULL, 0,
     "ILUT / RILU(k): rho of that perturbation (fact: relative threshold); 1: none; with "
     "gmls.enrich != none and this key not set the gmls backend uses 1.05 (docs/gmls_solvers.md)"},
    {"gmls.solver.chebyshev_degree", SUSP_OPT_INT, "3", 1, 50, NULL, 0,
     "degree of the Chebyshev polynomial (preconditioner and MueLu smoother)"},
    {"gmls.solver.relax_sweeps", SUSP_OPT_INT, "1", 1, 100, NULL, 0,
     "Jacobi / Gauss-Seidel sweeps per application (preconditioner and MueLu smoother)"},
    {"gmls.solver.relax_damping", SUSP_OPT_REAL, "1", 0.01, 2.0, NULL, 0,
     "damping factor omega of the Jacobi / Gauss-Seidel sweeps"},
    {"gmls.solver.muelu_smoother", SUSP_OPT_CHOICE, "sgs", 0, 0, "sgs|chebyshev|jacobi", 0,
     "MueLu level smoother (the coarse level is a direct solve on one rank, symmetric "
     "Gauss-Seidel sweeps on several)"},
    {"gmls.solver.muelu_coarse_max", SUSP_OPT_INT, "500", 1, 1000000, NULL, 0,
     "MueLu stops coarsening below this many unknowns"},
    /* the choice order is susp_tri_muelu_algorithm (trilinos_bridge.h) */
    {"gmls.solver.muelu_algorithm", SUSP_OPT_CHOICE, "sa", 0, 0, "sa|unsmoothed|pg", 0,
     "MueLu multigrid algorithm (every MueLu use): sa (smoothed aggregation), unsmoothed (the "
     "plain aggregation prolongator) or pg (Petrov-Galerkin SA, for nonsymmetric matrices)"},
    {"gmls.solver.muelu_drop_tol", SUSP_OPT_REAL, "0", 0.0, 0.99, NULL, 0,
     "MueLu aggregation: drop tol (entries with |a_ij| < tol sqrt(|a_ii a_jj|) left out of the "
     "aggregation graph; 0: the whole graph)"},
    {"gmls.solver.teko", SUSP_OPT_CHOICE, "gauss_seidel", 0, 0, "gauss_seidel|jacobi|simple", 0,
     "Teko block preconditioner: block Gauss-Seidel (lower triangular), block Jacobi, or "
     "SIMPLE (explicit Schur complement C - B diag(A)^-1 B^T)"},
    {"gmls.solver.teko_velocity", SUSP_OPT_CHOICE, "ilut", 0, 0, "ilut|riluk|muelu", 0,
     "inverse applied to the velocity block inside Teko"},
    {"gmls.solver.teko_pressure", SUSP_OPT_CHOICE, "ilut", 0, 0, "ilut|riluk|muelu", 0,
     "inverse applied to the pressure block (or its Schur complement) inside Teko"},
    {"gmls.solver.simple_alpha", SUSP_OPT_REAL, "0.9", 1e-3, 1.0, NULL, 0,
     "SIMPLE pressure-update damping alpha"},
    {"gmls.solver.schwarz_overlap", SUSP_OPT_INT, "1", 0, 10, NULL, 0,
     "schwarz: levels of the matrix graph added to each rank's rows (0: block Jacobi)"},
    /* default riluk: with ilut (drop tolerance 0) the overlapped subdomains of every GMLS Stokes
     * system tried on 2 ranks met a zero pivot, which Ifpack2 13.2 replaces by drop x row norm =
     * 0: non-finite preconditioner (docs/gmls_solvers.md, "Overlapping Schwarz") */
    {"gmls.solver.schwarz_inner", SUSP_OPT_CHOICE, "riluk", 0, 0, "ilut|riluk|klu2", 0,
     "schwarz: the factorisation of each subdomain (riluk: RILU(riluk_level); ilut: the ilut_* "
     "keys; both take the ilu_* diagonal perturbation; klu2: Amesos2 KLU2, the exact sparse LU)"},
    {"gmls.solver.schwarz_combine", SUSP_OPT_CHOICE, "zero", 0, 0, "zero|add", 0,
     "schwarz: zero (restricted: each rank keeps its own rows of its subdomain solution) or add "
     "(overlapping parts summed)"},
    {"gmls.solver.schur_inner", SUSP_OPT_CHOICE, "ilut", 0, 0, "ilut|riluk|schwarz|block", 0,
     "schur: M_A ~ A^-1 on the velocity-pressure block (the pressure of point 0 moved into g, "
     "so A has no constant null vector): ilut (the ilut_* keys), riluk (riluk_level) or schwarz "
     "(the schwarz_* keys), with the ilu_* diagonal perturbation; block: a 2 x 2 velocity / "
     "pressure block preconditioner on A (schur_block, schur_velocity, schur_pressure; MueLu "
     "per block: multilevel; docs/gmls_solvers.md, \"Multilevel\")"},
    /* the choice order is susp_tri_schur_block (trilinos_bridge.h); default lower: with exact
     * blocks (KLU2) and with MueLu it took fewer iterations than upper on the shear scenes
     * (30 / 36 exact at N = 8; docs/gmls_solvers.md, "Multilevel") */
    {"gmls.solver.schur_block", SUSP_OPT_CHOICE, "lower", 0, 0, "upper|lower|diagonal", 0,
     "schur_inner = block: upper ([A_uu A_up; 0 A_pp]: pressure first, then the velocity with "
     "the pressure gradient; drops only the Neumann rows' velocity terms A_pu), lower "
     "([A_uu 0; A_pu A_pp]) or diagonal"},
    {"gmls.solver.schur_velocity", SUSP_OPT_CHOICE, "muelu", 0, 0, "ilut|riluk|muelu|klu2", 0,
     "schur_inner = block: inverse of the velocity block A_uu (muelu: the muelu_* keys with "
     "schur_velocity_equations unknowns per node)"},
    {"gmls.solver.schur_pressure", SUSP_OPT_CHOICE, "muelu", 0, 0, "ilut|riluk|muelu|klu2", 0,
     "schur_inner = block: inverse of the pressure block A_pp (a Poisson operator with Neumann "
     "rows); klu2 (either block): Amesos2 KLU2, exact per rank, a reference, not a scalable "
     "choice"},
    {"gmls.solver.schur_velocity_equations", SUSP_OPT_INT, "3", 1, 3, NULL, 0,
     "schur_inner = block, MueLu on A_uu: unknowns per aggregation node, 3 (a point's velocity "
     "components together) or 1"},
    /* the choice order is gmls_solver_scaling (gmls_stokes_trilinos.h) */
    {"gmls.solver.scaling", SUSP_OPT_CHOICE, "none", 0, 0, "none|rowcol", 0,
     "equilibration before the Krylov solve: none, or rowcol (inf-norm row then column scaling "
     "D_r A D_c by powers of 2, the solution unscaled after; the tolerance then applies to the "
     "scaled residual; docs/gmls_solvers.md)"},
    /* the choice order is gmls_solver_partition (gmls_stokes_trilinos.h); default coordinates:
     * on 2 ranks GMRES + ILUT took 1.4-2.2x the one-rank iterations with it against 4-7x with
     * index, and the enriched m = 3 CLI scene converged (99 iterations) where index did not
     * (docs/gmls_solvers.md, "Spatial partitions"); on one rank it changes nothing */
    {"gmls.solver.partition", SUSP_OPT_CHOICE, "coordinates", 0, 0, "index|coordinates", 0,
     "rows per rank in the Krylov solve: index (as assembled: consecutive points, the bodies on "
     "the last rank) or coordinates (moved to a recursive coordinate bisection of the points, "
     "each body with most of its surface; one rank: no change; docs/gmls_solvers.md)"},
    /* the Stokes cloud and system (gmls/stokes*.c, gmls_stokes.h) */
    {"gmls.spacing", SUSP_OPT_REAL, "0", 0.0, 1e6, NULL, 0,
     "target point spacing h of the GMLS Stokes cloud (0: from gmls.points_per_side)"},
    {"gmls.points_per_side", SUSP_OPT_INT, "12", 2, 100000, NULL, 0,
     "N: lattice points per side of the box (h = L_y / N) when gmls.spacing = 0"},
    {"gmls.jitter", SUSP_OPT_REAL, "0.3", 0.0, 0.89, NULL, 0,
     "lattice jitter as a fraction of the spacing (fixed seed: gmls.cloud_seed)"},
    {"gmls.cloud_seed", SUSP_OPT_INT, "1", 0, 2147483647.0, NULL, 0, "seed of the lattice jitter"},
    {"gmls.gap", SUSP_OPT_REAL, "0.5", 0.0, 2.0, NULL, 0,
     "fluid points closer than gap x (local spacing) to a body surface are removed"},
    {"gmls.walls", SUSP_OPT_LIST, "domain", 0, 0, "domain|all|x-|x+|y-|y+|z-|z+", 0,
     "no-slip walls: faces of the box, `all`, or `domain` (the channel's walls); a direction "
     "without walls is periodic"},
    {"gmls.container", SUSP_OPT_CHOICE, "none", 0, 0, "none|sphere|pipe|mesh|constriction", 0,
     "container instead of the box's faces: sphere (radius gmls.container_radius, at the "
     "centre of the domain box; fluid inside, no-slip wall points on it, no periodic direction), "
     "pipe (a circular cylinder wall along gmls.pipe_axis through the centre of the "
     "cross-section, periodic along the axis), mesh (the inside of the closed triangle mesh "
     "gmls.container_mesh, its volume centroid at the centre of the domain box) or constriction "
     "(a closed vessel along z with a waist: gmls.container_radius, gmls.constriction_length, "
     "gmls.constriction_waist); docs/gmls_domains.md"},
    {"gmls.container_mesh", SUSP_OPT_STRING, "", 0, 1023, NULL, 0,
     "closed triangle mesh (STL, OBJ or PLY, relative to the case file's folder) of "
     "gmls.container = mesh: the fluid is its inside, the wall points sample its triangles"},
    {"gmls.container_mesh_scale", SUSP_OPT_REAL, "1", 1e-9, 1e9, NULL, 0,
     "mesh coordinates x this = domain coordinates (gmls.container = mesh; not scaled by a "
     "particle radius)"},
    {"gmls.constriction_length", SUSP_OPT_REAL, "0", 0.0, 1e6, NULL, 0,
     "gmls.container = constriction: distance l between the centres of the vessel's two "
     "hemispherical end caps (radius gmls.container_radius); the waisted section spans it "
     "(0: the domain's z length - 2 R)"},
    {"gmls.constriction_waist", SUSP_OPT_REAL, "0.5", 1e-3, 1.0, NULL, 0,
     "gmls.container = constriction: radius at the waist (z = centre) over the vessel's radius "
     "R; the radius is R - (R - w) (1 + cos(2 pi z / l)) / 2 along the waisted section (1: a "
     "capsule)"},
    {"gmls.container_radius", SUSP_OPT_REAL, "0", 0.0, 1e6, NULL, 0,
     "radius R of the spherical container, the pipe or the constriction vessel (0: half the "
     "domain's shortest side, for the pipe and the vessel the shorter side across x, y)"},
    {"gmls.pipe_axis", SUSP_OPT_CHOICE, "z", 0, 0, "x|y|z", 0,
     "axis of gmls.container = pipe (the period is the domain's length along it)"},
    {"gmls.pipe_flux", SUSP_OPT_CHOICE, "zero", 0, 0, "zero|free", 0,
     "condition along the pipe: zero (no net flux, the fluid at rest far from the bodies: a mean "
     "pressure gradient fitted by a second solve) or free (periodic pressure, no pressure drop "
     "per period; the loads also drive a net flux)"},
    {"gmls.refine_spacing", SUSP_OPT_REAL, "0", 0.0, 1e6, NULL, 0,
     "spacing at the body surfaces (0: no refinement)"},
    {"gmls.refine_width", SUSP_OPT_REAL, "0", 0.0, 1e6, NULL, 0,
     "distance from a surface over which the spacing grows back to h (0: 4 h)"},
    {"gmls.rebuild", SUSP_OPT_CHOICE, "local", 0, 0, "local|full", 0,
     "after the bodies move: local (copy the stencils and matrix rows whose support did not "
     "change, compute the others: the same system as full; docs/gmls_stokes.md) or full (every "
     "stencil computed and every row assembled again)"},
    /* body shapes (docs/shapes.md); the choice order is the backend's body_kind enum */
    {"gmls.body_shape", SUSP_OPT_CHOICE, "sphere", 0, 0,
     "sphere|ellipsoid|superellipsoid|capsule|torus|mesh", 0,
     "shape of every body, sizes in units of the particle radius, turned by the particle's "
     "orientation quaternion: sphere (the radius), ellipsoid or superellipsoid "
     "(gmls.body_semi_axes, gmls.body_exponent), capsule (gmls.body_capsule), torus "
     "(gmls.body_torus), mesh (gmls.body_mesh, gmls.body_mesh_scale)"},
    {"gmls.body_semi_axes", SUSP_OPT_REALS, "1, 1, 1", 1e-3, 1e3, NULL, 3,
     "ellipsoid / superellipsoid semi-axes (a, b, c) in units of the particle radius, body "
     "frame"},
    {"gmls.body_exponent", SUSP_OPT_REAL, "4", 2.0, 1000.0, NULL, 0,
     "superellipsoid exponent p of |x/a|^p + |y/b|^p + |z/c|^p = 1 (2: the ellipsoid; large: "
     "towards the box)"},
    {"gmls.body_capsule", SUSP_OPT_REALS, "1, 1", 0.0, 1e3, NULL, 2,
     "capsule (rod along the body z axis): half-length of its axis segment and its radius, in "
     "units of the particle radius (radius > 0)"},
    {"gmls.body_torus", SUSP_OPT_REALS, "1, 0.5", 0.0, 1e3, NULL, 2,
     "ring torus about the body z axis: centre-line radius and tube radius, in units of the "
     "particle radius (centre-line > tube > 0)"},
    {"gmls.body_mesh", SUSP_OPT_STRING, "", 0, 1023, NULL, 0,
     "closed triangle mesh (STL, OBJ or PLY) of gmls.body_shape = mesh, relative to the case "
     "file's folder; centred at its volume centroid"},
    {"gmls.body_mesh_scale", SUSP_OPT_REAL, "1", 1e-9, 1e9, NULL, 0,
     "mesh coordinates x this x the particle radius = body-frame coordinates"},
    {"gmls.support_scale", SUSP_OPT_REAL, "1.25", 0.5, 10.0, NULL, 0,
     "neighbour counts of the Stokes stencils = scale x the GMLS defaults"},
    {"gmls.bc_degree", SUSP_OPT_INT, "0", 0, 4, NULL, 0,
     "degree of the div-free fit of the Neumann datum n . curlcurl u in the boundary pressure "
     "rows (0: gmls.order; docs/accuracy_cost_gmls_stokes.md, \"Boundary treatments\")"},
    {"gmls.bc_kernel_power", SUSP_OPT_INT, "0", 0, 12, NULL, 0,
     "kernel power of the boundary pressure fits (the datum and the Neumann fit; 0: "
     "gmls.kernel_power): 8 halves the drag error of a sphere a = 3 h at m = 3 without "
     "refinement but worsens the sphere-in-shear rotation 4-50x; 16 was erratic"},
    {"gmls.enrich", SUSP_OPT_CHOICE, "none", 0, 0, "none|velocity|stokes|stokes_strain", 0,
     "enrich the stencils near sphere bodies with the Stokes singularities at their centres "
     "(gmls/enrich.c): velocity = Stokeslet, potential dipole and rotlet in the div-free fits; "
     "stokes = also the Stokeslet pressure in the pressure fits; stokes_strain = also the "
     "stresslet, "
     "potential quadrupole and stresslet pressure "
     "(docs/accuracy_cost_gmls_stokes.md, "
     "\"Enrichment\")"},
    {"gmls.enrich_band", SUSP_OPT_REAL, "3", 0.0, 100.0, NULL, 0,
     "stencils whose point lies within this many spacings h of a sphere's surface are enriched "
     "(gmls.enrich)"},
    {"gmls.enrich_centres", SUSP_OPT_CHOICE, "all", 0, 0, "all|nearest", 0,
     "which spheres enrich a stencil within the band of several: all of them, or the nearest "
     "(by surface distance; ties keep both). all is more accurate for pairs (+0.36 against "
     "+1.41 % at gap 0.5 a, docs/accuracy_cost_gmls_geometry.md); nearest keeps the local basis "
     "small in clusters, where all can need more neighbours than the stencil has"},
    {"gmls.stokes_solver", SUSP_OPT_CHOICE, "direct", 0, 0, "direct|iterative", 0,
     "linear solver of the Stokes system: UMFPACK on rank 0 (direct) or the Trilinos bridge"},
    {NULL, SUSP_OPT_BOOL, NULL, 0, 0, NULL, 0, NULL}};

static const susp_opt_table gmls_table = {"gmls", gmls_defs};

const susp_opt_table *gmls_option_table(void) {
  return &gmls_table;
}

int gmls_params_from_options(const susp_options *opts, int dim, gmls_basis basis, gmls_params *p) {
  susp_ctx *ctx = susp_options_ctx(opts);
  if (basis == GMLS_BASIS_STAGGERED &&
      susp_options_choice_is(opts, "gmls.staggered_form", "vector"))
    basis = GMLS_BASIS_STAGGERED_VECTOR;
  const int m = (int)susp_options_get_int(opts, "gmls.order");
  const int mmax = basis == GMLS_BASIS_DIVFREE                                               ? 4
                   : (basis == GMLS_BASIS_STAGGERED || basis == GMLS_BASIS_STAGGERED_VECTOR) ? 5
                                                                                             : 6;
  if (m > mmax)
    return susp_options_error(opts, "gmls.order", "gmls.order = %d: the %s basis has m <= %d", m,
                              gmls_basis_name(basis), mmax);
  SUSP_CALL(ctx, gmls_params_default(dim, basis, m, p));
  p->kernel = susp_options_choice_is(opts, "gmls.kernel", "wendland") ? GMLS_KERNEL_WENDLAND
                                                                      : GMLS_KERNEL_POWER;
  p->kernel_power = (int)susp_options_get_int(opts, "gmls.kernel_power");
  p->support = susp_options_choice_is(opts, "gmls.support", "spacing") ? GMLS_SUPPORT_SPACING
                                                                       : GMLS_SUPPORT_COUNT;
  const long k = susp_options_get_int(opts, "gmls.neighbors");
  if (k > 0) p->k = (int)k;
  p->mult = susp_options_get_real(opts, "gmls.support_multiplier");
  if (p->support == GMLS_SUPPORT_COUNT && p->mult <= 1.0)
    return susp_options_error(opts, "gmls.support_multiplier",
                              "gmls.support_multiplier = %g must exceed 1 with support = count",
                              p->mult);
  p->max_cond = susp_options_get_real(opts, "gmls.max_condition");
  return SUSP_OK;
}

/* Where each gmls.solver.* key goes. The CHOICE keys are read by index: each choice list above
 * is written in the order of its enum in trilinos_bridge.h (asserted below). */
#define GMLS_SOLVER_TARGET(key, member) SUSP_OPT_TARGET(susp_tri_solver_params, key, member)
static const susp_opt_target gmls_solver_targets[] = {
    GMLS_SOLVER_TARGET("gmls.solver.krylov", krylov),
    GMLS_SOLVER_TARGET("gmls.solver.preconditioner", precond),
    GMLS_SOLVER_TARGET("gmls.solver.tol", tol),
    GMLS_SOLVER_TARGET("gmls.solver.max_iterations", max_iterations),
    GMLS_SOLVER_TARGET("gmls.solver.restart", restart),
    GMLS_SOLVER_TARGET("gmls.solver.ilut_fill", ilut_fill),
    GMLS_SOLVER_TARGET("gmls.solver.ilut_drop", ilut_drop),
    GMLS_SOLVER_TARGET("gmls.solver.riluk_level", riluk_level),
    GMLS_SOLVER_TARGET("gmls.solver.ilu_absolute_threshold", ilu_athresh),
    GMLS_SOLVER_TARGET("gmls.solver.ilu_relative_threshold", ilu_rthresh),
    GMLS_SOLVER_TARGET("gmls.solver.chebyshev_degree", chebyshev_degree),
    GMLS_SOLVER_TARGET("gmls.solver.relax_sweeps", relax_sweeps),
    GMLS_SOLVER_TARGET("gmls.solver.relax_damping", relax_damping),
    GMLS_SOLVER_TARGET("gmls.solver.muelu_smoother", muelu_smoother),
    GMLS_SOLVER_TARGET("gmls.solver.muelu_coarse_max", muelu_coarse_max),
    GMLS_SOLVER_TARGET("gmls.solver.muelu_algorithm", muelu_algorithm),
    GMLS_SOLVER_TARGET("gmls.solver.muelu_drop_tol", muelu_drop_tol),
    GMLS_SOLVER_TARGET("gmls.solver.teko", teko_type),
    GMLS_SOLVER_TARGET("gmls.solver.teko_velocity", teko_velocity_inverse),
    GMLS_SOLVER_TARGET("gmls.solver.teko_pressure", teko_pressure_inverse),
    GMLS_SOLVER_TARGET("gmls.solver.simple_alpha", teko_simple_alpha),
    GMLS_SOLVER_TARGET("gmls.solver.schwarz_overlap", schwarz_overlap),
    GMLS_SOLVER_TARGET("gmls.solver.schwarz_inner", schwarz_inner),
    GMLS_SOLVER_TARGET("gmls.solver.schwarz_combine", schwarz_combine),
    GMLS_SOLVER_TARGET("gmls.solver.schur_inner", schur_inner),
    GMLS_SOLVER_TARGET("gmls.solver.schur_block", schur_block),
    GMLS_SOLVER_TARGET("gmls.solver.schur_velocity", schur_velocity),
    GMLS_SOLVER_TARGET("gmls.solver.schur_pressure", schur_pressure),
    GMLS_SOLVER_TARGET("gmls.solver.schur_velocity_equations", schur_velocity_equations),
};
#undef GMLS_SOLVER_TARGET
enum { GMLS_SOLVER_NTARGETS = sizeof gmls_solver_targets / sizeof gmls_solver_targets[0] };
/* the choice words' order above = the enums' values */
_Static_assert(SUSP_TRI_GMRES == 0 && SUSP_TRI_BLOCK_GMRES == 1 && SUSP_TRI_CG == 2,
               "gmls.solver.krylov choices: gmres|block_gmres|cg");
_Static_assert(SUSP_TRI_PREC_NONE == 0 && SUSP_TRI_PREC_JACOBI == 1 && SUSP_TRI_PREC_SGS == 2 &&
                   SUSP_TRI_PREC_CHEBYSHEV == 3 && SUSP_TRI_PREC_ILUT == 4 &&
                   SUSP_TRI_PREC_RILUK == 5 && SUSP_TRI_PREC_MUELU == 6 &&
                   SUSP_TRI_PREC_TEKO == 7 && SUSP_TRI_PREC_SCHWARZ == 8 &&
                   SUSP_TRI_PREC_SCHUR == 9,
               "gmls.solver.preconditioner choices: "
               "none|jacobi|sgs|chebyshev|ilut|riluk|muelu|teko|schwarz|schur");
_Static_assert(SUSP_TRI_SCHUR_ILUT == 0 && SUSP_TRI_SCHUR_RILUK == 1 &&
                   SUSP_TRI_SCHUR_SCHWARZ == 2 && SUSP_TRI_SCHUR_BLOCK == 3,
               "gmls.solver.schur_inner choices: ilut|riluk|schwarz|block");
_Static_assert(SUSP_TRI_SCHUR_UPPER == 0 && SUSP_TRI_SCHUR_LOWER == 1 &&
                   SUSP_TRI_SCHUR_DIAGONAL == 2,
               "gmls.solver.schur_block choices: upper|lower|diagonal");
_Static_assert(SUSP_TRI_MUELU_SA == 0 && SUSP_TRI_MUELU_UNSMOOTHED == 1 && SUSP_TRI_MUELU_PG == 2,
               "gmls.solver.muelu_algorithm choices: sa|unsmoothed|pg");
_Static_assert(SUSP_TRI_SCHWARZ_ILUT == 0 && SUSP_TRI_SCHWARZ_RILUK == 1 &&
                   SUSP_TRI_SCHWARZ_KLU2 == 2 && SUSP_TRI_SCHWARZ_ZERO == 0 &&
                   SUSP_TRI_SCHWARZ_ADD == 1,
               "gmls.solver.schwarz_inner / schwarz_combine choices: ilut|riluk|klu2, zero|add");
_Static_assert(SUSP_TRI_SMOOTH_SGS == 0 && SUSP_TRI_SMOOTH_CHEBYSHEV == 1 &&
                   SUSP_TRI_SMOOTH_JACOBI == 2,
               "gmls.solver.muelu_smoother choices: sgs|chebyshev|jacobi");
_Static_assert(SUSP_TRI_TEKO_GAUSS_SEIDEL == 0 && SUSP_TRI_TEKO_JACOBI == 1 &&
                   SUSP_TRI_TEKO_SIMPLE == 2,
               "gmls.solver.teko choices: gauss_seidel|jacobi|simple");
_Static_assert(SUSP_TRI_BLOCK_ILUT == 0 && SUSP_TRI_BLOCK_RILUK == 1 && SUSP_TRI_BLOCK_MUELU == 2 &&
                   SUSP_TRI_BLOCK_KLU2 == 3,
               "gmls.solver.teko_velocity / teko_pressure choices: ilut|riluk|muelu; "
               "schur_velocity / schur_pressure: ilut|riluk|muelu|klu2");

int gmls_solver_option_targets(const susp_opt_target **targets) {
  *targets = gmls_solver_targets;
  return GMLS_SOLVER_NTARGETS;
}

void susp_tri_solver_params_default(susp_tri_solver_params *p) {
  memset(p, 0, sizeof *p);
  /* cannot fail for these targets: unit.test_options_defaults fills them the same way */
  (void)susp_opt_defaults_fill(NULL, &gmls_table, gmls_solver_targets, GMLS_SOLVER_NTARGETS, p);
  p->keep_history = 1;
}

#ifdef SUSP_HAVE_TRILINOS
int gmls_solver_params_from_options(const susp_options *opts, susp_tri_solver_params *p) {
  susp_ctx *ctx = susp_options_ctx(opts);
  susp_tri_solver_params_default(p);
  SUSP_CALL(ctx, susp_options_fill(opts, gmls_solver_targets, GMLS_SOLVER_NTARGETS, p));
  if (p->krylov == SUSP_TRI_CG && !susp_tri_precond_is_symmetric(p->precond))
    return susp_options_error(opts, "gmls.solver.preconditioner",
                              "gmls.solver.preconditioner = %s is not symmetric: CG needs none, "
                              "jacobi, sgs, chebyshev or muelu (or use gmls.solver.krylov = "
                              "gmres)",
                              susp_tri_precond_name(p->precond));
  return SUSP_OK;
}
#endif
