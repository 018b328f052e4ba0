/* Accuracy and cost study of lubrication in the FCM solve (not a test; scripts/
 * accuracy_fcm_lubrication.py and scripts/bench_fcm_periodic run it; docs/
 * accuracy_cost_fcm_lubrication.md reports it). Periodic backend (fcm_backend_periodic), effects
 * rotation + stresslet + lubrication, viscosity 1, radius 1 (the small sphere lambda).
 *
 * usage: study_lubrication MODE [name=value ...] [fcm.key=value ...]
 *   pair   two spheres, lambda = 1 and 0.5 (lambdas=1,0.5), gaps 1e-1 .. 1e-4, under equal and
 *          opposite forces along the line of centres (squeeze), across it (sliding) and
 *          torques across it (rotation): relative velocity (angular velocity) against the exact
 *          two-sphere mobility (12 x 12 force-velocity block of the exact grand resistance of
 *          fcm/lubrication/, Jeffrey & Onishi 1984 / Jeffrey 1992 functions, 200
 *          twin-multipole terms unless ref_terms=K), as tests/validation/test_lubric_pair.c.
 *          One JSON line per lambda, mode and gap; box=12.
 *   three  three spheres in a bent chain (gaps gap1=1e-2, gap2=1e-3), fixed pseudo-random
 *          forces and torques: one JSON line with V, Omega of the three (for errors against a
 *          finer run), time and GMRES iterations; box=12.
 *   chain  the same chain with both gaps 1e-1 .. 1e-5: GMRES iterations per gap.
 *   shear  two force- and torque-free spheres (lambdas) in simple shear u_z = y: Batchelor &
 *          Green's A and B (relative velocity along / across the line of centres) from the
 *          FCM solve and from the exact functions, at gaps 1e-3 .. 4 (of the mean radius).
 *   packing a random packing (common/packing.c) of n=100 spheres at phi=0.3, min_gap=1e-3, in
 *          a periodic box of the volume that gives phi; random forces and torques: GMRES
 *          iterations, pairs, the smallest gap, times; with compare=1 also the same solve with
 *          the lubrication effect off (same grid), for the cost ratio.
 *   routes the packing's lubricated solve by the saddle route with each start of
 *          fcm.lubrication_warm_start (previous, extrapolate, lean, and lean10: lean with the
 *          start of docs/accuracy_cost_fcm_lubrication.md section 10; with compare=1 the nested
 *          route first), each on its own backend: one cold solve (stresslets from zero) and then
 *          steps=3 solves as in AB3 time stepping (Euler steps x += dt V at a fixed dt such
 *          that the fastest sphere of the cold solve moves move=1e-4 a, at times k dt, with the
 *          warm start the stepping has); the saddle/previous run makes the trajectory and the
 *          others replay it; debug=1 logs each solve. Per variant one JSON line with the GMRES
 * iterations, Stokes solves (count of the solver's
 * timer fcm.solve) and seconds of the cold solve (less the one-off table set-up it holds) and per
 * step (mean; and the Stokes solves of each step), and the largest difference of V, Omega, S from
 * the reference over all solves (max |d| / max |ref| per solve: dV, dOmega, dS) and from the same
 * trajectory solved to 1e-10 (the saddle route, previous start, GMRES and stresslet tolerances
 * 1e-10: eV, eOmega, eS; for that row itself the difference is 0). Options given as fcm.key=value
 * go to the backend's option table (docs/lubrication.md). Times: wall seconds per mobility solve
 * after one untimed warm-up solve (which builds the correction tables); setup_s is the backend
 * set-up plus that warm-up. Prints on rank 0. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fcm.h"
#include "flow.h"
#include "packing.h"
#include "resistance.h"

enum { LB = SUSP_RES_MAT_N, LH = SUSP_RES_MAT_N / 2, MAX_OPTS = 32 };

typedef struct study_args {
  const char *mode;
  int nopt;
  const char *keys[MAX_OPTS], *vals[MAX_OPTS]; /* fcm.* options, in order */
  double box, gap1, gap2, phi, min_gap, lambdas[4], move;
  int nlambda, n, ref_terms, compare, repeats, steps, debug;
  unsigned long long seed;
} study_args;

static double rnd(unsigned long long *st) {
  *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*st >> 11) * (1.0 / 9007199254740992.0);
}

