/* GMLS Stokes benchmark (scripts/bench_gmls_stokes; docs/gmls_stokes_validation.md, "Cost").
 *
 *   bench_gmls_stokes N [m] [solver] [enrich] [precond]
 *
 * The seed's sphere in shear (§7.1.3.1): box [-1/2, 1/2]^3, walls on all faces carrying
 * u = (0, 0, y), a free sphere of radius 1/4 at the centre, N = 1/h lattice points per side,
 * jitter 0.3 (seed 1), degree m (default 2), solver "iterative" (default: Belos GMRES(100) +
 * Ifpack2 ILUT fill 2, relative residual 1e-8, the CLI defaults of gmls/options.c) or "direct"
 * (UMFPACK), enrich "none" (default) or "stokes" (gmls.enrich = stokes; ILUT then with the
 * backend's perturbed diagonal, GMLS_ENRICHED_ILU_RTHRESH), precond "ilut" (default) or "block"
 * (gmls.solver.preconditioner = schur with schur_inner = block: the MueLu field split, 2 relaxation
 * sweeps and GMRES(300), the setting docs/gmls_solvers.md measured for the enriched m = 3
 * systems). The coordinate partition on several ranks (the CLI default). Runs on the
 * communicator of mpirun. Prints one JSON object (rank 0) with each phase's wall time:
 *   cloud             gmls_stokes_cloud_build
 *   neighbour_search  the k-nearest searches of the three stencil families (div-free, scalar
 *                     gradient, staggered Laplacian), timed by gmls_stencils_timing().search in
 *                     a separate gmls_stencils_compute of each family's neighbour count on the
 *                     same cloud (gmls_stokes_info reports the stencils as one figure)
 *   weights           gmls_stokes_info.time.stencils minus neighbour_search
 *   assembly          gmls_stokes_info.time.assemble
 *   preconditioner    gmls_stokes_info.time.solver_setup (ILUT set-up; LU for direct)
 *   krylov            gmls_stokes_info.time.solve
 * plus the GMRES iterations, the residual, Omega_x - 1/2 (exact 1/2), the peak RSS of rank 0
 * and the sum over ranks, and the time of one product y = A x with the assembled operator in a
 * Tpetra matrix (best of 20), so that every phase is also a ratio to one matrix-vector product:
 * a figure that carries from machine to machine. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "gmls_stokes.h"
#include "gmls_stokes_trilinos.h"

static int die(susp_ctx *ctx) {
  susp_error_print(ctx);
  return 1;
}

/* The neighbour-search share of the Stokes stencils: one scalar value stencil per family with
 * that family's neighbour count k (the search depends only on the points, the targets and k),
 * its gmls_stencils_timing().search summed. */
static int search_time(susp_ctx *ctx, const gmls_stokes_cloud *cl, int m, double scale,
                       int nthreads, double *t) {
  static const gmls_basis fam[3] = {GMLS_BASIS_DIVFREE, GMLS_BASIS_SCALAR, GMLS_BASIS_STAGGERED};
  *t = 0.0;
  for (int f = 0; f < 3; f++) {
    gmls_params p;
    SUSP_CALL(ctx, gmls_params_default(3, GMLS_BASIS_SCALAR, m, &p));
    p.k = (int)ceil(gmls_default_count(3, fam[f], m) * scale); /* as gmls/stokes.c sizes them */
    p.nthreads = nthreads;
    const gmls_op op = GMLS_OP_VALUE;
    gmls_stencils *s = NULL;
    SUSP_CALL(ctx, gmls_stencils_compute(ctx, &p, &cl->pts, cl->pts.n, cl->pts.x, &op, 1, &s));
    *t += gmls_stencils_timing(s).search;
    gmls_stencils_destroy(&s);
  }
  return SUSP_OK;
}

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  if (argc < 2) {
    fprintf(stderr, "usage: bench_gmls_stokes N [m] [iterative|direct]\n");
    MPI_Finalize();
    return 2;
  }
  const int N = atoi(argv[1]), m = argc > 2 ? atoi(argv[2]) : 2;
  const int iterative = argc > 3 ? strcmp(argv[3], "direct") != 0 : 1;
  const int enrich = argc > 4 && strcmp(argv[4], "stokes") == 0;
  const int block = argc > 5 && strcmp(argv[5], "block") == 0;
  susp_ctx *ctx = NULL;
  if (susp_ctx_create(MPI_COMM_WORLD, &ctx)) {
    MPI_Finalize();
    return 1;
  }
  int rank = 0, size = 1, rc = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
#ifndef SUSP_HAVE_TRILINOS
  if (iterative) {
    fprintf(stderr, "bench_gmls_stokes: built without Trilinos (use direct)\n");
    MPI_Finalize();
    return 2;
  }
#else
  susp_tri_env *env = NULL;
  if (susp_tri_env_create(ctx, &env)) return die(ctx);
#endif
  gmls_box box;
  memset(&box, 0, sizeof(box));
  for (int k = 0; k < 3; k++) {
    box.lo[k] = -0.5;
    box.hi[k] = 0.5;
  }
  for (int f = 0; f < 6; f++)
    box.wall[f] = 1;
  susp_shape sph;
  if (susp_shape_sphere(ctx, 0.25, &sph)) return die(ctx);
  gmls_body body;
  memset(&body, 0, sizeof(body));
  body.shape = &sph;
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / N;
  gmls_stokes_cloud cl;
  double t0 = susp_wtime();
  if (gmls_stokes_cloud_build(ctx, &box, &body, 1, &co, &cl)) return die(ctx);
  const double t_cloud = susp_wtime() - t0;
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = m;
  o.grad_u[7] = 1.0; /* u_z = y */
  if (enrich) o.enrich = GMLS_ENRICH_STOKES;
  double t_search = 0.0;
  if (search_time(ctx, &cl, m, o.support_scale, o.nthreads, &t_search)) return die(ctx);
  gmls_stokes *st = NULL;
  if (gmls_stokes_create(ctx, &st)) return die(ctx);
