// Tests of meshmorph/warp/radial_basis.h and rbf_interpolant.h: the compact functions are 1 at the
// centre and vanish at the support's edge continuously; the interpolant meets its data exactly and
// reproduces affine motions through its linear polynomial.

#include "meshmorph/warp/radial_basis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "meshmorph/warp/rbf_interpolant.h"

namespace meshmorph {
namespace {

TEST(RadialBasis, CompactFunctionsStartAtOneAndVanishAtTheSupport) {
  for (int k = 0; k < kRadialBasisCount; ++k) {
    const auto basis = static_cast<RadialBasis>(k);
    EXPECT_EQ(parse_radial_basis(to_string(basis)), basis);
    if (!has_compact_support(basis)) continue;
    EXPECT_NEAR(radial_basis(basis, 0.0, 2.0), 1.0, 1e-12) << to_string(basis);
    EXPECT_NEAR(radial_basis(basis, 2.0 - 1e-9, 2.0), 0.0, 1e-6) << to_string(basis);
    EXPECT_EQ(radial_basis(basis, 2.5, 2.0), 0.0) << to_string(basis);
    for (double h = 0.0; h < 1.0; h += 0.01)  // non-negative and not increasing on [0, 1)
      EXPECT_GE(radial_basis(basis, h, 1.0) + 1e-12, radial_basis(basis, h + 0.01, 1.0)) << to_string(basis) << " at " << h;
  }
  EXPECT_THROW(parse_radial_basis("wendland"), std::invalid_argument);
  EXPECT_NEAR(radial_basis(RadialBasis::kGaussian, 1.0, 1.0), std::exp(-1.0), 1e-15);
  EXPECT_NEAR(radial_basis(RadialBasis::kTps, 2.0, 1.0), 4 * std::log(2.0), 1e-15);
}

TEST(RbfInterpolant, MeetsTheDataAndKeepsAffineMotions) {
  MatrixX3d C(6, 3), D(6, 3);
  C << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0, 0.3, 0.2, 0.9;
  D << 0.1, 0, 0, 0, -0.2, 0, 0, 0, 0.05, 0.3, 0.1, 0, -0.1, 0, 0.2, 0, 0, 0;
  for (const RadialBasis basis : {RadialBasis::kCtpsC2a, RadialBasis::kCpC2, RadialBasis::kGaussian}) {
    const RbfInterpolant s = fit_rbf(C, D, basis, 1.5);
    EXPECT_LT((s.evaluate(C) - D).cwiseAbs().maxCoeff(), 1e-10) << to_string(basis);
  }
  // An affine displacement d(p) = A p + b is reproduced everywhere, not only at the centres.
  Eigen::Matrix3d A;
  A << 0.1, 0.02, 0, -0.03, 0.05, 0.01, 0, 0.02, -0.04;
  const Eigen::RowVector3d b(0.2, -0.1, 0.3);
  const MatrixX3d affine = (C * A.transpose()).rowwise() + b;
  const RbfInterpolant s = fit_rbf(C, affine, RadialBasis::kCtpsC2a, 1.0);
  MatrixX3d P(3, 3);
  P << 0.5, 0.5, 0.5, -1, 2, 0.3, 3, 3, 3;
  const MatrixX3d expected = (P * A.transpose()).rowwise() + b;
  EXPECT_LT((s.evaluate(P) - expected).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace meshmorph
