/* Containers of the GMLS Stokes cloud given by a shape (gmls_box.container) from the case keys:
 * gmls.container = mesh (the inside of a closed triangle mesh) and gmls.container = constriction
 * (a closed vessel with a waist, susp_shape_waisted_capsule). Both are centred in the domain box
 * and replace its faces; no direction is periodic. The cloud itself is built by
 * gmls/stokes_cloud.c from the container's signed distance (which points are fluid) and its
 * surface sampling (the wall points); docs/gmls_domains.md. */
#include "stokes_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* key's file name, relative to the folder of the case file that set the key (absolute kept). */
static int case_relative_path(const susp_options *opts, const char *key, char *out, int len) {
  const char *path = susp_options_get_string(opts, key);
  const char *file = susp_options_source_file(opts, key);
  const char *slash = file ? strrchr(file, '/') : NULL;
  const int n = path[0] != '/' && slash
                    ? snprintf(out, (size_t)len, "%.*s/%s", (int)(slash - file), file, path)
                    : snprintf(out, (size_t)len, "%s", path);
  if (n >= len)
    return susp_options_error(opts, key, "%s: the path is too long (%d characters)", key, n);
  return SUSP_OK;
}

/* The error of ctx re-raised as an input error naming key (file and line of the case). */
static int blame_key(susp_ctx *ctx, const susp_options *opts, const char *key) {
  char msg[700];
  snprintf(msg, sizeof msg, "%s", susp_error_message(ctx));
  susp_error_clear(ctx);
  return susp_options_error(opts, key, "gmls.container = %s: %s",
                            susp_options_get_choice_word(opts, "gmls.container"), msg);
}

static int mesh_container(susp_ctx *ctx, const susp_options *opts, susp_shape *container) {
  const char *key = "gmls.container_mesh";
  if (!susp_options_get_string(opts, key)[0])
    return susp_options_error(opts, "gmls.container",
                              "gmls.container = mesh needs gmls.container_mesh (a closed STL, OBJ "
                              "or PLY file)");
  char path[1100];
  SUSP_CALL(ctx, case_relative_path(opts, key, path, (int)sizeof path));
  /* unreadable, open, inconsistently oriented or non-manifold: an input error naming the file */
  if (susp_shape_mesh(ctx, path, susp_options_get_real(opts, "gmls.container_mesh_scale"),
                      container)) {
    char msg[700];
    snprintf(msg, sizeof msg, "%s", susp_error_message(ctx));
    susp_error_clear(ctx);
    susp_shape_release(container);
    return susp_options_error(opts, key, "gmls.container_mesh = %s: %s",
                              susp_options_get_string(opts, key), msg);
  }
  return SUSP_OK;
}

int gmls_container_radius(const susp_options *opts, double half, const char *what, double *R) {
  *R = susp_options_get_real(opts, "gmls.container_radius");
  if (*R == 0.0) *R = half;
  if (*R > half * (1.0 + 1e-12))
    return susp_options_error(opts, "gmls.container_radius",
                              "gmls.container_radius = %g: the %s does not fit the domain's "
                              "cross-section (at most half its shorter side across, %g)",
                              *R, what, half);
  return SUSP_OK;
}

/* The vessel along z: radius R (0: half the shorter side across), cap centres l apart (0: the
 * domain's z length - 2 R), waist radius w = fraction x R. */
static int constriction_container(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                                  susp_shape *container) {
  const double *L = scene->domain.length;
  double R;
  const int rc_radius = gmls_container_radius(opts, 0.5 * fmin(L[0], L[1]), "vessel", &R);
  if (rc_radius) return rc_radius; /* the key is named */
  double l = susp_options_get_real(opts, "gmls.constriction_length");
  if (l == 0.0) l = L[2] - 2.0 * R;
  if (!(l > 0.0) || l + 2.0 * R > L[2] * (1.0 + 1e-12))
    return susp_options_error(opts, "gmls.constriction_length",
                              "gmls.constriction_length = %g: the vessel (length l + 2 R = %g) "
                              "must fit the domain's z length %g with l > 0",
                              l, l + 2.0 * R, L[2]);
  const double w = susp_options_get_real(opts, "gmls.constriction_waist") * R;
  if (susp_shape_waisted_capsule(ctx, R, l, w, container))
    return blame_key(ctx, opts, "gmls.constriction_waist");
  return SUSP_OK;
}

int gmls_container_from_options(susp_ctx *ctx, const susp_scene *scene, const susp_options *opts,
                                double h, gmls_box *box, susp_shape *container) {
  memset(container, 0, sizeof(*container));
  const int mesh = susp_options_choice_is(opts, "gmls.container", "mesh");
  for (int f = 0; f < 6; f++)
    if (box->wall[f])
      return susp_options_error(opts, "gmls.walls",
                                "gmls.container = %s replaces the box's walls: leave gmls.walls = "
                                "domain with a periodic-kind domain",
                                susp_options_get_choice_word(opts, "gmls.container"));
  if (scene->flow.kind != SUSP_FLOW_NONE) /* a moving closed wall is not validated here */
    return susp_options_error(opts, "flow.kind",
                              "gmls.container = %s has its wall at rest: flow.kind = none (drive "
                              "the bodies by forces)",
                              susp_options_get_choice_word(opts, "gmls.container"));
  if (mesh)
    SUSP_CALL(ctx, mesh_container(ctx, opts, container));
  else
    SUSP_CALL(ctx, constriction_container(ctx, scene, opts, container));
  box->container = container;
  box->container_surface = NULL;
  box->pipe = NULL;
  for (int k = 0; k < 3; k++) {
    box->lo[k] = 0.0;
    box->hi[k] = scene->domain.length[k];
    box->container_centre[k] = 0.5 * scene->domain.length[k];
  }
  /* the wall points of the cloud's spacing inside the domain box, before any work */
  if (gmls_container_check(ctx, box, h)) {
    const int rc =
        blame_key(ctx, opts, mesh ? "gmls.container_mesh_scale" : "gmls.container_radius");
    susp_shape_release(container);
    box->container = NULL;
    return rc;
  }
  /* every particle's sphere inside, its centre at least its radius from the wall (a body of
   * another shape is checked again, with its bounding radius, when the cloud is built) */
  const susp_particles *pa = scene->particles;
  for (int i = 0; pa && i < pa->n; i++) {
    double y[3];
    for (int k = 0; k < 3; k++)
      y[k] = pa->pos[3 * i + k] - box->container_centre[k];
    const double depth = -susp_shape_signed_distance(container, y);
    if (!(depth > pa->radius[i])) {
      susp_shape_release(container);
      box->container = NULL;
      return susp_options_error(
          opts, susp_options_is_set(opts, "particles.file") ? "particles.file" : "gmls.container",
          "particle %d (radius %g at (%g, %g, %g)) is not inside the gmls.container = %s: its "
          "centre is %g inside the wall",
          i, pa->radius[i], pa->pos[3 * i], pa->pos[3 * i + 1], pa->pos[3 * i + 2],
          susp_options_get_choice_word(opts, "gmls.container"), depth);
    }
  }
  return SUSP_OK;
}
