/* FCM resolution guard (fcm.h, "resolution"): grid, memory, cost and predicted error of the
 * particle velocities for a case's settings, from error models fitted to measured tables
 * (compiled in: an installed binary has no docs/). Sources of every table below:
 *   [P]  docs/accuracy_cost_fcm_periodic.md (N = 512, phi = 0.2, rotation + stresslet, errors
 *        against a/h = 6; relative 2-norms);
 *   [S]  docs/validation.md, "Resolution guard": one sphere in a periodic box of side 10a, worst of
 *        4 positions, against a/h = 6 (re-measured for this guard: the thin end of [P]);
 *   [C]  docs/accuracy_cost_fcm_channel.md (41 spheres in a 12a Couette channel; max error
 *        relative to the largest value).
 * Each model is piecewise linear in log10(error) over the measured points (in a/h, or in
 * log10(tol)), extended past the last points along the end segments and capped at 1 (100 %).
 * The terms add: error = grid + Chebyshev + envelope + stresslet CG. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "channel.h"
#include "fcm.h"
#include "kernels_impl.h"
#include "lubrication.h"
#include "neighbor.h"
#include "particles.h"

typedef struct res_point {
  double x, err;
} res_point;

/* ---- measured tables -------------------------------------------------------------------- */

/* Periodic, V against a/h after the grid is rounded up: [S] below 1.6, [P] (grid-limited
 * entries, tightest tolerances) from 1.63; a/h = 3 is the floor [P] resolves (stresslet_tol
 * 1e-6), kept beyond (an upper bound). */
static const res_point P_GRID_V[] = {{0.6, 3.5},     {0.8, 0.62},   {1.0, 0.11},   {1.4, 2.3e-3},
                                     {1.63, 3.9e-4}, {2.0, 5.1e-6}, {2.5, 1.7e-7}, {3.0, 4.2e-9}};
/* Periodic, Omega against a/h [P] (the dipole envelope is narrower: larger errors). */
static const res_point P_GRID_W[] = {{1.63, 2.7e-2}, {2.0, 4.0e-4}, {2.5, 1.2e-5}, {3.0, 4.1e-8}};
/* Periodic, envelope_tol (x = log10 tol) at a/h = 3 [P]: V and Omega. */
static const res_point P_ENV_V[] = {{-6, 2.3e-8}, {-4, 2.7e-6}};
static const res_point P_ENV_W[] = {{-6, 1.9e-7}, {-4, 1.7e-5}};
/* stresslet_tol (x = log10 tol) at a/h = 3, envelope_tol 1e-8 [P]: V and Omega. */
static const res_point STR_V[] = {{-6, 4.3e-9}, {-4, 6.9e-7}, {-2, 4.0e-5}};
static const res_point STR_W[] = {{-6, 4.1e-8}, {-4, 6.3e-6}, {-2, 3.1e-4}};
/* Channel, a/h in x, z with N_y by the default rule [C]: V, and S (the angular proxy). */
static const res_point C_GRID_V[] = {
    {2, 1.01e-3}, {2.5, 7.3e-6}, {3, 7.26e-8}, {4, 1.26e-9}, {5, 4.41e-12}};
static const res_point C_GRID_S[] = {
    {2, 2.01e-3}, {2.5, 2.16e-5}, {3, 1.81e-7}, {4, 2.93e-9}, {5, 1.40e-11}};
/* Channel, Chebyshev points [C] at H = 12a, a/h = 6, in the variable a / h_y with
 * h_y = pi H / (2 N) the node spacing at the centre (N = N_y - 1 = 24, 32, ..., 80). */
static const res_point C_CHEB_V[] = {{1.273, 8.19e-2}, {1.698, 7.42e-3}, {2.122, 1.61e-4},
                                     {2.546, 4.42e-6}, {3.395, 2.29e-8}, {4.244, 3.42e-10}};
static const res_point C_CHEB_S[] = {{1.273, 9.91e-2}, {1.698, 1.02e-2}, {2.122, 5.08e-4},
                                     {2.546, 1.08e-5}, {3.395, 3.61e-8}, {4.244, 1.14e-9}};
