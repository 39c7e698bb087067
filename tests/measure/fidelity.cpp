// Tests of meshmorph/measure/fidelity.h: a surface against itself is measured faithful, a shift is
// measured as its length, reversed faces all face against, degenerate faces are set apart, the
// figures repeat bit for bit for a seed, and bad input is refused.

#include "meshmorph/measure/fidelity.h"

#include <gtest/gtest.h>

#include <numeric>

#include "meshmorph/error.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

double diagonal(const MatrixX3d& V) { return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(); }

std::size_t histogram_total(const Fidelity& f) {
  return std::accumulate(f.min_angle_histogram.begin(), f.min_angle_histogram.end(), std::size_t{0});
}

TEST(Fidelity, SurfaceAgainstItselfHasZeroDistanceUnitAreaAndNoFaceAgainst) {
  for (const TriangleMesh& mesh : {test::icosphere(3), test::load_real_mesh("cow")}) {
    const Fidelity f = measure_fidelity(mesh.V, mesh.F, mesh.V, mesh.F, {});
    EXPECT_LT(f.hausdorff_percent, 1e-9);
    EXPECT_LT(f.mean_percent, 1e-10);
    EXPECT_DOUBLE_EQ(f.area_ratio, 1.0);
    EXPECT_EQ(f.facing_against, 0u);
    EXPECT_EQ(f.degenerate_faces, 0u);
    EXPECT_EQ(f.metamesh_samples, static_cast<std::size_t>(mesh.V.rows()) + 50000);
    EXPECT_EQ(f.input_samples, f.metamesh_samples);
    EXPECT_EQ(f.metamesh_faces, static_cast<std::size_t>(mesh.F.rows()));
    EXPECT_EQ(histogram_total(f), f.metamesh_faces);
  }
}

TEST(Fidelity, ShiftedSphereIsAsFarAsTheShift) {
  // Two unit spheres d apart are d apart at the poles on the line of the shift, and nearer elsewhere.
  const TriangleMesh in = test::icosphere(4);
  const double d = 0.05;
  MatrixX3d moved = in.V;
  moved.col(0).array() += d;
  const Fidelity f = measure_fidelity(moved, in.F, in.V, in.F, {});
  const double expected = 100.0 * d / diagonal(in.V);
  EXPECT_NEAR(f.hausdorff_percent, expected, 0.03 * expected);
  EXPECT_NEAR(f.metamesh_to_input_percent, f.input_to_metamesh_percent, 0.03 * expected);  // the same shape both ways
  EXPECT_GT(f.mean_percent, 0.2 * expected);  // on average |cos| of the angle to the shift: half of d
  EXPECT_LT(f.mean_percent, 0.8 * expected);
  EXPECT_DOUBLE_EQ(f.area_ratio, 1.0);
  EXPECT_EQ(f.facing_against, 0u);
}

TEST(Fidelity, ReversedFacesAllFaceAgainst) {
  const TriangleMesh mesh = test::load_real_mesh("cow");
  MatrixX3i reversed = mesh.F;
  reversed.col(1).swap(reversed.col(2));
  const Fidelity f = measure_fidelity(mesh.V, reversed, mesh.V, mesh.F, {});
  EXPECT_EQ(f.facing_against, static_cast<std::size_t>(mesh.F.rows()));
  EXPECT_LT(f.hausdorff_percent, 1e-9);  // same surface, only turned inside out
  EXPECT_DOUBLE_EQ(f.area_ratio, 1.0);
}

TEST(Fidelity, DegenerateFacesAreCountedApartAndFallInTheFirstAngleBin) {
  const TriangleMesh in = test::icosphere(2);
  // Three copies of vertex 0 make a face of zero area on the surface.
  TriangleMesh with_sliver = in;
  const Eigen::Index n = in.V.rows();
  with_sliver.V.conservativeResize(n + 3, 3);
  for (int k = 0; k < 3; ++k) with_sliver.V.row(n + k) = in.V.row(0);
  with_sliver.F.conservativeResize(in.F.rows() + 1, 3);
  with_sliver.F.row(in.F.rows()) << int(n), int(n + 1), int(n + 2);
  const Fidelity f = measure_fidelity(with_sliver.V, with_sliver.F, in.V, in.F, {});
  EXPECT_EQ(f.degenerate_faces, 1u);
  EXPECT_EQ(f.facing_against, 0u);
  EXPECT_EQ(f.min_angle_histogram[0], 1u);
  // An icosphere's triangles are close to equilateral: all the others are in [30, 60].
  EXPECT_EQ(f.min_angle_histogram[5], static_cast<std::size_t>(in.F.rows()));
  EXPECT_LT(f.hausdorff_percent, 1e-9);
}

