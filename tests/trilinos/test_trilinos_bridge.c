/* The Trilinos bridge (gmls/trilinos_bridge.h) on matrices assembled here, in C, with exactly
 * known spectra so that every error bound below is a theorem, not a fitted tolerance:
 *   - 3D Poisson, 7-point, Dirichlet, n^3 unknowns, h = 1/(n+1): eigenvalues
 *     (2/h^2) sum_d (1 - cos(k_d pi h)), k_d = 1..n (separable 1D Dirichlet spectra), so
 *     lambda_min = (6/h^2)(1 - cos(pi h)) and ||e||_2 <= ||b - A x||_2 / lambda_min.
 *   - 3D convection-diffusion -Lap u + beta . grad u with central differences and constant beta:
 *     the convection matrix is exactly skew-symmetric, so the symmetric part of A is the
 *     Laplacian L and x^T A x = x^T L x >= lambda_min(L) ||x||^2, hence again
 *     ||e||_2 <= ||b - A x||_2 / lambda_min(L) (A nonsymmetric).
 *   - a small 2x2 block saddle-point system [A B^T; B -C] (C > 0): the bound uses its smallest
 *     singular value, computed by LAPACK's dense SVD (LAPACKE_dgesvd).
 * The residual ||b - A x|| is computed here from the gathered solution, independently of the
 * bridge (which reports its own true residual; both are checked).
 *
 * Run on 1 and 2 ranks (ctest mpi.test_trilinos_bridge.np1/np2). On 2 ranks every problem is
 * also solved on one rank (MPI_COMM_SELF) and the two solutions must agree within the sum of
 * their error bounds (each is within its bound of the same exact solution).
 */
#include <lapacke.h>
#include <math.h>
#include <mpi.h>
#include <stdlib.h>
#include <string.h>

#include "gmls.h"
#include "options.h"
#include "susp_test.h"
#include "trilinos_bridge.h"

typedef struct fixture {
  susp_ctx *ctx;      /* on MPI_COMM_WORLD */
  susp_ctx *self;     /* on MPI_COMM_SELF (the one-rank reference) */
  susp_tri_env *env;  /* Tpetra on the world communicator */
  susp_tri_env *envs; /* same Tpetra, maps on MPI_COMM_SELF (does not own Tpetra) */
} fixture;

/* Global CSR of a test matrix, assembled in full on every rank (small sizes only). */
typedef struct gcsr {
  long long n;
  long long *rowptr; /* [n + 1] */
  long long *col;    /* [nnz] */
  double *val;       /* [nnz] */
  double lambda_min; /* lower bound on the smallest singular value (see the file comment) */
} gcsr;

static void gcsr_free(gcsr *a) {
  free(a->rowptr);
  free(a->col);
  free(a->val);
  memset(a, 0, sizeof *a);
}

/* 7-point -Lap u + beta . grad u on n^3 interior points of the unit cube, Dirichlet u = 0.
 * Row-major index (i, j, k) -> i + n (j + n k). beta = 0: the SPD Poisson matrix. */
static void assemble_convdiff(int n, const double beta[3], gcsr *a) {
  const double h = 1.0 / (n + 1), h2 = h * h;
  a->n = (long long)n * n * n;
  a->rowptr = malloc(sizeof(long long) * (size_t)(a->n + 1));
  a->col = malloc(sizeof(long long) * (size_t)(7 * a->n));
  a->val = malloc(sizeof(double) * (size_t)(7 * a->n));
  long long nnz = 0;
  a->rowptr[0] = 0;
  for (int k = 0; k < n; k++)
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n; i++) {
        const int idx[3] = {i, j, k};
        const long long row = i + (long long)n * (j + (long long)n * k);
        const long long stride[3] = {1, n, (long long)n * n};
        a->col[nnz] = row;
        a->val[nnz++] = 6.0 / h2;
        for (int d = 0; d < 3; d++) {
          /* neighbour -1: -1/h^2 - beta_d / (2h); neighbour +1: -1/h^2 + beta_d / (2h) */
          if (idx[d] > 0) {
            a->col[nnz] = row - stride[d];
            a->val[nnz++] = -1.0 / h2 - beta[d] / (2 * h);
          }
          if (idx[d] < n - 1) {
            a->col[nnz] = row + stride[d];
            a->val[nnz++] = -1.0 / h2 + beta[d] / (2 * h);
          }
        }
        a->rowptr[row + 1] = nnz;
      }
  a->lambda_min = 6.0 / h2 * (1.0 - cos(M_PI * h));
}

/* y = A x, rows [r0, r1) of the global CSR, x global. */
static void gcsr_apply_rows(const gcsr *a, long long r0, long long r1, const double *x, double *y) {
  for (long long r = r0; r < r1; r++) {
    double s = 0;
    for (long long k = a->rowptr[r]; k < a->rowptr[r + 1]; k++)
      s += a->val[k] * x[a->col[k]];
    y[r - r0] = s;
  }
}

/* This rank's rows of a: [r0, r1) by the same split as the bridge expects (contiguous, in rank
 * order). The arrays point into a (shifted rowptr copied into *rowptr_out, owned). */