/* Channel, envelope_tol (x = log10 tol) at a/h = 3 [C]: V and S. */
static const res_point C_ENV_V[] = {
    {-12, 4.62e-12}, {-10, 4.82e-10}, {-8, 2.77e-8}, {-6, 4.32e-6}, {-4, 2.62e-4}};
static const res_point C_ENV_S[] = {
    {-12, 1.31e-11}, {-10, 1.02e-9}, {-8, 8.84e-8}, {-6, 7.49e-6}, {-4, 6.32e-4}};

#define NPTS(t) ((int)(sizeof(t) / sizeof((t)[0])))

/* log10(err) linear between the points, along the end segments outside; clamp_hi: constant
 * past the last point instead (a floor the table does not resolve). Capped at 1. */
static double res_model(const res_point *t, int n, double x, int clamp_hi) {
  if (n == 1) return fmin(1.0, t[0].err);
  if (clamp_hi && x >= t[n - 1].x) return t[n - 1].err;
  int k = 0;
  while (k < n - 2 && x > t[k + 1].x)
    k++;
  const double f = (x - t[k].x) / (t[k + 1].x - t[k].x);
  const double le = log10(t[k].err) + f * (log10(t[k + 1].err) - log10(t[k].err));
  return fmin(1.0, pow(10.0, le));
}

/* ---- grid (the solvers' rules) ----------------------------------------------------------- */

/* ---- cost ---------------------------------------------------------------------------------
 * CPU seconds on one core (docs/cross_validation.md, "FCM cost model"; wall time on a shared
 * machine is this times about max(1, (load + 1) / cores)). Constants measured 2026-12-18 on the
 * 2-core development machine at loads of 9-14 (other sessions' builds): each run's phase timers
 * (wall) times its CPU / wall ratio (getrusage), on cases/default.ini (60^3 and 40^3 grids,
 * force only), crossval_verify8.ini (18^3, 36^3; stresslets) and crossval_dense_box.ini (30^3,
 * 20^3; stresslets, lubrication):
 *   one Stokes solve (spread, FFT pair, projection, interpolation):
 *     COST_GRID s per grid point (FFTs and projection: 4.6e-8 .. 9.5e-8 over 8 runs, median
 *     5.2e-8; in a channel 1.7e-7: cases/fcm_channel_couette_sphere.ini, 48 x 59 x 48) plus
 *     COST_SUPPORT s per support point of a particle (spread and interpolation together:
 *     3.2e-9 .. 5.8e-9 where the particles matter); a support is the product over the axes of
 *     min(n_d, ceil(2 r_c / h_d) + 1) points (fcm_envelope.c), r_c = sigma sqrt(2 ln(1/tol))
 *     with sigma_M for passes that carry forces, sigma_D for the dipole-only CG passes;
 *   Stokes solves per mobility solve: 1 (no stresslets); stresslets: one full pass, the CG
 *     iterations (dipole-only), and a last full pass when the CG iterated; lubrication
 *     (saddle route): 2 + GMRES iterations cold, 3 + GMRES iterations warm-started with
 *     fcm.lubrication_warm_start = previous, 1 + 1 / fcm.lubrication_check_every + GMRES with
 *     lean (the default since 2026-12-18: r0 and GMRES, the physical pass on 1 solve in 16, the
 *     |b| pass there too with fcm.lubrication_check_b = always: 1 + 2 / every; GMRES x
 *     COST_LUB_LEAN_GMRES from the extrapolated start; the dense box over 8 steps: measured
 *     9.22 / 5.67 / 4.78 Stokes solves per step previous / lean of section 10 / lean of
 *     section 11, modelled 9.69 / 5.62 (at 0.5) / 5.03);
 *   CG iterations: cold log10(1/tol) (1 + 2.2 sqrt(phi)) (measured at tol 1e-4 / 1e-6 / 1e-8:
 *     verify8, phi 0.019: 5 / 8 / 11; the default case with stresslets, phi 0.1: 6 / 10 / 13;
 *     the dense box without lubrication, phi 0.4: 8 / 13 / 18; [P], phi 0.2: 4 / 7 / 11 at
 *     1e-2 / 1e-4 / 1e-6), one sphere 1 (the channel sphere); warm-started (every later solve
 *     of a run) 1.25 (log10(1/tol) - 3.8), at least 0, one sphere 0 (per warm solve, at 1e-4 /
 *     1e-6 / 1e-8: verify8 0.4 / 2.75 / 5.4; the default case - / 2.3 / 4.9; the dense box
 *     - / 0.8 / 4.9; the channel sphere 0 at 1e-6);
 *   lubrication GMRES iterations (the dense box, phi = 0.4, nearest gaps 0.1 a): cold
 *     3 + 2.5 log10(1/tol), warm-started 1.3 (log10(1/tol) - 4), at least 0 (measured: 18 cold
 *     and 2.6 warm at tol 1e-6; 13 over a cold and 14 warm solves at 1e-4); per solve
 *     COST_LUB_PARTICLE s per particle for the pair assembly and the factorisation (0.5 s over
 *     25 solves of 95 spheres: assembly 0.21 ms and the rest of fcm.lubrication.solve
 *     0.05 ms per sphere and solve); once per run the twin-multipole functions: COST_TWIN s at
 *     fcm.lubrication_series_terms = 200 (5.5 / 5.9 / 6.8 s in three runs), 0.165 s at 100,
 *     so a power law of exponent 5.2 through the two; counted when a pair starts within the
 *     cut-off (else the solves are plain FCM ones); in a channel the wall functions,
 *     COST_WALL_TABLE s per distinct radius (cases/ch2_shear_collision.ini: 2.03 s);
 *   mobility solves: 3 per step for the first two (RK3 start), then 1 (AB3), plus the closing
 *     evaluation, over time.steps + 1 timed steps (cmd_run.c). */
