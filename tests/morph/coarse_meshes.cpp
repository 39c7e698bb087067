// Regression tests of issue 12's coarse and hanging inputs on the default (thesis) method: each, as
// source and as target against a real mesh, either morphs into a valid metamesh or is refused with
// one line, within 10 s of CPU. Before: the coarse meshes crashed in build_pseudo_metamesh as targets
// and ran out of memory as sources, and a cube into a UV sphere or an icosphere with one pair grew
// without end (its metamesh passed 2 million vertices). Now meshes under 500 vertices are subdivided
// in 3D first and the metamesh has a vertex cap (MetameshOptions::max_vertices).

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "meshmorph/error.h"
#include "meshmorph/morph/morph.h"
#include "meshmorph/validate/validate_mesh.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

TriangleMesh mesh(std::vector<Eigen::RowVector3d> V, std::vector<Eigen::RowVector3i> F) {
  TriangleMesh m;
  m.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  m.F.resize(static_cast<Eigen::Index>(F.size()), 3);
  for (std::size_t i = 0; i < V.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = V[i];
  for (std::size_t i = 0; i < F.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = F[i];
  return m;
}

TriangleMesh tetrahedron() {
  return mesh({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}, {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}});
}
TriangleMesh pyramid() {  // a square base and an apex
  return mesh({{1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {-1, 1, 0}, {0, 0, 1.2}},
              {{0, 4, 1}, {1, 4, 2}, {2, 4, 3}, {3, 4, 0}, {0, 1, 2}, {0, 2, 3}});
}
TriangleMesh octahedron() {
  return mesh({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}},
              {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}});
}
TriangleMesh cube() {  // Blender's default cube, triangulated
  return mesh({{-1, -1, -1}, {-1, -1, 1}, {-1, 1, -1}, {-1, 1, 1}, {1, -1, -1}, {1, -1, 1}, {1, 1, -1}, {1, 1, 1}},
              {{0, 1, 3},
               {0, 3, 2},
               {4, 6, 7},
               {4, 7, 5},
               {0, 4, 5},
               {0, 5, 1},
               {2, 3, 7},
               {2, 7, 6},
               {0, 2, 6},
               {0, 6, 4},
               {1, 5, 7},
               {1, 7, 3}});
}
TriangleMesh hedra() {  // 5 vertices: a triangular bipyramid
  return mesh({{0, 0, 1.3}, {0, 0, -1.3}, {1, 0, 0}, {-0.5, 0.866, 0}, {-0.5, -0.866, 0}},
              {{0, 2, 3}, {0, 3, 4}, {0, 4, 2}, {1, 3, 2}, {1, 4, 3}, {1, 2, 4}});
}
TriangleMesh u_shape() {  // a strip bent into a U: disk-like, 18 vertices
  std::vector<Eigen::RowVector3d> V;
  std::vector<Eigen::RowVector3i> F;
  const int n = 8;
  for (int i = 0; i <= n; ++i) {
    const double a = M_PI * i / n;
    V.push_back({std::cos(a), -0.3, -std::sin(a)});
    V.push_back({std::cos(a), 0.3, -std::sin(a)});
  }
  for (int i = 0; i < n; ++i) {
    F.push_back({2 * i, 2 * i + 2, 2 * i + 1});
    F.push_back({2 * i + 1, 2 * i + 2, 2 * i + 3});
  }
  return mesh(V, F);
}

// A Blender UV sphere: 32 segments, 16 rings (482 vertices).
TriangleMesh uv_sphere() {
  const int segments = 32, rings = 16;
  std::vector<Eigen::RowVector3d> V{{0, 0, 1}};
  std::vector<Eigen::RowVector3i> F;
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double t = M_PI * r / rings, p = 2 * M_PI * s / segments;
      V.push_back({std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)});
    }
  V.push_back({0, 0, -1});
  const int south = static_cast<int>(V.size()) - 1;
  auto at = [&](int r, int s) { return 1 + (r - 1) * segments + s % segments; };
  for (int s = 0; s < segments; ++s) F.push_back({0, at(1, s), at(1, s + 1)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      F.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
      F.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
    }
  for (int s = 0; s < segments; ++s) F.push_back({south, at(rings - 1, s + 1), at(rings - 1, s)});
  return mesh(V, F);
}

