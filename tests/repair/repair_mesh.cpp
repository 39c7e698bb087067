// Tests of meshmorph/repair/repair_mesh.h: each step on a small mesh built to need it and on real ones
// (cow with holes punched in it), with the invariants that matter to the morph: the result validates
// as closed or disk-like, every input vertex maps to an output vertex at its place (or within the
// collapsed edge), every output vertex maps back, and a mesh that needs nothing comes back identical.

#include "meshmorph/repair/repair_mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <set>

#include "meshmorph/error.h"
#include "meshmorph/interpolate/signed_volume.h"
#include "meshmorph/validate/validate_mesh.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

// Every map entry in range, the two maps agree, and each input vertex sits within `slack` of its
// output vertex.
void expect_index_maps(const TriangleMesh& in, const RepairedMesh& out, double slack = 0) {
  ASSERT_EQ(out.output_vertex.size(), static_cast<std::size_t>(in.V.rows()));
  ASSERT_EQ(out.input_vertex.size(), static_cast<std::size_t>(out.V.rows()));
  ASSERT_EQ(out.filled.size(), static_cast<std::size_t>(out.F.rows()));
  for (std::size_t o = 0; o < out.input_vertex.size(); ++o) {
    const int i = out.input_vertex[o];
    if (i < 0) continue;
    ASSERT_LT(i, in.V.rows());
    EXPECT_EQ(out.V.row(static_cast<Eigen::Index>(o)), in.V.row(i)) << "output vertex " << o;
  }
  for (std::size_t i = 0; i < out.output_vertex.size(); ++i) {
    const int o = out.output_vertex[i];
    if (o < 0) continue;
    ASSERT_LT(o, out.V.rows());
    EXPECT_LE((out.V.row(o) - in.V.row(static_cast<Eigen::Index>(i))).norm(), slack) << "input vertex " << i;
  }
}

bool has_note(const RepairedMesh& out, const std::string& words) {
  return std::any_of(out.report.notes.begin(), out.report.notes.end(),
                     [&](const std::string& note) { return note.find(words) != std::string::npos; });
}

// The faces of `part` get their own copies of their vertices (appended), as an import split at a seam
// leaves them: two pieces whose rims lie exactly on one another.
TriangleMesh cut_along_seam(const TriangleMesh& m, const std::vector<char>& part) {
  TriangleMesh out{m.V, m.F};
  std::vector<int> copy(static_cast<std::size_t>(m.V.rows()), -1);
  std::vector<Eigen::RowVector3d> added;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    if (!part[f]) continue;
    for (int k = 0; k < 3; ++k) {
      int& c = copy[m.F(f, k)];
      if (c < 0) {
        c = static_cast<int>(m.V.rows() + added.size());
        added.push_back(m.V.row(m.F(f, k)));
      }
      out.F(f, k) = c;
    }
  }
  out.V.conservativeResize(m.V.rows() + static_cast<Eigen::Index>(added.size()), 3);
  for (std::size_t k = 0; k < added.size(); ++k) out.V.row(m.V.rows() + static_cast<Eigen::Index>(k)) = added[k];
  return out;
}

TEST(RepairMesh, ACleanMeshComesBackIdentical) {
  const TriangleMesh m = test::icosphere(3);
  const RepairedMesh out = repair_mesh(m.V, m.F);
  EXPECT_FALSE(out.changed);
  EXPECT_TRUE(out.report.notes.empty());
  EXPECT_EQ(out.V, m.V);
  EXPECT_EQ(out.F, m.F);
  expect_index_maps(m, out);
}

TEST(RepairMesh, KeepGoingIsAskedBetweenTheStepsAndStops) {
  // The repair of a large input takes seconds; a cancel must not wait for all of it.
  const TriangleMesh m = test::icosphere(3);
  RepairOptions options;
  int asked = 0;
  options.keep_going = [&asked] { return ++asked < 3; };
  EXPECT_THROW(repair_mesh(m.V, m.F, options), CancelledError);
  EXPECT_EQ(asked, 3);  // stopped at the third question, not run to the end
  options.keep_going = [&asked] { return ++asked > 0; };
  asked = 0;
  EXPECT_NO_THROW(repair_mesh(m.V, m.F, options));
  EXPECT_GE(asked, 6);  // between each of the steps
}

