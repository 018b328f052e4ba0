/* The fcm.* options and parameters, read by both FCM backends (fcm/fcm.h). */
#include "fcm.h"

#include <string.h>

static const susp_opt_def fcm_defs[] = {
    {"fcm.grid_spacing", SUSP_OPT_REAL, "0", 0.0, 1e9, NULL, 0,
     "grid spacing h (length units); 0: smallest radius / fcm.points_per_radius"},
    {"fcm.points_per_radius", SUSP_OPT_REAL, "3", 0.5, 64.0, NULL, 0,
     "grid points per smallest radius a/h, used when fcm.grid_spacing = 0"},
    {"fcm.envelope_tol", SUSP_OPT_REAL, "1e-8", 1e-16, 0.1, NULL, 0,
     "Gaussian envelopes are cut where exp(-r^2/(2 sigma^2)) falls below this"},
    {"fcm.stresslet_tol", SUSP_OPT_REAL, "1e-6", 1e-14, 1.0, NULL, 0,
     "stresslet CG stops when each particle's mean strain rate < tol * rate scale"},
    {"fcm.stresslet_max_iterations", SUSP_OPT_INT, "200", 1, 100000, NULL, 0,
     "most CG iterations of the rigidity constraint per mobility solve"},
    {"fcm.stresslet_warm_start", SUSP_OPT_BOOL, "true", 0, 0, NULL, 0,
     "start the stresslet CG from the previous solve's stresslets"},
    {"fcm.fft_planner", SUSP_OPT_CHOICE, "estimate", 0, 0, "estimate|measure", 0,
     "FFTW planning (estimate: the same plans, so bit-identical results, in every run; "
     "measure: plans picked by timing, results may differ by round-off between runs)"},
    {"fcm.max_predicted_error", SUSP_OPT_REAL, "1e-2", 0.0, 1.0, NULL, 0,
     "warn when the predicted relative error of the particle velocities (susp check) is above"},
    {"fcm.chebyshev_points", SUSP_OPT_INT, "0", 0, 32767, NULL, 0,
     "channel: Chebyshev points across; 0: N + 1, N the smallest even with "
     "(H_y/2) sin(pi/N) <= grid spacing"},
    {"fcm.lubrication_cutoff", SUSP_OPT_REAL, "0.8", 1e-3, 3.9, NULL, 0,
     "lubrication: pairs with gap (r - a_i - a_j) / abar below this are corrected (seed xi_c; "
     "at most 4 lambda / (1 + lambda) for size ratio lambda)"},
    {"fcm.lubrication_precond_cutoff", SUSP_OPT_REAL, "0.2", 1e-6, 3.9, NULL, 0,
     "lubrication: only the pairs with gap below this (same measure as fcm.lubrication_cutoff, at "
     "most that cut-off; taken as it when it is smaller and this key is not set) enter the "
     "preconditioner's factored M_self^-1 + R^L; the operator keeps every pair (set it to "
     "fcm.lubrication_cutoff to factor them all)"},
    {"fcm.lubrication_wall_cutoff", SUSP_OPT_REAL, "0.8", 1e-2, 3.0, NULL, 0,
     "lubrication: spheres with wall gap (h - a) / a below this are corrected (channel)"},
    {"fcm.lubrication_tol", SUSP_OPT_REAL, "1e-6", 1e-14, 1.0, NULL, 0,
     "lubrication: GMRES stops at relative residual below this"},
    {"fcm.lubrication_max_iterations", SUSP_OPT_INT, "200", 1, 100000, NULL, 0,
     "lubrication: most GMRES iterations per mobility solve"},
    {"fcm.lubrication_solver", SUSP_OPT_CHOICE, "gmres", 0, 0, "gmres|dense", 0,
     "lubrication: gmres (CHOLMOD-preconditioned, production) or dense (LAPACK, 6n FCM solves: "
     "a reference for small n)"},
    {"fcm.lubrication_route", SUSP_OPT_CHOICE, "saddle", 0, 0, "nested|saddle", 0,
     "lubrication, gmres solver: saddle (one GMRES over velocities and stresslets together, one "
     "Stokes solve per iteration) or nested (GMRES whose every iteration holds a stresslet CG)"},
    {"fcm.lubrication_warm_start", SUSP_OPT_CHOICE, "lean", 0, 0, "previous|extrapolate|lean", 0,
     "lubrication, saddle route: previous (start from the previous solve), extrapolate (from the "
     "last solves extrapolated in time), lean (extrapolate, and the |b| and physical passes only "
     "on periodic check solves)"},
    {"fcm.lubrication_check_b", SUSP_OPT_CHOICE, "moved", 0, 0, "always|moved", 0,
     "lubrication, saddle route, lean: the |b| pass on every check solve (always), or only when "
     "the drive changed or a particle moved by 0.1 radius since |b| was measured (moved)"},
    {"fcm.lubrication_history_correct", SUSP_OPT_BOOL, "true", 0, 0, NULL, 0,
     "lubrication, saddle route, extrapolate and lean: the start's history holds each solve "
     "corrected by one preconditioned step on its final residual (no Stokes solve)"},
    {"fcm.lubrication_history_force", SUSP_OPT_BOOL, "true", 0, 0, NULL, 0,
     "lubrication, saddle route, extrapolate and lean: extrapolate the near-field loads "
     "(M_self^-1 + R^L) u of the history and start from the velocities they give in the new "
     "configuration (no Stokes solve)"},
    {"fcm.lubrication_history_nodes", SUSP_OPT_INT, "3", 1, 6, NULL, 0,
     "lubrication, saddle route, extrapolate and lean: the start is fitted to the last this many "
     "solves (distinct solve times)"},
    {"fcm.lubrication_history_degree", SUSP_OPT_INT, "2", 0, 5, NULL, 0,
     "lubrication, saddle route, extrapolate and lean: degree of the least-squares polynomial in "
     "time fitted to those solves (at least nodes - 1: the interpolating polynomial)"},
    {"fcm.lubrication_check_every", SUSP_OPT_INT, "16", 1, 1000000, NULL, 0,
     "lubrication, saddle route, lean: a check solve (the |b| and physical passes) at least "
     "every this many solves"},
    {"fcm.lubrication_factor_reuse", SUSP_OPT_BOOL, "true", 0, 0, NULL, 0,
     "lubrication: keep the CHOLMOD symbolic analysis of M_self^-1 + R^L while the pair list is "
     "unchanged and redo only the numeric factorisation (the same factor)"},
    {"fcm.lubrication_table_nodes", SUSP_OPT_INT, "400", 16, 100000, NULL, 0,
     "lubrication: nodes of each size ratio's resistance table (uniform in ln xi on [1e-6, 4])"},
    {"fcm.lubrication_series_terms", SUSP_OPT_INT, "200", 12, 600, NULL, 0,
     "lubrication: twin-multipole terms of the exact two-sphere functions (200: 1e-4 or better "
     "over the table, docs/resistance.md; set-up cost grows as terms^4, 2.8-17 s at 200)"},
    {NULL, SUSP_OPT_BOOL, NULL, 0, 0, NULL, 0, NULL}};

