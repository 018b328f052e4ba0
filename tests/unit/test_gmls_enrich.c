/* GMLS enrichment with the Stokes singularities of a sphere (gmls.h gmls_enrich, gmls/enrich.c):
 * the enriched weights reproduce the singular fields exactly, the same way the polynomial bases
 * reproduce polynomials (tests/unit/test_gmls_reproduction.c). The reference derivatives are
 * written out here by hand from the textbook forms (Kim & Karrila 1991, ch. 2 and 4; Pozrikidis
 * 1992, sec. 2.2), independently of enrich.c's pairing rule.
 * - Stokeslet S_ik = delta_ik / r + r_i r_k / r^3; d_j S_ik = (-delta_ik r_j + delta_ij r_k +
 *   delta_jk r_i) / r^3 - 3 r_i r_j r_k / r^5; lap S_ik = 2 delta_ik / r^3 - 6 r_i r_k / r^5.
 * - Dipole D_ik = 3 r_i r_k / r^5 - delta_ik / r^3; d_j D_ik = 3 (delta_ik r_j + delta_ij r_k +
 *   delta_jk r_i) / r^5 - 15 r_i r_j r_k / r^7; lap D = 0.
 * - Stresslet T_i = r_i q / r^5 with q = r . E r (E symmetric traceless); d_j T_i = delta_ij q /
 *   r^5 + 2 r_i (E r)_j / r^5 - 5 r_i r_j q / r^7; lap T_i = 2 Q_i (its pressure is 2 mu q / r^5:
 *   Batchelor 1967's -5/2 a^3 q x / r^5 with p = -5 mu a^3 q / r^5).
 * - Quadrupole Q_i = d_i (q / r^5) = 2 (E r)_i / r^5 - 5 q r_i / r^7; d_j Q_i = 2 E_ij / r^5 -
 *   10 ((E r)_i r_j + (E r)_j r_i) / r^7 - 5 q delta_ij / r^7 + 35 q r_i r_j / r^9; lap Q = 0.
 * - Pressures r_k / r^3 (gradient delta_jk / r^3 - 3 r_j r_k / r^5) and q / r^5 (gradient Q_j),
 *   both harmonic.
 * Scene: a sphere of radius a = 0.3 at X = (0.05, -0.02, 0.03) in a jittered lattice of spacing
 * 0.1 on [-1, 1]^3 with the points inside r < a + 0.05 removed; targets all points with
 * r < a + 0.3 (the band). The field is u = 0.75 a S e + 0.25 a^3 D e (e = (1, 2, -1) / sqrt 6;
 * the translating sphere, Stokes 1851) + a linear flow (held by the degree-2 basis) +
 * 0.5 a^2 T + 0.3 a^4 Q (a sphere in a strain has both, Batchelor 1967). The tolerance 1e-8
 * (relative to the largest exact value, the weights' scale 1/h^2 included) is round-off of
 * local problems of condition ~1e5; without the enrichment the same stencils are off by 1e-2
 * and more, which the test also asserts, so it can tell the two apart.
 * Line centres (prolate spheroids, the line singularities of Chwang & Wu 1975 in gmls/enrich.c):
 * test_line_* check the Gauss-Legendre rule, that every line function is a Stokes flow with its
 * pressure (divergence, Laplacian = pressure gradient), the c -> 0 limit (the point functions),
 * the derivatives against central differences, the node count against 256 nodes on the surface
 * (a / b = 2 and 4), and the band test's distance to the spheroid. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gmls.h"
#include "gmls_impl.h" /* gmls_enrich_select: which centres enrich a target */
#include "susp_test.h"

static const double XC[3] = {0.05, -0.02, 0.03};
static const double A = 0.3;
static const double E[3][3] = {{0.3, 0.1, -0.2}, {0.1, -0.5, 0.25}, {-0.2, 0.25, 0.2}};

typedef struct scene {
  susp_ctx *ctx;
  gmls_cloud cl;
  int nt;
  double *tx; /* [nt][3] */
} scene;

static double kd(int i, int j) {
  return i == j ? 1.0 : 0.0;
}

