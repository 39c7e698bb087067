// Tests of meshmorph/interpolate/shape_interpolation.h: the ends are the inputs and the solve meets them;
// rigid turns (by 90 and, with the hint, by 270 degrees) stay rigid; a twist past 180 degrees along a
// bar is followed without a flip; a uniform scale stays a scale; every closed piece's volume follows the
// blend of its end volumes (open ones are left as solved); zero-area faces give no NaN; open meshes work
// and every piece's centroid follows the blend of its end centroids; a rough target's per-face
// rotations are smoothed into the turn.

#include "meshmorph/interpolate/shape_interpolation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "meshmorph/error.h"
#include "meshmorph/interpolate/signed_volume.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

double diagonal(const MatrixX3d& V) { return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(); }

double deg(double degrees) { return degrees * M_PI / 180.0; }

MatrixX3d blend(const MatrixX3d& a, const MatrixX3d& b, double t) { return (1 - t) * a + t * b; }

// A closed round bar along x: `rings` circles of `sides` vertices from x = 0 to `length`, radius 0.5,
// closed by a fan at each end; faces outward.
TriangleMesh bar(int rings = 25, int sides = 16, double length = 4.0) {
  TriangleMesh m;
  m.V.resize(rings * sides + 2, 3);
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < sides; ++k) {
      const double a = 2 * M_PI * k / sides;
      m.V.row(r * sides + k) << length * r / (rings - 1), 0.5 * std::cos(a), 0.5 * std::sin(a);
    }
  const int first = rings * sides, last = first + 1;
  m.V.row(first) << 0, 0, 0;
  m.V.row(last) << length, 0, 0;
  std::vector<Eigen::Vector3i> faces;
  for (int r = 0; r + 1 < rings; ++r)
    for (int k = 0; k < sides; ++k) {
      const int p = r * sides + k, q = r * sides + (k + 1) % sides;
      faces.emplace_back(p, q + sides, p + sides);
      faces.emplace_back(p, q, q + sides);
    }
  for (int k = 0; k < sides; ++k) {
    faces.emplace_back(first, (k + 1) % sides, k);
    faces.emplace_back(last, (rings - 1) * sides + k, (rings - 1) * sides + (k + 1) % sides);
  }
  m.F.resize(faces.size(), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) m.F.row(f) = faces[f].transpose();
  return m;
}

// V turned by `angle` about the axis through `pivot`, then moved by `shift`.
MatrixX3d turned(const MatrixX3d& V, double angle, const Eigen::Vector3d& axis, const Eigen::RowVector3d& pivot,
                 const Eigen::RowVector3d& shift = Eigen::RowVector3d::Zero()) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  MatrixX3d out = ((V.rowwise() - pivot) * R.transpose()).rowwise() + (pivot + shift);
  return out;
}

// The centroid the interpolator keeps on the blend: vertices weighted by the mean of their source and
// target areas (a third of each incident face's).
Eigen::RowVector3d weighted_centroid(const MatrixX3d& V, const MatrixX3i& F, const MatrixX3d& source,
                                     const MatrixX3d& target) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    double share = 0;
    for (const MatrixX3d* X : {&source, &target})
      share += (X->row(F(f, 1)) - X->row(F(f, 0))).cross(X->row(F(f, 2)) - X->row(F(f, 0))).norm() / 12.0;
    for (int k = 0; k < 3; ++k) w[F(f, k)] += share;
  }
  return (w.transpose() * V) / w.sum();
}

double max_distance(const MatrixX3d& a, const MatrixX3d& b) { return (a - b).rowwise().norm().maxCoeff(); }