static susp_tri_csr local_rows(const gcsr *a, int rank, int size, long long **rowptr_out) {
  const long long r0 = a->n * rank / size, r1 = a->n * (rank + 1) / size;
  long long *rp = malloc(sizeof(long long) * (size_t)(r1 - r0 + 1));
  for (long long r = r0; r <= r1; r++)
    rp[r - r0] = a->rowptr[r] - a->rowptr[r0];
  *rowptr_out = rp;
  susp_tri_csr c = {a->n, r0, (int)(r1 - r0), rp, a->col + a->rowptr[r0], a->val + a->rowptr[r0]};
  return c;
}

/* Known solution: smooth plus a deterministic rough part (so no preconditioner is exact). */
static double exact_value(long long g) {
  return sin(0.37 * (double)g) + 0.5 * cos(0.011 * (double)g * (double)(g % 7));
}

typedef struct outcome {
  double resid_bridge; /* the bridge's true relative residual */
  double resid_here;   /* ||b - A x|| / ||b| computed in this test */
  double err;          /* ||x - x_exact||_2 */
  double bound;        /* ||b - A x||_2 / lambda_min */
  double bnorm;
  int world_root_in_comm; /* 1 if MPI_COMM_WORLD rank 0 is in the solve's communicator */
  int hist_last_iter;     /* last history entry (the solver's arrays die with it) */
  double hist_last;
  susp_tri_result res;
  double *x; /* [n] gathered solution, owned */
} outcome;

/* Solve a x = a x_exact on ctx's communicator with parameters p; gather x; residual and error
 * against x_exact computed here. block: [n] global block of each unknown (Teko) or NULL. */
static outcome solve_case(susp_ctx *ctx, susp_tri_env *env, const gcsr *a,
                          const susp_tri_solver_params *p, const int *block) {
  int rank = susp_ctx_rank(ctx), size = susp_ctx_size(ctx);
  MPI_Comm comm = susp_ctx_comm(ctx);
  const long long n = a->n;
  double *xe = malloc(sizeof(double) * (size_t)n), *b = malloc(sizeof(double) * (size_t)n);
  for (long long g = 0; g < n; g++)
    xe[g] = exact_value(g);
  gcsr_apply_rows(a, 0, n, xe, b);
  long long *rp = NULL;
  susp_tri_csr c = local_rows(a, rank, size, &rp);
  susp_tri_matrix *A = NULL;
  assert_int_equal(susp_tri_matrix_create(env, &c, &A), 0);
  susp_tri_solver *s = NULL;
  int rc = susp_tri_solver_create(A, p, block ? block + c.row_begin : NULL, &s);
  if (rc) susp_error_print(ctx);
  assert_int_equal(rc, 0);
  double *xl = calloc((size_t)c.nrows + 1, sizeof(double));
  outcome o;
  memset(&o, 0, sizeof o);
  rc = susp_tri_solver_solve(s, 1, b + c.row_begin, xl, &o.res);
  if (rc) susp_error_print(ctx);
  assert_int_equal(rc, 0);
  /* gather the solution in row order */
  int *counts = malloc(sizeof(int) * (size_t)size), *displs = malloc(sizeof(int) * (size_t)size);
  for (int r = 0; r < size; r++) {
    const long long r0 = n * r / size, r1 = n * (r + 1) / size;
    counts[r] = (int)(r1 - r0);
    displs[r] = (int)r0;
  }
  o.x = malloc(sizeof(double) * (size_t)n);
  MPI_Allgatherv(xl, c.nrows, MPI_DOUBLE, o.x, counts, displs, MPI_DOUBLE, comm);
  double *ax = malloc(sizeof(double) * (size_t)n);
  gcsr_apply_rows(a, 0, n, o.x, ax);
  double rr = 0, bb = 0, ee = 0;
  for (long long g = 0; g < n; g++) {
    rr += (b[g] - ax[g]) * (b[g] - ax[g]);
    bb += b[g] * b[g];
    ee += (o.x[g] - xe[g]) * (o.x[g] - xe[g]);
  }
  o.resid_bridge = o.res.residual;
  o.resid_here = sqrt(rr / bb);
  o.bnorm = sqrt(bb);
  o.err = sqrt(ee);
  o.bound = sqrt(rr) / a->lambda_min;
  int wrank = 0, root_here = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &wrank);
  MPI_Allreduce((int[]){wrank == 0}, &root_here, 1, MPI_INT, MPI_MAX, comm);
  o.world_root_in_comm = root_here;
  if (o.res.nhistory > 0) {
    o.hist_last_iter = o.res.history_iter[o.res.nhistory - 1];
    o.hist_last = o.res.history[o.res.nhistory - 1];
  }
  o.res.history = NULL; /* owned by the solver, destroyed here */
  o.res.history_iter = NULL;
  susp_tri_solver_destroy(&s);
  susp_tri_matrix_destroy(&A);
  free(ax);
  free(counts);
  free(displs);
  free(xl);
  free(rp);
  free(xe);
  free(b);
  return o;
}

/* Assert convergence, the residual (ours and the bridge's) and the error bound. The Belos
 * tolerance is on the recurrence (implicit) residual; the true one differs from it by
 * rounding, O(eps kappa), far below 1e-12 at these sizes (kappa < 1e3). */
