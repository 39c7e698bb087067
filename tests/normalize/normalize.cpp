// Tests of meshmorph/normalize/normalize.h: the normalized points are centred, inside the unit sphere
// and in their principal frame; the transform inverts; and the frame does not depend on where the
// mesh was, how it was turned or how large it was (which pins down the axis sign convention).

#include "meshmorph/normalize/normalize.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <Eigen/Dense>

#include <cmath>
#include <initializer_list>
#include <limits>

#include "meshmorph/error.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

Eigen::Matrix3d covariance(const MatrixX3d& V) {
  const MatrixX3d centred = V.rowwise() - V.colwise().mean();
  return centred.transpose() * centred / static_cast<double>(V.rows());
}

double extent(const MatrixX3d& V) { return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(); }

void expect_normalized_frame(const MatrixX3d& V) {
  const Normalization n = compute_normalization(V);
  const MatrixX3d Vn = n.apply(V);
  EXPECT_LE(Vn.colwise().mean().norm(), 1e-12);
  EXPECT_NEAR(Vn.rowwise().norm().maxCoeff(), 1.0, 1e-12);

  const Eigen::Matrix3d C = covariance(Vn);
  const double largest = C.diagonal().maxCoeff();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) {
        EXPECT_LE(std::abs(C(i, j)), 1e-12 * largest) << "covariance (" << i << "," << j << ")";
      }
  EXPECT_GE(C(0, 0), C(1, 1) - 1e-12 * largest);  // equal variances (a torus) may come either way
  EXPECT_GE(C(1, 1), C(2, 2) - 1e-12 * largest);

  EXPECT_LE((n.rotation.transpose() * n.rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(n.rotation.determinant(), 1.0, 1e-12);
  EXPECT_LE((n.center - V.colwise().mean().transpose()).norm(), 1e-12 * extent(V));
  EXPECT_GT(n.scale, 0.0);

  // apply and invert undo each other.
  const MatrixX3d back = n.invert(Vn);
  EXPECT_LE((back - V).cwiseAbs().maxCoeff(), 1e-12 * (extent(V) + V.cwiseAbs().maxCoeff()));
  const MatrixX3d unit_points = MatrixX3d::Random(20, 3);
  EXPECT_LE((n.apply(n.invert(unit_points)) - unit_points).cwiseAbs().maxCoeff(), 1e-12);
}

// A randomly placed, turned and scaled copy normalizes to the same points.
void expect_similarity_invariant(const MatrixX3d& V) {
  const MatrixX3d reference = compute_normalization(V).apply(V);
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(seed);
    const MatrixX3d moved = test::random_similarity(V, seed);
    const MatrixX3d normalized = compute_normalization(moved).apply(moved);
    EXPECT_LE((normalized - reference).cwiseAbs().maxCoeff(), 1e-9);
  }
}

double signed_volume(const MatrixX3d& V, const MatrixX3i& F) {
  double volume = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    volume += V.row(F(f, 0)).dot(V.row(F(f, 1)).cross(V.row(F(f, 2))));
  return volume / 6.0;
}

TEST(Normalize, GeneratedMeshesLandInTheirPrincipalFrameInsideTheUnitSphere) {
  {
    SCOPED_TRACE("bumpy ellipsoid");
    expect_normalized_frame(test::bumpy_ellipsoid(3).V);
  }
  {
    SCOPED_TRACE("disk grid");
    expect_normalized_frame(test::disk_grid(12).V);
  }
  {
    SCOPED_TRACE("torus");
    expect_normalized_frame(test::random_similarity(test::uv_torus().V, 11));
  }
}

TEST(Normalize, RealMeshesLandInTheirPrincipalFrameInsideTheUnitSphere) {
  for (const char* name : {"cow", "armadillo", "man", "mushroom"}) {
    SCOPED_TRACE(name);
    expect_normalized_frame(test::load_real_mesh(name).V);
  }
}

TEST(Normalize, ScaleIsTheInverseOfTheLargestDistanceFromTheCentre) {
  const MatrixX3d V = test::random_similarity(test::bumpy_ellipsoid(2).V, 3);
  const Normalization n = compute_normalization(V);
  const double radius = (V.rowwise() - V.colwise().mean()).rowwise().norm().maxCoeff();
  EXPECT_NEAR(n.scale * radius, 1.0, 1e-12);
}