TEST(ArapInterpolator, EndsAreTheInputsAndTheSolveMeetsThem) {
  const TriangleMesh m = test::bumpy_ellipsoid(3);
  const MatrixX3d target = turned(m.V, deg(150), {1, 2, 0.5}, {0.3, 0, 0}, {2, -1, 0.5}) * 1.3;
  const ArapInterpolator arap(m.F, m.V, target);
  EXPECT_EQ(arap.at(0.0), m.V);
  EXPECT_EQ(arap.at(1.0), target);
  // Just inside the ends the solve itself runs: it must land on the inputs to rounding.
  const double d = diagonal(m.V);
  EXPECT_LT(max_distance(arap.at(1e-12), m.V), 1e-9 * d);
  EXPECT_LT(max_distance(arap.at(1 - 1e-12), target), 1e-9 * d);
  EXPECT_TRUE(arap.at(0.5).allFinite());
}

struct TurnCase {
  double degrees;       // the true turn from source to target
  double hint_degrees;  // rotation hint (the ends cannot tell 270 from -90)
  double half_degrees;  // expected turn at t = 0.5
};

class RigidTurn : public ::testing::TestWithParam<TurnCase> {};

TEST_P(RigidTurn, InterpolatesAsARigidRotationWhileTheBlendShrinks) {
  const TurnCase c = GetParam();
  const TriangleMesh m = bar();
  const Eigen::Vector3d axis(0.2, 0.3, 1.0);
  const Eigen::RowVector3d pivot(1.0, 0.5, 0), shift(0.7, -2.0, 1.0);
  const MatrixX3d target = turned(m.V, deg(c.degrees), axis, pivot, shift);
  ArapInterpolationOptions options;
  options.rotation_hint = deg(c.hint_degrees) * axis.normalized();
  const ArapInterpolator arap(m.F, m.V, target, options);
  const double volume = signed_volume(m.V, m.F);
  const Eigen::RowVector3d c0 = weighted_centroid(m.V, m.F, m.V, target);
  const Eigen::RowVector3d c1 = weighted_centroid(target, m.F, m.V, target);
  for (double t : {0.25, 0.5, 0.75}) {
    const MatrixX3d V = arap.at(t);
    // The source turned by t times the turn about its centroid, put on the blended centroid.
    const MatrixX3d expected = turned(m.V, deg(t * 2 * c.half_degrees), axis, c0, (1 - t) * c0 + t * c1 - c0);
    EXPECT_LT(max_distance(V, expected), 1e-6 * diagonal(m.V)) << "t = " << t;
    EXPECT_NEAR(signed_volume(V, m.F) / volume, 1.0, 1e-3) << "t = " << t;
  }
  EXPECT_LT(signed_volume(blend(m.V, target, 0.5), m.F) / volume, 0.75);
}

INSTANTIATE_TEST_SUITE_P(Turns, RigidTurn,
                         ::testing::Values(TurnCase{90, 0, 45}, TurnCase{270, 270, 135}, TurnCase{-200, -200, -100},
                                           TurnCase{270, 0, -45}),  // no hint: the shorter way round
                         [](const ::testing::TestParamInfo<TurnCase>& info) {
                           auto name = [](double d) {
                             return (d < 0 ? "minus" : "") + std::to_string(static_cast<int>(std::abs(d)));
                           };
                           return "by" + name(info.param.degrees) + "hint" + name(info.param.hint_degrees);
                         });