TEST(Fidelity, AngleBinsFollowTheSmallestAngle) {
  // Triangles (0,0,0), (1,0,0), (x, h, 0) with a smallest angle of atan(h / x) at the origin, x > 1/2.
  const std::array<double, 6> angles = {0.5, 3, 7, 15, 25, 45};
  TriangleMesh mesh;
  mesh.V.resize(3 * 6, 3);
  mesh.F.resize(6, 3);
  for (int i = 0; i < 6; ++i) {
    const double t = std::tan(angles[i] * M_PI / 180.0);
    mesh.V.row(3 * i) << 0, 0, 3.0 * i;
    mesh.V.row(3 * i + 1) << 1, 0, 3.0 * i;
    mesh.V.row(3 * i + 2) << 0.5, 0.5 * t, 3.0 * i;
    mesh.F.row(i) << 3 * i, 3 * i + 1, 3 * i + 2;
  }
  const Fidelity f = measure_fidelity(mesh.V, mesh.F, mesh.V, mesh.F, {});
  for (std::size_t bin = 0; bin < 6; ++bin) EXPECT_EQ(f.min_angle_histogram[bin], 1u) << "bin " << bin;
}

TEST(Fidelity, SameSeedRepeatsBitForBitAndAnotherSeedAgreesClosely) {
  const TriangleMesh in = test::load_real_mesh("cow");
  // A metamesh that differs from the input: the cow's vertices pulled a little toward their centroid.
  MatrixX3d pulled = in.V;
  const Eigen::RowVector3d centre = in.V.colwise().mean();
  for (Eigen::Index v = 0; v < pulled.rows(); ++v) pulled.row(v) = centre + 0.98 * (pulled.row(v) - centre);
  const Fidelity a = measure_fidelity(pulled, in.F, in.V, in.F, {});
  const Fidelity b = measure_fidelity(pulled, in.F, in.V, in.F, {});
  EXPECT_EQ(a.hausdorff_percent, b.hausdorff_percent);
  EXPECT_EQ(a.mean_percent, b.mean_percent);
  EXPECT_EQ(a.metamesh_to_input_percent, b.metamesh_to_input_percent);
  EXPECT_EQ(a.input_to_metamesh_percent, b.input_to_metamesh_percent);
  EXPECT_EQ(a.area_ratio, b.area_ratio);
  EXPECT_EQ(a.facing_against, b.facing_against);
  FidelityOptions other;
  other.seed = 12345;
  const Fidelity c = measure_fidelity(pulled, in.F, in.V, in.F, other);
  EXPECT_NE(a.mean_percent, c.mean_percent);  // other points were drawn
  EXPECT_NEAR(a.mean_percent, c.mean_percent, 0.02 * a.mean_percent);
  EXPECT_GT(a.mean_percent, 0.0);
}

TEST(Fidelity, DenseSamplesFindWhatVerticesMiss) {
  // A coarse icosahedron against the unit sphere: its vertices are on the sphere, its face centroids at
  // 0.79; denser samples on the sphere find the sphere's farthest points from the faces too.
  const TriangleMesh coarse = test::icosphere(0), sphere = test::icosphere(5);
  FidelityOptions none;
  none.samples = 0;
  const Fidelity sparse = measure_fidelity(coarse.V, coarse.F, sphere.V, sphere.F, none);
  const Fidelity dense = measure_fidelity(coarse.V, coarse.F, sphere.V, sphere.F, {});
  EXPECT_EQ(sparse.metamesh_samples, static_cast<std::size_t>(coarse.V.rows()));
  EXPECT_GT(dense.metamesh_to_input_percent, sparse.metamesh_to_input_percent);
  // The icosahedron's faces are 1 - 0.7947 from the sphere at their centres.
  EXPECT_NEAR(dense.metamesh_to_input_percent, 100.0 * (1 - 0.79465) / diagonal(sphere.V), 0.3);
  EXPECT_LT(dense.area_ratio, 1.0);  // the inscribed icosahedron has less area than the sphere
}

TEST(Fidelity, RefusesMeshesWithoutFacesOrWithBadIndices) {
  const TriangleMesh ico = test::icosphere(1);
  EXPECT_THROW(measure_fidelity(ico.V, MatrixX3i(0, 3), ico.V, ico.F, {}), InvalidMeshError);
  EXPECT_THROW(measure_fidelity(ico.V, ico.F, ico.V, MatrixX3i(0, 3), {}), InvalidMeshError);
  MatrixX3i bad = ico.F;
  bad(0, 0) = static_cast<int>(ico.V.rows());
  EXPECT_THROW(measure_fidelity(ico.V, bad, ico.V, ico.F, {}), InvalidMeshError);
  const MatrixX3d point = MatrixX3d::Zero(ico.V.rows(), 3);
  EXPECT_THROW(measure_fidelity(ico.V, ico.F, point, ico.F, {}), InvalidMeshError);
}

}  // namespace
}  // namespace meshmorph
