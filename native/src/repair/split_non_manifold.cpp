// A vertex where two cones of faces meet only at their tips (or several sheets at one edge's end)
// becomes one vertex per fan of faces, each copy at the same position and mapped back to the input
// vertex. The fan is the one of validation: corners joined across edges that have exactly two faces.
#include <algorithm>

#include "detail/union_find.h"
#include "work_mesh.h"

namespace meshmorph::repair {

void split_non_manifold_vertices(WorkMesh& mesh, RepairReport& report) {
  const std::size_t faces = mesh.F.size();
  auto corner = [](std::size_t f, int k) { return 3 * f + static_cast<std::size_t>(k); };
  const std::vector<int> opposite = opposite_sides(mesh);
  detail::UnionFind fans(3 * faces);
  auto corner_at = [&](std::size_t f, int v) {
    const Face& t = mesh.F[f];
    return corner(f, t[0] == v ? 0 : (t[1] == v ? 1 : 2));
  };
  for (std::size_t side = 0; side < opposite.size(); ++side) {
    if (opposite[side] < 0 || static_cast<std::size_t>(opposite[side]) < side) continue;  // each edge once
    const std::size_t f = side / 3, g = static_cast<std::size_t>(opposite[side]) / 3;
    const int a = mesh.F[f][side % 3], b = mesh.F[f][(side % 3 + 1) % 3];
    fans.unite(corner_at(f, a), corner_at(g, a));
    fans.unite(corner_at(f, b), corner_at(g, b));
  }
  // Per vertex, its fans: the one with the most corners keeps the vertex (so that a pair picked on it
  // stays on the main surface), the others get copies.
  std::vector<std::pair<int, std::size_t>> vertex_corner;  // (vertex, corner), by face order
  for (std::size_t f = 0; f < faces; ++f)
    for (int k = 0; k < 3; ++k) vertex_corner.emplace_back(mesh.F[f][k], corner(f, k));
  std::stable_sort(vertex_corner.begin(), vertex_corner.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  struct Fan {
    std::size_t root;
    std::size_t corners;
    int vertex;
  };
  std::vector<Fan> fan_of;
  for (std::size_t begin = 0; begin < vertex_corner.size();) {
    std::size_t end = begin;
    const int v = vertex_corner[begin].first;
    while (end < vertex_corner.size() && vertex_corner[end].first == v) ++end;
    fan_of.clear();
    for (std::size_t k = begin; k < end; ++k) {
      const std::size_t root = fans.find(vertex_corner[k].second);
      auto it = std::find_if(fan_of.begin(), fan_of.end(), [&](const Fan& fan) { return fan.root == root; });
      if (it == fan_of.end()) fan_of.push_back({root, 0, -1}), it = fan_of.end() - 1;
      ++it->corners;
    }
    if (fan_of.size() > 1) {
      ++report.split_vertices;
      const auto largest = std::max_element(fan_of.begin(), fan_of.end(),
                                            [](const Fan& a, const Fan& b) { return a.corners < b.corners; });
      const int input = v < mesh.inputs ? v : mesh.origin[static_cast<std::size_t>(v - mesh.inputs)];
      for (auto it = fan_of.begin(); it != fan_of.end(); ++it) {
        it->vertex = it == largest ? v : mesh.add_vertex(mesh.V[v], input);
        if (it != largest) ++report.added_vertex_copies;
      }
      for (std::size_t k = begin; k < end; ++k) {
        const std::size_t c = vertex_corner[k].second, root = fans.find(c);
        mesh.F[c / 3][c % 3] = std::find_if(fan_of.begin(), fan_of.end(), [&](const Fan& fan) {
                                 return fan.root == root;
                               })->vertex;
      }
    }
    begin = end;
  }
}

}  // namespace meshmorph::repair
