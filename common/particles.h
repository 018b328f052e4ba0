/* Particles: structure of arrays, replicated on every MPI rank.
 * Units: lengths in units of the reference radius a, see docs/conventions.md. */
#ifndef SUSP_PARTICLES_H
#define SUSP_PARTICLES_H

#include "context.h"

typedef struct susp_particles {
  int n;
  double *pos;        /* [n][3] centre positions, row-major, owned */
  double *quat;       /* [n][4] orientation quaternion (w, x, y, z), unit norm, owned */
  double *radius;     /* [n] radius a_i, owned */
  double *rho;        /* [n] roughness radius rho_i >= a_i (contact cut-off), owned */
  int *species;       /* [n] species index (0 = large/default), owned */
  double *force_ext;  /* [n][3] external force on the particle, owned */
  double *torque_ext; /* [n][3] external torque on the particle, owned */
} susp_particles;

/* Allocate n particles: positions zero, identity orientation, radius 1, rho 1, no loads. */
int susp_particles_create(susp_ctx *ctx, int n, susp_particles **p);
void susp_particles_destroy(susp_particles **p);
/* Deep copy of src into a new set. */
int susp_particles_copy(susp_ctx *ctx, const susp_particles *src, susp_particles **dst);

/* Read particles from a CSV file with a header line naming columns. Required: x,y,z,radius.
 * Optional: rho (default radius * default_rho_ratio), species (a whole number >= 0),
 * qw,qx,qy,qz (all four), fx,fy,fz, tx,ty,tz. Lines may be of any length; blank lines and
 * lines starting with '#' are skipped. Errors (SUSP_ERR_INPUT) name the file, line and column.
 * line_of (may be NULL): [n] file line of each particle, owned by the caller (susp_free). */
int susp_particles_read_csv(susp_ctx *ctx, const char *path, double default_rho_ratio,
                            susp_particles **p, int **line_of);
/* The same from an open, seekable stream (read twice); `name` is used in messages. */
int susp_particles_read_csv_stream(susp_ctx *ctx, FILE *f, const char *name,
                                   double default_rho_ratio, susp_particles **p, int **line_of);

/* Read particles from a run.h5 written by `susp run` (docs/output.md): radius, rho, species
 * from /particles and positions/orientations of output frame `frame` (-1: the last). */
int susp_particles_read_h5(susp_ctx *ctx, const char *path, int frame, susp_particles **p);

/* Total particle volume sum 4/3 pi a_i^3. */
double susp_particles_volume(const susp_particles *p);

/* Largest radius, and largest rho. */
double susp_particles_max_radius(const susp_particles *p);
double susp_particles_max_rho(const susp_particles *p);
/* Smallest radius; `fallback` when p is NULL or holds no particles (grids sized by the
 * smallest radius then use the fallback as their length unit). */
double susp_particles_min_radius(const susp_particles *p, double fallback);

#endif
