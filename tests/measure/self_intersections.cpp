// Tests of meshmorph/measure/self_intersections.h: closed surfaces that do not cross count none, a
// needle through a solid crosses exactly the faces it pierces, two interpenetrating spheres cross in
// both orders alike, real meshes give their counts, and meshes CGAL cannot take are refused.

#include "meshmorph/measure/self_intersections.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "meshmorph/error.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

// A thin tetrahedron along the axis u from tip * u to the base triangle of the given radius around
// base * u, oriented consistently.
TriangleMesh needle(const Eigen::Vector3d& u, double tip, double base, double radius) {
  const Eigen::Vector3d e1 = u.unitOrthogonal(), e2 = u.cross(e1);
  TriangleMesh m;
  m.V.resize(4, 3);
  m.V.row(0) = (tip * u).transpose();
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * M_PI * k / 3;
    m.V.row(1 + k) = (base * u + radius * (std::cos(a) * e1 + std::sin(a) * e2)).transpose();
  }
  m.F.resize(4, 3);
  m.F << 1, 3, 2, 0, 1, 2, 0, 2, 3, 0, 3, 1;
  return m;
}

Eigen::Vector3d centroid_direction(const TriangleMesh& m, int f) {
  return (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))).transpose().normalized();
}

TEST(SelfIntersections, ClosedSpheresThatDoNotCrossHaveNone) {
  const TriangleMesh ico = test::icosphere(3);
  EXPECT_EQ(count_self_intersections(ico.V, ico.F), 0u);
  // Disjoint, and nested (a small needle wholly inside): surfaces apart, no crossing.
  const TriangleMesh two = test::two_icospheres(2);
  EXPECT_EQ(count_self_intersections(two.V, two.F), 0u);
  const TriangleMesh inside = test::concatenate(ico, needle(Eigen::Vector3d::UnitZ(), 0.5, -0.5, 0.1));
  EXPECT_EQ(count_self_intersections(inside.V, inside.F), 0u);
}

TEST(SelfIntersections, NeedleThroughAnIcosahedronCrossesTwoFacesThreeTimesEach) {
  // Along the axis through the centres of two opposite faces: each is pierced well inside, where the
  // needle's cross-section is a small triangle bounded by its three side faces.
  const TriangleMesh ico = test::icosphere(0);
  const Eigen::Vector3d u = centroid_direction(ico, 0);
  const TriangleMesh pierced = test::concatenate(ico, needle(u, 2.0, -2.0, 0.1));
  EXPECT_EQ(count_self_intersections(pierced.V, pierced.F), 6u);
  // Only into the solid, through face 0, not out: three pairs.
  const TriangleMesh half = test::concatenate(ico, needle(u, 2.0, 0.0, 0.1));
  EXPECT_EQ(count_self_intersections(half.V, half.F), 3u);
  // The pairs themselves: each of the needle's three side faces with face 0 of the icosahedron.
  const auto pairs = self_intersecting_pairs(half.V, half.F);
  ASSERT_EQ(pairs.size(), 3u);
  for (const auto& [f, g] : pairs) {
    EXPECT_EQ(f, 0);
    EXPECT_GE(g, static_cast<int>(ico.F.rows()));
  }
}

TEST(SelfIntersections, InterpenetratingSpheresCrossTheSameInEitherOrder) {
  const TriangleMesh a = test::icosphere(2);
  TriangleMesh b = a;
  b.V = (b.V * Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix().transpose()).rowwise() +
        Eigen::RowVector3d(0.9, 0.2, 0.1);
  const TriangleMesh ab = test::concatenate(a, b), ba = test::concatenate(b, a);
  const std::size_t count = count_self_intersections(ab.V, ab.F);
  EXPECT_GT(count, 20u);  // the crossing circle runs through dozens of the 320 faces of each
  EXPECT_EQ(count_self_intersections(ba.V, ba.F), count);
}

TEST(SelfIntersections, RealMeshesGiveTheirCounts) {
  // The libcgal-demo cow and man fold through themselves at a few places (measured once, so that a
  // change is seen). Of man's 848 pairs, 60 share a corner and cross beyond it; the other 788 share nothing.
  const TriangleMesh cow = test::load_real_mesh("cow"), man = test::load_real_mesh("man");
  EXPECT_EQ(count_self_intersections(cow.V, cow.F), 101u);
  EXPECT_EQ(count_self_intersections(man.V, man.F), 848u);
}

TEST(SelfIntersections, RefusesWhatIsNotAnOrientedManifold) {
  const TriangleMesh fin = test::non_manifold_edge(1), flipped = test::flipped_face(1);
  EXPECT_THROW(count_self_intersections(fin.V, fin.F), InvalidMeshError);
  EXPECT_THROW(count_self_intersections(flipped.V, flipped.F), InvalidMeshError);
  TriangleMesh repeated = test::icosphere(1);
  repeated.F(0, 1) = repeated.F(0, 0);
  EXPECT_THROW(count_self_intersections(repeated.V, repeated.F), InvalidMeshError);
  MatrixX3i out_of_range = repeated.F;
  out_of_range(0, 1) = -1;
  EXPECT_THROW(count_self_intersections(repeated.V, out_of_range), InvalidMeshError);
}

}  // namespace
}  // namespace meshmorph
