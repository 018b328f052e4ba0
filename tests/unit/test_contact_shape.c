/* Shape-aware contact (common/contact.h, issue 13): the gap of shaped bodies against exact cases,
 * and the force and torque of a shaped wall contact. References: two spheres, |x_B - x_A| - a_A
 * - a_B (elementary); an ellipsoid x^T Q x = 1 (Q = R D^-2 R^T) against a plane with unit normal
 * m: its support h(m) = sqrt(m^T R D^2 R^T m) and its farthest point along -m,
 * x_c - R D^2 R^T m / h (Lagrange condition of max -m . x on the ellipsoid, closed form); two
 * ellipsoids on a common axis touch at their tips (gap = centre distance - the two semi-axes
 * along it); the torque of a force F applied at p about x_c is (p - x_c) x F. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "susp_test.h"

#include "contact.h"

#include <mpi.h>

/* Unit quaternion of a rotation by angle t about the unit axis u. */
static void quat_axis(const double u[3], double t, double q[4]) {
  q[0] = cos(0.5 * t);
  for (int k = 0; k < 3; k++)
    q[k + 1] = sin(0.5 * t) * u[k];
}

/* Exact gap and closest point of the ellipsoid (semi-axes ax, rotation of q, centre c) to the
 * plane x . m = off (the ellipsoid on the side m points to). */
static double ellipsoid_plane_exact(const double ax[3], const double q[4], const double c[3],
                                    const double m[3], double off, double p[3]) {
  susp_shape s = {0}; /* only for the rotation matrix through susp_contact_body_set */
  susp_contact_body b;
  susp_contact_body_set(&b, &s, c, q);
  double mb[3], v[3]; /* mb = R^T m; v = R D^2 R^T m */
  for (int k = 0; k < 3; k++)
    mb[k] = b.rot[k] * m[0] + b.rot[3 + k] * m[1] + b.rot[6 + k] * m[2];
  double h2 = 0.0;
  for (int k = 0; k < 3; k++)
    h2 += ax[k] * ax[k] * mb[k] * mb[k];
  const double h = sqrt(h2);
  for (int k = 0; k < 3; k++)
    v[k] = b.rot[3 * k] * ax[0] * ax[0] * mb[0] + b.rot[3 * k + 1] * ax[1] * ax[1] * mb[1] +
           b.rot[3 * k + 2] * ax[2] * ax[2] * mb[2];
  for (int k = 0; k < 3; k++)
    p[k] = c[k] - v[k] / h;
  return c[0] * m[0] + c[1] * m[1] + c[2] * m[2] - off - h;
}

/* Two spheres (radii 1 and 0.5) with centres 2 apart along (1, 2, 2)/3: gap 0.5, closest points
 * on the centre line. The Newton minimisation lands on the exact closest point in one step (exact
 * signed distances); tolerance: the landing tolerance 1e-13 x radius and round-off. */
static void test_two_spheres(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_shape sa, sb;
  assert_int_equal(susp_shape_sphere(ctx, 1.0, &sa), 0);
  assert_int_equal(susp_shape_sphere(ctx, 0.5, &sb), 0);
  const double e[3] = {1.0 / 3, 2.0 / 3, 2.0 / 3}, ca[3] = {0.3, -0.2, 0.1};
  double cb[3];
  for (int k = 0; k < 3; k++)
    cb[k] = ca[k] + 2.0 * e[k];
  susp_contact_body A, B;
  susp_contact_body_set(&A, &sa, ca, NULL);
  susp_contact_body_set(&B, &sb, cb, NULL);
  susp_contact_gap g;
  susp_contact_body_gap(&A, &B, &g);
  assert_close(g.gap, 0.5, 1e-12);
  for (int k = 0; k < 3; k++) {
    assert_close(g.pa[k], ca[k] + e[k], 1e-9);
    assert_close(g.pb[k], cb[k] - 0.5 * e[k], 1e-9);
    assert_close(g.normal[k], e[k], 1e-8);
  }
  susp_ctx_destroy(&ctx);
}

