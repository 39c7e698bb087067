#include "correspond/landmark_cage.h"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>
#include <limits>

namespace meshmorph::correspond {
namespace {

double det(const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); }

// Signed area of the spherical triangle (a, b, c) of unit vectors (Van Oosterom and Strackee).
double spherical_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 2 * std::atan2(det(a, b, c), 1 + a.dot(b) + b.dot(c) + c.dot(a));
}

// Hull faces by brute force (a landmark set has tens of points): a triple is a face where every other
// point lies strictly inside its plane and the centre strictly behind it. A point on a face's plane
// (four landmarks on one circle) makes the hull ambiguous: none then.
bool convex_hull(const std::vector<Vec3>& p, std::vector<std::array<int, 3>>& faces) {
  constexpr double kFlat = 1e-10;
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        const Vec3 normal = (p[j] - p[i]).cross(p[k] - p[i]);
        int above = 0, below = 0;
        for (int m = 0; m < n; ++m) {
          if (m == i || m == j || m == k) continue;
          const double side = normal.dot(p[m] - p[i]);
          if (std::abs(side) <= kFlat * normal.norm()) return false;
          (side > 0 ? above : below)++;
        }
        if (above > 0 && below > 0) continue;
        const bool outward = below > 0 || (above == 0 && det(p[i], p[j], p[k]) > 0);
        const std::array<int, 3> face = outward ? std::array<int, 3>{i, j, k} : std::array<int, 3>{i, k, j};
        if (det(p[face[0]], p[face[1]], p[face[2]]) <= kFlat) return false;  // the centre is not inside
        faces.push_back(face);
      }
  return static_cast<int>(faces.size()) == 2 * n - 4;  // a triangulated sphere
}

// Edge flips toward a triangulation of the same points that is positive at `to` as well: each flip
// must keep both new triangles positive at `from` and leave fewer triangles folded at `to`. The hull is
// one triangulation of the landmarks among many; two surfaces' landmarks often agree on another.
void flip_toward(const std::vector<Vec3>& from, const std::vector<Vec3>& to, std::vector<std::array<int, 3>>& tris) {
  const auto folded = [&](const std::array<int, 3>& t) { return det(to[t[0]], to[t[1]], to[t[2]]) <= 0 ? 1 : 0; };
  const auto positive_at_from = [&](const std::array<int, 3>& t) { return det(from[t[0]], from[t[1]], from[t[2]]) > 1e-12; };
  const std::size_t bound = 4 * tris.size() * tris.size();
  for (std::size_t round = 0; round < bound; ++round) {
    bool flipped = false;
    for (std::size_t a = 0; a < tris.size() && !flipped; ++a) {
      if (!folded(tris[a])) continue;
      for (int k = 0; k < 3 && !flipped; ++k) {
        const int u = tris[a][k], v = tris[a][(k + 1) % 3], w = tris[a][(k + 2) % 3];
        for (std::size_t b = 0; b < tris.size() && !flipped; ++b) {
          int z = -1;
          for (int j = 0; j < 3; ++j)
            if (tris[b][j] == v && tris[b][(j + 1) % 3] == u) z = tris[b][(j + 2) % 3];
          if (z < 0) continue;
          const std::array<int, 3> first{u, z, w}, second{v, w, z};
          if (!positive_at_from(first) || !positive_at_from(second)) continue;
          if (folded(first) + folded(second) >= folded(tris[a]) + folded(tris[b])) continue;
          tris[a] = first, tris[b] = second, flipped = true;
        }
      }
    }
    if (!flipped) return;
  }
}

}  // namespace

std::optional<LandmarkCage> LandmarkCage::build(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  LandmarkCage cage;
  cage.from_ = from;
  cage.to_ = to;
  if (from.size() < 4 || !convex_hull(from, cage.triangles_)) return std::nullopt;
  flip_toward(from, to, cage.triangles_);
  double area = 0;
  for (const auto& t : cage.triangles_) {
    if (det(to[t[0]], to[t[1]], to[t[2]]) <= 0) return std::nullopt;
    area += spherical_area(to[t[0]], to[t[1]], to[t[2]]);
  }
  if (std::abs(area - 4 * M_PI) > 1e-6) return std::nullopt;  // positive, but wrapping the sphere twice
  return cage;
}

Vec3 LandmarkCage::operator()(const Vec3& p) const {
  Vec3 best_w(1, 0, 0);
  int best = 0;
  double best_min = -std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const auto& c = triangles_[t];
    Eigen::Matrix3d X;
    X << from_[c[0]], from_[c[1]], from_[c[2]];
    const Vec3 w = X.partialPivLu().solve(p);
    const double smallest = w.minCoeff();
    if (smallest >= 0) {
      best = static_cast<int>(t), best_w = w;
      break;
    }
    if (smallest > best_min) best_min = smallest, best = static_cast<int>(t), best_w = w;  // rounding at an edge
  }
  const auto& c = triangles_[best];
  return (best_w[0] * to_[c[0]] + best_w[1] * to_[c[1]] + best_w[2] * to_[c[2]]).normalized();
}

}  // namespace meshmorph::correspond