/* u_i, d_j u_i (g[i][j]) and lap u_i of the test field at x (physical). */
static void field(const double *x, double u[3], double g[3][3], double lap[3]) {
  const double s6 = sqrt(6.0), e[3] = {1.0 / s6, 2.0 / s6, -1.0 / s6};
  const double L[3][3] = {{0.1, 0.2, 0.0}, {-0.3, 0.0, 0.1}, {0.05, 0.4, -0.1}}; /* trace 0 */
  double r[3];
  for (int k = 0; k < 3; k++)
    r[k] = x[k] - XC[k];
  const double R = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  const double R3 = R * R * R, R5 = R3 * R * R, R7 = R5 * R * R;
  const double cs = 0.75 * A, cd = 0.25 * A * A * A;
  for (int i = 0; i < 3; i++) {
    u[i] = lap[i] = 0.0;
    for (int j = 0; j < 3; j++)
      g[i][j] = L[i][j];
    for (int j = 0; j < 3; j++)
      u[i] += L[i][j] * x[j];
    for (int k = 0; k < 3; k++) {
      u[i] += e[k] * (cs * (kd(i, k) / R + r[i] * r[k] / R3) +
                      cd * (3.0 * r[i] * r[k] / R5 - kd(i, k) / R3));
      lap[i] += e[k] * cs * (2.0 * kd(i, k) / R3 - 6.0 * r[i] * r[k] / R5);
      for (int j = 0; j < 3; j++)
        g[i][j] += e[k] * (cs * ((-kd(i, k) * r[j] + kd(i, j) * r[k] + kd(j, k) * r[i]) / R3 -
                                 3.0 * r[i] * r[j] * r[k] / R5) +
                           cd * (3.0 * (kd(i, k) * r[j] + kd(i, j) * r[k] + kd(j, k) * r[i]) / R5 -
                                 15.0 * r[i] * r[j] * r[k] / R7));
    }
  }
  double Er[3] = {0, 0, 0}, q = 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      Er[i] += E[i][j] * r[j];
  for (int i = 0; i < 3; i++)
    q += r[i] * Er[i];
  const double R9 = R7 * R * R, ct = 0.5 * A * A, cq = 0.3 * A * A * A * A;
  for (int i = 0; i < 3; i++) {
    const double Qi = 2.0 * Er[i] / R5 - 5.0 * q * r[i] / R7;
    u[i] += ct * r[i] * q / R5 + cq * Qi;
    lap[i] += ct * 2.0 * Qi;
    for (int j = 0; j < 3; j++)
      g[i][j] += ct * (kd(i, j) * q / R5 + 2.0 * r[i] * Er[j] / R5 - 5.0 * r[i] * r[j] * q / R7) +
                 cq * (2.0 * E[i][j] / R5 - 10.0 * (Er[i] * r[j] + Er[j] * r[i]) / R7 -
                       5.0 * q * kd(i, j) / R7 + 35.0 * q * r[i] * r[j] / R9);
  }
}

/* Pressure p = r_0 / r^3 + 0.02 q / r^5 + 0.2 x_1 and its gradient. */
static double pressure(const double *x, double gp[3]) {
  double r[3], Er[3] = {0, 0, 0}, q = 0.0;
  for (int k = 0; k < 3; k++)
    r[k] = x[k] - XC[k];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      Er[i] += E[i][j] * r[j];
  for (int i = 0; i < 3; i++)
    q += r[i] * Er[i];
  const double R = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]), R3 = R * R * R, R5 = R3 * R * R;
  for (int j = 0; j < 3; j++)
    gp[j] = kd(j, 0) / R3 - 3.0 * r[j] * r[0] / R5 + (j == 1 ? 0.2 : 0.0) +
            0.02 * (2.0 * Er[j] / R5 - 5.0 * q * r[j] / (R5 * R * R));
  return r[0] / R3 + 0.02 * q / R5 + 0.2 * x[1];
}