static void check_outcome(const char *what, const outcome *o, double tol) {
  if (o->res.reason != SUSP_SOLVER_CONVERGED)
    fail_msg("%s: reason %d (%s) after %d iterations", what, (int)o->res.reason, o->res.message,
             o->res.iterations);
  if (!(o->resid_here <= tol + 1e-12))
    fail_msg("%s: true residual %.3g > tol %.3g", what, o->resid_here, tol);
  assert_close(o->resid_bridge, o->resid_here, 1e-13 + 1e-6 * o->resid_here);
  /* the exact bound ||e|| <= ||r|| / sigma_min, with rounding of the residual evaluation */
  if (!(o->err <= o->bound * (1 + 1e-6) + 1e-12))
    fail_msg("%s: error %.3g above its bound %.3g", what, o->err, o->bound);
  /* Belos prints its residuals on MPI_COMM_WORLD rank 0 only: the history exists when the
   * communicator holds that rank (always, except the one-rank reference on rank 1) */
  if (o->world_root_in_comm) assert_true(o->res.nhistory >= 1 || o->res.iterations == 0);
}

/* On 2 ranks: the one-rank (MPI_COMM_SELF) solution agrees within the two error bounds. */
static void check_against_one_rank(fixture *fx, const gcsr *a, const susp_tri_solver_params *p,
                                   const int *block, const outcome *o, const char *what) {
  if (susp_ctx_size(fx->ctx) == 1) return;
  outcome o1 = solve_case(fx->self, fx->envs, a, p, block);
  check_outcome(what, &o1, p->tol);
  double dd = 0, xx = 0;
  for (long long g = 0; g < a->n; g++) {
    dd += (o->x[g] - o1.x[g]) * (o->x[g] - o1.x[g]);
    xx += o1.x[g] * o1.x[g];
  }
  if (!(sqrt(dd) <= (o->bound + o1.bound) * (1 + 1e-6) + 1e-12))
    fail_msg("%s: np=2 vs np=1 differ by %.3g > %.3g", what, sqrt(dd), o->bound + o1.bound);
  if (susp_ctx_rank(fx->ctx) == 0)
    printf("    np=1: %d iterations; |x2 - x1| / |x1| = %.2e\n", o1.res.iterations, sqrt(dd / xx));
  free(o1.x);
}

static const susp_tri_precond all_prec[] = {
    SUSP_TRI_PREC_NONE, SUSP_TRI_PREC_JACOBI, SUSP_TRI_PREC_SGS,   SUSP_TRI_PREC_CHEBYSHEV,
    SUSP_TRI_PREC_ILUT, SUSP_TRI_PREC_RILUK,  SUSP_TRI_PREC_MUELU, SUSP_TRI_PREC_SCHWARZ};

static void run_matrix(fixture *fx, const gcsr *a, int symmetric, const char *name) {
  const susp_tri_krylov kry[] = {SUSP_TRI_GMRES, SUSP_TRI_BLOCK_GMRES, SUSP_TRI_CG};
  for (int ik = 0; ik < 3; ik++)
    for (int ip = 0; ip < (int)(sizeof all_prec / sizeof all_prec[0]); ip++) {
      if (kry[ik] == SUSP_TRI_CG && (!symmetric || !susp_tri_precond_is_symmetric(all_prec[ip])))
        continue;
      susp_tri_solver_params p;
      susp_tri_solver_params_default(&p);
      p.krylov = kry[ik];
      p.precond = all_prec[ip];
      p.tol = 1e-10;
      p.max_iterations = 2000;
      p.restart = 100;
      char what[128];
      snprintf(what, sizeof what, "%s %s + %s", name, susp_tri_krylov_name(p.krylov),
               susp_tri_precond_name(p.precond));
      outcome o = solve_case(fx->ctx, fx->env, a, &p, NULL);
      if (susp_ctx_rank(fx->ctx) == 0)
        printf("  %-34s %4d it, resid %.2e, err %.2e (bound %.2e), setup %.3f s, solve %.3f s\n",
               what, o.res.iterations, o.resid_here, o.err, o.bound, o.res.setup_seconds,
               o.res.solve_seconds);
      check_outcome(what, &o, p.tol);
      /* the history ends at the final iteration with Belos' final relative residual */
      assert_int_equal(o.hist_last_iter, o.res.iterations);
      assert_true(o.hist_last <= p.tol);
      check_against_one_rank(fx, a, &p, NULL, &o, what);
      free(o.x);
    }
}

static void test_poisson_all_combinations(void **state) {
  fixture *fx = *state;
  gcsr a;
  const double beta[3] = {0, 0, 0};
  assemble_convdiff(14, beta, &a);
  run_matrix(fx, &a, 1, "poisson");
  gcsr_free(&a);
}

static void test_convdiff_all_combinations(void **state) {
  fixture *fx = *state;
  gcsr a;
  /* cell Peclet |beta| h / 2 = 0.67 < 1: central differences stay an M-matrix-like operator */
  const double beta[3] = {20.0, -10.0, 5.0};
  assemble_convdiff(14, beta, &a);
  /* the convection part must be exactly skew: A + A^T = 2 L (checked on a few entries) */
  assert_close(a.val[1] + a.val[a.rowptr[1] + 1], -2.0 * 15 * 15, 1e-9);
  run_matrix(fx, &a, 0, "convdiff");
  gcsr_free(&a);
}

