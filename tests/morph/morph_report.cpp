// Tests of MorphReport (meshmorph/morph/morph.h): the typed report says what ran for each method, and
// its JSON (report.json, the Python dicts) has each part of the method that ran and none of the other's.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "meshmorph/morph/morph.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

const std::vector<FeaturePair> kCowTriceratops = test::cow_triceratops_pairs();

MorphResult cow_triceratops(MorphMethod method) {
  static const TriangleMesh cow = test::load_real_mesh("cow"), tri = test::load_real_mesh("triceratops");
  MorphOptions options;
  options.method = method;
  return morph(cow.V, cow.F, tri.V, tri.F, kCowTriceratops, options);
}

TEST(MorphReport, TheCommonMethodReportsItsCorrespondenceAndNoWarp) {
  const MorphResult m = cow_triceratops(MorphMethod::kCommon);
  const MorphReport& r = m.report;
  EXPECT_EQ(r.method, MorphMethod::kCommon);
  EXPECT_EQ(r.domain, Topology::kSphere);
  EXPECT_EQ(r.source_input.vertices, 2904);
  EXPECT_EQ(r.pairs, kCowTriceratops.size());
  ASSERT_TRUE(r.correspondence.has_value());
  ASSERT_TRUE(r.landmark_order.has_value());
  EXPECT_FALSE(r.source_warp || r.target_warp || r.thesis_metamesh || r.repair || r.subdivided);
  EXPECT_EQ(r.metamesh.vertices, m.source.rows());
  EXPECT_EQ(r.metamesh.faces, m.F.rows());
  EXPECT_EQ(r.landmark_gap, r.correspondence->landmarks.landmark_error);
  EXPECT_EQ(r.source_map.method, ParamMethod::kCurvature);
  EXPECT_TRUE(r.source_map.valid && r.target_map.valid);
  for (const char* stage : {"validate", "landmark_order", "parameterize", "correspond", "measure", "total"})
    EXPECT_TRUE(r.seconds.count(stage)) << stage;
  EXPECT_FALSE(r.seconds.count("align"));

  const nlohmann::json j = to_json(r);
  EXPECT_EQ(j["method"], "common");
  EXPECT_EQ(j["domain"], "sphere");
  EXPECT_EQ(j["metamesh"]["vertices"], m.source.rows());
  EXPECT_EQ(j["metamesh"]["tolerance_percent"], r.tolerance_percent);
  EXPECT_EQ(j["correspondence"]["fold_free"]["source_domain"], true);
  EXPECT_EQ(j["parameterization"]["source"]["route"], r.source_map.route);
  EXPECT_EQ(j["approximation"]["target_hausdorff_percent"], r.target_hausdorff_percent);
  EXPECT_FALSE(j["alignment"].contains("source"));
  EXPECT_FALSE(j.contains("repair") || j.contains("notes") || j.contains("subdivided"));
}

TEST(MorphReport, TheThesisMethodReportsItsWarpAndMetameshAndNoCorrespondence) {
  const MorphResult m = cow_triceratops(MorphMethod::kThesis);
  const MorphReport& r = m.report;
  EXPECT_EQ(r.method, MorphMethod::kThesis);
  EXPECT_FALSE(r.correspondence || r.landmark_order);
  ASSERT_TRUE(r.source_warp && r.target_warp && r.thesis_metamesh);
  EXPECT_GT(r.source_warp->steps, 0);
  EXPECT_EQ(r.metamesh.faces, m.F.rows());
  EXPECT_TRUE(r.seconds.count("align") && r.seconds.count("metamesh"));

  const nlohmann::json j = to_json(r);
  EXPECT_EQ(j["method"], "thesis");
  EXPECT_EQ(j["alignment"]["source"]["steps"], r.source_warp->steps);
  EXPECT_EQ(j["metamesh"]["max_split_depth"], r.thesis_metamesh->max_split_depth);
  EXPECT_FALSE(j["metamesh"].contains("tolerance_percent"));
  EXPECT_FALSE(j.contains("correspondence") || j.contains("landmark_order"));
}

}  // namespace
}  // namespace meshmorph
