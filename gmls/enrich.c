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
 * tests/unit/test_gmls_enrich.c). */
#include "gmls_impl.h"

#include <math.h>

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

int gmls_enrich_select(const gmls_enrich *en, const susp_domain *dom, const double *y,
                       int *centres) {
  if (!en) return 0;
  int nc = 0;
  double dbest = INFINITY;
  for (int c = 0; c < en->n && (en->nearest || nc < GMLS_ENRICH_MAXC); c++) {
    double d[3];
    gmls_disp(dom, 3, y, en->centre + 3 * (size_t)c, d);
    const double s = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - en->radius[c];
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
