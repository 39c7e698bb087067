#include "work_mesh.h"

#include <algorithm>
#include <utility>

#include "detail/edge_key.h"

namespace meshmorph::repair {

void WorkMesh::remove_faces(const std::vector<char>& drop) {
  std::size_t kept = 0;
  for (std::size_t f = 0; f < F.size(); ++f) {
    if (drop[f]) continue;
    F[kept] = F[f];
    filled[kept] = filled[f];
    ++kept;
  }
  F.resize(kept);
  filled.resize(kept);
}

std::vector<int> opposite_sides(const WorkMesh& mesh) {
  std::vector<std::pair<long long, int>> sides;
  sides.reserve(3 * mesh.F.size());
  for (std::size_t f = 0; f < mesh.F.size(); ++f)
    for (int k = 0; k < 3; ++k)
      sides.emplace_back(detail::edge_key(mesh.F[f][k], mesh.F[f][(k + 1) % 3]), static_cast<int>(3 * f) + k);
  std::sort(sides.begin(), sides.end());
  std::vector<int> opposite(sides.size(), kBoundarySide);
  for (std::size_t begin = 0; begin < sides.size();) {
    std::size_t end = begin + 1;
    while (end < sides.size() && sides[end].first == sides[begin].first) ++end;
    if (end - begin == 2) {
      opposite[sides[begin].second] = sides[begin + 1].second;
      opposite[sides[begin + 1].second] = sides[begin].second;
    } else if (end - begin > 2) {
      for (std::size_t k = begin; k < end; ++k) opposite[sides[k].second] = kCrowdedSide;
    }
    begin = end;
  }
  return opposite;
}

bool is_zero_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e0 = b - a, e1 = c - b, e2 = a - c;
  const double longest2 = std::max({e0.squaredNorm(), e1.squaredNorm(), e2.squaredNorm()});
  return e0.cross(e2).norm() <= 1e-12 * longest2;
}

std::size_t remove_repeated_corner_faces(WorkMesh& mesh) {
  std::vector<char> drop(mesh.F.size(), 0);
  std::size_t count = 0;
  for (std::size_t f = 0; f < mesh.F.size(); ++f) {
    const Face& t = mesh.F[f];
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) drop[f] = 1, ++count;
  }
  if (count) mesh.remove_faces(drop);
  return count;
}

}  // namespace meshmorph::repair
