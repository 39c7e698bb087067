// Tests of meshmorph/morph/morph.h on the disk domain: morphs between real disk-like meshes of the
// libcgal-demo data (two different ones; one and a differently triangulated version of itself; one and a
// generated disk), with feature pairs on the boundary and inside. In both shapes the metamesh must be a
// valid disk; at t = 1 it must be the target; at t = 0 the metamesh vertex of every target feature must
// sit on the source feature; and the metamesh's boundary must lie on each input's boundary.

#include "meshmorph/morph/morph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "meshmorph/error.h"
#include "meshmorph/metamesh/surface_distance.h"
#include "meshmorph/parameterize/disk_map.h"
#include "meshmorph/simplify/simplify.h"
#include "meshmorph/validate/validate_mesh.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

double diagonal(const MatrixX3d& V) { return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(); }

// The edges that only one face uses, each as (from, to).
std::vector<std::pair<int, int>> boundary_edges(const MatrixX3i& F) {
  std::map<std::pair<int, int>, int> count;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<std::pair<int, int>> out;
  for (const auto& [edge, n] : count)
    if (n == 1) out.push_back(edge);
  return out;
}

double distance_to_segment(const Eigen::RowVector3d& p, const Eigen::RowVector3d& a, const Eigen::RowVector3d& b) {
  const Eigen::RowVector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// The largest distance from a boundary vertex of (P, F) to the boundary polyline of (V, G).
double boundary_to_boundary(const MatrixX3d& P, const MatrixX3i& F, const MatrixX3d& V, const MatrixX3i& G) {
  const auto polyline = boundary_edges(G);
  double worst = 0;
  for (const auto& [a, b] : boundary_edges(F))
    for (const int v : {a, b}) {
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& [c, d] : polyline) nearest = std::min(nearest, distance_to_segment(P.row(v), V.row(c), V.row(d)));
      worst = std::max(worst, nearest);
    }
  return worst;
}

// The vertex of `map` nearest the point (u, v) of the disk, among boundary or interior vertices.
int nearest_on_map(const DiskMap& map, double u, double v, bool on_boundary) {
  std::vector<char> is_boundary(static_cast<std::size_t>(map.uv.rows()), 0);
  for (const int b : map.boundary) is_boundary[b] = 1;
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < map.uv.rows(); ++i) {
    if (static_cast<bool>(is_boundary[i]) != on_boundary) continue;
    const double d = (map.uv.row(i) - Eigen::RowVector2d(u, v)).norm();
    if (d < best_distance) best_distance = d, best = static_cast<int>(i);
  }
  return best;
}

// Feature pairs that are consistent by construction: three on the boundary (the boundary vertices of
// the two ELRP maps nearest the angles 0, 120 and 240 degrees) and two inside (the interior vertices
// nearest two points of the disk). They need not match semantically; they test the mechanism.
std::vector<FeaturePair> pairs_by_map_position(const TriangleMesh& source, const TriangleMesh& target) {
  const DiskMap s = map_to_disk(source.V, source.F), t = map_to_disk(target.V, target.F);
  std::vector<FeaturePair> pairs;
  for (int k = 0; k < 3; ++k) {
    const double angle = 2 * M_PI * k / 3;
    pairs.push_back({nearest_on_map(s, std::cos(angle), std::sin(angle), true),
                     nearest_on_map(t, std::cos(angle), std::sin(angle), true), "rim " + std::to_string(k)});
  }
  pairs.push_back({nearest_on_map(s, 0.3, 0.15, false), nearest_on_map(t, 0.3, 0.15, false), "inside 0"});
  pairs.push_back({nearest_on_map(s, -0.25, -0.3, false), nearest_on_map(t, -0.25, -0.3, false), "inside 1"});
  return pairs;
}

void expect_valid_disk(const MatrixX3d& V, const MatrixX3i& F, const char* shape) {
  const MeshReport r = validate_mesh(V, F);
  EXPECT_EQ(r.topology, Topology::kDisk) << shape << ": " << to_string(r.topology);
  EXPECT_EQ(r.boundary_loops, 1u) << shape;
  EXPECT_EQ(r.degenerate_faces, 0u) << shape;
  EXPECT_TRUE(r.consistently_oriented) << shape;
  EXPECT_TRUE(r.manifold) << shape;
}

