// Tests of meshmorph/validate/validate_mesh.h (and of the JSON form of its report,
// meshmorph/validate/report_json.h): every count on meshes whose answer is known by construction,
// classification of real meshes, and no exception on any broken input.

#include "meshmorph/validate/validate_mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "meshmorph/error.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/validate/report_json.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

MeshReport validate(const TriangleMesh& mesh) { return validate_mesh(mesh.V, mesh.F); }

bool any_reason_contains(const MeshReport& report, const std::string& word) {
  return std::any_of(report.reasons.begin(), report.reasons.end(),
                     [&](const std::string& r) { return r.find(word) != std::string::npos; });
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += "[" + l + "] ";
  return out;
}

// Counts the test computes on its own: edges, boundary edges, edges with 3+ faces.
struct EdgeCounts {
  std::size_t edges = 0, boundary = 0, non_manifold = 0;
};
EdgeCounts count_edges(const FacesRef& F) {
  std::map<std::pair<int, int>, int> faces_of_edge;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++faces_of_edge[std::minmax(F(f, k), F(f, (k + 1) % 3))];
  EdgeCounts counts;
  counts.edges = faces_of_edge.size();
  for (const auto& [edge, n] : faces_of_edge) {
    counts.boundary += n == 1;
    counts.non_manifold += n > 2;
  }
  return counts;
}

void expect_clean_sphere(const MeshReport& r) {
  EXPECT_EQ(r.topology, Topology::kSphere) << joined(r.reasons);
  EXPECT_EQ(r.euler_characteristic, 2);
  ASSERT_TRUE(r.genus.has_value());
  EXPECT_EQ(*r.genus, 0);
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.boundary_loops, 0u);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_TRUE(r.reasons.empty()) << joined(r.reasons);
}

// --- generated meshes -------------------------------------------------------------------------------

TEST(ValidateMesh, IcospheresAreSpheres) {
  for (int level = 0; level <= 3; ++level) {
    SCOPED_TRACE(level);
    const TriangleMesh sphere = test::icosphere(level);
    const MeshReport r = validate(sphere);
    expect_clean_sphere(r);
    EXPECT_EQ(r.vertices, static_cast<std::size_t>(sphere.V.rows()));
    EXPECT_EQ(r.faces, static_cast<std::size_t>(sphere.F.rows()));
    EXPECT_EQ(r.edges, 3 * r.faces / 2);
    EXPECT_EQ(r.degenerate_faces + r.duplicate_vertices + r.isolated_vertices + r.non_finite_coordinates +
                  r.invalid_indices + r.non_manifold_edges + r.non_manifold_vertices + r.inconsistent_edges,
              0u);
    EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
  }
}

TEST(ValidateMesh, GeneratedSphereFacesAreCounterClockwiseSeenFromOutside) {
  // The convention of types.h, which the orientation tests below rely on.
  const TriangleMesh sphere = test::icosphere(2);
  for (Eigen::Index f = 0; f < sphere.F.rows(); ++f) {
    const Eigen::RowVector3d a = sphere.V.row(sphere.F(f, 0)), b = sphere.V.row(sphere.F(f, 1)),
                             c = sphere.V.row(sphere.F(f, 2));
    EXPECT_GT((b - a).cross(c - a).dot(a + b + c), 0.0) << "face " << f;
  }
}

TEST(ValidateMesh, DiskGridIsADiskWithOneBoundaryLoop) {
  const TriangleMesh disk = test::disk_grid(8);
  const MeshReport r = validate(disk);
  EXPECT_EQ(r.topology, Topology::kDisk) << joined(r.reasons);
  EXPECT_EQ(r.boundary_loops, 1u);
  EXPECT_EQ(r.euler_characteristic, 1);
  ASSERT_TRUE(r.genus.has_value());
  EXPECT_EQ(*r.genus, 0);
  EXPECT_EQ(r.components, 1u);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_EQ(r.edges, count_edges(disk.F).edges);
}

