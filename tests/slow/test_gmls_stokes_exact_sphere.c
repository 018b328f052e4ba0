/* GMLS Stokes, diagnostic study with exact solutions (label slow;
 * docs/accuracy_cost_gmls_stokes.md): a sphere of radius a (GX_A, 0.25) at the centre of [-1/2,
 * 1/2]^3 whose walls carry an exact unbounded Stokes flow, so the discrete solution can be compared
 * point by point and the discrete rows evaluated on the exact field (truncation per row kind and
 * distance from the surface, the body rows' force and torque of the exact field, the discrete
 * surface gradient of the exact field, the control-sphere torque). GX_KIND: 0 free sphere in u =
 * (0, 0, y) (Batchelor 1967, exact Omega = (1/2, 0, 0)), 1 translating sphere U = (0, 1, 0) under
 * the Stokes drag (Stokes 1851), 2 the seed's box (u = (0, 0, y) on the walls; only Omega exact),
 * 3 a div-free cubic (stencil reproduction). Others: GX_N, GX_M, GX_HELD, GX_GAP, GX_SUPPORT,
 * GX_NSURF (surface points per fluid area density), GX_REFINE, GX_RWIDTH, GX_LAYER (gradient
 * check on a fluid layer), GX_RC, GX_NTH (control sphere check), GX_SEED (cloud), GX_SOLVE,
 * GX_DUMP, GX_MMS. The ctest run (kind 0, N = 12, m = 2) asserts |Omega - (1/2, 0, 0)| <
 * WERR_BOUND, measured 3.4e-4 at the commit of this test (1.6e-2 before the Neumann self
 * weight, 1.2e-3 before the control spheres). */
#include <stdlib.h>

#include "gmls_stokes_testing.h"

#define WERR_BOUND 6e-4

typedef struct exact_case {
  int kind; /* 0: free sphere in u = (0, 0, y); 1: sphere translating with U = (0, 1, 0) */
  double a;
} exact_case;

/* kind 0: u = Omega x x + E x (1 - a^5/r^5) - 5/2 (x.E.x) x (a^3/r^5 - a^5/r^7),
 * p = -5 mu a^3 (x.E.x)/r^5, E_yz = E_zy = 1/2, Omega = (1/2, 0, 0).
 * kind 1: u = 3a/4 (U/r + (U.x) x/r^3) + a^3/4 (U/r^3 - 3 (U.x) x/r^5), p = 3/2 mu a U.x/r^3. */
static void exact(const exact_case *e, const double x[3], double u[3], double *p) {
  const double a = e->a, r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2], r = sqrt(r2);
  if (e->kind == 3) { /* a div-free polynomial (gradient reproduction check only) */
    u[0] = x[1] * x[1] + x[2] * x[2] * x[2];
    u[1] = x[2] * x[2] + x[0] * x[0] * x[0];
    u[2] = x[0] * x[0] + x[1] * x[1] * x[1];
    if (p) *p = 0.0;
    return;
  }
  if (e->kind == 0) {
    const double Ex[3] = {0.0, 0.5 * x[2], 0.5 * x[1]};
    const double xEx = x[1] * x[2];
    const double a3 = a * a * a, a5 = a3 * a * a, r5 = r2 * r2 * r, r7 = r5 * r2;
    const double Om[3] = {0.5, 0.0, 0.0};
    const double ox[3] = {Om[1] * x[2] - Om[2] * x[1], Om[2] * x[0] - Om[0] * x[2],
                          Om[0] * x[1] - Om[1] * x[0]};
    for (int c = 0; c < 3; c++)
      u[c] = ox[c] + Ex[c] * (1.0 - a5 / r5) - 2.5 * xEx * x[c] * (a3 / r5 - a5 / r7);
    if (p) *p = -5.0 * a3 * xEx / r5;
  } else {
    const double U[3] = {0.0, 1.0, 0.0}, Ux = x[1];
    const double r3 = r2 * r, r5 = r3 * r2, a3 = a * a * a;
    for (int c = 0; c < 3; c++)
      u[c] =
          0.75 * a * (U[c] / r + Ux * x[c] / r3) + 0.25 * a3 * (U[c] / r3 - 3.0 * Ux * x[c] / r5);
    if (p) *p = 1.5 * a * Ux / r3;
  }
}

