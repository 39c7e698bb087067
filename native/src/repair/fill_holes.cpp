// Hole filling by CGAL's Polygon Mesh Processing (Liepa's method: a minimal-area triangulation of the
// hole, refined to the density around it and faired so that the patch continues the surface). The
// only source of this folder that includes CGAL; it is compiled in the meshmorph_cgal object library.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <iterator>
#include <vector>

#include "work_mesh.h"

namespace meshmorph::repair {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

struct Hole {
  Mesh::Halfedge_index start;
  double length = 0;
};

}  // namespace

void fill_holes(WorkMesh& work, HoleFilling which, bool fair, RepairReport& report) {
  Mesh mesh;
  for (const Eigen::Vector3d& p : work.V) mesh.add_vertex({p.x(), p.y(), p.z()});
  for (const Face& t : work.F) {
    if (mesh.add_face(Mesh::Vertex_index(t[0]), Mesh::Vertex_index(t[1]), Mesh::Vertex_index(t[2])) ==
        Mesh::null_face()) {
      report.fill_skipped = "the mesh is not an oriented manifold (an edge with three faces or two faces "
                            "walking it the same way), which hole filling needs";
      return;
    }
  }
  std::vector<Hole> holes;
  std::vector<char> seen(mesh.number_of_halfedges(), 0);
  for (Mesh::Halfedge_index h : mesh.halfedges()) {
    if (!mesh.is_border(h) || seen[h.idx()]) continue;
    Hole hole{h, 0};
    for (Mesh::Halfedge_index g = h; !seen[g.idx()]; g = mesh.next(g)) {
      seen[g.idx()] = 1;
      hole.length += std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(g)), mesh.point(mesh.target(g))));
    }
    holes.push_back(hole);
  }
  report.holes = holes.size();
  if (holes.empty() || which == HoleFilling::kNone) return;
  if (which == HoleFilling::kAllButLargest) {
    // The longest loop stays: it becomes the disk's rim. On a tie, the first found.
    const auto rim = std::max_element(holes.begin(), holes.end(),
                                      [](const Hole& a, const Hole& b) { return a.length < b.length; });
    holes.erase(rim);
  }
  const std::size_t faces_before = mesh.number_of_faces(), vertices_before = mesh.number_of_vertices();
  for (const Hole& hole : holes) {
    std::vector<Mesh::Face_index> patch;
    std::vector<Mesh::Vertex_index> added;
    if (fair) {
      const bool faired =
          std::get<0>(PMP::triangulate_refine_and_fair_hole(mesh, hole.start, std::back_inserter(patch),
                                                            std::back_inserter(added)));
      if (!faired) ++report.unfaired_holes;
    } else {
      PMP::triangulate_hole(mesh, hole.start, std::back_inserter(patch));
    }
    if (!patch.empty()) ++report.holes_filled;
  }
  // Surface_mesh appends: the input's faces and vertices keep their numbers, the patches come after.
  for (std::size_t v = vertices_before; v < mesh.number_of_vertices(); ++v) {
    const auto& p = mesh.point(Mesh::Vertex_index(static_cast<Mesh::size_type>(v)));
    work.add_vertex({p.x(), p.y(), p.z()}, -1);
  }
  for (std::size_t f = faces_before; f < mesh.number_of_faces(); ++f) {
    Face t{};
    int k = 0;
    for (Mesh::Vertex_index v : mesh.vertices_around_face(mesh.halfedge(Mesh::Face_index(static_cast<Mesh::size_type>(f)))))
      if (k < 3) t[k++] = static_cast<int>(v.idx());
    work.F.push_back(t);
    work.filled.push_back(1);
  }
  report.fill_vertices = mesh.number_of_vertices() - vertices_before;
  report.fill_faces = mesh.number_of_faces() - faces_before;
}

}  // namespace meshmorph::repair