TEST(ArapInterpolator, TwistPastHalfATurnAlongABarDoesNotFlip) {
  const TriangleMesh m = bar(41, 16, 6.0);
  const double twist = deg(270);
  MatrixX3d target = m.V;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const double a = twist * m.V(v, 0) / 6.0;
    target.row(v) = (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()) * m.V.row(v).transpose()).transpose();
  }
  const ArapInterpolator arap(m.F, m.V, target);
  const MatrixX3d V = arap.at(0.5);
  // The angle of the far ring's first vertex about the bar's axis, relative to the near ring's: a
  // consistent log gives half of 270; a per-face shortest log would give -45 at the far end.
  const int far_ring = 40 * 16;
  auto angle_of = [&](int v) {  // about the centre of v's ring
    const Eigen::RowVector2d centre = V.block(v - v % 16, 1, 16, 2).colwise().mean();
    return std::atan2(V(v, 2) - centre[1], V(v, 1) - centre[0]);
  };
  double turn = angle_of(far_ring) - angle_of(0);
  turn = std::remainder(turn, 2 * M_PI);
  EXPECT_NEAR(turn, deg(135), deg(5));
  auto far_radius = [&](const MatrixX3d& X) {
    const auto ring = X.block(far_ring, 1, 16, 2);
    return (ring.rowwise() - ring.colwise().mean()).rowwise().norm().mean();
  };
  // Not exactly 0.5: exp(t log R) tilts the normals of the sheared faces at large angles (the half
  // twist's rotations are not exactly half of the logs), and the fit narrows the far end by ~10 %.
  EXPECT_GT(far_radius(V), 0.85 * 0.5);
  EXPECT_LT(far_radius(blend(m.V, target, 0.5)), 0.75 * 0.5);  // (v + R(270) v) / 2 collapses the ring
  const double v0 = signed_volume(m.V, m.F), v1 = signed_volume(target, m.F);
  EXPECT_NEAR(signed_volume(V, m.F) / (0.5 * (v0 + v1)), 1.0, 0.02);
  EXPECT_LT(signed_volume(blend(m.V, target, 0.5), m.F) / (0.5 * (v0 + v1)), 0.9);
}

TEST(ArapInterpolator, UniformScaleStaysAScaleWithTheBlendedVolume) {
  // Every face's stretch is the same in-plane scale s = 2, so the fit alone is the sphere scaled by
  // (1 - t) + t s, whose volume (1 + t)^3 is 25 % under the blend (1 - t) + t s^3 at t = 0.5. The
  // default scales it on to the blended volume about the centre, so it stays a sphere.
  const TriangleMesh m = test::icosphere(3);
  const Eigen::RowVector3d centre(0.5, -1, 2);
  const MatrixX3d source = m.V.rowwise() + centre;
  const MatrixX3d target = (2.0 * m.V).rowwise() + centre;
  ArapInterpolationOptions unscaled_options;
  unscaled_options.keep_blended_volume = false;
  const ArapInterpolator arap(m.F, source, target), unscaled(m.F, source, target, unscaled_options);
  EXPECT_EQ(arap.at(0.0), source);
  EXPECT_EQ(arap.at(1.0), target);
  const double volume = signed_volume(source, m.F);
  for (double t : {0.25, 0.5, 0.75}) {
    const double blended = (1 - t) + 8 * t;
    const MatrixX3d V = arap.at(t);
    EXPECT_NEAR(signed_volume(V, m.F) / volume, blended, 1e-9 * blended) << "t = " << t;
    const MatrixX3d sphere = (std::cbrt(blended) * m.V).rowwise() + centre;
    EXPECT_LT(max_distance(V, sphere), 1e-6 * diagonal(source)) << "t = " << t;
    const MatrixX3d W = unscaled.at(t);
    EXPECT_LT(max_distance(W, blend(source, target, t)), 1e-6 * diagonal(source)) << "t = " << t;
    EXPECT_NEAR(signed_volume(W, m.F) / volume, std::pow(1 + t, 3), 1e-6) << "t = " << t;
  }
}

TEST(ArapInterpolator, EachClosedPieceFollowsItsOwnBlendedVolume) {
  // Two spheres in one mesh: the first grows to three times its size, the second turns rigidly. One
  // scale for the whole mesh would either leave the first short or swell the second.
  const TriangleMesh m = test::two_icospheres(2);
  const Eigen::Index half = m.V.rows() / 2;
  const MatrixX3i F0 = m.F.topRows(m.F.rows() / 2), F1 = m.F.bottomRows(m.F.rows() / 2);
  ASSERT_LT(F0.maxCoeff(), half);
  ASSERT_GE(F1.minCoeff(), half);
  MatrixX3d target = m.V;
  target.topRows(half) *= 3.0;
  const Eigen::RowVector3d second_centre = m.V.bottomRows(m.V.rows() - half).colwise().mean();
  target.bottomRows(m.V.rows() - half) =
      turned(m.V.bottomRows(m.V.rows() - half), deg(80), {1, 1, 0}, second_centre, {0, 1, 0});
  const ArapInterpolator arap(m.F, m.V, target);
  const double first = signed_volume(m.V, F0), second = signed_volume(m.V, F1);
  for (double t : {0.25, 0.5, 0.75}) {
    const MatrixX3d V = arap.at(t);
    const double wanted = (1 - t) * first + t * 27 * first;
    EXPECT_NEAR(signed_volume(V, F0), wanted, 1e-9 * wanted) << "t = " << t;
    EXPECT_NEAR(signed_volume(V, F1), second, 1e-6 * second) << "t = " << t;
  }
}

