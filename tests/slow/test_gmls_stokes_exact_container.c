/* GMLS Stokes, diagnostic study of a sphere at the centre of a spherical container (label slow;
 * docs/accuracy_cost_gmls_stokes.md, "Container"): sphere of radius a = l R translating along x
 * inside a fixed concentric sphere R = 1/2 (mu = 1).
 *
 * Exact solution (Williams 1915; Haberman & Sayre 1958; Happel & Brenner 1965 §4-21): the Stokes
 * stream function psi = sin^2(theta) f(r), f = A/r + B r + C r^2 + D r^4 (theta from the axis e =
 * e_x), velocity u_r = 2 f cos(theta) / r^2, u_theta = -f' sin(theta) / r, i.e. in Cartesian form
 *   u = cos(theta) (2 f / r^2 - f' / r) x / r + (f' / r) e,
 * with f(a) = a^2 U / 2, f'(a) = a U (rigid translation U e at r = a) and f(R) = f'(R) = 0;
 * pressure p = mu cos(theta) (2 B / r^2 + 20 D r); force on the sphere -8 pi mu B e, so
 * K = B / (3 a U / 4) = (1 - l^5) / (1 - 9/4 l + 5/2 l^3 - 9/4 l^5 + l^6). The test checks this
 * field by finite differences (div u = 0, mu lap u = grad p, to 1e-5 relative) and the boundary
 * values, so the reference does not rest on the recalled formula alone.
 *
 * What it measures (environment variables GC_N (12), GC_M (2), GC_L (0.5), GC_SEED (1),
 * GC_REFINE (refine_h / h, 0 = off), GC_RWIDTH (refine_width / h), GC_GAP, GC_SUPPORT
 * (gmls_stokes_opts.support_scale), GC_ENRICH (gmls_stokes_opts.enrich: 0 none, 1 velocity, 2
 * stokes), GC_EBAND (enrich_band)):
 *  1. the free solve under F = 6 pi mu a e_x: K_h = U0 / V_x against K;
 *  2. mass conservation of the computed field: the net volume flux through planes x = c across the
 *     container (fluid part by GMLS interpolation of u on a polar grid, plus the body's V_x pi
 *     (a^2 - c^2) where the plane cuts it), zero for an incompressible field;
 *  3. the field error point by point against the exact field of the computed V (RMS, by shell);
 *  4. the truncation of each row kind on the exact field (A x_exact - b), the body rows' residual
 *     being the force error of the quadrature on the exact field.
 * Measured (2026-12-17, N = 12, m = 2, l = 0.5, seed 1): K_h = 2.733 (-62.5 %); the computed
 * field carries fluid ALONG with the sphere instead of back through the gap: net flux through
 * x = 0 is +149 % of V pi a^2 (exact 0), field RMS error 80 %; on the exact field the control-
 * sphere force is -1.0 % of the load (not the cause), while the body points' pressure rows are
 * wrong by O(1): their Neumann datum -mu n . curlcurl_h u (one-sided second derivatives on a
 * sphere of radius 3 h) has RMS error 13.0 against RMS n . grad p 21.0 (62 %), and the Neumann fit
 * itself, given the exact datum, leaves 27 % of its terms (86 against 318); the wall rows of the
 * container: 13 % and 11 %. m = 3: K_h = 3.30, flux 119 %, datum part 181 against 501 needed.
 * Boundary treatments tried on this diagnostic (2026-12-17, branch gmlsbc, commits bc3a188 and
 * ba065fd hold the code; docs/accuracy_cost_gmls_stokes.md, "Container"), K_h error at N = 12,
 * m = 2 with surface spacing h / h/2 / h/3 (GC_REFINE 1, 0.5, 0.3333): the default -62.5 / -38.5 /
 * -24.8 % (flux 149 / 97 / 66 %); div_h u = 0 as the boundary pressure row (Henshaw, Kreiss &
 * Reyna 1994) -81 % at h (noise: V_y = 0.24 V_x; with the Laplacian momentum form +607 %); the
 * no-slip identity n . curlcurl w = div_S (d_n w) for the body datum -72.1 / -53.4 / -45.4 %;
 * the datum from div-free fits of degree 4 -53.7 / -26.1 / -10.9 % at 4x the time. m = 3 with the
 * default treatment: -54.7 / -24.6 / -8.9 % (flux 119 / 57 / 21 %; 2.7 / 7.3 / 20.6 s), the best
 * for its cost (tests/slow/test_gmls_stokes_container_refined.c). Every datum estimate on the
 * exact field is 0.38-0.51 of n . grad p at N = 12 and it converges slowly under uniform
 * refinement (RMS error 62 / 51 / 42 % at N = 12 / 18 / 24; walls 13 / 5 / 3 %); a larger
 * support makes it worse (GC_SUPPORT 2.5: 68 %): the one-sided fits reach towards the exact
 * field's singularity at the sphere's centre, only a = 3 h away, so only a finer surface
 * spacing helps.
 * The ctest run (N = 12, m = 2, l = 0.5) asserts the exact field (finite differences, boundary
 * values, K from B), that the plane quadrature conserves the exact field's volume to 1 %, and that
 * the control-sphere force of the exact field is within 2 % of the load (the diagnosis above).  */