// Everything this file asks of a disk morph by the thesis method (the pseudo-metamesh: t = 1 is the
// target exactly; the common method's disks are tested in tests/correspond).
void expect_disk_morph(const TriangleMesh& source, const TriangleMesh& target, const std::vector<FeaturePair>& pairs) {
  ASSERT_EQ(validate_mesh(source.V, source.F).topology, Topology::kDisk);
  ASSERT_EQ(validate_mesh(target.V, target.F).topology, Topology::kDisk);
  MorphOptions thesis;
  thesis.method = MorphMethod::kThesis;
  const MorphResult m = morph(source.V, source.F, target.V, target.F, pairs, thesis);
  EXPECT_EQ(m.report.domain, Topology::kDisk);
  ASSERT_EQ(m.source.rows(), m.target.rows());

  expect_valid_disk(m.source, m.F, "t = 0");
  expect_valid_disk(m.target, m.F, "t = 1");

  // t = 0 approximates the source within half a percent of its diagonal (the bound).
  EXPECT_LT(m.report.source_hausdorff_percent, 0.5);

  // t = 1 reproduces the target: its vertices and points on its edges, so the distance is round-off.
  EXPECT_LT(hausdorff_percent(m.target, m.F, target.V, target.F), 1e-6);
  EXPECT_LT(m.report.target_hausdorff_percent, 1e-6);

  // Features correspond: the metamesh vertex at a target feature (t = 1) lies on the source feature at
  // t = 0, within 0.1 % of the source's diagonal.
  const double ds = diagonal(source.V), dt = diagonal(target.V);
  for (const FeaturePair& p : pairs) {
    Eigen::Index v = 0;
    const double off_target = (m.target.rowwise() - target.V.row(p.target)).rowwise().norm().minCoeff(&v);
    EXPECT_LT(off_target, 1e-12 * dt) << p.name << ": no metamesh vertex at the target feature";
    EXPECT_LT((m.source.row(v) - source.V.row(p.source)).norm(), 1e-3 * ds) << p.name;
  }

  // Boundary vertices stay on the boundary: the metamesh's rim lies on the source's rim at t = 0 and on
  // the target's at t = 1.
  EXPECT_LT(boundary_to_boundary(m.source, m.F, source.V, source.F), 1e-9 * ds);
  EXPECT_LT(boundary_to_boundary(m.target, m.F, target.V, target.F), 1e-9 * dt);
}

TEST(MorphDisk, TwoRealDisks) {
  const TriangleMesh nefertiti = test::load_real_mesh("nefertiti");
  const TriangleMesh mushroom = test::load_real_mesh("mushroom");
  expect_disk_morph(nefertiti, mushroom, pairs_by_map_position(nefertiti, mushroom));
}

TEST(MorphDisk, RealDiskToItsSimplification) {
  // The same surface in another triangulation: lion-head decimated to a quarter of its vertices.
  const TriangleMesh lion = test::load_real_mesh("lion-head");
  SimplifyOptions options;
  options.target_vertices = static_cast<std::size_t>(lion.V.rows() / 4);
  const TriangleMesh coarse = simplify(lion.V, lion.F, options).mesh;
  ASSERT_LT(coarse.V.rows(), lion.V.rows());
  expect_disk_morph(lion, coarse, pairs_by_map_position(lion, coarse));
  expect_disk_morph(coarse, lion, pairs_by_map_position(coarse, lion));
}

// Rims of very different fineness (nefertiti has 299 vertices, lion-head 8,356; mannequin-devil's
// rim is another polygon again): the metamesh's rim must still lie on both rims without flat faces.
TEST(MorphDisk, RealDisksWithVeryDifferentRims) {
  const TriangleMesh nefertiti = test::load_real_mesh("nefertiti");
  const TriangleMesh lion = test::load_real_mesh("lion-head");
  const TriangleMesh devil = test::load_real_mesh("mannequin-devil");
  expect_disk_morph(nefertiti, lion, pairs_by_map_position(nefertiti, lion));
  expect_disk_morph(lion, devil, pairs_by_map_position(lion, devil));
}

// The bench's automatic pairs for lion-head -> mannequin-devil. The source's map is so much denser than
// the target's in places that closing T-junctions on short edges left slivers along one long edge,
// whose far centroid no split reached (H0 0.654 %) until the closure split longest edges too.
TEST(MorphDisk, LionHeadToMannequinDevilWithTheBenchsPairs) {
  const TriangleMesh lion = test::load_real_mesh("lion-head");
  const TriangleMesh devil = test::load_real_mesh("mannequin-devil");
  expect_disk_morph(lion, devil, {{2134, 12457, "-x"}, {7276, 6190, "+z"}});
}

// A rim feature paired with an inner one would pull the rim off the circle: refused, naming the pair.
TEST(MorphDisk, ARimFeatureMustPairWithARimFeature) {
  const TriangleMesh mushroom = test::load_real_mesh("mushroom");
  const TriangleMesh grid = test::disk_grid(24);
  const DiskMap s = map_to_disk(mushroom.V, mushroom.F), t = map_to_disk(grid.V, grid.F);
  const std::vector<FeaturePair> mixed = {{nearest_on_map(s, 1, 0, true), nearest_on_map(t, 0.5, 0, false), "lip"}};
  try {
    morph(mushroom.V, mushroom.F, grid.V, grid.F, mixed);
    FAIL() << "a rim vertex paired with an inner one was accepted";
  } catch (const InvalidPairsError& e) {
    EXPECT_NE(std::string(e.what()).find("'lip': source vertex"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("is on the boundary but target vertex"), std::string::npos) << e.what();
  }
}

TEST(MorphDisk, RealDiskToGeneratedDisk) {
  const TriangleMesh mushroom = test::load_real_mesh("mushroom");
  const TriangleMesh grid = test::disk_grid(24);
  expect_disk_morph(mushroom, grid, pairs_by_map_position(mushroom, grid));
}

}  // namespace
}  // namespace meshmorph