TEST(ArapInterpolator, PiecesWithABoundaryAreLeftAsSolved) {
  // A disk encloses no volume: the default must not touch it.
  const TriangleMesh m = test::disk_grid(12);
  MatrixX3d target = 1.5 * m.V;
  target.col(2) += m.V.col(0).array().square().matrix();
  ArapInterpolationOptions unscaled;
  unscaled.keep_blended_volume = false;
  const ArapInterpolator a(m.F, m.V, target), b(m.F, m.V, target, unscaled);
  for (double t : {0.25, 0.5, 0.75}) EXPECT_EQ(a.at(t), b.at(t)) << "t = " << t;
}

TEST(ArapInterpolator, AClosedPieceBesideAnOpenOneGetsItsVolumeAndTheOpenOneIsLeft) {
  TriangleMesh disk = test::disk_grid(8);
  disk.V.col(0).array() += 4.0;
  const TriangleMesh m = test::concatenate(test::icosphere(2), disk);
  const Eigen::Index sphere_vertices = test::icosphere(2).V.rows();
  MatrixX3d target = m.V;
  target.topRows(sphere_vertices) *= 2.0;
  target.bottomRows(m.V.rows() - sphere_vertices).col(2) += disk.V.col(1).array().square().matrix();
  ArapInterpolationOptions unscaled_options;
  unscaled_options.keep_blended_volume = false;
  const ArapInterpolator arap(m.F, m.V, target), unscaled(m.F, m.V, target, unscaled_options);
  const MatrixX3i sphere_faces = m.F.topRows(test::icosphere(2).F.rows());
  const double v0 = signed_volume(m.V, sphere_faces);
  const MatrixX3d V = arap.at(0.5), W = unscaled.at(0.5);
  EXPECT_NEAR(signed_volume(V, sphere_faces) / (4.5 * v0), 1.0, 1e-9);
  EXPECT_EQ(V.bottomRows(m.V.rows() - sphere_vertices), W.bottomRows(m.V.rows() - sphere_vertices));
}

TEST(ArapInterpolator, RealMeshStretchedAndTurnedKeepsTheBlendedVolume) {
  // The cow stretched along its length, flattened across it and turned: a change of shape the fit
  // does not follow in volume, while the default lands on the blend and keeps its position.
  const TriangleMesh m = test::load_real_mesh("cow");
  MatrixX3d stretched = m.V;
  stretched.col(0) *= 1.8;
  stretched.col(1) *= 0.7;
  const MatrixX3d target = turned(stretched, deg(70), {0, 1, 1}, m.V.colwise().mean());
  ArapInterpolationOptions unscaled_options;
  unscaled_options.keep_blended_volume = false;
  const ArapInterpolator arap(m.F, m.V, target), unscaled(m.F, m.V, target, unscaled_options);
  const double v0 = signed_volume(m.V, m.F), v1 = signed_volume(target, m.F);
  const MatrixX3d V = arap.at(0.5), W = unscaled.at(0.5);
  const double wanted = 0.5 * (v0 + v1);
  EXPECT_NEAR(signed_volume(V, m.F) / wanted, 1.0, 1e-9);
  EXPECT_GT(std::abs(signed_volume(W, m.F) / wanted - 1), 1e-3);  // there was something to correct
  const Eigen::RowVector3d c =
      0.5 * (weighted_centroid(m.V, m.F, m.V, target) + weighted_centroid(target, m.F, m.V, target));
  EXPECT_LT((weighted_centroid(V, m.F, m.V, target) - c).norm(), 1e-9 * diagonal(m.V));
  EXPECT_EQ(arap.at(0.0), m.V);
  EXPECT_EQ(arap.at(1.0), target);
}