// The vertex of V whose direction from the origin is nearest p's.
int nearest_direction(const MatrixX3d& V, const Eigen::RowVector3d& p) {
  Eigen::Index best = 0;
  (V.rowwise().normalized() * p.normalized().transpose()).maxCoeff(&best);
  return static_cast<int>(best);
}

// The thesis method, named: these cases were found on it, and the default may change.
// The thesis path on the meshes as they are: the repairs (on by default) would mend the zero-area face
// and check the pairs before the kinds are compared (tests/repair has their cases).
MorphOptions thesis() {
  MorphOptions options;
  options.method = MorphMethod::kThesis;
  options.repair = parse_repair_level("none");
  return options;
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }
double peak_memory_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// What a case must end in: a valid metamesh, or an error of this kind whose message holds `says`.
enum class Outcome { kMorphs, kInvalidMesh, kInvalidPairs };

// Returns the morph's report (null when it was refused).
nlohmann::json expect_outcome(const TriangleMesh& s, const TriangleMesh& t, const std::vector<FeaturePair>& pairs,
                              Outcome expected, const std::string& says, const std::string& label) {
  SCOPED_TRACE(label);
  nlohmann::json report;
  const double start = cpu_seconds();
  Outcome got = Outcome::kMorphs;
  std::string message;
  try {
    const MorphResult m = morph(s.V, s.F, t.V, t.F, pairs, thesis());
    const Topology kind = validate_mesh(s.V, s.F).topology;
    EXPECT_EQ(validate_mesh(m.source, m.F).topology, kind) << "t = 0";
    EXPECT_EQ(validate_mesh(m.target, m.F).topology, kind) << "t = 1";
    EXPECT_LT(m.report.target_hausdorff_percent, 1e-6);
    report = to_json(m.report);
  } catch (const InvalidPairsError& e) {
    got = Outcome::kInvalidPairs, message = e.what();
  } catch (const InvalidMeshError& e) {
    got = Outcome::kInvalidMesh, message = e.what();
  }  // anything else (another Error, bad_alloc) fails the test
  EXPECT_EQ(static_cast<int>(got), static_cast<int>(expected)) << message;
  EXPECT_NE(message.find(says), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
  // A guard against hangs, not a speed figure: a case takes at most ~1.5 s of CPU in Release, and the
  // sanitizers slow it about ten times (CI saw 10.5 s for the triceratops into the cow scaled by 1e-6).
#ifdef __SANITIZE_ADDRESS__
  EXPECT_LT(cpu_seconds() - start, 60.0);
#else
  EXPECT_LT(cpu_seconds() - start, 10.0);
#endif
  EXPECT_LT(peak_memory_mib(), 1024.0);
  return report;
}

struct Coarse {
  const char* name;
  TriangleMesh (*make)();
};
const Coarse kClosed[] = {{"tetrahedron", tetrahedron},
                          {"pyramid", pyramid},
                          {"octahedron", octahedron},
                          {"cube", cube},
                          {"icosahedron", [] { return test::icosphere(0); }},
                          {"hedra", hedra}};

// Three pairs: the coarse mesh's vertices 0, 1, 2 and the real mesh's 0, 1000, 2000.
std::vector<FeaturePair> three_pairs(bool coarse_is_source) {
  std::vector<FeaturePair> pairs;
  for (int k = 0; k < 3; ++k)
    pairs.push_back(coarse_is_source ? FeaturePair{k, 1000 * k, "p" + std::to_string(k)}
                                     : FeaturePair{1000 * k, k, "p" + std::to_string(k)});
  return pairs;
}

TEST(CoarseMeshes, ClosedOnesMorphWithCowBothWays) {
  const TriangleMesh cow = test::load_real_mesh("cow");
  for (const Coarse& c : kClosed) {
    const TriangleMesh m = c.make();
    expect_outcome(m, cow, three_pairs(true), Outcome::kMorphs, "", std::string(c.name) + " -> cow");
    expect_outcome(cow, m, three_pairs(false), Outcome::kMorphs, "", std::string("cow -> ") + c.name);
  }
}

TEST(CoarseMeshes, ClosedOnesAgainstADiskAreRefusedInOneLine) {
  const TriangleMesh disk = test::load_real_mesh("nefertiti");
  for (const Coarse& c : kClosed) {
    const TriangleMesh m = c.make();
    expect_outcome(m, disk, three_pairs(true), Outcome::kInvalidMesh, "both must be closed or both disk-like",
                   std::string(c.name) + " -> nefertiti");
    expect_outcome(disk, m, {{0, 0, "a"}}, Outcome::kInvalidMesh, "both must be closed or both disk-like",
                   std::string("nefertiti -> ") + c.name);
  }
}

// The lowest-numbered vertex on the rim: an edge that one face uses.
int first_rim_vertex(const MatrixX3i& F) {
  std::map<std::pair<int, int>, int> uses;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++uses[std::minmax(F(f, k), F(f, (k + 1) % 3))];
  int first = std::numeric_limits<int>::max();
  for (const auto& [edge, n] : uses)
    if (n == 1) first = std::min(first, edge.first);
  return first;
}

TEST(CoarseMeshes, UShapeMorphsWithDisksBothWays) {
  const TriangleMesh u = u_shape();
  for (const char* name : {"nefertiti", "lion-head"}) {
    const TriangleMesh disk = test::load_real_mesh(name);
    const std::vector<FeaturePair> pairs{{0, first_rim_vertex(disk.F), "corner"}};
    const std::vector<FeaturePair> back{{first_rim_vertex(disk.F), 0, "corner"}};
    expect_outcome(u, disk, pairs, Outcome::kMorphs, "", std::string("U -> ") + name);
    expect_outcome(disk, u, back, Outcome::kMorphs, "", std::string(name) + " -> U");
  }
}

TEST(CoarseMeshes, UShapeAgainstCowIsRefusedInOneLine) {
  const TriangleMesh cow = test::load_real_mesh("cow"), u = u_shape();
  expect_outcome(u, cow, {{0, 0, "a"}}, Outcome::kInvalidMesh, "both must be closed or both disk-like", "U -> cow");
  expect_outcome(cow, u, {{0, 0, "a"}}, Outcome::kInvalidMesh, "both must be closed or both disk-like", "cow -> U");
}

// The default cube into a UV sphere or an icosphere, with one or four corner pairs: before, the
// metamesh grew for minutes (6.6 GB after 10 min in Blender).
TEST(CoarseMeshes, DefaultCubeIntoSpheresWithCornerPairs) {
  const TriangleMesh box = cube();
  for (const TriangleMesh& sphere : {uv_sphere(), test::icosphere(2)})
    for (const int count : {1, 4}) {
      std::vector<FeaturePair> pairs;
      for (const int corner : {0, 3, 5, 6})
        if (static_cast<int>(pairs.size()) < count)
          pairs.push_back({corner, nearest_direction(sphere.V, box.V.row(corner)), "corner " + std::to_string(corner)});
      expect_outcome(box, sphere, pairs, Outcome::kMorphs, "",
                     "cube -> sphere of " + std::to_string(sphere.V.rows()) + ", " + std::to_string(count) + " pairs");
    }
}

// Two pairs whose targets are swapped on a sphere cannot be aligned without folding: one line.
TEST(CoarseMeshes, SwappedTargetsAreRefusedInOneLine) {
  const TriangleMesh s = test::icosphere(3);
  std::vector<int> v;
  for (const Eigen::RowVector3d& d : {Eigen::RowVector3d(1, 0, 0), Eigen::RowVector3d(0, 1, 0),
                                      Eigen::RowVector3d(0, 0, 1), Eigen::RowVector3d(-1, -1, -1)})
    v.push_back(nearest_direction(s.V, d));
  const std::vector<FeaturePair> pairs{{v[0], v[1], "a"}, {v[1], v[0], "b"}, {v[2], v[2], "c"}, {v[3], v[3], "d"}};
  expect_outcome(s, s, pairs, Outcome::kInvalidPairs, "cannot be aligned without folding", "swapped");
}

// Normalization comes first, so a mesh scaled by 1e-6 or 1e6 morphs as the unscaled one does (up to
// rounding: the scaled maps differ in the last bits, so the metamesh may differ by a few faces).
TEST(CoarseMeshes, ScaleDoesNotMatter) {
  const TriangleMesh cow = test::load_real_mesh("cow"), tri = test::load_real_mesh("triceratops");
  const std::vector<FeaturePair> pairs{{0, 0, "a"}, {1000, 1000, "b"}, {2000, 2000, "c"}};
  const nlohmann::json plain = to_json(morph(cow.V, cow.F, tri.V, tri.F, pairs, thesis()).report);
  for (const double scale : {1e-6, 1e6}) {
    const MatrixX3d V = scale * cow.V;
    const nlohmann::json scaled =
        expect_outcome({V, cow.F}, tri, pairs, Outcome::kMorphs, "", "cow scaled by " + std::to_string(scale));
    expect_outcome(tri, {V, cow.F}, pairs, Outcome::kMorphs, "", "into cow scaled by " + std::to_string(scale));
    ASSERT_FALSE(scaled.is_null());
    EXPECT_NEAR(scaled["metamesh"]["faces"].get<double>(), plain["metamesh"]["faces"].get<double>(),
                0.01 * plain["metamesh"]["faces"].get<double>())
        << scale;
    EXPECT_NEAR(scaled["approximation"]["source_hausdorff_percent"].get<double>(),
                plain["approximation"]["source_hausdorff_percent"].get<double>(), 0.01)
        << scale;
  }
}

// A closed mesh with one zero-area face is refused by validation in one line, before any stage runs.
TEST(CoarseMeshes, ZeroAreaFaceIsRefusedInOneLine) {
  TriangleMesh s = test::icosphere(3);
  s.V.row(s.F(0, 0)) = 0.5 * (s.V.row(s.F(0, 1)) + s.V.row(s.F(0, 2)));
  const TriangleMesh cow = test::load_real_mesh("cow");
  expect_outcome(s, cow, three_pairs(true), Outcome::kInvalidMesh, "degenerate", "zero-area -> cow");
  expect_outcome(cow, s, three_pairs(false), Outcome::kInvalidMesh, "degenerate", "cow -> zero-area");
}

// The metamesh's vertex cap is a stated bound: reaching it is an Error naming the stage.
TEST(CoarseMeshes, MetameshVertexCapIsAnErrorNamingTheStage) {
  const TriangleMesh cow = test::load_real_mesh("cow"), tri = test::load_real_mesh("triceratops");
  MorphOptions options = thesis();
  options.metamesh.max_vertices = 3000;  // cow -> triceratops needs about 5,700
  try {
    morph(cow.V, cow.F, tri.V, tri.F, {{0, 0, "a"}, {1000, 1000, "b"}, {2000, 2000, "c"}}, options);
    FAIL() << "the cap was not enforced";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("metamesh: ", 0), 0u) << message;
    EXPECT_NE(message.find("3000 vertices"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  EXPECT_EQ(metamesh_vertex_cap({}, 2904, 2832), 4u * (2904 + 2832) + 20000);
}

}  // namespace
}  // namespace meshmorph
