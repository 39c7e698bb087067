#include "closed_pieces.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <utility>

#include "detail/union_find.h"

namespace meshmorph::detail {

ClosedPieces closed_pieces(const FacesRef& F, Eigen::Index nv) {
  UnionFind sets(nv);
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    sets.unite(F(f, 0), F(f, 1));
    sets.unite(F(f, 0), F(f, 2));
    for (int k = 0; k < 3; ++k) edges.emplace_back(F(f, k), F(f, (k + 1) % 3));
  }
  std::sort(edges.begin(), edges.end());
  std::vector<char> open(nv, 0);  // per set root
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const auto [a, b] = edges[i];
    const bool repeated = (i + 1 < edges.size() && edges[i + 1] == edges[i]) || (i > 0 && edges[i - 1] == edges[i]);
    if (a == b || repeated || !std::binary_search(edges.begin(), edges.end(), std::make_pair(b, a)))
      open[sets.find(a)] = 1;
  }
  ClosedPieces out;
  out.of_face.assign(F.rows(), -1);
  out.of_vertex.assign(nv, -1);
  std::vector<int> piece_of_root(nv, -1);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const std::size_t root = sets.find(F(f, 0));
    if (open[root]) continue;
    if (piece_of_root[root] < 0) piece_of_root[root] = out.count++;
    out.of_face[f] = piece_of_root[root];
    for (int k = 0; k < 3; ++k) out.of_vertex[F(f, k)] = piece_of_root[root];
  }
  return out;
}

std::vector<double> six_volumes(const VerticesRef& V, const FacesRef& F, const ClosedPieces& pieces) {
  // About a vertex of the piece rather than the origin: the same sum on a closed piece, with less
  // cancellation far from the origin.
  std::vector<double> sum(pieces.count, 0.0);
  std::vector<Eigen::RowVector3d> origin(pieces.count);
  std::vector<char> seen(pieces.count, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int p = pieces.of_face[f];
    if (p < 0) continue;
    if (!seen[p]) {
      origin[p] = V.row(F(f, 0));
      seen[p] = 1;
    }
    const Eigen::Vector3d a = (V.row(F(f, 0)) - origin[p]).transpose();
    const Eigen::Vector3d b = (V.row(F(f, 1)) - origin[p]).transpose();
    const Eigen::Vector3d c = (V.row(F(f, 2)) - origin[p]).transpose();
    sum[p] += a.dot(b.cross(c));
  }
  return sum;
}

}  // namespace meshmorph::detail
