// Seam duplicates: an imported asset cut along its UV seams has each seam vertex twice, at exactly the
// same position, each copy on the boundary of its island. Only such boundary pairs are welded.
#include <algorithm>

#include "work_mesh.h"

namespace meshmorph::repair {

void weld_seams(WorkMesh& mesh, RepairReport& report) {
  const std::vector<int> opposite = opposite_sides(mesh);
  std::vector<char> on_boundary(mesh.V.size(), 0);
  for (std::size_t f = 0; f < mesh.F.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (opposite[3 * f + k] == kBoundarySide) on_boundary[mesh.F[f][k]] = on_boundary[mesh.F[f][(k + 1) % 3]] = 1;

  std::vector<int> order;
  for (int v = 0; v < static_cast<int>(mesh.V.size()); ++v)
    if (on_boundary[v]) order.push_back(v);
  auto position_less = [&](int a, int b) {
    const Eigen::Vector3d &p = mesh.V[a], &q = mesh.V[b];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    if (p.z() != q.z()) return p.z() < q.z();
    return a < b;  // the lowest index of a group first: it survives
  };
  std::sort(order.begin(), order.end(), position_less);
  std::size_t welded = 0;
  for (std::size_t k = 1, first = 0; k < order.size(); ++k) {
    if (mesh.V[order[k]] == mesh.V[order[first]]) {
      mesh.merged_into[order[k]] = order[first];
      ++welded;
    } else {
      first = k;
    }
  }
  if (!welded) return;
  for (Face& t : mesh.F)
    for (int& v : t) v = mesh.survivor(v);
  report.welded_vertices += welded;
  report.removed_repeated_faces += remove_repeated_corner_faces(mesh);
}

}  // namespace meshmorph::repair