TEST(ArapInterpolator, ARoughTargetTurnedRigidlyIsTurnedWhileItsRoughnessIsBlended) {
  // The target is the sphere turned by 120 degrees and made rough (each vertex moved along its radius by
  // up to half an edge), so that its faces' own rotations scatter by tens of degrees about the turn, as
  // they do between real shapes. The in-between wanted is the turn by 60 degrees of the source blended
  // with the target turned back: the roughness faded in, the turn followed.
  const TriangleMesh m = test::icosphere(4);
  const double edge = (m.V.row(m.F(0, 0)) - m.V.row(m.F(0, 1))).norm();
  MatrixX3d rough = m.V;
  std::uint32_t state = 12345;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    state = state * 1664525u + 1013904223u;
    const double u = static_cast<double>(state >> 8) / static_cast<double>(1u << 24) - 0.5;  // [-0.5, 0.5)
    rough.row(v) *= 1.0 + u * edge;
  }
  const Eigen::Vector3d axis(1, 2, -1);
  const Eigen::RowVector3d origin = Eigen::RowVector3d::Zero();
  const MatrixX3d target = turned(rough, deg(120), axis, origin);
  const MatrixX3d wanted = turned(blend(m.V, rough, 0.5), deg(60), axis, origin);
  ArapInterpolationOptions per_face;
  per_face.rotation_smoothing = 0;
  const ArapInterpolator smooth(m.F, m.V, target), own(m.F, m.V, target, per_face);
  // Measured: 0.017 edges with the smoothed field, 0.26 with each face's own rotation.
  EXPECT_LT(max_distance(smooth.at(0.5), wanted), 0.05 * edge);
  EXPECT_GT(max_distance(own.at(0.5), wanted), 0.1 * edge);  // the case needs the smoothing
}

TEST(ArapInterpolator, ZeroAreaFacesGiveNoNaN) {
  TriangleMesh m = test::icosphere(2);
  // Face 0 flattened onto one of its edges in both shapes, face 5 in the target only, and a face with a
  // repeated corner added.
  m.V.row(m.F(0, 2)) = 0.5 * (m.V.row(m.F(0, 0)) + m.V.row(m.F(0, 1)));
  MatrixX3d target = turned(m.V, deg(60), {0, 0, 1}, {0, 0, 0}) * 1.5;
  target.row(m.F(5, 2)) = 0.5 * (target.row(m.F(5, 0)) + target.row(m.F(5, 1)));
  MatrixX3i F(m.F.rows() + 1, 3);
  F << m.F, Eigen::RowVector3i(m.F(7, 0), m.F(7, 0), m.F(7, 1));
  const ArapInterpolator arap(F, m.V, target);
  EXPECT_GE(arap.degenerate_faces(), 2);
  for (double t : {1e-9, 0.25, 0.5, 0.75, 1 - 1e-9}) EXPECT_TRUE(arap.at(t).allFinite()) << "t = " << t;
  EXPECT_LT(max_distance(arap.at(1e-12), m.V), 1e-9 * diagonal(m.V));
}

