// Tests of meshmorph/morph/check_landmark_order.h: sets whose landmarks are in the same order on both
// inputs pass, also under large smooth deformations and between different animals; sets with left and
// right swapped are refused, by morph() with the common method before it optimizes, naming the
// swapped pairs in one line.

#include "meshmorph/morph/check_landmark_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "meshmorph/error.h"
#include "meshmorph/io/read_pairs.h"
#include "meshmorph/morph/morph.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

using test::cow_triceratops_pairs;

// The two pairs' targets exchanged.
std::vector<FeaturePair> swap_targets(std::vector<FeaturePair> pairs, std::size_t a, std::size_t b) {
  std::swap(pairs[a].target, pairs[b].target);
  return pairs;
}

// The refusal names both pairs (it may name more when the swap reverses most of the set's triples).
bool names_both(const std::string& message, const std::string& a, const std::string& b) {
  return message.find("inconsistent") != std::string::npos && message.find("'" + a + "'") != std::string::npos &&
         message.find("'" + b + "'") != std::string::npos && message.find('\n') == std::string::npos;
}

struct Inputs {
  TriangleMesh source, target;
};

const Inputs& cow_triceratops() {
  static const Inputs inputs{test::load_real_mesh("cow"), test::load_real_mesh("triceratops")};
  return inputs;
}

// The vertex of V farthest along d.
int extreme(const MatrixX3d& V, const Eigen::Vector3d& d) {
  Eigen::Index best = 0;
  (V * d).maxCoeff(&best);
  return static_cast<int>(best);
}

// A face on a sphere mesh, the same on source and target: landmarks at the vertices nearest fixed
// directions, symmetric left and right (x) but not front and back.
std::vector<FeaturePair> face_pairs(const MatrixX3d& Vs, const MatrixX3d& Vt) {
  const std::vector<std::pair<const char*, Eigen::Vector3d>> at = {
      {"nose", {0, 1, 0.1}},         {"left eye", {-0.35, 0.85, 0.4}}, {"right eye", {0.35, 0.85, 0.4}},
      {"left ear", {-0.95, 0.1, 0.3}}, {"right ear", {0.95, 0.1, 0.3}},  {"chin", {0, 0.8, -0.6}},
      {"crown", {0, 0.2, 1}},         {"nape", {0, -0.7, 0.3}}};
  std::vector<FeaturePair> pairs;
  for (const auto& [name, d] : at) pairs.push_back({extreme(Vs, d.normalized()), extreme(Vt, d.normalized()), name});
  return pairs;
}

// An icosphere twisted about z by up to `turns` of a full turn from bottom to top, and stretched: a
// large smooth non-rigid deformation that keeps every landmark's neighbourhood.
TriangleMesh twisted_sphere(int level, double turns) {
  TriangleMesh m = test::icosphere(level);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const double z = m.V(i, 2), a = turns * M_PI * (z + 1);
    const double x = m.V(i, 0), y = m.V(i, 1);
    m.V.row(i) << 2.5 * (std::cos(a) * x - std::sin(a) * y), std::sin(a) * x + std::cos(a) * y, 0.7 * z + 0.3 * z * z;
  }
  return m;
}

std::string refusal(const std::vector<FeaturePair>& pairs, const TriangleMesh& s, const TriangleMesh& t,
                    WarpDomain domain = WarpDomain::kSphere) {
  try {
    check_landmark_order(pairs, s.V, s.F, t.V, t.F, domain);
  } catch (const InvalidPairsError& e) {
    return e.what();
  }
  return "";
}

TEST(CheckLandmarkOrder, CowToTriceratopsPairsAreConsistent) {
  const Inputs& m = cow_triceratops();
  const LandmarkOrderReport r = compare_landmark_order(cow_triceratops_pairs(), m.source.V, m.source.F, m.target.V, m.target.F,
                                                        WarpDomain::kSphere);
  std::cout << "cow -> triceratops: " << r.reversed_triples << " of " << r.judged_triples
            << " judged triples reversed, worst share " << r.worst_share << "\n";
  EXPECT_TRUE(r.reversed_pairs.empty());
  EXPECT_GT(r.judged_triples, 10u);  // the check looks at the set, not at nothing
  EXPECT_EQ(refusal(cow_triceratops_pairs(), m.source, m.target), "");
}

TEST(CheckLandmarkOrder, CowToTriceratopsWithLeftAndRightSwappedIsRefusedNamingThePairs) {
  const Inputs& m = cow_triceratops();
  const std::string front = refusal(swap_targets(cow_triceratops_pairs(), 2, 3), m.source, m.target);
  std::cout << front << "\n";
  EXPECT_NE(front.find("'front right foot' and 'front left foot' are"), std::string::npos) << front;
  const std::string hind = refusal(swap_targets(cow_triceratops_pairs(), 4, 5), m.source, m.target);
  EXPECT_TRUE(names_both(hind, "hind right foot", "hind left foot")) << hind;
  // Every left and right exchanged: the whole target mirrored.
  const std::string both = refusal(swap_targets(swap_targets(cow_triceratops_pairs(), 2, 3), 4, 5), m.source, m.target);
  EXPECT_NE(both.find("inconsistent"), std::string::npos) << both;
}