/* A tilted ellipsoid over the plane y = 0 (and a plane with an oblique normal): gap and closest
 * point against the closed form. Tolerances: gap 1e-10 (stationary at the minimiser: the error is
 * second order in the 1e-8 position error of the finite-difference Newton steps), point 1e-6. */
static void test_ellipsoid_plane(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double ax[3] = {2.0, 1.0, 0.5};
  susp_shape s;
  assert_int_equal(susp_shape_ellipsoid(ctx, ax[0], ax[1], ax[2], &s), 0);
  const double u[3] = {0.48, 0.6, 0.64}; /* unit: 0.2304 + 0.36 + 0.4096 = 1 */
  double q[4];
  quat_axis(u, 0.7, q);
  const double c[3] = {1.0, 2.5, -0.5};
  const double planes[2][4] = {{0.0, 1.0, 0.0, 0.0}, {0.6, 0.0, 0.8, -4.0}};
  for (int t = 0; t < 2; t++) {
    const double *m = planes[t], off = planes[t][3];
    double pe[3];
    const double ge = ellipsoid_plane_exact(ax, q, c, m, off, pe);
    susp_contact_body A;
    susp_contact_body_set(&A, &s, c, q);
    susp_contact_gap g;
    susp_contact_plane_gap(&A, m, off, &g);
    double perr = 0.0;
    for (int k = 0; k < 3; k++)
      perr = fmax(perr, fabs(g.pa[k] - pe[k]));
    printf("ellipsoid-plane %d: gap %.15g (exact %.15g, error %.2e), point error %.2e, %d "
           "iterations\n",
           t, g.gap, ge, g.gap - ge, perr, g.iterations);
    assert_true(ge > 0.0);
    assert_close(g.gap, ge, 1e-10);
    for (int k = 0; k < 3; k++)
      assert_close(g.pa[k], pe[k], 1e-6);
    assert_true(g.iterations < 30);
  }
  susp_ctx_destroy(&ctx);
}

/* Two 2:1:1 ellipsoids side by side: on the long axis (tips 2 and 2.5: gap 0.5), on a short axis
 * (gap 2.3 - 2 = 0.3), and the second turned 90 degrees about z (its x extent is 1: gap
 * 3.4 - 2 - 1 = 0.4). Tolerance as for the plane. */
static void test_two_ellipsoids(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_shape s;
  assert_int_equal(susp_shape_ellipsoid(ctx, 2.0, 1.0, 1.0, &s), 0);
  const double z[3] = {0, 0, 1};
  double qz[4];
  quat_axis(z, 0.5 * M_PI, qz);
  const struct {
    double cb[3];
    const double *qb;
    double gap;
  } cases[3] = {{{4.5, 0, 0}, NULL, 0.5}, {{0, 2.3, 0}, NULL, 0.3}, {{3.4, 0, 0}, qz, 0.4}};
  const double ca[3] = {0, 0, 0};
  for (int t = 0; t < 3; t++) {
    susp_contact_body A, B;
    susp_contact_body_set(&A, &s, ca, NULL);
    susp_contact_body_set(&B, &s, cases[t].cb, cases[t].qb);
    susp_contact_gap g;
    susp_contact_body_gap(&A, &B, &g);
    printf("ellipsoid pair %d: gap error %.2e, %d iterations\n", t, g.gap - cases[t].gap,
           g.iterations);
    assert_close(g.gap, cases[t].gap, 1e-10);
    if (t == 2) { /* cost of one gap (printed, not asserted: a loaded machine) */
      const double t0 = MPI_Wtime();
      for (int r = 0; r < 200; r++)
        susp_contact_body_gap(&A, &B, &g);
      printf("ellipsoid pair gap: %.1f us per call\n", (MPI_Wtime() - t0) / 200 * 1e6);
    }
    /* the same from B's side */
    susp_contact_body_gap(&B, &A, &g);
    assert_close(g.gap, cases[t].gap, 1e-10);
  }
  susp_ctx_destroy(&ctx);
}

