// Tests of meshmorph/simplify/simplify.h: the simplified mesh has the input's topology, keeps the
// feature vertices where they were, and its recorded collapses replayed backward as vertex splits
// rebuild exactly the input's connectivity; every partial replay is a valid mesh as well.

#include "meshmorph/simplify/simplify.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

#include "meshmorph/error.h"
#include "meshmorph/validate/validate_mesh.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

using test::canonical_faces;

// Faces of the simplified mesh in input vertex indices.
MatrixX3i in_input_indices(const SimplifyResult& result) {
  MatrixX3i F = result.mesh.F;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) F(f, k) = result.original_index.at(static_cast<std::size_t>(F(f, k)));
  return F;
}

std::set<int> used_vertices(const MatrixX3i& F) { return std::set<int>(F.data(), F.data() + F.size()); }

// Same topology as the input: class, Euler characteristic, boundary loops, genus, one piece,
// manifold and consistently oriented.
void expect_same_topology(const MeshReport& before, const MeshReport& after) {
  EXPECT_EQ(after.topology, before.topology) << (after.reasons.empty() ? "" : after.reasons.front());
  EXPECT_EQ(after.euler_characteristic, before.euler_characteristic);
  EXPECT_EQ(after.boundary_loops, before.boundary_loops);
  EXPECT_EQ(after.genus, before.genus);
  EXPECT_EQ(after.components, 1u);
  EXPECT_TRUE(after.manifold);
  EXPECT_TRUE(after.consistently_oriented);
}

// Every documented property of a simplification of (V, F) with these options.
void expect_valid_simplification(const TriangleMesh& input, const SimplifyOptions& options,
                                 const SimplifyResult& result, bool expect_target_reached) {
  const std::size_t n = static_cast<std::size_t>(input.V.rows());
  const std::size_t m = static_cast<std::size_t>(result.mesh.V.rows());
  const MeshReport before = validate_mesh(input.V, input.F);
  ASSERT_NE(before.topology, Topology::kUnsupported);

  EXPECT_EQ(result.input_vertices, n);
  if (expect_target_reached) {
    EXPECT_TRUE(result.reached_target);
    EXPECT_EQ(m, std::min(n, std::max<std::size_t>(options.target_vertices, 4)));
  }
  if (result.reached_target) {
    EXPECT_LE(m, std::max<std::size_t>(options.target_vertices, 4));
  }
  ASSERT_EQ(result.original_index.size(), m);
  ASSERT_EQ(result.collapses.size(), n - m);

  // The simplified mesh: topology kept.
  {
    SCOPED_TRACE("simplified mesh");
    expect_same_topology(before, validate_mesh(result.mesh.V, result.mesh.F));
  }

  // original_index: strictly increasing input indices, positions unchanged bit for bit.
  for (std::size_t i = 0; i < m; ++i) {
    ASSERT_GE(result.original_index[i], 0);
    ASSERT_LT(result.original_index[i], static_cast<int>(n));
    if (i > 0) {
      ASSERT_LT(result.original_index[i - 1], result.original_index[i]) << "at " << i;
    }
    ASSERT_EQ(result.mesh.V.row(static_cast<Eigen::Index>(i)), input.V.row(result.original_index[i])) << "at " << i;
  }
  const std::set<int> survivors(result.original_index.begin(), result.original_index.end());
  for (const int k : options.keep) EXPECT_TRUE(survivors.count(k)) << "keep vertex " << k << " was removed";

  // The collapse log: each input vertex is removed at most once, never a survivor or a keep vertex,
  // and every collapse merges into a vertex that still exists at that time.
  std::vector<char> removed(n, 0);
  for (std::size_t c = 0; c < result.collapses.size(); ++c) {
    const EdgeCollapse& e = result.collapses[c];
    ASSERT_GE(e.removed, 0);
    ASSERT_LT(e.removed, static_cast<int>(n));
    ASSERT_GE(e.kept, 0);
    ASSERT_LT(e.kept, static_cast<int>(n));
    ASSERT_FALSE(removed[static_cast<std::size_t>(e.removed)]) << "vertex " << e.removed << " removed twice";
    ASSERT_FALSE(removed[static_cast<std::size_t>(e.kept)]) << "collapse " << c << " merges into a removed vertex";
    EXPECT_FALSE(survivors.count(e.removed));
    EXPECT_EQ(std::count(options.keep.begin(), options.keep.end(), e.removed), 0) << "keep vertex removed";
    EXPECT_TRUE(e.left >= 0 || e.right >= 0) << "collapse " << c << " has neither a left nor a right face";
    removed[static_cast<std::size_t>(e.removed)] = 1;
  }
  EXPECT_EQ(static_cast<std::size_t>(std::count(removed.begin(), removed.end(), 1)) + m, n);

  // Full replay: exactly the input's oriented faces.
  EXPECT_TRUE(canonical_faces(replay_vertex_splits(result)) == canonical_faces(input.F))
      << "replaying all collapses does not rebuild the input connectivity";

  // No replay: the simplified mesh itself.
  EXPECT_TRUE(canonical_faces(replay_vertex_splits(result, 0)) == canonical_faces(in_input_indices(result)));

  // Partial replays: valid meshes of the same topology on survivors plus the re-inserted vertices.
  const std::size_t total = result.collapses.size();
  for (const std::size_t k : {std::size_t{1}, total / 3, total - 1}) {
    if (k == 0 || k >= total) continue;
    SCOPED_TRACE("partial replay of " + std::to_string(k) + " splits");
    const MatrixX3i F = replay_vertex_splits(result, k);
    std::set<int> expected = survivors;
    for (std::size_t j = 0; j < k; ++j) expected.insert(result.collapses[total - 1 - j].removed);
    EXPECT_EQ(used_vertices(F), expected);
    EXPECT_EQ(test::used_vertex_count(F), m + k);
    const TriangleMesh partial = test::compact(input.V, F);
    expect_same_topology(before, validate_mesh(partial.V, partial.F));
  }
}