TEST(CheckLandmarkOrder, MorphWithTheCommonMethodRefusesASwappedSetBeforeOptimizing) {
  const Inputs& m = cow_triceratops();
  MorphOptions options;
  options.method = MorphMethod::kCommon;
  std::vector<std::string> stages;
  options.progress = [&](double, const std::string& stage) {
    stages.push_back(stage);
    return true;
  };
  const std::vector<FeaturePair> swapped = swap_targets(cow_triceratops_pairs(), 2, 3);
  try {
    morph(m.source.V, m.source.F, m.target.V, m.target.F, swapped, options);
    ADD_FAILURE() << "a swapped set was morphed";
  } catch (const InvalidPairsError& e) {
    EXPECT_NE(std::string(e.what()).find("'front right foot' and 'front left foot'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(std::count(stages.begin(), stages.end(), "parameterize"), 0);
}

TEST(CheckLandmarkOrder, ManToBullInAnotherPosePassesAndItsSwappedFeetAreRefused) {
  // examples/pairs/man_bull.json: the man stands with his hands at his hips, the bull reaches its front
  // hooves past its lowered muzzle. Seen from the centroids, 'front left foot' turns the other way in
  // most of its triples, but no exchange of two targets explains it: the set is consistent (it morphs).
  const TriangleMesh man = test::load_real_mesh("man"), bull = test::load_real_mesh("bull");
  const std::vector<FeaturePair> pairs = read_pairs(std::string(MESHMORPH_SOURCE_DIR) + "/examples/pairs/man_bull.json");
  ASSERT_EQ(pairs[0].name, "front left foot");
  ASSERT_EQ(pairs[1].name, "front right foot");
  const LandmarkOrderReport r = compare_landmark_order(pairs, man.V, man.F, bull.V, bull.F, WarpDomain::kSphere);
  std::cout << "man -> bull: " << r.reversed_triples << " of " << r.judged_triples << " reversed, worst share "
            << r.worst_share << "\n";
  EXPECT_GT(r.worst_share, 0.5);  // the old rule (a pair reversed in most of its triples) refused it
  EXPECT_TRUE(r.reversed_pairs.empty());
  EXPECT_EQ(refusal(pairs, man, bull), "");
  const std::string hind = refusal(swap_targets(pairs, 2, 3), man, bull);
  std::cout << hind << "\n";
  EXPECT_TRUE(names_both(hind, "hind left foot", "hind right foot")) << hind;
  // The front feet exchanged are refused too, but the blame is shared: 'front left foot' is already
  // turned in the pose, so exchanging it with 'hind right foot' takes back as many reversals (15 -> 7).
  const std::string front = refusal(swap_targets(pairs, 0, 1), man, bull);
  std::cout << front << "\n";
  EXPECT_NE(front.find("inconsistent: 'front left foot'"), std::string::npos) << front;
}

TEST(CheckLandmarkOrder, EveryExampleSetPassesAndEachOfItsLeftRightSwapsIsRefused) {
  // examples/pairs: the eleven hand-checked cross-object sets. Each one's pairs named "... left ..." and
  // "... right ..." exchanged must be refused, naming at least one of the two.
  int swaps = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(MESHMORPH_SOURCE_DIR) + "/examples/pairs")) {
    std::ifstream in(entry.path());
    const nlohmann::json spec = nlohmann::json::parse(in);
    const auto stem = [](const std::string& file) { return file.substr(0, file.rfind('.')); };
    const TriangleMesh s = test::load_real_mesh(stem(spec["source"])), t = test::load_real_mesh(stem(spec["target"]));
    const std::vector<FeaturePair> pairs = read_pairs(entry.path().string());
    const std::string name = entry.path().stem().string();
    EXPECT_EQ(refusal(pairs, s, t), "") << name;
    for (std::size_t a = 0; a < pairs.size(); ++a) {
      const std::size_t at = pairs[a].name.find("left");
      if (at == std::string::npos) continue;
      const std::string mirrored = std::string(pairs[a].name).replace(at, 4, "right");
      for (std::size_t b = 0; b < pairs.size(); ++b) {
        if (pairs[b].name != mirrored) continue;
        ++swaps;
        const std::string message = refusal(swap_targets(pairs, a, b), s, t);
        if (name == "bull_bear" && pairs[a].name == "left horn / ear") {
          // Known miss (the rule before this one missed it too): the horns stand close together, seen
          // from the centroid nearly in line with the rest, and their exchange turns over only 6 more
          // triples (25 of 88). Kept here so that a check that catches it shows.
          EXPECT_EQ(message, "") << "the bull's horn exchange is caught now: make it an expectation";
          continue;
        }
        EXPECT_TRUE(message.find("'" + pairs[a].name + "'") != std::string::npos ||
                    message.find("'" + pairs[b].name + "'") != std::string::npos)
            << name << ", " << pairs[a].name << " exchanged with " << pairs[b].name << ": " << message;
      }
    }
  }
  EXPECT_GE(swaps, 20);
}

TEST(CheckLandmarkOrder, SphereWithLeftAndRightSwappedIsRefusedNamingThePairs) {
  const TriangleMesh ball = test::icosphere(3);
  const std::vector<FeaturePair> pairs = face_pairs(ball.V, ball.V);
  EXPECT_EQ(refusal(pairs, ball, ball), "");
  for (const auto& [a, b] : {std::pair<std::size_t, std::size_t>{1, 2}, {3, 4}}) {
    const std::string message = refusal(swap_targets(pairs, a, b), ball, ball);
    std::cout << message << "\n";
    EXPECT_TRUE(names_both(message, pairs[a].name, pairs[b].name)) << message;
  }
  // Both swapped: the target is the source's mirror image.
  EXPECT_NE(refusal(swap_targets(swap_targets(pairs, 1, 2), 3, 4), ball, ball), "");
}

TEST(CheckLandmarkOrder, LargeSmoothDeformationsWithManyLandmarksPass) {
  const TriangleMesh ball = test::icosphere(3), bumpy = test::bumpy_ellipsoid(3);
  std::mt19937 random(7);
  std::uniform_int_distribution<int> vertex(0, static_cast<int>(ball.V.rows()) - 1);
  for (const std::size_t n : {4, 8, 25, 50}) {
    std::vector<FeaturePair> pairs;
    while (pairs.size() < n) {
      const int v = vertex(random);
      if (std::none_of(pairs.begin(), pairs.end(), [v](const FeaturePair& p) { return p.source == v; }))
        pairs.push_back({v, v, ""});
    }
    EXPECT_EQ(refusal(face_pairs(ball.V, bumpy.V), ball, bumpy), "");
    EXPECT_EQ(refusal(pairs, ball, bumpy), "") << n << " landmarks, bumpy ellipsoid";
    for (const double turns : {0.25, 0.5}) {
      const TriangleMesh twisted = twisted_sphere(3, turns);
      const LandmarkOrderReport r = compare_landmark_order(pairs, ball.V, ball.F, twisted.V, twisted.F, WarpDomain::kSphere);
      EXPECT_TRUE(r.reversed_pairs.empty()) << n << " landmarks, twist " << turns << ": " << r.reversed_triples
                                            << " of " << r.judged_triples << " reversed";
      std::cout << n << " landmarks, twist " << turns << ": " << r.reversed_triples << " of " << r.judged_triples
                << " judged triples reversed, worst share " << r.worst_share << "\n";
    }
  }
}

TEST(CheckLandmarkOrder, DiskWithSwappedPairsIsRefusedAndTheSameSetPasses) {
  const TriangleMesh disk = test::disk_grid(12);
  // Five inner landmarks: left, right, top, bottom and one off the axes, at the grid vertices nearest them.
  std::vector<FeaturePair> pairs;
  for (const auto& [x, y] : {std::pair<double, double>{-0.6, 0.0}, {0.6, 0.0}, {0.0, 0.6}, {0.0, -0.6}, {0.3, 0.3}}) {
    Eigen::Index nearest = 0;
    (disk.V.leftCols<2>().rowwise() - Eigen::RowVector2d(x, y)).rowwise().squaredNorm().minCoeff(&nearest);
    pairs.push_back({static_cast<int>(nearest), static_cast<int>(nearest), ""});
  }
  EXPECT_EQ(refusal(pairs, disk, disk, WarpDomain::kDisk), "");
  const std::string message = refusal(swap_targets(pairs, 0, 1), disk, disk, WarpDomain::kDisk);
  EXPECT_NE(message.find("pair 1 and pair 2"), std::string::npos) << message;
}

TEST(CheckLandmarkOrder, ThreeLandmarksAreNeverRefused) {
  const TriangleMesh ball = test::icosphere(2);
  const std::vector<FeaturePair> pairs = face_pairs(ball.V, ball.V);
  const std::vector<FeaturePair> three = {pairs[0], pairs[1], pairs[2]};
  EXPECT_EQ(refusal(swap_targets(three, 1, 2), ball, ball), "");
}

}  // namespace
}  // namespace meshmorph