#include <stdlib.h>

#include "gmls_stokes_testing.h"

typedef struct cexact {
  double a, R, U, A, B, C, D;
} cexact;

/* Solve the 4 x 4 system M c = rhs (Gaussian elimination with partial pivoting, row major). */
static void solve4(double M[4][4], double rhs[4]) {
  for (int k = 0; k < 4; k++) {
    int pr = k;
    for (int i = k + 1; i < 4; i++)
      if (fabs(M[i][k]) > fabs(M[pr][k])) pr = i;
    for (int j = 0; j < 4; j++) {
      const double t = M[k][j];
      M[k][j] = M[pr][j];
      M[pr][j] = t;
    }
    const double t = rhs[k];
    rhs[k] = rhs[pr];
    rhs[pr] = t;
    for (int i = k + 1; i < 4; i++) {
      const double f = M[i][k] / M[k][k];
      for (int j = k; j < 4; j++)
        M[i][j] -= f * M[k][j];
      rhs[i] -= f * rhs[k];
    }
  }
  for (int k = 3; k >= 0; k--) {
    for (int j = k + 1; j < 4; j++)
      rhs[k] -= M[k][j] * rhs[j];
    rhs[k] /= M[k][k];
  }
}

/* f(a) = a^2 U / 2, f'(a) = a U, f(R) = f'(R) = 0 for (A, B, C, D). */
static void cexact_init(cexact *e, double a, double R, double U) {
  double M[4][4] = {{1 / a, a, a * a, pow(a, 4)},
                    {-1 / (a * a), 1, 2 * a, 4 * a * a * a},
                    {1 / R, R, R * R, pow(R, 4)},
                    {-1 / (R * R), 1, 2 * R, 4 * R * R * R}};
  double rhs[4] = {0.5 * a * a * U, a * U, 0.0, 0.0};
  solve4(M, rhs);
  *e = (cexact){a, R, U, rhs[0], rhs[1], rhs[2], rhs[3]};
}

static void cexact_eval(const cexact *e, const double x[3], double u[3], double *p) {
  const double r = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), ct = x[0] / r;
  const double f = e->A / r + e->B * r + e->C * r * r + e->D * pow(r, 4);
  const double fp = -e->A / (r * r) + e->B + 2 * e->C * r + 4 * e->D * r * r * r;
  const double s = ct * (2 * f / (r * r) - fp / r) / r;
  for (int c = 0; c < 3; c++)
    u[c] = s * x[c] + (c == 0 ? fp / r : 0.0);
  if (p) *p = ct * (2 * e->B / (r * r) + 20 * e->D * r);
}

static int envi(const char *k, int d) {
  const char *s = getenv(k);
  return s ? atoi(s) : d;
}
static double envd(const char *k, double d) {
  const char *s = getenv(k);
  return s ? atof(s) : d;
}