SimplifyOptions options_for(std::size_t target, std::vector<int> keep = {}) {
  SimplifyOptions options;
  options.target_vertices = target;
  options.keep = std::move(keep);
  return options;
}

// --- generated meshes -------------------------------------------------------------------------------

TEST(Simplify, IcosphereToFiftyVerticesKeepsTopologyFeaturesAndReplays) {
  const TriangleMesh sphere = test::icosphere(4);  // 2562 vertices
  std::vector<int> keep(12);
  std::iota(keep.begin(), keep.end(), 0);  // the icosahedron's corners
  const SimplifyOptions options = options_for(50, keep);
  const SimplifyResult result = simplify(sphere.V, sphere.F, options);
  expect_valid_simplification(sphere, options, result, true);
}

TEST(Simplify, DiskGridToSixtyVerticesKeepsItsBoundaryLoopAndReplays) {
  const TriangleMesh disk = test::disk_grid(30);  // 961 vertices
  const SimplifyOptions options = options_for(60, {0, 30, 930, 960, 480});  // four corners and the centre
  const SimplifyResult result = simplify(disk.V, disk.F, options);
  expect_valid_simplification(disk, options, result, true);
}

TEST(Simplify, NoFaceOfASimplifiedSphereTurnsInward) {
  // Vertices stay on the unit sphere, so with normal-flip protection every face still faces outward.
  const TriangleMesh sphere = test::icosphere(3);
  const SimplifyResult result = simplify(sphere.V, sphere.F, options_for(40));
  const auto& V = result.mesh.V;
  for (Eigen::Index f = 0; f < result.mesh.F.rows(); ++f) {
    const Eigen::RowVector3d a = V.row(result.mesh.F(f, 0)), b = V.row(result.mesh.F(f, 1)),
                             c = V.row(result.mesh.F(f, 2));
    EXPECT_GT((b - a).cross(c - a).dot(a + b + c), 0.0) << "face " << f;
  }
}

