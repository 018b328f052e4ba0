/* Diagnostics: coordination number, exact-bin volume fraction and phasic profiles. */
#include "susp_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "diagnostics.h"

/* Deterministic uniform numbers in [0, 1) (64-bit LCG, Knuth's MMIX constants). */
static double lcg(unsigned long long *s) {
  *s = *s * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(*s >> 11) / 9007199254740992.0;
}

/* FCC lattice at contact: nearest-neighbour distance 2a means a cubic cell of side 2 sqrt(2) a;
 * 3 x 3 x 3 cells (108 spheres) in a periodic box of side 3 cells. Every sphere touches 12
 * others (FCC coordination number, exact crystallography); the next shell is at 2 sqrt(2) a,
 * so any contact cut-off R_ref in (2a, 2.83a) gives C = 12. */
static void test_fcc_coordination_12(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double a = 0.75, b = 2.0 * sqrt(2.0) * a;
  enum { M = 3, N = 4 * M * M * M };
  double pos[N][3];
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  int n = 0;
  for (int i = 0; i < M; i++)
    for (int j = 0; j < M; j++)
      for (int k = 0; k < M; k++)
        for (int q = 0; q < 4; q++) {
          pos[n][0] = (i + basis[q][0] + 0.25) * b;
          pos[n][1] = (j + basis[q][1] + 0.25) * b;
          pos[n][2] = (k + basis[q][2] + 0.25) * b;
          n++;
        }
  susp_domain dom;
  assert_int_equal(
      susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, (double[]){M * b, M * b, M * b}, &dom), 0);
  int npairs = 0, *pairs = NULL;
  double *dist = NULL;
  double rref = 2.2 * a;
  assert_int_equal(susp_diag_pairs_brute(ctx, &dom, N, &pos[0][0], 1.1 * b, &npairs, &pairs, &dist),
                   0);
  int counts[N];
  double mean = 0;
  assert_int_equal(susp_diag_coordination(ctx, N, npairs, pairs, dist, rref, counts, &mean), 0);
  assert_true(mean == 12.0);
  for (int i = 0; i < N; i++)
    assert_int_equal(counts[i], 12);
  int hist[15];
  assert_int_equal(susp_diag_contact_histogram(ctx, N, counts, 14, hist), 0);
  assert_int_equal(hist[12], N);
  assert_int_equal(hist[11] + hist[13] + hist[14], 0);
  /* the pair list at the cut-off, without distances: also 12, and 12 N / 2 pairs */
  susp_free(&pairs);
  susp_free(&dist);
  assert_int_equal(susp_diag_pairs_brute(ctx, &dom, N, &pos[0][0], rref, &npairs, &pairs, &dist),
                   0);
  assert_int_equal(npairs, 6 * N);
  assert_int_equal(susp_diag_coordination(ctx, N, npairs, pairs, NULL, 0.0, NULL, &mean), 0);
  assert_true(mean == 12.0);
  susp_free(&pairs);
  susp_free(&dist);
  susp_ctx_destroy(&ctx);
}

/* Histogram of counts {0,1,2,5,3} with maxc = 3: one each of 0, 1, 2 and two with >= 3; a pair
 * naming an out-of-range particle is an internal error. */
static void test_histogram_and_bad_pairs(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  int counts[5] = {0, 1, 2, 5, 3}, hist[4];
  assert_int_equal(susp_diag_contact_histogram(ctx, 5, counts, 3, hist), 0);
  assert_true(hist[0] == 1 && hist[1] == 1 && hist[2] == 1 && hist[3] == 2);
  int pairs[2][2] = {{0, 1}, {1, 5}};
  double mean;
  assert_int_equal(susp_diag_coordination(ctx, 3, 2, &pairs[0][0], NULL, 0, NULL, &mean),
                   SUSP_ERR_INTERNAL);
  susp_error_clear(ctx);
  pairs[1][1] = 1; /* (1, 1) is not a pair */
  assert_int_equal(susp_diag_coordination(ctx, 3, 2, &pairs[0][0], NULL, 0, NULL, &mean),
                   SUSP_ERR_INTERNAL);
  susp_error_clear(ctx);
  susp_ctx_destroy(&ctx);
}

/* sum_k phi_k dy / L_y = sum_i 4/3 pi a_i^3 / V (exact bin integrals of seed eq. 5.1.1; the bin
 * integrals telescope), for random polydisperse spheres in a channel and in a periodic box
 * where spheres cross y = 0 and y = L_y. */
