/* Benchmark of the Trilinos bridge on the 3D 7-point Poisson matrix (Dirichlet, n^3 unknowns):
 * iterations, preconditioner set-up and solve seconds for each Krylov x preconditioner pair.
 * Not a test (timings): docs/gmls_solvers.md quotes its output.
 *   mpirun -np P build/tests/trilinos/bench_trilinos_poisson n [tol]
 * Prints one JSON object per line (rank 0). The time of one matrix-vector product is printed
 * first so that the solve times can be read as multiples of it on another machine. */
#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "trilinos_bridge.h"

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  const int n = argc > 1 ? atoi(argv[1]) : 22;
  const double tol = argc > 2 ? atof(argv[2]) : 1e-8;
  susp_ctx *ctx = NULL;
  susp_tri_env *env = NULL;
  if (susp_ctx_create(MPI_COMM_WORLD, &ctx) || susp_tri_env_create(ctx, &env)) return 1;
  const int rank = susp_ctx_rank(ctx), size = susp_ctx_size(ctx);
  const long long nt = (long long)n * n * n, r0 = nt * rank / size, r1 = nt * (rank + 1) / size;
  const int nr = (int)(r1 - r0);
  const double h = 1.0 / (n + 1), h2 = h * h;
  long long *rowptr = malloc(sizeof(long long) * (size_t)(nr + 1)),
            *col = malloc(sizeof(long long) * (size_t)(7 * nr + 1));
  double *val = malloc(sizeof(double) * (size_t)(7 * nr + 1));
  long long nnz = 0;
  rowptr[0] = 0;
  for (long long g = r0; g < r1; g++) {
    const long long idx[3] = {g % n, (g / n) % n, g / ((long long)n * n)},
                    stride[3] = {1, n, (long long)n * n};
    col[nnz] = g;
    val[nnz++] = 6.0 / h2;
    for (int d = 0; d < 3; d++) {
      if (idx[d] > 0) {
        col[nnz] = g - stride[d];
        val[nnz++] = -1.0 / h2;
      }
      if (idx[d] < n - 1) {
        col[nnz] = g + stride[d];
        val[nnz++] = -1.0 / h2;
      }
    }
    rowptr[g - r0 + 1] = nnz;
  }
  susp_tri_csr csr = {nt, r0, nr, rowptr, col, val};
  susp_tri_matrix *A = NULL;
  double t0 = MPI_Wtime();
  if (susp_tri_matrix_create(env, &csr, &A)) {
    susp_error_print(ctx);
    return 1;
  }
  const double t_matrix = MPI_Wtime() - t0;
  double *b = malloc(sizeof(double) * (size_t)(nr + 1)),
         *x = malloc(sizeof(double) * (size_t)(nr + 1));
  for (int i = 0; i < nr; i++) /* a smooth right-hand side, sin(pi x) */
    b[i] = sin(M_PI * h * (double)((r0 + i) % n + 1));
  t0 = MPI_Wtime();
  const int reps = 20;
  for (int k = 0; k < reps; k++)
    susp_tri_matrix_apply(A, 1, b, x);
  const double t_matvec = (MPI_Wtime() - t0) / reps;
  if (rank == 0)
    printf("{\"n\": %lld, \"np\": %d, \"nnz\": %lld, \"matrix_s\": %.4f, \"matvec_s\": %.3e}\n", nt,
           size, susp_tri_matrix_nnz(A), t_matrix, t_matvec);
  const susp_tri_krylov kry[2] = {SUSP_TRI_CG, SUSP_TRI_GMRES};
  const susp_tri_precond prec[7] = {
      SUSP_TRI_PREC_NONE, SUSP_TRI_PREC_JACOBI, SUSP_TRI_PREC_SGS,  SUSP_TRI_PREC_CHEBYSHEV,
      SUSP_TRI_PREC_ILUT, SUSP_TRI_PREC_RILUK,  SUSP_TRI_PREC_MUELU};
  for (int ik = 0; ik < 2; ik++)
    for (int ip = 0; ip < 7; ip++) {
      if (kry[ik] == SUSP_TRI_CG && !susp_tri_precond_is_symmetric(prec[ip])) continue;
      susp_tri_solver_params p;
      susp_tri_solver_params_default(&p);
      p.krylov = kry[ik];
      p.precond = prec[ip];
      p.tol = tol;
      p.max_iterations = 5000;
      p.restart = 100;
      p.keep_history = 0;
      susp_tri_solver *s = NULL;
      if (susp_tri_solver_create(A, &p, NULL, &s)) {
        susp_error_print(ctx);
        return 1;
      }
      memset(x, 0, sizeof(double) * (size_t)nr);
      susp_tri_result res;
      if (susp_tri_solver_solve(s, 1, b, x, &res)) {
        susp_error_print(ctx);
        return 1;
      }
      if (rank == 0)
        printf("{\"n\": %lld, \"np\": %d, \"krylov\": \"%s\", \"prec\": \"%s\", \"reason\": %d, "
               "\"iterations\": %d, \"setup_s\": %.4f, \"solve_s\": %.4f, \"residual\": %.2e}\n",
               nt, size, susp_tri_krylov_name(p.krylov), susp_tri_precond_name(p.precond),
               (int)res.reason, res.iterations, res.setup_seconds, res.solve_seconds, res.residual);
      fflush(stdout);
      susp_tri_solver_destroy(&s);
    }
  susp_tri_matrix_destroy(&A);
  susp_tri_env_destroy(&env);
  susp_ctx_destroy(&ctx);
  free(rowptr);
  free(col);
  free(val);
  free(b);
  free(x);
  MPI_Finalize();
  return 0;
}