static const susp_opt_table fcm_table = {"fcm", fcm_defs};

const susp_opt_table *fcm_option_table(void) {
  return &fcm_table;
}

/* Where each key of fcm_params goes: the table above holds the defaults, once. */
static const susp_opt_target fcm_targets[] = {
    SUSP_OPT_TARGET(fcm_params, "fcm.grid_spacing", grid_spacing),
    SUSP_OPT_TARGET(fcm_params, "fcm.points_per_radius", points_per_radius),
    SUSP_OPT_TARGET(fcm_params, "fcm.envelope_tol", envelope_tol),
    SUSP_OPT_TARGET(fcm_params, "fcm.stresslet_tol", stresslet_tol),
    SUSP_OPT_TARGET(fcm_params, "fcm.stresslet_max_iterations", stresslet_max_iterations),
    SUSP_OPT_TARGET(fcm_params, "fcm.stresslet_warm_start", warm_start),
    /* FFTW_MEASURE (1) or FFTW_ESTIMATE (0: deterministic plans, docs/validation.md) */
    SUSP_OPT_TARGET_IS(fcm_params, "fcm.fft_planner", fft_measure, "measure"),
    SUSP_OPT_TARGET(fcm_params, "fcm.lubrication_cutoff", lub_cutoff),
    SUSP_OPT_TARGET(fcm_params, "fcm.lubrication_precond_cutoff", lub_precond_cutoff),
    SUSP_OPT_TARGET(fcm_params, "fcm.lubrication_wall_cutoff", lub_wall_cutoff),
    SUSP_OPT_TARGET(fcm_params, "fcm.lubrication_tol", lub_tol),
    SUSP_OPT_TARGET(fcm_params, "fcm.lubrication_max_iterations", lub_max_iterations),
    SUSP_OPT_TARGET_IS(fcm_params, "fcm.lubrication_solver", lub_dense, "dense"),
    SUSP_OPT_TARGET_IS(fcm_params, "fcm.lubrication_route", lub_saddle, "saddle"),
    SUSP_OPT_TARGET(fcm_params, "fcm.lubrication_warm_start", lub_warm),
    SUSP_OPT_TARGET_IS(fcm_params, "fcm.lubrication_check_b", lub_check_b, "always"),
    SUSP_OPT_TARGET(fcm_params, "fcm.lubrication_history_correct", lub_hist_correct),
    SUSP_OPT_TARGET(fcm_params, "fcm.lubrication_history_force", lub_hist_force),
    SUSP_OPT_TARGET(fcm_params, "fcm.lubrication_history_nodes", lub_hist_nodes),
    SUSP_OPT_TARGET(fcm_params, "fcm.lubrication_history_degree", lub_hist_degree),
    SUSP_OPT_TARGET(fcm_params, "fcm.lubrication_check_every", lub_check_every),
    SUSP_OPT_TARGET(fcm_params, "fcm.lubrication_factor_reuse", lub_factor_reuse),
    SUSP_OPT_TARGET(fcm_params, "fcm.lubrication_table_nodes", lub_table_nodes),
    SUSP_OPT_TARGET(fcm_params, "fcm.lubrication_series_terms", lub_series_terms)};
