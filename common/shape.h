/* Shapes of rigid particles: an interface (signed distance, surface sampling with normals and
 * area weights, volume) implemented by spheres, ellipsoids, superellipsoids, capsules, tori, a user
 * surface point set (normals and weights given), a user signed distance function and a closed
 * triangle mesh read from a file. Coordinates are in the body frame (centre at the origin); callers
 * rotate and shift. Ownership: a shape made by susp_shape_mesh owns memory; every caller must end a
 * shape's life with susp_shape_release (a no-op for the other shapes, so calling it always is
 * correct). */
#ifndef SUSP_SHAPE_H
#define SUSP_SHAPE_H

#include "context.h"

typedef struct susp_shape susp_shape;

typedef struct susp_shape_ops {
  const char *name;
  /* Signed distance to the surface: < 0 inside, > 0 outside (exact for a sphere). */
  double (*signed_distance)(const susp_shape *s, const double x[3]);
  /* n surface points [n][3], outward unit normals [n][3] and area weights [n] (summing to
   * the area up to the quadrature error of the sampling). */
  int (*sample_surface)(const susp_shape *s, int n, double *points, double *normals,
                        double *weights);
  double (*volume)(const susp_shape *s);
  double (*area)(const susp_shape *s);
  double (*bounding_radius)(const susp_shape *s);
} susp_shape_ops;

/* A user signed distance function (< 0 inside), body frame. */
typedef double (*susp_sdf_fn)(const double x[3], void *user);

struct susp_shape {
  const susp_shape_ops *ops;
  susp_ctx *ctx;
  double param[4]; /* sphere: radius; ellipsoid: semi-axes a, b, c; superellipsoid: a, b, c, p;
                    * capsule: r, l; torus: R, r;
                    * point set / sdf: bounding radius in param[3] */
  /* point set (borrowed, caller keeps them alive): npts points [npts][3], outward unit
   * normals [npts][3], area weights [npts] */
  int npts;
  const double *pts, *nrm, *wts;
  susp_sdf_fn sdf;        /* user signed distance function */
  void *user;             /* its data (borrowed) */
  struct susp_mesh *mesh; /* triangle mesh (common/mesh.h): owned, freed by susp_shape_release */
};

/* A sphere of radius a. */
int susp_shape_sphere(susp_ctx *ctx, double a, susp_shape *shape);
/* An ellipsoid (x/a)^2 + (y/b)^2 + (z/c)^2 = 1. Signed distance exact outside (closest point
 * by bisection on the Lagrange multiplier, Eberly's method), inside the estimate
 * (|x/a| - 1) min(a, b, c) (correct sign, exact on the axes of a sphere). Surface: the sphere's
 * Fibonacci points mapped by diag(a, b, c), each weight the exact area element of the map,
 * (4 pi / n) abc |diag(1/a, 1/b, 1/c) u|. */
int susp_shape_ellipsoid(susp_ctx *ctx, double a, double b, double c, susp_shape *shape);
/* A superellipsoid |x/a|^p + |y/b|^p + |z/c|^p = 1 with 2 <= p <= 1000 (p = 2: the ellipsoid; p to
 * infinity: the box [-a, a] x [-b, b] x [-c, c]). Signed distance: the first-order estimate
 * (g - 1) / |grad g| with g = ||(x/a, y/b, z/c)||_p (exact sign; exact for a sphere; O(d^2) off
 * near the surface). Surface: Fibonacci directions u mapped radially onto the body, weight
 * (4 pi / n) dA/dOmega (exact area element of the map). Volume exact,
 * 8 abc Gamma(1 + 1/p)^3 / Gamma(1 + 3/p); area by Gauss-Legendre on the cube map (docs/shapes.md
 * gives the accuracy); bounding radius exact, ||(a, b, c)||_q with q = 2p / (p - 2). */
int susp_shape_superellipsoid(susp_ctx *ctx, double a, double b, double c, double p,
                              susp_shape *shape);
/* A capsule (rod, spherocylinder): the segment from (0, 0, -l/2) to (0, 0, l/2) swept by a ball
 * of radius r (l = 0: a sphere). Signed distance exact; surface: rings of points along the
 * meridian with exact band-area weights (common/shape.c, revolution_sample). */
