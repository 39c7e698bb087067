// Tests of meshmorph/parameterize/distortion.h: zero for maps that change nothing, invariant under
// scaling of the input, positive for a real map.

#include "meshmorph/parameterize/distortion.h"

#include <gtest/gtest.h>

#include "meshmorph/parameterize/sphere_map.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

TEST(Distortion, IdentityMapsHaveNone) {
  const TriangleMesh grid = test::disk_grid(6);
  MatrixX3d flat = grid.V;
  flat.col(2).setZero();
  const MatrixX2d uv = flat.leftCols(2);
  const DiskDistortion d = disk_distortion(flat, grid.F, uv);
  EXPECT_NEAR(d.angle, 0.0, 1e-20);
  EXPECT_NEAR(d.area, 0.0, 1e-20);
  EXPECT_NEAR(d.length, 0.0, 1e-20);

  const TriangleMesh ico = test::icosphere(2);
  const SphereDistortion s = sphere_distortion(ico.V, ico.F, ico.V);
  EXPECT_NEAR(s.angle, 0.0, 1e-15);
  EXPECT_NEAR(s.area, 0.0, 1e-15);
}

TEST(Distortion, MeasuresIgnoreTheInputsScaleButNotItsShape) {
  const TriangleMesh grid = test::disk_grid(6);
  const MatrixX3d bigger = 4.0 * grid.V;
  MatrixX2d uv = grid.V.leftCols(2);
  uv.col(0) *= 0.3;  // squash the parameter domain: the shape changes
  const DiskDistortion a = disk_distortion(grid.V, grid.F, uv), b = disk_distortion(bigger, grid.F, uv);
  EXPECT_NEAR(a.angle, b.angle, 1e-9 * a.angle);
  EXPECT_NEAR(a.area, b.area, 1e-12);
  EXPECT_NEAR(a.length, b.length, 1e-12);
  EXPECT_GT(a.angle, 0.01);
  EXPECT_GT(a.length, 0.01);
}

TEST(Distortion, RealSphereMapHasPlausibleFigures) {
  const TriangleMesh cow = test::load_real_mesh("cow");
  const SphereMap map = map_to_sphere(cow.V, cow.F);
  const SphereDistortion d = sphere_distortion(cow.V, cow.F, map.S);
  EXPECT_GT(d.angle, 0.0);
  EXPECT_LT(d.angle, 1.0);  // radians on average per corner
  EXPECT_GT(d.area, 0.0);
  EXPECT_LT(d.area, 2.0);  // the sum of |share differences| is at most 2
}

}  // namespace
}  // namespace meshmorph