static void scene_make(scene *s) {
  s->ctx = susp_test_ctx();
  const int np[3] = {20, 20, 20};
  const double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
  gmls_cloud all;
  assert_int_equal(gmls_cloud_jittered(s->ctx, 3, np, lo, hi, 0.3, 5, &all), 0);
  memset(&s->cl, 0, sizeof(s->cl));
  s->cl.dim = 3;
  s->cl.x = malloc(sizeof(double) * 3 * (size_t)all.n);
  s->tx = malloc(sizeof(double) * 3 * (size_t)all.n);
  assert_non_null(s->cl.x);
  assert_non_null(s->tx);
  s->nt = 0;
  for (int i = 0; i < all.n; i++) {
    const double *x = all.x + 3 * (size_t)i;
    const double r = sqrt((x[0] - XC[0]) * (x[0] - XC[0]) + (x[1] - XC[1]) * (x[1] - XC[1]) +
                          (x[2] - XC[2]) * (x[2] - XC[2]));
    if (r < A + 0.05) continue;
    memcpy(s->cl.x + 3 * (size_t)s->cl.n++, x, sizeof(double) * 3);
    if (r < A + 0.3) memcpy(s->tx + 3 * (size_t)s->nt++, x, sizeof(double) * 3);
  }
  gmls_cloud_free(&all);
}

static void scene_free(scene *s) {
  free(s->tx);
  free(s->cl.x);
  s->cl.x = NULL;
  susp_ctx_destroy(&s->ctx);
}

static double row_apply(const gmls_csr *a, int row, const double *data) {
  double v = 0.0;
  for (int e = a->rowptr[row]; e < a->rowptr[row + 1]; e++)
    v += a->val[e] * data[a->col[e]];
  return v;
}

/* Largest error of grad u and curl curl u = -lap u on the div-free basis, relative to the
 * largest exact value of each. */
static void divfree_errors(scene *s, const gmls_enrich *en, double *eg, double *ec) {
  gmls_params p;
  assert_int_equal(gmls_params_default(3, GMLS_BASIS_DIVFREE, 2, &p), 0);
  p.enrich = en;
  const gmls_op ops[2] = {GMLS_OP_GRAD, GMLS_OP_CURLCURL};
  gmls_stencils *st = NULL;
  assert_int_equal(gmls_stencils_compute(s->ctx, &p, &s->cl, s->nt, s->tx, ops, 2, &st), 0);
  double *u = malloc(sizeof(double) * 3 * (size_t)s->cl.n);
  assert_non_null(u);
  for (int i = 0; i < s->cl.n; i++) {
    double g[3][3], l[3];
    field(s->cl.x + 3 * (size_t)i, u + 3 * (size_t)i, g, l);
  }
  const gmls_csr *G = gmls_stencils_op(st, GMLS_OP_GRAD),
                 *C = gmls_stencils_op(st, GMLS_OP_CURLCURL);
  double dg = 0, mg = 0, dc = 0, mc = 0;
  for (int t = 0; t < s->nt; t++) {
    double uu[3], g[3][3], l[3];
    field(s->tx + 3 * (size_t)t, uu, g, l);
    for (int i = 0; i < 3; i++) {
      for (int j = 0; j < 3; j++) { /* row o = l * 3 + k: d_k u_l */
        dg = fmax(dg, fabs(row_apply(G, t * 9 + i * 3 + j, u) - g[i][j]));
        mg = fmax(mg, fabs(g[i][j]));
      }
      dc = fmax(dc, fabs(row_apply(C, t * 3 + i, u) + l[i]));
      mc = fmax(mc, fabs(l[i]));
    }
  }
  *eg = dg / mg;
  *ec = dc / mc;
  printf("  div-free m = 2 %s: max cond %.2e, grad error %.2e, curlcurl error %.2e\n",
         en ? "enriched" : "plain   ", gmls_stencils_max_cond(st), *eg, *ec);
  free(u);
  gmls_stencils_destroy(&st);
}

static void test_enrich_divfree(void **state) {
  (void)state;
  scene s;
  scene_make(&s);
  const gmls_enrich en = {1, XC, &A, 0.31, 1, 0, NULL, NULL, 0, NULL};
  double eg, ec, pg, pc;
  divfree_errors(&s, &en, &eg, &ec);
  divfree_errors(&s, NULL, &pg, &pc);
  assert_true(eg < 1e-8 && ec < 1e-8);
  assert_true(pg > 1e-2 && pc > 1e-2); /* the plain fits cannot follow the field */
  scene_free(&s);
}

/* Scalar gradient and the staggered Laplacian of the Stokeslet pressure (harmonic: lap = 0,
 * measured against the largest |grad p| / h, the scale of the Laplacian's weights on p). */