/* An off-centre contact: a 2:1:1 ellipsoid (particle radius 0.5, semi-axes 1, 0.5, 0.5) tilted
 * 30 degrees about z just above the channel wall y = 0. The force is along +y with the wall law
 * of the gap (contact.h: |F| = wall_magnitude(a' + delta, a', rho'), a' = (abc)^(1/3)), the
 * torque is (p - x_c) x F with p the exact closest point (nonzero: the lowest point is off the
 * vertical through the centre). */
static void test_ellipsoid_wall_torque(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_domain dom;
  const double len[3] = {10, 10, 10};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, len, &dom), 0);
  susp_contact_params par;
  assert_int_equal(susp_contact_params_default(ctx, &par), 0);
  susp_contact *c = NULL;
  assert_int_equal(susp_contact_create(ctx, &dom, &par, &c), 0);
  const double a = 0.5, ax[3] = {1.0, 0.5, 0.5};
  susp_shape sh;
  assert_int_equal(susp_shape_ellipsoid(ctx, ax[0], ax[1], ax[2], &sh), 0);
  susp_contact_geometry geo = {.nshapes = 1, .shapes = &sh};
  assert_int_equal(susp_contact_set_geometry(c, &geo), 0);
  assert_int_equal(susp_contact_has_shapes(c), 1);
  susp_particles *p = NULL;
  assert_int_equal(susp_particles_create(ctx, 1, &p), 0);
  p->radius[0] = a;
  p->rho[0] = 1.05 * a; /* rho' - a' = 0.05 a' */
  const double zax[3] = {0, 0, 1}, m[3] = {0, 1, 0};
  quat_axis(zax, M_PI / 6, p->quat);
  double pe[3];
  const double c0[3] = {5.0, 0.0, 5.0};
  const double h0 = -ellipsoid_plane_exact(ax, p->quat, c0, m, 0.0, pe); /* support depth */
  const double ae = cbrt(ax[0] * ax[1] * ax[2]), delta = 0.02 * ae;
  p->pos[0] = 5.0;
  p->pos[1] = h0 + delta;
  p->pos[2] = 5.0;
  const double ge = ellipsoid_plane_exact(ax, p->quat, p->pos, m, 0.0, pe);
  assert_close(ge, delta, 1e-14);
  double F[3], T[3];
  susp_contact_stats st;
  assert_int_equal(susp_contact_compute_torque(c, p, F, T, &st), 0);
  const double mag = susp_contact_wall_magnitude(&par, ae + delta, ae, 1.05 * ae);
  assert_true(mag > 0.0);
  assert_close(F[0], 0.0, 1e-12 * mag);
  assert_close(F[2], 0.0, 1e-12 * mag);
  assert_close(F[1], mag, 1e-6 * mag); /* gap error 1e-10 amplified by d log|F| / d delta */
  const double arm[3] = {pe[0] - p->pos[0], pe[1] - p->pos[1], pe[2] - p->pos[2]};
  const double Te[3] = {arm[1] * F[2] - arm[2] * F[1], arm[2] * F[0] - arm[0] * F[2],
                        arm[0] * F[1] - arm[1] * F[0]};
  assert_true(fabs(Te[2]) > 0.1 * mag * a); /* an off-centre contact turns the body */
  for (int k = 0; k < 3; k++)
    assert_close(T[k], Te[k], 1e-6 * mag * a);
  assert_int_equal(st.nwall, 1);
  assert_close(st.min_wall_gap, delta / ae, 1e-9);
  susp_particles_destroy(&p);
  susp_contact_destroy(&c);
  susp_ctx_destroy(&ctx);
}

/* The largest distance of the ellipsoid (semi-axes ax, rotation q, centre c) from the point o,
 * by sampling its surface on an n x n grid of (theta, phi) and refining around the best sample
 * on a grid 40x finer (the reference of the container gap; resolution ~ (pi / n / 40)^2 ~ 1e-9
 * of the axes for n = 400: the distance is stationary at the maximum, so the error is second
 * order in the sample spacing). */
