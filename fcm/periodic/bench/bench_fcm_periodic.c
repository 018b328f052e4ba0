/* Benchmark of one FCM mobility solve in a periodic box (not a test; scripts/bench_fcm_periodic
 * runs it). Particles of radius 1 on a jittered simple cubic lattice at volume fraction phi,
 * random forces and torques, a simple shear u_z = y, rotation + stresslet constraint.
 *
 * usage: bench_fcm_periodic N phi [a/h=3] [envelope_tol=1e-10] [stresslet_tol=1e-6]
 *                           [repeats=2] [effects=full|rotation|monopole] [warm=0|1]
 *                           [motion_file]
 * With motion_file, rank 0 writes one line per particle: V (3), Omega (3), S (5).
 * Prints one JSON object (rank 0): time per solve and its split, Stokes solves, CG
 * iterations, the time of as many bare FFT round trips of the same grid measured in the same
 * run and their ratio, memory per particle and per grid point. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fcm_periodic.h"

static double rnd(unsigned long long *st) {
  *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*st >> 11) * (1.0 / 9007199254740992.0);
}

typedef struct bench_args {
  int n, repeats, warm;
  double phi, ppr, env_tol, str_tol;
  unsigned effects;
  const char *effects_name;
  const char *motion_file;
} bench_args;

static int parse_args(int argc, char **argv, bench_args *b) {
  if (argc < 3) return 1;
  b->n = atoi(argv[1]);
  b->phi = atof(argv[2]);
  b->ppr = argc > 3 ? atof(argv[3]) : 3.0;
  b->env_tol = argc > 4 ? atof(argv[4]) : 1e-10;
  b->str_tol = argc > 5 ? atof(argv[5]) : 1e-6;
  b->repeats = argc > 6 ? atoi(argv[6]) : 2;
  b->effects_name = argc > 7 ? argv[7] : "full";
  b->warm = argc > 8 ? atoi(argv[8]) : 0;
  b->motion_file = argc > 9 ? argv[9] : NULL;
  b->effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET;
  if (strcmp(b->effects_name, "rotation") == 0) b->effects = SUSP_EFFECT_ROTATION;
  if (strcmp(b->effects_name, "monopole") == 0) b->effects = 0;
  return b->n < 1 || b->phi <= 0.0 || b->phi > 0.5 || b->repeats < 1;
}

/* Jittered simple cubic lattice of m^3 >= n sites (no overlaps for phi < pi/6). */
static void place(int n, double L, double *pos) {
  int m = (int)ceil(cbrt((double)n) - 1e-9);
  const double d = L / m, jit = fmax(0.0, 0.5 * (d - 2.0) - 1e-3);
  unsigned long long st = 12345;
  for (int i = 0; i < n; i++) {
    const int ix = i % m, iy = (i / m) % m, iz = i / (m * m);
    const int c[3] = {ix, iy, iz};
    for (int k = 0; k < 3; k++)
      pos[3 * i + k] = (c[k] + 0.5) * d + jit * (2 * rnd(&st) - 1);
  }
}

static double timer_seconds(susp_ctx *ctx, const char *phase, long *count) {
  for (int i = 0; i < susp_timer_count(ctx); i++) {
    susp_timer_entry e = susp_timer_get(ctx, i);
    if (strcmp(e.phase, phase) == 0) {
      double t = e.seconds, mx = 0.0;
      MPI_Allreduce(&t, &mx, 1, MPI_DOUBLE, MPI_MAX, susp_ctx_comm(ctx));
      if (count) *count = e.count;
      return mx;
    }
  }
  if (count) *count = 0;
  return 0.0;
}

