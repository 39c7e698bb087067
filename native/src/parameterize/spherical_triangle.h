#pragma once
// Orientation and area of triangles whose corners lie on the unit sphere.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace meshmorph::detail {

enum class TriangleSign { kPositive, kNegative, kDegenerate };

// det(a, b, c) from edge vectors, so that its rounding error scales with the triangle, not with |a|.
inline double orientation_det(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return (b - a).cross(c - a).dot(a);
}

// Degenerate when the sine of the smallest angle is below 1e-12 (|det| against the product of the
// two longest edges), which does not depend on which corner comes first.
inline TriangleSign classify_spherical_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const double det = e1.cross(e2).dot(a);
  const double l1 = e1.norm(), l2 = e2.norm(), l3 = (c - b).norm();
  const double scale = std::max({l1 * l2, l2 * l3, l3 * l1});
  if (!(std::abs(det) > 1e-12 * scale) || scale == 0) return TriangleSign::kDegenerate;
  return det > 0 ? TriangleSign::kPositive : TriangleSign::kNegative;
}

// Signed solid angle of the triangle seen from the centre (Van Oosterom and Strackee).
inline double signed_spherical_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double det = orientation_det(a, b, c);
  const double denominator = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
  return 2.0 * std::atan2(det, denominator);
}

}  // namespace meshmorph::detail