static double ellipsoid_farthest(const double ax[3], const double q[4], const double c[3],
                                 const double o[3]) {
  susp_shape s = {0};
  susp_contact_body b;
  susp_contact_body_set(&b, &s, c, q);
  const int n = 400;
  double best = -1.0, bt = 0.0, bp = 0.0, span_t = M_PI, span_p = 2 * M_PI, t0 = 0.0, p0 = 0.0;
  for (int pass = 0; pass < 2; pass++) {
    const double dt = span_t / n, dp = span_p / n;
    for (int i = 0; i <= n; i++)
      for (int j = 0; j <= n; j++) {
        const double t = t0 + i * dt, ph = p0 + j * dp;
        const double y[3] = {ax[0] * sin(t) * cos(ph), ax[1] * sin(t) * sin(ph), ax[2] * cos(t)};
        double d2 = 0.0;
        for (int k = 0; k < 3; k++) {
          const double x =
              c[k] + b.rot[3 * k] * y[0] + b.rot[3 * k + 1] * y[1] + b.rot[3 * k + 2] * y[2] - o[k];
          d2 += x * x;
        }
        if (d2 > best) {
          best = d2;
          bt = t;
          bp = ph;
        }
      }
    span_t = 2 * dt; /* the second pass: +-1 sample around the best, 40 x finer in total */
    span_p = 2 * dp;
    t0 = bt - dt;
    p0 = bp - dp;
  }
  return sqrt(best);
}

/* The container wall (contact.h, susp_contact_container_gap): a 2:1:1 ellipsoid (semi-axes 1,
 * 0.5, 0.5) inside a spherical container of radius R = 3 (fluid inside). Exact: centred and
 * turned any way, gap R - 1 (its farthest point from the centre is a tip); off-centre and
 * tilted, R minus its farthest distance from the container's centre (ellipsoid_farthest). */
static void test_ellipsoid_container_gap(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_shape s, cont;
  assert_int_equal(susp_shape_ellipsoid(ctx, 1.0, 0.5, 0.5, &s), 0);
  assert_int_equal(susp_shape_sphere(ctx, 3.0, &cont), 0);
  const double oc[3] = {0, 0, 0}, u[3] = {0.48, 0.6, 0.64}, ax[3] = {1.0, 0.5, 0.5};
  double q[4];
  quat_axis(u, 0.7, q);
  susp_contact_body C;
  susp_contact_body_set(&C, &cont, oc, NULL);
  const double centres[3][3] = {{0, 0, 0}, {1.2, -0.4, 0.3}, {0.2, 1.5, -0.9}};
  for (int t = 0; t < 3; t++) {
    susp_contact_body A;
    susp_contact_body_set(&A, &s, centres[t], q);
    susp_contact_gap g;
    susp_contact_container_gap(&A, &C, &g);
    const double ge = t == 0 ? 2.0 : 3.0 - ellipsoid_farthest(ax, q, centres[t], oc);
    const double rp = sqrt(g.pb[0] * g.pb[0] + g.pb[1] * g.pb[1] + g.pb[2] * g.pb[2]);
    printf("ellipsoid in a sphere container %d: gap %.15g (reference %.15g, error %.2e), "
           "%d iterations, |pb| %.15g\n",
           t, g.gap, ge, g.gap - ge, g.iterations, rp);
    assert_close(g.gap, ge, 1e-8);
    assert_close(rp, 3.0, 1e-10); /* the foot is on the container's wall */
    for (int k = 0; k < 3; k++)   /* the sphere's outward normal there is radial */
      assert_close(g.normal[k], g.pb[k] / rp, 1e-6);
  }
  susp_ctx_destroy(&ctx);
}

/* The container's push (contact.c container_row): the tilted ellipsoid of the test above, its
 * farthest point delta = 0.02 a' inside the container wall, in a periodic box of side 10 with the
 * container (R = 3) at its centre. Force -|F| n at the closest point, |F| the wall law of the gap
 * (as for the box faces), torque (p - x_c) x F; and a sphere (the sphere path: gap R - |x - X| -
 * a, force radial, no torque). */
