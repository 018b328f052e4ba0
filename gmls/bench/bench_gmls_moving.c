/* Cost of a moving-body step, local against full rebuild (scripts/bench_gmls_moving;
 * docs/accuracy_cost_gmls_geometry.md, "Moving bodies").
 *
 *   bench_gmls_moving N [m] [solver] [a] [steps] [box] [body] [enrich]
 *
 * A free sphere of radius a (default 0.25) settling in the closed unit box (six no-slip walls,
 * F = -6 pi a e_y), N = 1/h lattice points per side, jitter 0.3 (seed 1), degree m (default 2),
 * solver "iterative" (default: Belos GMRES(100) + Ifpack2 ILUT, relative residual 1e-8, the CLI
 * defaults), "direct" (UMFPACK) or "none" (the rebuild only, nothing solved: the preconditioner and
 * Krylov phases are the same for both paths, which assemble the same matrix). box "closed"
 * (default) or "periodic": the triply periodic box (Hasimoto frame), where the body loads are
 * the surface quadrature (no control spheres, gmls/stokes.c control_setup). The body starts at
 * (0.45, 0.55, 0.48) and moves by (0.3, -0.5, 0.2) h per step (a prescribed move, so that both
 * paths see the same states). Each step is rebuilt twice on the same state: whole (cloud, every
 * stencil, assembly, preconditioner, Krylov) and locally from the previous step's local system
 * (cloud + point map, the stencils whose support changed, assembly, preconditioner, Krylov). Prints
 * one JSON object (rank 0): the phase times summed over the steps after the first (max over ranks),
 * the share of stencil targets copied, and the largest |V_local - V_full|, |Omega_local -
 * Omega_full|. On a shared machine the wall times move with the load; the process CPU time of each
 * path (cloud, set-up = stencils + assembly, solve = preconditioner + Krylov) is printed beside
 * them (with OMP_NUM_THREADS = 1 it is the work done, whatever the load).
 * body "sphere" (default) or "spheroid": the prolate spheroid of semi-axes a / 2, a / 2, a (axis
 * along z turned by 0.3 rad about x), turned by a further 0.1 rad about x per step as it moves;
 * enrich "none" (default), "stokes" or "stokes_strain" (gmls.enrich: the sphere's point or the
 * spheroid's line singularities; docs/accuracy_cost_gmls_geometry.md, "Moving bodies: a turning
 * enriched spheroid"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "gmls_stokes.h"
#include "gmls_stokes_trilinos.h"
#include "stokes_local_impl.h"

enum { PH_CLOUD, PH_STENCILS, PH_ASSEMBLY, PH_PRECOND, PH_KRYLOV, PH_CONTROL, PH_COUNT };

static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int die(susp_ctx *ctx) {
  susp_error_print(ctx);
  return 1;
}

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  if (argc < 2) {
    fprintf(stderr,
            "usage: bench_gmls_moving N [m] [iterative|direct|none] [a] [steps] [closed|periodic] "
            "[sphere|spheroid] [none|stokes|stokes_strain]\n");
    MPI_Finalize();
    return 2;
  }
  const int N = atoi(argv[1]), m = argc > 2 ? atoi(argv[2]) : 2;
  const int nosolve = argc > 3 && strcmp(argv[3], "none") == 0;
  const int iterative = argc > 3 ? strcmp(argv[3], "direct") != 0 && !nosolve : 1;
  const double a = argc > 4 ? atof(argv[4]) : 0.25;
  const int nsteps = argc > 5 ? atoi(argv[5]) : 3;
  const int periodic = argc > 6 && strcmp(argv[6], "periodic") == 0;
  const int spheroid = argc > 7 && strcmp(argv[7], "spheroid") == 0;
  const gmls_enrich_mode enrich = argc > 8 && strcmp(argv[8], "stokes") == 0 ? GMLS_ENRICH_STOKES
                                  : argc > 8 && strcmp(argv[8], "stokes_strain") == 0
                                      ? GMLS_ENRICH_STOKES_STRAIN
                                      : GMLS_ENRICH_NONE;
  susp_ctx *ctx = NULL;
  if (susp_ctx_create(MPI_COMM_WORLD, &ctx)) {
    MPI_Finalize();
    return 1;
  }
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
#ifndef SUSP_HAVE_TRILINOS
  if (iterative) {
    fprintf(stderr, "bench_gmls_moving: built without Trilinos (use direct)\n");
    MPI_Finalize();
    return 2;
  }
#else
  susp_tri_env *env = NULL;
  if (susp_tri_env_create(ctx, &env)) return die(ctx);
  gmls_trilinos_solver tri;
  memset(&tri, 0, sizeof(tri));
  tri.env = env;
  susp_tri_solver_params_default(&tri.params);
  tri.params.precond = SUSP_TRI_PREC_ILUT; /* the CLI defaults (gmls/options.c) */
  tri.params.restart = 100;
  tri.params.tol = 1e-8;
  tri.params.max_iterations = 1000;
  tri.params.keep_history = 0;
