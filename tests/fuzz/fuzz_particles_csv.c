/* Fuzz target: the CSV particle reader (common/particles.c) and the particle checks of a scene
 * (common/scene.c: inside the domain, not wider than the box, volume fraction, overlaps). Any
 * input must end in SUSP_OK or SUSP_ERR_INPUT with a message; accepted particles must be what
 * the reader promises: positive finite radii, rho, unit quaternions, whole species >= 0, and
 * increasing file lines. */
#include <math.h>
#include <string.h>

#include "fuzz_common.h"
#include "scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  susp_ctx *ctx = fuzz_ctx();
  FILE *f = fuzz_stream(data, size);
  if (!f) return 0;
  susp_particles *p = NULL;
  int *line = NULL;
  int rc = susp_particles_read_csv_stream(ctx, f, "fuzz/particles.csv", 1.005, &p, &line);
  fclose(f);
  FUZZ_ASSERT(rc == SUSP_OK || rc == SUSP_ERR_INPUT);
  if (rc) {
    FUZZ_ASSERT(susp_error_message(ctx)[0] != '\0');
    FUZZ_ASSERT(p == NULL && line == NULL);
    return 0;
  }
  FUZZ_ASSERT(p && p->n > 0 && line);
  FUZZ_ASSERT(memchr(data, 0, size) == NULL); /* a NUL byte would cut its line short */
  for (int i = 0; i < p->n; i++) {
    FUZZ_ASSERT(p->radius[i] > 0.0 && isfinite(p->radius[i]));
    FUZZ_ASSERT(isfinite(p->rho[i]));
    FUZZ_ASSERT(p->species[i] >= 0);
    double q2 = 0.0;
    for (int d = 0; d < 4; d++)
      q2 += p->quat[4 * i + d] * p->quat[4 * i + d];
    FUZZ_ASSERT(fabs(q2 - 1.0) < 1e-12);
    for (int d = 0; d < 3; d++)
      FUZZ_ASSERT(isfinite(p->pos[3 * i + d]) && isfinite(p->force_ext[3 * i + d]) &&
                  isfinite(p->torque_ext[3 * i + d]));
    FUZZ_ASSERT(line[i] >= 2 && (i == 0 || line[i] > line[i - 1]));
  }
  /* the scene's particle checks on them, in a periodic box and in a channel */
  for (int kind = 0; kind < 2; kind++) {
    susp_scene s;
    memset(&s, 0, sizeof s);
    const double L[3] = {20.0, 10.0, 20.0};
    FUZZ_ASSERT(susp_domain_init(ctx, kind ? SUSP_DOMAIN_CHANNEL : SUSP_DOMAIN_PERIODIC, L,
                                 &s.domain) == SUSP_OK);
    s.particles = p;
    s.particle_line = line;
    s.particle_file = "fuzz/particles.csv";
    s.particle_source = 1;
    rc = susp_scene_check_particles(ctx, &s);
    FUZZ_ASSERT(rc == SUSP_OK || rc == SUSP_ERR_INPUT);
    if (rc) FUZZ_ASSERT(strstr(susp_error_message(ctx), "fuzz/particles.csv") != NULL);
    susp_error_clear(ctx);
  }
  susp_particles_destroy(&p);
  susp_free(&line);
  return 0;
}