TEST(Simplify, AsFarAsATetrahedronStaysASphere) {
  const TriangleMesh sphere = test::icosphere(2);
  for (const std::size_t target : {std::size_t{4}, std::size_t{0}}) {  // 0 means as far as it goes
    SCOPED_TRACE(target);
    const SimplifyOptions options = options_for(target);
    const SimplifyResult result = simplify(sphere.V, sphere.F, options);
    expect_valid_simplification(sphere, options, result, false);
    EXPECT_GE(result.mesh.V.rows(), 4);
    if (result.reached_target) {
      EXPECT_EQ(result.mesh.V.rows(), 4);
      EXPECT_EQ(result.mesh.F.rows(), 4);
    }
  }
}

TEST(Simplify, TargetAtOrAboveTheInputSizeChangesNothing) {
  const TriangleMesh sphere = test::icosphere(2);
  for (const std::size_t target : {static_cast<std::size_t>(sphere.V.rows()), std::size_t{100000}}) {
    SCOPED_TRACE(target);
    const SimplifyResult result = simplify(sphere.V, sphere.F, options_for(target));
    EXPECT_TRUE(result.collapses.empty());
    EXPECT_TRUE(result.reached_target);
    EXPECT_EQ(result.mesh.V, sphere.V);
    EXPECT_TRUE(canonical_faces(result.mesh.F) == canonical_faces(sphere.F));
    std::vector<int> identity(static_cast<std::size_t>(sphere.V.rows()));
    std::iota(identity.begin(), identity.end(), 0);
    EXPECT_EQ(result.original_index, identity);
    EXPECT_TRUE(canonical_faces(replay_vertex_splits(result)) == canonical_faces(sphere.F));
  }
}

TEST(Simplify, KeepingEveryVertexLeavesNothingToCollapse) {
  const TriangleMesh sphere = test::icosphere(1);
  std::vector<int> all(static_cast<std::size_t>(sphere.V.rows()));
  std::iota(all.begin(), all.end(), 0);
  const SimplifyResult result = simplify(sphere.V, sphere.F, options_for(10, all));
  EXPECT_TRUE(result.collapses.empty());
  EXPECT_FALSE(result.reached_target);
  EXPECT_EQ(result.mesh.V.rows(), sphere.V.rows());
}

TEST(Simplify, IsDeterministic) {
  const TriangleMesh disk = test::disk_grid(16);
  const SimplifyResult a = simplify(disk.V, disk.F, options_for(40));
  const SimplifyResult b = simplify(disk.V, disk.F, options_for(40));
  EXPECT_EQ(a.original_index, b.original_index);
  EXPECT_EQ(a.mesh.F, b.mesh.F);
  ASSERT_EQ(a.collapses.size(), b.collapses.size());
  for (std::size_t c = 0; c < a.collapses.size(); ++c) {
    EXPECT_EQ(a.collapses[c].removed, b.collapses[c].removed);
    EXPECT_EQ(a.collapses[c].kept, b.collapses[c].kept);
  }
}

TEST(Simplify, ProgressReportsFractionsInOrder) {
  const TriangleMesh sphere = test::icosphere(3);
  std::vector<double> seen;
  SimplifyOptions options = options_for(30);
  options.progress = [&](double fraction) {
    seen.push_back(fraction);
    return true;
  };
  const SimplifyResult result = simplify(sphere.V, sphere.F, options);
  EXPECT_TRUE(result.reached_target);
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_GE(seen.front(), 0.0);
  EXPECT_LE(seen.back(), 1.0);
}

TEST(Simplify, ProgressReturningFalseCancels) {
  const TriangleMesh sphere = test::icosphere(3);
  for (const int stop_at : {1, 3}) {
    SCOPED_TRACE(stop_at);
    int calls = 0;
    SimplifyOptions options = options_for(30);
    options.progress = [&](double) { return ++calls < stop_at; };
    EXPECT_THROW(simplify(sphere.V, sphere.F, options), CancelledError);
    EXPECT_EQ(calls, stop_at) << "progress was called again after it asked to stop";
  }
}

