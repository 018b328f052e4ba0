/* GMLS Stokes clouds and the assembled operator's consistency (gmls/gmls_stokes.h):
 *  - walls and periodic directions: point counts, normals, wall weights summing to the face
 *    areas exactly (midpoint rule on the lattice), determinism of the seed, a wall on one face
 *    only rejected;
 *  - a sphere: no fluid point inside or closer than gap * h to the surface, surface weights
 *    summing to 4 pi a^2 (equal Fibonacci weights), refinement adds points near the body and
 *    keeps every kept fluid pair at least 0.85 x the local spacing apart;
 *  - shapes: ellipsoid signed distance on the axes (exact: |x| - a_i), off axis against a dense
 *    surface sampling, area from the sampling weights against the quadrature area, the volume
 *    by the divergence theorem against 4/3 pi abc; point-set and sdf shapes;
 *  - consistency: the exact quadratic Stokes solution (u = (xy, z^2 - y^2/2, x^2), p = x^2 - yz)
 *    satisfies the assembled rows to round-off for m = 2, 3 (every stencil reproduces polynomials
 *    of degree <= m) and the wall traction quadrature gives the exact force; a free sphere in a
 * rigid-body flow U + W x x moves with it (V = U + W x X, Omega = W) to round-off. */
#include "gmls_stokes_testing.h"

#include <stdlib.h>

static void test_walls_periodic(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  gmls_box box;
  tst_box(&box, 0.0, 1.0, 0);
  box.hi[0] = 2.0;
  box.wall[GMLS_FACE_YLO] = box.wall[GMLS_FACE_YHI] = 1;
  gmls_cloud_opts o;
  gmls_cloud_opts_default(&o);
  o.h = 0.125;
  gmls_stokes_cloud cl, c2;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, NULL, 0, &o, &cl), 0);
  assert_int_equal(cl.nfluid, 16 * 8 * 8);
  assert_int_equal(cl.nwall, 2 * 16 * 8);
  assert_true(cl.periodic && cl.dom.periodic[0] && !cl.dom.periodic[1] && cl.dom.periodic[2]);
  double area = 0.0;
  for (int i = cl.nfluid; i < cl.nfluid + cl.nwall; i++) {
    assert_int_equal(gmls_stokes_point_kind(&cl, i), GMLS_PT_WALL);
    const double *x = cl.pts.x + 3 * i, *n = cl.pts.normal + 3 * i;
    assert_true(x[1] == 0.0 || x[1] == 1.0);
    assert_close(n[1], x[1] == 0.0 ? -1.0 : 1.0, 0.0);
    area += cl.pts.area[i];
  }
  assert_close(area, 2.0 * 2.0 * 1.0, 1e-13);
  for (int i = 0; i < cl.nfluid; i++)
    assert_true(cl.pts.x[3 * i + 1] > 0.0 && cl.pts.x[3 * i + 1] < 1.0);
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, NULL, 0, &o, &c2), 0);
  assert_memory_equal(cl.pts.x, c2.pts.x, sizeof(double) * 3 * cl.pts.n);
  gmls_stokes_cloud_free(&c2);
  box.wall[GMLS_FACE_YHI] = 0;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, NULL, 0, &o, &c2), SUSP_ERR_INPUT);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

static double sd_sphere(const gmls_stokes_cloud *cl, const double *c, double a, int i) {
  const double *x = cl->pts.x + 3 * i;
  return sqrt((x[0] - c[0]) * (x[0] - c[0]) + (x[1] - c[1]) * (x[1] - c[1]) +
              (x[2] - c[2]) * (x[2] - c[2])) -
         a;
}