/* The exact field is a Stokes flow with the stated boundary values (finite differences). */
static void chectst_container_k_exact(const cexact *e) {
  const double pts[3][3] = {{0.31, 0.12, -0.07}, {-0.2, 0.25, 0.1}, {0.05, -0.1, 0.33}};
  const double hh = 1e-4;
  for (int q = 0; q < 3; q++) {
    double lap[3] = {0}, gp[3], dv = 0.0, u0[3], p0;
    cexact_eval(e, pts[q], u0, &p0);
    for (int k = 0; k < 3; k++) {
      double xp[3], xm[3], up[3], um[3], pp, pm;
      memcpy(xp, pts[q], sizeof(xp));
      memcpy(xm, pts[q], sizeof(xm));
      xp[k] += hh;
      xm[k] -= hh;
      cexact_eval(e, xp, up, &pp);
      cexact_eval(e, xm, um, &pm);
      for (int c = 0; c < 3; c++)
        lap[c] += (up[c] - 2 * u0[c] + um[c]) / (hh * hh);
      gp[k] = (pp - pm) / (2 * hh);
      dv += (up[k] - um[k]) / (2 * hh);
    }
    const double scale = fabs(gp[0]) + fabs(gp[1]) + fabs(gp[2]);
    for (int c = 0; c < 3; c++)
      assert_true(fabs(lap[c] - gp[c]) < 1e-5 * scale);
    assert_true(fabs(dv) < 1e-6 * scale);
  }
  const double on_a[3] = {0.0, 0.6 * e->a, 0.8 * e->a}, on_R[3] = {0.6 * e->R, 0.0, 0.8 * e->R};
  double u[3];
  cexact_eval(e, on_a, u, NULL);
  assert_true(fabs(u[0] - e->U) < 1e-12 && fabs(u[1]) < 1e-12 && fabs(u[2]) < 1e-12);
  cexact_eval(e, on_R, u, NULL);
  assert_true(fabs(u[0]) < 1e-12 && fabs(u[1]) < 1e-12 && fabs(u[2]) < 1e-12);
}

typedef struct cresult {
  double kh, kerr, flux_max, flux_exact_max, urms, tr_body;
} cresult;

