#include "correspond/map_walk.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <utility>
#include <cmath>

#include "detail/boundary.h"
#include "detail/edge_key.h"
#include "detail/orientation.h"

namespace meshmorph::correspond {
namespace {

// The fraction of the way along the chord (p, q) of the point in the direction of c (sphere), or of
// the point c itself (plane); below 0 behind p, above 1 beyond q.
double chord_fraction(bool sphere, const Vec3& p, const Vec3& q, const Vec3& c) {
  const Vec3 d = q - p;
  if (!sphere) return (c - p).dot(d) / std::max(d.squaredNorm(), 1e-300);
  // p + mu d parallel to c: c x (p + mu d) = 0, solved in the least-squares sense.
  const Vec3 cp = c.cross(p), cd = c.cross(d);
  return -cp.dot(cd) / std::max(cd.squaredNorm(), 1e-300);
}

}  // namespace

InputMap::InputMap(const VerticesRef& V, const VerticesRef& S, const FacesRef& F, bool sphere)
    : V_(V), S_(S), F_(F), sphere_(sphere), locator_(S, F, sphere ? WarpDomain::kSphere : WarpDomain::kDisk),
      surface_(V, F) {
  std::vector<std::pair<long long, int>> edges;
  edges.reserve(static_cast<std::size_t>(3 * F_.rows()));
  for (Eigen::Index f = 0; f < F_.rows(); ++f)
    for (int k = 0; k < 3; ++k) edges.emplace_back(detail::edge_key(F_(f, k), F_(f, (k + 1) % 3)), static_cast<int>(3 * f + k));
  std::sort(edges.begin(), edges.end());
  if (!sphere_) {
    const std::vector<char> on_rim = detail::boundary_vertices(F_, S_.rows());
    for (Eigen::Index v = 0; v < S_.rows(); ++v)
      if (on_rim[static_cast<std::size_t>(v)]) rim_.emplace_back(std::atan2(S_(v, 1), S_(v, 0)), static_cast<int>(v));
    std::sort(rim_.begin(), rim_.end());
  }
  across_.assign(edges.size(), -1);
  for (std::size_t i = 0; i + 1 < edges.size(); ++i)
    if (edges[i].first == edges[i + 1].first) {
      across_[static_cast<std::size_t>(edges[i].second)] = edges[i + 1].second / 3;
      across_[static_cast<std::size_t>(edges[i + 1].second)] = edges[i].second / 3;
    }
}

double InputMap::polygon_radius(const Vec3& q) const {
  if (rim_.size() < 3 || q.head<2>().squaredNorm() == 0) return 1.0;
  const double angle = std::atan2(q.y(), q.x());
  // The rim edge whose angles span q's (wrapping around past the last).
  auto next = std::upper_bound(rim_.begin(), rim_.end(), std::pair<double, int>(angle, -1));
  if (next == rim_.end()) next = rim_.begin();
  const auto before = next == rim_.begin() ? rim_.end() - 1 : next - 1;
  const Vec3 a = S_.row(before->second), b = S_.row(next->second), u = Vec3(q.x(), q.y(), 0).normalized();
  // The ray t u meets the chord a + s (b - a) at t = cross(a, b) / cross(u, b - a) (in xy).
  const Vec3 d = b - a;
  const double denominator = u.x() * d.y() - u.y() * d.x();
  if (!(std::abs(denominator) > 0)) return 1.0;
  return std::clamp((a.x() * b.y() - a.y() * b.x()) / denominator, 1e-6, 1.0);
}

Vec3 InputMap::to_map(const Vec3& q) const { return sphere_ ? q : Vec3(q * polygon_radius(q)); }
Vec3 InputMap::from_map(const Vec3& p) const { return sphere_ ? p : Vec3(p / polygon_radius(p)); }

Vec3 InputMap::lift(const SurfacePoint& p) const {
  return p.bary[0] * V_.row(F_(p.face, 0)).transpose() + p.bary[1] * V_.row(F_(p.face, 1)).transpose() +
         p.bary[2] * V_.row(F_(p.face, 2)).transpose();
}

bool InputMap::crossings(const Vec3& p_domain, int from, const Vec3& q_domain, std::vector<Crossing>& out) const {
  out.clear();
  // Walked in the map between the ends' images (on the disk the image of T's straight edge bends a
  // little with the polygon's radius; the walk follows the chord between the images).
  const Vec3 p = to_map(p_domain), q = to_map(q_domain);
  // The segment's line: on the sphere the plane through the centre, p and q; in the disk the line in xy.
  const Vec3 n = sphere_ ? p.cross(q) : Vec3(-(q.y() - p.y()), q.x() - p.x(), 0.0);
  const auto side = [&](const Vec3& x) { return sphere_ ? n.dot(x) : n.dot(x - p); };
  const int max_steps = 64 + 4 * static_cast<int>(std::sqrt(static_cast<double>(F_.rows())));
  // Start just past p, in the face that holds that point: where p is a vertex or on an edge of the map,
  // the face `from` may lie behind the segment. What lies between p and that point is at T's vertex.
  Vec3 start = p + 1e-7 * (q - p);
  if (sphere_) start.normalize();
  int f = locator_.locate(start, from < 0 ? 0 : from).face, entered = -1;  // entered: the edge of f we came in by
  double travelled = 0;  // mu of the last crossing
  for (int step = 0; step < max_steps; ++step) {
    // Done where the face holds q (on its edges too: no orientation against it is positive).
    bool holds_q = true;
    for (int k = 0; k < 3 && holds_q; ++k)
      holds_q = !detail::positive(sphere_, S_.row(F_(f, (k + 1) % 3)).transpose(), S_.row(F_(f, k)).transpose(), q);
    if (holds_q) return true;
    int exit = -1;
    double best_mu = -1;
    for (int k = 0; k < 3; ++k) {
      if (k == entered) continue;
      const Vec3 u = S_.row(F_(f, k)), v = S_.row(F_(f, (k + 1) % 3));
      const double su = side(u), sv = side(v);
      if ((su >= 0) == (sv >= 0)) continue;  // a zero side counts as positive: one rule for touching
      const double lambda = su / (su - sv);
      const Vec3 c = u + lambda * (v - u);
      const double mu = chord_fraction(sphere_, p, q, c);
      // The exit is the crossing furthest along the segment (the entry, if any, was excluded).
      if (mu >= travelled - 1e-12 && mu > best_mu) {
        best_mu = mu;
        exit = k;
      }
    }
    if (exit < 0) return false;  // q is not in this face, yet the segment leaves it nowhere: give up
    const Vec3 u = S_.row(F_(f, exit)), v = S_.row(F_(f, (exit + 1) % 3));
    const double su = side(u), sv = side(v), lambda = su / (su - sv);
    const Vec3 c = u + lambda * (v - u);
    // At or past q: the segment ends in this face. (The parameter decides, not a side test, which
    // rounding can get wrong where the segment runs along the map's edges.)
    if (best_mu >= 1.0 || (sphere_ && c.dot(p + q) <= 0)) return true;
    const Vec3 x = (1 - lambda) * V_.row(F_(f, exit)).transpose() + lambda * V_.row(F_(f, (exit + 1) % 3)).transpose();
    const int next = across_[static_cast<std::size_t>(3 * f + exit)];
    out.push_back({x, std::max(best_mu, 0.0), f, next});
    travelled = best_mu;
    if (next < 0) return true;  // the rim
    const int a = F_(f, exit), b = F_(f, (exit + 1) % 3);
    entered = -1;
    for (int k = 0; k < 3; ++k)
      if (std::minmax(F_(next, k), F_(next, (k + 1) % 3)) == std::minmax(a, b)) entered = k;
    f = next;
  }
  return false;
}

}  // namespace meshmorph::correspond
