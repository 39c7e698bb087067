#pragma once
// The rotation about the domain's centre that brings points A closest to points B in the
// least-squares sense (Kabsch). A rotation cannot fold a map, so it takes the travel out of aligning
// landmarks for free; in the disk it turns about the z axis only.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <cmath>

namespace meshmorph::detail {

// @param[in] A, B  #points by 3, row k of A belongs with row k of B
inline Eigen::Matrix3d best_rotation(const Eigen::MatrixX3d& A, const Eigen::MatrixX3d& B, bool sphere) {
  const Eigen::Matrix3d H = A.transpose() * B;
  if (!sphere) {
    const double angle = std::atan2(H(0, 1) - H(1, 0), H(0, 0) + H(1, 1));
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    R.topLeftCorner<2, 2>() << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    return R;
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // One point (or points all on one line through the centre) leaves the turn about that line free,
  // and Kabsch then picks any: take the shortest rotation, the identity where A already is B.
  if (svd.singularValues()(1) <= 1e-12 * svd.singularValues()(0)) {
    const Eigen::Vector3d a = A.colwise().sum().transpose(), b = B.colwise().sum().transpose();
    if (a.norm() > 0 && b.norm() > 0) return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
  }
  Eigen::Matrix3d V = svd.matrixV();
  if ((V * svd.matrixU().transpose()).determinant() < 0) V.col(2) *= -1;  // a reflection would turn the map inside out
  return V * svd.matrixU().transpose();
}

}  // namespace meshmorph::detail
