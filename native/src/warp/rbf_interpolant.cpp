#include "meshmorph/warp/rbf_interpolant.h"

#include <Eigen/QR>

namespace meshmorph {

RbfInterpolant fit_rbf(const VerticesRef& C, const VerticesRef& D, RadialBasis basis, double radius) {
  const Eigen::Index n = C.rows();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 4, n + 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) A(i, j) = radial_basis(basis, (C.row(i) - C.row(j)).norm(), radius);
    A(i, n) = A(n, i) = 1.0;
    for (int k = 0; k < 3; ++k) A(i, n + 1 + k) = A(n + 1 + k, i) = C(i, k);
  }
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n + 4, 3);
  b.topRows(n) = D;
  const Eigen::MatrixXd x = A.completeOrthogonalDecomposition().solve(b);
  RbfInterpolant s;
  s.centres = C;
  s.alpha = x.topRows(n);
  s.beta = x.bottomRows(4);
  s.basis = basis;
  s.radius = radius;
  return s;
}

MatrixX3d RbfInterpolant::evaluate(const VerticesRef& P) const {
  MatrixX3d out(P.rows(), 3);
  for (Eigen::Index j = 0; j < P.rows(); ++j) {
    Eigen::RowVector3d s = beta.row(0) + P(j, 0) * beta.row(1) + P(j, 1) * beta.row(2) + P(j, 2) * beta.row(3);
    for (Eigen::Index i = 0; i < centres.rows(); ++i) {
      const double phi = radial_basis(basis, (P.row(j) - centres.row(i)).norm(), radius);
      if (phi != 0.0) s += phi * alpha.row(i);
    }
    out.row(j) = s;
  }
  return out;
}

}  // namespace meshmorph
