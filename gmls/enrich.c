/* Enrichment of the GMLS local spaces with the Stokes singularities of a sphere (gmls.h,
 * gmls_enrich).
 *
 * A polynomial of degree m over a support of radius eps ~ a cannot follow the 1/r, 1/r^3
 * decay of the flow next to a sphere of radius a = 3 h (docs/accuracy_cost_gmls_stokes.md,
 * "Enrichment"). Adding the singular solutions centred at the sphere to the local space is the
 * enriched moving least squares of the extended finite element methods (Fries & Belytschko,
 * Int. J. Numer. Meth. Engng 84 (2010) 253, sec. 3: intrinsic enrichment of the MLS basis) and,
 * with Stokes fundamental solutions as the enrichment, a GMLS / method-of-fundamental-solutions
 * hybrid; the base method is GMLS of Trask, Perego & Bochev (SIAM J. Sci. Comput. 39 (2017)
 * A479) and Trask, Maxey & Hu (J. Comput. Phys. 355 (2018) 310, seed §7.1). The fitted field
 * then contains the exact single-sphere solution and the polynomial part carries only the smooth
 * correction of the confinement.
 *
 * The functions, with r = x - X (min image where periodic) and |r| = r, all divergence free:
 *  div-free (velocity) space, 9 per centre (19 with gmls_enrich.strain), k = 0, 1, 2 and the 5
 *  symmetric traceless
 *  E^(s) = (e_0 e_1 + e_1 e_0) / 2, (e_0 e_2 + ..) / 2, (e_1 e_2 + ..) / 2, e_0 e_0 - e_2 e_2,
 *  e_1 e_1 - e_2 e_2 (q = r . E r):
 *    Stokeslet  a (delta_ck / r + r_c r_k / r^3) = a (2 delta_ck (1/r) - d_c d_k r)
 *    dipole     a^3 (3 r_c r_k / r^5 - delta_ck / r^3) = a^3 d_c d_k (1/r)   (potential, harmonic)
 *    rotlet     a^2 (e_k x r)_c / r^3 = -a^2 eps_ckl d_l (1/r)               (harmonic)
 *   [strain] stresslet  a^2 r_c q / r^5 = (a^2 / 3) E_jk (d_c d_j d_k r - 2 delta_cj d_k (1/r))
 *               (from d_c d_j d_k r = 3 r_c r_j r_k / r^5 - (delta_cj r_k + ..) / r^3, E traceless)
 *   [strain] quadrupole a^4 d_c (q / r^5) = (a^4 / 3) E_jk d_c d_j d_k (1/r)         (potential,
 * harmonic) so that a sphere held in a linear flow (Batchelor 1967: E x (1 - a^5/r^5) - 5/2 q x
 * (a^3/r^5
 *  - a^5/r^7)) is in the space too;
 *  scalar and staggered (pressure) spaces, 3 per centre (8 with strain): the Stokeslet and
 *  [strain] stresslet pressures
 *    a^2 r_k / r^3 = -a^2 d_k (1/r),  a^3 q / r^5 = (a^3 / 3) E_jk d_j d_k (1/r)   (harmonic;
 *    the Stokeslet above has p = 2 mu r_k / r^3 / a, the stresslet p = 2 mu q / r^5 / a^2);
 * scaled by powers of a so that their values on a stencil next to the sphere are O(1). Every
 * derivative is a sum over the partial pairings of the derivative indices (Wick-type rule): for
 * n indices of which q pairs are contracted (delta) and the other n - 2q carried as r_i factors,
 *    d^n (1/r): (-1)^j (2j - 1)!! / r^(2j + 1),   d^n r: (-1)^(j - 1) (2j - 3)!! / r^(2j - 1),
 * with j = n - q (checked against the explicit forms up to n = 4 in
 * tests/unit/test_gmls_enrich.c).
 *
 * Prolate spheroids (line centres, gmls_enrich.focal[c] = c_f > 0; semi-axes a > b = b, focal
 * half-length c_f = sqrt(a^2 - b^2), axis e): Chwang & Wu (J. Fluid Mech. 67 (1975) 787) write
 * the exact flows about a prolate spheroid as the point singularities above spread over the
 * focal segment X + xi e, |xi| <= c_f: translation (their sec. 3) by Stokeslets of uniform
 * density and potential dipoles of density (c_f^2 - xi^2), rotation (sec. 4) by rotlets of
 * density (c_f^2 - xi^2), with stresslets of the same density for a transverse axis of rotation,
 * and a linear straining flow (sec. 5) by stresslets (c_f^2 - xi^2) and potential quadrupoles
 * (c_f^2 - xi^2)^2. The line function of each point function g_f is then
 *    G_f(x) = int_{-c_f}^{c_f} rho_f(xi) g_f(x - xi e) dxi / int rho_f,
 *    rho_f = 1 (Stokeslet and its pressure), (c_f^2 - xi^2) (dipole, rotlet, stresslet and its
 *    pressure), (c_f^2 - xi^2)^2 (quadrupole),
 * with g_f of length scale b (so G_f -> g_f of the sphere of radius a = b as c_f -> 0, and the
 * values next to the body stay O(1)); the densities' amplitudes (Chwang & Wu's alpha, beta,
 * gamma, ...) are left to the fit, so one set serves every motion and the 3 (5) directions of
 * each kind span any orientation of the motion. By xi = c_f t the normalised weights are
 * w_i (1 - t_i^2)^k / N_k, N_k = int_{-1}^{1} (1 - t^2)^k dt = 2, 4/3, 16/15 (k = 0, 1, 2), on
 * the Gauss-Legendre rule gmls_enrich.quad: each G_f is an exact sum of point singularities, so
 * it is divergence free and satisfies the Stokes equations with its pressure to round-off for any
 * nquad; nquad only sets how close G_f is to the line integral. The derivatives are those of the
 * sum. The GL nodes crowd towards the segment's ends as sqrt(c_f^2 - xi^2), as the spheroid's
 * surface does (its radius at xi is (b / a) sqrt(a^2 - xi^2)), so the node spacing over the
 * distance to the surface is about pi (a / b) / nquad everywhere: the rule needs nquad
 * proportional to the aspect ratio (tests/unit/test_gmls_enrich.c measures it). */
