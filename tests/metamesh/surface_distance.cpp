// Tests of meshmorph/metamesh/surface_distance.h: the grid search agrees with a brute-force scan, and
// the Hausdorff distance is zero for a surface against itself.

#include "meshmorph/metamesh/surface_distance.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

// Distance from p to the triangle by dense sampling of its barycentric coordinates plus its edges:
// slow and approximate from above, but independent of the code under test.
double sampled_distance(const Eigen::Vector3d& p, const TriangleMesh& mesh) {
  double best = 1e300;
  constexpr int n = 40;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double u = double(i) / n, v = double(j) / n;
        const Eigen::Vector3d q = (1 - u - v) * mesh.V.row(mesh.F(f, 0)).transpose() +
                                  u * mesh.V.row(mesh.F(f, 1)).transpose() + v * mesh.V.row(mesh.F(f, 2)).transpose();
        best = std::min(best, (q - p).norm());
      }
  return best;
}

TEST(SurfaceDistance, AgreesWithSamplingTheTriangles) {
  const TriangleMesh ico = test::icosphere(1);
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  MatrixX3d P(40, 3);
  for (int i = 0; i < 40; ++i) P.row(i) = Eigen::RowVector3d(normal(rng), normal(rng), normal(rng));
  for (int i = 0; i < 40; ++i) {
    const double grid = distance_to_surface(P.row(i), ico.V, ico.F).max;
    const double sampled = sampled_distance(P.row(i).transpose(), ico);
    EXPECT_LE(grid, sampled + 1e-12);        // the exact closest point is never farther than a sample
    EXPECT_GT(grid, sampled - 0.02) << i;    // and the samples come within the grid spacing of it
  }
}

TEST(SurfaceDistance, HausdorffOfASurfaceWithItselfIsZero) {
  const TriangleMesh ico = test::icosphere(2);
  EXPECT_LT(hausdorff_percent(ico.V, ico.F, ico.V, ico.F), 1e-12);
  const TriangleMesh fine = test::icosphere(3);
  const double h = hausdorff_percent(fine.V, fine.F, ico.V, ico.F);
  EXPECT_GT(h, 0.0);
  EXPECT_LT(h, 2.0);  // both approximate the unit sphere within a few percent of its diagonal
}

}  // namespace
}  // namespace meshmorph
