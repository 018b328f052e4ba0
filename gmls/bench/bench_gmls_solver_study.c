/* Krylov solver study on assembled GMLS Stokes systems (docs/gmls_solvers.md, "The enriched
 * systems"; issue 11): one scene is set up once, its system solved by UMFPACK (the reference)
 * and then by the Trilinos bridge with each configuration given on the command line; one JSON
 * line per configuration (rank 0).
 *
 *   bench_gmls_solver_study SCENE N m ENRICH CONFIG...
 *
 * SCENE: shear (free sphere a = 1/4 at the centre of the walled box [-1/2, 1/2]^3, walls carry
 *        u = (0, 0, y): the scene of cases/gmls_sphere_shear.ini), wall (sphere a = 1/4 with its
 *        surface 0.05 a from the wall y = -1/2, pushed towards it by 6 pi a: the scene of
 *        stability.test_gmls_stokes_near_contact), pair (two spheres a = 0.2, 0.1 a apart, the
 *        pair of the same test), container (sphere a = 1/8 at the centre of a spherical
 *        container R = 1/2 under F = 6 pi a e_x and T = 8 pi a^3 e_z: the a/R = 0.25 scene of
 *        validation.test_gmls_stokes_enriched). Box scenes: h = 1/N (unit box); container h = 1/N.
 * m: degree; ENRICH: none or stokes (gmls_stokes_opts.enrich).
 * CONFIG: comma-separated key=value over the defaults of the gmls.solver.* table
 *   (susp_tri_solver_params_default): prec=none|jacobi|sgs|ilut|riluk|muelu|teko|schwarz, fill=,
 *   drop=, level= (RILU(k)), athresh=, rthresh= (the ILU diagonal perturbation), overlap=,
 *   inner=ilut|riluk|klu2, combine=zero|add (Schwarz), prec=schur with sinner=ilut|riluk|schwarz
 * (M_A) and pin=1|0 (the pressure of point 0 moved into g, default, or left in A); sinner=block
 * with sblock=upper|lower|diagonal, svel= / spres=ilut|riluk|muelu|klu2, veq=1|3 (schur_velocity_
 * equations), and for MueLu malgo=sa|unsmoothed|pg, mdrop= (aggregation drop tol), mcoarse=,
 * msmooth=sgs|chebyshev|jacobi, sweeps= (relax_sweeps); restart=, tol=,
 * maxit=, scale=0|1 (equilibration), part=index|coord (gmls.solver.partition), hist=1 (print
 * the residual history; index partition only). Printed per
 * configuration: outcome, iterations, set-up and solve seconds, the true relative residual ||b - A
 * x|| / ||b||, and the largest relative difference to the direct solution of the body unknowns (V,
 * Omega of free bodies: max |x_it - x_d| / max |x_d| over the 6 body rows), reduced over the ranks;
 * printed by rank 0 (the row statistics are rank 0's rows). Run on 2 ranks with mpirun -np 2.
 * STUDY_REF=first: no UMFPACK solve (its memory at N >= 24); the first configuration's solution
 * is the reference the others' body unknowns are compared with. STUDY_SEED=k: the cloud's jitter
 * seed (default 1). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gmls_stokes.h"
#include "gmls_stokes_trilinos.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct study {
  susp_tri_env *env;
  int nconf;
  char **conf;
  const char *scene;
  int N, m, enrich;
} study;

static int parse_conf(susp_ctx *ctx, const char *s, susp_tri_solver_params *p, int *hist,
                      gmls_solver_scaling *scale, int *pin, gmls_solver_partition *part) {
  susp_tri_solver_params_default(p);
  p->keep_history = 1;
  *hist = 0;
  *scale = GMLS_SCALING_NONE;
  *pin = 1; /* as the gmls backend */
  *part = GMLS_PARTITION_INDEX;
  char buf[512];
  snprintf(buf, sizeof buf, "%s", s);
  for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
    char *eq = strchr(tok, '=');
    SUSP_CHECK(ctx, eq, SUSP_ERR_INPUT, "config item '%s' is not key=value", tok);
    *eq = 0;
    const char *k = tok, *v = eq + 1;
    if (!strcmp(k, "prec")) {
      int found = 0;
      for (int i = 0; i <= (int)SUSP_TRI_PREC_SCHUR && !found; i++)
        if (!strcmp(v, susp_tri_precond_name((susp_tri_precond)i))) {
          p->precond = (susp_tri_precond)i;
          found = 1;
        }
      SUSP_CHECK(ctx, found, SUSP_ERR_INPUT, "unknown prec %s", v);
    } else if (!strcmp(k, "fill"))
      p->ilut_fill = atof(v);
    else if (!strcmp(k, "drop"))
      p->ilut_drop = atof(v);
    else if (!strcmp(k, "athresh"))
      p->ilu_athresh = atof(v);
    else if (!strcmp(k, "rthresh"))
      p->ilu_rthresh = atof(v);
    else if (!strcmp(k, "level"))
      p->riluk_level = atoi(v);
    else if (!strcmp(k, "overlap"))
      p->schwarz_overlap = atoi(v);
    else if (!strcmp(k, "inner"))
      p->schwarz_inner = !strcmp(v, "riluk")  ? SUSP_TRI_SCHWARZ_RILUK
                         : !strcmp(v, "klu2") ? SUSP_TRI_SCHWARZ_KLU2
                                              : SUSP_TRI_SCHWARZ_ILUT;
    else if (!strcmp(k, "combine"))
      p->schwarz_combine = !strcmp(v, "add") ? SUSP_TRI_SCHWARZ_ADD : SUSP_TRI_SCHWARZ_ZERO;
    else if (!strcmp(k, "sinner"))
      p->schur_inner = !strcmp(v, "riluk")     ? SUSP_TRI_SCHUR_RILUK
                       : !strcmp(v, "schwarz") ? SUSP_TRI_SCHUR_SCHWARZ
                       : !strcmp(v, "block")   ? SUSP_TRI_SCHUR_BLOCK
                                               : SUSP_TRI_SCHUR_ILUT;
    else if (!strcmp(k, "sblock"))
      p->schur_block = !strcmp(v, "lower")      ? SUSP_TRI_SCHUR_LOWER
                       : !strcmp(v, "diagonal") ? SUSP_TRI_SCHUR_DIAGONAL
                                                : SUSP_TRI_SCHUR_UPPER;
    else if (!strcmp(k, "svel") || !strcmp(k, "spres")) {
      const susp_tri_block_inverse b = !strcmp(v, "ilut")    ? SUSP_TRI_BLOCK_ILUT
                                       : !strcmp(v, "riluk") ? SUSP_TRI_BLOCK_RILUK
                                       : !strcmp(v, "klu2")  ? SUSP_TRI_BLOCK_KLU2
                                                             : SUSP_TRI_BLOCK_MUELU;
      if (!strcmp(k, "svel"))
        p->schur_velocity = b;
      else
        p->schur_pressure = b;
    } else if (!strcmp(k, "veq"))
      p->schur_velocity_equations = atoi(v);
    else if (!strcmp(k, "malgo"))
      p->muelu_algorithm = !strcmp(v, "pg")           ? SUSP_TRI_MUELU_PG
                           : !strcmp(v, "unsmoothed") ? SUSP_TRI_MUELU_UNSMOOTHED
                                                      : SUSP_TRI_MUELU_SA;
    else if (!strcmp(k, "mdrop"))
      p->muelu_drop_tol = atof(v);
    else if (!strcmp(k, "mcoarse"))
      p->muelu_coarse_max = atoi(v);
    else if (!strcmp(k, "msmooth"))
      p->muelu_smoother = !strcmp(v, "chebyshev") ? SUSP_TRI_SMOOTH_CHEBYSHEV
                          : !strcmp(v, "jacobi")  ? SUSP_TRI_SMOOTH_JACOBI
                                                  : SUSP_TRI_SMOOTH_SGS;
    else if (!strcmp(k, "sweeps"))
      p->relax_sweeps = atoi(v);
    else if (!strcmp(k, "pin"))
      *pin = atoi(v);
    else if (!strcmp(k, "restart"))
      p->restart = atoi(v);
    else if (!strcmp(k, "tol"))
      p->tol = atof(v);
    else if (!strcmp(k, "maxit"))
      p->max_iterations = atoi(v);
    else if (!strcmp(k, "scale"))
      *scale = atoi(v) ? GMLS_SCALING_ROWCOL : GMLS_SCALING_NONE;
    else if (!strcmp(k, "part"))
      *part = !strcmp(v, "coord") || !strcmp(v, "coordinates") ? GMLS_PARTITION_COORDINATES
                                                               : GMLS_PARTITION_INDEX;
    else if (!strcmp(k, "hist"))
      *hist = atoi(v);
    else
      SUSP_CHECK(ctx, 0, SUSP_ERR_INPUT, "unknown config key %s", k);
  }
  return SUSP_OK;
}