static void test_enrich_pressure(void **state) {
  (void)state;
  scene s;
  scene_make(&s);
  const gmls_enrich en = {1, XC, &A, 0.31, 1, 0, NULL, NULL, 0, NULL};
  double *p = malloc(sizeof(double) * (size_t)s.cl.n);
  assert_non_null(p);
  double gp[3];
  for (int i = 0; i < s.cl.n; i++)
    p[i] = pressure(s.cl.x + 3 * (size_t)i, gp);
  /* the staggered basis needs targets at source points: the targets are copies of them */
  for (int pass = 0; pass < 2; pass++) {
    gmls_params ps, pl;
    assert_int_equal(gmls_params_default(3, GMLS_BASIS_SCALAR, 2, &ps), 0);
    assert_int_equal(gmls_params_default(3, GMLS_BASIS_STAGGERED, 2, &pl), 0);
    ps.enrich = pl.enrich = pass == 0 ? &en : NULL;
    const gmls_op gr = GMLS_OP_GRAD, sl = GMLS_OP_STAG_LAPLACIAN;
    gmls_stencils *a = NULL, *b = NULL;
    assert_int_equal(gmls_stencils_compute(s.ctx, &ps, &s.cl, s.nt, s.tx, &gr, 1, &a), 0);
    assert_int_equal(gmls_stencils_compute(s.ctx, &pl, &s.cl, s.nt, s.tx, &sl, 1, &b), 0);
    const gmls_csr *G = gmls_stencils_op(a, GMLS_OP_GRAD), *L = gmls_stencils_op(b, sl);
    double dg = 0, mg = 0, dl = 0;
    for (int t = 0; t < s.nt; t++) {
      pressure(s.tx + 3 * (size_t)t, gp);
      for (int j = 0; j < 3; j++) {
        dg = fmax(dg, fabs(row_apply(G, t * 3 + j, p) - gp[j]));
        mg = fmax(mg, fabs(gp[j]));
      }
      dl = fmax(dl, fabs(row_apply(L, t, p)));
    }
    dg /= mg;
    dl /= mg / 0.1;
    printf("  pressure %s: grad error %.2e, staggered Laplacian %.2e (of max |grad p| / h)\n",
           pass == 0 ? "enriched" : "plain   ", dg, dl);
    if (pass == 0)
      assert_true(dg < 1e-8 && dl < 1e-8);
    else
      assert_true(dg > 1e-2 && dl > 1e-2);
    gmls_stencils_destroy(&a);
    gmls_stencils_destroy(&b);
  }
  free(p);
  scene_free(&s);
}

/* A basis without enrichment functions is an input error. */
static void test_enrich_bad_basis(void **state) {
  (void)state;
  scene s;
  scene_make(&s);
  const gmls_enrich en = {1, XC, &A, 0.31, 1, 0, NULL, NULL, 0, NULL};
  gmls_params p;
  assert_int_equal(gmls_params_default(3, GMLS_BASIS_VECTOR, 2, &p), 0);
  p.enrich = &en;
  const gmls_op gr = GMLS_OP_GRAD;
  gmls_stencils *st = NULL;
  assert_int_equal(gmls_stencils_compute(s.ctx, &p, &s.cl, s.nt, s.tx, &gr, 1, &st),
                   SUSP_ERR_INPUT);
  assert_null(st);
  scene_free(&s);
}

/* gmls_enrich_select on two spheres of radius 0.5 at x = -1 and x = +1, band 1 (open set): the
 * surface distances |y - X_c| - a_c worked by hand. y = (0.2, 0, 0): 0.7 and 0.3, both in the band:
 * all centres {0, 1}, nearest {1}; y = 0: 0.5 and 0.5, a tie: nearest {0, 1} (both, so that a
 * target on a plane of symmetry is enriched symmetrically);
 * y = (3, 0, 0): 3.5 and 1.5, neither: none in both modes. */