#define COST_GRID 5.2e-8
#define COST_GRID_CHANNEL 1.7e-7
#define COST_SUPPORT 4.5e-9
#define COST_LUB_PARTICLE 2.6e-4
/* The lean warm start's warm GMRES count against the previous-solve start's: 29 against 45
 * GMRES iterations over 13 solves of 8 steps of the dense box (tests/cli/cases/
 * crossval_dense_box.ini, lubrication tolerance 1e-6; 18-20 of them the cold solve's), i.e.
 * 0.33-0.44 per warm solve with the start of docs/accuracy_cost_fcm_lubrication.md section 11
 * (the residual-corrected history extrapolated in near-field loads; 35 with section 10's start,
 * for which 0.5 was kept); sections 10-11 measured less on 100 spheres and the channel: the
 * dense box's 0.4 is kept, the cautious one. */
#define COST_LUB_LEAN_GMRES 0.4
#define COST_TWIN 6.0
#define COST_TWIN_EXP 5.2
#define COST_WALL_TABLE 2.0

/* Support points of one particle of radius a (what: FCM_MONO or FCM_DIP), grid spacing h on
 * an n[0] x n[1] x n[2] grid (the envelope rule of fcm_envelope.c; folded at the box size). */
static double res_support(const fcm_params *p, const long n[3], const double hd[3], double a,
                          int mono) {
  const double sigma = mono ? fcm_sigma_monopole(a) : fcm_sigma_dipole(a);
  const double rc = sigma * sqrt(2.0 * log(1.0 / p->envelope_tol));
  double pts = 1.0;
  for (int d = 0; d < 3; d++)
    pts *= fmin((double)n[d], ceil(2.0 * rc / hd[d]) + 1.0);
  return pts;
}

/* Whether some pair starts within the lubrication cut-off (the lubrication's own test,
 * fcm_lub_update: |r| < ext_i + ext_j, ext = (1 + xi_c / 2) a). Without one the solves are the
 * plain FCM ones and the twin functions are not built (they are built on the first close pair;
 * pairs that close in later are not foreseen). */