/* For the index and the coordinate partition (gmls.solver.partition) on this many ranks: rows
 * per rank (min .. max) and the nonzeros a_ij whose row i and column j are solved on different
 * ranks (the couplings block Jacobi drops), summed over the ranks; printed by rank 0. */
static int print_partitions(susp_ctx *ctx, const gmls_linsys *sys) {
  MPI_Comm comm = susp_ctx_comm(ctx);
  int size = 1, rank = 0;
  MPI_Comm_size(comm, &size);
  MPI_Comm_rank(comm, &rank);
  if (size == 1) return SUSP_OK;
  int *rown = calloc((size_t)sys->nglobal + 1, sizeof(int)),
      *rows = calloc((size_t)size, sizeof(int));
  SUSP_CHECK(ctx, rown && rows, SUSP_ERR_MEMORY, "study: no memory");
  for (int part = 0; part < 2; part++) {
    if (part == 0) { /* as assembled: points [n r / P, n (r+1) / P), the rest on the last rank */
      for (long long g = 0; g < sys->nglobal; g++) {
        const long long i = g / 4;
        int r = 0;
        while (g < 4LL * sys->npoints && r < size - 1 &&
               i >= (long long)sys->npoints * (r + 1) / size)
          r++;
        rown[g] = g < 4LL * sys->npoints ? r : size - 1;
      }
    } else {
      SUSP_CALL(ctx, gmls_partition_row_owner(ctx, sys, size, rown));
    }
    memset(rows, 0, (size_t)size * sizeof(int));
    for (long long g = 0; g < sys->nglobal; g++)
      rows[rown[g]]++;
    long long cut[2] = {0, sys->nnz_local}; /* off-rank nonzeros, all nonzeros */
    for (int i = 0; i < sys->nlocal; i++)
      for (long long k = sys->rowptr[i]; k < sys->rowptr[i + 1]; k++)
        cut[0] += rown[sys->col[k]] != rown[sys->row0 + i];
    MPI_Allreduce(MPI_IN_PLACE, cut, 2, MPI_LONG_LONG, MPI_SUM, comm);
    int lo = rows[0], hi = rows[0];
    for (int r = 1; r < size; r++) {
      lo = rows[r] < lo ? rows[r] : lo;
      hi = rows[r] > hi ? rows[r] : hi;
    }
    if (rank == 0)
      printf("  partition %s on %d ranks: rows per rank %d .. %d, off-rank nonzeros %lld of %lld "
             "(%.1f %%)\n",
             part ? "coordinates" : "index", size, lo, hi, cut[0], cut[1],
             100.0 * (double)cut[0] / (double)cut[1]);
  }
  free(rown);
  free(rows);
  return SUSP_OK;
}