TEST(Simplify, UnsupportedMeshesAreInvalidMeshErrors) {
  const std::pair<const char*, TriangleMesh> cases[] = {
      {"torus", test::uv_torus()},
      {"two holes", test::annulus()},
      {"two components", test::two_icospheres(1)},
      {"non-manifold edge", test::non_manifold_edge(1)},
      {"flipped face", test::flipped_face(1)},
      {"NaN coordinate", test::non_finite_vertex(1)},
      {"empty", TriangleMesh{MatrixX3d(0, 3), MatrixX3i(0, 3)}},
  };
  for (const auto& [name, mesh] : cases) {
    SCOPED_TRACE(name);
    EXPECT_THROW(simplify(mesh.V, mesh.F, options_for(10)), InvalidMeshError);
  }
}

TEST(Simplify, TorusErrorSaysWhy) {
  const TriangleMesh torus = test::uv_torus();
  try {
    simplify(torus.V, torus.F, options_for(10));
    ADD_FAILURE() << "no exception";
  } catch (const InvalidMeshError& e) {
    EXPECT_NE(std::string(e.what()).find("genus 1"), std::string::npos) << e.what();
  }
}

TEST(Simplify, KeepIndexOutOfRangeIsAnInvalidMeshError) {
  const TriangleMesh sphere = test::icosphere(1);
  for (const int bad : {static_cast<int>(sphere.V.rows()), -1}) {
    SCOPED_TRACE(bad);
    try {
      simplify(sphere.V, sphere.F, options_for(10, {0, bad}));
      ADD_FAILURE() << "no exception";
    } catch (const InvalidMeshError& e) {
      EXPECT_NE(std::string(e.what()).find(std::to_string(bad)), std::string::npos) << e.what();
    }
  }
}

TEST(Simplify, ReplayWithMoreSplitsThanCollapsesIsTheFullReplay) {
  const TriangleMesh disk = test::disk_grid(6);
  const SimplifyResult result = simplify(disk.V, disk.F, options_for(12));
  EXPECT_TRUE(canonical_faces(replay_vertex_splits(result, result.collapses.size() + 100)) ==
              canonical_faces(disk.F));
}

// --- real meshes ------------------------------------------------------------------------------------

struct RealCase {
  const char* name;
  std::size_t target;
};
std::ostream& operator<<(std::ostream& out, const RealCase& c) { return out << c.name << " to " << c.target; }

class SimplifyRealMesh : public ::testing::TestWithParam<RealCase> {};

TEST_P(SimplifyRealMesh, KeepsTopologyAndFeaturesAndReplaysToTheInputConnectivity) {
  const TriangleMesh mesh = test::load_real_mesh(GetParam().name);
  const int n = static_cast<int>(mesh.V.rows());
  std::vector<int> keep = {0, n / 7, n / 3, n / 2, n - 1};
  // On a disk, a boundary vertex too: take a corner of the first boundary edge found.
  if (validate_mesh(mesh.V, mesh.F).boundary_loops > 0) {
    std::map<std::pair<int, int>, int> count;
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) ++count[std::minmax(mesh.F(f, k), mesh.F(f, (k + 1) % 3))];
    for (const auto& [edge, faces] : count)
      if (faces == 1) {
        keep.push_back(edge.first);
        break;
      }
  }
  const SimplifyOptions options = options_for(GetParam().target, keep);
  const SimplifyResult result = simplify(mesh.V, mesh.F, options);
  expect_valid_simplification(mesh, options, result, true);
}

INSTANTIATE_TEST_SUITE_P(Data, SimplifyRealMesh,
                         ::testing::Values(RealCase{"armadillo", 1000}, RealCase{"bunny00", 1500},
                                           RealCase{"man", 800}, RealCase{"cow", 300}, RealCase{"mushroom", 200}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace meshmorph