static void test_sphere_cloud(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  gmls_box box;
  tst_box(&box, 0.0, 1.0, 1);
  susp_shape sph;
  assert_int_equal(susp_shape_sphere(ctx, 0.25, &sph), 0);
  gmls_body b;
  memset(&b, 0, sizeof(b));
  b.shape = &sph;
  b.centre[0] = b.centre[1] = b.centre[2] = 0.5;
  gmls_cloud_opts o;
  gmls_cloud_opts_default(&o);
  o.h = 0.1;
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &b, 1, &o, &cl), 0);
  const int ns = cl.body_ptr[1] - cl.body_ptr[0];
  assert_int_equal(ns, (int)ceil(4.0 * M_PI * 0.0625 / 0.01)); /* area / h^2 */
  assert_int_equal(cl.nfluid + cl.nremoved, 1000);
  for (int i = 0; i < cl.nfluid; i++)
    assert_true(sd_sphere(&cl, b.centre, 0.25, i) >= 0.5 * o.h);
  double area = 0.0;
  for (int i = cl.body_ptr[0]; i < cl.body_ptr[1]; i++) {
    assert_close(sd_sphere(&cl, b.centre, 0.25, i), 0.0, 1e-15);
    area += cl.pts.area[i];
  }
  assert_close(area, 4.0 * M_PI * 0.0625, 1e-13);
  /* refinement: spacing h/2 at the surface growing to h over 0.2 */
  gmls_stokes_cloud cr;
  o.refine_h = 0.05;
  o.refine_width = 0.2;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &b, 1, &o, &cr), 0);
  printf("sphere a = 0.25, h = 0.1: %d fluid points (%d removed); refined to h/2 at the surface: "
         "%d fluid (%d added), %d surface points\n",
         cl.nfluid, cl.nremoved, cr.nfluid, cr.nrefined, cr.body_ptr[1] - cr.body_ptr[0]);
  assert_true(cr.nrefined > 0 && cr.nfluid > cl.nfluid);
  /* points concentrate at the surface: fluid points within h of it, plain and refined */
  int near_plain = 0, near_ref = 0;
  for (int i = 0; i < cl.nfluid; i++)
    near_plain += sd_sphere(&cl, b.centre, 0.25, i) < 0.1;
  for (int i = 0; i < cr.nfluid; i++)
    near_ref += sd_sphere(&cr, b.centre, 0.25, i) < 0.1;
  printf("  fluid points within h of the surface: %d plain, %d refined\n", near_plain, near_ref);
  assert_true(near_ref > 2 * near_plain);
  for (int i = 0; i < cr.nfluid; i++) {
    const double d = sd_sphere(&cr, b.centre, 0.25, i);
    const double hl = 0.05 + 0.05 * fmin(1.0, d / 0.2);
    assert_true(d >= 0.5 * hl);
    for (int j = 0; j < i; j++) {
      const double dj = sd_sphere(&cr, b.centre, 0.25, j);
      const double hj = 0.05 + 0.05 * fmin(1.0, dj / 0.2);
      double r2 = 0.0;
      for (int k = 0; k < 3; k++)
        r2 += (cr.pts.x[3 * i + k] - cr.pts.x[3 * j + k]) *
              (cr.pts.x[3 * i + k] - cr.pts.x[3 * j + k]);
      /* the later-accepted point of the pair had the larger spacing; two points of the coarse
       * lattice are not thinned against each other (stokes_cloud.c, thin), their jittered
       * separation is at least (1 - jitter) h */
      assert_true(sqrt(r2) >= fmin(0.85 * fmin(hl, hj), (1.0 - o.jitter) * o.h) * (1.0 - 1e-12));
    }
  }
  gmls_stokes_cloud_free(&cr);
  gmls_stokes_cloud_free(&cl);
  /* a body crossing a wall */
  b.centre[0] = 0.2;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &b, 1, &o, &cl), SUSP_ERR_INPUT);
  susp_ctx_destroy(&ctx);
}

static double user_sdf(const double x[3], void *user) {
  const double r = *(const double *)user;
  return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) - r;
}