TEST(Normalize, RandomSimilarityOfAGeneratedMeshNormalizesToTheSamePoints) {
  expect_similarity_invariant(test::bumpy_ellipsoid(3).V);
}

TEST(Normalize, RandomSimilarityOfRealMeshesNormalizesToTheSamePoints) {
  for (const char* name : {"cow", "triceratops", "man"}) {
    SCOPED_TRACE(name);
    expect_similarity_invariant(test::load_real_mesh(name).V);
  }
}

TEST(Normalize, VertexOrderDoesNotMatter) {
  const MatrixX3d V = test::load_real_mesh("cow").V;
  const MatrixX3d reversed = V.colwise().reverse();
  const MatrixX3d a = compute_normalization(V).apply(V);
  const MatrixX3d b = compute_normalization(reversed).apply(reversed);
  EXPECT_LE((a.colwise().reverse() - b).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Normalize, FirstTwoAxesPointAlongTheLongerTail) {
  const MatrixX3d V = test::random_similarity(test::bumpy_ellipsoid(3).V, 5);
  const MatrixX3d Vn = compute_normalization(V).apply(V);
  EXPECT_GT(Vn.col(0).array().cube().mean(), 0.0);
  EXPECT_GT(Vn.col(1).array().cube().mean(), 0.0);
}

TEST(Normalize, FaceOrientationSurvives) {
  // A proper rotation and a positive scale keep the sign of the enclosed volume.
  const TriangleMesh mesh = test::bumpy_ellipsoid(2);
  const MatrixX3d V = test::random_similarity(mesh.V, 9);
  const MatrixX3d Vn = compute_normalization(V).apply(V);
  EXPECT_GT(signed_volume(V, mesh.F), 0.0);
  EXPECT_GT(signed_volume(Vn, mesh.F), 0.0);
}

TEST(Normalize, SymmetricAndFlatPointSetsStillGiveAProperRotation) {
  // Ties in the eigenvalues or in the third moments must not produce NaN or a reflection.
  const MatrixX3d sphere = test::icosphere(2).V;
  MatrixX3d segment(3, 3);
  segment << 0, 0, 0, 1, 1, 1, 2, 2, 2;
  const MatrixX3d flat = test::annulus().V;
  for (const MatrixX3d* V : std::initializer_list<const MatrixX3d*>{&sphere, &segment, &flat}) {
    const Normalization n = compute_normalization(*V);
    EXPECT_TRUE(n.rotation.allFinite());
    EXPECT_NEAR(n.rotation.determinant(), 1.0, 1e-12);
    const MatrixX3d Vn = n.apply(*V);
    EXPECT_TRUE(Vn.allFinite());
    EXPECT_NEAR(Vn.rowwise().norm().maxCoeff(), 1.0, 1e-12);
  }
}

TEST(Normalize, EmptyInputIsAnInvalidMeshError) {
  EXPECT_THROW(compute_normalization(MatrixX3d(0, 3)), InvalidMeshError);
}

TEST(Normalize, NonFiniteCoordinatesAreAnInvalidMeshError) {
  EXPECT_THROW(compute_normalization(test::non_finite_vertex(1).V), InvalidMeshError);
  EXPECT_THROW(compute_normalization(test::non_finite_vertex(1, std::numeric_limits<double>::infinity()).V),
               InvalidMeshError);
}

TEST(Normalize, AllVerticesAtOnePointAreAnInvalidMeshError) {
  MatrixX3d single(1, 3);
  single << 1, 2, 3;
  EXPECT_THROW(compute_normalization(single), InvalidMeshError);
  const MatrixX3d same = single.replicate(5, 1);
  EXPECT_THROW(compute_normalization(same), InvalidMeshError);
  // Coordinates whose mean is not exact in floating point: the spread is rounding, not a shape.
  const MatrixX3d inexact = Eigen::RowVector3d(0.1, 0.7, 1.0 / 3.0).replicate(7, 1);
  EXPECT_THROW(compute_normalization(inexact), InvalidMeshError);
}

TEST(Normalize, ErrorsAreSentences) {
  try {
    compute_normalization(MatrixX3d(0, 3));
    ADD_FAILURE() << "no exception";
  } catch (const InvalidMeshError& e) {
    EXPECT_NE(std::string(e.what()).find("no vertices"), std::string::npos) << e.what();
  }
  try {
    compute_normalization(test::non_finite_vertex(1).V);
    ADD_FAILURE() << "no exception";
  } catch (const InvalidMeshError& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace meshmorph
