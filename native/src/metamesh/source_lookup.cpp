#include "metamesh/source_lookup.h"

#include <algorithm>
#include <cmath>

namespace meshmorph::detail {
namespace {

long long edge_key(int a, int b) { return static_cast<long long>(std::min(a, b)) * (1LL << 31) + std::max(a, b); }

double angle_of(const Eigen::Vector3d& q) { return std::atan2(q.y(), q.x()); }

}  // namespace

SourceLookup::SourceLookup(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Ss, WarpDomain domain)
    : Vs_(Vs), Fs_(Fs), domain_(domain), in_map_(Ss, Fs, domain) {
  if (domain != WarpDomain::kDisk) return;
  std::unordered_map<long long, int> uses;
  for (Eigen::Index f = 0; f < Fs.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++uses[edge_key(Fs(f, k), Fs(f, (k + 1) % 3))];
  std::vector<char> on_rim(static_cast<std::size_t>(Vs.rows()), 0);
  for (Eigen::Index f = 0; f < Fs.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = Fs(f, k), b = Fs(f, (k + 1) % 3);
      if (uses[edge_key(a, b)] != 1) continue;
      rim_face_[edge_key(a, b)] = static_cast<int>(f);
      on_rim[a] = on_rim[b] = 1;
    }
  for (Eigen::Index v = 0; v < Vs.rows(); ++v)
    if (on_rim[v]) rim_.push_back({angle_of(Ss.row(v).transpose()), static_cast<int>(v)});
  // A fold-free disk map keeps the rim's order around the circle.
  std::sort(rim_.begin(), rim_.end(), [](const RimVertex& x, const RimVertex& y) { return x.angle < y.angle; });
}

SurfacePoint SourceLookup::locate(const Eigen::Vector3d& q, bool on_rim) const {
  return domain_ == WarpDomain::kDisk && on_rim && rim_.size() >= 3 ? locate_on_rim(q) : in_map_.locate(q);
}

Eigen::Vector3d SourceLookup::position(const Eigen::Vector3d& q, bool on_rim) const {
  const SurfacePoint p = locate(q, on_rim);
  return p.bary[0] * Vs_.row(Fs_(p.face, 0)).transpose() + p.bary[1] * Vs_.row(Fs_(p.face, 1)).transpose() +
         p.bary[2] * Vs_.row(Fs_(p.face, 2)).transpose();
}

// The rim edge whose angles span q's, and q's place along it by angle.
SurfacePoint SourceLookup::locate_on_rim(const Eigen::Vector3d& q) const {
  const double angle = angle_of(q);
  auto after = std::upper_bound(rim_.begin(), rim_.end(), angle,
                                [](double a, const RimVertex& r) { return a < r.angle; });
  const RimVertex& to = after == rim_.end() ? rim_.front() : *after;
  const RimVertex& from = after == rim_.begin() ? rim_.back() : *(after - 1);
  auto unwrap = [](double x) { return x < 0 ? x + 2 * M_PI : x; };
  const double span = unwrap(to.angle - from.angle), along = unwrap(angle - from.angle);
  const double s = span > 0 ? std::clamp(along / span, 0.0, 1.0) : 0.0;
  const auto face = rim_face_.find(edge_key(from.vertex, to.vertex));
  if (face == rim_face_.end()) return in_map_.locate(q);  // not an edge: the map is not fold-free at the rim
  SurfacePoint out;
  out.face = face->second;
  for (int k = 0; k < 3; ++k) {
    if (Fs_(out.face, k) == from.vertex) out.bary[k] = 1.0 - s;
    if (Fs_(out.face, k) == to.vertex) out.bary[k] = s;
  }
  return out;
}

}  // namespace meshmorph::detail