/* An environment destroyed and created again in one process (a second GMLS backend: susp
 * compare with two GMLS runs): Kokkos cannot be initialised twice, so Tpetra stays initialised
 * until MPI_Finalize (gmls/trilinos_bridge.cpp, finalize_tpetra_at_mpi_finalize). Until
 * 2026-12-18 the first environment finalised it and the next solve failed ("Kokkos is not
 * initialized"). Asserted: the new environment solves Poisson (CG + MueLu) to its tolerance, on
 * both communicators, twice over. */
static void test_env_recreated(void **state) {
  fixture *fx = *state;
  gcsr a;
  const double beta[3] = {0, 0, 0};
  assemble_convdiff(8, beta, &a);
  susp_tri_solver_params p;
  susp_tri_solver_params_default(&p);
  p.krylov = SUSP_TRI_CG;
  p.precond = SUSP_TRI_PREC_MUELU;
  p.tol = 1e-10;
  for (int round = 0; round < 2; round++) {
    susp_tri_env_destroy(&fx->env);
    susp_tri_env_destroy(&fx->envs);
    assert_int_equal(susp_tri_env_create(fx->ctx, &fx->env), 0);
    assert_int_equal(susp_tri_env_create(fx->self, &fx->envs), 0);
    outcome o = solve_case(fx->ctx, fx->env, &a, &p, NULL);
    check_outcome("poisson after a new environment", &o, p.tol);
    free(o.x);
  }
  gcsr_free(&a);
}

/* Max iterations and a singular system: outcomes, not crashes or error codes. */
static void test_outcomes(void **state) {
  fixture *fx = *state;
  gcsr a;
  const double beta[3] = {0, 0, 0};
  assemble_convdiff(12, beta, &a);
  susp_tri_solver_params p;
  susp_tri_solver_params_default(&p);
  p.krylov = SUSP_TRI_CG;
  p.precond = SUSP_TRI_PREC_NONE;
  p.tol = 1e-12;
  p.max_iterations = 5;
  outcome o = solve_case(fx->ctx, fx->env, &a, &p, NULL);
  assert_int_equal(o.res.reason, SUSP_SOLVER_MAX_ITERATIONS);
  assert_int_equal(o.res.iterations, 5);
  assert_true(o.resid_here > p.tol);
  assert_true(strlen(o.res.message) > 0);
  /* every iteration is in the history, the last one being the fifth */
  assert_true(o.res.nhistory >= 5);
  assert_int_equal(o.hist_last_iter, 5);
  free(o.x);

  /* singular: the pure-Neumann graph Laplacian (rows sum to zero) with an inconsistent
   * right-hand side (a constant: not orthogonal to the null space) has no solution; GMRES must
   * stop without converging and say so. */
  gcsr s;
  assemble_convdiff(8, beta, &s);
  for (long long r = 0; r < s.n; r++) {
    double off = 0;
    long long kd = -1;
    for (long long k = s.rowptr[r]; k < s.rowptr[r + 1]; k++)
      if (s.col[k] == r)
        kd = k;
      else
        off += s.val[k];
    s.val[kd] = -off;
  }
  int rank = susp_ctx_rank(fx->ctx), size = susp_ctx_size(fx->ctx);
  long long *rp = NULL;
  susp_tri_csr c = local_rows(&s, rank, size, &rp);
  susp_tri_matrix *A = NULL;
  assert_int_equal(susp_tri_matrix_create(fx->env, &c, &A), 0);
  susp_tri_solver *sv = NULL;
  susp_tri_solver_params_default(&p);
  p.tol = 1e-10;
  p.max_iterations = 200;
  p.restart = 30;
  p.precond = SUSP_TRI_PREC_JACOBI;
  assert_int_equal(susp_tri_solver_create(A, &p, NULL, &sv), 0);
  double *bl = malloc(sizeof(double) * (size_t)(c.nrows + 1)),
         *xl = calloc((size_t)c.nrows + 1, sizeof(double));
  for (int i = 0; i < c.nrows; i++)
    bl[i] = 1.0;
  susp_tri_result res;
  assert_int_equal(susp_tri_solver_solve(sv, 1, bl, xl, &res), 0);
  if (rank == 0)
    printf("  singular: reason %d, %d iterations, residual %.3g: %s\n", (int)res.reason,
           res.iterations, res.residual, res.message);
  assert_true(res.reason == SUSP_SOLVER_MAX_ITERATIONS || res.reason == SUSP_SOLVER_BREAKDOWN);
  /* A is symmetric with A 1 = 0, so b = 1 spans part of null(A), orthogonal to range(A):
   * ||b - A x||^2 = ||b||^2 + ||A x||^2 >= ||b||^2 for every x, the relative residual >= 1 */
  assert_true(res.residual >= 1.0 - 1e-12);
  susp_tri_solver_destroy(&sv);
  susp_tri_matrix_destroy(&A);
  free(bl);
  free(xl);
  free(rp);
  gcsr_free(&s);
  gcsr_free(&a);
}

