/* Neighbour search (common/neighbor.h): exactness against brute force, skin logic, errors.
 * Reference: the brute-force O(n^2) search over all pairs with the same minimum-image
 * displacement (susp_domain_min_image), i.e. the definition of the pair set itself. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "susp_test.h"

#include "neighbor.h"

/* splitmix64 (Steele, Lea & Flood 2014): a small reproducible generator for test data. */
static double test_uniform(uint64_t *s) {
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53;
}

typedef struct config {
  int n;
  double *pos; /* [n][3] */
  double *ext; /* [n] */
} config;

/* Random positions in the domain (outside [0, L) in periodic directions half of the time, to
 * exercise unwrapped coordinates) and extents uniform in [ext_lo, ext_hi]. */
static config random_config(const susp_domain *dom, int n, double ext_lo, double ext_hi,
                            uint64_t seed) {
  config c = {n, calloc(3 * (size_t)n + 1, sizeof(double)), calloc((size_t)n + 1, sizeof(double))};
  for (int i = 0; i < n; i++) {
    for (int k = 0; k < 3; k++) {
      double u = test_uniform(&seed) * dom->length[k];
      if (dom->periodic[k] && test_uniform(&seed) < 0.5)
        u += dom->length[k] * (test_uniform(&seed) < 0.5 ? -1 : 2);
      c.pos[3 * i + k] = u;
    }
    c.ext[i] = ext_lo + (ext_hi - ext_lo) * test_uniform(&seed);
  }
  return c;
}

static void config_free(config *c) {
  free(c->pos);
  free(c->ext);
}

/* Brute force: the pairs (i < j) with |min-image x_j - x_i| < ext_i + ext_j, with the vector. */
static double brute_vector(const susp_domain *dom, const config *c, int i, int j, double d[3]) {
  for (int k = 0; k < 3; k++)
    d[k] = c->pos[3 * j + k] - c->pos[3 * i + k];
  susp_domain_min_image(dom, d);
  return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

static void check_pairs(const susp_domain *dom, const config *c, const susp_pair_list *pl) {
  long t = 0;
  for (int i = 0; i < c->n; i++)
    for (int j = i + 1; j < c->n; j++) {
      double d[3];
      const double dist = brute_vector(dom, c, i, j, d);
      if (!(dist < c->ext[i] + c->ext[j])) continue;
      if (t >= pl->npairs) fail_msg("pair (%d,%d) missing (list has %ld)", i, j, pl->npairs);
      if (pl->i[t] != i || pl->j[t] != j)
        fail_msg("pair %ld is (%d,%d), brute force (%d,%d)", t, pl->i[t], pl->j[t], i, j);
      assert_memory_equal(pl->r + 3 * t, d, sizeof d);
      assert_memory_equal(pl->dist + t, &dist, sizeof dist);
      t++;
    }
  assert_int_equal(t, pl->npairs);
}

/* Rows of [lo, hi): all j != i in ascending order, same vectors as brute force. */
static void check_rows(const susp_domain *dom, const config *c, const susp_row_list *rl) {
  for (int i = rl->lo; i < rl->hi; i++) {
    long t = rl->offset[i - rl->lo];
    for (int j = 0; j < c->n; j++) {
      double d[3];
      if (j == i) continue;
      const double dist = brute_vector(dom, c, i, j, d);
      if (!(dist < c->ext[i] + c->ext[j])) continue;
      if (t >= rl->offset[i - rl->lo + 1] || rl->j[t] != j)
        fail_msg("row %d: neighbour %d missing or out of order", i, j);
      assert_memory_equal(rl->r + 3 * t, d, sizeof d);
      t++;
    }
    assert_int_equal(t, rl->offset[i - rl->lo + 1]);
  }
}

/* Build, compare pairs and a few row ranges with brute force. */
static void check_config(susp_ctx *ctx, const susp_domain *dom, const config *c, double skin) {
  susp_neighbor *nb = NULL;
  assert_int_equal(susp_neighbor_create(ctx, dom, skin, &nb), 0);
  int rebuilt = 0;
  assert_int_equal(susp_neighbor_update(nb, c->n, c->pos, c->ext, &rebuilt), 0);
  assert_int_equal(rebuilt, 1);
  susp_pair_list pl;
  assert_int_equal(susp_neighbor_pairs(nb, &pl), 0);
  check_pairs(dom, c, &pl);
  const int ranges[3][2] = {{0, c->n}, {0, c->n / 2}, {c->n / 3, c->n}};
  for (int r = 0; r < 3; r++) {
    susp_row_list rl;
    assert_int_equal(susp_neighbor_rows(nb, ranges[r][0], ranges[r][1], &rl), 0);
    check_rows(dom, c, &rl);
  }
  /* (c) the one-shot query gives the same rows, and the next update rebuilds */
  for (int r = 0; r < 3; r++) {
    susp_row_list rl;
    assert_int_equal(susp_neighbor_query(nb, c->n, c->pos, c->ext, ranges[r][0], ranges[r][1], &rl),
                     0);
    check_rows(dom, c, &rl);
  }
  assert_int_equal(susp_neighbor_update(nb, c->n, c->pos, c->ext, &rebuilt), 0);
  assert_int_equal(rebuilt, 1);
  assert_int_equal(susp_neighbor_pairs(nb, &pl), 0);
  check_pairs(dom, c, &pl);
  susp_neighbor_destroy(&nb);
  assert_null(nb);
}

/* Random periodic boxes: several sizes, polydisperse extents, several skins. */
static void test_pairs_periodic(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const int sizes[] = {0, 1, 2, 17, 300, 1500};
  const double boxes[][3] = {{10, 10, 10}, {12, 7, 20}, {30, 30, 30}};
  for (int b = 0; b < 3; b++)
    for (int s = 0; s < 6; s++) {
      susp_domain dom;
      assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, boxes[b], &dom), 0);
      config c = random_config(&dom, sizes[s], 0.3, 1.6, 1000u * b + s);
      check_config(ctx, &dom, &c, 0.0);
      check_config(ctx, &dom, &c, 0.4);
      config_free(&c);
    }
  susp_ctx_destroy(&ctx);
}

