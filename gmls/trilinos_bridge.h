/* Trilinos bridge: our CSR rows -> Tpetra CrsMatrix / MultiVector, solved with Belos and
 * preconditioned with Ifpack2, MueLu or Teko. The only C++ in susp is trilinos_bridge.cpp; this
 * header is plain C (opaque handles, extern "C" functions). Built when SUSP_HAVE_TRILINOS is
 * defined (CMake: Trilinos found and SUSP_WITH_TRILINOS=ON); the parameter struct and its
 * names are usable without Trilinos (gmls/options.c fills them).
 *
 * Types are the ones Debian's Trilinos 13.2 instantiated: double scalars, int local and
 * long long global ordinals, the Kokkos Serial node (parallelism = MPI ranks).
 *
 * Lifecycle (the order matters: Tpetra lives inside MPI):
 *   MPI_Init -> susp_ctx_create -> susp_tri_env_create (Tpetra::initialize on the context's
 *   communicator) -> susp_tri_matrix_create (create, fill, fillComplete) ->
 *   susp_tri_solver_create (preconditioner built once) -> susp_tri_solver_solve (many right-hand
 *   sides, the preconditioner reused) -> susp_tri_solver_destroy -> susp_tri_matrix_destroy ->
 *   susp_tri_env_destroy -> susp_ctx_destroy -> MPI_Finalize (which finalises Tpetra: Kokkos
 *   cannot be initialised again once finalised, so Tpetra is initialised by the first
 *   environment of the process and finalised only at MPI_Finalize, and any number of
 *   environments may be created and destroyed in between).
 * A handle counts the live objects of its environment: destroying the environment while a
 * matrix or solver is alive is a programming error (reported).
 *
 * Errors: every C++ exception is caught at this boundary and becomes a susp error code with the
 * exception's message (SUSP_ERR_INPUT: bad CSR rows or block partition, found before any work;
 * SUSP_ERR_SYSTEM: Trilinos failed; SUSP_ERR_MEMORY: std::bad_alloc). A solve that does not
 * converge is not an error: its outcome comes back in susp_tri_result (the caller decides).
 */
#ifndef SUSP_TRILINOS_BRIDGE_H
#define SUSP_TRILINOS_BRIDGE_H

#include "backend.h"
#include "context.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Rows [row_begin, row_begin + nrows) of a square nglobal x nglobal matrix, owned by this rank.
 * The ranks' row ranges must tile [0, nglobal) in rank order (rank 0 first, contiguous).
 * Columns are global indices in [0, nglobal); duplicates within a row are summed. */
typedef struct susp_tri_csr {
  long long nglobal;       /* global number of rows (= columns) */
  long long row_begin;     /* first global row owned by this rank */
  int nrows;               /* number of rows owned by this rank (may be 0) */
  const long long *rowptr; /* [nrows + 1] offsets into col/val, rowptr[0] = 0, non-decreasing */
  const long long *col;    /* [rowptr[nrows]] global column indices */
  const double *val;       /* [rowptr[nrows]] values, finite */
} susp_tri_csr;

typedef enum susp_tri_krylov {
  SUSP_TRI_GMRES = 0,       /* Belos pseudo-block GMRES (one Krylov space per right-hand side) */
  SUSP_TRI_BLOCK_GMRES = 1, /* Belos block GMRES (one block Krylov space for all of them) */
  SUSP_TRI_CG = 2           /* Belos pseudo-block CG: SPD matrix and symmetric preconditioner */
} susp_tri_krylov;