/* Bad input comes back as an error code with a message, not an abort. */
static void test_bad_input(void **state) {
  fixture *fx = *state;
  susp_ctx *ctx = fx->ctx;
  int rank = susp_ctx_rank(ctx), size = susp_ctx_size(ctx);
  gcsr a;
  const double beta[3] = {0, 0, 0};
  assemble_convdiff(6, beta, &a);
  long long *rp = NULL;
  susp_tri_csr c = local_rows(&a, rank, size, &rp);
  /* a column index out of range on the last rank only: every rank returns the error */
  long long *col = malloc(sizeof(long long) * (size_t)(c.rowptr[c.nrows] + 1));
  memcpy(col, c.col, sizeof(long long) * (size_t)c.rowptr[c.nrows]);
  if (rank == size - 1) col[c.rowptr[c.nrows] - 1] = a.n + 3;
  susp_tri_csr bad = c;
  bad.col = col;
  susp_tri_matrix *A = NULL;
  assert_int_equal(susp_tri_matrix_create(fx->env, &bad, &A), SUSP_ERR_INPUT);
  assert_null(A);
  if (rank == size - 1) assert_non_null(strstr(susp_error_message(ctx), "out of range"));
  susp_error_clear(ctx);
  /* rows that do not tile [0, nglobal) */
  bad = c;
  bad.nglobal = a.n + 1;
  assert_int_equal(susp_tri_matrix_create(fx->env, &bad, &A), SUSP_ERR_INPUT);
  susp_error_clear(ctx);
  /* a good matrix; CG with a nonsymmetric preconditioner is refused */
  assert_int_equal(susp_tri_matrix_create(fx->env, &c, &A), 0);
  assert_int_equal(susp_tri_matrix_nnz(A), a.rowptr[a.n]);
  susp_tri_solver_params p;
  susp_tri_solver_params_default(&p);
  p.krylov = SUSP_TRI_CG;
  p.precond = SUSP_TRI_PREC_ILUT;
  susp_tri_solver *s = NULL;
  assert_int_equal(susp_tri_solver_create(A, &p, NULL, &s), SUSP_ERR_INPUT);
  assert_non_null(strstr(susp_error_message(ctx), "symmetric"));
  susp_error_clear(ctx);
  /* Teko without a block partition */
  p.krylov = SUSP_TRI_GMRES;
  p.precond = SUSP_TRI_PREC_TEKO;
  assert_int_equal(susp_tri_solver_create(A, &p, NULL, &s), SUSP_ERR_INPUT);
  susp_error_clear(ctx);
  /* an exception thrown inside Trilinos (Ifpack2 rejects an ILUT fill level below 1) is
   * caught at the boundary and becomes SUSP_ERR_SYSTEM with Trilinos' message */
  p.precond = SUSP_TRI_PREC_ILUT;
  p.ilut_fill = 0.5;
  assert_int_equal(susp_tri_solver_create(A, &p, NULL, &s), SUSP_ERR_SYSTEM);
  assert_null(s);
  assert_non_null(strstr(susp_error_message(ctx), "Trilinos"));
  if (rank == 0) printf("  caught: %.160s\n", susp_error_message(ctx));
  susp_error_clear(ctx);
  /* the matrix still works after the failures: apply it to ones (row sums) */
  double *x = malloc(sizeof(double) * (size_t)(c.nrows + 1)),
         *y = malloc(sizeof(double) * (size_t)(c.nrows + 1));
  for (int i = 0; i < c.nrows; i++)
    x[i] = 1.0;
  assert_int_equal(susp_tri_matrix_apply(A, 1, x, y), 0);
  for (int i = 0; i < c.nrows; i++) {
    double sum = 0;
    for (long long k = c.rowptr[i]; k < c.rowptr[i + 1]; k++)
      sum += c.val[k];
    assert_close(y[i], sum, 1e-9 * fabs(c.val[c.rowptr[i]]));
  }
  susp_tri_matrix_destroy(&A);
  free(x);
  free(y);
  free(col);
  free(rp);
  gcsr_free(&a);
}

