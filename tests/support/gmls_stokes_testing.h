/* Helpers for the GMLS Stokes tests: the manufactured solution, a walled box, rates. */
#ifndef SUSP_GMLS_STOKES_TESTING_H
#define SUSP_GMLS_STOKES_TESTING_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gmls_stokes.h"
#include "susp_test.h"

/* Manufactured Stokes solution (mu = 1), smooth and divergence free:
 *   u = (sin X cos Y cos Z, cos X sin Y cos Z, -2 cos X cos Y sin Z), (X, Y, Z) = x + shift,
 *   div u = (1 + 1 - 2) cos X cos Y cos Z = 0, -lap u = 3 u;
 *   p = sin(X + Y) cos Z, grad p = (cos(X+Y) cos Z, cos(X+Y) cos Z, -sin(X+Y) sin Z),
 *   lap p = -3 p; f = -mu lap u + grad p, div f = lap p. */
static const double tst_shift[3] = {0.3, 0.2, 0.1};

static inline void tst_exact(const double x[3], double u[3], double *p) {
  const double X = x[0] + tst_shift[0], Y = x[1] + tst_shift[1], Z = x[2] + tst_shift[2];
  u[0] = sin(X) * cos(Y) * cos(Z);
  u[1] = cos(X) * sin(Y) * cos(Z);
  u[2] = -2.0 * cos(X) * cos(Y) * sin(Z);
  if (p) *p = sin(X + Y) * cos(Z);
}

static inline void tst_wall(const double x[3], double u[3], void *user) {
  (void)user;
  tst_exact(x, u, NULL);
}

static inline void tst_force(const double x[3], double f[3], double *divf, void *user) {
  (void)user;
  const double X = x[0] + tst_shift[0], Y = x[1] + tst_shift[1], Z = x[2] + tst_shift[2];
  double u[3], p;
  tst_exact(x, u, &p);
  const double g[3] = {cos(X + Y) * cos(Z), cos(X + Y) * cos(Z), -sin(X + Y) * sin(Z)};
  for (int c = 0; c < 3; c++)
    f[c] = 3.0 * u[c] + g[c];
  *divf = -3.0 * p;
}

/* Observed order: minus the least-squares slope of log e against log h. */
static inline double tst_rate(int n, const double *h, const double *e) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < n; i++) {
    const double X = log(h[i]), Y = log(e[i]);
    sx += X;
    sy += Y;
    sxx += X * X;
    sxy += X * Y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/* The linear background u = G (x - c) of the unit box [0, 1]^3 about its centre c = 1/2:
 * grad_u = G, u0 = -G c (the sheared periodic scenes of the GMLS tests). */
static inline void tst_unit_box_background(gmls_stokes_opts *o, const double G[9]) {
  for (int i = 0; i < 3; i++) {
    o->u0[i] = 0.0;
    for (int j = 0; j < 3; j++) {
      o->grad_u[3 * i + j] = G[3 * i + j];
      o->u0[i] -= 0.5 * G[3 * i + j];
    }
  }
}

static inline void tst_box(gmls_box *b, double lo, double hi, int walls) {
  memset(b, 0, sizeof(*b));
  for (int k = 0; k < 3; k++) {
    b->lo[k] = lo;
    b->hi[k] = hi;
  }
  for (int f = 0; f < 6; f++)
    b->wall[f] = walls;
}

/* The concentric-sphere scene of the container tests (tests/slow/test_gmls_stokes_*container*):
 * a fixed spherical container of radius R in the box [-R, R]^3 and a body sphere of radius a at
 * its centre. The box and body point into the struct: keep it in place while they are used. */
typedef struct tst_container {
  susp_shape cont, sph;
  gmls_box box;
  gmls_body body;
} tst_container;

static inline void tst_container_init(susp_ctx *ctx, double R, double a, tst_container *c) {
  assert_int_equal(susp_shape_sphere(ctx, R, &c->cont), 0);
  assert_int_equal(susp_shape_sphere(ctx, a, &c->sph), 0);
  tst_box(&c->box, -R, R, 0);
  c->box.container = &c->cont;
  memset(&c->body, 0, sizeof(c->body));
  c->body.shape = &c->sph;
}

/* Translation wall-correction factor K = F / (6 pi mu a U) of a sphere at the centre of a
 * spherical container, l = a / R (Haberman & Sayre 1958; Happel & Brenner 1965 sec. 4-21). */
static inline double tst_container_k_exact(double l) {
  return (1.0 - pow(l, 5)) / (1.0 - 2.25 * l + 2.5 * pow(l, 3) - 2.25 * pow(l, 5) + pow(l, 6));
}

/* Set up and solve the free sphere of a container scene on the cloud cl under the container
 * tests' loads, F = 6 pi mu a e_x and T = 8 pi mu a^3 e_z (mu = 1), filling in (the loads), res
 * and info; returns the system (the caller destroys it). */
static inline gmls_stokes *tst_container_solve(susp_ctx *ctx, const tst_container *sc,
                                               const gmls_stokes_cloud *cl,
                                               const gmls_stokes_opts *o, double a,
                                               gmls_body_input *in, gmls_body_result *res,
                                               gmls_stokes_info *info) {
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, cl, &sc->body, 1, o), 0);
  memset(in, 0, sizeof(*in));
  in->f[0] = 6.0 * M_PI * a;
  in->t[2] = 8.0 * M_PI * a * a * a;
  assert_int_equal(gmls_stokes_solve(st, in), 0);
  assert_int_equal(gmls_stokes_body(st, 0, res), 0);
  gmls_stokes_get_info(st, info);
  return st;
}

