/* Cost of the two-sphere resistance module (issue 6; scripts/bench_resistance runs it):
 * twin-multipole numbers, one size ratio's coefficients, the table build (all 44 exact and 44
 * FCM values at every node), a direct series call, a direct FCM evaluation and the table
 * lookup (exact, FCM and correction: 132 values per pair). One JSON line on stdout.
 * Usage: bench_resistance [K] [lambda] [nodes] */
#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>

#include "context.h"
#include "resistance.h"

int main(int argc, char **argv) {
  int K = argc > 1 ? atoi(argv[1]) : 200, nodes = argc > 3 ? atoi(argv[3]) : 400;
  double lambda = argc > 2 ? atof(argv[2]) : 0.5;
  MPI_Init(&argc, &argv);
  susp_ctx *ctx = NULL;
  if (susp_ctx_create(MPI_COMM_SELF, &ctx)) return 1;
  susp_res_twin *tw = NULL;
  susp_res_pair *p = NULL;
  susp_res_table *t = NULL;
  double t0 = susp_wtime();
  if (susp_res_twin_create(ctx, K, &tw)) return 1;
  double t1 = susp_wtime();
  if (susp_res_pair_create(ctx, tw, lambda, &p)) return 1;
  double t2 = susp_wtime();
  if (susp_res_table_create(ctx, tw, lambda, 0.8, nodes, &t)) return 1;
  double t3 = susp_wtime();
  susp_res_values e, f, c;
  int ns = 200;
  for (int i = 0; i < ns; i++)
    susp_res_pair_series(ctx, p, 0.01 + 0.001 * i, 0, &e);
  double t4 = susp_wtime();
  for (int i = 0; i < ns; i++)
    susp_res_fcm(ctx, lambda, 0.01 + 0.001 * i, 1, &f);
  double t5 = susp_wtime();
  int nl = 200000;
  double sink = 0.0;
  for (int i = 0; i < nl; i++) {
    susp_res_table_lookup(ctx, t, 1e-4 + 0.7 * i / nl, &e, &f, &c);
    sink += c.v[SUSP_RES_XA][0];
  }
  double t6 = susp_wtime();
  printf("{\"K\": %d, \"lambda\": %g, \"nodes\": %d, \"twin_s\": %.3f, \"pair_s\": %.4f, "
         "\"table_s\": %.4f, \"series_us\": %.1f, \"fcm_us\": %.1f, \"lookup_ns\": %.0f, "
         "\"check\": %.6g}\n",
         K, lambda, nodes, t1 - t0, t2 - t1, t3 - t2, 1e6 * (t4 - t3) / ns, 1e6 * (t5 - t4) / ns,
         1e9 * (t6 - t5) / nl, sink);
  susp_res_table_destroy(&t);
  susp_res_pair_destroy(&p);
  susp_res_twin_destroy(&tw);
  susp_ctx_destroy(&ctx);
  MPI_Finalize();
  return 0;
}