static void test_profile_integrates_to_mean(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  enum { N = 60, NB = 37 };
  double pos[N][3], rad[N], phi[NB];
  unsigned long long seed = 12345;
  for (int kind = 0; kind < 2; kind++) {
    susp_domain dom;
    double len[3] = {10.0, 12.0, 8.0};
    assert_int_equal(
        susp_domain_init(ctx, kind ? SUSP_DOMAIN_PERIODIC : SUSP_DOMAIN_CHANNEL, len, &dom), 0);
    double vol = 0;
    for (int i = 0; i < N; i++) {
      rad[i] = 0.5 + 0.7 * lcg(&seed);
      pos[i][0] = len[0] * lcg(&seed);
      pos[i][1] = kind ? len[1] * (2.0 * lcg(&seed) - 0.5) /* anywhere, wrapped */
                       : rad[i] + (len[1] - 2 * rad[i]) * lcg(&seed);
      pos[i][2] = len[2] * lcg(&seed);
      vol += 4.0 / 3.0 * M_PI * rad[i] * rad[i] * rad[i];
    }
    if (kind) pos[0][1] = 0.1; /* certainly crosses y = 0 */
    assert_int_equal(susp_diag_volume_fraction(ctx, &dom, N, &pos[0][0], rad, NB, phi), 0);
    double sum = 0;
    for (int k = 0; k < NB; k++)
      sum += phi[k];
    double mean_phi = vol / susp_domain_volume(&dom);
    assert_rel_close(sum / NB, mean_phi, 1e-13);
  }
  susp_ctx_destroy(&ctx);
}

/* One sphere (a = 1.3, y0 = 3.3) in a channel: each bin value equals the bin average of
 * pi (a^2 - (y - y0)^2) / (L_x L_z), computed independently here with 2-point Gauss-Legendre
 * quadrature on the bin's overlap with [y0 - a, y0 + a] (exact for this quadratic). */
static void test_single_sphere_analytic(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  enum { NB = 16 };
  const double a = 1.3, y0 = 3.3, lx = 5.0, ly = 8.0, lz = 6.0, dy = ly / NB;
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, (double[]){lx, ly, lz}, &dom), 0);
  double pos[3] = {1.0, y0, 2.0}, phi[NB];
  assert_int_equal(susp_diag_volume_fraction(ctx, &dom, 1, pos, &a, NB, phi), 0);
  for (int k = 0; k < NB; k++) {
    double lo = fmax(k * dy, y0 - a), hi = fmin((k + 1) * dy, y0 + a), expect = 0;
    if (hi > lo) {
      double c = 0.5 * (lo + hi), h = 0.5 * (hi - lo), g = 1.0 / sqrt(3.0);
      for (int q = -1; q <= 1; q += 2) {
        double s = c + q * g * h - y0;
        expect += h * M_PI * (a * a - s * s);
      }
      expect /= lx * lz * dy;
    }
    /* round-off relative to the peak value pi a^2 / (L_x L_z) (a bin touched over a width of
     * one ulp has a value of order 1e-32 either way) */
    assert_close(phi[k], expect, 1e-14 * M_PI * a * a / (lx * lz));
    if (hi <= lo) assert_true(phi[k] == 0.0);
  }
  susp_ctx_destroy(&ctx);
}

/* Phasic average of a constant g = (2.5, -1) returns that constant wherever phi > 0 and 0
 * elsewhere (seed eq. 2.1.23), and <g chi_p> = g phi; two spheres apart in y with different g
 * give each its own value in its bins. */