TEST(RepairMesh, RealMeshesThatNeedNothingComeBackIdentical) {
  // cow has a vertex that touches another (not a seam: both inside the surface), left as it is.
  for (const char* name : {"cow", "triceratops", "nefertiti"}) {
    const TriangleMesh m = test::load_real_mesh(name);
    const RepairedMesh out = repair_mesh(m.V, m.F);
    EXPECT_FALSE(out.changed) << name;
    EXPECT_TRUE(out.report.notes.empty()) << name << ": " << out.report.notes.front();
  }
}

TEST(RepairMesh, SeamDuplicatesAreWelded) {
  const TriangleMesh sphere = test::icosphere(3);
  std::vector<char> upper(static_cast<std::size_t>(sphere.F.rows()));
  for (Eigen::Index f = 0; f < sphere.F.rows(); ++f)
    upper[f] = sphere.V.row(sphere.F(f, 0)).z() + sphere.V.row(sphere.F(f, 1)).z() + sphere.V.row(sphere.F(f, 2)).z() > 0;
  const TriangleMesh cut = cut_along_seam(sphere, upper);
  const MeshReport before = validate_mesh(cut.V, cut.F);
  ASSERT_EQ(before.components, 2u);
  ASSERT_EQ(before.boundary_loops, 2u);

  const RepairedMesh out = repair_mesh(cut.V, cut.F);
  EXPECT_EQ(validate_mesh(out.V, out.F).topology, Topology::kSphere);
  // Only the seam's copies merge: the copies of vertices inside the upper cap stay (they are the cap's).
  const std::size_t seam = before.duplicate_vertices;
  EXPECT_GT(out.report.welded_vertices, 0u);
  EXPECT_LE(out.report.welded_vertices, seam);
  // The cap's own vertices left unused by the cut are dropped as isolated; the sphere comes back whole.
  EXPECT_EQ(out.V.rows(), sphere.V.rows());
  EXPECT_TRUE(has_note(out, "welded"));
  expect_index_maps(cut, out);
  // A pair picked on either copy of a seam vertex ends on the same output vertex.
  for (Eigen::Index v = sphere.V.rows(); v < cut.V.rows(); ++v)
    for (Eigen::Index u = 0; u < sphere.V.rows(); ++u)
      if (cut.V.row(v) == cut.V.row(u) && out.output_vertex[u] >= 0) {  // u < 0: inside the cap, unused
        EXPECT_EQ(out.output_vertex[v], out.output_vertex[u]) << "seam copies " << u << " and " << v;
      }
}

TEST(RepairMesh, AZeroLengthEdgeIsCollapsed) {
  // A closed mesh with one zero-area face pair: vertex 0 moved onto its neighbour.
  TriangleMesh m = test::icosphere(3);
  const int neighbour = m.F(0, 1) == 0 ? m.F(0, 2) : m.F(0, 1);
  const int moved = m.F(0, 0) == neighbour ? m.F(0, 1) : m.F(0, 0);
  m.V.row(moved) = m.V.row(neighbour);
  ASSERT_GT(validate_mesh(m.V, m.F).degenerate_faces, 0u);

  const RepairedMesh out = repair_mesh(m.V, m.F);
  const MeshReport after = validate_mesh(out.V, out.F);
  EXPECT_EQ(after.topology, Topology::kSphere) << (after.reasons.empty() ? "" : after.reasons.front());
  EXPECT_EQ(out.report.collapsed_edges, 1u);
  EXPECT_EQ(out.F.rows(), m.F.rows() - 2);
  EXPECT_EQ(out.output_vertex[moved], out.output_vertex[neighbour]);
  EXPECT_TRUE(has_note(out, "zero-area"));
  expect_index_maps(m, out);
}

TEST(RepairMesh, AZeroAreaCapIsFlippedAway) {
  // A face whose third corner lies on its opposite edge: flat, but no edge is short.
  TriangleMesh m = test::icosphere(2);
  const int a = m.F(5, 0), b = m.F(5, 1), c = m.F(5, 2);
  // Move the corner's neighbours' shared surface only a little: c onto the midpoint of ab.
  m.V.row(c) = 0.5 * (m.V.row(a) + m.V.row(b));
  ASSERT_GT(validate_mesh(m.V, m.F).degenerate_faces, 0u);
  const RepairedMesh out = repair_mesh(m.V, m.F);
  const MeshReport after = validate_mesh(out.V, out.F);
  EXPECT_EQ(after.degenerate_faces, 0u);
  EXPECT_EQ(after.topology, Topology::kSphere) << (after.reasons.empty() ? "" : after.reasons.front());
  EXPECT_EQ(out.report.flipped_edges + out.report.collapsed_edges, 1u);
  expect_index_maps(m, out, (m.V.row(a) - m.V.row(b)).norm());
}