static void test_enrich_select(void **state) {
  (void)state;
  const double X2[6] = {-1, 0, 0, 1, 0, 0}, A2[2] = {0.5, 0.5};
  gmls_enrich en = {2, X2, A2, 1.0, 0, 0, NULL, NULL, 0, NULL};
  const double y0[3] = {0.2, 0, 0}, y1[3] = {0, 0, 0}, y2[3] = {3, 0, 0};
  int c[GMLS_ENRICH_MAXC];
  assert_int_equal(gmls_enrich_select(&en, NULL, y0, c), 2);
  assert_int_equal(c[0], 0);
  assert_int_equal(c[1], 1);
  assert_int_equal(gmls_enrich_select(&en, NULL, y2, c), 0);
  en.nearest = 1;
  assert_int_equal(gmls_enrich_select(&en, NULL, y0, c), 1);
  assert_int_equal(c[0], 1);
  assert_int_equal(gmls_enrich_select(&en, NULL, y1, c), 2);
  assert_int_equal(c[0], 0);
  assert_int_equal(c[1], 1);
  assert_int_equal(gmls_enrich_select(&en, NULL, y2, c), 0);
  assert_int_equal(gmls_enrich_select(NULL, NULL, y0, c), 0);
}

/* ---- line centres (prolate spheroids, gmls/enrich.c) ---------------------------------------
 * A spheroid of semi-axes a = 2 b (b = 0.5) about XL, axis AX (not along a coordinate axis). */
static const double XL[3] = {0.1, -0.2, 0.05};

static void unit_axis(double ax[3]) {
  const double v[3] = {0.3, -0.5, 0.8}, n = sqrt(0.09 + 0.25 + 0.64);
  for (int k = 0; k < 3; k++)
    ax[k] = v[k] / n;
}

typedef struct line_centre {
  double a, cf, ax[3], *tw;
  gmls_enrich en;
} line_centre;

static void line_make(susp_ctx *ctx, line_centre *l, double a, double b, int nq) {
  l->a = a;
  l->cf = sqrt(a * a - b * b);
  unit_axis(l->ax);
  l->tw = malloc(sizeof(double) * 2 * (size_t)nq);
  assert_non_null(l->tw);
  assert_int_equal(gmls_enrich_line_rule(ctx, nq, l->tw), 0);
  l->en = (gmls_enrich){1, XL, &l->a, 1.0, 1, 0, l->ax, &l->cf, nq, l->tw};
}

/* A point at distance d outside the spheroid (a, b) along the normal at the surface point of
 * axial coordinate z = s a (|s| <= 1) and azimuth phi, relative to the centre: the surface point
 * (z, rho) with rho = b sqrt(1 - s^2), the normal (z / a^2, rho / b^2) normalised. */
static void near_surface(const line_centre *l, double s, double phi, double d, double x[3]) {
  const double a = l->a, b = sqrt(a * a - l->cf * l->cf), z = s * a, rho = b * sqrt(1 - s * s);
  double nz = z / (a * a), nr = rho / (b * b);
  const double nn = sqrt(nz * nz + nr * nr);
  nz /= nn;
  nr /= nn;
  /* two unit vectors across the axis */
  const double *e = l->ax;
  double u[3] = {e[1], -e[0], 0.0};
  const double un = sqrt(u[0] * u[0] + u[1] * u[1]);
  for (int k = 0; k < 3; k++)
    u[k] /= un;
  const double v[3] = {e[1] * u[2] - e[2] * u[1], e[2] * u[0] - e[0] * u[2],
                       e[0] * u[1] - e[1] * u[0]};
  for (int k = 0; k < 3; k++)
    x[k] = (z + d * nz) * e[k] + (rho + d * nr) * (cos(phi) * u[k] + sin(phi) * v[k]);
}

/* The Gauss-Legendre rule integrates t^k exactly for k <= 2n - 1 (int t^k = 2 / (k + 1), k even).
 */
static void test_line_rule(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  for (int n = 1; n <= 40; n += 13) {
    double tw[2 * 40];
    assert_int_equal(gmls_enrich_line_rule(ctx, n, tw), 0);
    for (int k = 0; k <= 2 * n - 1; k++) {
      double q = 0.0;
      for (int i = 0; i < n; i++)
        q += tw[2 * i + 1] * pow(tw[2 * i], k);
      assert_true(fabs(q - (k % 2 ? 0.0 : 2.0 / (k + 1))) < 1e-13);
    }
    for (int i = 1; i < n; i++)
      assert_true(tw[2 * i] > tw[2 * i - 2]);
  }
  double tw[2];
  assert_int_equal(gmls_enrich_line_rule(ctx, 0, tw), SUSP_ERR_INPUT);
  susp_ctx_destroy(&ctx);
}