static int parse(int argc, char **argv, study_args *a) {
  memset(a, 0, sizeof *a);
  if (argc < 2) return 1;
  a->mode = argv[1];
  a->box = 12.0;
  a->gap1 = 1e-2;
  a->gap2 = 1e-3;
  a->phi = 0.3;
  a->min_gap = 1e-3;
  a->n = 100;
  a->ref_terms = 200;
  a->repeats = 1;
  a->steps = 3;
  a->move = 1e-4;
  a->seed = 3;
  a->nlambda = 2;
  a->lambdas[0] = 1.0;
  a->lambdas[1] = 0.5;
  for (int i = 2; i < argc; i++) {
    char *eq = strchr(argv[i], '=');
    if (!eq) return 1;
    *eq = '\0';
    const char *k = argv[i], *v = eq + 1;
    if (strncmp(k, "fcm.", 4) == 0) {
      if (a->nopt == MAX_OPTS) return 1;
      a->keys[a->nopt] = k;
      a->vals[a->nopt++] = v;
    } else if (strcmp(k, "box") == 0) {
      a->box = atof(v);
    } else if (strcmp(k, "gap1") == 0) {
      a->gap1 = atof(v);
    } else if (strcmp(k, "gap2") == 0) {
      a->gap2 = atof(v);
    } else if (strcmp(k, "phi") == 0) {
      a->phi = atof(v);
    } else if (strcmp(k, "min_gap") == 0) {
      a->min_gap = atof(v);
    } else if (strcmp(k, "n") == 0) {
      a->n = atoi(v);
    } else if (strcmp(k, "ref_terms") == 0) {
      a->ref_terms = atoi(v);
    } else if (strcmp(k, "compare") == 0) {
      a->compare = atoi(v);
    } else if (strcmp(k, "debug") == 0) {
      a->debug = atoi(v);
    } else if (strcmp(k, "steps") == 0) {
      a->steps = atoi(v);
    } else if (strcmp(k, "move") == 0) {
      a->move = atof(v);
    } else if (strcmp(k, "repeats") == 0) {
      a->repeats = atoi(v);
    } else if (strcmp(k, "seed") == 0) {
      a->seed = strtoull(v, NULL, 10);
    } else if (strcmp(k, "lambdas") == 0) {
      char *s = (char *)v, *end = NULL;
      a->nlambda = 0;
      while (*s && a->nlambda < 4) {
        a->lambdas[a->nlambda++] = strtod(s, &end);
        if (end == s) return 1;
        s = *end == ',' ? end + 1 : end;
      }
    } else {
      return 1;
    }
  }
  return a->box <= 0.0 || a->n < 2 || a->repeats < 1;
}

/* One periodic FCM backend for n spheres of radii rad [n]. */
typedef struct rig {
  susp_ctx *ctx;
  susp_options *opts;
  susp_scene sc;
  const susp_backend_ops *ops;
  void *data;
  double cpu_s; /* CPU seconds of this rank's process in the last solve_at */
} rig;

static int rig_open(susp_ctx *ctx, const study_args *a, double box, int n, const double *rad,
                    unsigned effects, rig *g) {
  memset(g, 0, sizeof *g);
  g->ctx = ctx;
  const susp_opt_table *tables[1] = {fcm_option_table()};
  SUSP_CALL(ctx, susp_options_create(ctx, tables, 1, &g->opts));
  for (int i = 0; i < a->nopt; i++)
    SUSP_CALL(ctx, susp_options_set(g->opts, a->keys[i], a->vals[i], "argv", i + 2));
  snprintf(g->sc.backend, sizeof g->sc.backend, "fcm");
  const double L[3] = {box, box, box};
  SUSP_CALL(ctx, susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &g->sc.domain));
  g->sc.viscosity = 1.0;
  g->sc.flow.kind = SUSP_FLOW_NONE;
  g->sc.effects = effects;
  SUSP_CALL(ctx, susp_particles_create(ctx, n, &g->sc.particles));
  memcpy(g->sc.particles->radius, rad, (size_t)n * sizeof(double));
  g->ops = fcm_backend_periodic();
  SUSP_CALL(ctx, g->ops->setup(ctx, &g->sc, g->opts, &g->data));
  return SUSP_OK;
}

static void rig_close(rig *g) {
  if (g->ops && g->data) g->ops->destroy(&g->data);
  susp_particles_destroy(&g->sc.particles);
  susp_options_destroy(&g->opts);
}

/* One mobility solve: loads F, T [n][3] -> V, W [n][3] (S [n][5] scratch); seconds in *sec. */
static int solve_at(rig *g, double time, int n, const double *pos, const double *rad,
                    const double *F, const double *T, double *V, double *W, double *S,
                    susp_solver_stats *st, double *sec) {
  const susp_state state = {n, time, pos, NULL, rad};
  const susp_loads ld = {F, T};
  susp_motion out = {V, W, S, {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0}, NULL};
  MPI_Barrier(susp_ctx_comm(g->ctx));
  const double t0 = susp_wtime(), c0 = susp_cpu_time();
  SUSP_CALL(g->ctx, g->ops->mobility(g->data, &state, &ld, &out));
  g->cpu_s = susp_cpu_time() - c0; /* before the barrier: a rank's wait there may spin */
  MPI_Barrier(susp_ctx_comm(g->ctx));
  *sec = susp_wtime() - t0;
  *st = out.stats;
  return SUSP_OK;
}

static int solve(rig *g, int n, const double *pos, const double *rad, const double *F,
                 const double *T, double *V, double *W, double *S, susp_solver_stats *st,
                 double *sec) {
  return solve_at(g, 0.0, n, pos, rad, F, T, V, W, S, st, sec);
}

static void unit(double *v) {
  const double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int k = 0; k < 3; k++)
    v[k] /= n;
}

