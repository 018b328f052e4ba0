/* Diagnostics (see diagnostics.h): contacts and exact-bin profiles across y. */
#include "diagnostics.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "neighbor.h"

/* ---- contacts ----------------------------------------------------------------------------- */

int susp_diag_contacts(susp_ctx *ctx, int n, int npairs, const int *pairs, const double *dist,
                       double cutoff, int *counts) {
  SUSP_CHECK(ctx, n >= 0 && npairs >= 0, SUSP_ERR_INTERNAL, "bad sizes n = %d, npairs = %d", n,
             npairs);
  for (int i = 0; i < n; i++)
    counts[i] = 0;
  for (int p = 0; p < npairs; p++) {
    int i = pairs[2 * p], j = pairs[2 * p + 1];
    SUSP_CHECK(ctx, i >= 0 && i < n && j >= 0 && j < n && i != j, SUSP_ERR_INTERNAL,
               "pair %d = (%d, %d) is not a pair of distinct particles in [0, %d)", p, i, j, n);
    if (dist && !(dist[p] < cutoff)) continue; /* seed sec. 5.1: |x_i - x_j| < R_ref */
    counts[i]++;
    counts[j]++;
  }
  return SUSP_OK;
}

int susp_diag_coordination(susp_ctx *ctx, int n, int npairs, const int *pairs, const double *dist,
                           double cutoff, int *counts, double *mean) {
  *mean = 0.0;
  int *c = counts;
  if (!c && n > 0) SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n, sizeof *c, &c));
  int rc = susp_diag_contacts(ctx, n, npairs, pairs, dist, cutoff, c);
  if (rc == SUSP_OK && n > 0) {
    long total = 0;
    for (int i = 0; i < n; i++)
      total += c[i];
    *mean = (double)total / n;
  }
  if (c != counts) susp_free(&c);
  SUSP_CALL(ctx, rc);
  return SUSP_OK;
}

int susp_diag_contact_histogram(susp_ctx *ctx, int n, const int *counts, int maxc, int *hist) {
  SUSP_CHECK(ctx, maxc >= 0, SUSP_ERR_INTERNAL, "histogram size %d must not be negative", maxc);
  for (int k = 0; k <= maxc; k++)
    hist[k] = 0;
  for (int i = 0; i < n; i++) {
    SUSP_CHECK(ctx, counts[i] >= 0, SUSP_ERR_INTERNAL, "negative contact count %d", counts[i]);
    hist[counts[i] < maxc ? counts[i] : maxc]++;
  }
  return SUSP_OK;
}

static int pairs_grow(susp_ctx *ctx, int need, int *cap, int **pairs, double **dist) {
  if (need <= *cap) return SUSP_OK;
  int c = *cap ? 2 * *cap : 64;
  SUSP_CALL(ctx, susp_realloc(ctx, 2 * (size_t)c, sizeof **pairs, pairs));
  SUSP_CALL(ctx, susp_realloc(ctx, (size_t)c, sizeof **dist, dist));
  *cap = c;
  return SUSP_OK;
}

static int pairs_brute_fill(susp_ctx *ctx, const susp_domain *dom, int n, const double *pos,
                            double cutoff, int *np, int *cap, int **pairs, double **dist) {
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) {
      double d[3] = {pos[3 * j] - pos[3 * i], pos[3 * j + 1] - pos[3 * i + 1],
                     pos[3 * j + 2] - pos[3 * i + 2]};
      susp_domain_min_image(dom, d);
      double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (!(r < cutoff)) continue;
      SUSP_CALL(ctx, pairs_grow(ctx, *np + 1, cap, pairs, dist));
      (*pairs)[2 * *np] = i;
      (*pairs)[2 * *np + 1] = j;
      (*dist)[*np] = r;
      (*np)++;
    }
  return SUSP_OK;
}

/* Pairs with normalised gap < g are exactly those with r < (a_i + a_j)(1 + g/2), i.e. the
 * neighbour pairs for extents ext_i = a_i (1 + g/2). */
static int min_gap_search(susp_neighbor *nb, int n, const double *pos, const double *radius,
                          double g, double *ext, double *gap, int *found) {
  for (int i = 0; i < n; i++)
    ext[i] = radius[i] * (1.0 + 0.5 * g);
  susp_neighbor_invalidate(nb);
  int rc = susp_neighbor_update(nb, n, pos, ext, NULL);
  susp_pair_list pl;
  if (!rc) rc = susp_neighbor_pairs(nb, &pl);
  if (rc) return rc;
  for (long t = 0; t < pl.npairs; t++) {
    const double s = radius[pl.i[t]] + radius[pl.j[t]];
    const double gt = (pl.dist[t] - s) / (0.5 * s);
    if (!*found || gt < *gap) *gap = gt;
    *found = 1;
  }
  return SUSP_OK;
}