TEST(ValidateMesh, TorusIsUnsupportedWithGenusOne) {
  const MeshReport r = validate(test::uv_torus());
  EXPECT_EQ(r.topology, Topology::kUnsupported);
  EXPECT_EQ(r.euler_characteristic, 0);
  ASSERT_TRUE(r.genus.has_value());
  EXPECT_EQ(*r.genus, 1);
  EXPECT_EQ(r.boundary_loops, 0u);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_TRUE(any_reason_contains(r, "genus 1")) << joined(r.reasons);
}

TEST(ValidateMesh, SphereWithTwoHolesHasTwoBoundaryLoopsAndIsUnsupported) {
  const MeshReport r = validate(test::annulus());
  EXPECT_EQ(r.topology, Topology::kUnsupported);
  EXPECT_EQ(r.boundary_loops, 2u);
  EXPECT_EQ(r.euler_characteristic, 0);
  ASSERT_TRUE(r.genus.has_value());
  EXPECT_EQ(*r.genus, 0);
  EXPECT_EQ(r.components, 1u);
  EXPECT_TRUE(any_reason_contains(r, "2 boundary loops")) << joined(r.reasons);
}

TEST(ValidateMesh, TwoComponentsAreCountedAndUnsupported) {
  const MeshReport r = validate(test::two_icospheres(1));
  EXPECT_EQ(r.topology, Topology::kUnsupported);
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.euler_characteristic, 4);
  ASSERT_TRUE(r.genus.has_value());
  EXPECT_EQ(*r.genus, 0);  // summed over the components: two spheres
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(any_reason_contains(r, "2 separate pieces")) << joined(r.reasons);
}

TEST(ValidateMesh, ThreeFacesOnOneEdgeAreANonManifoldEdge) {
  const TriangleMesh mesh = test::non_manifold_edge(1);
  const MeshReport r = validate(mesh);
  EXPECT_EQ(count_edges(mesh.F).non_manifold, 1u);  // the factory did what it says
  EXPECT_FALSE(r.manifold);
  EXPECT_EQ(r.non_manifold_edges, 1u);
  EXPECT_FALSE(r.genus.has_value());
  EXPECT_EQ(r.topology, Topology::kUnsupported);
  EXPECT_TRUE(any_reason_contains(r, "non-manifold edge")) << joined(r.reasons);
}

TEST(ValidateMesh, TwoTetrahedraSharingAVertexMakeANonManifoldVertex) {
  MatrixX3d V(7, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 0, 0, -1, 0, 0, 0, -1;
  MatrixX3i F(8, 3);
  F << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2,  // first tetrahedron, outward
      0, 5, 4, 0, 4, 6, 4, 5, 6, 0, 6, 5;   // the second one, mirrored through vertex 0
  const MeshReport r = validate_mesh(V, F);
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_EQ(r.non_manifold_vertices, 1u);
  EXPECT_FALSE(r.manifold);
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.topology, Topology::kUnsupported);
  EXPECT_TRUE(any_reason_contains(r, "non-manifold vert")) << joined(r.reasons);
}

TEST(ValidateMesh, FlippedFaceMakesThreeInconsistentEdges) {
  const MeshReport r = validate(test::flipped_face(1));
  EXPECT_FALSE(r.consistently_oriented);
  EXPECT_EQ(r.inconsistent_edges, 3u);
  EXPECT_TRUE(r.manifold);  // orientation is a separate matter
  EXPECT_EQ(r.topology, Topology::kUnsupported);
  EXPECT_TRUE(any_reason_contains(r, "flipped")) << joined(r.reasons);
}

TEST(ValidateMesh, NonFiniteCoordinatesAreCounted) {
  for (const double value : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE(value);
    const MeshReport r = validate(test::non_finite_vertex(1, value));
    EXPECT_EQ(r.non_finite_coordinates, 1u);
    EXPECT_EQ(r.topology, Topology::kUnsupported);
    EXPECT_TRUE(any_reason_contains(r, "not finite")) << joined(r.reasons);
    EXPECT_EQ(r.euler_characteristic, 2);  // connectivity is still measured
  }
}