static void test_shapes(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_shape e;
  const double ax[3] = {0.5, 0.3, 0.2};
  assert_int_equal(susp_shape_ellipsoid(ctx, ax[0], ax[1], ax[2], &e), 0);
  for (int k = 0; k < 3; k++) {
    double x[3] = {0, 0, 0};
    x[k] = ax[k] + 0.7;
    assert_close(susp_shape_signed_distance(&e, x), 0.7, 1e-12);
    x[k] = 0.5 * ax[k];
    assert_true(susp_shape_signed_distance(&e, x) < 0.0);
  }
  enum { NS = 200000 };
  double *p = malloc(sizeof(double) * 3 * NS), *n = malloc(sizeof(double) * 3 * NS),
         *w = malloc(sizeof(double) * NS);
  assert_int_equal(susp_shape_sample_surface(&e, NS, p, n, w), 0);
  const double y[3] = {0.4, 0.35, -0.3};
  double best = INFINITY, area = 0.0, vol = 0.0;
  for (int q = 0; q < NS; q++) {
    const double d[3] = {y[0] - p[3 * q], y[1] - p[3 * q + 1], y[2] - p[3 * q + 2]};
    best = fmin(best, sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
    area += w[q];
    vol += w[q] *
           (p[3 * q] * n[3 * q] + p[3 * q + 1] * n[3 * q + 1] + p[3 * q + 2] * n[3 * q + 2]) / 3.0;
    /* the normal is the gradient direction of (x/a)^2 + ...: parallel to x_k / a_k^2 */
    double g[3], gn = 0.0;
    for (int k = 0; k < 3; k++) {
      g[k] = p[3 * q + k] / (ax[k] * ax[k]);
      gn += g[k] * g[k];
    }
    for (int k = 0; k < 3; k++)
      assert_close(n[3 * q + k], g[k] / sqrt(gn), 1e-12);
  }
  /* dense sampling: spacing ~ sqrt(area / NS) ~ 2e-3 bounds the brute-force distance error */
  assert_close(susp_shape_signed_distance(&e, y), best, 2e-3);
  printf("ellipsoid (0.5, 0.3, 0.2): area %.10f (quadrature), %.10f (sampling weights, n = %d); "
         "volume %.10f vs 4/3 pi abc = %.10f\n",
         susp_shape_area(&e), area, NS, vol, susp_shape_volume(&e));
  assert_rel_close(area, susp_shape_area(&e), 1e-6);
  assert_rel_close(vol, susp_shape_volume(&e), 1e-6);
  /* the point set of a sphere, and an sdf shape */
  susp_shape s, ps, fs;
  assert_int_equal(susp_shape_sphere(ctx, 0.3, &s), 0);
  assert_int_equal(susp_shape_sample_surface(&s, 4000, p, n, w), 0);
  assert_int_equal(susp_shape_point_set(ctx, 4000, p, n, w, &ps), 0);
  const double in[3] = {0.1, 0.0, 0.05}, out[3] = {0.5, 0.1, 0.0};
  assert_true(susp_shape_signed_distance(&ps, in) < 0.0);
  assert_close(susp_shape_signed_distance(&ps, out), susp_shape_signed_distance(&s, out), 0.02);
  assert_rel_close(susp_shape_volume(&ps), susp_shape_volume(&s), 1e-3);
  assert_int_equal(susp_shape_sample_surface(&ps, 10, p, n, w), SUSP_ERR_INPUT);
  double r = 0.3;
  assert_int_equal(susp_shape_sdf(ctx, user_sdf, &r, 0.3, &fs), 0);
  assert_close(susp_shape_signed_distance(&fs, out), susp_shape_signed_distance(&s, out), 1e-15);
  assert_int_equal(susp_shape_sample_surface(&fs, 10, p, n, w), SUSP_ERR_INPUT);
  free(p);
  free(n);
  free(w);
  susp_ctx_destroy(&ctx);
}

/* The quadratic Stokes solution (mu = 1): u = (xy, z^2 - y^2/2, x^2), div u = y - y = 0,
 * lap u = (0, 1, 2)... (-1 + 2 for u_y: d_yy(-y^2/2) + d_zz z^2 = -1 + 2 = 1; lap u_z = 2);
 * p = x^2 - yz, grad p = (2x, -z, -y), lap p = 2; f = -lap u + grad p. */
static void quad_exact(const double x[3], double u[3], double *p) {
  u[0] = x[0] * x[1];
  u[1] = x[2] * x[2] - 0.5 * x[1] * x[1];
  u[2] = x[0] * x[0];
  if (p) *p = x[0] * x[0] - x[1] * x[2];
}
static void quad_wall(const double x[3], double u[3], void *user) {
  (void)user;
  quad_exact(x, u, NULL);
}
static void quad_force(const double x[3], double f[3], double *divf, void *user) {
  (void)user;
  f[0] = 0.0 + 2.0 * x[0];
  f[1] = -1.0 - x[2];
  f[2] = -2.0 - x[1];
  *divf = 2.0;
}

static void consistency(int m) {
  susp_ctx *ctx = susp_test_ctx();
  gmls_box box;
  tst_box(&box, 0.0, 1.0, 1);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / 7;
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, NULL, 0, &co, &cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = m;
  o.wall_fn = quad_wall;
  o.force_fn = quad_force;
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, NULL, 0, &o), 0);
  const gmls_linsys *s = gmls_stokes_system(st);
  double *x = calloc((size_t)s->nglobal, sizeof(double)), pm = 0.0;
  for (int i = 0; i < cl.pts.n; i++) {
    quad_exact(cl.pts.x + 3 * i, x + 4 * i, x + 4 * i + 3);
    pm += x[4 * i + 3] / cl.pts.n;
  }
  for (int i = 0; i < cl.pts.n; i++)
    x[4 * i + 3] -= pm; /* sum p = 0; lambda = 0 */
  double rmax = 0.0, bmax = 0.0;
  for (int r = 0; r < s->nlocal; r++) {
    double v = s->rhs[r];
    for (long long q = s->rowptr[r]; q < s->rowptr[r + 1]; q++)
      v -= s->val[q] * x[s->col[q]];
    rmax = fmax(rmax, fabs(v));
    bmax = fmax(bmax, fabs(s->rhs[r]));
  }
  printf("m = %d: max |b - A x_exact| = %.2e (max |b| = %.2e, %lld rows)\n", m, rmax, bmax,
         s->nglobal);
  assert_true(rmax < 1e-9 * fmax(1.0, bmax));
  /* and the solve returns it */
  assert_int_equal(gmls_stokes_solve(st, NULL), 0);
  const double *u, *p;
  gmls_stokes_field(st, &u, &p);
  double emax = 0.0;
  for (int i = 0; i < cl.pts.n; i++) {
    for (int c = 0; c < 3; c++)
      emax = fmax(emax, fabs(u[3 * i + c] - x[4 * i + c]));
    emax = fmax(emax, fabs(p[i] - x[4 * i + 3]));
  }
  printf("  max error of the solved fields %.2e\n", emax);
  assert_true(emax < 1e-8);
  /* traction quadrature on the walls: sigma is linear, the wall stencils reproduce the quadratic
   * u and the midpoint rule integrates linear functions exactly, so the wall force equals
   * int sigma n dA = -int f dV = -(1, -3/2, -5/2) (momentum balance of the fluid) */
  gmls_stokes_info info;
  gmls_stokes_get_info(st, &info);
  const double fw[3] = {-1.0, 1.5, 2.5};
  printf("  wall force (%.12f, %.12f, %.12f)\n", info.wall_force[0], info.wall_force[1],
         info.wall_force[2]);
  for (int c = 0; c < 3; c++)
    assert_close(info.wall_force[c], fw[c], 1e-9);
  free(x);
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