/* d^e of component c of function f of the line centre (shorthand). */
static double lval(const line_centre *l, gmls_basis basis, int f, int c, int e0, int e1, int e2,
                   const double *x) {
  const int e[3] = {e0, e1, e2};
  return gmls_enrich_eval_centre(&l->en, 0, basis, f, c, e, x);
}

/* The line functions (a / b = 2 and 4) are Stokes flows: div G_f = 0 for all 19; the harmonic
 * ones (dipole, rotlet, quadrupole) have lap G_f = 0; the Stokeslet and stresslet satisfy
 * mu lap G_f = grad P_f with P_f the pressure function of the same index times 2 mu / b (the
 * point relation p = 2 mu r_k / r^3 / a, gmls/enrich.c, with a -> b), checked at points 0.02 b
 * to 0.5 b off the surface, tips included (round-off: 1e-9 of the largest term). And the first
 * and second derivatives equal central differences of the values (step 1e-5 b: truncation O(1e-8)).
 */
static void test_line_stokes(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double b = 0.5;
  for (int ar = 2; ar <= 4; ar += 2) {
    line_centre l;
    line_make(ctx, &l, ar * b, b, gmls_enrich_line_nodes(ar * b, sqrt(ar * ar - 1.0) * b));
    double worst_div = 0.0, worst_st = 0.0, worst_fd = 0.0;
    const double ss[4] = {0.999, 0.9, 0.3, -0.95}, dd[3] = {0.02, 0.1, 0.5};
    for (int is = 0; is < 4; is++)
      for (int id = 0; id < 3; id++) {
        double x[3];
        near_surface(&l, ss[is], 0.7 * is + 0.3, dd[id] * b, x);
        for (int f = 0; f < 19; f++) {
          double div = 0.0, scale = 0.0;
          for (int c = 0; c < 3; c++) {
            const int e[3] = {c == 0, c == 1, c == 2};
            const double dc = lval(&l, GMLS_BASIS_DIVFREE, f, c, e[0], e[1], e[2], x);
            div += dc;
            scale = fmax(scale, fabs(dc));
          }
          worst_div = fmax(worst_div, fabs(div) / scale);
          for (int c = 0; c < 3; c++) {
            double lap = 0.0, sl = 0.0;
            for (int k = 0; k < 3; k++) {
              const double t =
                  lval(&l, GMLS_BASIS_DIVFREE, f, c, 2 * (k == 0), 2 * (k == 1), 2 * (k == 2), x);
              lap += t;
              sl = fmax(sl, fabs(t));
            }
            double gp = 0.0; /* the pressure's gradient: Stokeslet f < 3, stresslet 9 .. 13 */
            if (f < 3 || (f >= 9 && f < 14))
              gp = 2.0 / b *
                   lval(&l, GMLS_BASIS_SCALAR, f < 3 ? f : f - 6, 0, c == 0, c == 1, c == 2, x);
            worst_st = fmax(worst_st, fabs(lap - gp) / fmax(sl, fabs(gp)));
            /* derivatives against central differences */
            const double hfd = 1e-5 * b;
            for (int k = 0; k < 3; k++) {
              double xp[3], xm[3];
              memcpy(xp, x, sizeof xp);
              memcpy(xm, x, sizeof xm);
              xp[k] += hfd;
              xm[k] -= hfd;
              const int ek[3] = {k == 0, k == 1, k == 2};
              const double d1 = lval(&l, GMLS_BASIS_DIVFREE, f, c, ek[0], ek[1], ek[2], x);
              const double fd1 = (lval(&l, GMLS_BASIS_DIVFREE, f, c, 0, 0, 0, xp) -
                                  lval(&l, GMLS_BASIS_DIVFREE, f, c, 0, 0, 0, xm)) /
                                 (2 * hfd);
              const int e2[3] = {ek[0] + (k != 0), ek[1] + (k == 0), ek[2]}; /* d_k d_(k?0:1) */
              const int j = k == 0 ? 1 : 0;
              const double d2 = lval(&l, GMLS_BASIS_DIVFREE, f, c, e2[0], e2[1], e2[2], x);
              const int ej[3] = {j == 0, j == 1, j == 2};
              const double fd2 = (lval(&l, GMLS_BASIS_DIVFREE, f, c, ej[0], ej[1], ej[2], xp) -
                                  lval(&l, GMLS_BASIS_DIVFREE, f, c, ej[0], ej[1], ej[2], xm)) /
                                 (2 * hfd);
              worst_fd = fmax(worst_fd, fabs(d1 - fd1) / fmax(1.0, fabs(d1)) +
                                            fabs(d2 - fd2) / fmax(1.0 / b, fabs(d2)));
            }
          }
        }
      }
    printf("  a/b = %d (n = %d): |div| %.2e, Stokes residual %.2e, derivative vs FD %.2e\n", ar,
           l.en.nquad, worst_div, worst_st, worst_fd);
    assert_true(worst_div < 1e-9);
    assert_true(worst_st < 1e-9);
    assert_true(worst_fd < 1e-6);
    free(l.tw);
  }
  susp_ctx_destroy(&ctx);
}

