/* The GMLS pipe domain (gmls_box_pipe, gmls/stokes_domain_pipe.c): a circular cylinder wall of
 * radius R = 1/2 along z, periodic along z with period L, mu = 1.
 *
 * References (exact solutions of the Stokes equations in a pipe, u = u_z(r) e_z, p constant):
 *  - Poiseuille flow under a uniform body force f e_z (the same as a mean pressure gradient -f):
 *    -mu (1/r) (r u')' = f, u(R) = 0: u_z = f (R^2 - r^2) / (4 mu) (e.g. Batchelor 1967, §4.2);
 *  - a manufactured non-polynomial profile u_z = U (1 - r^4 / R^4), exact under the body force
 *    f_z = 16 mu U r^2 / R^4 (then -mu lap u = f, div f = 0, p constant): it is outside the
 *    degree-2 velocity space, so its error shows the discretisation error converging.
 * Asserted: the cloud (wall points on the cylinder with radial normals, weights summing to
 * 2 pi R L to round-off, fluid points inside at least gap h from the wall); Poiseuille reproduced
 * to 1e-12 of the centreline speed at N = 8 and 10 (m = 2 holds the quadratic exactly: measured
 * 1.3e-15) with the fluid's momentum balance wall_force = -int f dV to 1e-12 (the wall force is
 * the traction quadrature on the wall rings, int f dV = pi R^2 L f exact); the quartic profile's
 * max error at the fluid points shrinking from N = 8 to N = 12 at an observed order > 1.5
 * (measured 12.7 % -> 5.6 %, order 2.0) and below 8 % at N = 12, the momentum balance error
 * shrinking too (measured 6.1 % -> 2.1 %). N points across the diameter, h = 2R / N, L = 2R (the
 * stencils must not reach half a period). */
#include "gmls_stokes_testing.h"

enum { PIPE_POISEUILLE = 0, PIPE_QUARTIC = 1 };

typedef struct pipe_force {
  int kind;
  double f, R; /* force density scale, pipe radius; the axis is z through (R, R) */
} pipe_force;

static void pipe_force_fn(const double x[3], double f[3], double *divf, void *user) {
  const pipe_force *pf = user;
  const double dx = x[0] - pf->R, dy = x[1] - pf->R, r2 = dx * dx + dy * dy;
  f[0] = f[1] = 0.0;
  f[2] = pf->kind == PIPE_POISEUILLE ? pf->f : 16.0 * pf->f * r2 / pow(pf->R, 4);
  *divf = 0.0;
}

static double pipe_exact(const pipe_force *pf, double r2) {
  const double R2 = pf->R * pf->R;
  return pf->kind == PIPE_POISEUILLE ? pf->f * (R2 - r2) / 4.0
                                     : pf->f * (1.0 - r2 * r2 / (R2 * R2));
}

typedef struct pipe_err {
  double max_rel; /* max |u - u_exact| / u_centre over the fluid points */
  double balance; /* |wall_force_z + int f dV| / int f dV */
  int nfluid, nwall;
} pipe_err;

