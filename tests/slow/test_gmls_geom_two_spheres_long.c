/* Two equal spheres settling, the table of docs/accuracy_cost_gmls_geometry.md ("Two spheres
 * settling"); scene, symmetry and reference: tests/support/gmls_geom_pair.h.
 * Environment TGP_RUN = "L h gap side enrich nearest jitter nb seed sym" runs one case and prints
 * it (enrich 0 none, 2 stokes; nb 1: the single sphere at the centre). */
#include "gmls_geom_pair.h"

static void print_case(const tgp_case *c, const tgp_out *o) {
  printf(
      "L %.3g h %.4g a %.3g gap %.2f %s enrich %d nearest %d jitter %.2f seed %lu sym %d nb %d: u0 "
      "%.6f u1 %.6f (u0/u1 - 1 = %+.3e) w0 %+.5f w1 %+.5f off %.1e points %d unknowns %lld "
      "time %.1f s\n",
      c->L, c->h, c->a, c->g, c->side ? "side" : "along", (int)c->enrich, c->nearest, c->jitter,
      c->seed, c->symmetric, c->nb, o->u[0], o->u[1], o->u[0] / o->u[1] - 1.0, o->w[0], o->w[1],
      o->off, o->npoints, o->unknowns, o->time);
  fflush(stdout);
}

static void test_env_case(void **state) {
  (void)state;
  const char *s = getenv("TGP_RUN");
  if (!s) skip();
  tgp_case c;
  tgp_case_init(&c, 0.25, 1.0, 2.0, 1.0 / 8, 0);
  int side, enrich, nearest, nb, sym;
  unsigned long seed;
  assert_int_equal(sscanf(s, "%lf %lf %lf %d %d %d %lf %d %lu %d", &c.L, &c.h, &c.g, &side, &enrich,
                          &nearest, &c.jitter, &nb, &seed, &sym),
                   10);
  c.symmetric = sym;
  c.side = side;
  c.enrich = (gmls_enrich_mode)enrich;
  c.nearest = nearest;
  c.nb = nb;
  c.seed = seed;
  susp_ctx *ctx = susp_test_ctx();
  tgp_out o;
  tgp_run(ctx, &c, &o);
  print_case(&c, &o);
  if (nb == 2) {
    double w;
    const double ex = tgp_exact(ctx, c.g, c.side, &w);
    printf("  exact unbounded u/U0 = %.6f, Omega_z a/U0 = %+.6f\n", ex, w);
  }
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_env_case),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
