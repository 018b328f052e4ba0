/* Pressure rows at boundary points (walls, body surfaces): the Poisson equation with the
 * Neumann datum built into the local fit (seed eq. 7.1.6).
 *
 * Collocating n . grad_h p = g at the boundary points with one-sided GMLS gradients gave an
 * unstable pressure problem (errors jumping by 100x between neighbouring spacings at m = 3, 4
 * in the manufactured test, while the same interior rows with Dirichlet pressure converged at
 * order m). Instead, as a ghost-point elimination would, the boundary point carries the Poisson
 * equation lap q*(x_i) = div f, where q* in P_{m+1} fits the neighbours' pressures p_j and, as one
 * more weighted sample, the Neumann datum n . grad q(x_i) = g_i:
 *   q* = argmin sum_j W_j (p_j - q(x_j))^2 + W_0 eps^2 (g_i - n . grad q(x_i))^2,
 * so lap q*(x_i) = sum_j alpha_j p_j + beta g_i, exact for q in P_{m+1} (consistency O(h^m) like
 * the staggered Laplacian of the interior).
 * The self sample p_i carries the weight self^2 W(0) (stokes.c: 10 on body surfaces, 1 on walls):
 * with self >> 1 the fit (nearly) interpolates p_i, as a ghost-point elimination's boundary
 * stencil does, so the row depends strongly on p_i. With the plain kernel weight the surface
 * values of a sphere were almost free: in shear with the exact solution on the walls
 * (tests/slow/test_gmls_stokes_exact_sphere.c) they came out as noise uncorrelated with the exact
 * pressure (RMS error 3.7 for values of size 2.5 at N = 12, m = 2) and Omega_x was off by
 * 1.6e-2; with self = 10 the RMS error is 1.0 and Omega_x is off by 1.2e-3 (self = 100 gives
 * the same digits; the consistency is unchanged). On the flat walls of the manufactured test the
 * plain weight is kept: there self = 10 lowers the m = 3 pressure errors at h = 1/6, 1/8 (7.1e-3,
 * 4.9e-3 against 9.3e-3, 6.0e-3) but not at 1/10 (3.6e-3 both), so the fitted order drops from
 * 1.77 to 1.31 over that range.
 * Local problem in coordinates scaled by eps, QR of
 * sqrt(W) P (LAPACK), weights S Q R^-T tau as in gmls/stencils.c. */
