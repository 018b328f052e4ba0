/* A sphere on the axis of a circular pipe (gmls_box_pipe), the GMLS counterpart of the
 * falling-ball wall correction: radius a, pipe radius R = 1/2, lambda = a / R, mu = 1, the sphere
 * free under F = -F0 e_z with F0 = 6 pi mu a (unit Stokes speed in unbounded fluid).
 *
 * Reference: a sphere translating along the axis of an infinitely long cylinder with the fluid at
 * rest far away, F = 6 pi mu a U K(lambda):
 *   Haberman & Sayre 1958 (David Taylor Model Basin report 1143), as quoted in Happel & Brenner
 *   1965, Low Reynolds number hydrodynamics, ch. 7:
 *     K = (1 - 0.75857 l^5) / (1 - 2.1050 l + 2.0865 l^3 - 1.7068 l^5 + 0.72603 l^6);
 *   Bohlin 1960 (Trans. Roy. Inst. Technol. Stockholm 155), the method-of-reflections series:
 *     1 / K = 1 - 2.10444 l + 2.08877 l^3 - 0.94813 l^5 - 1.372 l^6 + 3.87 l^8 - 4.19 l^10.
 * (The papers were not available here; the coefficients are the widely reproduced ones. The two
 * agree to 0.01 % at l = 0.1 and 0.9 % at l = 0.5, which bounds how far either can be off.)
 *
 * How the periodic cell matches "long pipe, fluid at rest far away": the period L = 4 R puts the
 * images 4 R apart, and a disturbance of zero net flux decays along a pipe like exp(-4.47 z / R)
 * (the slowest Stokes eigenmode of the pipe), so the images interact at ~1e-8. Zero net flux is
 * imposed by superposition (the Stokes problem is linear, and the pipe cell's pressure is
 * periodic, i.e. zero mean gradient, in each solve):
 *   A: the sphere under -F0 e_z, no body force;
 *   B: a uniform force density g e_z in the fluid and g V_s e_z on the sphere (together a mean
 *      pressure gradient -g e_z acting on fluid and body alike), no other load;
 * each solve's flux is measured by fitting the Poiseuille profile c (1 - r^2 / R^2) to u_z at the
 * fluid points at least R from the sphere along the axis (where the zero-flux disturbance has
 * decayed to ~1 %); A + alpha B with alpha = -c_A / c_B has zero flux, so its sphere velocity is
 * U = U_A + alpha U_B and K_h = F0 / (6 pi mu a |U|).
 *
 * pipe_sphere(N, m, lambda, enrich, &run) builds the pipe cell and cloud (h = 2 R / N), solves A
 * and B and returns K_h with the pieces; shared by validation.test_gmls_geom_pipe and
 * slow.test_gmls_geom_pipe_sphere_long. */
#ifndef SUSP_GMLS_PIPE_SPHERE_H
#define SUSP_GMLS_PIPE_SPHERE_H

#include "gmls_stokes_testing.h"

static inline double k_haberman(double l) {
  return (1.0 - 0.75857 * pow(l, 5)) /
         (1.0 - 2.1050 * l + 2.0865 * pow(l, 3) - 1.7068 * pow(l, 5) + 0.72603 * pow(l, 6));
}
static inline double k_bohlin(double l) {
  return 1.0 / (1.0 - 2.10444 * l + 2.08877 * pow(l, 3) - 0.94813 * pow(l, 5) - 1.372 * pow(l, 6) +
                3.87 * pow(l, 8) - 4.19 * pow(l, 10));
}

typedef struct unif {
  double g;
} unif;
static inline void unif_force(const double x[3], double f[3], double *divf, void *user) {
  (void)x;
  const unif *u = user;
  f[0] = f[1] = 0.0;
  f[2] = u->g;
  *divf = 0.0;
}

/* Least-squares coefficient c of u_z = c (1 - r^2 / R^2) over the fluid points at least R from
 * the sphere centre zc along the axis (min image in the period L). */