static void pipe_flow(int N, int m, int kind, pipe_err *e) {
  susp_ctx *ctx = susp_test_ctx();
  const double R = 0.5, L = 1.0;
  gmls_pipe pipe = {2, R};
  susp_shape cont;
  gmls_box box;
  assert_int_equal(gmls_box_pipe(ctx, &pipe, L, &box, &cont), 0);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 2.0 * R / N;
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, NULL, 0, &co, &cl), 0);
  assert_true(cl.periodic && cl.dom.periodic[2] && !cl.dom.periodic[0] && !cl.dom.periodic[1]);
  /* the cloud: wall rings on the cylinder, weights summing to its area */
  double wsum = 0.0;
  for (int i = cl.nfluid; i < cl.nfluid + cl.nwall; i++) {
    const double *x = cl.pts.x + 3 * i, *n = cl.pts.normal + 3 * i;
    const double dx = x[0] - R, dy = x[1] - R, r = sqrt(dx * dx + dy * dy);
    assert_close(r, R, 1e-14);
    assert_close(n[0], dx / r, 1e-14);
    assert_close(n[1], dy / r, 1e-14);
    assert_close(n[2], 0.0, 0.0);
    assert_true(x[2] > 0.0 && x[2] < L);
    wsum += cl.pts.area[i];
  }
  assert_rel_close(wsum, 2.0 * M_PI * R * L, 1e-13);
  for (int i = 0; i < cl.nfluid; i++) {
    const double *x = cl.pts.x + 3 * i, dx = x[0] - R, dy = x[1] - R;
    assert_true(R - sqrt(dx * dx + dy * dy) >= co.gap * co.h);
  }
  pipe_force pf = {kind, 1.0, R};
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = m;
  o.force_fn = pipe_force_fn;
  o.user = &pf;
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  const int rc = gmls_stokes_setup(st, &cl, NULL, 0, &o);
  if (rc) susp_error_print(ctx);
  assert_int_equal(rc, 0);
  assert_int_equal(gmls_stokes_solve(st, NULL), 0);
  const double *u, *p;
  gmls_stokes_field(st, &u, &p);
  const double uc = pipe_exact(&pf, 0.0);
  double err = 0.0;
  for (int i = 0; i < cl.nfluid; i++) {
    const double *x = cl.pts.x + 3 * i, dx = x[0] - R, dy = x[1] - R;
    const double ue = pipe_exact(&pf, dx * dx + dy * dy);
    const double d = sqrt(u[3 * i] * u[3 * i] + u[3 * i + 1] * u[3 * i + 1] +
                          (u[3 * i + 2] - ue) * (u[3 * i + 2] - ue));
    err = fmax(err, d / uc);
  }
  gmls_stokes_info info;
  gmls_stokes_get_info(st, &info);
  /* int f dV over the pipe: pi R^2 L f (uniform); L int_0^R 16 f r^2 / R^4 2 pi r dr = 8 pi f L */
  const double fv = kind == PIPE_POISEUILLE ? M_PI * R * R * L * pf.f : 8.0 * M_PI * pf.f * L;
  e->max_rel = err;
  e->balance = fabs(info.wall_force[2] + fv) / fv;
  e->nfluid = cl.nfluid;
  e->nwall = cl.nwall;
  print_message("pipe %s N = %2d m = %d: %d fluid, %d wall points, max |u - u_exact| / u_c = "
                "%.3e, wall force %.6f (exact %.6f, rel %.2e), %.2f s\n",
                kind == PIPE_POISEUILLE ? "Poiseuille" : "quartic   ", N, m, cl.nfluid, cl.nwall,
                err, info.wall_force[2], -fv, e->balance, info.time.total);
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_shape_release(&cont);
  susp_ctx_destroy(&ctx);
}

static void test_pipe_poiseuille(void **state) {
  (void)state;
  { /* a pipe that makes no cell is an input error */
    susp_ctx *ctx = susp_test_ctx();
    gmls_box box;
    susp_shape cont;
    const gmls_pipe bad_r = {2, -0.5}, bad_axis = {3, 0.5}, ok = {0, 0.5};
    assert_int_equal(gmls_box_pipe(ctx, &bad_r, 1.0, &box, &cont), SUSP_ERR_INPUT);
    susp_error_clear(ctx);
    assert_int_equal(gmls_box_pipe(ctx, &bad_axis, 1.0, &box, &cont), SUSP_ERR_INPUT);
    susp_error_clear(ctx);
    assert_int_equal(gmls_box_pipe(ctx, &ok, 0.0, &box, &cont), SUSP_ERR_INPUT);
    susp_error_clear(ctx);
    assert_int_equal(gmls_box_pipe(ctx, &ok, 2.0, &box, &cont), 0); /* along x: [0, 2] x [0, 1]^2 */
    assert_true(box.hi[0] == 2.0 && box.hi[1] == 1.0 && box.hi[2] == 1.0 && box.pipe == &ok);
    const double on_axis[3] = {0.3, 0.0, 0.0}, off[3] = {0.0, 0.3, 0.4};
    assert_close(susp_shape_signed_distance(&cont, on_axis), -0.5, 1e-15);
    assert_close(susp_shape_signed_distance(&cont, off), 0.0, 1e-15);
    susp_shape_release(&cont);
    susp_ctx_destroy(&ctx);
  }
  pipe_err e8, e10;
  pipe_flow(8, 2, PIPE_POISEUILLE, &e8);
  pipe_flow(10, 2, PIPE_POISEUILLE, &e10);
  assert_true(e8.max_rel < 1e-12 && e10.max_rel < 1e-12);
  assert_true(e8.balance < 1e-12 && e10.balance < 1e-12);
}

static void test_pipe_quartic_converges(void **state) {
  (void)state;
  pipe_err e8, e12;
  pipe_flow(8, 2, PIPE_QUARTIC, &e8);
  pipe_flow(12, 2, PIPE_QUARTIC, &e12);
  print_message("quartic: error ratio N = 8 -> 12: %.2f (rate %.2f)\n", e8.max_rel / e12.max_rel,
                log(e8.max_rel / e12.max_rel) / log(12.0 / 8.0));
  assert_true(log(e8.max_rel / e12.max_rel) / log(12.0 / 8.0) > 1.5 && e12.max_rel < 0.08);
  assert_true(e12.balance < e8.balance);
}

static const struct CMUnitTest tests[] = {cmocka_unit_test(test_pipe_poiseuille),
                                          cmocka_unit_test(test_pipe_quartic_converges)};

SUSP_TEST_MAIN(tests)