/* Exact mobility of the free pair: U [12] for loads F [12] (F1, T1, F2, T2). */
static int exact_motion(susp_ctx *ctx, const susp_res_pair *pair, double lambda, double xi,
                        const double d[3], const double *F, double *U) {
  susp_res_values v;
  SUSP_CALL(ctx, susp_res_pair_series(ctx, pair, xi, 0, &v));
  double R[LB * LB], A[144];
  susp_res_matrix(&v, 1.0, lambda, d, R);
  for (int r = 0; r < 12; r++)
    for (int c = 0; c < 12; c++)
      A[12 * r + c] = R[((r / 6) * LH + r % 6) * LB + (c / 6) * LH + c % 6];
  lapack_int piv[12];
  memcpy(U, F, 12 * sizeof(double));
  SUSP_CHECK(ctx, LAPACKE_dgesv(LAPACK_ROW_MAJOR, 12, 1, A, 12, piv, U, 1) == 0, SUSP_ERR_INTERNAL,
             "exact pair mobility: singular system at xi = %g", xi);
  return SUSP_OK;
}

static const char *reason_name(susp_solver_reason r) {
  return r == SUSP_SOLVER_CONVERGED ? "converged" : "not-converged";
}

static int run_pair(susp_ctx *ctx, const study_args *a) {
  static const double xis[4] = {1e-1, 1e-2, 1e-3, 1e-4};
  static const char *names[3] = {"squeeze", "sliding", "rotation"};
  const int root = susp_ctx_rank(ctx) == 0;
  susp_res_twin *twin = NULL;
  SUSP_CALL(ctx, susp_res_twin_create(ctx, a->ref_terms, &twin));
  for (int il = 0; il < a->nlambda; il++) {
    const double lambda = a->lambdas[il], rad[2] = {1.0, lambda};
    susp_res_pair *pair = NULL;
    SUSP_CALL(ctx, susp_res_pair_create(ctx, twin, lambda, &pair));
    rig g;
    const double t_setup0 = susp_wtime();
    SUSP_CALL(ctx,
              rig_open(ctx, a, a->box, 2, rad,
                       SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION, &g));
    double d[3] = {0.3, -0.2, 0.93}, e[3] = {1.0, 0.4, 0.0};
    unit(d);
    const double de = e[0] * d[0] + e[1] * d[1] + e[2] * d[2];
    for (int k = 0; k < 3; k++)
      e[k] -= de * d[k];
    unit(e);
    const double cen[3] = {0.5 * a->box + 0.1, 0.5 * a->box - 0.1, 0.5 * a->box + 0.05};
    int warm = 1;
    double t_setup = 0.0;
    for (int mode = 0; mode < 3; mode++) {
      const double *dir = mode == 0 ? d : e;
      double Fl[12] = {0};
      for (int k = 0; k < 3; k++) { /* equal and opposite */
        Fl[(mode == 2 ? 3 : 0) + k] = dir[k];
        Fl[(mode == 2 ? 9 : 6) + k] = -dir[k];
      }
      const double force[6] = {Fl[0], Fl[1], Fl[2], Fl[6], Fl[7], Fl[8]};
      const double torque[6] = {Fl[3], Fl[4], Fl[5], Fl[9], Fl[10], Fl[11]};
      for (int q = 0; q < 4; q++) {
        const double r = (1.0 + lambda) * (1.0 + 0.5 * xis[q]);
        double pos[6], V[6], W[6], S[10], Ue[12], sec = 0.0;
        for (int k = 0; k < 3; k++) {
          pos[k] = cen[k] - 0.5 * r * d[k];
          pos[3 + k] = cen[k] + 0.5 * r * d[k];
        }
        susp_solver_stats st;
        if (warm) { /* builds the size ratio's table: counted as set-up */
          SUSP_CALL(ctx, solve(&g, 2, pos, rad, force, torque, V, W, S, &st, &sec));
          t_setup = susp_wtime() - t_setup0;
          warm = 0;
        }
        SUSP_CALL(ctx, exact_motion(ctx, pair, lambda, xis[q], d, Fl, Ue));
        SUSP_CALL(ctx, solve(&g, 2, pos, rad, force, torque, V, W, S, &st, &sec));
        const int rot = mode == 2;
        const double *uf = rot ? W : V;
        double re = 0.0, rf = 0.0;
        for (int k = 0; k < 3; k++) {
          re += (Ue[6 + 3 * rot + k] - Ue[3 * rot + k]) * dir[k];
          rf += (uf[3 + k] - uf[k]) * dir[k];
        }
        if (root)
          printf("{\"case\": \"pair\", \"lambda\": %.3f, \"mode\": \"%s\", \"xi\": %.1e, "
                 "\"exact\": %.10e, \"fcm\": %.10e, \"rel_error\": %.4e, \"gmres\": %d, "
                 "\"reason\": \"%s\", \"solve_s\": %.5f, \"setup_s\": %.3f}\n",
                 lambda, names[mode], xis[q], re, rf, fabs(rf - re) / fabs(re), st.iterations,
                 reason_name(st.reason), sec, t_setup);
      }
    }
    rig_close(&g);
    susp_res_pair_destroy(&pair);
  }
  susp_res_twin_destroy(&twin);
  fflush(stdout);
  return SUSP_OK;
}

/* A, B from the disturbance relative velocity rel = u2 - u1 of a pair with line of centres d
 * and centre distance r in the strain E_yz = 1/2 (Batchelor & Green 1972: the disturbance part
 * is -r [A (e.E.e) e + B (E.e - (e.E.e) e)]). */