int susp_diag_min_gap(susp_ctx *ctx, const susp_domain *dom, int n, const double *pos,
                      const double *radius, double *gap, int *found) {
  *gap = 0.0;
  *found = 0;
  if (n < 2) return SUSP_OK;
  double amin = DBL_MAX, diag = 0.0;
  for (int i = 0; i < n; i++)
    amin = fmin(amin, radius[i]);
  for (int d = 0; d < 3; d++)
    diag += dom->length[d] * dom->length[d];
  SUSP_CHECK(ctx, amin > 0.0, SUSP_ERR_INTERNAL, "radius %g", amin);
  susp_neighbor *nb = NULL;
  double *ext = NULL;
  SUSP_CALL(ctx, susp_neighbor_create(ctx, dom, 0.0, &nb));
  int rc = susp_calloc(ctx, (size_t)n, sizeof *ext, &ext);
  /* every pair is listed once (1 + g/2) 2 a_min exceeds the domain's diagonal */
  const double g_all = 2.0 * (sqrt(diag) / (2.0 * amin) - 1.0) + 1.0;
  for (double g = 1.0; !rc && !*found; g *= 4.0) {
    rc = min_gap_search(nb, n, pos, radius, fmin(g, g_all), ext, gap, found);
    if (g >= g_all) break;
  }
  susp_free(&ext);
  susp_neighbor_destroy(&nb);
  SUSP_CALL(ctx, rc);
  return SUSP_OK;
}

int susp_diag_pairs_brute(susp_ctx *ctx, const susp_domain *dom, int n, const double *pos,
                          double cutoff, int *npairs, int **pairs, double **dist) {
  *npairs = 0;
  *pairs = NULL;
  *dist = NULL;
  int cap = 0;
  int rc = pairs_brute_fill(ctx, dom, n, pos, cutoff, npairs, &cap, pairs, dist);
  if (rc) {
    susp_free(pairs);
    susp_free(dist);
    *npairs = 0;
    SUSP_CALL(ctx, rc);
  }
  return SUSP_OK;
}

/* ---- profiles ----------------------------------------------------------------------------- */

void susp_diag_profile_edges(const susp_domain *dom, int nbins, double *edges) {
  for (int k = 0; k <= nbins; k++)
    edges[k] = dom->length[1] * k / nbins;
}

/* Antiderivative of the cross-section area A(s) = pi (a^2 - s^2) on [-a, a], clamped outside:
 * G(s) = pi (a^2 s - s^3 / 3). */
static double area_integral(double s, double a) {
  if (s <= -a) s = -a;
  if (s >= a) s = a;
  return M_PI * (a * a * s - s * s * s / 3.0);
}

typedef struct profile_grid {
  double ly; /* L_y */
  int nbins;
  double scale; /* 1 / (L_x L_z dy) */
} profile_grid;

/* Add scale * int_{bin k} A_i dy, weighted by g[c], to out[k][c] for a sphere at yc. */
static void sphere_add(const profile_grid *pg, double yc, double a, int ncomp, const double *g,
                       double *out) {
  double dy = pg->ly / pg->nbins;
  if (!(yc + a > 0 && yc - a < pg->ly)) return; /* no overlap (also guards the int casts) */
  /* one bin of slack each side: a bin whose overlap rounding hides contributes ~0 anyway */
  int k0 = (int)floor((yc - a) / dy) - 1, k1 = (int)floor((yc + a) / dy) + 1;
  if (k0 < 0) k0 = 0;
  if (k1 > pg->nbins - 1) k1 = pg->nbins - 1;
  for (int k = k0; k <= k1; k++) {
    double lo = pg->ly * k / pg->nbins, hi = pg->ly * (k + 1) / pg->nbins;
    double w = (area_integral(hi - yc, a) - area_integral(lo - yc, a)) * pg->scale;
    for (int c = 0; c < ncomp; c++)
      out[k * ncomp + c] += w * (g ? g[c] : 1.0);
  }
}

static int profile_check(susp_ctx *ctx, const susp_domain *dom, int n, const double *radius,
                         int nbins) {
  SUSP_CHECK(ctx, nbins > 0 && n >= 0, SUSP_ERR_INTERNAL, "profile: nbins = %d, n = %d", nbins, n);
  for (int i = 0; i < n; i++)
    SUSP_CHECK(ctx, radius[i] > 0 && (!dom->periodic[1] || 2 * radius[i] <= dom->length[1]),
               SUSP_ERR_INPUT, "profile: particle %d has radius %g (box height %g)", i, radius[i],
               dom->length[1]);
  return SUSP_OK;
}

/* out[nbins][ncomp] += profile of all spheres (periodic images in y where periodic). */
static void profile_accumulate(const susp_domain *dom, int n, const double *pos,
                               const double *radius, int ncomp, const double *g, int nbins,
                               double *out) {
  profile_grid pg = {dom->length[1], nbins,
                     nbins / (dom->length[0] * dom->length[1] * dom->length[2])};
  for (int i = 0; i < n; i++) {
    double y = pos[3 * i + 1];
    const double *gi = g ? g + (size_t)i * ncomp : NULL;
    if (!dom->periodic[1]) {
      sphere_add(&pg, y, radius[i], ncomp, gi, out);
      continue;
    }
    y -= floor(y / pg.ly) * pg.ly; /* into [0, L_y): at most one neighbouring image overlaps */
    for (int m = -1; m <= 1; m++)
      sphere_add(&pg, y + m * pg.ly, radius[i], ncomp, gi, out);
  }
}