#include "gmls_stokes.h"
#include "gmls_impl.h"
#include "stokes_impl.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int gmls_stokes_neumann_weights(susp_ctx *ctx, const gmls_cloud *pts, const susp_domain *dom,
                                int deg, gmls_kernel kernel, int kpow, int target, const int *nbr,
                                int cnt, double eps, double self, const gmls_enrich *en,
                                double *alpha, double *beta) {
  enum { MAXB = 84 }; /* C(6 + 3, 3): degree <= 6 */
  int e[MAXB][3];
  SUSP_CHECK(ctx, deg >= 1 && deg <= 6, SUSP_ERR_INPUT, "Neumann fit degree %d out of 1..6", deg);
  gmls_space sp; /* the scalar Taylor monomials of degree <= deg, one term each */
  SUSP_CALL(ctx, gmls_space_build(ctx, 3, GMLS_BASIS_SCALAR, deg, &sp));
  int nb = sp.nb;
  const int nrow = cnt + 1;
  for (int b = 0; b < nb; b++)
    memcpy(e[b], sp.terms[sp.tptr[b]].e, sizeof(e[b]));
  gmls_space_free(&sp);
  const double *xi = pts->x + 3 * (size_t)target, *n = pts->normal + 3 * (size_t)target;
  /* the Stokeslet pressures of the enriching centres as extra columns (gmls/enrich.c) */
  int cen[GMLS_ENRICH_MAXC];
  const int per = en ? gmls_enrich_per_centre(GMLS_BASIS_SCALAR, en->strain) : 0;
  const int ne = per * gmls_enrich_select(en, dom, xi, cen), np = nb;
  nb += ne;
  SUSP_CHECK(ctx, nrow >= nb, SUSP_ERR_INPUT,
             "GMLS Stokes: boundary point %d has %d neighbours for a Neumann fit of %d functions",
             target, cnt, nb);
  double *a = NULL, *sw = NULL, *tau = NULL, *v = NULL;
  int rc = SUSP_OK;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nrow * nb, sizeof(double), &a));
  if ((rc = susp_calloc(ctx, (size_t)nrow, sizeof(double), &sw))) goto done;
  if ((rc = susp_calloc(ctx, (size_t)nb, sizeof(double), &tau))) goto done;
  if ((rc = susp_calloc(ctx, (size_t)nrow, sizeof(double), &v))) goto done;
  double xt[GMLS_ENRICH_MAXC][3]; /* x_i - X_c */
  for (int q = 0; per && q < ne / per; q++)
    gmls_disp(dom, 3, xi, en->centre + 3 * (size_t)cen[q], xt[q]);
  const int e0[3] = {0, 0, 0};
  for (int k = 0; k < cnt; k++) {
    double d[3];
    for (int c = 0; c < 3; c++)
      d[c] = pts->x[3 * (size_t)nbr[k] + c] - xi[c];
    if (dom) susp_domain_min_image(dom, d);
    for (int c = 0; c < 3; c++)
      d[c] /= eps;
    const double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    sw[k] = sqrt(gmls_kernel_w(kernel, kpow, r));
    if (nbr[k] == target) sw[k] *= self;
    for (int b = 0; b < np; b++)
      a[(size_t)b * nrow + k] =
          sw[k] * gmls_ipow(d[0], e[b][0]) * gmls_ipow(d[1], e[b][1]) * gmls_ipow(d[2], e[b][2]);
    for (int q = 0; q < ne; q++) { /* physical sample phi(x_j), x_j - X = x_i - X + eps d */
      double xj[3];
      for (int c = 0; c < 3; c++)
        xj[c] = xt[q / per][c] + eps * d[c];
      a[(size_t)(np + q) * nrow + k] =
          sw[k] * gmls_enrich_eval_centre(en, cen[q / per], GMLS_BASIS_SCALAR, q % per, 0, e0, xj);
    }
  }
  /* the Neumann sample: n . grad of x^e at 0 in scaled coordinates (linear monomials only) */
  sw[cnt] = 1.0;
  for (int q = 0; q < ne; q++) { /* eps n . grad phi(x_i); its Laplacian (tau) is 0 */
    double g = 0.0;
    for (int c = 0; c < 3; c++) {
      const int ec[3] = {c == 0, c == 1, c == 2};
      g += n[c] * gmls_enrich_eval_centre(en, cen[q / per], GMLS_BASIS_SCALAR, q % per, 0, ec,
                                          xt[q / per]);
    }
    a[(size_t)(np + q) * nrow + cnt] = eps * g;
    tau[np + q] = 0.0;
  }
  for (int b = 0; b < np; b++) {
    const int deg1 = e[b][0] + e[b][1] + e[b][2];
    double s = 0.0;
    for (int c = 0; deg1 == 1 && c < 3; c++)
      if (e[b][c] == 1) s = n[c];
    a[(size_t)b * nrow + cnt] = s;
    /* the target functional: lap at 0, 2 for x^2, y^2, z^2 */
    tau[b] = (deg1 == 2 && (e[b][0] == 2 || e[b][1] == 2 || e[b][2] == 2)) ? 2.0 : 0.0;
  }
  double *qr_tau = NULL;
  if ((rc = susp_calloc(ctx, (size_t)nb, sizeof(double), &qr_tau))) goto done;
  lapack_int info = LAPACKE_dgeqrf(LAPACK_COL_MAJOR, nrow, nb, a, nrow, qr_tau);
  if (!info) {
    double rcond = 0.0;
    info = LAPACKE_dtrcon(LAPACK_COL_MAJOR, '1', 'U', 'N', nb, a, nrow, &rcond);
    if (!info && !(rcond * 1e12 >= 1.0)) {
      susp_free(&qr_tau);
      susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                       "GMLS Stokes: the Neumann fit at boundary point %d (x = %g, %g, %g) is "
                       "badly conditioned (cond %.3g)",
                       target, xi[0], xi[1], xi[2], rcond > 0 ? 1.0 / rcond : INFINITY);
      susp_error_hint(ctx, "use a larger support (gmls.support_scale) or a lower degree");
      rc = SUSP_ERR_INPUT;
      goto done;
    }
  }
  if (!info) info = LAPACKE_dtrtrs(LAPACK_COL_MAJOR, 'U', 'T', 'N', nb, 1, a, nrow, tau, nb);
  if (!info) {
    memcpy(v, tau, sizeof(double) * (size_t)nb);
    info = LAPACKE_dormqr(LAPACK_COL_MAJOR, 'L', 'N', nrow, 1, nb, a, nrow, qr_tau, v, nrow);
  }
  susp_free(&qr_tau);
  if (info) {
    susp_error_raise(ctx, SUSP_ERR_SYSTEM, __FILE__, __LINE__, __func__,
                     "LAPACK failed (info %d) in the Neumann fit at point %d", (int)info, target);
    rc = SUSP_ERR_SYSTEM;
    goto done;
  }
  /* lap q*(x_i) = eps^-2 sum_j v_j sw_j p_j + eps^-2 v_N (eps g) */
  for (int k = 0; k < cnt; k++)
    alpha[k] = v[k] * sw[k] / (eps * eps);
  *beta = v[cnt] / eps;
done:
  susp_free(&a);
  susp_free(&sw);
  susp_free(&tau);
  susp_free(&v);
  return rc;
}
