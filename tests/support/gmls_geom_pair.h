/* Two equal spheres settling under equal forces, GMLS Stokes (issue 13; the tests
 * tests/validation/test_gmls_geom_two_spheres.c and tests/slow/test_gmls_geom_two_spheres_long.c,
 * docs/accuracy_cost_gmls_geometry.md, "Two spheres settling").
 *
 * Scene: the walled box [-L/2, L/2]^3 (no-slip on every face, fluid at rest), free spheres of
 * radius a at x = -+d, d = a + g a / 2 (centre distance r = (2 + g) a), each under the force
 * F = 6 pi mu a U0 along e_x (along the line of centres) or e_y (side by side), no torque,
 * mu = U0 = 1. One sphere alone at x = +d in the same box (nb = 1) gives the box's reflections
 * (its own, and of its flow at x = -d: tgp_out.refl).
 *
 * Symmetric placement: sphere 1's body frame is sphere 0's turned by pi about z, so that the
 * rotation by pi about the z axis (x, y, z) -> (-x, -y, z), which maps the box onto itself and
 * sphere 0 onto sphere 1, maps the surface point sets onto each other too (the Fibonacci points
 * of common/shape.c have no such symmetry of their own), and the lattice jitter is drawn
 * symmetric under it (gmls_cloud_opts.symmetric), so the whole cloud is invariant; the scene then
 * gives the two spheres the same speed by linearity (the rotation reverses both forces).
 *
 * Reference: the exact unbounded two-sphere resistance (Jeffrey & Onishi 1984 twin multipoles,
 * fcm/include/resistance.h: the scalar functions of `susp resistance`, assembled into the grand
 * resistance by susp_res_matrix, Kim & Karrila 1991 tensor forms) restricted to U and Omega and
 * solved for the free, torque-free pair: the translation-rotation coupling Y^B is kept (side by
 * side, the torque-free spheres turn). Along the line this is Stimson & Jeffery (1926); side by
 * side Goldman, Cox & Brenner (1966). */
#ifndef SUSP_GMLS_GEOM_PAIR_H
#define SUSP_GMLS_GEOM_PAIR_H

#include <lapacke.h>
#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gmls_stokes.h"
#include "gmls_stokes_bodies.h"
#include "resistance.h"
#include "susp_test.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* The twin-multipole numbers for tgp_exact (the caller destroys them): K = kmax terms (K = 100:
 * at the smallest gap here, 0.5 a, the functions agree with K = 200 to 1e-9, checked by
 * validation.test_gmls_geom_two_spheres; 0.3 s instead of 2.8 s). */
static inline susp_res_twin *tgp_twin(susp_ctx *ctx, int kmax) {
  susp_res_twin *twin = NULL;
  assert_int_equal(susp_res_twin_create(ctx, kmax, &twin), 0);
  return twin;
}

/* Exact unbounded speed of each sphere of the equal pair over Stokes' single-sphere speed U0,
 * along the force, for the gap g = (r - 2a) / a: side = 0 along the line of centres, 1 side by
 * side. Also the angular speed Omega_z of sphere 0 in units of U0 / a (side by side; 0 along). */
static inline double tgp_exact(susp_ctx *ctx, const susp_res_twin *twin, double g, int side,
                               double *omega) {
  susp_res_pair *pair = NULL;
  assert_int_equal(susp_res_pair_create(ctx, twin, 1.0, &pair), 0);
  susp_res_values v;
  assert_int_equal(susp_res_pair_series(ctx, pair, g, 0, &v), 0);
  susp_res_pair_destroy(&pair);
  const double a = 1.0, d[3] = {1, 0, 0}; /* sphere 1 at -x, sphere 2 at +x: d from 1 to 2 */
  double *R = malloc(sizeof(double) * SUSP_RES_MAT_N * SUSP_RES_MAT_N);
  assert_non_null(R);
  susp_res_matrix(&v, a, a, d, R);
  /* the (U, Omega) block of both spheres: rows / columns 0..5 and 11..16 (layout of
   * susp_res_matrix: per sphere U 3, Omega 3, E 5); no imposed strain */
  double A[12 * 12], b[12] = {0};
  for (int i = 0; i < 12; i++)
    for (int j = 0; j < 12; j++)
      A[12 * i + j] = R[SUSP_RES_MAT_N * (i < 6 ? i : i + 5) + (j < 6 ? j : j + 5)];
  free(R);
  const double F = 6.0 * M_PI * a; /* U0 = 1 */
  b[side ? 1 : 0] = b[6 + (side ? 1 : 0)] = F;
  lapack_int piv[12];
  assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, 12, 1, A, 12, piv, b, 1), 0);
  if (omega) *omega = b[5];
  return b[side ? 1 : 0];
}