static int res_lub_active(susp_ctx *ctx, const fcm_params *p, const susp_scene *scene,
                          int *active) {
  const susp_particles *pt = scene->particles;
  *active = 0;
  if (!pt || pt->n < 2) return SUSP_OK;
  double *ext = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)pt->n, sizeof(double), &ext));
  for (int i = 0; i < pt->n; i++)
    ext[i] = (1.0 + 0.5 * p->lub_cutoff) * pt->radius[i];
  susp_neighbor *nb = NULL;
  susp_pair_list pl = {0};
  int rc = susp_neighbor_create(ctx, &scene->domain, 0.0, &nb);
  if (!rc) rc = susp_neighbor_update(nb, pt->n, pt->pos, ext, NULL);
  if (!rc) rc = susp_neighbor_pairs(nb, &pl);
  for (long k = 0; !rc && k < pl.npairs && !*active; k++)
    *active = pl.dist[k] < ext[pl.i[k]] + ext[pl.j[k]];
  susp_neighbor_destroy(&nb);
  susp_free(&ext);
  return rc;
}

static int res_cost(susp_ctx *ctx, const fcm_params *p, const susp_scene *scene, double h,
                    fcm_resolution *r) {
  const int str = (scene->effects & SUSP_EFFECT_STRESSLET) != 0;
  int lub = 0;
  if (scene->effects & SUSP_EFFECT_LUBRICATION) SUSP_CALL(ctx, res_lub_active(ctx, p, scene, &lub));
  const susp_particles *pt = scene->particles;
  double hd[3];
  for (int d = 0; d < 3; d++)
    hd[d] = r->channel && d == 1 ? h : scene->domain.length[d] / (double)r->n[d];
  double sup_m = 0.0, sup_d = 0.0, vol = 0.0; /* support points of all particles */
  for (int i = 0; i < r->particles; i++) {
    vol += 4.0 / 3.0 * M_PI * pow(pt->radius[i], 3.0);
    sup_m += res_support(p, r->n, hd, pt->radius[i], 1);
    sup_d += res_support(p, r->n, hd, pt->radius[i], 0);
  }
  const double *L = scene->domain.length, phi = vol / (L[0] * L[1] * L[2]);
  const double grid = (r->channel ? COST_GRID_CHANNEL : COST_GRID) * r->points;
  const double full = grid + COST_SUPPORT * sup_m, dip = grid + COST_SUPPORT * sup_d;
  const double lstr = -log10(p->stresslet_tol);
  double cold, warm; /* seconds of the first and of a later mobility solve */
  if (r->channel && (scene->effects & SUSP_EFFECT_LUBRICATION)) {
    /* the wall functions, once per distinct radius at set-up (fcm_lub_setup_walls) */
    enum { RES_MAX_RADII = 64 }; /* the lubrication refuses far fewer distinct radii */
    double radii[RES_MAX_RADII];
    int distinct = 0;
    for (int i = 0; i < r->particles && distinct < RES_MAX_RADII; i++) {
      int seen = 0;
      for (int j = 0; j < distinct && !seen; j++)
        seen = fabs(radii[j] - pt->radius[i]) <= 1e-12 * pt->radius[i];
      if (!seen) radii[distinct++] = pt->radius[i];
    }
    r->setup_seconds += COST_WALL_TABLE * (double)distinct;
  }
  if (lub) {
    const double llub = fmax(0.0, -log10(p->lub_tol));
    const double gc = 3.0 + 2.5 * llub, gw = fmax(0.0, 1.3 * (llub - 4.0));
    const double per = COST_LUB_PARTICLE * (double)r->particles;
    /* fcm.lubrication_warm_start = lean (saddle route): the extrapolated start halves the warm
     * GMRES count and a warm solve is r0 + GMRES, the |b| and physical passes only on the check
     * solves (1 in fcm.lubrication_check_every; the |b| pass there only with check_b = always):
     * lean_fixed passes instead of 3 */
    const int lean = p->lub_saddle && p->lub_warm == FCM_LUB_WARM_LEAN;
    const double gwl = lean ? COST_LUB_LEAN_GMRES * gw : gw;
    const double every = p->lub_check_every > 0 ? (double)p->lub_check_every : 1.0;
    const double fixed = lean ? 1.0 + (p->lub_check_b ? 2.0 : 1.0) / every : 3.0;
    r->lub_iterations = gwl;
    r->lub_iterations_cold = gc;
    r->lub_warm_fixed_passes = fixed;
    cold = (2.0 + gc) * full + per;
    warm = (fixed + gwl) * full + per;
    r->setup_seconds += COST_TWIN * pow((double)p->lub_series_terms / 200.0, COST_TWIN_EXP);
  } else if (str) {
    /* one sphere: the block preconditioner is its exact self-mobility up to images and walls */
    const double cc = r->particles > 1 ? fmax(0.0, lstr) * (1.0 + 2.2 * sqrt(phi)) : 1.0;
    const double cw = !p->warm_start ? cc : r->particles > 1 ? fmax(0.0, 1.25 * (lstr - 3.8)) : 0.0;
    r->cg_iterations_cold = cc;
    r->cg_iterations = cw;
    cold = (1.0 + fmin(1.0, cc)) * full + cc * dip;
    warm = (1.0 + fmin(1.0, cw)) * full + cw * dip;
  } else {
    cold = warm = full;
  }
  const double passes_cold = lub   ? 2.0 + r->lub_iterations_cold
                             : str ? 1.0 + fmin(1.0, r->cg_iterations_cold) + r->cg_iterations_cold
                                   : 1.0;
  const double passes_warm = lub   ? r->lub_warm_fixed_passes + r->lub_iterations
                             : str ? 1.0 + fmin(1.0, r->cg_iterations) + r->cg_iterations
                                   : 1.0;
  /* mobility solves of the run: 3 per RK3 step (the first two), 1 per AB3 step, 1 closing */
  const double steps = scene->time.steps > 0 ? (double)scene->time.steps : 0.0;
  const double mob = 3.0 * fmin(steps, 2.0) + fmax(steps - 2.0, 0.0) + 1.0, timed = steps + 1.0;
  r->mobility_per_step = mob / timed;
  r->solves_per_step = (passes_cold + (mob - 1.0) * passes_warm) / timed;
  r->seconds_per_step = (r->setup_seconds + cold + (mob - 1.0) * warm) / timed;
  return SUSP_OK;
}

