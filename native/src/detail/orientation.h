#pragma once
// The one orientation rule of the library: a triangle of a map is valid exactly when its orientation
// is strictly positive, decided by CGAL's exact predicates (filtered floating point with an exact
// fallback), so no hand-tuned epsilon decides whether a map folds.

#include <Eigen/Core>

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

}  // namespace meshmorph::detail