/* The gmls_linsolve_fn of the study: UMFPACK first (its solution is returned), then every
 * configuration on the same rows. */
static int study_solve(susp_ctx *ctx, const gmls_linsys *sys, double *x, void *user,
                       gmls_solve_stats *stats) {
  study *S = user;
  const char *ref = getenv("STUDY_REF");
  const int ref_first = ref && !strcmp(ref, "first");
  if (!ref_first) SUSP_CALL(ctx, gmls_linsolve_umfpack(ctx, sys, x, NULL, stats));
  MPI_Comm comm = susp_ctx_comm(ctx);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  long long nnz_all = sys->nnz_local;
  MPI_Allreduce(MPI_IN_PLACE, &nnz_all, 1, MPI_LONG_LONG, MPI_SUM, comm);
  const int n = sys->nlocal;
  double *xi = calloc((size_t)n + 1, sizeof(double));
  SUSP_CHECK(ctx, xi, SUSP_ERR_MEMORY, "study: no memory");
  double bmax = 0.0;
  for (int i = 0; i < n; i++)
    if (sys->field[i] == GMLS_FIELD_BODY) bmax = fmax(bmax, fabs(x[i]));
  MPI_Allreduce(MPI_IN_PLACE, &bmax, 1, MPI_DOUBLE, MPI_MAX, comm);
  if (rank == 0)
    printf("{\"scene\": \"%s\", \"N\": %d, \"m\": %d, \"enrich\": %d, \"unknowns\": %lld, "
           "\"nonzeros\": %lld, \"direct_setup_s\": %.3f, \"direct_solve_s\": %.3f, "
           "\"direct_residual\": %.2e, \"reference\": \"%s\"}\n",
           S->scene, S->N, S->m, S->enrich, sys->nglobal, nnz_all, stats->t_setup, stats->t_solve,
           stats->residual, ref_first ? "first config" : "umfpack");
  /* STUDY_DUMP=file: each rank writes file.RANK, rows "i j a_ij" (global i, j), then
   * "b i field rhs x" */
  const char *dump = getenv("STUDY_DUMP");
  if (dump) {
    char fname[512];
    snprintf(fname, sizeof fname, "%s.%d", dump, rank);
    FILE *f = fopen(fname, "w");
    SUSP_CHECK(ctx, f, SUSP_ERR_SYSTEM, "cannot write %s", fname);
    for (int i = 0; i < n; i++)
      for (long long k = sys->rowptr[i]; k < sys->rowptr[i + 1]; k++)
        fprintf(f, "%lld %lld %.17g\n", sys->row0 + i, sys->col[k], sys->val[k]);
    for (int i = 0; i < n; i++)
      fprintf(f, "b %lld %d %.17g %.17g\n", sys->row0 + i, sys->field[i], sys->rhs[i], x[i]);
    fclose(f);
  }
  { /* the spread of the row inf-norms per field (velocity, pressure, body, multiplier) */
    double lo[4] = {INFINITY, INFINITY, INFINITY, INFINITY}, hi[4] = {0, 0, 0, 0};
    int cnt[4] = {0, 0, 0, 0}, zdiag[4] = {0, 0, 0, 0}, imax = 0;
    double bn[4] = {0, 0, 0, 0}, dmin[4] = {INFINITY, INFINITY, INFINITY, INFINITY};
    for (int i = 0; i < n; i++) {
      double mx = 0.0, d = 0.0;
      for (long long k = sys->rowptr[i]; k < sys->rowptr[i + 1]; k++)
        if (sys->col[k] == sys->row0 + i) d += sys->val[k];
      bn[sys->field[i]] += sys->rhs[i] * sys->rhs[i];
      if (fabs(sys->rhs[i]) > fabs(sys->rhs[imax])) imax = i;
      zdiag[sys->field[i]] += d == 0.0;
      dmin[sys->field[i]] = fmin(dmin[sys->field[i]], fabs(d));
      for (long long k = sys->rowptr[i]; k < sys->rowptr[i + 1]; k++)
        mx = fmax(mx, fabs(sys->val[k]));
      const int f = sys->field[i];
      lo[f] = fmin(lo[f], mx);
      hi[f] = fmax(hi[f], mx);
      cnt[f]++;
    }
    if (rank == 0)
      printf(
          "  row max |a_ij| per field (rows: min .. max): velocity %d: %.2e .. %.2e, pressure %d: "
          "%.2e .. %.2e, body %d: %.2e .. %.2e, multiplier %d: %.2e .. %.2e\n",
          cnt[0], lo[0], hi[0], cnt[1], lo[1], hi[1], cnt[2], lo[2], hi[2], cnt[3], lo[3], hi[3]);
    if (rank == 0)
      printf("  ||b|| per field %.2e %.2e %.2e %.2e (largest |b_i| %.2e at row %d, field %d); zero "
             "diagonals %d %d %d %d, min |a_ii| %.2e %.2e %.2e %.2e\n",
             sqrt(bn[0]), sqrt(bn[1]), sqrt(bn[2]), sqrt(bn[3]), fabs(sys->rhs[imax]), imax,
             sys->field[imax], zdiag[0], zdiag[1], zdiag[2], zdiag[3], dmin[0], dmin[1], dmin[2],
             dmin[3]);
  }
  SUSP_CALL(ctx, print_partitions(ctx, sys));
  const susp_tri_csr csr = {sys->nglobal, sys->row0, sys->nlocal, sys->rowptr, sys->col, sys->val};
  int *block = calloc((size_t)n + 1, sizeof(int));
  SUSP_CHECK(ctx, block, SUSP_ERR_MEMORY, "study: no memory");
  for (int c = 0; c < S->nconf; c++) {
    gmls_trilinos_solver t;
    memset(&t, 0, sizeof(t));
    t.env = S->env;
    int hist = 0, pin = 1;
    SUSP_CALL(ctx, parse_conf(ctx, S->conf[c], &t.params, &hist, &t.scaling, &pin, &t.partition));
    t.schur_keep_constant = !pin;
    if (t.params.precond == SUSP_TRI_PREC_SCHUR) /* the Schur split for the history solve */
      for (int i = 0; i < n; i++)
        block[i] = gmls_schur_block(sys, i, pin);
    else
      for (int i = 0; i < n; i++)
        block[i] = sys->field[i] == GMLS_FIELD_VELOCITY ? 0 : 1;
    memset(xi, 0, (size_t)n * sizeof(double));
    gmls_solve_stats st;
    memset(&st, 0, sizeof(st));
    int rc = gmls_linsolve_trilinos(ctx, sys, xi, &t, &st);
    if (rc) {
      if (rank == 0)
        printf("{\"config\": \"%s\", \"error\": \"%s\"}\n", S->conf[c], susp_error_message(ctx));
      susp_error_clear(ctx);
      fflush(stdout);
      continue;
    }
    if (ref_first && c == 0) { /* the reference: this solution */
      memcpy(x, xi, (size_t)n * sizeof(double));
      for (int i = 0; i < n; i++)
        if (sys->field[i] == GMLS_FIELD_BODY) bmax = fmax(bmax, fabs(x[i]));
      MPI_Allreduce(MPI_IN_PLACE, &bmax, 1, MPI_DOUBLE, MPI_MAX, comm);
    }
    double dmax = 0.0;
    for (int i = 0; i < n; i++)
      if (sys->field[i] == GMLS_FIELD_BODY) dmax = fmax(dmax, fabs(xi[i] - x[i]));
    MPI_Allreduce(MPI_IN_PLACE, &dmax, 1, MPI_DOUBLE, MPI_MAX, comm);
    if (rank == 0)
      printf("{\"config\": \"%s\", \"reason\": \"%s\", \"iterations\": %d, \"setup_s\": %.3f, "
             "\"solve_s\": %.3f, \"true_residual\": %.2e, \"body_rel_diff\": %.2e}\n",
             S->conf[c], susp_solver_reason_name(st.reason), st.iterations, st.t_setup, st.t_solve,
             st.residual, bmax > 0 ? dmax / bmax : dmax);
    if (hist && t.scaling == GMLS_SCALING_NONE &&
        t.partition == GMLS_PARTITION_INDEX) { /* the bridge directly, for its history */
      susp_tri_matrix *A = NULL;
      susp_tri_solver *s = NULL;
      susp_tri_result res;
      memset(xi, 0, (size_t)n * sizeof(double));
      rc = susp_tri_matrix_create(S->env, &csr, &A);
      if (!rc) rc = susp_tri_solver_create(A, &t.params, block, &s);
      if (!rc) rc = susp_tri_solver_solve(s, 1, sys->rhs, xi, &res);
      if (!rc && rank == 0) {
        printf("  belos %.2e, message \"%s\", history:", res.achieved_tol, res.message);
        for (int k = 0; k < res.nhistory; k++)
          printf(" %d:%.2e", res.history_iter[k], res.history[k]);
        printf("\n");
      } else {
        susp_error_clear(ctx);
      }
      susp_tri_solver_destroy(&s);
      susp_tri_matrix_destroy(&A);
    }
    fflush(stdout);
  }
  free(xi);
  free(block);
  return SUSP_OK;
}