#include "gmls_impl.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

int gmls_enrich_per_centre(gmls_basis basis, int strain) {
  if (basis == GMLS_BASIS_DIVFREE) return strain ? 19 : 9;
  if (basis == GMLS_BASIS_SCALAR || basis == GMLS_BASIS_STAGGERED) return strain ? 8 : 3;
  return 0;
}

/* The symmetric traceless E^(s), s = 0 .. 4, as two (coefficient, j, k) terms. */
static void strain_terms(int s, double *w, int *j, int *k) {
  static const int off[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  if (s < 3) { /* E_jk = E_kj = 1/2 */
    w[0] = w[1] = 0.5;
    j[0] = k[1] = off[s][0];
    k[0] = j[1] = off[s][1];
    return;
  }
  w[0] = 1.0; /* e_d e_d - e_2 e_2, d = s - 3 */
  w[1] = -1.0;
  j[0] = k[0] = s - 3;
  j[1] = k[1] = 2;
}

/* (2j - 1)!! for j >= 0 ((-1)!! = 1). */
static double dfact(int k) {
  double f = 1.0;
  for (int i = k; i > 1; i -= 2)
    f *= i;
  return f;
}

/* The coefficient of a pairing with q contractions among n indices. kind 0: 1/r, 1: r. */
static double pair_coef(int kind, int n, int q, double r) {
  const int j = n - q;
  if (kind == 0) return ((j & 1) ? -1.0 : 1.0) * dfact(2 * j - 1) / pow(r, 2 * j + 1);
  if (j == 0) return r;
  return ((j & 1) ? 1.0 : -1.0) * dfact(2 * j - 3) / pow(r, 2 * j - 1);
}

/* Sum over the partial pairings of the indices id[0..n) (of ntot in all, q contracted so far). */
static double pairings(int kind, const int *id, int n, int ntot, int q, const double *x, double r) {
  if (n == 0) return pair_coef(kind, ntot, q, r);
  int rest[GMLS_ENRICH_MAXDER] = {0};
  for (int i = 1; i < n; i++)
    rest[i - 1] = id[i];
  double s = x[id[0]] * pairings(kind, rest, n - 1, ntot, q, x, r); /* id[0] as a factor */
  for (int j = 1; j < n; j++) {                                     /* id[0] paired with id[j] */
    if (id[j] != id[0]) continue;
    int m = 0;
    for (int i = 1; i < n; i++)
      if (i != j) rest[m++] = id[i];
    s += pairings(kind, rest, n - 2, ntot, q + 1, x, r);
  }
  return s;
}

/* d_{id[0]} .. d_{id[n-1]} of 1/r (kind 0) or r (kind 1) at x (r = |x|). */
static double radial_deriv(int kind, const int *id, int n, const double *x, double r) {
  return pairings(kind, id, n, n, 0, x, r);
}

double gmls_enrich_eval(gmls_basis basis, int f, int comp, const int e[3], const double x[3],
                        double a) {
  const double r = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  int id[GMLS_ENRICH_MAXDER], n = 0;
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < e[k] && n < GMLS_ENRICH_MAXDER - 3; i++)
      id[n++] = k;
  double w[2];
  int jj[2], kk[2];
  if (basis != GMLS_BASIS_DIVFREE) {
    if (f < 3) { /* Stokeslet pressure a^2 r_f / r^3 = -a^2 d_f (1/r) */
      id[n] = f;
      return -a * a * radial_deriv(0, id, n + 1, x, r);
    }
    strain_terms(f - 3, w, jj, kk); /* stresslet pressure a^3 q / r^5 */
    double v = 0.0;
    for (int t = 0; t < 2; t++) {
      id[n] = jj[t];
      id[n + 1] = kk[t];
      v += w[t] * radial_deriv(0, id, n + 2, x, r);
    }
    return a * a * a * v / 3.0;
  }
  if (f >= 9) {
    strain_terms((f - 9) % 5, w, jj, kk);
    double v = 0.0;
    for (int t = 0; t < 2; t++) {
      id[n] = comp;
      id[n + 1] = jj[t];
      id[n + 2] = kk[t];
      if (f < 14) { /* stresslet: d_c d_j d_k r - 2 delta_cj d_k (1/r) */
        v += w[t] * radial_deriv(1, id, n + 3, x, r);
        if (comp == jj[t]) {
          id[n] = kk[t];
          v -= 2.0 * w[t] * radial_deriv(0, id, n + 1, x, r);
        }
      } else { /* quadrupole: d_c d_j d_k (1/r) */
        v += w[t] * radial_deriv(0, id, n + 3, x, r);
      }
    }
    return (f < 14 ? a * a : a * a * a * a) * v / 3.0;
  }
  const int k = f % 3;
  if (f < 3) { /* Stokeslet */
    id[n] = comp;
    id[n + 1] = k;
    const double s = -radial_deriv(1, id, n + 2, x, r);
    return a * (comp == k ? 2.0 * radial_deriv(0, id, n, x, r) + s : s);
  }
  if (f < 6) { /* potential dipole */
    id[n] = comp;
    id[n + 1] = k;
    return a * a * a * radial_deriv(0, id, n + 2, x, r);
  }
  /* rotlet: -eps_{comp k l} d_l (1/r) */
  const int l1 = (comp + 1) % 3, l2 = (comp + 2) % 3;
  if (k == comp) return 0.0;
  const int l = k == l1 ? l2 : l1;
  const double sgn = k == l1 ? 1.0 : -1.0; /* eps_{c, c+1, c+2} = 1 */
  id[n] = l;
  return -a * a * sgn * radial_deriv(0, id, n + 1, x, r);
}

