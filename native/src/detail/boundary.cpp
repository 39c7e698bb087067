#include "detail/boundary.h"

#include <algorithm>
#include <cstdint>

namespace meshmorph::detail {

std::vector<std::pair<int, int>> boundary_edges(const FacesRef& F, Eigen::Index vertices) {
  // Sorted keys a * n + b: one binary search a directed edge, O(F log F) in all.
  const std::uint64_t n = static_cast<std::uint64_t>(std::max<Eigen::Index>(vertices, 1));
  std::vector<std::uint64_t> directed;
  directed.reserve(3 * static_cast<std::size_t>(F.rows()));
  const auto key = [n](int a, int b) { return static_cast<std::uint64_t>(a) * n + static_cast<std::uint64_t>(b); };
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) directed.push_back(key(F(f, k), F(f, (k + 1) % 3)));
  std::sort(directed.begin(), directed.end());
  std::vector<std::pair<int, int>> out;
  for (const std::uint64_t e : directed) {
    const int a = static_cast<int>(e / n), b = static_cast<int>(e % n);
    if (!std::binary_search(directed.begin(), directed.end(), key(b, a))) out.emplace_back(a, b);
  }
  return out;
}

std::vector<char> boundary_vertices(const FacesRef& F, Eigen::Index vertices) {
  std::vector<char> out(static_cast<std::size_t>(vertices), 0);
  for (const auto& [a, b] : boundary_edges(F, vertices)) out[static_cast<std::size_t>(a)] = out[static_cast<std::size_t>(b)] = 1;
  return out;
}

std::vector<int> boundary_loop(const FacesRef& F, Eigen::Index vertices) {
  std::vector<int> next(static_cast<std::size_t>(vertices), -1);
  int start = -1;
  for (const auto& [a, b] : boundary_edges(F, vertices)) {
    next[static_cast<std::size_t>(a)] = b;
    if (start < 0) start = a;
  }
  std::vector<int> loop;
  for (int v = start; v >= 0 && (loop.empty() || v != start); v = next[static_cast<std::size_t>(v)]) {
    loop.push_back(v);
    if (loop.size() > next.size()) break;  // not a simple loop (a mesh that is not manifold there)
  }
  return loop;
}

}  // namespace meshmorph::detail
