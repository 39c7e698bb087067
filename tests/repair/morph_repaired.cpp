// Tests of morph()'s input repair (MorphOptions::repair, meshmorph/morph/morph.h): meshes that were
// refused morph, with a note, and the pairs, given in the inputs' own numbers, still meet at the places
// picked: the metamesh vertex at each target feature (t = 1) lies on its source feature (t = 0).

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>

#include "meshmorph/error.h"
#include "meshmorph/morph/morph.h"
#include "meshmorph/validate/validate_mesh.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

double diagonal(const MatrixX3d& V) { return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(); }

const std::vector<FeaturePair> kCowTriceratops = test::cow_triceratops_pairs();

void expect_pairs_meet(const MorphResult& m, const TriangleMesh& source, const TriangleMesh& target,
                       const std::vector<FeaturePair>& pairs) {
  for (const FeaturePair& p : pairs) {
    Eigen::Index v = 0;
    const double off = (m.target.rowwise() - target.V.row(p.target)).rowwise().norm().minCoeff(&v);
    EXPECT_LT(off, 1e-9 * diagonal(target.V)) << p.name << ": no metamesh vertex at the target feature";
    EXPECT_LT((m.source.row(v) - source.V.row(p.source)).norm(), 1e-3 * diagonal(source.V)) << p.name;
  }
}

bool has_note(const MorphResult& m, const char* side, const std::string& words) {
  if (!m.report.repair) return false;
  for (const std::string& note : std::string(side) == "source" ? m.report.repair->source_notes : m.report.repair->target_notes)
    if (note.find(words) != std::string::npos) return true;
  return false;
}

TEST(MorphRepaired, CleanInputsGetNoRepairReport) {
  const TriangleMesh cow = test::load_real_mesh("cow"), tri = test::load_real_mesh("triceratops");
  const MorphResult m = morph(cow.V, cow.F, tri.V, tri.F, kCowTriceratops);
  EXPECT_FALSE(m.report.repair.has_value());
  EXPECT_FALSE(to_json(m.report).contains("repair"));
}

TEST(MorphRepaired, AnInsideOutSourceIsTurnedOutwardAndMorphs) {
  TriangleMesh cow = test::load_real_mesh("cow");
  const TriangleMesh tri = test::load_real_mesh("triceratops");
  cow.F.col(1).swap(cow.F.col(2));
  const MorphResult m = morph(cow.V, cow.F, tri.V, tri.F, kCowTriceratops);
  EXPECT_TRUE(has_note(m, "source", "inside out"));
  expect_pairs_meet(m, cow, tri, kCowTriceratops);
}

