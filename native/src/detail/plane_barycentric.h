#pragma once
// Barycentric coordinates in 3D: of a point's projection onto a triangle's plane. They sum to 1 and
// may be negative outside the triangle, so they also extend the triangle's affine maps (its UVs)
// beyond it.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace meshmorph::detail {

inline Eigen::Vector3d plane_barycentric(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                         const Eigen::Vector3d& p) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double area2 = n.squaredNorm();
  if (!(area2 > 0)) return Eigen::Vector3d::Constant(1.0 / 3);  // a degenerate face: its centre
  const double wb = (p - a).cross(c - a).dot(n) / area2, wc = (b - a).cross(p - a).dot(n) / area2;
  return {1 - wb - wc, wb, wc};
}

}  // namespace meshmorph::detail
