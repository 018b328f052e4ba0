/* Triangle-mesh bodies: the C side of the mesh bridge (common/mesh_bridge.cpp, the only C++ in
 * the shared layer). A closed, consistently oriented triangle mesh is read from STL, OBJ or PLY
 * by assimp (aiImportFile with aiProcess_Triangulate | aiProcess_JoinIdenticalVertices, then
 * the vertices of all the file's meshes welded by exact position), checked, flipped to outward
 * orientation if it is inward throughout, scaled and translated so that its volume centroid is
 * the origin; distances and inside tests come from CGAL (an AABB tree of the triangles for the
 * closest point, Side_of_triangle_mesh, a ray-parity test with exact predicates, for the sign).
 * Built when SUSP_HAVE_MESH is defined (CMake: assimp and CGAL found, SUSP_WITH_MESH=ON).
 *
 * Errors: every C++ exception is caught at the boundary and becomes a susp error code with the
 * file name and the reason (SUSP_ERR_INPUT: unreadable or malformed file, no triangles, an open
 * mesh, an edge shared by more than two triangles or inconsistent orientation, a degenerate
 * triangle, zero volume; SUSP_ERR_MEMORY: std::bad_alloc).
 *
 * Queries on a built mesh are const and thread-safe (the trees are built in susp_mesh_read). */
#ifndef SUSP_MESH_H
#define SUSP_MESH_H

#include "context.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct susp_mesh susp_mesh;

/* Read `path`, multiply the coordinates by scale > 0, centre at the volume centroid, build the
 * search trees. On success *mesh owns everything; release with susp_mesh_destroy. */
int susp_mesh_read(susp_ctx *ctx, const char *path, double scale, susp_mesh **mesh);
void susp_mesh_destroy(susp_mesh *mesh); /* NULL is fine */

/* Vertices [nvert][3] (centred, scaled) and outward triangles [ntri][3] (counter-clockwise seen
 * from outside), owned by the mesh. */
int susp_mesh_nvert(const susp_mesh *mesh);
int susp_mesh_ntri(const susp_mesh *mesh);
const double *susp_mesh_vertices(const susp_mesh *mesh);
const int *susp_mesh_triangles(const susp_mesh *mesh);

/* Distance to the closest point of the triangles, negative inside, 0 on the surface. */
double susp_mesh_signed_distance(const susp_mesh *mesh, const double x[3]);
/* Volume and area of the polyhedron (divergence theorem, exact to round-off), the largest
 * vertex distance from the centroid, and the centroid of the file's body in the file's frame
 * (times scale), i.e. the shift that was subtracted. */
double susp_mesh_volume(const susp_mesh *mesh);
double susp_mesh_area(const susp_mesh *mesh);
double susp_mesh_bounding_radius(const susp_mesh *mesh);
void susp_mesh_centroid(const susp_mesh *mesh, double c[3]);

#ifdef __cplusplus
}
#endif

#endif