static void run(cresult *out) {
  const int N = envi("GC_N", 12), m = envi("GC_M", 2), seed = envi("GC_SEED", 1);
  const double l = envd("GC_L", 0.5), R = 0.5, a = l * R, h = 1.0 / N, mu = 1.0;
  susp_ctx *ctx = susp_test_ctx();
  tst_container sc;
  tst_container_init(ctx, R, a, &sc);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = h;
  co.seed = (unsigned)seed;
  co.gap = envd("GC_GAP", co.gap);
  if (envd("GC_REFINE", 0.0) > 0.0) {
    co.refine_h = envd("GC_REFINE", 0.0) * h;
    co.refine_width = envd("GC_RWIDTH", 3.0) * h;
  }
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &sc.box, &sc.body, 1, &co, &cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = m;
  o.support_scale = envd("GC_SUPPORT", o.support_scale);
  o.kernel_power = envi("GC_KPOW", o.kernel_power);
  o.bc_degree = envi("GC_BCDEG", o.bc_degree);
  o.bc_kernel_power = envi("GC_BCKPOW", o.bc_kernel_power);
  o.enrich = (gmls_enrich_mode)envi("GC_ENRICH", o.enrich);
  o.enrich_band = envd("GC_EBAND", o.enrich_band);
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  assert_int_equal(gmls_stokes_setup(st, &cl, &sc.body, 1, &o), 0);
  gmls_body_input in;
  memset(&in, 0, sizeof(in));
  in.f[0] = 6.0 * M_PI * mu * a;
  assert_int_equal(gmls_stokes_solve(st, &in), 0);
  gmls_body_result res;
  assert_int_equal(gmls_stokes_body(st, 0, &res), 0);
  gmls_stokes_info info;
  gmls_stokes_get_info(st, &info);
  const double K = tst_container_k_exact(l), V = res.v[0];
  out->kh = 1.0 / V;
  out->kerr = out->kh / K - 1.0;
  printf("container l = %.2f N = %d m = %d seed %d: points %d (fluid %d, wall %d, surface %d), "
         "K_h = %.4f (exact %.4f, %+.1f %%), V = (%.5f, %.1e, %.1e), %.1f s\n",
         l, N, m, seed, info.npoints, info.nfluid, info.nwall, info.nsurface, out->kh, K,
         100.0 * out->kerr, V, res.v[1], res.v[2], info.time.total);
  const double *uh, *ph;
  gmls_stokes_field(st, &uh, &ph);

  /* 2. volume flux through planes x = c: polar grid (nr x nphi, midpoint) on the disc r < Rc,
   * the part inside the body left to the body's V_x pi (a^2 - c^2) */
  {
    enum { NC = 9 };
    const int nr = 24, nph = 48;
    const int nt = NC * nr * nph;
    double *tx = NULL, *tw = NULL;
    assert_int_equal(susp_calloc(ctx, (size_t)nt * 3, sizeof(double), &tx), 0);
    assert_int_equal(susp_calloc(ctx, (size_t)nt, sizeof(double), &tw), 0);
    double cs[NC];
    for (int ic = 0; ic < NC; ic++) {
      cs[ic] = -0.4 + 0.1 * ic;
      const double c = cs[ic], Rc = sqrt(R * R - c * c);
      const double rin = fabs(c) < a ? sqrt(a * a - c * c) : 0.0;
      for (int i = 0; i < nr; i++)
        for (int j = 0; j < nph; j++) {
          const int q = (ic * nr + i) * nph + j;
          const double rr = rin + (Rc - rin) * (i + 0.5) / nr, phi = 2 * M_PI * (j + 0.5) / nph;
          tx[3 * q] = c;
          tx[3 * q + 1] = rr * cos(phi);
          tx[3 * q + 2] = rr * sin(phi);
          tw[q] = rr * (Rc - rin) / nr * 2 * M_PI / nph;
        }
    }
    gmls_params pv;
    assert_int_equal(gmls_params_default(3, GMLS_BASIS_DIVFREE, m, &pv), 0);
    pv.k = (int)ceil(pv.k * o.support_scale);
    const gmls_op va = GMLS_OP_VALUE;
    gmls_stencils *sv = NULL;
    assert_int_equal(gmls_stencils_compute(ctx, &pv, &cl.pts, nt, tx, &va, 1, &sv), 0);
    const gmls_csr *g = gmls_stencils_op(sv, GMLS_OP_VALUE);
    cexact ev;
    cexact_init(&ev, a, R, V);
    out->flux_max = out->flux_exact_max = 0.0;
    for (int ic = 0; ic < NC; ic++) {
      double fl = 0.0, fe = 0.0;
      for (int i = 0; i < nr * nph; i++) {
        const int q = ic * nr * nph + i;
        double ux = 0.0, ue[3];
        for (int e = g->rowptr[3 * q]; e < g->rowptr[3 * q + 1]; e++)
          ux += g->val[e] * uh[3 * (g->col[e] / 3) + g->col[e] % 3];
        cexact_eval(&ev, tx + 3 * q, ue, NULL);
        fl += tw[q] * ux;
        fe += tw[q] * ue[0];
      }
      const double c = cs[ic], fb = fabs(c) < a ? V * M_PI * (a * a - c * c) : 0.0;
      printf("  plane x = %+.2f: fluid flux %+.3e (exact field %+.3e), body %+.3e, net %+.3e "
             "(%.1f %% of V pi a^2)\n",
             c, fl, fe, fb, fl + fb, 100.0 * (fl + fb) / (V * M_PI * a * a));
      out->flux_max = fmax(out->flux_max, fabs(fl + fb) / (V * M_PI * a * a));
      out->flux_exact_max = fmax(out->flux_exact_max, fabs(fe + fb) / (V * M_PI * a * a));
    }
    gmls_stencils_destroy(&sv);
    susp_free(&tx);
    susp_free(&tw);
  }

  /* 3. the field against the exact field of the computed V, by shell */
  {
    cexact ev;
    cexact_init(&ev, a, R, V);
    enum { NS = 4 };
    double se[NS] = {0}, sn[NS] = {0}, pe = 0.0, pn = 0.0, pm = 0.0, pme = 0.0;
    int cnt[NS] = {0};
    for (int i = 0; i < cl.pts.n; i++) {
      pm += ph[i];
      double ue[3], pex;
      cexact_eval(&ev, cl.pts.x + 3 * i, ue, &pex);
      pme += pex;
    }
    pm /= cl.pts.n;
    pme /= cl.pts.n;
    for (int i = 0; i < cl.pts.n; i++) {
      const double *x = cl.pts.x + 3 * i, r = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
      double ue[3], pex;
      cexact_eval(&ev, x, ue, &pex);
      const int s = (int)fmin(NS - 1, fmax(0.0, floor(NS * (r - a) / (R - a + 1e-12))));
      for (int c = 0; c < 3; c++) {
        se[s] += (uh[3 * i + c] - ue[c]) * (uh[3 * i + c] - ue[c]);
        sn[s] += ue[c] * ue[c];
      }
      cnt[s]++;
      pe += (ph[i] - pm - pex + pme) * (ph[i] - pm - pex + pme);
      pn += (pex - pme) * (pex - pme);
    }
    double et = 0.0, nt = 0.0;
    for (int s = 0; s < NS; s++) {
      printf("  shell %d (r - a in [%.3f, %.3f], %d points): u RMS error / RMS u = %.3e\n", s,
             s * (R - a) / NS, (s + 1) * (R - a) / NS, cnt[s], sqrt(se[s] / fmax(sn[s], 1e-300)));
      et += se[s];
      nt += sn[s];
    }
    out->urms = sqrt(et / nt);
    printf("  all points: u RMS error / RMS u = %.3e, p RMS error / RMS p = %.3e\n", out->urms,
           sqrt(pe / pn));
  }

  /* 4. truncation on the exact field for U = 1/K (the load's exact velocity) */
  {
    cexact ev;
    cexact_init(&ev, a, R, 1.0 / K);
    const gmls_linsys *sys = gmls_stokes_system(st);
    double *xe = NULL;
    assert_int_equal(susp_calloc(ctx, (size_t)sys->nglobal, sizeof(double), &xe), 0);
    double pmean = 0.0;
    for (int i = 0; i < cl.pts.n; i++) {
      cexact_eval(&ev, cl.pts.x + 3 * i, xe + 4 * i, xe + 4 * i + 3);
      pmean += xe[4 * i + 3];
    }
    for (int i = 0; i < cl.pts.n; i++)
      xe[4 * i + 3] -= pmean / cl.pts.n;
    xe[4 * cl.pts.n] = 1.0 / K; /* V_x; Omega = 0; lambda = 0 */
    double rmax[6] = {0}, rrms[6] = {0};
    int rcnt[6] = {0};
    double spl[2][8] = {{0}};
    const char *kinds[6] = {"fluid momentum", "fluid pressure", "wall pressure",
                            "body pressure",  "body loads",     "other"};
    for (int r = 0; r < sys->nlocal; r++) {
      double v = -sys->rhs[r];
      for (long long e = sys->rowptr[r]; e < sys->rowptr[r + 1]; e++)
        v += sys->val[e] * xe[sys->col[e]];
      const long long g = sys->row0 + r;
      int kind = 5;
      if (g < 4LL * cl.pts.n) {
        const int i = (int)(g / 4), c = (int)(g % 4);
        const gmls_point_kind pk = gmls_stokes_point_kind(&cl, i);
        if (pk == GMLS_PT_FLUID)
          kind = c < 3 ? 0 : 1;
        else if (c == 3)
          kind = pk == GMLS_PT_WALL ? 2 : 3;
        else
          kind = 5;
      } else if (g < 4LL * cl.pts.n + 6) {
        kind = 4;
        printf("  body row %lld on the exact field: %+.4e (load %.4e)\n", g - 4LL * cl.pts.n, v,
               in.f[0]);
        if (g == 4LL * cl.pts.n) out->tr_body = v / in.f[0];
      }
      if (kind == 2 || kind == 3) { /* split: the fit of p with the exact datum, and the datum */
        const int i = (int)(g / 4);
        const double *xi = cl.pts.x + 3 * i, *n = cl.pts.normal + 3 * i, hh = 1e-6;
        double gex = 0.0, pp = 0.0, pu = 0.0, beta = 0.0, sabs = 0.0;
        for (int k = 0; k < 3; k++) {
          double xp[3], xm[3], uu[3], qp, qm;
          memcpy(xp, xi, sizeof(xp));
          memcpy(xm, xi, sizeof(xm));
          xp[k] += hh;
          xm[k] -= hh;
          cexact_eval(&ev, xp, uu, &qp);
          cexact_eval(&ev, xm, uu, &qm);
          gex += n[k] * (qp - qm) / (2 * hh);
        }
        for (long long e = sys->rowptr[r]; e < sys->rowptr[r + 1]; e++) {
          const long long cc = sys->col[e];
          if (cc < 4LL * cl.pts.n && cc % 4 == 3) {
            pp += sys->val[e] * xe[cc];
            sabs += fabs(sys->val[e] * xe[cc]);
          } else if (cc < 4LL * cl.pts.n)
            pu += sys->val[e] * xe[cc];
        }
        /* beta from the row's velocity part on u = e_c (x_{c+1})^2 (div free, reproduced by
         * either basis, curlcurl u = -2 e_c): -beta mu n . curlcurl u = 2 beta mu n_c */
        int cm = 0;
        for (int k = 1; k < 3; k++)
          if (fabs(n[k]) > fabs(n[cm])) cm = k;
        double up = 0.0;
        for (long long e = sys->rowptr[r]; e < sys->rowptr[r + 1]; e++) {
          const long long cc = sys->col[e];
          if (cc < 4LL * cl.pts.n && cc % 4 == cm) {
            const double yv = cl.pts.x[3 * (cc / 4) + (cm + 1) % 3];
            up += sys->val[e] * yv * yv;
          }
        }
        beta = up / (2.0 * n[cm]);
        const double gh = pu / beta; /* the Neumann datum -mu n . curlcurl_h u of the row */
        spl[kind - 2][5] += (gh - gex) * (gh - gex);
        spl[kind - 2][6] += (pp + beta * gex) * (pp + beta * gex);
        spl[kind - 2][7] += beta * gex * beta * gex;
        if (kind == 3 && i % 10 == 0)
          printf("    body point %d: g_h %+.3e, exact n.grad p %+.3e, beta %.3e, fit residual with "
                 "the exact datum %+.3e (pressure part %+.3e)\n",
                 i, gh, gex, beta, pp + beta * gex, pp);
        const int s2 = kind - 2;
        spl[s2][0] += (pp + pu) * (pp + pu);
        spl[s2][1] += pp * pp;
        spl[s2][2] += pu * pu;
        spl[s2][3] += sabs * sabs;
        spl[s2][4] += gex * gex;
      }
      rmax[kind] = fmax(rmax[kind], fabs(v));
      rrms[kind] += v * v;
      rcnt[kind]++;
    }
    for (int s2 = 0; s2 < 2; s2++)
      if (rcnt[2 + s2])
        printf("  %s pressure rows: RMS residual %.3e = pressure part %.3e + velocity (Neumann "
               "datum) part %.3e; RMS sum |alpha p| %.3e; RMS exact n.grad p %.3e\n",
               s2 ? "body" : "wall", sqrt(spl[s2][0] / rcnt[2 + s2]),
               sqrt(spl[s2][1] / rcnt[2 + s2]), sqrt(spl[s2][2] / rcnt[2 + s2]),
               sqrt(spl[s2][3] / rcnt[2 + s2]), sqrt(spl[s2][4] / rcnt[2 + s2]));
    for (int s2 = 0; s2 < 2; s2++)
      if (rcnt[2 + s2])
        printf("  %s pressure rows: RMS (g_h - n.grad p) %.3e against RMS n.grad p %.3e; RMS fit "
               "residual with the exact datum %.3e against RMS beta n.grad p %.3e\n",
               s2 ? "body" : "wall", sqrt(spl[s2][5] / rcnt[2 + s2]),
               sqrt(spl[s2][4] / rcnt[2 + s2]), sqrt(spl[s2][6] / rcnt[2 + s2]),
               sqrt(spl[s2][7] / rcnt[2 + s2]));
    for (int k = 0; k < 6; k++)
      if (rcnt[k])
        printf("  truncation %-15s: max %.3e, RMS %.3e (%d rows)\n", kinds[k], rmax[k],
               sqrt(rrms[k] / rcnt[k]), rcnt[k]);
    printf("  force row on the exact field / F: %+.3e (a K error of this size if the field were "
           "exact)\n",
           out->tr_body);
    susp_free(&xe);
  }
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  susp_ctx_destroy(&ctx);
}

static void test_exact_container(void **state) {
  (void)state;
  const double l = envd("GC_L", 0.5);
  cexact e;
  cexact_init(&e, l * 0.5, 0.5, 1.0);
  chectst_container_k_exact(&e);
  assert_true(fabs(e.B / (0.75 * e.a) / tst_container_k_exact(l) - 1.0) < 1e-12);
  cresult r;
  run(&r);
  assert_true(isfinite(r.kh));
  /* the plane quadrature conserves the exact field's volume (measured 0.2 % at N = 12) */
  assert_true(r.flux_exact_max < 1e-2);
  /* the control-sphere force of the exact field is within 2 % of the load (measured -1.03 % at
   * N = 12, m = 2): the force quadrature is not what makes K_h wrong */
  if (envi("GC_N", 12) >= 12) assert_true(fabs(r.tr_body) < 2e-2);
  printf("K_h error %+.1f %%, max net flux %.1f %% of V pi a^2 (exact field %.2f %%), field RMS "
         "error %.2f\n",
         100.0 * r.kerr, 100.0 * r.flux_max, 100.0 * r.flux_exact_max, r.urms);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_exact_container),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
