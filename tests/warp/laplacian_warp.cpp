// Tests of meshmorph/warp/laplacian_warp.h: handles reach their positions (exactly for UFLC and TLC,
// nearly for the classical soft constraints with a large weight), no motion gives the input back, a
// translation of every handle translates the mesh, and bad handles are refused.

#include "meshmorph/warp/laplacian_warp.h"

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "meshmorph/error.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

constexpr std::array<LaplacianVariant, 3> kVariants = {LaplacianVariant::kClassical, LaplacianVariant::kUflc,
                                                       LaplacianVariant::kTlc};

// The boundary ring of disk_grid(n) plus a vertex near the middle, and the middle one's row.
std::vector<int> grid_handles(int n, int& middle) {
  std::vector<int> handles;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      if (i == 0 || j == 0 || i == n || j == n) handles.push_back(j * (n + 1) + i);
  middle = static_cast<int>(handles.size());
  handles.push_back((n / 2) * (n + 1) + n / 2);
  return handles;
}

MatrixX3d positions_of(const MatrixX3d& V, const std::vector<int>& handles) {
  MatrixX3d out(static_cast<Eigen::Index>(handles.size()), 3);
  for (std::size_t k = 0; k < handles.size(); ++k) out.row(static_cast<Eigen::Index>(k)) = V.row(handles[k]);
  return out;
}

TEST(LaplacianWarp, HandlesReachTheirPositions) {
  const TriangleMesh grid = test::disk_grid(10);
  int middle = 0;
  const std::vector<int> handles = grid_handles(10, middle);
  MatrixX3d goals = positions_of(grid.V, handles);
  goals.row(middle) += Eigen::RowVector3d(0.2, -0.1, 0.3);
  for (const LaplacianVariant variant : kVariants) {
    SCOPED_TRACE(to_string(variant));
    const bool soft = variant == LaplacianVariant::kClassical;
    const MatrixX3d X = laplacian_warp(grid.V, grid.F, handles, goals, variant, soft ? 1e4 : 1.0);
    ASSERT_EQ(X.rows(), grid.V.rows());
    const double gap = (positions_of(X, handles) - goals).cwiseAbs().maxCoeff();
    if (soft)
      EXPECT_LT(gap, 1e-6);
    else
      EXPECT_EQ(gap, 0.0);  // hard constraints: copied, not solved for
    // The free vertices moved too, toward the handle.
    const int next = handles[middle] + 1;
    EXPECT_GT((X.row(next) - grid.V.row(next)).norm(), 1e-3);
  }
}

TEST(LaplacianWarp, SoftConstraintsMissByLessAsTheWeightGrows) {
  const TriangleMesh grid = test::disk_grid(10);
  int middle = 0;
  const std::vector<int> handles = grid_handles(10, middle);
  MatrixX3d goals = positions_of(grid.V, handles);
  goals.row(middle) += Eigen::RowVector3d(0.3, 0.0, 0.0);
  double previous = 1e300;
  for (const double weight : {0.1, 1.0, 10.0, 100.0}) {
    const MatrixX3d X = laplacian_warp(grid.V, grid.F, handles, goals, LaplacianVariant::kClassical, weight);
    const double miss = (X.row(handles[middle]) - goals.row(middle)).norm();
    EXPECT_LT(miss, previous) << "weight " << weight;
    EXPECT_GT(miss, 0.0);  // soft: never exact
    previous = miss;
  }
}

TEST(LaplacianWarp, NoMotionGivesTheInputBack) {
  for (const TriangleMesh& mesh : {test::disk_grid(8), test::icosphere(2)}) {
    const std::vector<int> handles = {0, 5, 17, 30};
    const MatrixX3d goals = positions_of(mesh.V, handles);
    for (const LaplacianVariant variant : kVariants) {
      SCOPED_TRACE(to_string(variant));
      const MatrixX3d X = laplacian_warp(mesh.V, mesh.F, handles, goals, variant);
      EXPECT_LT((X - mesh.V).cwiseAbs().maxCoeff(), 1e-10);
    }
  }
}

TEST(LaplacianWarp, TranslatingEveryHandleTranslatesTheMesh) {
  const Eigen::RowVector3d shift(0.7, -1.3, 2.1);
  for (const TriangleMesh& mesh : {test::disk_grid(8), test::icosphere(2)}) {
    const std::vector<int> handles = {1, 7, 22, 40, 41};
    const MatrixX3d goals = positions_of(mesh.V, handles).rowwise() + shift;
    for (const LaplacianVariant variant : kVariants) {
      SCOPED_TRACE(to_string(variant));
      const MatrixX3d X = laplacian_warp(mesh.V, mesh.F, handles, goals, variant);
      EXPECT_LT(((X.rowwise() - shift) - mesh.V).cwiseAbs().maxCoeff(), 1e-10);
    }
  }
}

TEST(LaplacianWarp, APlanarMeshStaysPlanar) {
  TriangleMesh grid = test::disk_grid(8);
  grid.V.col(2).setZero();
  int middle = 0;
  const std::vector<int> handles = grid_handles(8, middle);
  MatrixX3d goals = positions_of(grid.V, handles);
  goals.row(middle) += Eigen::RowVector3d(0.1, 0.2, 0.0);
  for (const LaplacianVariant variant : kVariants)
    EXPECT_EQ(laplacian_warp(grid.V, grid.F, handles, goals, variant).col(2).cwiseAbs().maxCoeff(), 0.0);
}

TEST(LaplacianWarp, RefusesBadHandles) {
  const TriangleMesh mesh = test::icosphere(1);
  const MatrixX3d one = mesh.V.topRows(1), two = mesh.V.topRows(2);
  EXPECT_THROW(laplacian_warp(mesh.V, mesh.F, {}, mesh.V.topRows(0), LaplacianVariant::kUflc), Error);
  EXPECT_THROW(laplacian_warp(mesh.V, mesh.F, {999}, one, LaplacianVariant::kUflc), Error);
  EXPECT_THROW(laplacian_warp(mesh.V, mesh.F, {3, 3}, two, LaplacianVariant::kTlc), Error);
  EXPECT_THROW(laplacian_warp(mesh.V, mesh.F, {3}, two, LaplacianVariant::kClassical), Error);
  EXPECT_THROW(laplacian_warp(mesh.V, mesh.F, {3}, one, LaplacianVariant::kClassical, 0.0), Error);
  // Two spheres, a handle on one only: the other's position is undetermined.
  const TriangleMesh pair = test::two_icospheres(1);
  EXPECT_THROW(laplacian_warp(pair.V, pair.F, {0}, pair.V.topRows(1), LaplacianVariant::kUflc), Error);
}

}  // namespace
}  // namespace meshmorph
