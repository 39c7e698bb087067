#pragma once
// One number for an undirected edge, the same from either end: for maps and sorts keyed by edge.

#include <algorithm>

namespace meshmorph::detail {

inline long long edge_key(int a, int b) { return static_cast<long long>(std::min(a, b)) * (1LL << 31) + std::max(a, b); }

}  // namespace meshmorph::detail