static void wall_exact(const double x[3], double u[3], void *user) {
  const exact_case *e = user;
  if (e->kind == 2) { /* the seed's box: u = (0, 0, y) on the walls */
    u[0] = u[1] = 0.0;
    u[2] = x[1];
    return;
  }
  exact(user, x, u, NULL);
}

static int envi(const char *k, int d) {
  const char *s = getenv(k);
  return s ? atoi(s) : d;
}
static double envd(const char *k, double d) {
  const char *s = getenv(k);
  return s ? atof(s) : d;
}

/* Returns |Omega - Omega_exact| of the solve (-1 without a solve). */
static double run_one(int kind, int N, int m) {
  double werr = -1.0;
  susp_ctx *ctx = susp_test_ctx();
  exact_case ec = {kind, envd("GX_A", 0.25)};
  gmls_box box;
  tst_box(&box, -0.5, 0.5, 1);
  susp_shape sph;
  assert_int_equal(susp_shape_sphere(ctx, ec.a, &sph), 0);
  gmls_body body;
  memset(&body, 0, sizeof(body));
  body.shape = &sph;
  body.held = envi("GX_HELD", 0);
  body.nsurf = (int)ceil(envd("GX_NSURF", 0.0) * 4.0 * M_PI * ec.a * ec.a * N * N);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / N;
  co.gap = envd("GX_GAP", co.gap);
  co.seed = (unsigned long)envi("GX_SEED", (int)co.seed);
  co.refine_h = envd("GX_REFINE", 0.0) * co.h;
  co.refine_width = envd("GX_RWIDTH", 0.0);
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &body, 1, &co, &cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = m;
  o.support_scale = envd("GX_SUPPORT", o.support_scale);
  o.bc_kernel_power = envi("GX_BCKPOW", o.bc_kernel_power);
  o.wall_fn = wall_exact;
  o.user = &ec;
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, &body, 1, &o), 0);
  const gmls_linsys *s = gmls_stokes_system(st);
  const int n = cl.pts.n;
  /* consistency: residual of the exact solution in every row */
  double *xe = calloc((size_t)s->nglobal, sizeof(double));
  for (int i = 0; i < n; i++) {
    double ue[3], pe;
    exact(&ec, cl.pts.x + 3 * i, ue, &pe);
    for (int c = 0; c < 3; c++)
      xe[4 * i + c] = ue[c];
    xe[4 * i + 3] = pe;
  }
  const double Vex[3] = {0, kind == 1 ? 1.0 : 0.0, 0}, Wex[3] = {kind != 1 ? 0.5 : 0.0, 0, 0};
  for (int c = 0; c < 3; c++) {
    xe[4 * n + c] = Vex[c];
    xe[4 * n + 3 + c] = Wex[c];
  }
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  if (body.held) {
    memcpy(in.v, Vex, sizeof(in.v));
    memcpy(in.w, Wex, sizeof(in.w));
  } else if (kind == 1) {
    in.f[1] = 6.0 * M_PI * ec.a; /* applied load balancing the Stokes drag */
  }
  /* rhs of the body rows as set by solve: -F (free) */
  double rmax[3][2][5];
  memset(rmax, 0, sizeof(rmax));
  const double h = 1.0 / N;
  double body_res[6] = {0};
  for (int r = 0; r < s->nlocal; r++) {
    double ax = 0.0;
    for (long long q = s->rowptr[r]; q < s->rowptr[r + 1]; q++)
      ax += s->val[q] * xe[s->col[q]];
    const long long g = s->row0 + r;
    if (g >= 4LL * n) {
      if (g < 4LL * n + 6) {
        const int c = (int)(g - 4LL * n);
        const double rhs =
            body.held ? (c < 3 ? in.v[c] : in.w[c - 3]) : (c < 3 ? -in.f[c] : -in.t[c - 3]);
        body_res[c] = ax - rhs;
      }
      continue;
    }
    const int i = (int)(g / 4), c = (int)(g % 4);
    const int kd = gmls_stokes_point_kind(&cl, i);
    const double *x = cl.pts.x + 3 * i;
    const double d = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) - ec.a;
    const int bin = kd == GMLS_PT_WALL ? 4
                                       : (d < 0.5 * h   ? 0
                                          : d < 1.5 * h ? 1
                                          : d < 3 * h   ? 2
                                                        : 3);
    const double v = fabs(ax - s->rhs[r]);
    const int f = c < 3 ? 0 : 1;
    if (v > rmax[kd][f][bin]) rmax[kd][f][bin] = v;
  }
  printf("kind %d N %d m %d: points %d (fluid %d wall %d surf %d) cond %.2e\n", kind, N, m, n,
         cl.nfluid, cl.nwall, n - cl.nfluid - cl.nwall, 0.0);
  const char *kn[3] = {"fluid", "wall", "body"};
  for (int kd = 0; kd < 3; kd++)
    for (int f = 0; f < 2; f++)
      printf("  trunc %-5s %s rows: d<.5h %.2e  <1.5h %.2e  <3h %.2e  far %.2e  wall %.2e\n",
             kn[kd], f ? "p" : "u", rmax[kd][f][0], rmax[kd][f][1], rmax[kd][f][2], rmax[kd][f][3],
             rmax[kd][f][4]);
  printf(
      "  body rows of the exact field (discrete F + applied, T): %.3e %.3e %.3e | %.3e %.3e %.3e\n",
      body_res[0], body_res[1], body_res[2], body_res[3], body_res[4], body_res[5]);
  {
    double qf[3] = {0}, qt[3] = {0};
    for (int i = cl.body_ptr[0]; i < cl.body_ptr[1]; i++) {
      const double *x = cl.pts.x + 3 * i, *nn = cl.pts.normal + 3 * i, dh = 1e-6;
      double G[3][3], pe, ue[3];
      for (int k = 0; k < 3; k++) {
        double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]}, up[3], um[3];
        xp[k] += dh;
        xm[k] -= dh;
        exact(&ec, xp, up, NULL);
        exact(&ec, xm, um, NULL);
        for (int l = 0; l < 3; l++)
          G[l][k] = (up[l] - um[l]) / (2 * dh);
      }
      exact(&ec, x, ue, &pe);
      double t[3];
      for (int c = 0; c < 3; c++) {
        t[c] = -pe * nn[c];
        for (int k = 0; k < 3; k++)
          t[c] += (G[c][k] + G[k][c]) * nn[k];
      }
      const double w = cl.pts.area[i];
      for (int c = 0; c < 3; c++) {
        qf[c] += w * t[c];
        qt[c] += w * (x[(c + 1) % 3] * t[(c + 2) % 3] - x[(c + 2) % 3] * t[(c + 1) % 3]);
      }
    }
    if (kind != 2) { /* discrete gradient of the exact field at the surface points */
      gmls_params pv;
      gmls_params_default(3, GMLS_BASIS_DIVFREE, m, &pv);
      pv.k = (int)ceil(pv.k * o.support_scale);
      const gmls_op gr = GMLS_OP_GRAD;
      gmls_stencils *sg = NULL;
      int b0 = cl.body_ptr[0], nbp = cl.body_ptr[1] - b0;
      double *tx = malloc(sizeof(double) * 3 * (size_t)n);
      int *tid = malloc(sizeof(int) * (size_t)n);
      {
        const double lay =
            envd("GX_LAYER", -1.0); /* >= 0: fluid targets at d in [lay, lay + h) h */
        if (lay >= 0) {
          nbp = 0;
          for (int i = 0; i < cl.nfluid; i++) {
            const double *x = cl.pts.x + 3 * i;
            const double d = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) - ec.a;
            if (d >= lay * h && d < (lay + 1) * h) {
              memcpy(tx + 3 * nbp, x, sizeof(double) * 3);
              tid[nbp++] = i;
            }
          }
        } else {
          for (int t = 0; t < nbp; t++) {
            memcpy(tx + 3 * t, cl.pts.x + 3 * (b0 + t), sizeof(double) * 3);
            tid[t] = b0 + t;
          }
        }
      }
      assert_int_equal(gmls_stencils_compute(ctx, &pv, &cl.pts, nbp, tx, &gr, 1, &sg), 0);
      const gmls_csr *g = gmls_stencils_op(sg, GMLS_OP_GRAD);
      double *ue3 = malloc(sizeof(double) * 3 * (size_t)n);
      for (int i = 0; i < n; i++)
        exact(&ec, cl.pts.x + 3 * i, ue3 + 3 * i, NULL);
      double gmax = 0, gs = 0, dt[3] = {0};
      for (int t = 0; t < nbp; t++) {
        const int i = tid[t];
        const double *x = cl.pts.x + 3 * i, *nn = cl.pts.normal + 3 * i, dh = 1e-6;
        double G[3][3], Gh[3][3] = {{0}};
        for (int k = 0; k < 3; k++) {
          double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]}, up[3], um[3];
          xp[k] += dh;
          xm[k] -= dh;
          exact(&ec, xp, up, NULL);
          exact(&ec, xm, um, NULL);
          for (int l = 0; l < 3; l++)
            G[l][k] = (up[l] - um[l]) / (2 * dh);
        }
        for (int o2 = 0; o2 < 9; o2++)
          for (int e = g->rowptr[t * 9 + o2]; e < g->rowptr[t * 9 + o2 + 1]; e++)
            Gh[o2 / 3][o2 % 3] += g->val[e] * ue3[g->col[e]];
        double tt[3];
        for (int c = 0; c < 3; c++) {
          tt[c] = 0;
          for (int k = 0; k < 3; k++) {
            const double d = Gh[c][k] - G[c][k];
            gmax = fmax(gmax, fabs(d));
            gs += d * d;
            tt[c] += (Gh[c][k] - G[c][k] + Gh[k][c] - G[k][c]) * nn[k];
          }
        }
        const double w = cl.pts.area[i];
        for (int c = 0; c < 3; c++)
          dt[c] += w * (x[(c + 1) % 3] * tt[(c + 2) % 3] - x[(c + 2) % 3] * tt[(c + 1) % 3]);
      }
      printf(
          "  surface grad error of the exact field: max %.3e rms %.3e; its torque %.3e %.3e %.3e\n",
          gmax, sqrt(gs / (9.0 * nbp)), dt[0], dt[1], dt[2]);
      gmls_stencils_destroy(&sg);
      free(ue3);
      free(tx);
      free(tid);
    }
    if (kind != 2 &&
        envd("GX_RC", 0) > 0) { /* control sphere radius Rc: torque of the exact field */
      const double Rc = envd("GX_RC", 0);
      const int nth = envi("GX_NTH", 16), nph = 2 * nth;
      /* Gauss-Legendre in cos(theta) via simple Newton */
      double xg[64], wg[64];
      for (int i = 0; i < nth; i++) {
        double z = cos(M_PI * (i + 0.75) / (nth + 0.5)), pp = 0, dp = 0;
        for (int it = 0; it < 100; it++) {
          double p0 = 1, p1 = z;
          for (int k = 2; k <= nth; k++) {
            const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
            p0 = p1;
            p1 = p2;
          }
          pp = p1;
          dp = nth * (z * p1 - p0) / (z * z - 1);
          z -= pp / dp;
        }
        xg[i] = z;
        wg[i] = 2.0 / ((1 - z * z) * dp * dp);
      }
      const int nc = nth * nph;
      double *cx = malloc(sizeof(double) * 3 * nc), *cw = malloc(sizeof(double) * nc);
      for (int i = 0; i < nth; i++)
        for (int j = 0; j < nph; j++) {
          const double st2 = sqrt(1 - xg[i] * xg[i]), ph = 2 * M_PI * (j + 0.5) / nph;
          double *y = cx + 3 * (i * nph + j);
          y[0] = Rc * st2 * cos(ph);
          y[1] = Rc * st2 * sin(ph);
          y[2] = Rc * xg[i];
          cw[i * nph + j] = Rc * Rc * wg[i] * 2 * M_PI / nph;
        }
      gmls_params pv, ps;
      gmls_params_default(3, GMLS_BASIS_DIVFREE, m, &pv);
      pv.k = (int)ceil(pv.k * o.support_scale);
      gmls_params_default(3, GMLS_BASIS_SCALAR, m, &ps);
      ps.k = (int)ceil(ps.k * o.support_scale);
      const gmls_op gr = GMLS_OP_GRAD, va = GMLS_OP_VALUE;
      gmls_stencils *sg = NULL, *sp = NULL;
      assert_int_equal(gmls_stencils_compute(ctx, &pv, &cl.pts, nc, cx, &gr, 1, &sg), 0);
      assert_int_equal(gmls_stencils_compute(ctx, &ps, &cl.pts, nc, cx, &va, 1, &sp), 0);
      const gmls_csr *g = gmls_stencils_op(sg, GMLS_OP_GRAD),
                     *pv2 = gmls_stencils_op(sp, GMLS_OP_VALUE);
      double *ue3 = malloc(sizeof(double) * 3 * n), *pe1 = malloc(sizeof(double) * n);
      for (int i = 0; i < n; i++)
        exact(&ec, cl.pts.x + 3 * i, ue3 + 3 * i, pe1 + i);
      double T[3] = {0}, Te[3] = {0}, F[3] = {0};
      for (int t = 0; t < nc; t++) {
        double Gh[3][3] = {{0}}, ph = 0, nn[3], *x = cx + 3 * t, ue[3], pe, G[3][3];
        for (int o2 = 0; o2 < 9; o2++)
          for (int e = g->rowptr[t * 9 + o2]; e < g->rowptr[t * 9 + o2 + 1]; e++)
            Gh[o2 / 3][o2 % 3] += g->val[e] * ue3[g->col[e]];
        for (int e = pv2->rowptr[t]; e < pv2->rowptr[t + 1]; e++)
          ph += pv2->val[e] * pe1[pv2->col[e]];
        for (int k = 0; k < 3; k++) {
          nn[k] = x[k] / Rc;
          double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]}, up[3], um[3];
          xp[k] += 1e-6;
          xm[k] -= 1e-6;
          exact(&ec, xp, up, NULL);
          exact(&ec, xm, um, NULL);
          for (int l = 0; l < 3; l++)
            G[l][k] = (up[l] - um[l]) / 2e-6;
        }
        exact(&ec, x, ue, &pe);
        double tt[3], te[3];
        for (int c = 0; c < 3; c++) {
          tt[c] = -ph * nn[c];
          te[c] = -pe * nn[c];
          for (int k = 0; k < 3; k++) {
            tt[c] += (Gh[c][k] + Gh[k][c]) * nn[k];
            te[c] += (G[c][k] + G[k][c]) * nn[k];
          }
        }
        for (int c = 0; c < 3; c++) {
          F[c] += cw[t] * tt[c];
          T[c] += cw[t] * (x[(c + 1) % 3] * tt[(c + 2) % 3] - x[(c + 2) % 3] * tt[(c + 1) % 3]);
          Te[c] += cw[t] * (x[(c + 1) % 3] * te[(c + 2) % 3] - x[(c + 2) % 3] * te[(c + 1) % 3]);
        }
      }
      printf("  control sphere Rc %.3f (%d pts): discrete F %.3e %.3e %.3e T %.3e %.3e %.3e | "
             "exact-grad T %.3e %.3e %.3e\n",
             Rc, nc, F[0], F[1], F[2], T[0], T[1], T[2], Te[0], Te[1], Te[2]);
      gmls_stencils_destroy(&sg);
      gmls_stencils_destroy(&sp);
      free(cx);
      free(cw);
      free(ue3);
      free(pe1);
    }
    printf("  quadrature of the exact traction: F %.3e %.3e %.3e T %.3e %.3e %.3e\n", qf[0], qf[1],
           qf[2], qt[0], qt[1], qt[2]);
  }
  if (envi("GX_SOLVE", 1)) {
    assert_int_equal(gmls_stokes_solve(st, &in), 0);
    gmls_body_result br;
    gmls_stokes_body(st, 0, &br);
    const double *u, *p;
    gmls_stokes_field(st, &u, &p);
    double em[2][5] = {{0}}, pm = 0, pem = 0, es[2][5] = {{0}};
    int ns[5] = {0};
    for (int i = 0; i < n; i++) {
      double ue[3], pe;
      exact(&ec, cl.pts.x + 3 * i, ue, &pe);
      pm += p[i] / n;
      pem += pe / n;
    }
    for (int i = 0; i < n; i++) {
      double ue[3], pe;
      exact(&ec, cl.pts.x + 3 * i, ue, &pe);
      const double *x = cl.pts.x + 3 * i;
      const double d = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) - ec.a;
      const int kd = gmls_stokes_point_kind(&cl, i);
      const int bin = kd == GMLS_PT_WALL ? 4
                                         : (d < 0.5 * h   ? 0
                                            : d < 1.5 * h ? 1
                                            : d < 3 * h   ? 2
                                                          : 3);
      double eu = 0;
      for (int c = 0; c < 3; c++)
        eu = fmax(eu, fabs(u[3 * i + c] - ue[c]));
      em[0][bin] = fmax(em[0][bin], eu);
      em[1][bin] = fmax(em[1][bin], fabs(p[i] - pm - (pe - pem)));
      es[0][bin] += eu * eu;
      es[1][bin] += pow(p[i] - pm - (pe - pem), 2);
      ns[bin]++;
      if (getenv("GX_DUMP") && kd == GMLS_PT_BODY)
        printf("    surf %d x %.3f %.3f %.3f p %.4f pex %.4f\n", i, x[0], x[1], x[2], p[i] - pm,
               pe - pem);
    }
    gmls_stokes_info info;
    gmls_stokes_get_info(st, &info);
    printf("  solve: V = (%.6f %.6f %.6f) Omega = (%.6f %.6f %.6f) F = (%.4e %.4e %.4e) T = (%.4e "
           "%.4e %.4e)\n",
           br.v[0], br.v[1], br.v[2], br.w[0], br.w[1], br.w[2], br.f[0], br.f[1], br.f[2], br.t[0],
           br.t[1], br.t[2]);
    werr = sqrt(pow(br.w[0] - Wex[0], 2) + pow(br.w[1] - Wex[1], 2) + pow(br.w[2] - Wex[2], 2));
    printf("  err |V - Vex| %.3e |Omega - Wex| %.3e; wall force %.4e %.4e %.4e; time %.1f s\n",
           sqrt(pow(br.v[0] - Vex[0], 2) + pow(br.v[1] - Vex[1], 2) + pow(br.v[2] - Vex[2], 2)),
           sqrt(pow(br.w[0] - Wex[0], 2) + pow(br.w[1] - Wex[1], 2) + pow(br.w[2] - Wex[2], 2)),
           info.wall_force[0], info.wall_force[1], info.wall_force[2], info.time.total);
    printf("  max err u: surf %.2e  <1.5h %.2e  <3h %.2e  far %.2e  wall %.2e\n", em[0][0],
           em[0][1], em[0][2], em[0][3], em[0][4]);
    for (int b = 0; b < 5; b++)
      printf("  rms bin %d (%d pts): u %.2e p %.2e\n", b, ns[b], sqrt(es[0][b] / fmax(1, ns[b])),
             sqrt(es[1][b] / fmax(1, ns[b])));
    printf("  max err p: surf %.2e  <1.5h %.2e  <3h %.2e  far %.2e  wall %.2e\n", em[1][0],
           em[1][1], em[1][2], em[1][3], em[1][4]);
  }
  free(xe);
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
  return werr;
}

static void test_exact(void **state) {
  (void)state;
  if (envi("GX_MMS", 0)) {
    const double hs[] = {1.0 / 6, 1.0 / 8, 1.0 / 10};
    tst_mms_study(envi("GX_M", 3), 3, hs);
    return;
  }
  const int kind = envi("GX_KIND", 0), N = envi("GX_N", 12), m = envi("GX_M", 2);
  const double werr = run_one(kind, N, m);
  /* the ctest run (no GX_ variables): measured 1.2e-3 before the control spheres, see the top */
  if (!getenv("GX_KIND") && !getenv("GX_N") && !getenv("GX_M") && werr >= 0.0)
    assert_true(werr < WERR_BOUND);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_exact),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
