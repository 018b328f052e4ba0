/* The mesh bridge (C API in mesh.h): assimp reads the file, CGAL answers the distance and
 * inside queries. Every exception stops here and becomes a susp error (error.h). */
/* the shared layer's headers are C: their declarations get C linkage here */
extern "C" {
#include "error.h"
#include "mesh.h"
}

#include <array>
#include <cmath>
#include <map>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
using Side = CGAL::Side_of_triangle_mesh<Mesh, Kernel>;

/* An input problem of the file (SUSP_ERR_INPUT). */
struct input_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/* a . (b x c) */
double det3(const double *a, const double *b, const double *c) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}
} // namespace

struct susp_mesh {
  std::vector<double> xyz; /* [nvert][3] */
  std::vector<int> tri;    /* [ntri][3] */
  double volume = 0, area = 0, radius = 0, centroid[3] = {0, 0, 0};
  Mesh mesh;
  Tree *tree = nullptr; /* built on `mesh` (which must not move: the struct is heap-held) */
  Side *side = nullptr;
  ~susp_mesh() {
    delete side;
    delete tree;
  }
};

namespace {
/* Read, weld, orient and centre; throws input_error with the reason. */
void load(susp_mesh &m, const char *path, double scale) {
  const aiScene *scene =
      aiImportFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                             aiProcess_PreTransformVertices);
  if (!scene) throw input_error(std::string("cannot read it: ") + aiGetErrorString());
  /* Weld by exact position across the file's meshes (assimp joins vertices within a mesh only
   * when all their attributes agree, e.g. not the per-face normals of an STL file). */
  std::map<std::array<double, 3>, int> index;
  try {
    for (unsigned im = 0; im < scene->mNumMeshes; im++) {
      const aiMesh *am = scene->mMeshes[im];
      std::vector<int> local(am->mNumVertices);
      for (unsigned v = 0; v < am->mNumVertices; v++) {
        const std::array<double, 3> p = {scale * am->mVertices[v].x, scale * am->mVertices[v].y,
                                         scale * am->mVertices[v].z};
        if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
          throw input_error("a vertex coordinate is not finite");
        auto it = index.emplace(p, (int)index.size()).first;
        local[v] = it->second;
      }
      for (unsigned f = 0; f < am->mNumFaces; f++) {
        const aiFace &face = am->mFaces[f];
        if (face.mNumIndices != 3) continue; /* points and lines of the file: not surface */
        const int t[3] = {local[face.mIndices[0]], local[face.mIndices[1]],
                          local[face.mIndices[2]]};
        if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
          throw input_error("triangle " + std::to_string(m.tri.size() / 3) +
                            " is degenerate (two equal vertices)");
        m.tri.insert(m.tri.end(), t, t + 3);
      }
    }
  } catch (...) {
    aiReleaseImport(scene);
    throw;
  }
  aiReleaseImport(scene);
  if (m.tri.empty()) throw input_error("it holds no triangles");
  m.xyz.resize(3 * index.size());
  for (const auto &kv : index)
    for (int d = 0; d < 3; d++)
      m.xyz[3 * kv.second + d] = kv.first[d];

  /* Volume and centroid by the divergence theorem: the tetrahedra (0, a, b, c) have signed
   * volumes det(a, b, c)/6 and centroids (a + b + c)/4. */
  const size_t ntri = m.tri.size() / 3;
  double vol = 0, mom[3] = {0, 0, 0};
  for (size_t t = 0; t < ntri; t++) {
    const double *a = &m.xyz[3 * m.tri[3 * t]], *b = &m.xyz[3 * m.tri[3 * t + 1]],
                 *c = &m.xyz[3 * m.tri[3 * t + 2]];
    const double v = det3(a, b, c) / 6.0;
    vol += v;
    for (int d = 0; d < 3; d++)
      mom[d] += v * (a[d] + b[d] + c[d]) / 4.0;
  }
  if (vol < 0) { /* consistently inward throughout: turn every triangle round */
    for (size_t t = 0; t < ntri; t++)
      std::swap(m.tri[3 * t + 1], m.tri[3 * t + 2]);
    vol = -vol;
    for (double &c : mom)
      c = -c;
  }
  const size_t nvert = m.xyz.size() / 3;

  /* Topology through CGAL's halfedge structure: add_face refuses a face that would make an edge
   * shared by more than two triangles, a non-manifold vertex, or an edge used twice in the same
   * direction (inconsistent orientation); a closed mesh has no border halfedge. */
  for (size_t v = 0; v < nvert; v++)
    m.mesh.add_vertex(Point(m.xyz[3 * v], m.xyz[3 * v + 1], m.xyz[3 * v + 2]));
  for (size_t t = 0; t < ntri; t++) {
    const Mesh::Face_index f =
        m.mesh.add_face(Mesh::Vertex_index(m.tri[3 * t]), Mesh::Vertex_index(m.tri[3 * t + 1]),
                        Mesh::Vertex_index(m.tri[3 * t + 2]));
    if (f == Mesh::null_face())
      throw input_error("triangle " + std::to_string(t) +
                        " is oriented inconsistently with a neighbour, or makes an edge shared "
                        "by more than two triangles or a non-manifold vertex");
  }
  size_t border = 0;
  for (auto h : m.mesh.halfedges())
    if (m.mesh.is_border(h)) border++;
  if (border)
    throw input_error("the mesh is not closed: " + std::to_string(border) +
                      " edges belong to one triangle only");
  if (!(vol > 0.0) || !std::isfinite(vol)) throw input_error("its triangles enclose no volume");