/* Several right-hand sides with one preconditioner (built once), block GMRES and GMRES. */
static void test_many_rhs(void **state) {
  fixture *fx = *state;
  susp_ctx *ctx = fx->ctx;
  int rank = susp_ctx_rank(ctx), size = susp_ctx_size(ctx);
  gcsr a;
  const double beta[3] = {3, 2, 1};
  assemble_convdiff(10, beta, &a);
  long long *rp = NULL;
  susp_tri_csr c = local_rows(&a, rank, size, &rp);
  susp_tri_matrix *A = NULL;
  assert_int_equal(susp_tri_matrix_create(fx->env, &c, &A), 0);
  const int nrhs = 3, n = c.nrows;
  double *xe = malloc(sizeof(double) * (size_t)a.n * nrhs),
         *b = malloc(sizeof(double) * (size_t)(n * nrhs + 1)),
         *x = calloc((size_t)(n * nrhs + 1), sizeof(double)),
         *tmp = malloc(sizeof(double) * (size_t)a.n);
  for (int k = 0; k < nrhs; k++) {
    for (long long g = 0; g < a.n; g++)
      xe[k * a.n + g] = exact_value(g + 1000 * k);
    gcsr_apply_rows(&a, c.row_begin, c.row_begin + n, xe + k * a.n, tmp);
    memcpy(b + (size_t)k * n, tmp, sizeof(double) * (size_t)n);
  }
  const susp_tri_krylov kry[2] = {SUSP_TRI_BLOCK_GMRES, SUSP_TRI_GMRES};
  for (int ik = 0; ik < 2; ik++) {
    susp_tri_solver_params p;
    susp_tri_solver_params_default(&p);
    p.krylov = kry[ik];
    p.precond = SUSP_TRI_PREC_MUELU;
    p.tol = 1e-10;
    susp_tri_solver *s = NULL;
    assert_int_equal(susp_tri_solver_create(A, &p, NULL, &s), 0);
    for (int round = 0; round < 2; round++) { /* the same solver, twice */
      memset(x, 0, sizeof(double) * (size_t)(n * nrhs));
      susp_tri_result res;
      assert_int_equal(susp_tri_solver_solve(s, nrhs, b, x, &res), 0);
      assert_int_equal(res.reason, SUSP_SOLVER_CONVERGED);
      assert_true(res.residual <= p.tol + 1e-12);
      double emax = 0;
      for (int k = 0; k < nrhs; k++)
        for (int i = 0; i < n; i++)
          emax = fmax(emax, fabs(x[k * n + i] - xe[k * a.n + c.row_begin + i]));
      /* max-norm error <= 2-norm error <= ||r|| / lambda_min (file comment), ||b|| <= its
       * sum over right-hand sides */
      double bb = 0;
      for (int k = 0; k < nrhs * n; k++)
        bb += b[k] * b[k];
      MPI_Allreduce(MPI_IN_PLACE, &bb, 1, MPI_DOUBLE, MPI_SUM, susp_ctx_comm(ctx));
      assert_true(emax <= res.residual * sqrt(bb) / a.lambda_min * (1 + 1e-6) + 1e-12);
      if (rank == 0)
        printf("  %d rhs %s + muelu: %d iterations, residual %.2e\n", nrhs,
               susp_tri_krylov_name(p.krylov), res.iterations, res.residual);
    }
    susp_tri_solver_destroy(&s);
  }
  /* update the values (same pattern, scaled by 2): the rebuilt solver solves 2 A x = b */
  double *v2 = malloc(sizeof(double) * (size_t)(c.rowptr[n] + 1));
  for (long long k = 0; k < c.rowptr[n]; k++)
    v2[k] = 2 * c.val[k];
  susp_tri_csr c2 = c;
  c2.val = v2;
  assert_int_equal(susp_tri_matrix_update(A, &c2), 0);
  double *y = malloc(sizeof(double) * (size_t)(n + 1));
  assert_int_equal(susp_tri_matrix_apply(A, 1, xe + c.row_begin, y), 0);
  for (int i = 0; i < n; i++)
    assert_close(y[i], 2 * b[i], 1e-9 * fabs(b[i]) + 1e-9);
  free(y);
  free(v2);
  susp_tri_matrix_destroy(&A);
  free(xe);
  free(b);
  free(x);
  free(tmp);
  free(rp);
  gcsr_free(&a);
}

/* Stokes-like saddle point [A B^T; B -C]: A the Poisson matrix on nu = n^3 points (one
 * velocity component), B (np x nu) a forward difference in x from each pressure cell (2x2x2
 * velocity points), C = c0 I with c0 > 0 (a stabilisation). Unknowns interleaved: 8 velocities
 * then 1 pressure, so the block partition is not contiguous. */
static void assemble_saddle(int n, gcsr *k, int **block) {
  gcsr a;
  const double beta[3] = {0, 0, 0};
  assemble_convdiff(n, beta, &a);
  const int m = n / 2, nu = n * n * n, npr = m * m * m, nt = nu + npr;
  const double h = 1.0 / (n + 1), c0 = 1.0;
  /* global index of velocity u and pressure q */
#define GU(u) ((long long)(u) + (u) / 8)
#define GP(q) (9LL * (q) + 8)
  double *dense = calloc((size_t)nt * nt, sizeof(double));
  for (int r = 0; r < nu; r++)
    for (long long e = a.rowptr[r]; e < a.rowptr[r + 1]; e++)
      dense[GU(r) * nt + GU(a.col[e])] += a.val[e];
  for (int ck = 0; ck < m; ck++)
    for (int cj = 0; cj < m; cj++)
      for (int ci = 0; ci < m; ci++) {
        const int q = ci + m * (cj + m * ck);
        for (int dz = 0; dz < 2; dz++)
          for (int dy = 0; dy < 2; dy++) {
            const int u0 = 2 * ci + n * (2 * cj + dy + n * (2 * ck + dz)), u1 = u0 + 1;
            const double w = 1.0 / (4 * h); /* (u1 - u0)/h averaged over 4 pairs */
            dense[GP(q) * nt + GU(u1)] += w;
            dense[GP(q) * nt + GU(u0)] -= w;
            dense[GU(u1) * nt + GP(q)] += w; /* B^T */
            dense[GU(u0) * nt + GP(q)] -= w;
          }
        dense[GP(q) * nt + GP(q)] -= c0;
      }
  *block = malloc(sizeof(int) * (size_t)nt);
  for (int u = 0; u < nu; u++)
    (*block)[GU(u)] = 0;
  for (int q = 0; q < npr; q++)
    (*block)[GP(q)] = 1;
#undef GU
#undef GP
  /* dense -> CSR */
  k->n = nt;
  k->rowptr = malloc(sizeof(long long) * (size_t)(nt + 1));
  long long nnz = 0;
  for (long long i = 0; i < (long long)nt * nt; i++)
    nnz += dense[i] != 0;
  k->col = malloc(sizeof(long long) * (size_t)nnz);
  k->val = malloc(sizeof(double) * (size_t)nnz);
  nnz = 0;
  k->rowptr[0] = 0;
  for (int r = 0; r < nt; r++) {
    for (int cc = 0; cc < nt; cc++)
      if (dense[(size_t)r * nt + cc] != 0) {
        k->col[nnz] = cc;
        k->val[nnz++] = dense[(size_t)r * nt + cc];
      }
    k->rowptr[r + 1] = nnz;
  }
  /* smallest singular value of K (dense SVD, LAPACK) for the error bound */
  double *sv = malloc(sizeof(double) * (size_t)nt), *superb = malloc(sizeof(double) * nt);
  int info =
      LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'N', nt, nt, dense, nt, sv, NULL, 1, NULL, 1, superb);
  assert_int_equal(info, 0);
  k->lambda_min = sv[nt - 1];
  free(sv);
  free(superb);
  free(dense);
  gcsr_free(&a);
}