static int die(susp_ctx *ctx) {
  susp_error_print(ctx);
  return 1;
}

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  if (argc < 6) {
    fprintf(stderr, "usage: bench_gmls_solver_study shear|wall|pair|container N m none|stokes "
                    "CONFIG...\n");
    MPI_Finalize();
    return 2;
  }
  susp_ctx *ctx = NULL;
  if (susp_ctx_create(MPI_COMM_WORLD, &ctx)) {
    MPI_Finalize();
    return 1;
  }
  study S;
  memset(&S, 0, sizeof(S));
  S.scene = argv[1];
  S.N = atoi(argv[2]);
  S.m = atoi(argv[3]);
  S.enrich = !strcmp(argv[4], "stokes");
  S.conf = argv + 5;
  S.nconf = argc - 5;
  if (susp_tri_env_create(ctx, &S.env)) return die(ctx);
  const int container = !strcmp(S.scene, "container");
  const double R = 0.5;
  susp_shape sph, sph2, cont;
  gmls_box box;
  memset(&box, 0, sizeof(box));
  for (int k = 0; k < 3; k++) {
    box.lo[k] = -0.5;
    box.hi[k] = 0.5;
  }
  for (int f = 0; f < 6; f++)
    box.wall[f] = !container;
  gmls_body body[2];
  memset(body, 0, sizeof(body));
  gmls_body_input in[2];
  memset(in, 0, sizeof(in));
  int nb = 1;
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = S.m;
  o.enrich = S.enrich ? GMLS_ENRICH_STOKES : GMLS_ENRICH_NONE;
  o.solver = GMLS_SOLVER_ITERATIVE;
  if (!strcmp(S.scene, "shear")) {
    if (susp_shape_sphere(ctx, 0.25, &sph)) return die(ctx);
    body[0].shape = &sph;
    o.grad_u[7] = 1.0; /* u_z = y */
  } else if (!strcmp(S.scene, "wall")) {
    const double a = 0.25;
    if (susp_shape_sphere(ctx, a, &sph)) return die(ctx);
    body[0].shape = &sph;
    body[0].centre[1] = -0.5 + a + 0.05 * a;
    in[0].f[1] = -6.0 * M_PI * a;
  } else if (!strcmp(S.scene, "pair")) {
    const double a = 0.2, d = a + 0.05 * a;
    if (susp_shape_sphere(ctx, a, &sph) || susp_shape_sphere(ctx, a, &sph2)) return die(ctx);
    body[0].shape = &sph;
    body[1].shape = &sph2;
    body[0].centre[0] = -d;
    body[1].centre[0] = d;
    in[0].f[0] = 6.0 * M_PI * a;
    in[1].f[0] = -6.0 * M_PI * a;
    nb = 2;
  } else if (container) {
    const double a = 0.25 * R;
    if (susp_shape_sphere(ctx, a, &sph) || susp_shape_sphere(ctx, R, &cont)) return die(ctx);
    box.container = &cont;
    body[0].shape = &sph;
    in[0].f[0] = 6.0 * M_PI * a;
    in[0].t[2] = 8.0 * M_PI * a * a * a;
  } else {
    fprintf(stderr, "unknown scene %s\n", S.scene);
    return 2;
  }
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / S.N;
  if (getenv("STUDY_SEED")) co.seed = strtoul(getenv("STUDY_SEED"), NULL, 10); /* jitter seed */
  gmls_stokes_cloud cl;
  if (gmls_stokes_cloud_build(ctx, &box, body, nb, &co, &cl)) return die(ctx);
  gmls_stokes *st = NULL;
  if (gmls_stokes_create(ctx, &st)) return die(ctx);
  gmls_stokes_set_solver(st, study_solve, &S);
  if (gmls_stokes_setup(st, &cl, body, nb, &o)) return die(ctx);
  if (gmls_stokes_solve(st, in)) return die(ctx);
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_tri_env_destroy(&S.env);
  susp_ctx_destroy(&ctx);
  MPI_Finalize();
  return 0;
}
