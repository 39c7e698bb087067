#include "metamesh/source_lookup.h"

#include <algorithm>

#include "detail/edge_key.h"

namespace meshmorph::detail {

SourceLookup::SourceLookup(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Ss, const VerticesRef& St,
                           const FacesRef& Ft, WarpDomain domain)
    : Vs_(Vs),
      Fs_(Fs),
      domain_(domain),
      in_map_(Ss, Fs, domain),
      source_rim_(domain == WarpDomain::kDisk ? RimPolygon(Ss, Fs) : RimPolygon(MatrixX3d(0, 3), MatrixX3i(0, 3))),
      target_rim_(domain == WarpDomain::kDisk ? RimPolygon(St, Ft) : RimPolygon(MatrixX3d(0, 3), MatrixX3i(0, 3))) {
  if (domain != WarpDomain::kDisk) return;
  for (Eigen::Index f = 0; f < Fs.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const long long key = edge_key(Fs(f, k), Fs(f, (k + 1) % 3));
      const auto [it, added] = rim_face_.emplace(key, static_cast<int>(f));
      if (!added) it->second = -1;  // used by two faces: inside
    }
}

// The radial map from the target's domain into the source's: the identity up to 90 % of the way to
// the rim, so that aligned features inside stay where the alignment put them, then blending into
// the ratio of the two rims' radii, which carries rim onto rim. Monotone along each ray while the
// rims differ by less than 9 % in radius (inscribed polygons of 8 or more vertices).
constexpr double kBandStart = 0.9;

double SourceLookup::radial_scale(double angle, double r) const {
  const double target_radius = target_rim_.crossing(angle).radius;
  const double ratio = source_rim_.crossing(angle).radius / target_radius;
  const double w = std::clamp((r / target_radius - kBandStart) / (1.0 - kBandStart), 0.0, 1.0);
  return 1.0 + (ratio - 1.0) * w;
}

Eigen::Vector3d SourceLookup::to_source_domain(const Eigen::Vector3d& q) const {
  if (domain_ != WarpDomain::kDisk || source_rim_.empty() || target_rim_.empty()) return q;
  return q * radial_scale(angle_on_disk(q), q.norm());
}

Eigen::Vector3d SourceLookup::to_target_domain(const Eigen::Vector3d& p) const {
  if (domain_ != WarpDomain::kDisk || source_rim_.empty() || target_rim_.empty()) return p;
  const double angle = angle_on_disk(p), length = p.norm();
  if (length == 0) return p;
  double r = length;  // solve r * scale(r) = |p|: a contraction, the scale changing slowly with r
  for (int k = 0; k < 30; ++k) r = length / radial_scale(angle, r);
  return p * (r / length);
}

SurfacePoint SourceLookup::locate(const Eigen::Vector3d& q, bool on_rim, int hint) const {
  if (domain_ == WarpDomain::kDisk && on_rim && !source_rim_.empty()) {
    const RimPolygon::Crossing c = source_rim_.crossing(angle_on_disk(q));
    const auto face = rim_face_.find(edge_key(c.from, c.to));
    if (face != rim_face_.end() && face->second >= 0) {
      SurfacePoint out;
      out.face = face->second;
      for (int k = 0; k < 3; ++k) {
        if (Fs_(out.face, k) == c.from) out.bary[k] = 1.0 - c.s;
        if (Fs_(out.face, k) == c.to) out.bary[k] = c.s;
      }
      return out;
    }
  }
  return in_map_.locate(to_source_domain(q), hint);
}

Eigen::Vector3d SourceLookup::position(const SurfacePoint& p) const {
  return p.bary[0] * Vs_.row(Fs_(p.face, 0)).transpose() + p.bary[1] * Vs_.row(Fs_(p.face, 1)).transpose() +
         p.bary[2] * Vs_.row(Fs_(p.face, 2)).transpose();
}

}  // namespace meshmorph::detail