TEST(ValidateMesh, EmptyMeshIsUnsupportedWithAReason) {
  const MeshReport r = validate_mesh(MatrixX3d(0, 3), MatrixX3i(0, 3));
  EXPECT_EQ(r.vertices, 0u);
  EXPECT_EQ(r.faces, 0u);
  EXPECT_EQ(r.components, 0u);
  EXPECT_FALSE(r.manifold);
  EXPECT_EQ(r.topology, Topology::kUnsupported);
  EXPECT_TRUE(any_reason_contains(r, "no vertices")) << joined(r.reasons);
  EXPECT_TRUE(any_reason_contains(r, "no faces")) << joined(r.reasons);
}

TEST(ValidateMesh, PointsWithoutFacesAreUnsupportedAndIsolated) {
  const MeshReport r = validate_mesh(test::icosphere(0).V, MatrixX3i(0, 3));
  EXPECT_EQ(r.isolated_vertices, 12u);
  EXPECT_EQ(r.topology, Topology::kUnsupported);
  EXPECT_TRUE(any_reason_contains(r, "no faces")) << joined(r.reasons);
}

TEST(ValidateMesh, OutOfRangeIndicesAreCountedNotFollowed) {
  for (const int bad : {12, 1000000, -1}) {
    SCOPED_TRACE(bad);
    TriangleMesh mesh = test::icosphere(0);
    mesh.F(5, 2) = bad;
    const MeshReport r = validate(mesh);
    EXPECT_EQ(r.invalid_indices, 1u);
    EXPECT_EQ(r.topology, Topology::kUnsupported);
    EXPECT_FALSE(r.genus.has_value());
    EXPECT_TRUE(any_reason_contains(r, "do not exist")) << joined(r.reasons);
  }
}

TEST(ValidateMesh, IsolatedVertexIsCountedAndUnsupported) {
  const TriangleMesh sphere = test::icosphere(1);
  TriangleMesh mesh;
  mesh.V.resize(sphere.V.rows() + 1, 3);
  mesh.V << sphere.V, Eigen::RowVector3d(5, 5, 5);
  mesh.F = sphere.F;
  const MeshReport r = validate(mesh);
  EXPECT_EQ(r.isolated_vertices, 1u);
  EXPECT_EQ(r.components, 1u);           // isolated vertices are no component
  EXPECT_EQ(r.euler_characteristic, 2);  // nor part of the surface
  EXPECT_EQ(r.topology, Topology::kUnsupported);
  EXPECT_TRUE(any_reason_contains(r, "isolated")) << joined(r.reasons);
}

TEST(ValidateMesh, FaceWithARepeatedCornerIsDegenerate) {
  TriangleMesh mesh = test::icosphere(1);
  mesh.F.conservativeResize(mesh.F.rows() + 1, 3);
  mesh.F.row(mesh.F.rows() - 1) << 3, 3, 7;
  const MeshReport r = validate(mesh);
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_EQ(r.topology, Topology::kUnsupported);
  EXPECT_TRUE(any_reason_contains(r, "degenerate")) << joined(r.reasons);
}

TEST(ValidateMesh, CollinearFaceIsDegenerate) {
  TriangleMesh mesh = test::icosphere(1);
  const int a = mesh.F(0, 0), b = mesh.F(0, 1), c = mesh.F(0, 2);
  mesh.V.row(c) = (mesh.V.row(a) + mesh.V.row(b)) / 2.0;  // only face 0 holds a, b and c
  const MeshReport r = validate(mesh);
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_TRUE(r.manifold);
  EXPECT_EQ(r.topology, Topology::kUnsupported);
  EXPECT_TRUE(any_reason_contains(r, "zero area")) << joined(r.reasons);
}

TEST(ValidateMesh, NearlyCollinearButRealFaceIsNotDegenerate) {
  // A sliver with a 1e-6 height is thin, not degenerate (real meshes have angles near 0.03 degrees).
  MatrixX3d V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0.5, 1e-6, 0, 0.5, -1, 0;
  MatrixX3i F(2, 3);
  F << 0, 1, 2, 0, 3, 1;
  const MeshReport r = validate_mesh(V, F);
  EXPECT_EQ(r.degenerate_faces, 0u);
  EXPECT_EQ(r.topology, Topology::kDisk) << joined(r.reasons);
}

