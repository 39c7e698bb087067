// The only source that includes CGAL: its headers cost most of a minute to compile, so no other file
// of the library pays for them.
#include "meshmorph/measure/self_intersections.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <iterator>
#include <utility>
#include <vector>

#include "meshmorph/error.h"

namespace meshmorph {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using FaceIndex = Mesh::Face_index;

// A halfedge mesh on the same vertices and faces; add_face refuses what is not an oriented manifold.
Mesh to_surface_mesh(const VerticesRef& V, const FacesRef& F) {
  MESHMORPH_REQUIRE(F.rows() == 0 || (F.minCoeff() >= 0 && F.maxCoeff() < V.rows()), InvalidMeshError,
                    "cannot count self-intersections: a face refers to a vertex the mesh does not have (", V.rows(),
                    " vertices)");
  Mesh mesh;
  mesh.reserve(static_cast<Mesh::size_type>(V.rows()), static_cast<Mesh::size_type>(3 * F.rows()),
               static_cast<Mesh::size_type>(F.rows()));
  std::vector<Mesh::Vertex_index> vertex;
  vertex.reserve(static_cast<std::size_t>(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v) vertex.push_back(mesh.add_vertex({V(v, 0), V(v, 1), V(v, 2)}));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    // CGAL only asserts against a repeated corner (and not in Release), so check it here.
    MESHMORPH_REQUIRE(F(f, 0) != F(f, 1) && F(f, 1) != F(f, 2) && F(f, 2) != F(f, 0), InvalidMeshError,
                      "cannot count self-intersections: face ", f, " repeats a vertex");
    const FaceIndex added = mesh.add_face(vertex[F(f, 0)], vertex[F(f, 1)], vertex[F(f, 2)]);
    MESHMORPH_REQUIRE(added != Mesh::null_face(), InvalidMeshError, "cannot count self-intersections: face ", f, " (",
                      F(f, 0), ", ", F(f, 1), ", ", F(f, 2),
                      ") breaks the oriented manifold the count needs (an edge with three faces, two faces "
                      "walking an edge the same way, or a vertex where two fans meet)");
  }
  return mesh;
}

}  // namespace

std::vector<std::pair<int, int>> self_intersecting_pairs(const VerticesRef& V, const FacesRef& F) {
  const Mesh mesh = to_surface_mesh(V, F);
  std::vector<std::pair<FaceIndex, FaceIndex>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(mesh, std::back_inserter(pairs));
  // A degenerate face comes back paired with itself; it is not a pair of faces.
  std::vector<std::pair<int, int>> out;
  for (const auto& [f, g] : pairs)
    if (f != g) out.emplace_back(std::min<int>(f.idx(), g.idx()), std::max<int>(f.idx(), g.idx()));
  return out;
}

std::size_t count_self_intersections(const VerticesRef& V, const FacesRef& F) { return self_intersecting_pairs(V, F).size(); }

}  // namespace meshmorph