/* The enriched container run (gmls.enrich = stokes, band 3 h) of
 * tests/validation/test_gmls_stokes_enriched.c and tests/slow/test_gmls_stokes_enriched_long.c:
 * a/R = l, R = 1/2, h = 1/N, degree m, seed 1, force and torque together; returns the relative
 * errors of K_h and of Omega_z against the exact concentric-sphere values. */
/* The enriched solve of a container scene sc with body radius a (its container may be replaced by
 * the caller, e.g. by a mesh): cloud at h = 1/N, gmls.enrich = stokes, degree m, the free-body
 * rows checked; the cloud goes to cl, the solver is returned (the caller destroys both). */
static inline gmls_stokes *tst_container_enriched_solve(susp_ctx *ctx, tst_container *sc, double a,
                                                        int N, int m, gmls_stokes_cloud *cl,
                                                        gmls_body_input *in, gmls_body_result *res,
                                                        gmls_stokes_info *info) {
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / N;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &sc->box, &sc->body, 1, &co, cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.enrich = GMLS_ENRICH_STOKES;
  o.degree = m;
  gmls_stokes *st = tst_container_solve(ctx, sc, cl, &o, a, in, res, info);
  for (int c = 0; c < 3; c++) { /* the free-body rows */
    assert_true(fabs(res->f[c] + in->f[c]) < 1e-9 * in->f[0]);
    assert_true(fabs(res->t[c] + in->t[c]) < 1e-9 * in->t[2]);
  }
  return st;
}

static inline void tst_container_enriched(double l, int N, int m, double *ek, double *ew) {
  susp_ctx *ctx = susp_test_ctx();
  const double R = 0.5, a = l * R;
  tst_container sc;
  tst_container_init(ctx, R, a, &sc);
  gmls_stokes_cloud cl;
  gmls_body_input in;
  gmls_body_result res;
  gmls_stokes_info info;
  gmls_stokes *st = tst_container_enriched_solve(ctx, &sc, a, N, m, &cl, &in, &res, &info);
  const double K = tst_container_k_exact(l), wex = 1.0 - l * l * l;
  *ek = 1.0 / (res.v[0] * K) - 1.0;
  *ew = res.w[2] / wex - 1.0;
  printf("enriched container l = %.2f, N = %d, m = %d: K_h = %.6f (exact %.6f, error %+.2e), "
         "Omega_z = %.6f (exact %.6f, error %+.2e)\n  V = (%.3e, %.1e, %.1e), points %d, max "
         "cond %.2e, time %.2f s\n",
         l, N, m, 1.0 / res.v[0], K, *ek, res.w[2], wex, *ew, res.v[0], res.v[1], res.v[2],
         info.npoints, info.max_cond, info.time.total);
  assert_true(fabs(res.v[1]) < 1e-2 * res.v[0] && fabs(res.v[2]) < 1e-2 * res.v[0]);
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

/* Manufactured-solution study (tests/validation/test_gmls_stokes_mms.c): box [0, 1]^3 with walls
 * on all faces, jittered cloud (jitter 0.3 h, seed 1), default Stokes options at degree m,
 * direct solve; RMS errors over all points (pressure after removing the mean over the points). */
typedef struct tst_mms_err {
  double eu, ep, res;
  long long nunk, nnz;
  int npts;
  double t;
} tst_mms_err;

static inline void tst_mms_run(int m, double h, tst_mms_err *e) {
  susp_ctx *ctx = susp_test_ctx();
  gmls_box box;
  tst_box(&box, 0.0, 1.0, 1);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = h;
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, NULL, 0, &co, &cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = m;
  o.wall_fn = tst_wall;
  o.force_fn = tst_force;
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, NULL, 0, &o), 0);
  assert_int_equal(gmls_stokes_solve(st, NULL), 0);
  const double *u, *p;
  gmls_stokes_field(st, &u, &p);
  double su = 0, sp = 0, pm = 0, pem = 0;
  const int n = cl.pts.n;
  for (int i = 0; i < n; i++) {
    double ue[3], pe;
    tst_exact(cl.pts.x + 3 * i, ue, &pe);
    pm += p[i] / n;
    pem += pe / n;
  }
  for (int i = 0; i < n; i++) {
    double ue[3], pe;
    tst_exact(cl.pts.x + 3 * i, ue, &pe);
    for (int c = 0; c < 3; c++)
      su += (u[3 * i + c] - ue[c]) * (u[3 * i + c] - ue[c]);
    sp += (p[i] - pm - (pe - pem)) * (p[i] - pm - (pe - pem));
  }
  gmls_stokes_info in;
  gmls_stokes_get_info(st, &in);
  e->eu = sqrt(su / (3.0 * n));
  e->ep = sqrt(sp / n);
  e->res = in.stats.residual;
  e->nunk = in.unknowns;
  e->nnz = in.nonzeros;
  e->npts = n;
  e->t = in.time.total;
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