static void test_container_push(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_domain dom;
  const double len[3] = {10, 10, 10};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, len, &dom), 0);
  susp_contact_params par;
  assert_int_equal(susp_contact_params_default(ctx, &par), 0);
  const double ax[3] = {1.0, 0.5, 0.5}, a = 0.5, u[3] = {0.48, 0.6, 0.64};
  const double X[3] = {5, 5, 5};
  susp_shape sh[2], cont;
  assert_int_equal(susp_shape_ellipsoid(ctx, ax[0], ax[1], ax[2], &sh[0]), 0);
  assert_int_equal(susp_shape_sphere(ctx, a, &sh[1]), 0);
  assert_int_equal(susp_shape_sphere(ctx, 3.0, &cont), 0);
  for (int t = 0; t < 2; t++) {
    susp_contact *c = NULL;
    assert_int_equal(susp_contact_create(ctx, &dom, &par, &c), 0);
    susp_contact_geometry geo = {.nshapes = 1,
                                 .shapes = &sh[t],
                                 .box_wall_force = 1,
                                 .container = &cont,
                                 .container_centre = {X[0], X[1], X[2]}};
    assert_int_equal(susp_contact_set_geometry(c, &geo), 0);
    susp_particles *p = NULL;
    assert_int_equal(susp_particles_create(ctx, 1, &p), 0);
    p->radius[0] = a;
    p->rho[0] = 1.05 * a;
    quat_axis(u, 0.7, p->quat);
    const double ae = t == 0 ? cbrt(ax[0] * ax[1] * ax[2]) : a, delta = 0.02 * ae;
    /* the centre along the direction d from X so that the farthest point is R - delta away */
    const double d[3] = {0.6, 0.0, 0.8};
    double lo = 0.0, hi = 3.0; /* bisection on the offset s: farthest(s) = R - delta */
    for (int it = 0; it < 60; it++) {
      const double sm = 0.5 * (lo + hi), cm[3] = {X[0] + sm * d[0], X[1], X[2] + sm * d[2]};
      const double far = t == 0 ? ellipsoid_farthest(ax, p->quat, cm, X) : sm + a;
      if (far < 3.0 - delta)
        lo = sm;
      else
        hi = sm;
    }
    const double sc = 0.5 * (lo + hi);
    for (int k = 0; k < 3; k++)
      p->pos[k] = X[k] + sc * d[k];
    double F[3], T[3];
    susp_contact_stats st;
    assert_int_equal(susp_contact_compute_torque(c, p, F, T, &st), 0);
    const double mag = susp_contact_wall_magnitude(&par, ae + delta, ae, 1.05 * ae);
    const double fn = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
    printf("container push %s: |F| %.12g (wall law %.12g), F (%.6g %.6g %.6g), T (%.6g %.6g "
           "%.6g)\n",
           t ? "sphere" : "ellipsoid", fn, mag, F[0], F[1], F[2], T[0], T[1], T[2]);
    assert_true(mag > 0.0);
    assert_int_equal(st.nwall, 1);
    assert_close(fn, mag, 1e-5 * mag); /* gap error ~1e-9 amplified by d log|F| / d delta */
    susp_contact_body A, Cb;
    susp_contact_body_set(&A, &sh[t], p->pos, p->quat);
    susp_contact_body_set(&Cb, &cont, X, NULL);
    susp_contact_gap g;
    susp_contact_container_gap(&A, &Cb, &g);
    double rn = 0.0, arm[3];
    for (int k = 0; k < 3; k++)
      rn += (g.pb[k] - X[k]) * (g.pb[k] - X[k]);
    rn = sqrt(rn);
    for (int k = 0; k < 3; k++) { /* inward along the wall's normal at the contact */
      assert_close(F[k], -mag * (g.pb[k] - X[k]) / rn, 1e-5 * mag);
      arm[k] = g.pa[k] - p->pos[k];
    }
    const double Te[3] = {arm[1] * F[2] - arm[2] * F[1], arm[2] * F[0] - arm[0] * F[2],
                          arm[0] * F[1] - arm[1] * F[0]};
    for (int k = 0; k < 3; k++)
      assert_close(T[k], t ? 0.0 : Te[k], 1e-5 * mag * ax[0]);
    if (t == 0) assert_true(fabs(Te[0]) + fabs(Te[1]) + fabs(Te[2]) > 0.01 * mag * ax[0]);
    susp_particles_destroy(&p);
    susp_contact_destroy(&c);
  }
  susp_ctx_destroy(&ctx);
}

