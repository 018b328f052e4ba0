/* GMLS under MPI: targets split by index ranges over the ranks, weights gathered in target
 * order (MPI_Allgatherv) are bit-identical to the weights of all targets computed on one rank
 * (DESIGN: per-particle work split by index ranges; 1 and 2 ranks give the same numbers). */
#include <mpi.h>

#include "gmls_test_util.h"

static void check_basis(susp_ctx *ctx, const gmls_cloud *cl, gmls_basis basis, gmls_op op) {
  int rank, size;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  gmls_params p;
  gmls_params_default(3, basis, 3, &p);
  p.nthreads = 1;
  const int nt = cl->n, t0 = (int)((long)nt * rank / size),
            t1 = (int)((long)nt * (rank + 1) / size);
  gmls_stencils *all = NULL, *mine = NULL;
  assert_int_equal(gmls_stencils_compute(ctx, &p, cl, nt, cl->x, &op, 1, &all), 0);
  assert_int_equal(gmls_stencils_compute(ctx, &p, cl, t1 - t0, cl->x + 3 * t0, &op, 1, &mine), 0);
  const gmls_csr *a = gmls_stencils_op(all, op), *b = gmls_stencils_op(mine, op);
  int nnz = b->rowptr[b->nrows], *counts = malloc(sizeof(int) * size),
      *displs = malloc(sizeof(int) * size);
  MPI_Allgather(&nnz, 1, MPI_INT, counts, 1, MPI_INT, MPI_COMM_WORLD);
  displs[0] = 0;
  for (int r = 1; r < size; r++)
    displs[r] = displs[r - 1] + counts[r - 1];
  const int total = displs[size - 1] + counts[size - 1];
  assert_int_equal(total, a->rowptr[a->nrows]);
  double *val = malloc(sizeof(double) * total);
  int *col = malloc(sizeof(int) * total);
  MPI_Allgatherv(b->val, nnz, MPI_DOUBLE, val, counts, displs, MPI_DOUBLE, MPI_COMM_WORLD);
  MPI_Allgatherv(b->col, nnz, MPI_INT, col, counts, displs, MPI_INT, MPI_COMM_WORLD);
  assert_memory_equal(val, a->val, sizeof(double) * total);
  assert_memory_equal(col, a->col, sizeof(int) * total);
  if (rank == 0)
    printf("  %s %s: %d weights identical on %d rank(s)\n", gmls_basis_name(basis),
           gmls_op_name(op), total, size);
  free(val);
  free(col);
  free(counts);
  free(displs);
  gmls_stencils_destroy(&all);
  gmls_stencils_destroy(&mine);
}

static void test_split_targets(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  gmls_cloud cl;
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  assert_int_equal(gmls_cloud_random(ctx, 3, 1500, lo, hi, 21, &cl), 0);
  check_basis(ctx, &cl, GMLS_BASIS_SCALAR, GMLS_OP_LAPLACIAN);
  check_basis(ctx, &cl, GMLS_BASIS_VECTOR, GMLS_OP_CURL);
  check_basis(ctx, &cl, GMLS_BASIS_DIVFREE, GMLS_OP_CURLCURL);
  check_basis(ctx, &cl, GMLS_BASIS_STAGGERED, GMLS_OP_STAG_LAPLACIAN);
  gmls_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_split_targets)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
