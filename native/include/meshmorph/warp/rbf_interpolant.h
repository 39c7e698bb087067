#pragma once

#include "meshmorph/types.h"
#include "meshmorph/warp/radial_basis.h"

namespace meshmorph {

// The RBF displacement field of thesis V.17-V.21: s(p) = sum_i alpha_i phi(|p - c_i| / r) + P(p)
// with a linear polynomial P, interpolating the displacements d_i at the centres c_i exactly.
struct RbfInterpolant {
  MatrixX3d centres;
  Eigen::MatrixXd alpha;  // #centres by 3
  Eigen::Matrix<double, 4, 3> beta = Eigen::Matrix<double, 4, 3>::Zero();  // rows: 1, x, y, z
  RadialBasis basis = RadialBasis::kCtpsC2a;
  double radius = 1.0;

  // @param[in] P  #P by 3 points;  @return #P by 3 displacements
  MatrixX3d evaluate(const VerticesRef& P) const;
};

// Solves the (n + 4) square system of V.20 for the centres and their displacements. The polynomial
// rows make it singular for fewer than 4 affinely independent centres, so the solve is a
// least-squares one (complete orthogonal decomposition), as the thesis's SVD pseudo-inverse is.
// @param[in] C  #C by 3 centres;  D  #C by 3 displacements
RbfInterpolant fit_rbf(const VerticesRef& C, const VerticesRef& D, RadialBasis basis, double radius);

}  // namespace meshmorph
