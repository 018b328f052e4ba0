/* Two equal spheres settling, the table of docs/accuracy_cost_gmls_geometry.md ("Two spheres
 * settling"); scene, symmetry and reference: tests/support/gmls_geom_pair.h.
 * Environment TGP_RUN = "L h gap side enrich nearest jitter nb seed sym" runs one case and prints
 * it (enrich 0 none, 2 stokes; nb 1: the single sphere at the centre). */
#include "gmls_geom_pair.h"

static void print_case(const tgp_case *c, const tgp_out *o) {
  printf(
      "L %.3g h %.4g a %.3g gap %.2f %s band %g enrich %d nearest %d jitter %.2f seed %lu sym %d "
      "nb %d: u0 "
      "%.6f u1 %.6f (u0/u1 - 1 = %+.3e) w0 %+.5f w1 %+.5f off %.1e refl %+.6f points %d unknowns "
      "%lld "
      "time %.1f s\n",
      c->L, c->h, c->a, c->g, c->side ? "side" : "along", c->enrich_band, (int)c->enrich,
      c->nearest, c->jitter, c->seed, c->symmetric, c->nb, o->u[0], o->u[1],
      o->u[0] / o->u[1] - 1.0, o->w[0], o->w[1], o->off, o->refl, o->npoints, o->unknowns, o->time);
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
  assert_true(sscanf(s, "%lf %lf %lf %d %d %d %lf %d %lu %d %lf", &c.L, &c.h, &c.g, &side, &enrich,
                     &nearest, &c.jitter, &nb, &seed, &sym, &c.enrich_band) >= 10);
  c.symmetric = sym;
  c.side = side;
  c.enrich = (gmls_enrich_mode)enrich;
  c.nearest = nearest;
  c.nb = nb;
  c.seed = seed;
  c.held = getenv("TGP_HELD") != NULL;
  susp_ctx *ctx = susp_test_ctx();
  tgp_out o;
  tgp_run(ctx, &c, &o);
  print_case(&c, &o);
  if (nb == 2) {
    double w;
    susp_res_twin *twin = tgp_twin(ctx, 100);
    const double ex = tgp_exact(ctx, twin, c.g, c.side, &w);
    susp_res_twin_destroy(&twin);
    printf("  exact unbounded u/U0 = %.6f, Omega_z a/U0 = %+.6f\n", ex, w);
  }
  susp_ctx_destroy(&ctx);
}

static void test_table(void **state) {
  (void)state;
  if (getenv("TGP_RUN")) skip();
  const char *hs = getenv("TGP_H");
  const double h = 1.0 / (hs ? atof(hs) : 6.0);
  susp_ctx *ctx = susp_test_ctx();
  const double gaps[3] = {0.5, 1.0, 2.0};
  susp_res_twin *twin = tgp_twin(ctx, 100);
  printf(
      "| gap / a | direction | U_p box | W00 | W01 | ours | exact | error | K0/K1 - 1 | points | "
      "time |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int side = 0; side < 2; side++)
    for (int i = 0; i < 3; i++) {
      tgp_case c;
      tgp_case_init(&c, 0.25, gaps[i], 2.0, h, side);
      c.jitter = 0.3;
      tgp_out p, s;
      tgp_run(ctx, &c, &p);
      c.nb = 1;
      tgp_run(ctx, &c, &s);
      const double exact = tgp_exact(ctx, twin, c.g, side, NULL);
      const double w00 = s.u[0] - 1.0, est = p.u[0] - w00 - s.refl, err = est / exact - 1.0;
      printf("| %.1f | %s | %.4f | %+.4f | %+.4f | %.4f | %.4f | %+.2f %% | %+.1e | %d | %.1f + "
             "%.1f s |\n",
             c.g, side ? "side by side" : "along", p.u[0], w00, s.refl, est, exact, 100.0 * err,
             p.u[0] / p.u[1] - 1.0, p.npoints, p.time, s.time);
      fflush(stdout);
      assert_true(fabs(p.u[0] / p.u[1] - 1.0) < TGP_SYM_BOUND);
      assert_true(fabs(err) < TGP_EST_BOUND);
    }
  susp_res_twin_destroy(&twin);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_env_case),
      cmocka_unit_test(test_table),
  };
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
