/* The mesh / analytic spherical-container comparison of tests/validation/
 * test_gmls_geom_mesh_container.c and tests/slow/test_gmls_geom_mesh_container_long.c: a sphere of
 * radius a = l R at the centre of a fixed container of radius R = 1/2 in the box [-R, R]^3, the
 * container either the analytic sphere (susp_shape_sphere: wall points its Fibonacci points) or
 * the shipped icosphere mesh (cases/meshes/icosphere.stl, 5120 triangles, vertices on the unit
 * sphere; scale R: wall points from susp_shape_mesh's sampling), mu = 1, free under F = 6 pi mu a
 * e_x and T = 8 pi mu a^3 e_z, Stokes enrichment (gmls.enrich = stokes), degree m, h = 1/N, seed 1,
 * direct solve.
 *
 * Reference: K = F / (6 pi mu a U) = (1 - l^5) / (1 - 9/4 l + 5/2 l^3 - 9/4 l^5 + l^6) (Haberman &
 * Sayre 1958; Happel & Brenner 1965 sec. 4-21; tst_container_k_exact), Omega = T (1 - l^3) /
 * (8 pi mu a^3) (the exact rotating concentric-sphere flow). */
#ifndef SUSP_TEST_GMLS_GEOM_CONTAINER_H
#define SUSP_TEST_GMLS_GEOM_CONTAINER_H

#include "gmls_stokes_testing.h"

#include <stdlib.h>

typedef struct tgc_run {
  double ek, ew; /* K_h / K - 1 and Omega_h / Omega - 1 */
  double k, w;   /* K_h, Omega_h */
  int nfluid, nwall;
  double seconds;
} tgc_run;

static inline void tgc_mesh_path(char *path, size_t cap) {
  const char *src = getenv("SUSP_SOURCE_DIR");
  snprintf(path, cap, "%s/cases/meshes/icosphere.stl", src ? src : ".");
}

/* One run: mesh = 1 for the mesh container, 0 for the analytic sphere. */
static inline void tgc_solve(int mesh, double l, int N, int m, tgc_run *out) {
  susp_ctx *ctx = susp_test_ctx();
  const double R = 0.5, a = l * R;
  tst_container sc;
  tst_container_init(ctx, R, a, &sc);
  if (mesh) {
    char path[1024];
    tgc_mesh_path(path, sizeof path);
    assert_int_equal(susp_shape_mesh(ctx, path, R, &sc.cont), 0);
  }
  gmls_stokes_cloud cl;
  gmls_body_input in;
  gmls_body_result res;
  gmls_stokes_info info;
  gmls_stokes *st = tst_container_enriched_solve(ctx, &sc, a, N, m, &cl, &in, &res, &info);
  const double K = tst_container_k_exact(l), wex = 1.0 - l * l * l;
  out->k = 1.0 / res.v[0];
  out->w = res.w[2];
  out->ek = out->k / K - 1.0;
  out->ew = out->w / wex - 1.0;
  out->nfluid = cl.nfluid;
  out->nwall = cl.nwall;
  out->seconds = info.time.total;
  printf("%s container l = %.2f, N = %d, m = %d: K_h = %.6f (exact %.6f, error %+.3e), Omega_z "
         "= %.6f (exact %.6f, error %+.3e); V = (%.3e, %.1e, %.1e); fluid %d, wall %d, surface "
         "%d points; %.2f s\n",
         mesh ? "mesh" : "analytic", l, N, m, out->k, K, out->ek, out->w, wex, out->ew, res.v[0],
         res.v[1], res.v[2], cl.nfluid, cl.nwall, info.nsurface, info.time.total);
  /* the cross-stream velocity: the cloud breaks the symmetry only slightly */
  assert_true(fabs(res.v[1]) < 1e-2 * res.v[0] && fabs(res.v[2]) < 1e-2 * res.v[0]);
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_shape_release(&sc.cont);
  susp_ctx_destroy(&ctx);
}

#endif