static void read_AB(const double rel[3], const double d[3], double r, double *A, double *B) {
  const double Ee[3] = {0.0, 0.5 * d[2], 0.5 * d[1]}, eEe = d[1] * d[2];
  double rn = 0.0, rp = 0.0, pp = 0.0;
  for (int k = 0; k < 3; k++)
    rn += rel[k] * d[k];
  for (int k = 0; k < 3; k++) {
    const double ep = Ee[k] - eEe * d[k];
    rp += (rel[k] - rn * d[k]) * ep;
    pp += ep * ep;
  }
  *A = -rn / (r * eEe);
  *B = -rp / (r * pp);
}

static int run_shear(susp_ctx *ctx, const study_args *a) {
  static const double xis[9] = {1e-3, 1e-2, 3e-2, 1e-1, 3e-1, 0.6, 1.0, 2.0, 4.0};
  const int root = susp_ctx_rank(ctx) == 0;
  susp_res_twin *twin = NULL;
  SUSP_CALL(ctx, susp_res_twin_create(ctx, a->ref_terms, &twin));
  for (int il = 0; il < a->nlambda; il++) {
    const double lambda = a->lambdas[il], rad[2] = {1.0, lambda}, zero[6] = {0};
    susp_res_pair *pair = NULL;
    SUSP_CALL(ctx, susp_res_pair_create(ctx, twin, lambda, &pair));
    rig g;
    const susp_opt_table *tables[1] = {fcm_option_table()};
    memset(&g, 0, sizeof g);
    g.ctx = ctx;
    SUSP_CALL(ctx, susp_options_create(ctx, tables, 1, &g.opts));
    for (int i = 0; i < a->nopt; i++)
      SUSP_CALL(ctx, susp_options_set(g.opts, a->keys[i], a->vals[i], "argv", i + 2));
    snprintf(g.sc.backend, sizeof g.sc.backend, "fcm");
    const double L[3] = {a->box, a->box, a->box};
    SUSP_CALL(ctx, susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &g.sc.domain));
    g.sc.viscosity = 1.0;
    g.sc.flow.kind = SUSP_FLOW_LINEAR; /* u_z = y */
    g.sc.flow.schedule = SUSP_SCHEDULE_STEADY;
    g.sc.flow.gradient[7] = 1.0;
    g.sc.effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION;
    SUSP_CALL(ctx, susp_particles_create(ctx, 2, &g.sc.particles));
    memcpy(g.sc.particles->radius, rad, sizeof rad);
    g.ops = fcm_backend_periodic();
    SUSP_CALL(ctx, g.ops->setup(ctx, &g.sc, g.opts, &g.data));
    double d[3] = {0.2, 0.7, 0.68};
    unit(d);
    const double cen[3] = {0.5 * a->box + 0.1, 0.5 * a->box - 0.1, 0.5 * a->box + 0.05};
    for (int q = 0; q < 9; q++) {
      const double xi = xis[q], r = (1.0 + lambda) * (1.0 + 0.5 * xi);
      if (r > 0.45 * a->box) continue;
      double pos[6], V[6], W[6], S[10], sec = 0.0, R[LB * LB], M[144], u[12];
      for (int k = 0; k < 3; k++) {
        pos[k] = cen[k] - 0.5 * r * d[k];
        pos[3 + k] = cen[k] + 0.5 * r * d[k];
      }
      susp_solver_stats st;
      SUSP_CALL(ctx, solve(&g, 2, pos, rad, zero, zero, V, W, S, &st, &sec));
      /* exact free pair: u = -R_FU^-1 R_FE E, E_yz = 1/2 (basis coefficient 1/sqrt2) */
      susp_res_values v;
      SUSP_CALL(ctx, susp_res_pair_series(ctx, pair, xi, 0, &v));
      susp_res_matrix(&v, 1.0, lambda, d, R);
      for (int i = 0; i < 12; i++) {
        const int bi = (i / 6) * LH + i % 6;
        u[i] = -(R[bi * LB + 6 + 2] + R[bi * LB + LH + 6 + 2]) * M_SQRT1_2;
        for (int c = 0; c < 12; c++)
          M[12 * i + c] = R[bi * LB + (c / 6) * LH + c % 6];
      }
      lapack_int piv[12];
      SUSP_CHECK(ctx, LAPACKE_dgesv(LAPACK_ROW_MAJOR, 12, 1, M, 12, piv, u, 1) == 0,
                 SUSP_ERR_INTERNAL, "exact free pair: singular system at xi = %g", xi);
      const double rel_e[3] = {u[6] - u[0], u[7] - u[1], u[8] - u[2]};
      const double rel_f[3] = {V[3] - V[0], V[4] - V[1], V[5] - V[2] - r * d[1]};
      double Ae, Be, Af, Bf;
      read_AB(rel_e, d, r, &Ae, &Be);
      read_AB(rel_f, d, r, &Af, &Bf);
      if (root)
        printf("{\"case\": \"shear\", \"lambda\": %.3f, \"box\": %.2f, \"xi\": %.2e, "
               "\"r\": %.6f, \"A_exact\": %.10e, \"B_exact\": %.10e, \"A_fcm\": %.10e, "
               "\"B_fcm\": %.10e, \"gmres\": %d, \"solve_s\": %.4f}\n",
               lambda, a->box, xi, r, Ae, Be, Af, Bf, st.iterations, sec);
    }
    rig_close(&g);
    susp_res_pair_destroy(&pair);
  }
  susp_res_twin_destroy(&twin);
  fflush(stdout);
  return SUSP_OK;
}

