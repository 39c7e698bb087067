// The common method when the landmarks' pull stalls from the source's side (issue 11's ground-truth
// bed: the cow against itself twisted and bent, 50 landmarks of the known correspondence). The pull
// gives up after 340 steps starting from the cow's side and succeeds from the deformed copy's, so the
// triangulation is built the other way round and handed back with source and target in their places.
// A long test (label "long"): the stalled attempt takes 20-50 s.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>
#include <random>
#include <vector>

#include "meshmorph/metamesh/surface_distance.h"
#include "meshmorph/morph/morph.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

// The bench's deformation (native/bench/bench_ground_truth.cpp): in the mesh's principal frame, a twist
// about the longest axis by up to 20 degrees at its ends and a bend across it of a tenth of its half length.
MatrixX3d twisted_and_bent(const MatrixX3d& V) {
  const Eigen::RowVector3d centre = V.colwise().mean();
  const MatrixX3d C = V.rowwise() - centre;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C.transpose() * C);
  Eigen::Matrix3d frame = eig.eigenvectors().rowwise().reverse();
  if (frame.determinant() < 0) frame.col(2) *= -1;
  const MatrixX3d Q = C * frame;
  const double half = 0.5 * (Q.col(0).maxCoeff() - Q.col(0).minCoeff()), twist = 20 * M_PI / 180;
  MatrixX3d out(V.rows(), 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const double s = Q(i, 0) / half, a = twist * s;
    const Eigen::RowVector3d q(Q(i, 0), std::cos(a) * Q(i, 1) - std::sin(a) * Q(i, 2) + 0.1 * half * s * s,
                               std::sin(a) * Q(i, 1) + std::cos(a) * Q(i, 2));
    out.row(i) = q * frame.transpose() + centre;
  }
  return out;
}

double largest_distance(const MatrixX3d& points, const TriangleMesh& surface) {
  const SurfaceDistanceField distance(surface.V, surface.F);
  double worst = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) worst = std::max(worst, distance(points.row(i).transpose()));
  return worst;
}

TEST(PullFromTheOtherSide, TheGroundTruthCowWithFiftyLandmarksMorphsWithEachShapeOnItsOwnInput) {
  const TriangleMesh cow = test::load_real_mesh("cow");
  const TriangleMesh deformed{twisted_and_bent(cow.V), cow.F};
  std::vector<int> order(static_cast<std::size_t>(cow.V.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 random(1);
  std::shuffle(order.begin(), order.end(), random);
  std::vector<FeaturePair> pairs;
  for (std::size_t k = 0; k < 50; ++k) pairs.push_back({order[k], order[k], ""});
  MorphOptions options;
  options.method = MorphMethod::kCommon;
  const MorphResult r = morph(cow.V, cow.F, deformed.V, deformed.F, pairs, options);
  const CommonTriangulationReport& c = r.report.correspondence.value();
  std::cout << "started on the target: " << c.started_on_target << ", " << r.source.rows() << " vertices\n";
  EXPECT_TRUE(c.fold_free_source);
  EXPECT_TRUE(c.fold_free_target);
  EXPECT_EQ(r.report.landmark_gap, 0.0);
  // t = 0 on the cow and t = 1 on its deformed copy, each within the tolerance (0.25 % of the
  // diagonal, with room for rounding); the two surfaces are up to ~10 % apart, so exchanged ends fail.
  const double diagonal = (cow.V.colwise().maxCoeff() - cow.V.colwise().minCoeff()).norm();
  EXPECT_LT(largest_distance(r.source, cow), 0.0026 * diagonal);
  EXPECT_LT(largest_distance(r.target, deformed), 0.0026 * diagonal);
  EXPECT_GT(largest_distance(r.source, deformed), 0.01 * diagonal);  // the test can tell the two apart
}

}  // namespace
}  // namespace meshmorph
