#pragma once
// The one orientation rule of the library: a triangle of a map is valid exactly when its orientation
// is strictly positive, decided by CGAL's exact predicates (filtered floating point with an exact
// fallback), so no hand-tuned epsilon decides whether a map folds.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace meshmorph::detail {

// Whether (a, b, c) is counter-clockwise seen from outside the sphere: det(a, b, c) > 0, i.e. the
// origin lies strictly on the inner side of the triangle's plane.
bool positive_on_sphere(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// Whether (a, b, c) is counter-clockwise in the xy plane (z is ignored).
bool positive_in_plane(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// Either of the two, by domain: sphere = true for the unit sphere, false for the disk's plane.
inline bool positive(bool sphere, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return sphere ? positive_on_sphere(a, b, c) : positive_in_plane(a, b, c);
}

// Whether (a, b, c) is collinear up to rounding where the tests above measure it: twice its area there
// (on the sphere det(a, b, c), the area in the tangent plane for a small triangle) at most 1e-10 of its
// longest edge squared. Positive or not, such a triangle is decided by rounding alone (a corner at the
// rounded midpoint of the opposite edge), and has no area once lifted onto a surface.
inline bool flat_up_to_rounding(bool sphere, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  constexpr double kFlat = 1e-10;
  const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  const double twice_area =
      sphere ? std::abs(a.dot(b.cross(c))) : std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
  return twice_area <= kFlat * longest;
}

}  // namespace meshmorph::detail