int gmls_enrich_line_rule(susp_ctx *ctx, int n, double *tw) {
  SUSP_CHECK(ctx, n >= 1 && n <= 256 && tw, SUSP_ERR_INPUT,
             "GMLS enrichment: %d Gauss-Legendre nodes out of 1..256", n);
  double *d = NULL, *e = NULL, *z = NULL;
  int rc = susp_calloc(ctx, (size_t)n, sizeof(double), &d);
  if (!rc) rc = susp_calloc(ctx, (size_t)n, sizeof(double), &e);
  if (!rc) rc = susp_calloc(ctx, (size_t)n * n, sizeof(double), &z);
  if (rc) goto done;
  /* Jacobi matrix of the Legendre polynomials: zero diagonal, off-diagonal k / sqrt(4k^2 - 1) */
  for (int k = 1; k < n; k++)
    e[k - 1] = k / sqrt(4.0 * k * k - 1.0);
  const lapack_int info = LAPACKE_dstev(LAPACK_COL_MAJOR, 'V', n, d, e, z, n);
  if (info != 0) {
    rc = susp_error_raise(ctx, SUSP_ERR_INTERNAL, __FILE__, __LINE__, __func__,
                          "LAPACK dstev failed (info %d) for the %d-point Gauss-Legendre rule",
                          (int)info, n);
    goto done;
  }
  for (int i = 0; i < n; i++) { /* eigenvalues ascending; weight 2 (first eigenvector entry)^2 */
    tw[2 * i] = d[i];
    tw[2 * i + 1] = 2.0 * z[(size_t)i * n] * z[(size_t)i * n];
  }
  if (n % 2) tw[2 * (n / 2)] = 0.0; /* the middle node of an odd rule, exactly */
done:
  susp_free(&d);
  susp_free(&e);
  susp_free(&z);
  return rc;
}

/* The node spacing over the distance to the surface is about pi (a / b) / n (see the header
 * comment), so n = KAPPA a / b. KAPPA = 16 converges the enriched values on the surface to 1e-10
 * (tests/unit/test_gmls_enrich.c, test_line_quadrature); KAPPA = 8 leaves 2.0e-4 (a / b = 2, 16
 * nodes) and 3.1e-4 (a / b = 4, 33 nodes), which moved the drag and torque of the a / b = 2
 * spheroid of validation.test_gmls_geom_spheroid_drag by at most 5.4e-6 relative, for 0.77 of the
 * test's CPU time (2026-12-18, docs/accuracy_cost_gmls_geometry.md, "Enriched prolate
 * spheroid"): the cheaper rule is the default. */
