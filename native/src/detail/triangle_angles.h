#pragma once
// Angles of a triangle: at one corner, robust for angles near 0 and pi (atan2 of |u x w| and u.w), and
// the sine of the smallest one, the measure of shape that the sphere map's vertex insertion and the
// common triangulation's collapses compare.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace meshmorph::detail {

inline double angle_at(const Eigen::Vector3d& apex, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d u = a - apex, w = b - apex;
  return std::atan2(u.cross(w).norm(), u.dot(w));
}

// The sine of the triangle's smallest angle: the angle opposite the shortest edge, between the two
// longer edges, whose sine is twice the area over their lengths. Precise also for tiny angles (a
// cosine rounds to 1 below about 1e-8 rad), and monotone, since the smallest angle is at most 60 deg;
// 0 for a triangle with two corners in one point.
inline double sin_smallest_angle(const Eigen::Vector3d& c, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double twice_area = (a - c).cross(b - c).norm();
  double x = (a - b).squaredNorm(), y = (b - c).squaredNorm(), z = (c - a).squaredNorm();
  if (x > y) std::swap(x, y);
  if (x > z) std::swap(x, z);  // y and z are now the two longer edges, squared
  const double longer = std::sqrt(y * z);
  return longer > 0 ? twice_area / longer : 0.0;
}

}  // namespace meshmorph::detail
