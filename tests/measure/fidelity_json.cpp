// Tests of meshmorph/measure/fidelity_json.h: every figure under its field name, the histogram's bins
// with their bounds in degrees.

#include "meshmorph/measure/fidelity_json.h"

#include <gtest/gtest.h>

namespace meshmorph {
namespace {

TEST(FidelityJson, CarriesEveryFigureAndTheBinBounds) {
  Fidelity f;
  f.hausdorff_percent = 0.75;
  f.mean_percent = 0.125;
  f.metamesh_to_input_percent = 0.5;
  f.input_to_metamesh_percent = 0.75;
  f.metamesh_samples = 10;
  f.input_samples = 11;
  f.facing_against = 3;
  f.degenerate_faces = 2;
  f.area_ratio = 1.25;
  f.min_angle_histogram = {1, 2, 3, 4, 5, 6};
  f.metamesh_faces = 21;
  const nlohmann::json j = to_json(f);
  EXPECT_EQ(j["hausdorff_percent"], 0.75);
  EXPECT_EQ(j["mean_percent"], 0.125);
  EXPECT_EQ(j["metamesh_to_input_percent"], 0.5);
  EXPECT_EQ(j["input_to_metamesh_percent"], 0.75);
  EXPECT_EQ(j["metamesh_samples"], 10);
  EXPECT_EQ(j["input_samples"], 11);
  EXPECT_EQ(j["facing_against"], 3);
  EXPECT_EQ(j["degenerate_faces"], 2);
  EXPECT_EQ(j["area_ratio"], 1.25);
  EXPECT_EQ(j["metamesh_faces"], 21);
  ASSERT_EQ(j["min_angle_histogram"].size(), 6u);
  const double bounds[7] = {0, 1, 5, 10, 20, 30, 60};
  for (std::size_t bin = 0; bin < 6; ++bin) {
    EXPECT_EQ(j["min_angle_histogram"][bin]["from"], bounds[bin]);
    EXPECT_EQ(j["min_angle_histogram"][bin]["to"], bounds[bin + 1]);
    EXPECT_EQ(j["min_angle_histogram"][bin]["faces"], bin + 1);
  }
}

}  // namespace
}  // namespace meshmorph