static int run(susp_ctx *ctx, const bench_args *b) {
  const int n = b->n;
  const double L = cbrt(n * 4.0 / 3.0 * M_PI / b->phi), Ls[3] = {L, L, L};
  /* one block: pos [n][3], rad [n], F, T, V, W [n][3], S [n][5] */
  double *buf = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 21 * (size_t)n, sizeof *buf, &buf));
  double *pos = buf, *rad = pos + 3 * (size_t)n, *F = rad + n, *T = F + 3 * (size_t)n;
  double *V = T + 3 * (size_t)n, *W = V + 3 * (size_t)n, *S = W + 3 * (size_t)n;
  place(n, L, pos);
  unsigned long long st = 7;
  for (int i = 0; i < n; i++) {
    rad[i] = 1.0;
    for (int k = 0; k < 3; k++) {
      F[3 * i + k] = 2 * rnd(&st) - 1;
      T[3 * i + k] = 2 * rnd(&st) - 1;
    }
  }
  fcm_params p;
  fcm_params_default(&p);
  p.points_per_radius = b->ppr;
  p.envelope_tol = b->env_tol;
  p.stresslet_tol = b->str_tol;
  p.warm_start = b->warm;
  p.fft_measure = 1; /* timed as in docs/accuracy_cost_fcm_periodic.md (the default is estimate) */
  susp_domain dom;
  SUSP_CALL(ctx, susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, Ls, &dom));
  fcm_solver *s = NULL;
  const double t_setup0 = susp_wtime();
  SUSP_CALL(ctx, fcm_solver_create(ctx, &s));
  SUSP_CALL(ctx, fcm_solver_setup(s, &p, &dom, 1.0, 1.0));
  const double t_setup = susp_wtime() - t_setup0;
  const double A[9] = {0, 0, 0, 0, 0, 0, 0, 1, 0};
  const fcm_problem pb = {n, pos, rad, F, T, A, b->effects, NULL};
  susp_motion out = {V, W, S, {0}, NULL};
  const double mem0 = (double)fcm_solver_memory(s);
  SUSP_CALL(ctx, fcm_solver_mobility(s, &pb, &out)); /* warm-up (first-touch, caches) */
  const double per_particle = ((double)fcm_solver_memory(s) - mem0) / n;
  susp_timer_reset(ctx);
  MPI_Barrier(susp_ctx_comm(ctx));
  const double t0 = susp_wtime();
  long iters = 0;
  for (int r = 0; r < b->repeats; r++) {
    if (!b->warm) SUSP_CALL(ctx, fcm_solver_warm_start_set(s, 0, NULL));
    SUSP_CALL(ctx, fcm_solver_mobility(s, &pb, &out));
    iters += out.stats.iterations;
  }
  MPI_Barrier(susp_ctx_comm(ctx));
  const double t_solve = (susp_wtime() - t0) / b->repeats;
  long nfft = 0;
  const double t_fft = timer_seconds(ctx, "fcm.fft", &nfft) / b->repeats;
  const double t_spread = timer_seconds(ctx, "fcm.spread", NULL) / b->repeats;
  const double t_proj = timer_seconds(ctx, "fcm.solve", NULL) / b->repeats;
  const double t_interp = timer_seconds(ctx, "fcm.interpolate", NULL) / b->repeats;
  const double t_cg = timer_seconds(ctx, "fcm.stresslet_cg", NULL) / b->repeats;
  const int passes = (int)(nfft / 2 / b->repeats);
  const double t_bare = fcm_solver_time_bare_fft(s, passes > 0 ? passes : 1);
  int g[3];
  fcm_solver_grid(s, g, NULL);
  const double pts = (double)g[0] * g[1] * g[2];
  const double mem = (double)fcm_solver_memory(s);
  double mem_all = 0.0;
  MPI_Allreduce(&mem, &mem_all, 1, MPI_DOUBLE, MPI_SUM, susp_ctx_comm(ctx));
  const double grid_bytes = mem_all - (double)n * susp_ctx_size(ctx) * per_particle;
  if (susp_ctx_rank(ctx) == 0)
    printf("{\"N\": %d, \"phi\": %.3f, \"ranks\": %d, \"L\": %.4f, \"grid\": [%d, %d, %d], "
           "\"a_over_h\": %.4f, \"envelope_tol\": %.1e, \"stresslet_tol\": %.1e, "
           "\"effects\": \"%s\", \"setup_s\": %.4f, \"solve_s\": %.5f, \"spread_s\": %.5f, "
           "\"fft_s\": %.5f, \"kspace_s\": %.5f, \"interpolate_s\": %.5f, \"cg_s\": %.5f, "
           "\"stokes_solves\": %d, \"cg_iterations\": %.1f, \"bare_fft_s\": %.5f, "
           "\"ratio_solve_to_bare_fft\": %.3f, \"bytes_total\": %.0f, "
           "\"bytes_per_grid_point\": %.2f, \"bytes_per_particle\": %.0f}\n",
           n, b->phi, susp_ctx_size(ctx), L, g[0], g[1], g[2], g[0] / L, b->env_tol, b->str_tol,
           b->effects_name, t_setup, t_solve, t_spread, t_fft, t_proj, t_interp, t_cg, passes,
           (double)iters / b->repeats, t_bare, t_solve / t_bare, mem_all, grid_bytes / pts,
           per_particle);
  if (b->motion_file && susp_ctx_rank(ctx) == 0) {
    FILE *f = fopen(b->motion_file, "w");
    SUSP_CHECK(ctx, f, SUSP_ERR_SYSTEM, "cannot write %s", b->motion_file);
    for (int i = 0; i < n; i++)
      fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", V[3 * i],
              V[3 * i + 1], V[3 * i + 2], W[3 * i], W[3 * i + 1], W[3 * i + 2], S[5 * i],
              S[5 * i + 1], S[5 * i + 2], S[5 * i + 3], S[5 * i + 4]);
    fclose(f);
  }
  fcm_solver_destroy(&s);
  susp_free(&buf);
  return SUSP_OK;
}

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  bench_args b;
  int rc = parse_args(argc, argv, &b);
  if (rc) {
    fprintf(stderr, "usage: bench_fcm_periodic N phi [a/h] [envelope_tol] [stresslet_tol] "
                    "[repeats] [full|rotation|monopole] [warm 0|1]\n");
  } else {
    susp_ctx *ctx = NULL;
    rc = susp_ctx_create(MPI_COMM_WORLD, &ctx);
    if (!rc) {
      susp_ctx_set_log_level(ctx, SUSP_LOG_WARN);
      rc = run(ctx, &b);
      if (rc) susp_error_print(ctx);
    }
    susp_ctx_destroy(&ctx);
  }
  MPI_Finalize();
  return rc ? 1 : 0;
}
