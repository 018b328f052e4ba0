/* Test helpers for the FCM channel backend (fcm/include/channel.h, fcm/channel/channel_backend.c):
 * a channel scene built directly (no case file) with pseudo-random non-overlapping spheres, Couette
 * flow, and the fcm option table. Include after susp_test.h. */
#ifndef SUSP_CHANNEL_BACKEND_TESTING_H
#define SUSP_CHANNEL_BACKEND_TESTING_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "channel.h"

static inline double cbt_rand(uint64_t *s) { /* splitmix64 (Steele, Lea & Flood 2014), [0,1) */
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53;
}

static inline susp_options *cbt_options(susp_ctx *ctx) {
  const susp_opt_table *tables[1] = {fcm_option_table()};
  susp_options *opts = NULL;
  if (susp_options_create(ctx, tables, 1, &opts)) fail_msg("options");
  if (susp_options_set(opts, "fcm.fft_planner", "estimate", NULL, 0)) fail_msg("planner");
  return opts;
}

/* Channel L[3], viscosity 1, Couette shear rate gamma (0: no flow), n unit spheres at random
 * with centres at least `wall` from the walls and 2.05 apart (same on every rank). */
static inline void cbt_scene(susp_ctx *ctx, susp_scene *sc, const double L[3], double gamma, int n,
                             double wall, uint64_t seed) {
  memset(sc, 0, sizeof *sc);
  snprintf(sc->backend, sizeof sc->backend, "fcm");
  if (susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, L, &sc->domain)) fail_msg("domain");
  sc->viscosity = 1.0;
  sc->flow.kind = gamma != 0.0 ? SUSP_FLOW_COUETTE : SUSP_FLOW_NONE;
  sc->flow.viscosity = 1.0;
  sc->flow.shear_rate = gamma;
  sc->flow.schedule = SUSP_SCHEDULE_STEADY;
  if (susp_particles_create(ctx, n, &sc->particles)) fail_msg("particles");
  double *x = sc->particles->pos;
  for (int i = 0; i < n; i++) {
    sc->particles->radius[i] = 1.0;
    for (int tries = 0;; tries++) {
      if (tries > 100000) fail_msg("cannot place sphere %d", i);
      x[3 * i] = L[0] * cbt_rand(&seed);
      x[3 * i + 1] = wall + (L[1] - 2.0 * wall) * cbt_rand(&seed);
      x[3 * i + 2] = L[2] * cbt_rand(&seed);
      int ok = 1;
      for (int j = 0; j < i && ok; j++) {
        double r2 = 0.0;
        for (int d = 0; d < 3; d++) {
          double dd = x[3 * i + d] - x[3 * j + d];
          if (d != 1) dd -= L[d] * round(dd / L[d]);
          r2 += dd * dd;
        }
        ok = r2 > 2.05 * 2.05;
      }
      if (ok) break;
    }
  }
}

#endif