/* Random channels (walls at y = 0, H_y; periodic x, z). */
static void test_pairs_channel(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const int sizes[] = {1, 5, 200, 1200};
  const double boxes[][3] = {{10, 8, 10}, {16, 3, 9}, {6, 24, 40}};
  for (int b = 0; b < 3; b++)
    for (int s = 0; s < 4; s++) {
      susp_domain dom;
      assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_CHANNEL, boxes[b], &dom), 0);
      config c = random_config(&dom, sizes[s], 0.5, 1.2, 77u + 10u * b + s);
      check_config(ctx, &dom, &c, 0.3);
      config_free(&c);
    }
  susp_ctx_destroy(&ctx);
}

/* Boxes with fewer than 3 cells in some or all directions (1 or 2 cells): no duplicate
 * images, same pairs as brute force. The extents reach about L/2. */
static void test_pairs_small_boxes(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  const double boxes[][3] = {{3, 3, 3}, {4.5, 4.5, 4.5}, {5, 20, 5}, {2.5, 30, 7}};
  for (int b = 0; b < 4; b++)
    for (int kind = 0; kind < 2; kind++) {
      susp_domain dom;
      assert_int_equal(
          susp_domain_init(ctx, kind ? SUSP_DOMAIN_CHANNEL : SUSP_DOMAIN_PERIODIC, boxes[b], &dom),
          0);
      config c = random_config(&dom, 60, 0.4, 1.1, 500u + 7u * b + kind);
      check_config(ctx, &dom, &c, 0.2);
      config_free(&c);
    }
  susp_ctx_destroy(&ctx);
}

/* Skin: moves below skin/2 keep the list (no rebuild) and the pair set stays exact; a move
 * beyond skin/2, or extents growing by more than skin/2, rebuild. Re-wrapping a particle
 * across the periodic boundary is not a move. */