TEST(RepairMesh, AnInsideOutSphereIsTurnedOutward) {
  TriangleMesh m = test::icosphere(3);
  m.F.col(1).swap(m.F.col(2));
  ASSERT_LT(signed_volume(m.V, m.F), 0);
  const RepairedMesh out = repair_mesh(m.V, m.F);
  EXPECT_TRUE(out.report.turned_outward);
  EXPECT_GT(signed_volume(out.V, out.F), 0);
  EXPECT_EQ(out.V, m.V);  // same vertices, in the same order
  EXPECT_TRUE(has_note(out, "inside out"));
  expect_index_maps(m, out);
}

TEST(RepairMesh, AFlippedFaceAgreesWithItsNeighboursAgain) {
  const TriangleMesh m = test::flipped_face(2);
  ASSERT_GT(validate_mesh(m.V, m.F).inconsistent_edges, 0u);
  const RepairedMesh out = repair_mesh(m.V, m.F);
  EXPECT_EQ(out.report.inconsistent_faces_flipped, 1u);
  EXPECT_EQ(validate_mesh(out.V, out.F).topology, Topology::kSphere);
  EXPECT_GT(signed_volume(out.V, out.F), 0);
}

TEST(RepairMesh, TwoConesMeetingAtATipAreSplitAndTheLargerKept) {
  // Two spheres that share one vertex: a non-manifold vertex joining two pieces.
  const TriangleMesh small = test::icosphere(1), large = test::icosphere(2);
  TriangleMesh both = test::concatenate(large, small);
  const Eigen::Index offset = large.V.rows();
  // The small one turned so its vertex 0 lies on the large one's vertex 0, halved, and moved outside.
  const Eigen::Vector3d d = large.V.row(0).transpose().normalized();
  const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(small.V.row(0).transpose(), -d);
  for (Eigen::Index v = offset; v < both.V.rows(); ++v)
    both.V.row(v) = (0.5 * (turn * both.V.row(v).transpose()) + 1.5 * d).transpose();
  both.V.row(offset) = large.V.row(0);
  for (Eigen::Index f = 0; f < both.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (both.F(f, k) == offset) both.F(f, k) = 0;
  both = test::compact(both.V, both.F);
  ASSERT_EQ(validate_mesh(both.V, both.F).non_manifold_vertices, 1u);

  const RepairedMesh out = repair_mesh(both.V, both.F);
  EXPECT_EQ(out.report.split_vertices, 1u);
  EXPECT_EQ(out.report.pieces_left_out, 1u);
  EXPECT_EQ(validate_mesh(out.V, out.F).topology, Topology::kSphere);
  EXPECT_EQ(out.V.rows(), large.V.rows());
  EXPECT_EQ(out.output_vertex[0], 0);
  for (Eigen::Index v = offset; v < both.V.rows(); ++v) EXPECT_EQ(out.output_vertex[v], -1);
  EXPECT_TRUE(has_note(out, "1 smaller piece"));
  expect_index_maps(both, out);
}

TEST(RepairMesh, OnlyTheLargestPieceIsKeptAndTheOthersAreReported) {
  const TriangleMesh m = test::concatenate(test::icosphere(1), test::icosphere(3));
  const RepairedMesh out = repair_mesh(m.V, m.F);
  EXPECT_EQ(out.report.components, 2u);
  EXPECT_EQ(out.report.pieces_left_out, 1u);
  EXPECT_EQ(out.report.vertices_left_out, static_cast<std::size_t>(test::icosphere(1).V.rows()));
  EXPECT_EQ(validate_mesh(out.V, out.F).topology, Topology::kSphere);
  EXPECT_TRUE(has_note(out, "kept as it is"));
  RepairOptions all;
  all.largest_component = false;
  EXPECT_EQ(validate_mesh(repair_mesh(m.V, m.F, all).V, repair_mesh(m.V, m.F, all).F).components, 2u);
}

// cow with the 1-rings of three far-apart vertices cut out: three holes.
TriangleMesh cow_with_three_holes(std::vector<int>& centres) {
  const TriangleMesh cow = test::load_real_mesh("cow");
  centres = {0, static_cast<int>(cow.V.rows() / 3), static_cast<int>(2 * cow.V.rows() / 3)};
  std::vector<char> drop(static_cast<std::size_t>(cow.F.rows()), 0);
  std::set<int> ring;
  for (Eigen::Index f = 0; f < cow.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (std::find(centres.begin(), centres.end(), cow.F(f, k)) != centres.end()) drop[f] = 1;
  TriangleMesh out{cow.V, MatrixX3i(cow.F.rows() - std::count(drop.begin(), drop.end(), 1), 3)};
  for (Eigen::Index f = 0, g = 0; f < cow.F.rows(); ++f)
    if (!drop[f]) out.F.row(g++) = cow.F.row(f);
  return out;
}

TEST(RepairMesh, CowWithThreeHolesIsClosedByFillingThem) {
  std::vector<int> centres;
  const TriangleMesh m = cow_with_three_holes(centres);
  const MeshReport before = validate_mesh(m.V, m.F);
  ASSERT_EQ(before.boundary_loops, 3u);
  EXPECT_FALSE(repair_mesh(m.V, m.F).report.holes_filled);  // not by default

  RepairOptions fill;
  fill.fill_holes = HoleFilling::kAll;
  const RepairedMesh out = repair_mesh(m.V, m.F, fill);
  const MeshReport after = validate_mesh(out.V, out.F);
  EXPECT_EQ(after.topology, Topology::kSphere) << (after.reasons.empty() ? "" : after.reasons.front());
  EXPECT_EQ(out.report.holes, 3u);
  EXPECT_EQ(out.report.holes_filled, 3u);
  const auto filled = std::count(out.filled.begin(), out.filled.end(), 1);
  EXPECT_EQ(static_cast<std::size_t>(filled), out.report.fill_faces);
  EXPECT_GE(filled, 3 * 3);  // at least a fan per hole
  // The faces before the patches are the input's, in order; the patches' new vertices map to no input.
  EXPECT_EQ(out.F.rows(), m.F.rows() + filled);
  for (int c : centres) EXPECT_EQ(out.output_vertex[c], -1);  // the cut-out centres are isolated: dropped
  std::size_t new_vertices = 0;
  for (int i : out.input_vertex) new_vertices += i < 0;
  EXPECT_EQ(new_vertices, out.report.fill_vertices);
  EXPECT_TRUE(has_note(out, "filled 3 of its 3 holes"));
  expect_index_maps(m, out);
}

TEST(RepairMesh, CowWithThreeHolesBecomesADiskKeepingTheLongestRim) {
  std::vector<int> centres;
  const TriangleMesh m = cow_with_three_holes(centres);
  RepairOptions fill;
  fill.fill_holes = HoleFilling::kAllButLargest;
  fill.fair = false;  // the minimal triangulation: no new vertices
  const RepairedMesh out = repair_mesh(m.V, m.F, fill);
  const MeshReport after = validate_mesh(out.V, out.F);
  EXPECT_EQ(after.topology, Topology::kDisk) << (after.reasons.empty() ? "" : after.reasons.front());
  EXPECT_EQ(out.report.holes_filled, 2u);
  EXPECT_EQ(out.report.fill_vertices, 0u);
  expect_index_maps(m, out);
}

TEST(RepairMesh, BrokenIndicesAndNonFiniteCoordinatesAreLeftForValidation) {
  const TriangleMesh nan = test::non_finite_vertex(1);
  const RepairedMesh out = repair_mesh(nan.V, nan.F);
  EXPECT_FALSE(out.changed);
  EXPECT_EQ(out.F, nan.F);
  TriangleMesh bad = test::icosphere(1);
  bad.F(0, 0) = 1000;
  EXPECT_FALSE(repair_mesh(bad.V, bad.F).changed);
  EXPECT_FALSE(repair_mesh(MatrixX3d(0, 3), MatrixX3i(0, 3)).changed);
}

TEST(RepairMesh, LevelsByName) {
  EXPECT_FALSE(parse_repair_level("none").any());
  EXPECT_TRUE(parse_repair_level("safe").any());
  EXPECT_EQ(parse_repair_level("safe").fill_holes, HoleFilling::kNone);
  EXPECT_EQ(parse_repair_level("fill-holes").fill_holes, HoleFilling::kAll);
  EXPECT_THROW(parse_repair_level("all"), std::invalid_argument);
}

}  // namespace
}  // namespace meshmorph