/* ---- the estimate ---------------------------------------------------------------------------- */

int fcm_resolution_estimate(susp_ctx *ctx, const fcm_params *p, const susp_scene *scene, int cheb,
                            fcm_resolution *r) {
  memset(r, 0, sizeof *r);
  const susp_domain *dom = &scene->domain;
  const double a = susp_particles_min_radius(scene->particles, 1.0);
  const double h = p->grid_spacing > 0.0 ? p->grid_spacing : a / p->points_per_radius;
  SUSP_CHECK(ctx, h > 0.0 && isfinite(h), SUSP_ERR_INPUT, "FCM grid spacing %g", h);
  r->channel = dom->kind == SUSP_DOMAIN_CHANNEL;
  r->particles = scene->particles ? scene->particles->n : 0;
  double hmax = 0.0;
  for (int d = 0; d < 3; d++) {
    if (r->channel && d == 1) continue;
    const double target = ceil(dom->length[d] / h - 1e-9);
    /* beyond 2^31 points per axis nothing is meaningful; the memory guard refuses far earlier */
    r->n[d] = target < 2e9 ? fcm_fft_good_size((int)target) : (long)target; /* the solvers' rule */
    hmax = fmax(hmax, dom->length[d] / (double)r->n[d]);
  }
  r->a_over_h = a / hmax;
  const int rot = (scene->effects & SUSP_EFFECT_ROTATION) != 0;
  const int str = (scene->effects & SUSP_EFFECT_STRESSLET) != 0;
  const double ltol = log10(p->envelope_tol), lstr = log10(p->stresslet_tol);
  if (r->channel) {
    const double H = dom->length[1];
    r->cheb_default = fcm_chan_default_points(H, h);
    r->n[1] = cheb > 0 ? cheb : r->cheb_default;
    r->a_over_hy = a * 2.0 * (double)(r->n[1] - 1) / (M_PI * H);
    r->err_grid[0] = res_model(C_GRID_V, NPTS(C_GRID_V), r->a_over_h, 0);
    r->err_grid[1] = res_model(C_GRID_S, NPTS(C_GRID_S), r->a_over_h, 0);
    r->err_cheb[0] = res_model(C_CHEB_V, NPTS(C_CHEB_V), r->a_over_hy, 0);
    r->err_cheb[1] = res_model(C_CHEB_S, NPTS(C_CHEB_S), r->a_over_hy, 0);
    r->err_env[0] = res_model(C_ENV_V, NPTS(C_ENV_V), ltol, 0);
    r->err_env[1] = res_model(C_ENV_S, NPTS(C_ENV_S), ltol, 0);
  } else {
    r->err_grid[0] = res_model(P_GRID_V, NPTS(P_GRID_V), r->a_over_h, 1);
    r->err_grid[1] = res_model(P_GRID_W, NPTS(P_GRID_W), r->a_over_h, 1);
    r->err_env[0] = res_model(P_ENV_V, NPTS(P_ENV_V), ltol, 0);
    r->err_env[1] = res_model(P_ENV_W, NPTS(P_ENV_W), ltol, 0);
  }
  if (str) {
    r->err_str[0] = res_model(STR_V, NPTS(STR_V), lstr, 0);
    r->err_str[1] = res_model(STR_W, NPTS(STR_W), lstr, 0);
  }
  for (int c = 0; c < 2; c++)
    r->err[c] = fmin(1.0, r->err_grid[c] + r->err_cheb[c] + r->err_env[c] + r->err_str[c]);
  r->predicted = rot ? fmax(r->err[0], r->err[1]) : r->err[0];
  /* memory [P] "Memory" and a measurement of the channel (docs/validation.md): bytes per grid
   * point (all ranks together), per particle and rank, and a fixed part per rank */
  int ranks = susp_ctx_size(ctx);
  r->points = (double)r->n[0] * (double)r->n[1] * (double)r->n[2];
  r->memory = (r->channel ? 32.0 : 24.5) * r->points +
              ranks * (4.3e3 * (double)r->particles + 30.0 * 1048576.0);
  SUSP_CALL(ctx, res_cost(ctx, p, scene, h, r));
  return SUSP_OK;
}