#endif
  gmls_box box;
  memset(&box, 0, sizeof(box));
  for (int k = 0; k < 3; k++)
    box.hi[k] = 1.0;
  for (int f = 0; f < 6; f++)
    box.wall[f] = !periodic;
  susp_shape sph;
  if (spheroid ? susp_shape_ellipsoid(ctx, 0.5 * a, 0.5 * a, a, &sph)
               : susp_shape_sphere(ctx, a, &sph))
    return die(ctx);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / N;
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = m;
  o.enrich = enrich;
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  in.f[1] = -6.0 * M_PI * a;
  double t[2][PH_COUNT] = {{0}}; /* [full, local][phase], steps 1.. */
  double cpu[2][3] = {{0}};      /* [full, local][cloud, set-up, solve] process CPU seconds */
  double dmax = 0.0, copied = 0.0;
  long long nreused = 0, ncomputed = 0;
  int npoints = 0, nadded = 0, iters[2] = {0, 0};
  long long unknowns = 0;
  gmls_stokes_cloud clp;
  memset(&clp, 0, sizeof(clp));
  gmls_stokes *stp = NULL;
  for (int step = 0; step <= nsteps; step++) {
    gmls_body body;
    memset(&body, 0, sizeof(body));
    body.shape = &sph;
    const double x0[3] = {0.45, 0.55, 0.48}, dx[3] = {0.3, -0.5, 0.2};
    for (int k = 0; k < 3; k++)
      body.centre[k] = x0[k] + step * dx[k] * co.h;
    if (spheroid) { /* about x by 0.3 + 0.1 step rad (row-major body-to-world) */
      const double th = 0.3 + 0.1 * step, c = cos(th), sn = sin(th);
      const double rx[9] = {1, 0, 0, 0, c, -sn, 0, sn, c};
      memcpy(body.rot, rx, sizeof(rx));
    }
    gmls_body_result r[2];
    gmls_stokes *keep = NULL;
    gmls_stokes_cloud keepcl;
    for (int local = 0; local < 2; local++) {
      if (step == 0 && local == 0) continue; /* the first local build is a full one */
      MPI_Barrier(MPI_COMM_WORLD);
      const double t0 = susp_wtime(), c0 = cpu_now();
      gmls_stokes_cloud cl;
      if (gmls_stokes_cloud_build(ctx, &box, &body, 1, &co, &cl)) return die(ctx);
      gmls_point_map map;
      memset(&map, 0, sizeof(map));
      const int reuse = local && stp;
      if (reuse && gmls_point_map_build(ctx, &clp, &cl, &map)) return die(ctx);
      const double t1 = susp_wtime(), c1 = cpu_now();
      gmls_stokes *st = NULL;
      if (gmls_stokes_create(ctx, &st)) return die(ctx);
#ifdef SUSP_HAVE_TRILINOS
      if (iterative) {
        gmls_stokes_set_solver(st, gmls_linsolve_trilinos, &tri);
        o.solver = GMLS_SOLVER_ITERATIVE;
      }
#endif
      if (reuse) gmls_stokes_set_reuse(st, stp, &map);
      if (gmls_stokes_setup(st, &cl, &body, 1, &o)) return die(ctx);
      const double c2 = cpu_now();
      gmls_stokes_set_reuse(st, NULL, NULL);
      memset(&r[local], 0, sizeof(r[local]));
      if (!nosolve && gmls_stokes_solve(st, &in)) return die(ctx);
      const double c3 = cpu_now();
      if (!nosolve && gmls_stokes_body(st, 0, &r[local])) return die(ctx);
      gmls_stokes_info info;
      gmls_stokes_get_info(st, &info);
      if (step > 0) {
        double ph[PH_COUNT] = {t1 - t0,
                               info.time.stencils,
                               info.time.assemble,
                               info.time.solver_setup,
                               info.time.solve,
                               info.time.control},
               phm[PH_COUNT];
        MPI_Allreduce(ph, phm, PH_COUNT, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
        for (int q = 0; q < PH_COUNT; q++)
          t[local][q] += phm[q];
        double cp[3] = {c1 - c0, c2 - c1, c3 - c2}, cpm[3];
        MPI_Allreduce(cp, cpm, 3, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
        for (int q = 0; q < 3; q++)
          cpu[local][q] += cpm[q];
        iters[local] += info.stats.iterations;
        if (local) {
          long long cnt[2] = {map.reused, map.computed}, tot[2];
          MPI_Allreduce(cnt, tot, 2, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
          nreused += tot[0];
          ncomputed += tot[1];
          nadded += map.nadded;
        }
      }
      npoints = info.npoints;
      unknowns = info.unknowns;
      gmls_point_map_free(&map);
      if (local) {
        keep = st;
        keepcl = cl;
      } else {
        gmls_stokes_destroy(&st);
        gmls_stokes_cloud_free(&cl);
      }
    }
    if (step > 0)
      for (int c = 0; c < 3; c++)
        dmax = fmax(dmax, fmax(fabs(r[0].v[c] - r[1].v[c]), fabs(r[0].w[c] - r[1].w[c])));
    gmls_stokes_destroy(&stp);
    gmls_stokes_cloud_free(&clp);
    stp = keep;
    clp = keepcl;
  }
  copied = (double)nreused / (double)(nreused + ncomputed);
  if (rank == 0) {
    static const char *names[PH_COUNT] = {
        "cloud", "stencils", "assembly", "preconditioner", "krylov", "of_stencils_control_spheres"};
    printf("{\"case\": \"%s_settling_%s_box\", \"enrich\": %d, \"N\": %d, \"m\": %d, \"a\": %g, "
           "\"ranks\": %d, \"solver\": \"%s\", \"steps\": %d, \"points\": %d, \"unknowns\": %lld,\n"
           " \"new_points_per_step\": %.1f, \"stencil_targets_copied\": %.4f, "
           "\"iterations_full\": %d, \"iterations_local\": %d, \"max_dV_dOmega\": %.3e,\n",
           spheroid ? "turning_spheroid" : "sphere", periodic ? "periodic" : "closed", (int)enrich,
           N, m, a, size,
           nosolve     ? "none"
           : iterative ? "gmres_ilut"
                       : "umfpack",
           nsteps, npoints, unknowns, (double)nadded / nsteps, copied, iters[0], iters[1], dmax);
    for (int l = 0; l < 2; l++) {
      printf(" \"seconds_per_step_%s\": {", l ? "local" : "full");
      double tot = 0.0;
      for (int q = 0; q < PH_COUNT; q++) {
        printf("\"%s\": %.4f, ", names[q], t[l][q] / nsteps);
        if (q != PH_CONTROL) tot += t[l][q] / nsteps; /* control: a part of stencils */
      }
      printf("\"total\": %.4f}%s\n", tot, l ? "," : ",");
    }
    const double rf = t[0][PH_CLOUD] + t[0][PH_STENCILS] + t[0][PH_ASSEMBLY];
    const double rl = t[1][PH_CLOUD] + t[1][PH_STENCILS] + t[1][PH_ASSEMBLY];
    double sf = 0.0, sl = 0.0;
    for (int q = 0; q < PH_CONTROL; q++) {
      sf += t[0][q];
      sl += t[1][q];
    }
    for (int l = 0; l < 2; l++)
      printf(" \"cpu_seconds_per_step_%s\": {\"cloud\": %.4f, \"setup\": %.4f, \"solve\": %.4f},\n",
             l ? "local" : "full", cpu[l][0] / nsteps, cpu[l][1] / nsteps, cpu[l][2] / nsteps);
    printf(" \"cpu_ratio_rebuild_local_over_full\": %.3f, \"cpu_ratio_step_local_over_full\": "
           "%.3f,\n",
           (cpu[1][0] + cpu[1][1]) / (cpu[0][0] + cpu[0][1]),
           (cpu[1][0] + cpu[1][1] + cpu[1][2]) / (cpu[0][0] + cpu[0][1] + cpu[0][2]));
    printf(" \"ratio_rebuild_local_over_full\": %.3f, \"ratio_step_local_over_full\": %.3f}\n",
           rl / rf, sl / sf);
    fflush(stdout);
  }
  gmls_stokes_destroy(&stp);
  gmls_stokes_cloud_free(&clp);
  susp_shape_release(&sph);
#ifdef SUSP_HAVE_TRILINOS
  susp_tri_env_destroy(&env);
#endif
  susp_ctx_destroy(&ctx);
  MPI_Finalize();
  return 0;
}