static void test_consistency_m2(void **state) {
  (void)state;
  consistency(2);
}
static void test_consistency_m3(void **state) {
  (void)state;
  consistency(3);
}

/* A free sphere in the rigid-body flow u = U + W x x: exact V = U + W x X, Omega = W, p = 0. */
static void test_rigid_flow(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  gmls_box box;
  tst_box(&box, 0.0, 1.0, 1);
  susp_shape sph;
  assert_int_equal(susp_shape_sphere(ctx, 0.2, &sph), 0);
  gmls_body b;
  memset(&b, 0, sizeof(b));
  b.shape = &sph;
  b.centre[0] = 0.45;
  b.centre[1] = 0.5;
  b.centre[2] = 0.55;
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / 8;
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &b, 1, &co, &cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  const double U[3] = {0.1, -0.2, 0.3}, W[3] = {0.5, 0.25, -1.0};
  for (int c = 0; c < 3; c++) /* u = U + W x x: G = [W]_x */
    o.u0[c] = U[c];
  o.grad_u[1] = -W[2];
  o.grad_u[2] = W[1];
  o.grad_u[3] = W[2];
  o.grad_u[5] = -W[0];
  o.grad_u[6] = -W[1];
  o.grad_u[7] = W[0];
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, &b, 1, &o), 0);
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  assert_int_equal(gmls_stokes_solve(st, &in), 0);
  gmls_body_result r;
  assert_int_equal(gmls_stokes_body(st, 0, &r), 0);
  const double *X = b.centre;
  const double V[3] = {U[0] + W[1] * X[2] - W[2] * X[1], U[1] + W[2] * X[0] - W[0] * X[2],
                       U[2] + W[0] * X[1] - W[1] * X[0]};
  for (int c = 0; c < 3; c++) {
    assert_close(r.v[c], V[c], 1e-9);
    assert_close(r.w[c], W[c], 1e-9);
  }
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_walls_periodic), cmocka_unit_test(test_sphere_cloud),
      cmocka_unit_test(test_shapes),         cmocka_unit_test(test_consistency_m2),
      cmocka_unit_test(test_consistency_m3), cmocka_unit_test(test_rigid_flow),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