static inline void tst_mms_study(int m, int nlev, const double *hs) {
  double eu[8], ep[8];
  printf("m = %d: h, points, unknowns, nonzeros, |u - u_ex|_rms, |p - p_ex|_rms, residual, time\n",
         m);
  for (int l = 0; l < nlev; l++) {
    tst_mms_err e;
    tst_mms_run(m, hs[l], &e);
    eu[l] = e.eu;
    ep[l] = e.ep;
    printf("  1/%-4.0f %7d %8lld %10lld  %.3e  %.3e  %.1e  %.2f s\n", 1.0 / hs[l], e.npts, e.nunk,
           e.nnz, e.eu, e.ep, e.res, e.t);
    assert_true(e.res < 1e-10);
  }
  const double ru = tst_rate(nlev, hs, eu), rp = tst_rate(nlev, hs, ep);
  printf("  observed order: velocity %.2f, pressure %.2f (expected %d, asserted >= %.1f)\n", ru, rp,
         m - 1, m - 1.3);
  assert_true(ru >= m - 1.3);
  assert_true(rp >= m - 1.3);
}

/* One sphere of radius a at the centre of the box [-1/2, 1/2]^3 with walls on all faces, N = 1/h
 * lattice points per side, degree m; walls carry u = G x (grad_u [3][3] row-major, or NULL for
 * none). held = 0: free with the load in (force, torque); held = 1: velocities in. */
typedef struct tst_sphere_run {
  gmls_body_result res;
  gmls_stokes_info info;
} tst_sphere_run;

/* tst_sphere with the enrichment mode and band (gmls_stokes_opts.enrich, enrich_band; band 0:
 * the default 3 h) and the cloud seed (gmls_cloud_opts.seed) chosen; tst_sphere is
 * (GMLS_ENRICH_NONE, 0, seed 1). */
static inline void tst_sphere_ex(int N, int m, double a, const double *grad_u, int held,
                                 const gmls_body_input *in, gmls_enrich_mode enrich, double band,
                                 unsigned long seed, tst_sphere_run *out) {
  susp_ctx *ctx = susp_test_ctx();
  gmls_box box;
  tst_box(&box, -0.5, 0.5, 1);
  susp_shape sph;
  assert_int_equal(susp_shape_sphere(ctx, a, &sph), 0);
  gmls_body body;
  memset(&body, 0, sizeof(body));
  body.shape = &sph;
  body.held = held;
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / N;
  co.seed = seed;
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &body, 1, &co, &cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = m;
  o.enrich = enrich;
  if (band > 0.0) o.enrich_band = band;
  if (grad_u) memcpy(o.grad_u, grad_u, sizeof(o.grad_u));
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, &body, 1, &o), 0);
  assert_int_equal(gmls_stokes_solve(st, in), 0);
  assert_int_equal(gmls_stokes_body(st, 0, &out->res), 0);
  gmls_stokes_get_info(st, &out->info);
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

static inline void tst_sphere(int N, int m, double a, const double *grad_u, int held,
                              const gmls_body_input *in, tst_sphere_run *out) {
  tst_sphere_ex(N, m, a, grad_u, held, in, GMLS_ENRICH_NONE, 0.0, 1, out);
}

static inline void tst_print_run(const char *what, int N, int m, const tst_sphere_run *r) {
  const gmls_stokes_info *in = &r->info;
  const gmls_body_result *b = &r->res;
  printf("%s N = %d, m = %d: points %d (fluid %d, wall %d, surface %d), unknowns %lld, "
         "nonzeros %lld\n  V = (%.6f, %.6f, %.6f), Omega = (%.6f, %.6f, %.6f)\n  F = (%.3e, %.3e, "
         "%.3e), T = (%.3e, %.3e, %.3e), residual %.1e\n  wall force (%.3e, %.3e, %.3e)\n  time: "
         "stencils %.2f s, assembly %.2f s, "
         "factor %.2f s, solve %.2f s\n",
         what, N, m, in->npoints, in->nfluid, in->nwall, in->nsurface, in->unknowns, in->nonzeros,
         b->v[0], b->v[1], b->v[2], b->w[0], b->w[1], b->w[2], b->f[0], b->f[1], b->f[2], b->t[0],
         b->t[1], b->t[2], in->stats.residual, in->wall_force[0], in->wall_force[1],
         in->wall_force[2], in->time.stencils, in->time.assemble, in->time.solver_setup,
         in->time.solve);
}

#endif