/* Bounds of the tests at h = 1/6 (docs/accuracy_cost_gmls_geometry.md, "Two spheres settling
 * (2026-12-18)", measured on the scenes of the table: L = 2, a = 0.25, m = 2, enrich = stokes):
 *  - symmetry |U_0 / U_1 - 1| on the symmetric cloud: measured 2.1e-5 .. 3.9e-5 (h = 1/6 and 1/8;
 *    not round-off: the wall-face lattice has exact distance ties that the k-nearest search
 *    breaks by index), bound 1e-4 (the plain jittered cloud: 2.5e-3 .. 3.6e-3 at h = 1/8);
 *  - the confinement-corrected speed against the exact unbounded one: measured +0.07 % .. +1.42 %
 *    at h = 1/6, +0.35 % .. +2.28 % at h = 1/8 (the same rows): the N-to-N change (up to 0.96
 *    points) is as large as the error itself, so the bound is the largest measured error at
 *    h = 1/6 plus that change, rounded up: 2.5 %. */
#define TGP_SYM_BOUND 1e-4
#define TGP_EST_BOUND 0.025

typedef struct tgp_case {
  double a, g, L, h; /* radius, gap / a, box side, lattice spacing */
  int nb;            /* 2: the pair; 1: one sphere at the centre */
  int side;          /* 0: forces along the line of centres (x), 1: side by side (y) */
  int m;             /* degree */
  double jitter;     /* lattice jitter / h (0: the symmetric cloud) */
  unsigned long seed;
  int symmetric; /* 1: sphere 1's frame turned by pi about z and the jitter symmetric
                  * (gmls_cloud_opts.symmetric; see the head) */
  gmls_enrich_mode enrich;
  int nearest;        /* gmls_stokes_opts.enrich_nearest */
  double enrich_band; /* gmls_stokes_opts.enrich_band (0: the default 3) */
  int held;           /* 1 (pair only): the spheres held, approaching along x at +-U0 (the scene
                       * of validation.test_gmls_stokes_two_spheres); tgp_out.u then holds
                       * K_0 = -F_0x / (6 pi mu a U0), K_1 = +F_1x / (6 pi mu a U0) */
} tgp_case;

/* The flow of a sphere of radius a under the force F e_k in unbounded fluid (mu = 1; Stokes 1851),
 * at r from its centre, component k: u = F/(8 pi) (I/r + r r/r^3) e_k + F a^2/(24 pi) (I/r^3 -
 * 3 r r/r^5) e_k (the Stokeslet and the dipole of a translating sphere, U = F/(6 pi a)). */
static inline double tgp_free_flow(double F, double a, int k, const double r[3]) {
  const double d = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  const double q = r[k] * r[k] / (d * d);
  return F / (8.0 * M_PI) * (1.0 + q) / d +
         F * a * a / (24.0 * M_PI) * (1.0 - 3.0 * q) / (d * d * d);
}

static inline void tgp_case_init(tgp_case *c, double a, double g, double L, double h, int side) {
  memset(c, 0, sizeof(*c));
  c->a = a;
  c->g = g;
  c->L = L;
  c->h = h;
  c->nb = 2;
  c->side = side;
  c->m = 2;
  c->jitter = 0.0;
  c->seed = 1;
  c->symmetric = 1;
  c->enrich = GMLS_ENRICH_STOKES;
}

typedef struct tgp_out {
  double u[2]; /* each sphere's speed along the force / U0 */
  double off;  /* largest other velocity component / U0 */
  double w[2]; /* Omega_z / (U0 / a) */
  double refl; /* nb = 1 (the sphere then at x = +d, d of the pair): the box's reflection of its
                * flow at sphere 0's place x = -d, (u_h - free flow) . e_F / U0, from a linear
                * least-squares fit over the fluid points within 1.5 h of it */
  int npoints; /* all points (fluid, wall, surface) */
  long long unknowns;
  double time; /* cloud, stencils, assembly and direct solve, wall s */
} tgp_out;