#ifdef SUSP_HAVE_TRILINOS
  gmls_trilinos_solver tri;
  memset(&tri, 0, sizeof(tri));
  tri.env = env;
  susp_tri_solver_params_default(&tri.params);
  tri.params.precond = SUSP_TRI_PREC_ILUT; /* the CLI defaults (gmls/options.c) */
  tri.params.restart = 100;
  tri.params.tol = 1e-8;
  tri.params.max_iterations = 1000;
  tri.params.keep_history = 0;
  tri.partition = GMLS_PARTITION_COORDINATES; /* the CLI default (gmls/options.c) */
  if (enrich) tri.params.ilu_rthresh = GMLS_ENRICHED_ILU_RTHRESH; /* as gmls/stokes_backend.c */
  if (block) {
    tri.params.precond = SUSP_TRI_PREC_SCHUR;
    tri.params.schur_inner = SUSP_TRI_SCHUR_BLOCK;
    tri.params.relax_sweeps = 2;
    tri.params.restart = 300;
  }
  if (iterative) {
    gmls_stokes_set_solver(st, gmls_linsolve_trilinos, &tri);
    o.solver = GMLS_SOLVER_ITERATIVE;
  }
#endif
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  if (gmls_stokes_setup(st, &cl, &body, 1, &o)) return die(ctx);
  if (gmls_stokes_solve(st, &in)) return die(ctx);
  gmls_body_result res;
  if (gmls_stokes_body(st, 0, &res)) return die(ctx);
  gmls_stokes_info info;
  gmls_stokes_get_info(st, &info);
  /* one matrix-vector product of the assembled operator (Tpetra CrsMatrix, best of 20) */
  double t_matvec = NAN;
#ifdef SUSP_HAVE_TRILINOS
  {
    const gmls_linsys *sys = gmls_stokes_system(st);
    const susp_tri_csr csr = {sys->nglobal, sys->row0, sys->nlocal,
                              sys->rowptr,  sys->col,  sys->val};
    susp_tri_matrix *A = NULL;
    double *x = calloc((size_t)sys->nlocal + 1, sizeof(double)),
           *y = calloc((size_t)sys->nlocal + 1, sizeof(double));
    for (int i = 0; i < sys->nlocal; i++)
      x[i] = 1.0 + 1e-3 * (double)((sys->row0 + i) % 7);
    rc = susp_tri_matrix_create(env, &csr, &A);
    for (int r = 0; r < 20 && !rc; r++) {
      MPI_Barrier(MPI_COMM_WORLD);
      const double a = susp_wtime();
      rc = susp_tri_matrix_apply(A, 1, x, y);
      double d = susp_wtime() - a, dmax = d;
      MPI_Allreduce(&d, &dmax, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
      t_matvec = r == 0 ? dmax : fmin(t_matvec, dmax);
    }
    susp_tri_matrix_destroy(&A);
    free(x);
    free(y);
    if (rc) return die(ctx);
  }
#endif
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  double rss = (double)ru.ru_maxrss / 1024.0, rss_sum = rss; /* MiB (ru_maxrss is in KiB) */
  MPI_Allreduce(&rss, &rss_sum, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  double tmax[2] = {t_cloud, t_search}, tm[2];
  MPI_Allreduce(tmax, tm, 2, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  if (rank == 0) {
    const double weights = info.time.stencils - tm[1];
    const double ph[6] = {
        tm[0], tm[1], weights, info.time.assemble, info.time.solver_setup, info.time.solve};
    static const char *names[6] = {"cloud",    "neighbour_search", "weights",
                                   "assembly", "preconditioner",   "krylov"};
    printf("{\"case\": \"sphere_shear\", \"N\": %d, \"m\": %d, \"ranks\": %d, \"solver\": \"%s\", "
           "\"enrich\": \"%s\", \"points\": %d, \"unknowns\": %lld, \"nonzeros\": %lld,\n",
           N, m, size,
           !iterative ? "umfpack"
           : block    ? "gmres300_schur_block"
                      : "gmres_ilut",
           enrich ? "stokes" : "none", info.npoints, info.unknowns, info.nonzeros);
    printf(
        " \"iterations\": %d, \"residual\": %.3e, \"reason\": \"%s\", \"omega_x_error\": %.3e,\n",
        info.stats.iterations, info.stats.residual, susp_solver_reason_name(info.stats.reason),
        res.w[0] - 0.5);
    printf(" \"peak_rss_mib_rank0\": %.1f, \"peak_rss_mib_sum\": %.1f, \"matvec_s\": %.6f,\n", rss,
           rss_sum, t_matvec);
    printf(" \"seconds\": {");
    for (int k = 0; k < 6; k++)
      printf("\"%s\": %.4f%s", names[k], ph[k], k < 5 ? ", " : "");
    printf("},\n \"matvecs\": {");
    for (int k = 0; k < 6; k++)
      printf("\"%s\": %.1f%s", names[k], ph[k] / t_matvec, k < 5 ? ", " : "");
    printf("}}\n");
    fflush(stdout);
  }
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
#ifdef SUSP_HAVE_TRILINOS
  susp_tri_env_destroy(&env);
#endif
  susp_ctx_destroy(&ctx);
  MPI_Finalize();
  return 0;
}