typedef enum susp_tri_precond {
  SUSP_TRI_PREC_NONE = 0,
  SUSP_TRI_PREC_JACOBI = 1,    /* Ifpack2 relaxation, (damped) Jacobi sweeps */
  SUSP_TRI_PREC_SGS = 2,       /* Ifpack2 relaxation, symmetric Gauss-Seidel (per rank) */
  SUSP_TRI_PREC_CHEBYSHEV = 3, /* Ifpack2 Chebyshev polynomial (symmetric) */
  SUSP_TRI_PREC_ILUT = 4,      /* Ifpack2 ILUT (per rank, nonsymmetric: GMRES only) */
  SUSP_TRI_PREC_RILUK = 5,     /* Ifpack2 RILU(k) (per rank, nonsymmetric: GMRES only) */
  SUSP_TRI_PREC_MUELU = 6,     /* MueLu smoothed aggregation AMG */
  SUSP_TRI_PREC_TEKO = 7,      /* Teko 2x2 block preconditioner (needs the block partition) */
  SUSP_TRI_PREC_SCHWARZ = 8,   /* Ifpack2 AdditiveSchwarz: overlapping subdomains (one per rank,
                                * schwarz_overlap levels of the matrix graph), ILUT or RILU(k) on
                                * each (the ilut_* / riluk_level / ilu_* parameters); one rank:
                                * the inner ILU on the whole matrix (GMRES only) */
  SUSP_TRI_PREC_SCHUR = 9      /* block factorisation on a split into many local unknowns f and a
                                * few global ones g (the block partition: 1 = g, e.g. the body
                                * and multiplier unknowns), K = [A B; C G]: M_A ~ A^-1 from
                                * schur_inner on A alone, the dense S = G - C M_A B replicated on
                                * every rank and LU-factored (LAPACK); applied as y = M_A r_f,
                                * z = S^-1 (r_g - C y), x_f = y - (M_A B) z (GMRES only) */
} susp_tri_precond;

/* M_A of SUSP_TRI_PREC_SCHUR: what approximates A^-1 on the f block. */
typedef enum susp_tri_schur_inner {
  SUSP_TRI_SCHUR_ILUT = 0,    /* Ifpack2 ILUT per rank (block Jacobi between ranks) */
  SUSP_TRI_SCHUR_RILUK = 1,   /* Ifpack2 RILU(k) per rank */
  SUSP_TRI_SCHUR_SCHWARZ = 2, /* Ifpack2 AdditiveSchwarz on A (schwarz_* keys) */
  SUSP_TRI_SCHUR_BLOCK = 3    /* 2 x 2 block preconditioner on A split by field, velocity u
                               * (block value 0) and pressure p (block value 2):
                               * A = [A_uu A_up; A_pu A_pp], schur_block order, schur_velocity on
                               * A_uu and schur_pressure on A_pp (MueLu: multilevel) */
} susp_tri_schur_inner;

/* The triangular order of SUSP_TRI_SCHUR_BLOCK (M_A of the Schur preconditioner). */
typedef enum susp_tri_schur_block {
  SUSP_TRI_SCHUR_UPPER = 0,   /* [A_uu A_up; 0 A_pp]^-1: p = M_pp r_p, u = M_uu (r_u - A_up p) */
  SUSP_TRI_SCHUR_LOWER = 1,   /* [A_uu 0; A_pu A_pp]^-1: u = M_uu r_u, p = M_pp (r_p - A_pu u) */
  SUSP_TRI_SCHUR_DIAGONAL = 2 /* diag(A_uu, A_pp)^-1 */
} susp_tri_schur_block;

/* MueLu's "multigrid algorithm" (every MueLu use: the preconditioner muelu, Teko and Schur
 * blocks). */
typedef enum susp_tri_muelu_algorithm {
  SUSP_TRI_MUELU_SA = 0,         /* smoothed aggregation (prolongator damped by D^-1 A) */
  SUSP_TRI_MUELU_UNSMOOTHED = 1, /* plain (tentative) aggregation prolongator */
  SUSP_TRI_MUELU_PG = 2          /* Petrov-Galerkin smoothed aggregation (nonsymmetric A) */
} susp_tri_muelu_algorithm;

/* The subdomain solver of SUSP_TRI_PREC_SCHWARZ (Ifpack2's "schwarz: inner preconditioner
 * name"). */