TEST(MorphRepaired, SeamDuplicatesAreWeldedAndPairsOnEitherCopyMeet) {
  const TriangleMesh cow = test::load_real_mesh("cow"), tri = test::load_real_mesh("triceratops");
  // The faces right of the median get their own copies of the vertices they share with the others.
  std::vector<double> x(static_cast<std::size_t>(cow.V.rows()));
  for (Eigen::Index v = 0; v < cow.V.rows(); ++v) x[v] = cow.V(v, 0);
  std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
  const double median = x[x.size() / 2];
  std::vector<char> right(static_cast<std::size_t>(cow.F.rows()));
  std::set<int> left_vertices, seam;
  for (Eigen::Index f = 0; f < cow.F.rows(); ++f) {
    right[f] = (cow.V(cow.F(f, 0), 0) + cow.V(cow.F(f, 1), 0) + cow.V(cow.F(f, 2), 0)) / 3 > median;
    if (!right[f]) left_vertices.insert({cow.F(f, 0), cow.F(f, 1), cow.F(f, 2)});
  }
  TriangleMesh cut{cow.V, cow.F};
  std::map<int, int> copy;
  for (Eigen::Index f = 0; f < cow.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (right[f] && left_vertices.count(cow.F(f, k))) {
        auto [it, added] = copy.emplace(cow.F(f, k), static_cast<int>(cow.V.rows() + copy.size()));
        cut.F(f, k) = it->second;
      }
  cut.V.conservativeResize(cow.V.rows() + static_cast<Eigen::Index>(copy.size()), 3);
  for (const auto& [v, c] : copy) cut.V.row(c) = cow.V.row(v);
  ASSERT_GT(copy.size(), 20u);
  ASSERT_GT(validate_mesh(cut.V, cut.F).components, 1u);
  // Every pair whose vertex has a copy is given by the copy's number.
  std::vector<FeaturePair> pairs = kCowTriceratops;
  std::size_t on_copies = 0;
  for (FeaturePair& p : pairs)
    if (copy.count(p.source)) p.source = copy[p.source], ++on_copies;
  const MorphResult m = morph(cut.V, cut.F, tri.V, tri.F, pairs);
  EXPECT_TRUE(has_note(m, "source", "welded " + std::to_string(copy.size())));
  expect_pairs_meet(m, cut, tri, pairs);
}

TEST(MorphRepaired, AZeroAreaFaceIsCollapsedAndTheMorphFinishes) {
  TriangleMesh cow = test::load_real_mesh("cow");
  const TriangleMesh tri = test::load_real_mesh("triceratops");
  cow.V.row(cow.F(10, 1)) = cow.V.row(cow.F(10, 0));
  ASSERT_GT(validate_mesh(cow.V, cow.F).degenerate_faces, 0u);
  const MorphResult m = morph(cow.V, cow.F, tri.V, tri.F, kCowTriceratops);
  EXPECT_TRUE(has_note(m, "source", "1 edge collapsed"));
  expect_pairs_meet(m, cow, tri, kCowTriceratops);
}

// cow without the 1-rings of vertices 0, 1000 and 2000.
TriangleMesh cow_with_three_holes() {
  const TriangleMesh cow = test::load_real_mesh("cow");
  std::vector<Eigen::Index> kept;
  for (Eigen::Index f = 0; f < cow.F.rows(); ++f) {
    const auto t = cow.F.row(f);
    if ((t.array() != 0).all() && (t.array() != 1000).all() && (t.array() != 2000).all()) kept.push_back(f);
  }
  TriangleMesh out{cow.V, MatrixX3i(static_cast<Eigen::Index>(kept.size()), 3)};
  for (std::size_t k = 0; k < kept.size(); ++k) out.F.row(static_cast<Eigen::Index>(k)) = cow.F.row(kept[k]);
  return out;
}

TEST(MorphRepaired, HolesAreRefusedUnlessFillingIsAskedFor) {
  const TriangleMesh cow = cow_with_three_holes(), tri = test::load_real_mesh("triceratops");
  MorphOptions none;
  none.repair = parse_repair_level("none");
  EXPECT_THROW(morph(cow.V, cow.F, tri.V, tri.F, kCowTriceratops, none), InvalidMeshError);
  try {
    morph(cow.V, cow.F, tri.V, tri.F, kCowTriceratops);
    ADD_FAILURE() << "three holes morphed without filling";
  } catch (const InvalidMeshError& e) {
    EXPECT_NE(std::string(e.what()).find("fill-holes"), std::string::npos) << e.what();
  }
  MorphOptions fill;
  fill.repair = parse_repair_level("fill-holes");
  const MorphResult m = morph(cow.V, cow.F, tri.V, tri.F, kCowTriceratops, fill);
  EXPECT_TRUE(has_note(m, "source", "filled 3 of its 3 holes"));
  ASSERT_TRUE(m.report.repair.has_value());
  EXPECT_EQ(m.report.repair->dropped_faces, 0u);  // the target has no filled faces
  expect_pairs_meet(m, cow, tri, kCowTriceratops);
}

TEST(MorphRepaired, FacesFilledAtBothEndsAreDropped) {
  // The same holed cow at both ends: the faces in its filled holes are filled at both ends.
  const TriangleMesh cow = cow_with_three_holes();
  const std::vector<FeaturePair> pairs = {{1156, 1156, "snout"}, {2334, 2334, "tail"}, {1294, 1294, "horn"}};
  MorphOptions fill;
  fill.repair = parse_repair_level("fill-holes");
  const MorphResult m = morph(cow.V, cow.F, cow.V, cow.F, pairs, fill);
  ASSERT_TRUE(m.report.repair.has_value());
  EXPECT_GT(m.report.repair->dropped_faces, 0u);
  EXPECT_FALSE(m.report.repair->result_notes.empty());
  EXPECT_TRUE(to_json(m.report)["notes"].contains("result"));
  EXPECT_EQ(m.report.metamesh.faces, m.F.rows());
  EXPECT_EQ(m.report.metamesh.vertices, m.source.rows());
  const MeshReport result = validate_mesh(m.source, m.F);
  EXPECT_EQ(result.boundary_loops, 3u);
  EXPECT_EQ(result.components, 1u);
}

TEST(MorphRepaired, APairOnALeftOutPieceIsNamed) {
  const TriangleMesh cow = test::load_real_mesh("cow"), tri = test::load_real_mesh("triceratops");
  const TriangleMesh extra = test::concatenate(cow, test::icosphere(1));
  std::vector<FeaturePair> pairs = kCowTriceratops;
  pairs[2].source = static_cast<int>(cow.V.rows()) + 3;  // on the icosphere
  try {
    morph(extra.V, extra.F, tri.V, tri.F, pairs);
    ADD_FAILURE() << "a pair on a left-out piece was accepted";
  } catch (const InvalidPairsError& e) {
    EXPECT_NE(std::string(e.what()).find("'front right foot'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("smaller piece"), std::string::npos) << e.what();
  }
  const MorphResult m = morph(extra.V, extra.F, tri.V, tri.F, kCowTriceratops);
  EXPECT_TRUE(has_note(m, "source", "1 smaller piece"));
  expect_pairs_meet(m, cow, tri, kCowTriceratops);
}

}  // namespace
}  // namespace meshmorph