enum { FCM_NTARGETS = sizeof fcm_targets / sizeof fcm_targets[0] };

int fcm_option_targets(const susp_opt_target **targets) {
  *targets = fcm_targets;
  return FCM_NTARGETS;
}

void fcm_params_default(fcm_params *p) {
  /* a table whose defaults do not fill the struct is a bug that tests/unit/
   * test_options_defaults.c reports; the zeroed struct then fails the resolution guard */
  if (susp_opt_defaults_fill(NULL, &fcm_table, fcm_targets, FCM_NTARGETS, p))
    memset(p, 0, sizeof *p);
}

int fcm_params_from_options(susp_ctx *ctx, const susp_options *opts, fcm_params *p) {
  fcm_params_default(p);
  SUSP_CALL(ctx, susp_options_fill(opts, fcm_targets, FCM_NTARGETS, p));
  return SUSP_OK;
}

int fcm_params_check_lubrication(const susp_options *opts, const fcm_params *p) {
  /* range (0, lubrication_cutoff]: a set value above the cut-off would name pairs the operator
     does not have; the default (0.2) yields to a smaller cut-off */
  if (susp_options_is_set(opts, "fcm.lubrication_precond_cutoff") &&
      p->lub_precond_cutoff > p->lub_cutoff)
    return susp_options_error(opts, "fcm.lubrication_precond_cutoff",
                              "%g exceeds fcm.lubrication_cutoff = %g (the pairs factored in the "
                              "preconditioner are a subset of the corrected ones)",
                              p->lub_precond_cutoff, p->lub_cutoff);
  return SUSP_OK;
}

double fcm_params_lub_precond_cutoff(const fcm_params *p) {
  return p->lub_precond_cutoff < p->lub_cutoff ? p->lub_precond_cutoff : p->lub_cutoff;
}