static void test_saddle_teko(void **state) {
  fixture *fx = *state;
  gcsr k;
  int *block = NULL;
  assemble_saddle(8, &k, &block);
  const susp_tri_teko_type types[3] = {SUSP_TRI_TEKO_GAUSS_SEIDEL, SUSP_TRI_TEKO_JACOBI,
                                       SUSP_TRI_TEKO_SIMPLE};
  const char *tnames[3] = {"block GS", "block Jacobi", "SIMPLE"};
  const susp_tri_block_inverse invs[3] = {SUSP_TRI_BLOCK_ILUT, SUSP_TRI_BLOCK_RILUK,
                                          SUSP_TRI_BLOCK_MUELU};
  const char *inames[3] = {"ILUT", "RILUK", "MueLu"};
  int unprec_iters = 0;
  {
    susp_tri_solver_params p;
    susp_tri_solver_params_default(&p);
    p.precond = SUSP_TRI_PREC_NONE;
    p.tol = 1e-10;
    p.restart = 200;
    outcome o = solve_case(fx->ctx, fx->env, &k, &p, NULL);
    check_outcome("saddle gmres + none", &o, p.tol);
    unprec_iters = o.res.iterations;
    if (susp_ctx_rank(fx->ctx) == 0)
      printf("  saddle (%lld unknowns, sigma_min %.3g) gmres + none: %d it\n", k.n, k.lambda_min,
             unprec_iters);
    free(o.x);
  }
  for (int it = 0; it < 3; it++)
    for (int ii = 0; ii < 3; ii++) {
      for (int ik = 0; ik < 2; ik++) {
        susp_tri_solver_params p;
        susp_tri_solver_params_default(&p);
        p.krylov = ik == 0 ? SUSP_TRI_GMRES : SUSP_TRI_BLOCK_GMRES;
        p.precond = SUSP_TRI_PREC_TEKO;
        p.teko_type = types[it];
        p.teko_velocity_inverse = invs[ii];
        p.teko_pressure_inverse = invs[ii];
        p.tol = 1e-10;
        p.restart = 200;
        char what[128];
        snprintf(what, sizeof what, "saddle %s + teko %s/%s", susp_tri_krylov_name(p.krylov),
                 tnames[it], inames[ii]);
        outcome o = solve_case(fx->ctx, fx->env, &k, &p, block);
        if (susp_ctx_rank(fx->ctx) == 0)
          printf("  %-44s %4d it, resid %.2e, err %.2e (bound %.2e)\n", what, o.res.iterations,
                 o.resid_here, o.err, o.bound);
        check_outcome(what, &o, p.tol);
        /* a block preconditioner that did nothing useful would not beat plain GMRES */
        assert_true(o.res.iterations < unprec_iters);
        check_against_one_rank(fx, &k, &p, block, &o, what);
        free(o.x);
      }
    }
  free(block);
  gcsr_free(&k);
}