int gmls_enrich_line_nodes(double a, double cf) {
  enum { KAPPA = 8 };
  const double b = sqrt(a * a - cf * cf);
  return (int)fmin(256.0, fmax(16.0, ceil(KAPPA * a / b)));
}

/* The density exponent k of function f: rho_f = (c_f^2 - xi^2)^k (see the header comment). */
static int line_power(gmls_basis basis, int f) {
  if (basis != GMLS_BASIS_DIVFREE) return f < 3 ? 0 : 1;
  return f < 3 ? 0 : f < 14 ? 1 : 2;
}

double gmls_enrich_eval_centre(const gmls_enrich *en, int c, gmls_basis basis, int f, int comp,
                               const int e[3], const double x[3]) {
  const double cf = en->focal ? en->focal[c] : 0.0;
  if (!(cf > 0.0)) return gmls_enrich_eval(basis, f, comp, e, x, en->radius[c]);
  const double a = en->radius[c], b = sqrt(a * a - cf * cf), *ax = en->axis + 3 * (size_t)c;
  static const double norm[3] = {2.0, 4.0 / 3.0, 16.0 / 15.0};
  const int k = line_power(basis, f);
  double v = 0.0;
  for (int i = 0; i < en->nquad; i++) {
    const double t = en->quad[2 * i], s = 1.0 - t * t;
    const double w = en->quad[2 * i + 1] * (k == 0 ? 1.0 : k == 1 ? s : s * s) / norm[k];
    const double xi[3] = {x[0] - cf * t * ax[0], x[1] - cf * t * ax[1], x[2] - cf * t * ax[2]};
    v += w * gmls_enrich_eval(basis, f, comp, e, xi, b);
  }
  return v;
}

/* Distance of x (relative to the centre) to the body of a centre of length a, focal half-length
 * cf and axis ax: |x| - a for a sphere (cf = 0); for a prolate spheroid the first-order estimate
 * (F - 1) / |grad F| of F = sqrt(z^2 / a^2 + rho^2 / b^2) (z along the axis, rho across it):
 * exact on the axis and in the equatorial plane, positive outside, and only the band test (a
 * distance of a few h) reads it. It can be well below |x| - a off the axis (|grad F| > F / |x|
 * there): on the 2:1 spheroid a = 0.3 it is 0.35 at |x| = 0.69, 15-20 degrees off the axis, so
 * the set it enriches is not inside the ball of radius a + band (the local rebuild's guard reads
 * this same function: gmls_point_map_guard_enrich). */
double gmls_enrich_pose_distance(double a, double cf, const double ax[3], const double x[3]) {
  if (!(cf > 0.0)) return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) - a;
  const double b2 = a * a - cf * cf;
  const double z = x[0] * ax[0] + x[1] * ax[1] + x[2] * ax[2];
  const double r2 = fmax(0.0, x[0] * x[0] + x[1] * x[1] + x[2] * x[2] - z * z);
  const double F = sqrt(z * z / (a * a) + r2 / b2);
  if (F == 0.0) return -sqrt(b2);
  const double g = sqrt(z * z / (a * a * a * a) + r2 / (b2 * b2)) / F;
  return (F - 1.0) / g;
}

/* The band test's distance of x (relative to the centre) to centre c's body. */
static double body_distance(const gmls_enrich *en, int c, const double *x) {
  const double cf = en->focal ? en->focal[c] : 0.0;
  return gmls_enrich_pose_distance(en->radius[c], cf, cf > 0.0 ? en->axis + 3 * (size_t)c : NULL,
                                   x);
}

int gmls_enrich_select(const gmls_enrich *en, const susp_domain *dom, const double *y,
                       int *centres) {
  if (!en) return 0;
  int nc = 0;
  double dbest = INFINITY;
  for (int c = 0; c < en->n && (en->nearest || nc < GMLS_ENRICH_MAXC); c++) {
    double d[3];
    gmls_disp(dom, 3, y, en->centre + 3 * (size_t)c, d);
    const double s = body_distance(en, c, d);
    if (s >= en->band) continue;
    if (!en->nearest) {
      centres[nc++] = c;
      continue;
    }
    /* nearest: the centres at the smallest surface distance; a tie to round-off (a target on a
     * plane of symmetry between two equal spheres) keeps all of them, so that a symmetric cloud
     * gets symmetric stencils (docs/accuracy_cost_gmls_geometry.md, "Two spheres settling") */
    const double tie = 1e-10 * (en->band + fabs(s));
    if (s < dbest - tie) {
      dbest = s;
      nc = 0;
      centres[nc++] = c;
    } else if (s <= dbest + tie && nc < GMLS_ENRICH_MAXC) {
      centres[nc++] = c;
    }
  }
  return nc;
}
