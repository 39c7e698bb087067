// Tests of meshmorph/metamesh/locate_points.h: every point is found in a face that contains it, with
// or without a hint to walk from, and the barycentric coordinates rebuild it.

#include "meshmorph/metamesh/locate_points.h"

#include <gtest/gtest.h>

#include <random>

#include "meshmorph/parameterize/disk_map.h"
#include "meshmorph/parameterize/sphere_map.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

MatrixX3d random_sphere_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  MatrixX3d Q(n, 3);
  for (int i = 0; i < n; ++i) Q.row(i) = Eigen::RowVector3d(normal(rng), normal(rng), normal(rng)).normalized();
  return Q;
}

void expect_located_on_sphere(const MatrixX3d& S, const MatrixX3i& F, const MatrixX3d& Q) {
  const auto points = locate_points(S, F, Q, WarpDomain::kSphere);
  ASSERT_EQ(points.size(), static_cast<std::size_t>(Q.rows()));
  const MatrixX3d rebuilt = interpolate_positions(S, F, points);
  for (Eigen::Index i = 0; i < Q.rows(); ++i) {
    const auto& p = points[static_cast<std::size_t>(i)];
    ASSERT_GE(p.face, 0);
    EXPECT_NEAR(p.bary.sum(), 1.0, 1e-12);
    EXPECT_GE(p.bary.minCoeff(), 0.0);
    // The flat point under q, pushed out to the sphere, is q itself.
    EXPECT_LT((rebuilt.row(i).normalized() - Q.row(i)).norm(), 1e-9) << "point " << i;
  }
}

TEST(LocatePoints, RandomPointsOnAnIcosphere) {
  const TriangleMesh ico = test::icosphere(3);
  expect_located_on_sphere(ico.V, ico.F, random_sphere_points(2000, 1));
  expect_located_on_sphere(ico.V, ico.F, ico.V);  // the vertices themselves, on edges and corners
}

TEST(LocatePoints, RandomPointsOnARealSphereMap) {
  const TriangleMesh cow = test::load_real_mesh("cow");
  const SphereMap map = map_to_sphere(cow.V, cow.F);
  expect_located_on_sphere(map.S, cow.F, random_sphere_points(3000, 2));
}

// A walk from a hint ends in a face that holds the point, wherever the hint is: near (the face of
// the point before, as the metamesh asks), far, or on the other side of the sphere (the grid then).
TEST(LocatePoints, WalkFromAHintFindsAFaceHoldingThePoint) {
  const TriangleMesh cow = test::load_real_mesh("cow");
  const SphereMap map = map_to_sphere(cow.V, cow.F);
  const PointLocator locator(map.S, cow.F, WarpDomain::kSphere);
  // A path of nearby points: each a small step from the one before.
  MatrixX3d Q = random_sphere_points(1, 4);
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> any_face(0, static_cast<int>(cow.F.rows()) - 1);
  for (int i = 1; i < 3000; ++i) {
    Q.conservativeResize(i + 1, 3);
    Q.row(i) = (Q.row(i - 1) + 0.02 * Eigen::RowVector3d(normal(rng), normal(rng), normal(rng))).normalized();
  }
  int previous = -1;
  for (Eigen::Index i = 0; i < Q.rows(); ++i) {
    const Eigen::Vector3d q = Q.row(i).transpose();
    for (const int hint : {previous, any_face(rng)}) {
      const SurfacePoint p = locator.locate(q, hint);
      ASSERT_GE(p.face, 0);
      EXPECT_GE(p.bary.minCoeff(), 0.0);
      EXPECT_NEAR(p.bary.sum(), 1.0, 1e-12);
      const Eigen::Vector3d flat = p.bary[0] * map.S.row(cow.F(p.face, 0)).transpose() +
                                   p.bary[1] * map.S.row(cow.F(p.face, 1)).transpose() +
                                   p.bary[2] * map.S.row(cow.F(p.face, 2)).transpose();
      EXPECT_LT((flat.normalized() - q).norm(), 1e-9) << "point " << i << " from face " << hint;
    }
    previous = locator.locate(q).face;
  }
}

// A point at a vertex lies outside every face around it by rounding; the walk from a face next to it
// ends in a face with that vertex as a corner, the point at that corner.
TEST(LocatePoints, AWalkToAVertexEndsInAFaceAtIt) {
  const TriangleMesh cow = test::load_real_mesh("cow");
  const SphereMap map = map_to_sphere(cow.V, cow.F);
  const PointLocator locator(map.S, cow.F, WarpDomain::kSphere);
  std::vector<int> beside(static_cast<std::size_t>(cow.V.rows()), -1);  // a face at each vertex
  for (Eigen::Index f = 0; f < cow.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) beside[static_cast<std::size_t>(cow.F(f, k))] = static_cast<int>(f);
  int far_from_the_corner = 0;
  for (Eigen::Index v = 0; v < cow.V.rows(); ++v) {
    const Eigen::Vector3d q = map.S.row(v).transpose();
    const SurfacePoint p = locator.locate(q, beside[static_cast<std::size_t>(v)]);
    ASSERT_GE(p.face, 0);
    int corner = -1;
    for (int k = 0; k < 3; ++k)
      if (cow.F(p.face, k) == v) corner = k;
    ASSERT_GE(corner, 0) << "vertex " << v << " located in face " << p.face << ", which it is no corner of";
    far_from_the_corner += p.bary[corner] < 1 - 1e-8;  // rounding, relative to a small face's size
  }
  EXPECT_EQ(far_from_the_corner, 0);
}

TEST(LocatePoints, PointsInADiskMap) {
  const TriangleMesh grid = test::disk_grid(10);
  const DiskMap map = map_to_disk(grid.V, grid.F);
  MatrixX3d P = MatrixX3d::Zero(grid.V.rows(), 3);
  P.leftCols(2) = map.uv;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  MatrixX3d Q = MatrixX3d::Zero(500, 3);
  for (int i = 0; i < 500; ++i) Q.row(i) << u(rng), u(rng), 0.0;
  const auto points = locate_points(P, grid.F, Q, WarpDomain::kDisk);
  const MatrixX3d rebuilt = interpolate_positions(P, grid.F, points);
  EXPECT_LT((rebuilt - Q).cwiseAbs().maxCoeff(), 1e-12);
  // The same surface points carried to the 3D mesh land on its triangles.
  const MatrixX3d on_mesh = interpolate_positions(grid.V, grid.F, points);
  EXPECT_EQ(on_mesh.rows(), 500);
}

}  // namespace
}  // namespace meshmorph
