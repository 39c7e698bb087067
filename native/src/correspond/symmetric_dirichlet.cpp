#include "correspond/symmetric_dirichlet.h"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <limits>

namespace meshmorph::correspond {
namespace {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat3 = Eigen::Matrix3d;

// With e1 = b1 - b0, e2 = b2 - b0: f1 = |J|_F^2 = tr(E^T E M) and f2 = |e1 x e2|^2 = 4 A^2, so that
//   |J^-1|_F^2 = tr(G^-1) = tr(G) / det(G) = f1 * 4 A_ref^2 / f2, with G = J^T J,
// and E = A_ref * (f1 + c * f1 / f2), c = 4 A_ref^2.
double f1_of(const Eigen::Matrix2d& M, const Vec3& e1, const Vec3& e2) {
  return M(0, 0) * e1.squaredNorm() + 2 * M(0, 1) * e1.dot(e2) + M(1, 1) * e2.squaredNorm();
}

}  // namespace

ReferenceTriangle make_reference(const Vec3& a0, const Vec3& a1, const Vec3& a2) {
  const Vec3 d1 = a1 - a0, d2 = a2 - a0;
  const Vec3 u = d1.normalized();
  const Vec3 n = d1.cross(d2);
  const Vec3 v = n.normalized().cross(u);
  Eigen::Matrix2d R;
  R << d1.norm(), d2.dot(u), 0.0, d2.dot(v);
  const Eigen::Matrix2d Rinv = R.inverse();
  return {0.5 * n.norm(), Rinv * Rinv.transpose()};
}

double symmetric_dirichlet(const ReferenceTriangle& ref, const Vec3& b0, const Vec3& b1, const Vec3& b2) {
  const Vec3 e1 = b1 - b0, e2 = b2 - b0;
  const double f2 = e1.cross(e2).squaredNorm();
  if (!(f2 > 0)) return std::numeric_limits<double>::infinity();
  const double f1 = f1_of(ref.M, e1, e2);
  const double c = 4 * ref.area * ref.area;
  return ref.area * (f1 + c * f1 / f2);
}

bool symmetric_dirichlet(const ReferenceTriangle& ref, const Vec3& b0, const Vec3& b1, const Vec3& b2,
                         double& energy, Eigen::Matrix<double, 9, 1>& g, Eigen::Matrix<double, 9, 9>& H) {
  const Vec3 e1 = b1 - b0, e2 = b2 - b0;
  const double f2 = e1.cross(e2).squaredNorm();
  if (!(f2 > 0)) return false;
  const Eigen::Matrix2d& M = ref.M;
  const double f1 = f1_of(M, e1, e2);
  const double c = 4 * ref.area * ref.area;
  energy = ref.area * (f1 + c * f1 / f2);

  // Derivatives in the edge coordinates (e1, e2).
  Vec6 df1, df2;
  df1 << 2 * (M(0, 0) * e1 + M(0, 1) * e2), 2 * (M(0, 1) * e1 + M(1, 1) * e2);
  const double d11 = e1.squaredNorm(), d22 = e2.squaredNorm(), d12 = e1.dot(e2);
  df2 << 2 * d22 * e1 - 2 * d12 * e2, 2 * d11 * e2 - 2 * d12 * e1;
  Mat6 H1 = Mat6::Zero(), H2;
  H1.block<3, 3>(0, 0) = 2 * M(0, 0) * Mat3::Identity();
  H1.block<3, 3>(0, 3) = H1.block<3, 3>(3, 0) = 2 * M(0, 1) * Mat3::Identity();
  H1.block<3, 3>(3, 3) = 2 * M(1, 1) * Mat3::Identity();
  H2.block<3, 3>(0, 0) = 2 * d22 * Mat3::Identity() - 2 * e2 * e2.transpose();
  H2.block<3, 3>(3, 3) = 2 * d11 * Mat3::Identity() - 2 * e1 * e1.transpose();
  H2.block<3, 3>(0, 3) = 4 * e1 * e2.transpose() - 2 * e2 * e1.transpose() - 2 * d12 * Mat3::Identity();
  H2.block<3, 3>(3, 0) = H2.block<3, 3>(0, 3).transpose();

  // g = f1 / f2 and its derivatives.
  const Vec6 dg = df1 / f2 - f1 * df2 / (f2 * f2);
  const Mat6 Hg = H1 / f2 - (df1 * df2.transpose() + df2 * df1.transpose()) / (f2 * f2) - f1 * H2 / (f2 * f2) +
                  2 * f1 * df2 * df2.transpose() / (f2 * f2 * f2);
  const Vec6 ge = ref.area * (df1 + c * dg);
  const Mat6 He = ref.area * (H1 + c * Hg);

  // Back to the corners: e1 = b1 - b0, e2 = b2 - b0.
  Eigen::Matrix<double, 6, 9> D = Eigen::Matrix<double, 6, 9>::Zero();
  D.block<3, 3>(0, 0) = D.block<3, 3>(3, 0) = -Mat3::Identity();
  D.block<3, 3>(0, 3) = D.block<3, 3>(3, 6) = Mat3::Identity();
  g = D.transpose() * ge;
  H = D.transpose() * He * D;
  return true;
}

}  // namespace meshmorph::correspond