/* Bent chain: sphere 0 at c, 1 along z at 2 + g1, 2 at 2 + g2 from 1 in the y-z plane. */
static void chain(double box, double g1, double g2, double *pos) {
  const double c = cos(1.1), s = sin(1.1), h = 0.5 * box - 2.0;
  const double p[9] = {0.5 * box,
                       0.5 * box,
                       h,
                       0.5 * box,
                       0.5 * box + 0.0,
                       h + 2.0 + g1,
                       0.5 * box + (2.0 + g2) * s,
                       0.5 * box,
                       h + 2.0 + g1 + (2.0 + g2) * c};
  memcpy(pos, p, sizeof p);
}

static void loads(int n, unsigned long long seed, double *F, double *T) {
  unsigned long long s = seed;
  for (int k = 0; k < 3 * n; k++) {
    F[k] = rnd(&s) - 0.5;
    T[k] = rnd(&s) - 0.5;
  }
}

static int run_three(susp_ctx *ctx, const study_args *a, int sweep) {
  const double rad[3] = {1.0, 1.0, 1.0};
  rig g;
  const double t_setup0 = susp_wtime();
  SUSP_CALL(ctx,
            rig_open(ctx, a, a->box, 3, rad,
                     SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION, &g));
  double F[9], T[9], V[9], W[9], S[15], pos[9], sec = 0.0;
  loads(3, 5, F, T);
  susp_solver_stats st;
  chain(a->box, a->gap1, a->gap2, pos);
  SUSP_CALL(ctx, solve(&g, 3, pos, rad, F, T, V, W, S, &st, &sec)); /* warm-up */
  const double t_setup = susp_wtime() - t_setup0;
  const int root = susp_ctx_rank(ctx) == 0;
  if (!sweep) {
    double t = 0.0;
    for (int r = 0; r < a->repeats; r++) {
      SUSP_CALL(ctx, solve(&g, 3, pos, rad, F, T, V, W, S, &st, &sec));
      t += sec;
    }
    if (root) {
      printf("{\"case\": \"three\", \"gap1\": %.1e, \"gap2\": %.1e, \"gmres\": %d, \"reason\": "
             "\"%s\", \"solve_s\": %.5f, \"setup_s\": %.3f, \"V\": [",
             a->gap1, a->gap2, st.iterations, reason_name(st.reason), t / a->repeats, t_setup);
      for (int k = 0; k < 9; k++)
        printf("%s%.15e", k ? ", " : "", V[k]);
      printf("], \"W\": [");
      for (int k = 0; k < 9; k++)
        printf("%s%.15e", k ? ", " : "", W[k]);
      printf("]}\n");
    }
  } else {
    static const double gaps[5] = {1e-1, 1e-2, 1e-3, 1e-4, 1e-5};
    for (int q = 0; q < 5; q++) {
      chain(a->box, gaps[q], gaps[q], pos);
      SUSP_CALL(ctx, solve(&g, 3, pos, rad, F, T, V, W, S, &st, &sec));
      if (root)
        printf("{\"case\": \"chain\", \"gap\": %.1e, \"gmres\": %d, \"reason\": \"%s\", "
               "\"residual\": %.2e, \"solve_s\": %.5f}\n",
               gaps[q], st.iterations, reason_name(st.reason), st.residual, sec);
    }
  }
  rig_close(&g);
  fflush(stdout);
  return SUSP_OK;
}

/* A random packing of a->n spheres at a->phi (minimum gap a->min_gap, seed a->seed) in the
 * periodic cube of side L[k] that holds them. */
static int study_packing(susp_ctx *ctx, const study_args *a, double L[3], susp_particles **p,
                         susp_packing_stats *ps) {
  const double box = cbrt(a->n * 4.0 / 3.0 * M_PI / a->phi);
  L[0] = L[1] = L[2] = box;
  susp_domain dom;
  SUSP_CALL(ctx, susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &dom));
  susp_packing_params pp;
  SUSP_CALL(ctx, susp_packing_params_default(ctx, &pp));
  pp.phi = a->phi;
  pp.min_gap = a->min_gap;
  pp.seed = a->seed;
  return susp_packing_generate(ctx, &dom, &pp, p, ps);
}

/* The timers of this rank since the last reset as a JSON object {phase: [count, wall s, CPU s]},
 * each divided by `per` (the number of solves they span), into buf [len]. */
static void timers_json(const susp_ctx *ctx, int per, char *buf, size_t len) {
  size_t k = (size_t)snprintf(buf, len, "{");
  for (int i = 0; i < susp_timer_count(ctx) && k < len; i++) {
    const susp_timer_entry e = susp_timer_get(ctx, i);
    if (e.count == 0) continue;
    k += (size_t)snprintf(buf + k, len - k, "%s\"%s\": [%.2f, %.4f, %.4f]", k > 1 ? ", " : "",
                          e.phase, (double)e.count / per, e.seconds / per, e.cpu_seconds / per);
  }
  if (k < len) snprintf(buf + k, len - k, "}");
}