/* c -> 0: the line functions (b = a sqrt(1 - 1e-16)) equal the point functions of the sphere of
 * radius a, values and derivatives, velocity and pressure (relative 1e-12: the segment,
 * 1e-8 a long, moves the values by O(1e-16)). */
static void test_line_point_limit(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  line_centre l;
  const double a = 0.7;
  line_make(ctx, &l, a, a * sqrt(1.0 - 1e-16), 8);
  const double x[3] = {0.4, -0.9, 0.55};
  double worst = 0.0;
  for (int basis = 0; basis < 2; basis++) {
    const gmls_basis bs = basis ? GMLS_BASIS_SCALAR : GMLS_BASIS_DIVFREE;
    const int nf = basis ? 8 : 19, nc = basis ? 1 : 3;
    for (int f = 0; f < nf; f++)
      for (int c = 0; c < nc; c++)
        for (int k = 0; k < 4; k++) {
          const int e[3] = {k == 1, 2 * (k == 2), k == 3};
          const double vl = gmls_enrich_eval_centre(&l.en, 0, bs, f, c, e, x);
          const double vp = gmls_enrich_eval(bs, f, c, e, x, a);
          worst = fmax(worst, fabs(vl - vp) / fmax(1e-3, fabs(vp)));
        }
  }
  printf("  c -> 0: largest relative difference line - point %.2e\n", worst);
  assert_true(worst < 1e-12);
  /* a zero focal length takes the point path itself */
  l.cf = 0.0;
  const int e0[3] = {0, 0, 0};
  for (int f = 0; f < 19; f++)
    assert_true(gmls_enrich_eval_centre(&l.en, 0, GMLS_BASIS_DIVFREE, f, 1, e0, x) ==
                gmls_enrich_eval(GMLS_BASIS_DIVFREE, f, 1, e0, x, a));
  free(l.tw);
  susp_ctx_destroy(&ctx);
}

/* Convergence of the line functions in the node count on the body surface (the surface points
 * are samples of the fits, the nearest to the segment's ends at the tips) and 0.25 b off it, for
 * a / b = 2 and 4: the largest difference over the 19 + 8 functions, their components and first
 * derivatives against n = 256, relative to each function's largest value there. Asserted: the
 * count gmls_enrich_line_nodes gives (8 a / b, at least 16, since 2026-12-18; 16 a / b before,
 * converged to 1e-9) is within 1e-3 of the converged functions: measured 2.0e-4 (a / b = 2, 16
 * nodes) and 3.1e-4 (a / b = 4, 33 nodes); the bound 1e-3 because at a / b = 2 the 2.0e-4 of 16
 * nodes moved the spheroid's resistances by at most 5.4e-6 relative against 32 nodes
 * (validation.test_gmls_geom_spheroid_drag's scene, docs/accuracy_cost_gmls_geometry.md,
 * "Enriched prolate spheroid"), far below the 1e-3 the cheaper rule was to be held to. Also
 * asserted: 16 a / b nodes (32, 64) are still converged to 1e-9, so the rule converges. */
