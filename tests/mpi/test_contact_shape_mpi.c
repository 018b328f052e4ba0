/* Shaped contact split over ranks (common/contact.h, issue 13), run on 1 and 2 ranks. Reference:
 * the same computation on MPI_COMM_SELF (the whole serial computation on every rank), which must
 * agree bit for bit with the rank-split one (each pair is evaluated in the order (min, max) of its
 * indices on whichever rank owns a row, and rows are gathered); and Newton's third law for the
 * pair forces (a periodic box: their sum vanishes to round-off). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "susp_test.h"

#include "contact.h"

enum { NX = 4, NY = 3, NZ = 3, N = NX * NY * NZ };

/* 2.65 x 2.2 x 2.0 lattice of ellipsoids (semi-axes 1.3, 1, 0.8, long axis along x) turned by
 * up to +-0.05 rad about z: the bounding spheres (1.3) of x neighbours are clear by 0.05, so the
 * bodies cannot overlap, and their tips are within the contact range off the line of centres
 * (torques). Periodic box 10.6 x 6.6 x 6. */
static void lattice(susp_particles *p) {
  uint64_t s = 77;
  int t = 0;
  for (int x = 0; x < NX; x++)
    for (int y = 0; y < NY; y++)
      for (int z = 0; z < NZ; z++, t++) {
        s = s * 6364136223846793005ull + 1442695040888963407ull; /* Knuth's MMIX LCG */
        const double u = (double)(s >> 11) * 0x1.0p-53, th = 0.1 * (u - 0.5);
        p->pos[3 * t] = 1.325 + 2.65 * x;
        p->pos[3 * t + 1] = 1.1 + 2.2 * y;
        p->pos[3 * t + 2] = 1.0 + 2.0 * z;
        p->quat[4 * t] = cos(0.5 * th);
        p->quat[4 * t + 1] = p->quat[4 * t + 2] = 0.0;
        p->quat[4 * t + 3] = sin(0.5 * th);
        p->radius[t] = 1.0;
        p->rho[t] = 1.05;
      }
}

static void compute(susp_ctx *ctx, const susp_shape *sh, const susp_particles *p, double *F,
                    double *T, susp_contact_stats *st) {
  susp_domain dom;
  const double len[3] = {2.65 * NX, 2.2 * NY, 2.0 * NZ};
  assert_int_equal(susp_domain_init(ctx, SUSP_DOMAIN_PERIODIC, len, &dom), 0);
  susp_contact_params par;
  assert_int_equal(susp_contact_params_default(ctx, &par), 0);
  susp_contact *c = NULL;
  assert_int_equal(susp_contact_create(ctx, &dom, &par, &c), 0);
  susp_contact_geometry geo = {.nshapes = N, .shapes = sh};
  assert_int_equal(susp_contact_set_geometry(c, &geo), 0);
  assert_int_equal(susp_contact_compute_torque(c, p, F, T, st), 0);
  susp_contact_destroy(&c);
}

static void test_split_equals_serial(void **state) {
  (void)state;
  susp_ctx *world = susp_test_ctx(), *self = NULL;
  assert_int_equal(susp_ctx_create(MPI_COMM_SELF, &self), 0);
  susp_shape sh[N];
  for (int i = 0; i < N; i++)
    assert_int_equal(susp_shape_ellipsoid(world, 1.3, 1.0, 0.8, &sh[i]), 0);
  susp_particles *p = NULL;
  assert_int_equal(susp_particles_create(world, N, &p), 0);
  lattice(p);
  double Fw[3 * N], Tw[3 * N], Fs[3 * N], Ts[3 * N];
  susp_contact_stats sw, ss;
  compute(world, sh, p, Fw, Tw, &sw);
  compute(self, sh, p, Fs, Ts, &ss);
  assert_memory_equal(Fw, Fs, sizeof Fw);
  assert_memory_equal(Tw, Ts, sizeof Tw);
  assert_memory_equal(sw.stress, ss.stress, sizeof sw.stress);
  assert_int_equal(sw.npairs, ss.npairs);
  assert_true(sw.min_gap == ss.min_gap);
  assert_true(sw.npairs >= N / 2); /* the x neighbours touch */
  double fsum[3] = {0, 0, 0}, fbig = 0.0, tbig = 0.0;
  for (int i = 0; i < N; i++)
    for (int k = 0; k < 3; k++) {
      fsum[k] += Fw[3 * i + k];
      fbig = fmax(fbig, fabs(Fw[3 * i + k]));
      tbig = fmax(tbig, fabs(Tw[3 * i + k]));
    }
  print_message("%ld pairs, max |F| %.4g, max |T| %.4g, min gap %.4g\n", sw.npairs, fbig, tbig,
                sw.min_gap);
  for (int k = 0; k < 3; k++)
    assert_close(fsum[k], 0.0, 1e-12 * fbig * N);
  assert_true(tbig > 1e-3 * fbig); /* off-centre contacts turn the bodies */
  susp_particles_destroy(&p);
  susp_ctx_destroy(&self);
  susp_ctx_destroy(&world);
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_split_equals_serial)};
  return susp_test_run(argc, argv, __FILE__, tests, sizeof(tests) / sizeof(tests[0]));
}
