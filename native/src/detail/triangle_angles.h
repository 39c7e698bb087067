#pragma once
// The angle of a triangle at one corner, robust for angles near 0 and pi (atan2 of |u x w| and u.w).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace meshmorph::detail {

inline double angle_at(const Eigen::Vector3d& apex, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d u = a - apex, w = b - apex;
  return std::atan2(u.cross(w).norm(), u.dot(w));
}

}  // namespace meshmorph::detail