/* Direct (UMFPACK) solve of the scene. */
static inline void tgp_run(susp_ctx *ctx, const tgp_case *c, tgp_out *o) {
  memset(o, 0, sizeof(*o));
  const double t0 = MPI_Wtime();
  susp_shape sph;
  assert_int_equal(susp_shape_sphere(ctx, c->a, &sph), 0);
  gmls_box box;
  tsb_walled_cube(c->L, &box);
  gmls_body body[2];
  memset(body, 0, sizeof(body));
  const double dx = c->a + 0.5 * c->g * c->a;
  for (int b = 0; b < c->nb; b++) {
    body[b].shape = &sph;
    body[b].held = c->held && c->nb == 2;
    body[b].centre[0] = b == 0 && c->nb == 2 ? -dx : dx;
  }
  if (c->nb == 2 && c->symmetric) { /* R_z(pi), body to world */
    const double Rz[9] = {-1, 0, 0, 0, -1, 0, 0, 0, 1};
    memcpy(body[1].rot, Rz, sizeof(Rz));
  }
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = c->h;
  co.jitter = c->jitter;
  co.seed = c->seed;
  co.symmetric = c->symmetric;
  gmls_stokes_cloud cl;
  memset(&cl, 0, sizeof(cl));
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, body, c->nb, &co, &cl), 0);
  gmls_stokes_opts so;
  gmls_stokes_opts_default(&so);
  so.degree = c->m;
  so.enrich = c->enrich;
  so.enrich_nearest = c->nearest;
  if (c->enrich_band > 0.0) so.enrich_band = c->enrich_band;
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, body, c->nb, &so), 0);
  gmls_body_input in[2];
  memset(in, 0, sizeof(in));
  const int k = c->side ? 1 : 0;
  for (int b = 0; b < c->nb; b++) {
    if (body[b].held)
      in[b].v[0] = b == 0 ? 1.0 : -1.0;
    else
      in[b].f[k] = 6.0 * M_PI * c->a; /* mu = U0 = 1 */
  }
  assert_int_equal(gmls_stokes_solve(st, in), 0);
  for (int b = 0; b < c->nb; b++) {
    gmls_body_result r;
    assert_int_equal(gmls_stokes_body(st, b, &r), 0);
    for (int q = 0; q < 3; q++) {
      assert_true(isfinite(r.v[q]) && isfinite(r.w[q]));
      if (q != k) o->off = fmax(o->off, fabs(r.v[q]));
    }
    o->u[b] = body[b].held ? (b == 0 ? -1.0 : 1.0) * r.f[0] / (6.0 * M_PI * c->a) : r.v[k];
    o->w[b] = r.w[2] * c->a;
  }
  if (c->nb == 1) {
    o->u[1] = o->u[0];
    o->w[1] = o->w[0];
  }
  if (c->nb == 1) { /* fit u_h - u_free = c0 + c . (x - x0) near x0 = (-d, 0, 0) */
    const double *u, *p;
    gmls_stokes_field(st, &u, &p);
    const double F = 6.0 * M_PI * c->a, rho = 1.5 * c->h;
    int n = 0;
    double *A = malloc(sizeof(double) * 4 * (size_t)cl.nfluid),
           *y = malloc(sizeof(double) * (size_t)cl.nfluid);
    assert_non_null(A);
    assert_non_null(y);
    for (int i = 0; i < cl.nfluid; i++) {
      const double *xi = cl.pts.x + 3 * (size_t)i;
      const double e[3] = {xi[0] + dx, xi[1], xi[2]}, r[3] = {xi[0] - dx, xi[1], xi[2]};
      if (sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) >= rho) continue;
      A[4 * n] = 1.0;
      for (int q = 0; q < 3; q++)
        A[4 * n + 1 + q] = e[q];
      y[n++] = u[3 * (size_t)i + k] - tgp_free_flow(F, c->a, k, r);
    }
    assert_true(n >= 8);
    assert_int_equal(LAPACKE_dgels(LAPACK_ROW_MAJOR, 'N', n, 4, 1, A, 4, y, 1), 0);
    o->refl = y[0];
    free(A);
    free(y);
  }
  gmls_stokes_info info;
  gmls_stokes_get_info(st, &info);
  o->npoints = info.npoints;
  o->unknowns = info.unknowns;
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  o->time = MPI_Wtime() - t0;
}

#endif