  /* centre at the volume centroid: the body frame's origin */
  for (int d = 0; d < 3; d++)
    m.centroid[d] = mom[d] / vol;
  for (size_t v = 0; v < nvert; v++) {
    double r2 = 0;
    for (int d = 0; d < 3; d++) {
      m.xyz[3 * v + d] -= m.centroid[d];
      r2 += m.xyz[3 * v + d] * m.xyz[3 * v + d];
    }
    m.radius = std::fmax(m.radius, std::sqrt(r2));
  }
  m.volume = vol;
  for (size_t t = 0; t < ntri; t++) {
    const double *a = &m.xyz[3 * m.tri[3 * t]], *b = &m.xyz[3 * m.tri[3 * t + 1]],
                 *c = &m.xyz[3 * m.tri[3 * t + 2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
                 w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                         u[0] * w[1] - u[1] * w[0]};
    m.area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  }

  for (size_t v = 0; v < nvert; v++) /* the checked mesh moved to the centred frame */
    m.mesh.point(Mesh::Vertex_index((Mesh::size_type)v)) =
        Point(m.xyz[3 * v], m.xyz[3 * v + 1], m.xyz[3 * v + 2]);
  m.tree = new Tree(faces(m.mesh).first, faces(m.mesh).second, m.mesh);
  m.tree->build();
  m.tree->accelerate_distance_queries(); /* now: later queries do not modify the tree */
  m.side = new Side(*m.tree);
}
} // namespace

extern "C" int susp_mesh_read(susp_ctx *ctx, const char *path, double scale, susp_mesh **out) {
  *out = nullptr;
  if (!path)
    return susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                            "mesh: no file name given");
  if (!(scale > 0.0) || !std::isfinite(scale))
    return susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                            "mesh %s: scale %g must be positive", path, scale);
  susp_mesh *m = nullptr;
  try {
    m = new susp_mesh();
    load(*m, path, scale);
    *out = m;
    return SUSP_OK;
  } catch (const input_error &e) {
    delete m;
    return susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__, "mesh %s: %s", path,
                            e.what());
  } catch (const std::bad_alloc &) {
    delete m;
    return susp_error_raise(ctx, SUSP_ERR_MEMORY, __FILE__, __LINE__, __func__,
                            "mesh %s: out of memory", path);
  } catch (const std::exception &e) {
    delete m;
    return susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                            "mesh %s: CGAL/assimp: %s", path, e.what());
  } catch (...) {
    delete m;
    return susp_error_raise(ctx, SUSP_ERR_INTERNAL, __FILE__, __LINE__, __func__,
                            "mesh %s: unknown exception", path);
  }
}

extern "C" void susp_mesh_destroy(susp_mesh *mesh) {
  delete mesh;
}

extern "C" int susp_mesh_nvert(const susp_mesh *m) {
  return (int)(m->xyz.size() / 3);
}
extern "C" int susp_mesh_ntri(const susp_mesh *m) {
  return (int)(m->tri.size() / 3);
}
extern "C" const double *susp_mesh_vertices(const susp_mesh *m) {
  return m->xyz.data();
}
extern "C" const int *susp_mesh_triangles(const susp_mesh *m) {
  return m->tri.data();
}

/* |x - closest point| from the AABB tree; the sign from the ray-parity test (exact predicates,
 * so a point is inside, outside or on the boundary without round-off ambiguity). Queries do not
 * throw on a built tree; a failure would be a bug, reported as NAN. */
extern "C" double susp_mesh_signed_distance(const susp_mesh *m, const double x[3]) {
  try {
    const Point p(x[0], x[1], x[2]);
    const double d = std::sqrt(CGAL::to_double(m->tree->squared_distance(p)));
    const CGAL::Bounded_side s = (*m->side)(p);
    return s == CGAL::ON_BOUNDED_SIDE ? -d : s == CGAL::ON_BOUNDARY ? 0.0 : d;
  } catch (...) {
    return NAN;
  }
}
extern "C" double susp_mesh_volume(const susp_mesh *m) {
  return m->volume;
}
extern "C" double susp_mesh_area(const susp_mesh *m) {
  return m->area;
}
extern "C" double susp_mesh_bounding_radius(const susp_mesh *m) {
  return m->radius;
}
extern "C" void susp_mesh_centroid(const susp_mesh *m, double c[3]) {
  for (int d = 0; d < 3; d++)
    c[d] = m->centroid[d];
}