int susp_diag_volume_fraction(susp_ctx *ctx, const susp_domain *dom, int n, const double *pos,
                              const double *radius, int nbins, double *phi) {
  SUSP_CALL(ctx, profile_check(ctx, dom, n, radius, nbins));
  memset(phi, 0, (size_t)nbins * sizeof *phi);
  profile_accumulate(dom, n, pos, radius, 1, NULL, nbins, phi);
  return SUSP_OK;
}

void susp_diag_phasic_divide(int nbins, int ncomp, const double *gchi, const double *phi,
                             double *gmean) {
  for (int k = 0; k < nbins; k++)
    for (int c = 0; c < ncomp; c++)
      gmean[k * ncomp + c] = phi[k] > 0 ? gchi[k * ncomp + c] / phi[k] : 0.0;
}

int susp_diag_phasic_average(susp_ctx *ctx, const susp_domain *dom, int n, const double *pos,
                             const double *radius, int ncomp, const double *g, int nbins,
                             double *gchi, double *gmean, double *phi) {
  SUSP_CHECK(ctx, ncomp > 0, SUSP_ERR_INTERNAL, "phasic average: ncomp = %d", ncomp);
  SUSP_CALL(ctx, profile_check(ctx, dom, n, radius, nbins));
  memset(gchi, 0, (size_t)nbins * ncomp * sizeof *gchi);
  profile_accumulate(dom, n, pos, radius, ncomp, g, nbins, gchi);
  if (!gmean && !phi) return SUSP_OK;
  double *ph = phi;
  if (!ph) SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nbins, sizeof *ph, &ph));
  memset(ph, 0, (size_t)nbins * sizeof *ph);
  profile_accumulate(dom, n, pos, radius, 1, NULL, nbins, ph);
  if (gmean) susp_diag_phasic_divide(nbins, ncomp, gchi, ph, gmean);
  if (ph != phi) susp_free(&ph);
  return SUSP_OK;
}

/* ---- displacements ------------------------------------------------------------------------ */

void susp_diag_displacement(int n, const double *pos0, const double *pos, double mean[3],
                            double *msd) {
  mean[0] = mean[1] = mean[2] = 0.0;
  *msd = 0.0;
  if (n <= 0) return;
  for (int i = 0; i < n; i++)
    for (int d = 0; d < 3; d++) {
      double u = pos[3 * i + d] - pos0[3 * i + d];
      mean[d] += u;
      *msd += u * u;
    }
  for (int d = 0; d < 3; d++)
    mean[d] /= n;
  *msd /= n;
}

double susp_diag_gyration_radius(int n, const double *pos) {
  if (n <= 0) return 0.0;
  double c[3] = {0, 0, 0}, s = 0.0;
  for (int i = 0; i < n; i++)
    for (int d = 0; d < 3; d++)
      c[d] += pos[3 * i + d] / n;
  for (int i = 0; i < n; i++)
    for (int d = 0; d < 3; d++)
      s += (pos[3 * i + d] - c[d]) * (pos[3 * i + d] - c[d]);
  return sqrt(s / n);
}

/* ---- particle stress ---------------------------------------------------------------------- */

/* acc [3][3] += the full tensor of the five stored components (S11, S12, S13, S22, S23). */
static void stresslet_add(const double s[5], double scale, double acc[9]) {
  const double t[9] = {s[0], s[1], s[2], s[1], s[3], s[4], s[2], s[4], -s[0] - s[3]};
  for (int q = 0; q < 9; q++)
    acc[q] += scale * t[q];
}

int susp_diag_particle_stress(susp_ctx *ctx, const susp_domain *dom, int n, const double *stresslet,
                              const double *stresslet_lub, const double *contact_stress,
                              susp_diag_stress *out) {
  const double vol = dom->length[0] * dom->length[1] * dom->length[2];
  SUSP_CHECK(ctx, n >= 0 && vol > 0.0 && isfinite(vol), SUSP_ERR_INPUT,
             "particle stress of %d particles in a domain of volume %g", n, vol);
  memset(out, 0, sizeof *out);
  for (int i = 0; stresslet && i < n; i++) /* seed eq. 2.1.19, first term */
    stresslet_add(&stresslet[5 * i], 1.0 / vol, out->hydro);
  for (int i = 0; stresslet_lub && i < n; i++)
    stresslet_add(&stresslet_lub[5 * i], 1.0 / vol, out->lubrication);
  if (contact_stress) memcpy(out->contact, contact_stress, sizeof out->contact);
  for (int q = 0; q < 9; q++)
    out->total[q] = out->hydro[q] + out->contact[q];
  out->pressure = -(out->total[0] + out->total[4] + out->total[8]) / 3.0; /* eq. 2.1.21 */
  return SUSP_OK;
}

double susp_diag_relative_viscosity(const susp_diag_stress *s, double viscosity,
                                    double shear_rate) {
  if (!(viscosity > 0.0) || shear_rate == 0.0) return NAN;
  return 1.0 + s->total[5] / (viscosity * shear_rate); /* sigma_yz = total[1][2] */
}