static int run_packing(susp_ctx *ctx, const study_args *a) {
  double L[3];
  susp_particles *p = NULL;
  susp_packing_stats ps;
  SUSP_CALL(ctx, study_packing(ctx, a, L, &p, &ps));
  const double box = L[0];
  const int n = p->n;
  double *buf = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n * 17, sizeof(double), &buf));
  double *F = buf, *T = buf + 3 * (size_t)n, *V = buf + 6 * (size_t)n, *W = buf + 9 * (size_t)n;
  double *S = buf + 12 * (size_t)n;
  loads(n, 9, F, T);
  const int root = susp_ctx_rank(ctx) == 0;
  double t_plain = 0.0, c_plain = 0.0;
  long cg_plain = 0;
  char plain_timers[4096] = "{}", lub_timers[4096] = "{}";
  susp_solver_stats st;
  double sec = 0.0;
  if (a->compare) { /* the same configuration with the effect off */
    rig g0;
    SUSP_CALL(ctx, rig_open(ctx, a, box, n, p->radius, SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET,
                            &g0));
    SUSP_CALL(ctx, solve(&g0, n, p->pos, p->radius, F, T, V, W, S, &st, &sec)); /* warm-up */
    susp_timer_reset(ctx);
    for (int r = 0; r < a->repeats; r++) {
      SUSP_CALL(ctx, solve(&g0, n, p->pos, p->radius, F, T, V, W, S, &st, &sec));
      t_plain += sec / a->repeats;
      c_plain += g0.cpu_s / a->repeats;
      cg_plain = st.iterations;
    }
    timers_json(ctx, a->repeats, plain_timers, sizeof plain_timers);
    rig_close(&g0);
  }
  rig g;
  const double t_setup0 = susp_wtime();
  SUSP_CALL(ctx,
            rig_open(ctx, a, box, n, p->radius,
                     SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION, &g));
  SUSP_CALL(ctx, solve(&g, n, p->pos, p->radius, F, T, V, W, S, &st, &sec)); /* warm-up */
  const double t_setup = susp_wtime() - t_setup0;
  double t = 0.0, c = 0.0;
  susp_timer_reset(ctx);
  for (int r = 0; r < a->repeats; r++) {
    SUSP_CALL(ctx, solve(&g, n, p->pos, p->radius, F, T, V, W, S, &st, &sec));
    t += sec / a->repeats;
    c += g.cpu_s / a->repeats;
  }
  timers_json(ctx, a->repeats, lub_timers, sizeof lub_timers);
  /* pairs below the cut-off, from the positions (minimum image) */
  const double xi_c = susp_options_get_real(g.opts, "fcm.lubrication_cutoff");
  fcm_params fp; /* the preconditioner's pair cut-off in use */
  SUSP_CALL(ctx, fcm_params_from_options(ctx, g.opts, &fp));
  const double xi_p = fcm_params_lub_precond_cutoff(&fp);
  long pairs = 0;
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) {
      double r2 = 0.0;
      for (int k = 0; k < 3; k++) {
        double x = p->pos[3 * j + k] - p->pos[3 * i + k];
        x -= box * nearbyint(x / box);
        r2 += x * x;
      }
      const double abar = 0.5 * (p->radius[i] + p->radius[j]);
      pairs += (sqrt(r2) - p->radius[i] - p->radius[j]) / abar < xi_c;
    }
  if (root)
    printf("{\"case\": \"packing\", \"n\": %d, \"phi\": %.4f, \"box\": %.4f, \"min_gap\": %.3e, "
           "\"pairs\": %ld, \"gmres\": %d, \"reason\": \"%s\", \"residual\": %.2e, "
           "\"solve_s\": %.4f, \"setup_s\": %.3f, \"packing_s\": %.3f, \"plain_solve_s\": "
           "%.4f, \"plain_cg\": %ld, \"ranks\": %d, \"solve_cpu_s\": %.4f, \"plain_solve_cpu_s\": "
           "%.4f, \"repeats\": %d, \"precond_cutoff\": %g, \"timers\": %s, \"plain_timers\": "
           "%s}\n",
           n, ps.phi, box, ps.min_gap, pairs, st.iterations, reason_name(st.reason), st.residual, t,
           t_setup, ps.seconds, t_plain, cg_plain, susp_ctx_size(ctx), c, c_plain, a->repeats, xi_p,
           lub_timers, plain_timers);
  rig_close(&g);
  susp_free(&buf);
  susp_particles_destroy(&p);
  fflush(stdout);
  return SUSP_OK;
}

/* Count of the timer `name` (0 when it has not run). */
static long timer_count(const susp_ctx *ctx, const char *name) {
  for (int i = 0; i < susp_timer_count(ctx); i++) {
    const susp_timer_entry e = susp_timer_get(ctx, i);
    if (strcmp(e.phase, name) == 0) return e.count;
  }
  return 0;
}

/* Seconds of the timer `name` on this rank (0 when it has not run). */
static double timer_seconds(const susp_ctx *ctx, const char *name) {
  for (int i = 0; i < susp_timer_count(ctx); i++) {
    const susp_timer_entry e = susp_timer_get(ctx, i);
    if (strcmp(e.phase, name) == 0) return e.seconds;
  }
  return 0.0;
}