TEST(ValidateMesh, DuplicatePositionWarnsButASphereStaysASphere) {
  // Icosahedron vertices 0 and 3 are antipodal, so no face holds both: putting one on the other
  // makes the surface touch itself without changing its connectivity.
  TriangleMesh mesh = test::icosphere(1);
  mesh.V.row(0) = mesh.V.row(3);
  const MeshReport r = validate(mesh);
  EXPECT_EQ(r.duplicate_vertices, 1u);
  EXPECT_EQ(r.degenerate_faces, 0u);
  EXPECT_EQ(r.warnings.size(), 1u) << joined(r.warnings);
  expect_clean_sphere(r);
}

TEST(ValidateMesh, RequireSupportedThrowsWithTheNameAndEveryReason) {
  const MeshReport r = validate(test::two_icospheres(0));
  ASSERT_EQ(r.topology, Topology::kUnsupported);
  try {
    require_supported(r, "two_balls.obj");
    ADD_FAILURE() << "require_supported did not throw";
  } catch (const InvalidMeshError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("two_balls.obj", 0), 0u) << message;
    for (const auto& reason : r.reasons) EXPECT_NE(message.find(reason), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
  }
  // Several reasons all reach the message.
  TriangleMesh broken = test::flipped_face(1);
  broken.V(4, 1) = std::numeric_limits<double>::quiet_NaN();
  const MeshReport several = validate(broken);
  ASSERT_GE(several.reasons.size(), 2u);
  try {
    require_supported(several);
    ADD_FAILURE() << "require_supported did not throw";
  } catch (const InvalidMeshError& e) {
    for (const auto& reason : several.reasons) EXPECT_NE(std::string(e.what()).find(reason), std::string::npos);
  }
}

TEST(ValidateMesh, RequireSupportedAcceptsSpheresAndDisks) {
  EXPECT_NO_THROW(require_supported(validate(test::icosphere(1)), "sphere"));
  EXPECT_NO_THROW(require_supported(validate(test::disk_grid(3)), "disk"));
}

TEST(ValidateMesh, TopologyNames) {
  EXPECT_STREQ(to_string(Topology::kSphere), "sphere");
  EXPECT_STREQ(to_string(Topology::kDisk), "disk");
  EXPECT_STREQ(to_string(Topology::kUnsupported), "unsupported");
}

// --- the JSON report --------------------------------------------------------------------------------

TEST(ReportJson, HoldsEveryFieldOfInfo) {
  const MeshReport r = validate(test::icosphere(1));
  const nlohmann::json j = to_json(r);
  for (const char* key : {"vertices", "faces", "components", "boundary_loops", "euler_characteristic", "genus",
                          "manifold", "consistently_oriented", "degenerate_faces", "duplicate_vertices",
                          "isolated_vertices", "non_finite_coordinates", "topology", "reasons"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["vertices"], 42);
  EXPECT_EQ(j["faces"], 80);
  EXPECT_EQ(j["euler_characteristic"], 2);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["manifold"], true);
  EXPECT_EQ(j["topology"], "sphere");
  EXPECT_TRUE(j["reasons"].is_array());
  EXPECT_TRUE(j["reasons"].empty());
}

TEST(ReportJson, GenusIsNullForNonManifoldInputAndReasonsAreListed) {
  const MeshReport r = validate(test::non_manifold_edge(1));
  const nlohmann::json j = to_json(r);
  EXPECT_TRUE(j["genus"].is_null());
  EXPECT_EQ(j["manifold"], false);
  EXPECT_EQ(j["topology"], "unsupported");
  ASSERT_EQ(j["reasons"].size(), r.reasons.size());
  EXPECT_EQ(j["reasons"][0], r.reasons[0]);
}

// --- real meshes ------------------------------------------------------------------------------------

struct RealCase {
  const char* name;
  Topology topology;
};
std::ostream& operator<<(std::ostream& out, const RealCase& c) { return out << c.name; }

class ValidateRealMesh : public ::testing::TestWithParam<RealCase> {};

