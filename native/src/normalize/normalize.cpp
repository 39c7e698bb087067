#include "meshmorph/normalize/normalize.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>

#include "meshmorph/error.h"

namespace meshmorph {
namespace {

// +1 or -1: the direction along `axis` in which the centred points reach further in the cubic sense.
double sign_convention(const MatrixX3d& centred, const Eigen::Vector3d& axis) {
  const Eigen::VectorXd t = centred * axis;
  const double third_moment = t.array().cube().mean();
  const double spread = std::sqrt(t.array().square().mean());
  if (std::abs(third_moment) > 1e-9 * spread * spread * spread) return third_moment > 0 ? 1.0 : -1.0;
  // Symmetric along this axis: point toward the extreme with the larger magnitude, then the first.
  const double hi = t.maxCoeff(), lo = t.minCoeff();
  if (std::abs(hi + lo) > 1e-12 * (hi - lo)) return hi + lo > 0 ? 1.0 : -1.0;
  Eigen::Index first = 0;
  t.cwiseAbs().maxCoeff(&first);
  return t(first) >= 0 ? 1.0 : -1.0;
}

}  // namespace

MatrixX3d Normalization::apply(const VerticesRef& V) const {
  return (scale * ((V.rowwise() - center.transpose()) * rotation)).eval();
}

MatrixX3d Normalization::invert(const VerticesRef& Vn) const {
  return (((Vn / scale) * rotation.transpose()).rowwise() + center.transpose()).eval();
}

Normalization compute_normalization(const VerticesRef& V) {
  MESHMORPH_REQUIRE(V.rows() > 0, InvalidMeshError, "cannot normalize a mesh with no vertices");
  MESHMORPH_REQUIRE(V.allFinite(), InvalidMeshError, "cannot normalize: some coordinates are not finite");

  Normalization n;
  n.center = V.colwise().mean().transpose();
  const MatrixX3d centred = V.rowwise() - n.center.transpose();
  const double radius = centred.rowwise().norm().maxCoeff();
  // Relative to the coordinates' size: identical points leave only rounding noise in `centred`.
  const double magnitude = V.cwiseAbs().maxCoeff();
  MESHMORPH_REQUIRE(radius > 1e-12 * magnitude && radius > 0, InvalidMeshError,
                    "cannot normalize: all vertices are at one point");

  const Eigen::Matrix3d covariance = (centred.transpose() * centred) / static_cast<double>(V.rows());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  // Eigen sorts eigenvalues ascending; the principal axis comes first here.
  Eigen::Vector3d e0 = eigen.eigenvectors().col(2);
  Eigen::Vector3d e1 = eigen.eigenvectors().col(1);
  e0 *= sign_convention(centred, e0);
  e1 *= sign_convention(centred, e1);
  n.rotation.col(0) = e0;
  n.rotation.col(1) = e1;
  n.rotation.col(2) = e0.cross(e1);
  n.scale = 1.0 / radius;
  return n;
}

}  // namespace meshmorph
