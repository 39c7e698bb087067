// Tests of meshmorph/interpolate/signed_volume.h: known volumes, the sign follows the orientation,
// translation does not change it, and a similarity scales it by the cube of its factor.

#include "meshmorph/interpolate/signed_volume.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

TEST(SignedVolume, UnitCubeAndItsMirrorImage) {
  MatrixX3d V(8, 3);
  for (int i = 0; i < 8; ++i) V.row(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  MatrixX3i F(12, 3);
  F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  EXPECT_NEAR(signed_volume(V, F), 1.0, 1e-15);
  MatrixX3i reversed = F;
  reversed.col(1).swap(reversed.col(2));
  EXPECT_NEAR(signed_volume(V, reversed), -1.0, 1e-15);
}

TEST(SignedVolume, IcosphereApproachesTheBallAndScalesByTheCube) {
  const TriangleMesh m = test::icosphere(4);
  const double v = signed_volume(m.V, m.F);
  EXPECT_NEAR(v, 4.0 / 3.0 * M_PI, 0.01 * 4.0);
  EXPECT_LT(v, 4.0 / 3.0 * M_PI);  // inscribed
  const MatrixX3d moved = test::random_similarity(m.V, 7);
  const double scale = std::cbrt(signed_volume(moved, m.F) / v);
  const double expected = (moved.row(1) - moved.row(0)).norm() / (m.V.row(1) - m.V.row(0)).norm();
  EXPECT_NEAR(scale, expected, 1e-9 * expected);
}

}  // namespace
}  // namespace meshmorph