int susp_shape_capsule(susp_ctx *ctx, double r, double l, susp_shape *shape);
/* A ring torus about the z axis: centre-line radius R, tube radius r < R. Signed distance exact;
 * surface: rings along the tube's circle, as the capsule's. */
int susp_shape_torus(susp_ctx *ctx, double R, double r, susp_shape *shape);
/* A waisted capsule about the z axis (a closed vessel with a constriction): hemispherical caps of
 * radius R centred at z = +-l/2 joined by the surface of revolution rho(z) = R - (R - w)
 * (1 + cos(2 pi z / l)) / 2 (radius w at the waist z = 0, R with zero slope at the caps; w = R:
 * the capsule). Signed distance exact (closest point on the meridian by sampling and Newton);
 * surface: the capsule's rings along the meridian, band weights by Gauss-Legendre quadrature;
 * volume exact, area by the same quadrature. 0 < w <= R, l > 0. */
int susp_shape_waisted_capsule(susp_ctx *ctx, double R, double l, double w, susp_shape *shape);
/* A body given by its surface point set (arrays borrowed): sample_surface returns exactly these
 * n points (any other n is an input error); signed distance: |x - q| to the nearest point q,
 * negative when (x - q) . n_q < 0 (accurate to the point spacing near the surface); volume by
 * the divergence theorem (1/3) sum w (q . n). */
int susp_shape_point_set(susp_ctx *ctx, int n, const double *points, const double *normals,
                         const double *weights, susp_shape *shape);
/* A body given by a signed distance function with the given bounding radius. It has no surface
 * sampling of its own (sample_surface is an input error naming it: pair it with a point set);
 * volume and area are not known (NAN). It serves to carve domains and to remove fluid points. */
int susp_shape_sdf(susp_ctx *ctx, susp_sdf_fn fn, void *user, double bounding_radius,
                   susp_shape *shape);

/* A closed triangle mesh read from an STL, OBJ or PLY file (assimp; common/mesh.h), its
 * coordinates multiplied by scale and shifted so that the volume centroid of the polyhedron is
 * the origin (the body frame's centre). An unreadable, open, inconsistently oriented or
 * non-manifold mesh is an input error naming the file and the fault; so is a build without mesh
 * support (CMake SUSP_WITH_MESH). Signed distance: exact distance to the closest point of the
 * triangles (CGAL AABB tree), sign from CGAL's ray-parity inside test. Volume and area: those of
 * the polyhedron, exact (divergence theorem). Surface, n >= number of triangles: each triangle
 * gets points in proportion to its area (at least one), placed at the centroids of equal-area
 * groups of its uniform k x k subdivision, weight = group area; the weights sum to the area and
 * int n dA = 0, int x n^T dA = V I hold to round-off for the polyhedron (x n^T is linear on each
 * flat triangle); against the smooth body the error is the mesh's, O(h^2) in the edge length h.
 * 4 <= n < number of triangles (a fine mesh for a coarse GMLS surface): the triangles are
 * clustered into n groups (farthest-point seeds + Lloyd sweeps on the centroids), one point per
 * group: its centroid moved onto the surface along its mean normal, that normal, weight = the
 * group's area (sum exact, moments second order in the group size). Release with
 * susp_shape_release. */
int susp_shape_mesh(susp_ctx *ctx, const char *path, double scale, susp_shape *shape);
/* End a shape's life: frees what a mesh shape owns (no-op for the other shapes and for NULL).
 * Valid on any shape a constructor filled, and on one that susp_shape_mesh failed to fill (it
 * zeroes the shape first). The shape must not be used afterwards. A mesh shape's struct owns
 * its mesh: lend it by pointer (as gmls_body does); releasing two by-value copies frees twice. */
void susp_shape_release(susp_shape *shape);

double susp_shape_signed_distance(const susp_shape *s, const double x[3]);
int susp_shape_sample_surface(const susp_shape *s, int n, double *points, double *normals,
                              double *weights);
double susp_shape_volume(const susp_shape *s);
double susp_shape_area(const susp_shape *s);
double susp_shape_bounding_radius(const susp_shape *s);

#endif
