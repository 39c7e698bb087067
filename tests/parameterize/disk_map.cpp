// Tests of meshmorph/parameterize/disk_map.h: convex-combination maps are embeddings, the boundary
// sits on the unit circle by chord length, ELRP's interior vertices are length-weighted averages.

#include "meshmorph/parameterize/disk_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "meshmorph/error.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

double signed_area(const MatrixX2d& uv, int a, int b, int c) {
  const Eigen::Vector2d e0 = uv.row(b) - uv.row(a), e1 = uv.row(c) - uv.row(a);
  return 0.5 * (e0.x() * e1.y() - e0.y() * e1.x());
}

TEST(DiskMap, GridMapsWithoutFlipsAndBoundaryOnTheCircle) {
  const TriangleMesh grid = test::disk_grid(12);
  for (const DiskWeights w : {DiskWeights::kElrp, DiskWeights::kTutte, DiskWeights::kMeanValue, DiskWeights::kHarmonic}) {
    const DiskMap map = map_to_disk(grid.V, grid.F, w);
    EXPECT_EQ(map.flipped_faces, 0u);
    EXPECT_EQ(map.degenerate_faces, 0u);
    EXPECT_EQ(map.boundary.size(), 48u);
    for (const int v : map.boundary) EXPECT_NEAR(map.uv.row(v).norm(), 1.0, 1e-12);
    double total = 0;
    for (Eigen::Index f = 0; f < grid.F.rows(); ++f) {
      const double a = signed_area(map.uv, grid.F(f, 0), grid.F(f, 1), grid.F(f, 2));
      EXPECT_GT(a, 0.0);
      total += a;
    }
    EXPECT_LT(total, M_PI);  // an inscribed polygon
    EXPECT_GT(total, 0.95 * M_PI);
  }
}

TEST(DiskMap, BoundaryAnglesFollowChordLengths) {
  const TriangleMesh grid = test::disk_grid(6);
  const DiskMap map = map_to_disk(grid.V, grid.F, DiskWeights::kElrp);
  const auto& loop = map.boundary;
  double perimeter = 0;
  std::vector<double> chord(loop.size());
  for (std::size_t k = 0; k < loop.size(); ++k) {
    chord[k] = (grid.V.row(loop[(k + 1) % loop.size()]) - grid.V.row(loop[k])).norm();
    perimeter += chord[k];
  }
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const Eigen::Vector2d a = map.uv.row(loop[k]), b = map.uv.row(loop[(k + 1) % loop.size()]);
    const double step = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
    EXPECT_NEAR(step, 2 * M_PI * chord[k] / perimeter, 1e-12);  // IV.42-43
  }
}

TEST(DiskMap, ElrpInteriorVerticesAreLengthWeightedAverages) {
  const TriangleMesh grid = test::disk_grid(8);
  const DiskMap map = map_to_disk(grid.V, grid.F, DiskWeights::kElrp);
  std::set<int> boundary(map.boundary.begin(), map.boundary.end());
  std::map<int, std::set<int>> ring;
  for (Eigen::Index f = 0; f < grid.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      ring[grid.F(f, k)].insert(grid.F(f, (k + 1) % 3));
      ring[grid.F(f, k)].insert(grid.F(f, (k + 2) % 3));
    }
  for (const auto& [i, neighbours] : ring) {
    if (boundary.count(i)) continue;
    Eigen::RowVector2d sum = Eigen::RowVector2d::Zero();
    double weight = 0;
    for (const int j : neighbours) {
      const double l = (grid.V.row(i) - grid.V.row(j)).norm();
      sum += l * map.uv.row(j);
      weight += l;
    }
    EXPECT_LT((map.uv.row(i) - sum / weight).norm(), 1e-12) << "vertex " << i;  // IV.44
  }
}

TEST(DiskMap, RealDisksNeverFoldWithPositiveWeights) {
  for (const char* name : {"mushroom", "mannequin-devil", "three_peaks"}) {
    const TriangleMesh mesh = test::load_real_mesh(name);
    for (const DiskWeights w : {DiskWeights::kElrp, DiskWeights::kTutte, DiskWeights::kMeanValue}) {
      const DiskMap map = map_to_disk(mesh.V, mesh.F, w);
      EXPECT_EQ(map.flipped_faces, 0u) << name;
      EXPECT_EQ(map.degenerate_faces, 0u) << name;
    }
  }
  // Cotangent weights turn negative on obtuse triangles: the baseline folds here, and says so.
  const TriangleMesh peaks = test::load_real_mesh("three_peaks");
  EXPECT_GT(map_to_disk(peaks.V, peaks.F, DiskWeights::kHarmonic).flipped_faces, 0u);
}

TEST(DiskMap, RejectsClosedMeshesAndTwoHoles) {
  const TriangleMesh sphere = test::icosphere(1);
  EXPECT_THROW(map_to_disk(sphere.V, sphere.F), InvalidMeshError);
  const TriangleMesh ring = test::annulus();
  EXPECT_THROW(map_to_disk(ring.V, ring.F), InvalidMeshError);
}

}  // namespace
}  // namespace meshmorph
