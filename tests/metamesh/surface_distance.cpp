// Tests of meshmorph/metamesh/surface_distance.h: the grid search agrees with a brute-force scan and
// with the distance to each face, the closest point lies on the face it names, `within` agrees with the
// distance, `closest_within` (with and without a facing filter) agrees with a scan of every face, and the
// Hausdorff distance is zero for a surface against itself.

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

// The distance from p to face f of the mesh alone (a one-face surface: no grid search to get wrong).
double distance_to_face(const Eigen::Vector3d& p, const TriangleMesh& mesh, Eigen::Index f) {
  MatrixX3d corners(3, 3);
  for (int k = 0; k < 3; ++k) corners.row(k) = mesh.V.row(mesh.F(f, k));
  return distance_to_surface(p.transpose(), corners, (MatrixX3i(1, 3) << 0, 1, 2).finished()).max;
}

// The distance to the closest of all faces, one face at a time.
double face_by_face_distance(const Eigen::Vector3d& p, const TriangleMesh& mesh) {
  double best = 1e300;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) best = std::min(best, distance_to_face(p, mesh, f));
  return best;
}

TEST(SurfaceDistance, GridSearchOnARealMeshAgreesWithEveryFace) {
  const TriangleMesh cow = test::load_real_mesh("cow");
  const SurfaceDistanceField field(cow.V, cow.F);
  const Eigen::RowVector3d lo = cow.V.colwise().minCoeff(), hi = cow.V.colwise().maxCoeff();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 60; ++i) {
    // Near the surface (a vertex nudged) and anywhere in the box around it, also outside.
    Eigen::Vector3d p = cow.V.row(static_cast<Eigen::Index>(u(rng) * (cow.V.rows() - 1))).transpose();
    if (i % 2) {
      for (int k = 0; k < 3; ++k) p[k] = lo[k] + (hi[k] - lo[k]) * (1.5 * u(rng) - 0.25);
    } else {
      p += 0.01 * (hi - lo).norm() * Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    }
    EXPECT_NEAR(field(p), face_by_face_distance(p, cow), 1e-12) << "point " << i;
  }
}

TEST(SurfaceDistance, ClosestPointLiesOnItsFaceAtTheDistance) {
  const TriangleMesh cow = test::load_real_mesh("cow");
  const SurfaceDistanceField field(cow.V, cow.F);
  const double diagonal = (cow.V.colwise().maxCoeff() - cow.V.colwise().minCoeff()).norm();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p = cow.V.row(i * 13).transpose() + 0.05 * diagonal * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const ClosestPoint c = field.closest(p);
    ASSERT_GE(c.face, 0);
    ASSERT_LT(c.face, cow.F.rows());
    // The point is on the face it names, at the distance from p to that face, which is the surface's.
    EXPECT_LT(distance_to_face(c.point, cow, c.face), 1e-12 * diagonal) << "point " << i;
    EXPECT_NEAR((c.point - p).norm(), c.distance, 1e-12 * diagonal);
    EXPECT_NEAR(distance_to_face(p, cow, c.face), c.distance, 1e-12 * diagonal);
    EXPECT_EQ(c.distance, field(p));
  }
  EXPECT_EQ(SurfaceDistanceField(cow.V, MatrixX3i(0, 3)).closest(Eigen::Vector3d::Zero()).face, -1);
}

TEST(SurfaceDistance, WithinAgreesWithTheDistance) {
  const TriangleMesh cow = test::load_real_mesh("cow");
  const SurfaceDistanceField field(cow.V, cow.F);
  const double diagonal = (cow.V.colwise().maxCoeff() - cow.V.colwise().minCoeff()).norm();
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int yes = 0, no = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d p = cow.V.row(i * 7).transpose() + 0.03 * diagonal * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double radius = 0.01 * diagonal * (u(rng) + 0.5);
    const double d = field(p);
    if (std::abs(d - radius) < 1e-12) continue;  // a tie either answer may take
    EXPECT_EQ(field.within(p, radius), d <= radius) << "point " << i << ": distance " << d << ", radius " << radius;
    (d <= radius ? yes : no)++;
  }
  EXPECT_GT(yes, 50);  // both answers were asked for
  EXPECT_GT(no, 50);
}

// The closest face within a radius whose normal turns against `direction` (or along it, or either),
// scanning every face: -1 where none is.
int face_by_face_closest_within(const Eigen::Vector3d& p, double radius, const TriangleMesh& mesh,
                                const Eigen::Vector3d& direction, int facing /* -1 against, 1 along, 0 any */) {
  int best_face = -1;
  double best = radius;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)).transpose();
    const Eigen::Vector3d n = (Eigen::Vector3d(mesh.V.row(mesh.F(f, 1)).transpose()) - a)
                                  .cross(Eigen::Vector3d(mesh.V.row(mesh.F(f, 2)).transpose()) - a);
    if (facing != 0 && (n.dot(direction) < 0) != (facing < 0)) continue;
    const double d = distance_to_face(p, mesh, f);
    if (d < best) {
      best = d;
      best_face = static_cast<int>(f);
    }
  }
  return best_face;
}

TEST(SurfaceDistance, ClosestWithinARadiusAgreesWithEveryFaceAndHonoursTheFacing) {
  const TriangleMesh cow = test::load_real_mesh("cow");
  const SurfaceDistanceField field(cow.V, cow.F);
  const double diagonal = (cow.V.colwise().maxCoeff() - cow.V.colwise().minCoeff()).norm();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int found = 0, none = 0;
  for (int i = 0; i < 150; ++i) {
    const Eigen::Vector3d p = cow.V.row(i * 17).transpose() + 0.02 * diagonal * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double radius = 0.01 * diagonal * (u(rng) + 0.5);
    const Eigen::Vector3d direction(u(rng), u(rng), u(rng));
    const SurfaceDistanceField::Facing against{direction, true}, along{direction, false};
    const int expected_any = face_by_face_closest_within(p, radius, cow, direction, 0);
    const ClosestPoint any = field.closest_within(p, radius);
    if (expected_any < 0) {
      EXPECT_EQ(any.face, -1) << "point " << i;
      ++none;
    } else {
      ASSERT_GE(any.face, 0) << "point " << i;
      EXPECT_NEAR(any.distance, field(p), 1e-12 * diagonal);  // the closest of all, when within the radius
      ++found;
    }
    for (const auto* facing : {&against, &along}) {
      const int expected = face_by_face_closest_within(p, radius, cow, direction, facing->against ? -1 : 1);
      const ClosestPoint c = field.closest_within(p, radius, facing);
      EXPECT_EQ(c.face >= 0, expected >= 0) << "point " << i;
      if (c.face < 0 || expected < 0) continue;
      // The face found turns the way asked, and is as close as the closest that does.
      const Eigen::Vector3d n = field.normal(c.face);
      EXPECT_EQ(n.dot(direction) < 0, facing->against) << "point " << i;
      EXPECT_NEAR(c.distance, distance_to_face(p, cow, expected), 1e-12 * diagonal) << "point " << i;
    }
  }
  EXPECT_GT(found, 30);  // both outcomes were asked for
  EXPECT_GT(none, 10);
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