TEST(ArapInterpolator, OpenDiskBendsIsometricallyAndItsCentroidFollowsTheBlend) {
  TriangleMesh m = test::disk_grid(16);
  m.V.col(2).setZero();  // flat, so that rolling it up is an isometry
  // The grid rolled up about the y axis: a bend of 180 degrees across its width.
  MatrixX3d target = m.V;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const double a = M_PI * (m.V(v, 0) + 1) / 2, r = 2 / M_PI;
    target.row(v) << r * std::sin(a), m.V(v, 1), m.V(v, 2) + r * (1 - std::cos(a));
  }
  const ArapInterpolator arap(m.F, m.V, target);
  auto edge_error = [&](const MatrixX3d& V) {
    double sum = 0;
    for (Eigen::Index f = 0; f < m.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = m.F(f, k), b = m.F(f, (k + 1) % 3);
        sum += std::abs((V.row(a) - V.row(b)).norm() / (m.V.row(a) - m.V.row(b)).norm() - 1);
      }
    return sum / (3 * m.F.rows());
  };
  for (double t : {0.25, 0.5, 0.75}) {
    const MatrixX3d V = arap.at(t);
    ASSERT_TRUE(V.allFinite());
    const Eigen::RowVector3d expected =
        (1 - t) * weighted_centroid(m.V, m.F, m.V, target) + t * weighted_centroid(target, m.F, m.V, target);
    EXPECT_LT((weighted_centroid(V, m.F, m.V, target) - expected).norm(), 1e-9 * diagonal(m.V)) << "t = " << t;
    EXPECT_LT(edge_error(V), 0.01) << "t = " << t;
    EXPECT_LT(edge_error(V), edge_error(blend(m.V, target, t)) / 3) << "t = " << t;
  }
}

TEST(ArapInterpolator, RealMeshTurnedRigidlyStaysRigid) {
  const TriangleMesh m = test::load_real_mesh("cow");
  const Eigen::Vector3d axis(1, -1, 2);
  const MatrixX3d target = turned(m.V, deg(120), axis, m.V.colwise().mean());
  const ArapInterpolator arap(m.F, m.V, target);
  const Eigen::RowVector3d c0 = weighted_centroid(m.V, m.F, m.V, target);
  const Eigen::RowVector3d c1 = weighted_centroid(target, m.F, m.V, target);
  const MatrixX3d expected = turned(m.V, deg(60), axis, c0, 0.5 * (c1 - c0));
  EXPECT_LT(max_distance(arap.at(0.5), expected), 1e-6 * diagonal(m.V));
}

TEST(ArapInterpolator, BothSolversGiveTheSameFrames) {
  const TriangleMesh m = test::bumpy_ellipsoid(3);
  const MatrixX3d target = turned(m.V, deg(100), {0, 1, 1}, {0, 0, 0}) * 0.7;
  ArapInterpolationOptions ldlt;
  ldlt.solver = PoissonSolver::kSimplicialLDLT;
  ArapInterpolationOptions cholmod;
  cholmod.solver = PoissonSolver::kCholmod;
  const ArapInterpolator a(m.F, m.V, target, ldlt), b(m.F, m.V, target, cholmod);
  EXPECT_EQ(a.solver(), PoissonSolver::kSimplicialLDLT);
  EXPECT_LT(max_distance(a.at(0.4), b.at(0.4)), 1e-9 * diagonal(m.V));
}

TEST(ArapInterpolator, BadInputAndCancelThrow) {
  const TriangleMesh m = test::icosphere(1);
  EXPECT_THROW(ArapInterpolator(m.F, m.V, m.V.topRows(5)), InvalidMeshError);
  MatrixX3i F = m.F;
  F(0, 0) = static_cast<int>(m.V.rows());
  EXPECT_THROW(ArapInterpolator(F, m.V, m.V), InvalidMeshError);
  for (double smoothing : {-0.1, std::nan("")}) {
    ArapInterpolationOptions bad;
    bad.rotation_smoothing = smoothing;
    EXPECT_THROW(ArapInterpolator(m.F, m.V, m.V, bad), Error) << smoothing;
  }
  ArapInterpolationOptions options;
  std::vector<double> seen;
  options.progress = [&](double fraction) {
    seen.push_back(fraction);
    return fraction < 0.3;
  };
  EXPECT_THROW(ArapInterpolator(m.F, m.V, m.V, options), CancelledError);
  ASSERT_FALSE(seen.empty());
  EXPECT_LE(seen.back(), 0.4);
}

}  // namespace
}  // namespace meshmorph