static void test_phasic_constant(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  enum { N = 20, NB = 24 };
  susp_domain dom;
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, (double[]){9.0, 12.0, 7.0}, &dom), 0);
  double pos[N][3], rad[N], g[N][2], gchi[NB][2], gmean[NB][2], phi[NB];
  unsigned long long seed = 99;
  for (int i = 0; i < N; i++) {
    rad[i] = 0.8 + 0.3 * lcg(&seed);
    pos[i][0] = 9.0 * lcg(&seed);
    pos[i][1] = rad[i] + (4.0 - 2 * rad[i]) * lcg(&seed); /* y < 4: upper bins empty */
    pos[i][2] = 7.0 * lcg(&seed);
    g[i][0] = 2.5;
    g[i][1] = -1.0;
  }
  assert_int_equal(susp_diag_phasic_average(ctx, &dom, N, &pos[0][0], rad, 2, &g[0][0], NB,
                                            &gchi[0][0], &gmean[0][0], phi),
                   0);
  int nonzero = 0, zero = 0;
  for (int k = 0; k < NB; k++) {
    if (phi[k] > 0) {
      nonzero++;
      assert_rel_close(gmean[k][0], 2.5, 1e-14);
      assert_rel_close(gmean[k][1], -1.0, 1e-14);
      assert_rel_close(gchi[k][0], 2.5 * phi[k], 1e-14);
    } else {
      zero++;
      assert_true(gmean[k][0] == 0 && gmean[k][1] == 0);
    }
  }
  assert_true(nonzero > 0 && zero > 0);
  /* two spheres, one near each wall */
  double p2[2][3] = {{1, 2, 1}, {1, 9, 1}}, r2[2] = {1, 1}, g2[2] = {3.0, 7.0}, m2[NB], c2[NB];
  assert_int_equal(susp_diag_phasic_average(ctx, &dom, 2, &p2[0][0], r2, 1, g2, NB, c2, m2, NULL),
                   0);
  for (int k = 0; k < NB; k++) {
    double yc = (k + 0.5) * 0.5;
    if (yc > 1 && yc < 3) assert_rel_close(m2[k], 3.0, 1e-14);
    if (yc > 8 && yc < 10) assert_rel_close(m2[k], 7.0, 1e-14);
  }
  susp_ctx_destroy(&ctx);
}

/* Displacement by (1, 2, 3) of every particle: mean (1, 2, 3), mean square 14; the radius of
 * gyration of (+-1, 0, 0) is 1 (exact). */
/* susp_diag_min_gap over all pairs equals brute force (every pair, minimum image) for sparse
 * random spheres whose nearest pair is far outside any contact range (issue 10 item 11: the
 * summary's min_gap must exist without a near pair), in a box and in a channel; n < 2: none. */
static void test_min_gap_all_pairs(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  enum { N = 40 };
  double pos[N][3], rad[N];
  unsigned long long seed = 7;
  for (int kind = 0; kind < 2; kind++) {
    susp_domain dom;
    assert_int_equal(susp_domain_init(ctx, kind ? SUSP_DOMAIN_CHANNEL : SUSP_DOMAIN_PERIODIC,
                                      (double[]){60, 50, 70}, &dom),
                     0);
    for (int i = 0; i < N; i++) {
      rad[i] = 0.5 + lcg(&seed);
      for (int d = 0; d < 3; d++)
        pos[i][d] = rad[i] + (dom.length[d] - 2 * rad[i]) * lcg(&seed);
    }
    double brute = INFINITY;
    for (int i = 0; i < N; i++)
      for (int j = i + 1; j < N; j++) {
        double r[3] = {pos[j][0] - pos[i][0], pos[j][1] - pos[i][1], pos[j][2] - pos[i][2]};
        susp_domain_min_image(&dom, r);
        const double s = rad[i] + rad[j];
        brute = fmin(brute, (sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) - s) / (0.5 * s));
      }
    double gap = 0.0;
    int found = 0;
    assert_int_equal(susp_diag_min_gap(ctx, &dom, N, &pos[0][0], rad, &gap, &found), 0);
    assert_int_equal(found, 1);
    assert_true(brute > 1.0); /* far outside the contact range: the old summary had no key */
    assert_true(gap == brute);
    assert_int_equal(susp_diag_min_gap(ctx, &dom, 1, &pos[0][0], rad, &gap, &found), 0);
    assert_int_equal(found, 0);
  }
  susp_ctx_destroy(&ctx);
}

static void test_displacement_gyration(void **state) {
  (void)state;
  double p0[2][3] = {{-1, 0, 0}, {1, 0, 0}}, p1[2][3] = {{0, 2, 3}, {2, 2, 3}}, mean[3], msd;
  susp_diag_displacement(2, &p0[0][0], &p1[0][0], mean, &msd);
  assert_true(mean[0] == 1 && mean[1] == 2 && mean[2] == 3 && msd == 14);
  assert_true(susp_diag_gyration_radius(2, &p0[0][0]) == 1.0);
  assert_true(susp_diag_gyration_radius(0, NULL) == 0.0);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_fcc_coordination_12),
    cmocka_unit_test(test_histogram_and_bad_pairs),
    cmocka_unit_test(test_profile_integrates_to_mean),
    cmocka_unit_test(test_single_sphere_analytic),
    cmocka_unit_test(test_phasic_constant),
    cmocka_unit_test(test_displacement_gyration),
    cmocka_unit_test(test_min_gap_all_pairs),
};

SUSP_TEST_MAIN(tests)