static void test_skin_logic(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_domain dom;
  const double len[3] = {15, 15, 15};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, len, &dom), 0);
  config c = random_config(&dom, 800, 0.8, 1.2, 42);
  const double skin = 0.5;
  susp_neighbor *nb = NULL;
  assert_int_equal(susp_neighbor_create(ctx, &dom, skin, &nb), 0);
  int rebuilt = -1;
  assert_int_equal(susp_neighbor_update(nb, c.n, c.pos, c.ext, &rebuilt), 0);
  assert_int_equal(rebuilt, 1);
  uint64_t seed = 9;
  susp_pair_list pl;
  for (int step = 0; step < 10; step++) { /* each particle moves at most 0.024 a step */
    for (int q = 0; q < 3 * c.n; q++)
      c.pos[q] += 0.024 / sqrt(3.0) * (2 * test_uniform(&seed) - 1);
    assert_int_equal(susp_neighbor_update(nb, c.n, c.pos, c.ext, &rebuilt), 0);
    assert_int_equal(rebuilt, 0); /* total move <= 0.24 < skin/2 = 0.25 */
    assert_int_equal(susp_neighbor_pairs(nb, &pl), 0);
    check_pairs(&dom, &c, &pl);
  }
  for (int i = 0; i < c.n; i++)
    susp_domain_wrap(&dom, c.pos + 3 * i);
  assert_int_equal(susp_neighbor_update(nb, c.n, c.pos, c.ext, &rebuilt), 0);
  assert_int_equal(rebuilt, 0);
  assert_int_equal(susp_neighbor_stats_get(nb).rebuilds, 1);
  c.pos[3 * 5] += 0.3; /* one particle moves by more than skin/2 */
  assert_int_equal(susp_neighbor_update(nb, c.n, c.pos, c.ext, &rebuilt), 0);
  assert_int_equal(rebuilt, 1);
  assert_int_equal(susp_neighbor_pairs(nb, &pl), 0);
  check_pairs(&dom, &c, &pl);
  for (int i = 0; i < c.n; i++)
    c.ext[i] += 0.2; /* growth within skin/2: kept */
  assert_int_equal(susp_neighbor_update(nb, c.n, c.pos, c.ext, &rebuilt), 0);
  assert_int_equal(rebuilt, 0);
  assert_int_equal(susp_neighbor_pairs(nb, &pl), 0);
  check_pairs(&dom, &c, &pl);
  c.ext[7] += 0.1; /* particle 7 has now grown by 0.3 > skin/2 */
  assert_int_equal(susp_neighbor_update(nb, c.n, c.pos, c.ext, &rebuilt), 0);
  assert_int_equal(rebuilt, 1);
  assert_int_equal(susp_neighbor_pairs(nb, &pl), 0);
  check_pairs(&dom, &c, &pl);
  for (int i = 0; i < c.n; i++)
    c.ext[i] -= 0.3; /* shrinking never needs a rebuild */
  assert_int_equal(susp_neighbor_update(nb, c.n, c.pos, c.ext, &rebuilt), 0);
  assert_int_equal(rebuilt, 0);
  assert_int_equal(susp_neighbor_pairs(nb, &pl), 0);
  check_pairs(&dom, &c, &pl);
  assert_int_equal(susp_neighbor_update(nb, c.n - 1, c.pos, c.ext, &rebuilt), 0);
  assert_int_equal(rebuilt, 1); /* a different particle count rebuilds */
  susp_neighbor_stats st = susp_neighbor_stats_get(nb);
  assert_int_equal(st.rebuilds, 4);
  assert_int_equal(st.updates, 17);
  susp_neighbor_destroy(&nb);
  config_free(&c);
  susp_ctx_destroy(&ctx);
}

/* A NaN position is SUSP_ERR_NONFINITE; a negative extent SUSP_ERR_INPUT. */
static void test_errors(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_domain dom;
  const double len[3] = {10, 10, 10};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, len, &dom), 0);
  config c = random_config(&dom, 10, 1, 1, 3);
  susp_neighbor *nb = NULL;
  assert_int_equal(susp_neighbor_create(ctx, &dom, 0.1, &nb), 0);
  c.pos[3 * 4 + 1] = NAN;
  assert_int_equal(susp_neighbor_update(nb, c.n, c.pos, c.ext, NULL), SUSP_ERR_NONFINITE);
  assert_non_null(strstr(susp_error_message(ctx), "particle 4"));
  susp_error_clear(ctx);
  c.pos[3 * 4 + 1] = 1.0;
  c.ext[2] = -1.0;
  assert_int_equal(susp_neighbor_update(nb, c.n, c.pos, c.ext, NULL), SUSP_ERR_INPUT);
  susp_error_clear(ctx);
  susp_neighbor_destroy(&nb);
  susp_neighbor_destroy(&nb); /* NULL is accepted */
  config_free(&c);
  susp_ctx_destroy(&ctx);
}

/* 1e5 particles at phi ~ 0.4 (L = 100): rows of 200 sampled particles equal brute force. */
static void test_large_count(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_domain dom;
  const double len[3] = {100, 100, 100};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, len, &dom), 0);
  config c = random_config(&dom, 100000, 1.005, 1.005, 11);
  susp_neighbor *nb = NULL;
  assert_int_equal(susp_neighbor_create(ctx, &dom, 0.2, &nb), 0);
  assert_int_equal(susp_neighbor_update(nb, c.n, c.pos, c.ext, NULL), 0);
  for (int s = 0; s < 200; s++) {
    const int lo = (int)((long)s * 499 % c.n);
    susp_row_list rl;
    assert_int_equal(susp_neighbor_rows(nb, lo, lo + 1, &rl), 0);
    check_rows(&dom, &c, &rl);
  }
  susp_pair_list pl;
  assert_int_equal(susp_neighbor_pairs(nb, &pl), 0);
  susp_row_list rl;
  assert_int_equal(susp_neighbor_rows(nb, 0, c.n, &rl), 0);
  assert_int_equal(2 * pl.npairs, rl.offset[c.n]); /* full rows hold each pair twice */
  susp_neighbor_destroy(&nb);
  config_free(&c);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_pairs_periodic),
      cmocka_unit_test(test_pairs_channel),
      cmocka_unit_test(test_pairs_small_boxes),
      cmocka_unit_test(test_skin_logic),
      cmocka_unit_test(test_errors),
      cmocka_unit_test(test_large_count),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof tests / sizeof tests[0]);
}