/* ---- the guard --------------------------------------------------------------------------- */

/* The option that set the grid spacing (for the error's file:line). */
static const char *res_spacing_key(const fcm_params *p) {
  return p->grid_spacing > 0.0 ? "fcm.grid_spacing" : "fcm.points_per_radius";
}

/* Collective: every rank compares its node's need with its node's MemAvailable. */
static int res_memory_check(susp_ctx *ctx, const susp_options *opts, const fcm_params *p,
                            fcm_resolution *r) {
  MPI_Comm node = MPI_COMM_NULL;
  int local = 1, ranks = susp_ctx_size(ctx);
  if (MPI_Comm_split_type(susp_ctx_comm(ctx), MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node) ==
      MPI_SUCCESS) {
    MPI_Comm_size(node, &local);
    MPI_Comm_free(&node);
  }
  r->available = susp_mem_available();
  const double need = r->memory * (double)local / (double)ranks;
  double over = r->available > 0.0 && need > r->available ? need / r->available : 0.0, most = 0.0;
  SUSP_CALL_MPI(ctx, MPI_Allreduce(&over, &most, 1, MPI_DOUBLE, MPI_MAX, susp_ctx_comm(ctx)));
  if (most > 0.0) {
    const char *key =
        r->channel && r->n[1] > r->cheb_default ? "fcm.chebyshev_points" : res_spacing_key(p);
    return susp_options_error(opts, key,
                              "the FCM grid %ld x %ld x %ld needs about %.3g GiB, %.3g times the "
                              "memory available on a node (%.3g GiB, MemAvailable)",
                              r->n[0], r->n[1], r->n[2], r->memory / 1073741824.0, most,
                              r->available / 1073741824.0);
  }
  return SUSP_OK;
}