typedef enum susp_tri_schwarz_inner {
  SUSP_TRI_SCHWARZ_ILUT = 0,  /* "ILUT" with ilut_fill / ilut_drop / ilu_athresh / ilu_rthresh */
  SUSP_TRI_SCHWARZ_RILUK = 1, /* "RILUK" with riluk_level / ilu_athresh / ilu_rthresh */
  SUSP_TRI_SCHWARZ_KLU2 = 2   /* "AMESOS2" with KLU2: the exact sparse LU of each subdomain
                               * (overlap 0: block Jacobi with exact local solves) */
} susp_tri_schwarz_inner;

/* How the overlapping subdomain results are combined ("schwarz: combine mode"). */
typedef enum susp_tri_schwarz_combine {
  SUSP_TRI_SCHWARZ_ZERO = 0, /* restricted additive Schwarz: each rank keeps its own rows of its
                              * subdomain solution, the overlap part is dropped ("ZERO") */
  SUSP_TRI_SCHWARZ_ADD = 1   /* classical additive Schwarz: overlapping parts summed ("ADD") */
} susp_tri_schwarz_combine;

typedef enum susp_tri_teko_type {
  SUSP_TRI_TEKO_GAUSS_SEIDEL = 0, /* block lower-triangular [A 0; B S]^-1, S = the (1,1) block */
  SUSP_TRI_TEKO_JACOBI = 1,       /* block diagonal diag(A, S)^-1 */
  SUSP_TRI_TEKO_SIMPLE = 2        /* SIMPLE: S = C - B diag(A)^-1 B^T formed explicitly */
} susp_tri_teko_type;

typedef enum susp_tri_muelu_smoother {
  SUSP_TRI_SMOOTH_SGS = 0,
  SUSP_TRI_SMOOTH_CHEBYSHEV = 1,
  SUSP_TRI_SMOOTH_JACOBI = 2
} susp_tri_muelu_smoother;

/* What is applied to each diagonal block inside the Teko preconditioner. */
typedef enum susp_tri_block_inverse {
  SUSP_TRI_BLOCK_ILUT = 0,  /* Ifpack2 ILUT with ilut_fill / ilut_drop */
  SUSP_TRI_BLOCK_RILUK = 1, /* Ifpack2 RILU(riluk_level) */
  SUSP_TRI_BLOCK_MUELU = 2, /* MueLu SA with muelu_smoother */
  SUSP_TRI_BLOCK_KLU2 = 3   /* Schur field blocks only: Amesos2 KLU2 through Ifpack2, the exact
                             * LU of each rank's rows (block Jacobi between ranks); a reference
                             * for how much of the iteration count is the block approximation */
} susp_tri_block_inverse;