static inline double flux_fit(const gmls_stokes_cloud *cl, const double *u, double R, double L,
                              double zc) {
  double num = 0.0, den = 0.0;
  for (int i = 0; i < cl->nfluid; i++) {
    const double *x = cl->pts.x + 3 * i;
    double dz = fabs(x[2] - zc);
    dz = fmin(dz, L - dz);
    if (dz < R) continue;
    const double dx = x[0] - R, dy = x[1] - R, phi = 1.0 - (dx * dx + dy * dy) / (R * R);
    num += u[3 * i + 2] * phi;
    den += phi * phi;
  }
  return num / den;
}

typedef struct pipe_sphere_run {
  double kh, ua, ub, ca, cb, balance, wall_a, seconds;
  int nfluid, nsurf;
} pipe_sphere_run;

static inline void pipe_sphere(int N, int m, double lambda, gmls_enrich_mode enrich,
                               pipe_sphere_run *out) {
  susp_ctx *ctx = susp_test_ctx();
  const double R = 0.5, L = 4.0 * R, a = lambda * R, F0 = 6.0 * M_PI * a;
  const double t0 = MPI_Wtime();
  gmls_pipe pipe = {2, R};
  susp_shape cont, sph;
  gmls_box box;
  assert_int_equal(gmls_box_pipe(ctx, &pipe, L, &box, &cont), 0);
  assert_int_equal(susp_shape_sphere(ctx, a, &sph), 0);
  gmls_body body;
  memset(&body, 0, sizeof(body));
  body.shape = &sph;
  body.centre[0] = body.centre[1] = R;
  body.centre[2] = 0.5 * L;
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 2.0 * R / N;
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &body, 1, &co, &cl), 0);
  unif g = {1.0};
  double U[2], c[2], bal = 0.0;
  for (int s = 0; s < 2; s++) {
    gmls_stokes_opts o;
    gmls_stokes_opts_default(&o);
    o.degree = m;
    o.enrich = enrich;
    if (s == 1) {
      o.force_fn = unif_force;
      o.user = &g;
    }
    gmls_stokes *st = NULL;
    assert_int_equal(gmls_stokes_create(ctx, &st), 0);
    assert_int_equal(gmls_stokes_setup(st, &cl, &body, 1, &o), 0);
    gmls_body_input in;
    memset(&in, 0, sizeof(in));
    in.f[2] = s == 0 ? -F0 : g.g * susp_shape_volume(&sph);
    assert_int_equal(gmls_stokes_solve(st, &in), 0);
    gmls_body_result r;
    assert_int_equal(gmls_stokes_body(st, 0, &r), 0);
    bal = fmax(bal, fabs(r.f[2] + in.f[2]) / F0);
    const double *u, *p;
    gmls_stokes_field(st, &u, &p);
    U[s] = r.v[2];
    if (s == 0) { /* the fluid's momentum balance of solve A: wall force = -F0 e_z */
      gmls_stokes_info info;
      gmls_stokes_get_info(st, &info);
      out->wall_a = info.wall_force[2] / F0;
    }
    c[s] = flux_fit(&cl, u, R, L, body.centre[2]);
    gmls_stokes_destroy(&st);
  }
  const double alpha = -c[0] / c[1], Uz = U[0] + alpha * U[1];
  out->kh = F0 / (6.0 * M_PI * a * fabs(Uz));
  out->ua = U[0];
  out->ub = U[1];
  out->ca = c[0];
  out->cb = c[1];
  out->balance = bal;
  out->nfluid = cl.nfluid;
  out->nsurf = cl.pts.n - cl.nfluid - cl.nwall;
  out->seconds = MPI_Wtime() - t0;
  gmls_stokes_cloud_free(&cl);
  susp_shape_release(&cont);
  susp_shape_release(&sph);
  susp_ctx_destroy(&ctx);
}

#endif
