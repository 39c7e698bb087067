#pragma once
// 1-to-4 splits at the edges' midpoints, in 3D: the surface stays exactly the same, the vertices keep
// their indices (the new ones follow them), and a mesh of a few large faces gets enough vertices for
// its map to have no face reaching across a hemisphere.

#include <map>
#include <utility>
#include <vector>

#include "meshmorph/types.h"

namespace meshmorph::detail {

inline TriangleMesh subdivide_linear(const VerticesRef& V, const FacesRef& F) {
  std::vector<Eigen::RowVector3d> points;
  for (Eigen::Index i = 0; i < V.rows(); ++i) points.push_back(V.row(i));
  std::map<std::pair<int, int>, int> middle;
  const auto mid = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto it = middle.find(key);
    if (it != middle.end()) return it->second;
    points.push_back(0.5 * (V.row(a) + V.row(b)));
    return middle[key] = static_cast<int>(points.size()) - 1;
  };
  TriangleMesh out;
  out.F.resize(4 * F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2), ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    out.F.row(4 * f) << a, ab, ca;
    out.F.row(4 * f + 1) << b, bc, ab;
    out.F.row(4 * f + 2) << c, ca, bc;
    out.F.row(4 * f + 3) << ab, bc, ca;
  }
  out.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) out.V.row(static_cast<Eigen::Index>(i)) = points[i];
  return out;
}

}  // namespace meshmorph::detail