typedef struct susp_tri_solver_params {
  susp_tri_krylov krylov;
  susp_tri_precond precond;
  double tol;         /* relative residual ||b - A x|| / ||b - A x0|| to reach */
  int max_iterations; /* over all restarts */
  int restart;        /* GMRES restart length (Krylov vectors per cycle) */
  double ilut_fill;   /* ILUT level of fill (>= 1: nnz per row relative to A's) */
  double ilut_drop;   /* ILUT drop tolerance (absolute) */
  int riluk_level;    /* RILU(k) level of fill k */
  double ilu_athresh; /* ILUT / RILU(k) diagonal perturbation before factoring (Ifpack2's "fact:
                       * absolute threshold" alpha and "fact: relative threshold" rho):
                       * a_ii -> alpha sign(a_ii) + rho a_ii; 0 and 1 leave A as it is */
  double ilu_rthresh;
  int chebyshev_degree;
  int relax_sweeps;     /* Jacobi / SGS sweeps per application */
  double relax_damping; /* Jacobi / SGS damping factor omega */
  susp_tri_muelu_smoother muelu_smoother;
  int muelu_coarse_max; /* MueLu coarse-level size at which coarsening stops */
  susp_tri_muelu_algorithm muelu_algorithm;
  double muelu_drop_tol; /* MueLu "aggregation: drop tol" (0: aggregate on A's whole graph) */
  susp_tri_teko_type teko_type;
  susp_tri_block_inverse teko_velocity_inverse; /* block 0 */
  susp_tri_block_inverse teko_pressure_inverse; /* block 1 (or its Schur complement) */
  double teko_simple_alpha;                     /* SIMPLE pressure-update damping in (0, 1] */
  int schwarz_overlap;                          /* Schwarz: overlap levels (0: block Jacobi) */
  susp_tri_schwarz_inner schwarz_inner;         /* Schwarz: subdomain ILU */
  susp_tri_schwarz_combine schwarz_combine;     /* Schwarz: combine mode */
  susp_tri_schur_inner schur_inner;             /* Schur: M_A ~ A^-1 (with the ilut_* / riluk_level
                                                 * / ilu_* / schwarz_* parameters) */
  susp_tri_schur_block schur_block;             /* Schur, block M_A: triangular order */
  susp_tri_block_inverse schur_velocity;        /* Schur, block M_A: inverse of A_uu */
  susp_tri_block_inverse schur_pressure;        /* Schur, block M_A: inverse of A_pp */
  int schur_velocity_equations; /* Schur, block M_A, MueLu on A_uu: "number of equations" (1 or
                                 * 3: the velocity rows come in triples, one per point) */
  int keep_history;             /* 1: record the residual history of each solve */
} susp_tri_solver_params;

/* Defaults: those of the gmls.solver.* keys in the option table (gmls/options.c, the one place
 * they are written: GMRES(100) + ILUT fill 2 / drop 0, diagonal unperturbed (alpha 0, rho 1),
 * tol 1e-8, 1000 iterations, RILU(0),
 * Chebyshev degree 3, 1 sweep undamped, MueLu SGS smoother and coarse size 500, Teko block
 * Gauss-Seidel with ILUT per block, SIMPLE alpha 0.9, Schwarz overlap 1 with RILU(k) per
 * subdomain, restricted combine, Schur with ILUT on A), history kept. Implemented in C. */
void susp_tri_solver_params_default(susp_tri_solver_params *p);

/* Names for logs and option parsing ("gmres", "block_gmres", "cg"; "none", "jacobi", "sgs",
 * "chebyshev", "ilut", "riluk", "muelu", "teko", "schwarz", "schur"). */
const char *susp_tri_krylov_name(susp_tri_krylov k);
const char *susp_tri_precond_name(susp_tri_precond p);
/* 1 if this preconditioner is symmetric for an SPD matrix (may go with CG): none, Jacobi, SGS
 * (on one rank, and hybrid per-rank SGS on several), Chebyshev, MueLu. */
int susp_tri_precond_is_symmetric(susp_tri_precond p);

/* Outcome of one solve. The history arrays are owned by the solver and stay valid until its
 * next solve or its destruction. */
typedef struct susp_tri_result {
  susp_solver_reason reason; /* converged, max iterations, breakdown (or loss of accuracy) */
  int iterations;            /* Krylov iterations */
  double residual;           /* true relative residual max_k ||b_k - A x_k|| / ||b_k||, computed
                                after the solve (not Belos' recurrence) */
  double achieved_tol;       /* Belos' own final (implicit) relative residual */
  double setup_seconds;      /* preconditioner set-up of this solver (build once) */
  double solve_seconds;      /* this solve */
  int nhistory;              /* entries in history (0 when keep_history = 0) */
  const int *history_iter;   /* [nhistory] iteration number of each entry */
  const double *history;     /* [nhistory] relative residual (max over right-hand sides) */
  char message[256];         /* why it stopped early ("" when converged) */
} susp_tri_result;

typedef struct susp_tri_env susp_tri_env;
typedef struct susp_tri_matrix susp_tri_matrix;
typedef struct susp_tri_solver susp_tri_solver;

