/* Lubrication pairs in periodic boxes smaller than two pair cut-offs (fcm/lubrication/
 * lub_matrix.c, lub_image_pairs): there one pair of spheres can sit below the cut-off
 * xi_c = 0.8 through two images at once, or a sphere through its own image, which the
 * minimum image misses. The reference is the same configuration replicated k x k x k times in a
 * box of side k L, large enough that the minimum image (the neighbour-list path) is exact:
 * by periodicity the replicated system under the replicated motion carries the replicated
 * loads, so on the first copy R^L_big u_big = R^L_small u_small, and likewise the background
 * strain loads and the lubrication stresslets. The two paths share only the pair block
 * formulas, not the pair search, so agreement to round-off checks the image search (every
 * image found once, self images once, the right separation vectors). Bound 1e-12 of the
 * largest load: the same blocks summed in another order (measured: the printed values). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "susp_test.h"

#include "lubrication.h"

enum { ND = 6, MAXP = 64 * 3 };

typedef struct lub_out {
  double f[MAXP * ND];  /* R^L_UU u */
  double f0[MAXP * ND]; /* background strain loads */
  double S[MAXP * 5];   /* lubrication stresslets */
  long npairs;
} lub_out;

/* The correction of n spheres in a periodic cube of side L: loads of the motion u and of the
 * uniform strain e [5] (components), and the stresslets. */
static void lub_eval(susp_ctx *ctx, double L, int n, const double *pos, const double *radius,
                     const double *u, const double e[5], lub_out *out) {
  fcm_lub_params p;
  fcm_lub_params_default(&p);
  p.twin_kmax = 60; /* both boxes use the same tables: their accuracy does not enter the check */
  susp_domain dom;
  const double len[3] = {L, L, L};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, len, &dom), 0);
  fcm_lub *l = NULL;
  assert_int_equal(fcm_lub_create(ctx, &p, &dom, 1.0, &l), 0);
  double einf[MAXP * 5];
  for (int i = 0; i < n; i++)
    memcpy(einf + 5 * i, e, 5 * sizeof(double));
  assert_int_equal(fcm_lub_update(l, n, ND, pos, radius, einf, NULL, NULL), 0);
  out->npairs = fcm_lub_npairs(l);
  fcm_lub_apply(l, u, out->f);
  fcm_lub_background(l, out->f0);
  fcm_lub_stresslets(l, u, out->S);
  fcm_lub_destroy(&l);
}

/* The scene (n spheres in a cube of side L) against its k^3 replica: max relative differences
 * of the three outputs on the first copy; returns the small box's pair count. */
static long check_replica(double L, int n, const double *pos, const double *radius, int k) {
  susp_ctx *ctx = susp_test_ctx();
  const int nb = n * k * k * k;
  assert_true(nb <= MAXP);
  double posb[MAXP * 3], radb[MAXP], u[MAXP * ND], ub[MAXP * ND];
  for (int i = 0; i < n; i++)
    for (int c = 0; c < ND; c++) /* a motion with every component different */
      u[ND * i + c] = sin(1.0 + 3.7 * i + 1.3 * c) * (c < 3 ? 1.0 : 0.6);
  int m = 0;
  for (int a = 0; a < k; a++)
    for (int b = 0; b < k; b++)
      for (int c = 0; c < k; c++)
        for (int i = 0; i < n; i++, m++) {
          posb[3 * m] = pos[3 * i] + a * L;
          posb[3 * m + 1] = pos[3 * i + 1] + b * L;
          posb[3 * m + 2] = pos[3 * i + 2] + c * L;
          radb[m] = radius[i];
          memcpy(ub + ND * m, u + ND * i, ND * sizeof(double));
        }
  const double e[5] = {0.3, -0.2, 0.5, 0.1, -0.4};
  static lub_out small, big;
  lub_eval(ctx, L, n, pos, radius, u, e, &small);
  lub_eval(ctx, k * L, nb, posb, radb, ub, e, &big);
  double df = 0.0, d0 = 0.0, dS = 0.0, mf = 0.0, m0 = 0.0, mS = 0.0;
  for (int i = 0; i < n * ND; i++) {
    df = fmax(df, fabs(small.f[i] - big.f[i]));
    d0 = fmax(d0, fabs(small.f0[i] - big.f0[i]));
    mf = fmax(mf, fabs(big.f[i]));
    m0 = fmax(m0, fabs(big.f0[i]));
  }
  for (int i = 0; i < n * 5; i++) {
    dS = fmax(dS, fabs(small.S[i] - big.S[i]));
    mS = fmax(mS, fabs(big.S[i]));
  }
  print_message("L = %.3g, n = %d, replica %d^3: pairs %ld (replica %ld = %d^3 x %ld), "
                "R u %.2e, f0 %.2e, S %.2e (relative; max %.3g, %.3g, %.3g)\n",
                L, n, k, small.npairs, big.npairs, k, big.npairs / (k * k * k), df / mf,
                d0 / (m0 > 0.0 ? m0 : mf), dS / mS, mf, m0, mS);
  /* a sphere and its own images in a uniform strain take equal and opposite strain loads from
   * the images at +s L and -s L, so f0 = 0 there: measured against the motion's loads then */
  const double s0 = m0 > 0.0 ? m0 : mf;
  assert_true(mf > 0.0 && mS > 0.0);
  assert_true(df <= 1e-12 * mf);
  assert_true(d0 <= 1e-12 * s0);
  assert_true(dS <= 1e-12 * mS);
  /* every pair of the replica is one image pair of the small box, k^3 times over */
  assert_int_equal(big.npairs, (long)k * k * k * small.npairs);
  susp_ctx_destroy(&ctx);
  return small.npairs;
}

/* Two equal spheres 2.35 a apart along x in a box of 4.8 a (an 8-sphere box at phi = 0.3):
 * the pair is below the cut-off (centre distance < 2.8 a) both directly (gap 0.35) and
 * through the image 2.45 a away (gap 0.45), so it counts twice; the third sphere is below the
 * cut-off with each of them once (gaps 0.42, 0.39): 4 pairs (counted by hand over the shifts
 * -2..2; the minimum image would give 3). */
static void test_two_images(void **state) {
  (void)state;
  const double pos[9] = {1.0, 2.4, 2.4, 3.35, 2.4, 2.4, 2.2, 0.3, 2.4};
  const double radius[3] = {1.0, 1.0, 1.0};
  assert_int_equal(check_replica(4.8, 3, pos, radius, 2), 4);
}

/* One sphere in a box of 2.6 a: it is 0.6 a from its own images along x, y and z (gap 0.6 of
 * the radius, below 0.8): three self pairs, one per axis (the pair through +L and -L is one). */
static void test_self_images(void **state) {
  (void)state;
  const double pos[3] = {1.3, 1.3, 1.3};
  const double radius[1] = {1.0};
  assert_int_equal(check_replica(2.6, 1, pos, radius, 3), 3);
}

/* Unequal spheres (lambda = 0.5) in a box of 3.6 a: the large sphere and a small one 1.75 a
 * apart along x are below the cut-off directly (gap 0.33 of the mean radius) and through the
 * image (0.47); the second small sphere with the large one (0.11): 3 pairs (by hand). */
static void test_unequal(void **state) {
  (void)state;
  const double pos[9] = {0.7, 1.1, 2.0, 2.45, 1.1, 2.0, 1.6, 2.4, 2.0};
  const double radius[3] = {1.0, 0.5, 0.5};
  assert_int_equal(check_replica(3.6, 3, pos, radius, 2), 3);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_two_images),
                                     cmocka_unit_test(test_self_images),
                                     cmocka_unit_test(test_unequal)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