/* Two ellipsoids (semi-axes 3, 1, 1 x radius 0.1) with centres 0.25 apart along x, both turned
 * 30 degrees about z the same way: their radius spheres (0.1 each) are 0.05 apart, but the long
 * axes reach 0.3 along their direction, so the bodies overlap: SUSP_ERR_OVERLAP naming the shape
 * gap. Turned 90 degrees (long axes along y, x extent 0.1 each), the same centres are clear by
 * 0.05, and the force is along x with no torque (symmetric contact). */
static void test_tilted_ellipsoids_overlap(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_domain dom;
  const double len[3] = {4, 4, 4};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, len, &dom), 0);
  susp_contact_params par;
  assert_int_equal(susp_contact_params_default(ctx, &par), 0);
  susp_contact *c = NULL;
  assert_int_equal(susp_contact_create(ctx, &dom, &par, &c), 0);
  susp_shape sh[2];
  for (int i = 0; i < 2; i++)
    assert_int_equal(susp_shape_ellipsoid(ctx, 0.3, 0.1, 0.1, &sh[i]), 0);
  susp_contact_geometry geo = {.nshapes = 2, .shapes = sh};
  assert_int_equal(susp_contact_set_geometry(c, &geo), 0);
  susp_particles *p = NULL;
  assert_int_equal(susp_particles_create(ctx, 2, &p), 0);
  const double zax[3] = {0, 0, 1};
  for (int i = 0; i < 2; i++) {
    p->radius[i] = 0.1;
    p->rho[i] = 0.1 * 1.5;
    p->pos[3 * i] = 2.0 + 0.25 * i;
    p->pos[3 * i + 1] = p->pos[3 * i + 2] = 2.0;
    quat_axis(zax, M_PI / 6, p->quat + 4 * i);
  }
  double F[6], T[6];
  const int rc = susp_contact_compute_torque(c, p, F, T, NULL);
  assert_int_equal(rc, SUSP_ERR_OVERLAP);
  assert_non_null(strstr(susp_error_message(ctx), "shape gap"));
  susp_error_clear(ctx);
  for (int i = 0; i < 2; i++)
    quat_axis(zax, M_PI / 2, p->quat + 4 * i);
  susp_contact_stats st;
  assert_int_equal(susp_contact_compute_torque(c, p, F, T, &st), 0);
  const double ae = cbrt(0.3 * 0.1 * 0.1);
  assert_close(st.min_gap, 0.05 / ae, 1e-8);
  assert_true(F[3] > 0.0);
  assert_close(F[0], -F[3], 1e-12 * F[3]);
  for (int k = 0; k < 6; k++) {
    if (k != 0 && k != 3) assert_close(F[k], 0.0, 1e-8 * F[3]);
    assert_close(T[k], 0.0, 1e-8 * F[3] * 0.3);
  }
  susp_particles_destroy(&p);
  susp_contact_destroy(&c);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_two_spheres),
      cmocka_unit_test(test_ellipsoid_plane),
      cmocka_unit_test(test_two_ellipsoids),
      cmocka_unit_test(test_ellipsoid_wall_torque),
      cmocka_unit_test(test_tilted_ellipsoids_overlap),
      cmocka_unit_test(test_ellipsoid_container_gap),
      cmocka_unit_test(test_container_push),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