TEST_P(ValidateRealMesh, ClassifiesAndCountsAgreeWithAnIndependentCount) {
  const TriangleMesh mesh = test::load_real_mesh(GetParam().name);
  const MeshReport r = validate(mesh);
  EXPECT_EQ(r.topology, GetParam().topology) << joined(r.reasons);
  const EdgeCounts counts = count_edges(mesh.F);
  EXPECT_EQ(r.edges, counts.edges);
  EXPECT_EQ(r.non_manifold_edges, counts.non_manifold);
  EXPECT_EQ(r.euler_characteristic, static_cast<long>(test::used_vertex_count(mesh.F)) -
                                        static_cast<long>(counts.edges) + static_cast<long>(mesh.F.rows()));
  EXPECT_EQ(r.boundary_loops == 0, counts.boundary == 0);
  if (r.topology == Topology::kSphere) expect_clean_sphere(r);
  if (r.topology == Topology::kDisk) {
    EXPECT_EQ(r.boundary_loops, 1u);
    EXPECT_EQ(r.euler_characteristic, 1);
  }
}

INSTANTIATE_TEST_SUITE_P(Data, ValidateRealMesh,
                         ::testing::Values(RealCase{"cow", Topology::kSphere}, RealCase{"triceratops", Topology::kSphere},
                                           RealCase{"armadillo", Topology::kSphere}, RealCase{"man", Topology::kSphere},
                                           RealCase{"mushroom", Topology::kDisk}, RealCase{"nefertiti", Topology::kDisk}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(ValidateRealMesh, CowHasOneDuplicateVertexAndIsStillASphere) {
  const MeshReport r = validate(test::load_real_mesh("cow"));
  EXPECT_EQ(r.duplicate_vertices, 1u);
  EXPECT_EQ(r.warnings.size(), 1u);
  expect_clean_sphere(r);
}

TEST(ValidateRealMesh, HigherGenusMeshesAreUnsupported) {
  for (const char* name : {"3torus", "elephant"}) {
    SCOPED_TRACE(name);
    const MeshReport r = validate(test::load_real_mesh(name));
    EXPECT_EQ(r.topology, Topology::kUnsupported);
    ASSERT_TRUE(r.genus.has_value());
    EXPECT_GT(*r.genus, 0);
    EXPECT_EQ(r.euler_characteristic, 2 - 2 * *r.genus);
    EXPECT_TRUE(any_reason_contains(r, "genus")) << joined(r.reasons);
  }
}

TEST(ValidateRealMesh, ThreeComponentsAndThreeHolesAreCounted) {
  const MeshReport blobby = validate(test::load_real_mesh("blobby_3cc"));
  EXPECT_EQ(blobby.components, 3u);
  EXPECT_EQ(blobby.topology, Topology::kUnsupported);
  const MeshReport head = validate(test::load_real_mesh("head"));
  EXPECT_EQ(head.boundary_loops, 3u);
  EXPECT_EQ(head.components, 1u);
  EXPECT_EQ(head.topology, Topology::kUnsupported);
  EXPECT_TRUE(any_reason_contains(head, "3 boundary loops")) << joined(head.reasons);
}

TEST(ValidateRealMesh, EveryDataMeshReadsOrFailsCleanlyAndValidatesWithoutThrowing) {
  // Every file of the libcgal-demo set goes through reading and validation (the sanitizer build makes
  // this a memory check of both on real, imperfect input).
  test::real_mesh_path("cow");  // fails with a hint to run tools/setup.sh when the data is missing
  std::size_t checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::data_dir())) {
    if (entry.path().extension() != ".off") continue;
    SCOPED_TRACE(entry.path().string());
    try {
      const ReadMeshResult read = read_mesh(entry.path().string());
      const MeshReport r = validate(read.mesh);
      EXPECT_EQ(r.vertices, static_cast<std::size_t>(read.mesh.V.rows()));
      EXPECT_EQ(r.topology == Topology::kUnsupported, !r.reasons.empty());
      ++checked;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(entry.path().string()), std::string::npos) << e.what();
    }
  }
  EXPECT_GE(checked, 100u);
}

}  // namespace
}  // namespace meshmorph
