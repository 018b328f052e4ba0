/* The scene of the two-sphere shear tests with lubrication (test_lubric_shear.c,
 * test_lubric_batchelor_green.c): a periodic box 12^3, mu = 1, simple shear u_z = y (flow z,
 * gradient y), effects rotation + stresslet + lubrication, two spheres of radii 1 and lambda
 * (positions left to the caller), and the periodic FCM backend set up on it with opts. */
#ifndef SUSP_TEST_LUBRIC_SHEAR_PAIR_H
#define SUSP_TEST_LUBRIC_SHEAR_PAIR_H

#include <stdio.h>
#include <string.h>

#include "fcm.h"
#include "susp_test.h"

static inline const susp_backend_ops *lubric_shear_pair_setup(susp_ctx *ctx,
                                                              const susp_options *opts,
                                                              double lambda, susp_scene *sc,
                                                              void **data) {
  memset(sc, 0, sizeof *sc);
  snprintf(sc->backend, sizeof sc->backend, "fcm");
  const double L[3] = {12.0, 12.0, 12.0};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, L, &sc->domain), 0);
  sc->viscosity = 1.0;
  sc->flow.kind = SUSP_FLOW_LINEAR; /* u_z = y */
  sc->flow.schedule = SUSP_SCHEDULE_STEADY;
  sc->flow.gradient[7] = 1.0;
  sc->effects = SUSP_EFFECT_ROTATION | SUSP_EFFECT_STRESSLET | SUSP_EFFECT_LUBRICATION;
  assert_int_equal(susp_particles_create(ctx, 2, &sc->particles), 0);
  sc->particles->radius[0] = 1.0;
  sc->particles->radius[1] = lambda;
  const susp_backend_ops *ops = fcm_backend_periodic();
  assert_int_equal(ops->setup(ctx, sc, opts, data), 0);
  return ops;
}

#endif