/* The gmls.solver.* options reach the bridge's parameters; CG + ILUT is refused with the key. */
static void test_solver_options(void **state) {
  fixture *fx = *state;
  const susp_opt_table *tables[] = {gmls_option_table()};
  susp_options *opts = NULL;
  assert_int_equal(susp_options_create(fx->ctx, tables, 1, &opts), 0);
  susp_tri_solver_params p;
  assert_int_equal(gmls_solver_params_from_options(opts, &p), 0);
  assert_int_equal(p.krylov, SUSP_TRI_GMRES);      /* the table's defaults */
  assert_int_equal(p.precond, SUSP_TRI_PREC_ILUT); /* gmls/options.c: why ilut, not teko */
  assert_int_equal(p.teko_type, SUSP_TRI_TEKO_GAUSS_SEIDEL);
  assert_close(p.tol, 1e-8, 0);
  assert_int_equal(susp_options_set_override(opts, "gmls.solver.krylov=cg"), 0);
  assert_int_equal(susp_options_set_override(opts, "gmls.solver.preconditioner=muelu"), 0);
  assert_int_equal(susp_options_set_override(opts, "gmls.solver.muelu_smoother=chebyshev"), 0);
  assert_int_equal(susp_options_set_override(opts, "gmls.solver.teko_pressure=muelu"), 0);
  assert_int_equal(susp_options_set_override(opts, "gmls.solver.ilut_fill=3.5"), 0);
  assert_int_equal(susp_options_set_override(opts, "gmls.solver.restart=40"), 0);
  assert_int_equal(gmls_solver_params_from_options(opts, &p), 0);
  assert_int_equal(p.krylov, SUSP_TRI_CG);
  assert_int_equal(p.precond, SUSP_TRI_PREC_MUELU);
  assert_int_equal(p.muelu_smoother, SUSP_TRI_SMOOTH_CHEBYSHEV);
  assert_int_equal(p.teko_pressure_inverse, SUSP_TRI_BLOCK_MUELU);
  assert_close(p.ilut_fill, 3.5, 0);
  assert_int_equal(p.restart, 40);
  assert_int_equal(p.schwarz_overlap, 1); /* Schwarz defaults: overlap 1, RILU(k), restricted */
  assert_int_equal(p.schwarz_inner, SUSP_TRI_SCHWARZ_RILUK);
  assert_int_equal(p.schwarz_combine, SUSP_TRI_SCHWARZ_ZERO);
  assert_int_equal(susp_options_set_override(opts, "gmls.solver.krylov=gmres"), 0);
  assert_int_equal(susp_options_set_override(opts, "gmls.solver.preconditioner=schwarz"), 0);
  assert_int_equal(susp_options_set_override(opts, "gmls.solver.schwarz_overlap=2"), 0);
  assert_int_equal(susp_options_set_override(opts, "gmls.solver.schwarz_inner=ilut"), 0);
  assert_int_equal(susp_options_set_override(opts, "gmls.solver.schwarz_combine=add"), 0);
  assert_int_equal(gmls_solver_params_from_options(opts, &p), 0);
  assert_int_equal(p.precond, SUSP_TRI_PREC_SCHWARZ);
  assert_int_equal(p.schwarz_overlap, 2);
  assert_int_equal(p.schwarz_inner, SUSP_TRI_SCHWARZ_ILUT);
  assert_int_equal(p.schwarz_combine, SUSP_TRI_SCHWARZ_ADD);
  assert_int_equal(susp_options_set_override(opts, "gmls.solver.krylov=cg"), 0);
  assert_int_equal(gmls_solver_params_from_options(opts, &p), SUSP_ERR_INPUT); /* not symmetric */
  susp_error_clear(fx->ctx);
  /* bounds come from the table: an ILUT fill below 1 never reaches Ifpack2 */
  assert_int_equal(susp_options_set_override(opts, "gmls.solver.ilut_fill=0.5"), SUSP_ERR_INPUT);
  susp_error_clear(fx->ctx);
  assert_int_equal(susp_options_set_override(opts, "gmls.solver.preconditioner=ilut"), 0);
  assert_int_equal(gmls_solver_params_from_options(opts, &p), SUSP_ERR_INPUT);
  assert_non_null(strstr(susp_error_message(fx->ctx), "gmls.solver.preconditioner"));
  susp_error_clear(fx->ctx);
  susp_options_destroy(&opts);
}

static int group_setup(void **state) {
  fixture *fx = calloc(1, sizeof *fx);
  fx->ctx = susp_test_ctx();
  if (susp_ctx_create(MPI_COMM_SELF, &fx->self)) return -1;
  susp_ctx_set_log_level(fx->self, SUSP_LOG_WARN);
  if (susp_tri_env_create(fx->ctx, &fx->env)) return -1;
  if (susp_tri_env_create(fx->self, &fx->envs)) return -1;
  *state = fx;
  return 0;
}

static int group_teardown(void **state) {
  fixture *fx = *state;
  susp_tri_env_destroy(&fx->envs);
  susp_tri_env_destroy(&fx->env); /* Tpetra itself is finalised by MPI_Finalize */
  susp_ctx_destroy(&fx->self);
  susp_ctx_destroy(&fx->ctx);
  free(fx);
  return 0;
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_solver_options),
                                     cmocka_unit_test(test_env_recreated),
                                     cmocka_unit_test(test_bad_input),
                                     cmocka_unit_test(test_outcomes),
                                     cmocka_unit_test(test_many_rhs),
                                     cmocka_unit_test(test_poisson_all_combinations),
                                     cmocka_unit_test(test_convdiff_all_combinations),
                                     cmocka_unit_test(test_saddle_teko)};
  MPI_Init(&argc, &argv);
  int failures = _cmocka_run_group_tests(
      "test_trilinos_bridge", tests, sizeof tests / sizeof tests[0], group_setup, group_teardown);
  int total = 0;
  MPI_Allreduce(&failures, &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  MPI_Finalize();
  return total ? 1 : 0;
}
