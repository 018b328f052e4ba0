/* particles.source = generate: a random packing (common/packing.h, seed §4.2, §5.1.1). */
#include <string.h>

#include "packing.h"
#include "scene.h"

/* particles.region by name (domain|slab|cylinder|sphere). */
static susp_packing_region region_of(const susp_options *o) {
  if (susp_options_choice_is(o, "particles.region", "slab")) return SUSP_PACKING_PLUG;
  if (susp_options_choice_is(o, "particles.region", "cylinder")) return SUSP_PACKING_CYLINDER;
  if (susp_options_choice_is(o, "particles.region", "sphere")) return SUSP_PACKING_SPHERE;
  return SUSP_PACKING_WHOLE;
}

/* Defined in scene.c: an input error about `key` citing the line of `cause` when key is unset. */
int susp_scene_error(const susp_options *o, const char *key, const char *cause, const char *fmt,
                     ...) __attribute__((format(printf, 4, 5)));

int susp_scene_generate_particles(susp_ctx *ctx, const susp_options *o, susp_scene *s) {
  susp_packing_params par = susp_packing_params_default();
  par.region = region_of(o);
  const double *c = NULL, *slab = NULL;
  susp_options_get_reals(o, "particles.region_center", &c);
  susp_options_get_reals(o, "particles.slab", &slab);
  memcpy(par.center, c, sizeof par.center);
  par.z0 = slab[0];
  par.z1 = slab[1];
  par.radius = susp_options_get_real(o, "particles.region_radius");
  par.phi = susp_options_get_real(o, "particles.volume_fraction");
  par.a_large = susp_options_get_real(o, "particles.radius");
  par.lambda = susp_options_get_real(o, "particles.size_ratio");
  par.small_fraction = susp_options_get_real(o, "particles.small_fraction");
  par.small_by_volume = susp_options_get_bool(o, "particles.small_by_volume");
  par.rho_ratio = susp_options_get_real(o, "particles.rho_ratio");
  par.seed_radius_factor = susp_options_get_real(o, "particles.seed_radius_ratio");
  par.min_gap = susp_options_get_real(o, "particles.min_gap");
  par.cloud_compact = susp_options_get_bool(o, "particles.cloud_compact");
  par.seed = s->seed;
  if (par.phi <= 0.0)
    return susp_scene_error(o, "particles.volume_fraction", "particles.source",
                            "generate needs a volume fraction > 0");
  if ((par.region == SUSP_PACKING_CYLINDER || par.region == SUSP_PACKING_SPHERE) &&
      par.radius <= 0.0)
    return susp_scene_error(o, "particles.region_radius", "particles.region",
                            "a cloud region needs particles.region_radius > 0");
  if (par.region == SUSP_PACKING_PLUG && !(slab[1] > slab[0]))
    return susp_scene_error(o, "particles.slab", "particles.region",
                            "a slab region needs particles.slab = z0, z1 with z0 < z1");
  susp_packing_stats st;
  susp_timer_start(ctx, "packing");
  int rc = susp_packing_generate(ctx, &s->domain, &par, &s->particles, &st);
  susp_timer_stop(ctx, "packing");
  if (rc == SUSP_ERR_NOT_CONVERGED) /* found before any work: the request is too dense */
    return susp_options_error(o, "particles.volume_fraction",
                              "the packing generator could not reach %g: %s", par.phi,
                              susp_error_message(ctx));
  SUSP_CALL(ctx, rc);
  s->generated_phi = st.phi; /* the generator logs its own statistics */
  return SUSP_OK;
}