static void test_line_quadrature(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double b = 0.5;
  const int counts[] = {16, 24, 32, 48, 64, 96};
  for (int ar = 2; ar <= 4; ar += 2) {
    line_centre ref, l;
    const double a = ar * b, cf = sqrt(a * a - b * b);
    line_make(ctx, &ref, a, b, 256);
    const int nsel = gmls_enrich_line_nodes(a, cf);
    double wsel = 1.0, wold = 1.0; /* the default count, and 16 a / b (the rule before) */
    printf("  a/b = %d (gmls_enrich_line_nodes: %d):", ar, nsel);
    for (int ic = -1; ic < (int)(sizeof counts / sizeof counts[0]); ic++) {
      const int n = ic < 0 ? nsel : counts[ic];
      line_make(ctx, &l, a, b, n);
      double worst = 0.0;
      for (int basis = 0; basis < 2; basis++) {
        const gmls_basis bs = basis ? GMLS_BASIS_SCALAR : GMLS_BASIS_DIVFREE;
        const int nf = basis ? 8 : 19, nc = basis ? 1 : 3;
        for (int f = 0; f < nf; f++) {
          double scale = 0.0, diff = 0.0;
          for (int is = 0; is <= 20; is++)
            for (int id = 0; id < 2; id++) {
              double x[3];
              const double s = 1.0 - 0.1 * is; /* tip to tip, the tips included */
              near_surface(&l, s, 0.4, id * 0.25 * b, x);
              for (int c = 0; c < nc; c++)
                for (int k = 0; k < 4; k++) {
                  const int e[3] = {k == 1, k == 2, k == 3};
                  const double vr =
                      gmls_enrich_eval_centre(&ref.en, 0, bs, f, c, e, x) * (k ? b : 1.0);
                  const double v =
                      gmls_enrich_eval_centre(&l.en, 0, bs, f, c, e, x) * (k ? b : 1.0);
                  scale = fmax(scale, fabs(vr));
                  diff = fmax(diff, fabs(v - vr));
                }
            }
          worst = fmax(worst, diff / scale);
        }
      }
      printf(" n = %d: %.1e;", n, worst);
      if (ic < 0) wsel = worst;
      if (ic >= 0 && n == 16 * ar) wold = worst;
      free(l.tw);
    }
    printf("\n");
    assert_true(wsel < 1e-3);
    assert_true(wold < 1e-9); /* the quadrature converges: 16 a / b nodes as before */
    free(ref.tw);
  }
  susp_ctx_destroy(&ctx);
}

/* gmls_enrich_select with a line centre: the distance is to the spheroid (a = 1, b = 0.5 along
 * z here), not to the sphere of radius a: y on the equator 0.2 outside (0.7 from the centre, in
 * a band 0.3), y beyond the tip 0.2 (z = 1.2, in), y 0.45 from the equator (out), y at
 * (0, 0, 1.45) (out: 0.45 from the tip). */
static void test_line_select(void **state) {
  (void)state;
  const double X[3] = {0, 0, 0}, A1 = 1.0, ax[3] = {0, 0, 1}, cf = sqrt(0.75), tw[2] = {0, 2};
  const gmls_enrich en = {1, X, &A1, 0.3, 0, 0, ax, &cf, 1, tw};
  const double y0[3] = {0.7, 0, 0}, y1[3] = {0, 0, 1.2}, y2[3] = {0, 0.95, 0}, y3[3] = {0, 0, 1.45};
  int c[GMLS_ENRICH_MAXC];
  assert_int_equal(gmls_enrich_select(&en, NULL, y0, c), 1);
  assert_int_equal(gmls_enrich_select(&en, NULL, y1, c), 1);
  assert_int_equal(gmls_enrich_select(&en, NULL, y2, c), 0);
  assert_int_equal(gmls_enrich_select(&en, NULL, y3, c), 0);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_enrich_divfree),   cmocka_unit_test(test_enrich_pressure),
      cmocka_unit_test(test_enrich_bad_basis), cmocka_unit_test(test_enrich_select),
      cmocka_unit_test(test_line_rule),        cmocka_unit_test(test_line_stokes),
      cmocka_unit_test(test_line_point_limit), cmocka_unit_test(test_line_quadrature),
      cmocka_unit_test(test_line_select),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