int fcm_resolution_check(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts, int warn,
                         fcm_resolution *r) {
  fcm_params p;
  SUSP_CALL(ctx, fcm_params_from_options(ctx, opts, &p));
  const long cheb = susp_options_get_int(opts, "fcm.chebyshev_points");
  SUSP_CALL(ctx, fcm_resolution_estimate(ctx, &p, scene, (int)cheb, r));
  if (r->a_over_h < FCM_MIN_POINTS_PER_RADIUS)
    return susp_options_error(opts, res_spacing_key(&p),
                              "the FCM grid has %.3g points per radius (smallest radius / grid "
                              "spacing) after rounding to %ld x %ld x %ld: below %.2g the "
                              "velocities are meaningless (predicted error %.3g)",
                              r->a_over_h, r->n[0], r->n[1], r->n[2], FCM_MIN_POINTS_PER_RADIUS,
                              r->predicted);
  if (r->channel && r->n[1] > 4 * r->cheb_default + 1)
    return susp_options_error(opts, "fcm.chebyshev_points",
                              "%ld Chebyshev points: more than 4 times the %d the default rule "
                              "gives for this grid (the error converges spectrally: nothing is "
                              "gained, while set-up and memory grow); give at most %d, or 0",
                              r->n[1], r->cheb_default, 4 * r->cheb_default + 1);
  if (r->channel && r->a_over_hy < FCM_MIN_POINTS_PER_RADIUS)
    return susp_options_error(opts, "fcm.chebyshev_points",
                              "%ld Chebyshev points give %.3g points per radius at the channel "
                              "centre: below %.2g the velocities are meaningless (the default "
                              "rule gives %d)",
                              r->n[1], r->a_over_hy, FCM_MIN_POINTS_PER_RADIUS, r->cheb_default);
  SUSP_CALL(ctx, res_memory_check(ctx, opts, &p, r));
  const double limit = susp_options_get_real(opts, "fcm.max_predicted_error");
  if (warn && r->predicted > limit)
    susp_log_warn(ctx,
                  "FCM predicted relative error of the particle velocities %.3g is "
                  "above fcm.max_predicted_error = %g (%.3g points per radius%s); refine "
                  "fcm.points_per_radius (or the tolerances) for trustworthy velocities",
                  r->predicted, limit, r->a_over_h, r->channel ? " in x, z" : "");
  return SUSP_OK;
}

void fcm_resolution_print(const fcm_resolution *r, FILE *f) {
  if (r->channel)
    fprintf(f,
            "fcm grid   %ld x %ld x %ld (N_x x Chebyshev points N_y x N_z; default rule N_y = "
            "%d), %.3g points per radius in x, z, %.3g at the channel centre\n",
            r->n[0], r->n[1], r->n[2], r->cheb_default, r->a_over_h, r->a_over_hy);
  else
    fprintf(f, "fcm grid   %ld x %ld x %ld = %.4g points, %.3g points per radius\n", r->n[0],
            r->n[1], r->n[2], r->points, r->a_over_h);
  fprintf(f, "fcm memory about %.3g MiB (all ranks; available on this node: %.3g MiB)\n",
          r->memory / 1048576.0, r->available / 1048576.0);
  fprintf(f,
          "fcm error  predicted relative error of the particle velocities %.2g (V %.2g, "
          "Omega %.2g; terms V: grid %.2g, Chebyshev %.2g, envelope %.2g, stresslet CG %.2g)\n",
          r->predicted, r->err[0], r->err[1], r->err_grid[0], r->err_cheb[0], r->err_env[0],
          r->err_str[0]);
  fprintf(f,
          "fcm cost   about %.3g s per step, CPU seconds on one core (%.3g mobility and %.3g "
          "Stokes solves per step over the case's steps%s; docs/cross_validation.md \"FCM cost "
          "model\")\n",
          r->seconds_per_step, r->mobility_per_step, r->solves_per_step,
          r->setup_seconds > 0.0 ? ", with the one-time lubrication tables" : "");
}
