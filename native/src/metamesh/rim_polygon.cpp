#include "metamesh/rim_polygon.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "detail/edge_key.h"

namespace meshmorph::detail {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

double angle_on_disk(const Eigen::Vector3d& q) { return std::atan2(q.y(), q.x()); }

RimPolygon::RimPolygon(const VerticesRef& S, const FacesRef& F) {
  std::unordered_map<long long, int> uses;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++uses[edge_key(F(f, k), F(f, (k + 1) % 3))];
  std::vector<char> on_rim(static_cast<std::size_t>(S.rows()), 0);
  for (const auto& [key, n] : uses)
    if (n == 1) on_rim[static_cast<std::size_t>(key >> 31)] = on_rim[static_cast<std::size_t>(key & ((1LL << 31) - 1))] = 1;
  for (Eigen::Index v = 0; v < S.rows(); ++v)
    if (on_rim[static_cast<std::size_t>(v)])
      rim_.push_back({angle_on_disk(S.row(v).transpose()), static_cast<int>(v), Eigen::Vector2d(S(v, 0), S(v, 1))});
  // A fold-free disk map keeps the rim's order around the circle.
  std::sort(rim_.begin(), rim_.end(), [](const RimVertex& x, const RimVertex& y) { return x.angle < y.angle; });
}

std::vector<int> RimPolygon::vertices() const {
  std::vector<int> out;
  for (const RimVertex& r : rim_) out.push_back(r.vertex);
  return out;
}

RimPolygon::Crossing RimPolygon::crossing(double angle) const {
  Crossing out;
  if (empty()) return out;
  auto after = std::upper_bound(rim_.begin(), rim_.end(), angle, [](double a, const RimVertex& r) { return a < r.angle; });
  const RimVertex& to = after == rim_.end() ? rim_.front() : *after;
  const RimVertex& from = after == rim_.begin() ? rim_.back() : *(after - 1);
  // The ray r * d meets from + s * (to - from) where r = cross(from, u) / cross(d, u).
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle)), u = to.uv - from.uv;
  const double denominator = cross(d, u);
  out.from = from.vertex;
  out.to = to.vertex;
  if (std::abs(denominator) < 1e-300) return out;
  out.radius = cross(from.uv, u) / denominator;
  out.s = std::clamp(cross(from.uv, d) / denominator, 0.0, 1.0);
  return out;
}

}  // namespace meshmorph::detail