/* max_k |a_k - b_k| / max_k |b_k| over m values */
static double max_rel(const double *a, const double *b, size_t m) {
  double d = 0.0, r = 0.0;
  for (size_t k = 0; k < m; k++) {
    d = fmax(d, fabs(a[k] - b[k]));
    r = fmax(r, fabs(b[k]));
  }
  return r > 0.0 ? d / r : d;
}

/* The variants: the saddle route with each fcm.lubrication_warm_start (previous: the start and
 * passes before 2026-12-18, the reference), the reference again with fcm.lubrication_tol =
 * fcm.stresslet_tol = 1e-10 (the converged answer), and with compare=1 the nested route. The
 * reference's trajectory (Euler steps x += dt V at fixed dt, dt from the cold solve: the fastest
 * sphere moves a->move radii; times t_k = k dt) is replayed by the other variants, so that every
 * variant solves the same configurations at the same times and their outputs can be compared:
 * d = against the reference, e = against the converged answer (max over the solves of
 * max |x - x_ref| / max |x_ref|). */
enum { ROUTE_VARIANTS = 6 };
static int run_routes(susp_ctx *ctx, const study_args *a) {
  static const char *route[ROUTE_VARIANTS] = {"nested", "saddle", "saddle",
                                              "saddle", "saddle", "saddle"};
  static const char *warm[ROUTE_VARIANTS] = {"previous", "previous", "extrapolate",
                                             "lean",     "previous", "lean"};
  static const int order[ROUTE_VARIANTS] = {1, 4, 0, 2, 3, 5}; /* the references first */
  double L[3];
  susp_particles *p = NULL;
  susp_packing_stats ps;
  SUSP_CALL(ctx, study_packing(ctx, a, L, &p, &ps));
  const double box = L[0];
  const int n = p->n, ns = a->steps + 1;
  const size_t per = (size_t)ns * n * 11; /* one variant's V, W [ns][n][3], S [ns][n][5] */
  double *buf = NULL; /* F, T [n][3]; trajectory pos [ns][n][3]; reference, converged, current */
  SUSP_CALL(ctx,
            susp_calloc(ctx, (size_t)n * 6 + (size_t)ns * n * 3 + 3 * per, sizeof(double), &buf));
  double *F = buf, *T = buf + 3 * (size_t)n, *tp = buf + 6 * (size_t)n;
  double *ref = tp + (size_t)ns * n * 3, *conv = ref + per, *cur = conv + per;
  loads(n, 9, F, T);
  study_args b = *a;
  SUSP_CHECK(ctx, b.nopt + 4 <= MAX_OPTS, SUSP_ERR_INPUT, "too many options");
  b.keys[b.nopt++] = "fcm.lubrication_route";
  b.keys[b.nopt++] = "fcm.lubrication_warm_start";
  double dt = 0.0, d[ROUTE_VARIANTS][3] = {{0}}, e[ROUTE_VARIANTS][3] = {{0}};
  char line[ROUTE_VARIANTS][2048] = {{0}};
  for (int o = 0; o < ROUTE_VARIANTS; o++) {
    const int r = order[o], is_ref = r == 1, tight = r == 4;
    if (r == 0 && !a->compare) continue;
    study_args bb = b;
    bb.vals[b.nopt - 2] = route[r];
    bb.vals[b.nopt - 1] = warm[r];
    if (r == 5) { /* lean with the start of section 10 (the default before 2026-12-18 11:00) */
      static const char *k10[6] = {
          "fcm.lubrication_history_nodes",   "fcm.lubrication_history_degree",
          "fcm.lubrication_history_correct", "fcm.lubrication_history_force",
          "fcm.lubrication_check_b",         "fcm.lubrication_check_every"};
      static const char *v10[6] = {"3", "2", "false", "false", "always", "8"};
      SUSP_CHECK(ctx, bb.nopt + 6 <= MAX_OPTS, SUSP_ERR_INPUT, "too many options");
      for (int q = 0; q < 6; q++) {
        bb.keys[bb.nopt] = k10[q];
        bb.vals[bb.nopt++] = v10[q];
      }
    }
    if (tight) {
      bb.keys[bb.nopt] = "fcm.lubrication_tol";
      bb.vals[bb.nopt++] = "1e-10";
      bb.keys[bb.nopt] = "fcm.stresslet_tol";
      bb.vals[bb.nopt++] = "1e-10";
    }
    rig g;
    SUSP_CALL(ctx,
              rig_open(ctx, &bb, box, n, p->radius,
                       SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION, &g));
    if (is_ref) memcpy(tp, p->pos, 3 * (size_t)n * sizeof(double));
    double *out = is_ref ? ref : tight ? conv : cur;
    susp_solver_stats st;
    double sec = 0.0, cold_s = 0.0, step_s = 0.0;
    /* the one-off set-up inside the first solve (twin-multipole numbers, the pair table) */
    const double setup0 =
        timer_seconds(ctx, "fcm.lubrication.twin") + timer_seconds(ctx, "fcm.lubrication.table");
    long n0 = timer_count(ctx, "fcm.solve"), cold_stokes = 0, step_stokes = 0;
    int cold_it = 0, worst = 0;
    long step_it = 0;
    char each[1024] = "";
    for (int k = 0; k < ns; k++) {
      double *pk = tp + (size_t)k * n * 3, *V = out + (size_t)k * n * 11, *W = V + 3 * (size_t)n;
      double *S = W + 3 * (size_t)n;
      if (is_ref && k > 0)
        for (int i = 0; i < 3 * n; i++) {
          pk[i] = pk[i - 3 * n] + dt * ref[(size_t)(k - 1) * n * 11 + i];
          pk[i] -= box * floor(pk[i] / box);
        }
      SUSP_CALL(ctx, solve_at(&g, k * dt, n, pk, p->radius, F, T, V, W, S, &st, &sec));
      const long n1 = timer_count(ctx, "fcm.solve");
      worst |= st.reason != SUSP_SOLVER_CONVERGED;
      if (k == 0) {
        cold_it = st.iterations;
        cold_stokes = n1 - n0;
        cold_s = sec - (timer_seconds(ctx, "fcm.lubrication.twin") +
                        timer_seconds(ctx, "fcm.lubrication.table") - setup0);
      } else {
        step_it += st.iterations;
        step_stokes += n1 - n0;
        step_s += sec;
        const size_t len = strlen(each);
        snprintf(each + len, sizeof each - len, "%s%ld", k > 1 ? ", " : "", n1 - n0);
      }
      n0 = n1;
      if (is_ref && k == 0) {
        double vmax = 0.0;
        for (int i = 0; i < 3 * n; i++)
          vmax = fmax(vmax, fabs(V[i]));
        dt = vmax > 0.0 ? a->move / vmax : 0.0; /* radius 1 */
      }
      const size_t off[3] = {0, 3 * (size_t)n, 6 * (size_t)n}, len[3] = {3, 3, 5};
      for (int q = 0; q < 3; q++) {
        const double *x = out + (size_t)k * n * 11 + off[q];
        const double *xr = ref + (size_t)k * n * 11 + off[q];
        const double *xc = conv + (size_t)k * n * 11 + off[q];
        if (!is_ref) d[r][q] = fmax(d[r][q], max_rel(x, xr, len[q] * (size_t)n));
        if (tight) e[1][q] = fmax(e[1][q], max_rel(xr, x, len[q] * (size_t)n));
        if (!is_ref && !tight) e[r][q] = fmax(e[r][q], max_rel(x, xc, len[q] * (size_t)n));
      }
    }
    const int nst = a->steps > 0 ? a->steps : 1;
    snprintf(line[r], sizeof line[r],
             "{\"case\": \"routes\", \"route\": \"%s\", \"warm_start\": \"%s\", \"tol\": %s, "
             "\"n\": %d, \"phi\": %.4f, \"min_gap\": %.3e, \"cold_gmres\": %d, \"cold_stokes\": "
             "%ld, \"cold_s\": %.3f, \"steps\": %d, \"step_gmres\": %.2f, \"step_stokes\": %.2f, "
             "\"step_s\": %.3f, \"per_step_stokes\": [%s], \"converged\": %s, \"ranks\": %d",
             route[r], r == 5 ? "lean10" : warm[r], tight ? "1e-10" : "\"default\"", n, ps.phi,
             ps.min_gap, cold_it, cold_stokes, cold_s, a->steps, (double)step_it / nst,
             (double)step_stokes / nst, step_s / nst, each, worst ? "false" : "true",
             susp_ctx_size(ctx));
    rig_close(&g);
  }
  for (int o = 0; o < ROUTE_VARIANTS && susp_ctx_rank(ctx) == 0; o++) {
    const int r = order[o];
    if (!line[r][0]) continue;
    printf("%s, \"dV\": %.2e, \"dOmega\": %.2e, \"dS\": %.2e, \"eV\": %.2e, \"eOmega\": %.2e, "
           "\"eS\": %.2e}\n",
           line[r], d[r][0], d[r][1], d[r][2], e[r][0], e[r][1], e[r][2]);
  }
  fflush(stdout);
  susp_free(&buf);
  susp_particles_destroy(&p);
  return SUSP_OK;
}

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  study_args a;
  int rc = parse(argc, argv, &a);
  if (rc) {
    fprintf(stderr,
            "usage: study_lubrication pair|three|chain|shear|packing|routes [name=value ...] "
            "[fcm.key=value ...] (see the file's header)\n");
    MPI_Finalize();
    return 2;
  }
  susp_ctx *ctx = NULL;
  rc = susp_ctx_create(MPI_COMM_WORLD, &ctx);
  if (!rc) {
    susp_ctx_set_log_level(ctx, a.debug ? SUSP_LOG_DEBUG : SUSP_LOG_WARN);
    if (strcmp(a.mode, "pair") == 0)
      rc = run_pair(ctx, &a);
    else if (strcmp(a.mode, "three") == 0)
      rc = run_three(ctx, &a, 0);
    else if (strcmp(a.mode, "chain") == 0)
      rc = run_three(ctx, &a, 1);
    else if (strcmp(a.mode, "shear") == 0)
      rc = run_shear(ctx, &a);
    else if (strcmp(a.mode, "packing") == 0)
      rc = run_packing(ctx, &a);
    else if (strcmp(a.mode, "routes") == 0)
      rc = run_routes(ctx, &a);
    else
      rc = 2;
    if (rc) susp_error_print(ctx);
  }
  susp_ctx_destroy(&ctx);
  MPI_Finalize();
  return rc == 2 ? 2 : rc ? 3 : 0;
}
