/* Two equal spheres approaching along their line of centres (docs/gmls_stokes_validation.md):
 * held spheres of radius a at x = -+(a + g a / 2), moving at +-U along x, in the walled box
 * [-L/2, L/2]^3 at spacing h; the force on sphere 0 against the exact two-sphere resistance of
 * fcm/include/resistance.h (Jeffrey & Onishi 1984 twin multipoles, the functions of `susp
 * resistance`): F_0 = -6 pi mu a U (X11A - X12A) at gap xi = g (equal spheres: xi = (r - 2a) / a).
 * The same box with one held sphere gives its Stokes factor (exact 1 unbounded, Stokes 1851), the
 * calibration of the discretisation at that h. */
#ifndef SUSP_GMLS_STOKES_PAIR_H
#define SUSP_GMLS_STOKES_PAIR_H

#include "gmls_stokes_bodies.h"
#include "resistance.h"
#include "susp_test.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Exact X11A - X12A of equal spheres at gap xi (twin multipoles, all terms). */
static inline double tsp_exact(susp_ctx *ctx, double xi) {
  susp_res_twin *twin = NULL;
  susp_res_pair *pair = NULL;
  assert_int_equal(susp_res_twin_create(ctx, 200, &twin), 0);
  assert_int_equal(susp_res_pair_create(ctx, twin, 1.0, &pair), 0);
  susp_res_values v;
  assert_int_equal(susp_res_pair_series(ctx, pair, xi, 0, &v), 0);
  susp_res_pair_destroy(&pair);
  susp_res_twin_destroy(&twin);
  return v.v[SUSP_RES_XA][SUSP_RES_11] - v.v[SUSP_RES_XA][SUSP_RES_12];
}

typedef struct tsp_out {
  double K0, K1; /* -F_0x / (6 pi mu a U), +F_1x / (6 pi mu a U) */
  tsb_result r;
} tsp_out;

/* gap < 0: one sphere at the centre (K1 = K0). enrich, nearest: gmls_stokes_opts.enrich,
 * enrich_nearest; seed: the cloud's jitter seed (0: the default). */
static inline void tsp_run_enriched(susp_ctx *ctx, double a, double gap, double L, double h, int m,
                                    gmls_enrich_mode enrich, int nearest, unsigned long seed,
                                    void *env, tsp_out *o) {
  susp_shape sph;
  assert_int_equal(susp_shape_sphere(ctx, a, &sph), 0);
  tsb_case c;
  tsb_case_init(&c, L, h, m);
  c.iterative = env != NULL;
  c.enrich = enrich;
  c.enrich_nearest = nearest;
  c.seed = seed;
  const double U = 1.0;
  if (gap < 0) {
    tsb_add(&c, &sph, 0.0, 0.0, 0.0, 1);
    c.in[0].v[0] = U;
  } else {
    const double d = a + 0.5 * gap * a;
    tsb_add(&c, &sph, -d, 0.0, 0.0, 1);
    tsb_add(&c, &sph, d, 0.0, 0.0, 1);
    c.in[0].v[0] = U;
    c.in[1].v[0] = -U;
  }
  assert_int_equal(tsb_run(ctx, &c, env, &o->r), 0);
  assert_true(o->r.nonfinite == 0);
  if (env) assert_int_equal(o->r.info.stats.reason, SUSP_SOLVER_CONVERGED);
  const double f0 = 6.0 * M_PI * a * U;
  o->K0 = -o->r.res[0].f[0] / f0;
  o->K1 = gap < 0 ? o->K0 : o->r.res[1].f[0] / f0;
}

/* Without enrichment (the default solver). */
static inline void tsp_run(susp_ctx *ctx, double a, double gap, double L, double h, int m,
                           void *env, tsp_out *o) {
  tsp_run_enriched(ctx, a, gap, L, h, m, GMLS_ENRICH_NONE, 0, 0, env, o);
}

#endif