/* Initialise Tpetra (and Kokkos) on ctx's communicator; MPI must be initialised. If Tpetra is
 * already initialised (another environment, or the program did it) this environment does not
 * finalise it. ctx must outlive the environment (errors are recorded in it). */
int susp_tri_env_create(susp_ctx *ctx, susp_tri_env **env);
/* Finalise Tpetra if this environment initialised it. Accepts NULL; sets *env to NULL. */
void susp_tri_env_destroy(susp_tri_env **env);

/* Create the Tpetra matrix from this rank's rows, fill it and call fillComplete (collective).
 * Every index is checked first: a bad one is SUSP_ERR_INPUT naming the row and column. */
int susp_tri_matrix_create(susp_tri_env *env, const susp_tri_csr *csr, susp_tri_matrix **A);
/* Replace the values of a matrix with the same pattern (same rows, same columns per row in any
 * order; entries not in the pattern are an input error). Existing solvers keep their old
 * preconditioner until susp_tri_solver_rebuild. Collective. */
int susp_tri_matrix_update(susp_tri_matrix *A, const susp_tri_csr *csr);
/* y = A x on this rank's rows: x, y [nvec][nrows] (each vector contiguous). Collective. */
int susp_tri_matrix_apply(susp_tri_matrix *A, int nvec, const double *x, double *y);
/* Global number of stored entries. */
long long susp_tri_matrix_nnz(const susp_tri_matrix *A);
void susp_tri_matrix_destroy(susp_tri_matrix **A);

/* The most global unknowns SUSP_TRI_PREC_SCHUR takes (S is dense, ng x ng on every rank). */
enum { SUSP_TRI_SCHUR_MAX_GLOBAL = 4096 };

/* Build a Belos solver and its preconditioner for A (collective; the preconditioner is built
 * here, once). block: [nrows] one value per row of this rank, needed only for
 * SUSP_TRI_PREC_TEKO (0 velocity, 1 pressure) and SUSP_TRI_PREC_SCHUR (0 or 2 the f block,
 * 1 the global unknowns g, 1 .. SUSP_TRI_SCHUR_MAX_GLOBAL of them over all ranks, on any rank;
 * within f, 2 marks the pressure rows, 0 the velocity rows: only schur_inner =
 * SUSP_TRI_SCHUR_BLOCK uses the difference, and it needs both); else may be NULL; copied.
 * CG with a nonsymmetric preconditioner (ILUT, RILUK, Teko, Schwarz, Schur) is an input error.
 * The solver holds A (A must outlive it). */
int susp_tri_solver_create(susp_tri_matrix *A, const susp_tri_solver_params *p, const int *block,
                           susp_tri_solver **solver);
/* Rebuild the preconditioner from A's current values (after susp_tri_matrix_update). */
int susp_tri_solver_rebuild(susp_tri_solver *solver);
/* Solve A x_k = b_k for nrhs right-hand sides (collective). b, x: [nrhs][nrows] on this rank's
 * rows; x holds the initial guess on entry and the solution on return. Returns SUSP_OK whenever
 * the solver ran (check res->reason); an error code only when it could not run. */
int susp_tri_solver_solve(susp_tri_solver *solver, int nrhs, const double *b, double *x,
                          susp_tri_result *res);
void susp_tri_solver_destroy(susp_tri_solver **solver);

/* The gmls.solver.* options (gmls/options.c, registered with gmls_option_table) into p.
 * CG with a nonsymmetric preconditioner is an input error citing the case-file line. */
int gmls_solver_params_from_options(const susp_options *opts, susp_tri_solver_params *p);
/* Where each gmls.solver.* key goes in susp_tri_solver_params (the table that
 * susp_tri_solver_params_default fills from); returns the count. */
int gmls_solver_option_targets(const susp_opt_target **targets);

#ifdef __cplusplus
}
#endif

#endif
