// Tests of meshmorph/correspond/common_triangulation.h through morph() with MorphMethod::kCommon: the
// common triangulation is fold-free in both domains (certified by the exact predicates), its landmarks
// are exact, two identical inputs give the identity, and both ends are within the tolerance of their
// inputs when measured densely (all vertices and 50,000 random points each way), on closed and on
// disk-like meshes.

#include "meshmorph/correspond/common_triangulation.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "meshmorph/error.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/measure/fidelity.h"
#include "meshmorph/morph/morph.h"
#include "meshmorph/validate/validate_mesh.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

double diagonal(const MatrixX3d& V) { return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(); }

MorphResult common_morph(const TriangleMesh& s, const TriangleMesh& t, const std::vector<FeaturePair>& pairs,
                         double tolerance = 0.25) {
  MorphOptions options;
  options.method = MorphMethod::kCommon;
  options.common.tolerance_percent = tolerance;
  return morph(s.V, s.F, t.V, t.F, pairs, options);
}

// The default cube of Blender: 8 corners, 12 triangles, counter-clockwise seen from outside.
TriangleMesh cube() {
  TriangleMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << (i & 1 ? 1 : -1), (i & 2 ? 1 : -1), (i & 4 ? 1 : -1);
  m.F.resize(12, 3);
  m.F << 0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5;
  return m;
}

void expect_certified(const MorphResult& r) {
  ASSERT_TRUE(r.report.correspondence.has_value());
  const CommonTriangulationReport& c = *r.report.correspondence;
  EXPECT_TRUE(c.fold_free_source);
  EXPECT_TRUE(c.fold_free_target);
  for (const CorrespondPhaseReport* phase : {&c.landmarks, &c.distortion}) {  // and after each phase before the last
    EXPECT_TRUE(phase->fold_free_source) << (phase == &c.landmarks ? "landmarks" : "distortion");
    EXPECT_TRUE(phase->fold_free_target) << (phase == &c.landmarks ? "landmarks" : "distortion");
  }
  EXPECT_EQ(c.landmarks.landmark_error, 0.0);
}

TEST(CommonTriangulation, IdenticalInputsWithExactPairsGiveTheIdentity) {
  const TriangleMesh ico = test::icosphere(3);
  const std::vector<FeaturePair> pairs = {{0, 0, "a"}, {5, 5, "b"}, {200, 200, "c"}, {611, 611, "d"}};
  const MorphResult r = common_morph(ico, ico, pairs);
  expect_certified(r);
  EXPECT_LT((r.source - r.target).cwiseAbs().maxCoeff(), 1e-6 * diagonal(ico.V));
  // And both ends are the input itself (1e-6 of the diagonal is 1e-4 %), densely measured.
  EXPECT_LT(measure_fidelity(r.source, r.F, ico.V, ico.F).hausdorff_percent, 1e-4);
  EXPECT_LT(measure_fidelity(r.target, r.F, ico.V, ico.F).hausdorff_percent, 1e-4);
}

TEST(CommonTriangulation, OnePairOnIdenticalInputsIsTheIdentityToo) {
  // One pair leaves the turn about it free; the shortest rotation (none) must be the one taken.
  const TriangleMesh ico = test::icosphere(3);
  const MorphResult r = common_morph(ico, ico, {{17, 17, "a"}});
  expect_certified(r);
  EXPECT_LT(measure_fidelity(r.target, r.F, ico.V, ico.F).hausdorff_percent, 1e-4);
  // The map between the domains is a rotation: nothing for the distortion phase to relax (a Newton step
  // there costs seconds on a 150,000-vertex map and changes nothing).
  EXPECT_EQ(r.report.correspondence->distortion.iterations, 0);
}

TEST(CommonTriangulation, CubeToSphereMorphsWithOneToEightCornerPairs) {
  const TriangleMesh box = cube(), ball = test::icosphere(3);
  // Corners of the cube and the sphere's vertices nearest the corners' directions.
  std::vector<FeaturePair> all;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d d = box.V.row(corner).normalized();
    Eigen::Index nearest = 0;
    (ball.V * d).maxCoeff(&nearest);
    all.push_back({corner, static_cast<int>(nearest), "corner " + std::to_string(corner)});
  }
  for (const std::size_t n : {1, 2, 3, 4, 6, 8}) {
    SCOPED_TRACE(n);
    const std::vector<FeaturePair> pairs(all.begin(), all.begin() + static_cast<long>(n));
    std::vector<FeaturePair> swapped;
    for (const FeaturePair& p : pairs) swapped.push_back({p.target, p.source, p.name});
    const MorphResult there = common_morph(box, ball, pairs), back = common_morph(ball, box, swapped);
    expect_certified(there);
    expect_certified(back);
    EXPECT_LT(there.source.rows(), 10000);
    EXPECT_LT(back.source.rows(), 10000);
    for (std::size_t k = 0; k < n; ++k) {  // the landmark vertex of T is on both features
      const auto rows = (there.source.rowwise() - box.V.row(pairs[k].source)).rowwise().norm();
      Eigen::Index v = 0;
      EXPECT_LT(rows.minCoeff(&v), 1e-12);
      EXPECT_LT((there.target.row(v) - ball.V.row(pairs[k].target)).norm(), 1e-12);
    }
  }
}

TEST(CommonTriangulation, CowToTriceratopsIsWithinTheToleranceAtBothEndsDensely) {
  const std::string data = MESHMORPH_DATA_DIR;
  const TriangleMesh cow = read_mesh(data + "/cow.off").mesh, tri = read_mesh(data + "/triceratops.off").mesh;
  const std::vector<FeaturePair> pairs = test::cow_triceratops_pairs();  // the demo's
  const MorphResult r = common_morph(cow, tri, pairs);
  expect_certified(r);
  const Fidelity at0 = measure_fidelity(r.source, r.F, cow.V, cow.F), at1 = measure_fidelity(r.target, r.F, tri.V, tri.F);
  EXPECT_LE(at0.hausdorff_percent, 0.26);
  EXPECT_LE(at1.hausdorff_percent, 0.26);
  EXPECT_NEAR(at0.area_ratio, 1.0, 0.01);
  EXPECT_NEAR(at1.area_ratio, 1.0, 0.01);
  // The splits for the mean (RefineOptions::mean_share) bring the mean from 0.039 % and 0.036 % of the
  // diagonal to 0.027 % and 0.025 %, stopped by the vertex bound (0.95 times both inputs' count).
  EXPECT_LT(at0.mean_percent, 0.03);
  EXPECT_LT(at1.mean_percent, 0.03);
  EXPECT_GT(r.report.correspondence->approximation.mean_rounds, 0);
  // Fewer vertices than the two inputs have together: the refinement inserts points on each input in
  // turn, and the collapses take out those both shapes can do without (1.48 times the sum without them).
  EXPECT_GT(r.report.correspondence->approximation.edge_collapses, 0);
  EXPECT_LE(r.source.rows(), cow.V.rows() + tri.V.rows());
  // And few slivers on either surface: under 2 % of the faces have a corner under 1 degree (3.8 % and
  // 1.7 % without the collapses).
  EXPECT_EQ(kMinAngleBinEdges[1], 1.0);
  for (const Fidelity* end : {&at0, &at1})
    EXPECT_LE(static_cast<double>(end->min_angle_histogram.front()), 0.02 * static_cast<double>(r.F.rows()));
}

// The common morph with one of the approximation phase's steps at the end off, then on.
struct WithoutAndWith {
  MorphResult without, with;
};
WithoutAndWith morph_without_and_with(bool CommonTriangulationOptions::*step, const TriangleMesh& source,
                                      const TriangleMesh& target, const std::vector<FeaturePair>& pairs) {
  MorphOptions options;
  options.method = MorphMethod::kCommon;
  options.common.*step = false;
  MorphResult without = morph(source.V, source.F, target.V, target.F, pairs, options);
  options.common.*step = true;
  return {std::move(without), morph(source.V, source.F, target.V, target.F, pairs, options)};
}

// Both ends of a morph measured densely against their inputs: t = 0, then t = 1.
std::array<Fidelity, 2> dense_ends(const MorphResult& r, const TriangleMesh& source, const TriangleMesh& target) {
  return {measure_fidelity(r.source, r.F, source.V, source.F), measure_fidelity(r.target, r.F, target.V, target.F)};
}

TEST(CommonTriangulation, FlipsAtTheEndLeaveFewerFacesFacingAgainstAndKeepTheTolerance) {
  const std::string data = MESHMORPH_DATA_DIR;
  const TriangleMesh cow = read_mesh(data + "/cow.off").mesh, tri = read_mesh(data + "/triceratops.off").mesh;
  const auto [without, with] =
      morph_without_and_with(&CommonTriangulationOptions::flip_faces_against, cow, tri, test::cow_triceratops_pairs());
  expect_certified(with);
  const ApproximationReport &a = with.report.correspondence->approximation,
                            &b = without.report.correspondence->approximation;
  std::cout << "faces facing against (source + target): " << b.source_faces_facing_against << " + "
            << b.faces_facing_against << " without the flips, " << a.source_faces_facing_against << " + "
            << a.faces_facing_against << " with them\n";
  EXPECT_LT(a.source_faces_facing_against + a.faces_facing_against,
            b.source_faces_facing_against + b.faces_facing_against);
  EXPECT_EQ(with.F.rows(), without.F.rows());  // flips only
  EXPECT_LE(a.source_max_error, 0.25);
  EXPECT_LE(a.max_error_percent, 0.25);
  // Measured densely as well (faces against by the closest point rather than through the map).
  const std::array<Fidelity, 2> f = dense_ends(with, cow, tri), g = dense_ends(without, cow, tri);
  for (int end = 0; end < 2; ++end) {
    EXPECT_LE(f[end].hausdorff_percent, 0.26) << end;
    EXPECT_LE(f[end].facing_against, g[end].facing_against) << end;
  }
}

// Both ends of `with` within 0.26 % densely, and fewer faces facing against than `without` there
// (both ends together, under `share` of them).
void expect_fewer_facing_against(const MorphResult& with, const MorphResult& without, const TriangleMesh& source,
                                 const TriangleMesh& target, double share, const std::string& step) {
  const std::array<Fidelity, 2> f = dense_ends(with, source, target), g = dense_ends(without, source, target);
  std::size_t dense_with = 0, dense_without = 0;
  for (int end = 0; end < 2; ++end) {
    EXPECT_LE(f[end].hausdorff_percent, 0.26) << end;
    dense_with += f[end].facing_against;
    dense_without += g[end].facing_against;
  }
  std::cout << "faces facing against, measured densely at both ends: " << dense_without << " without " << step
            << ", " << dense_with << " with them\n";
  EXPECT_LT(static_cast<double>(dense_with), share * static_cast<double>(dense_without));
}

TEST(CommonTriangulation, CollapsesAtTheEndLeaveFewerFacesFacingAgainstAndKeepTheTolerance) {
  // Camel -> dino (examples/pairs): most faces facing against at the end are caps on a surface (three
  // corners nearly on a line), and a collapse of one of their corners takes many away.
  const std::string data = MESHMORPH_DATA_DIR;
  const TriangleMesh camel = read_mesh(data + "/camel.off").mesh, dino = read_mesh(data + "/dino.off").mesh;
  const auto [without, with] =
      morph_without_and_with(&CommonTriangulationOptions::collapse_faces_against, camel, dino,
                             read_pairs(std::string(MESHMORPH_SOURCE_DIR) + "/examples/pairs/camel_dino.json"));
  expect_certified(with);
  const ApproximationReport &a = with.report.correspondence->approximation,
                            &b = without.report.correspondence->approximation;
  EXPECT_EQ(b.against_collapses, 0);
  EXPECT_GT(a.against_collapses, 0);
  EXPECT_LE(a.source_max_error, 0.25);
  EXPECT_LE(a.max_error_percent, 0.25);
  expect_fewer_facing_against(with, without, camel, dino, 0.6, "the collapses");  // 321 -> 93 on 2026-12-17
}

TEST(CommonTriangulation, CapSplitsAtTheEndLeaveFewerFacesFacingAgainstAndKeepTheTolerance) {
  // Camel -> dino again: of the faces still against after the collapses, most are caps on a surface
  // (an angle over 150 degrees); split at the apex's foot, the collapses then take many away.
  const std::string data = MESHMORPH_DATA_DIR;
  const TriangleMesh camel = read_mesh(data + "/camel.off").mesh, dino = read_mesh(data + "/dino.off").mesh;
  const auto [without, with] =
      morph_without_and_with(&CommonTriangulationOptions::split_caps_against, camel, dino,
                             read_pairs(std::string(MESHMORPH_SOURCE_DIR) + "/examples/pairs/camel_dino.json"));
  expect_certified(with);
  const ApproximationReport &a = with.report.correspondence->approximation,
                            &b = without.report.correspondence->approximation;
  EXPECT_EQ(b.cap_splits, 0);
  EXPECT_GT(a.cap_splits, 0);
  EXPECT_LE(a.source_max_error, 0.25);
  EXPECT_LE(a.max_error_percent, 0.25);
  EXPECT_LE(with.source.rows(), camel.V.rows() + dino.V.rows());
  expect_fewer_facing_against(with, without, camel, dino, 0.9, "the cap splits");  // 93 -> 73 on 2026-12-17
}

// A twist about the mesh's longest box axis (up to 20 degrees at its ends) and a bend across it (10 %
// of the half length at the ends): nearly an isometry, with an exact inverse (the axis coordinate stays).
struct TwistAndBend {
  Eigen::Vector3d centre;
  double half_length = 1;
  int x = 0, y = 1, z = 2;  // the longest axis first

  explicit TwistAndBend(const MatrixX3d& V) {
    const Eigen::Vector3d lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff(), size = hi - lo;
    centre = 0.5 * (lo + hi);
    size.maxCoeff(&x);
    y = (x + 1) % 3;
    z = (x + 2) % 3;
    half_length = 0.5 * size[x];
  }
  Eigen::Vector3d move(const Eigen::Vector3d& p, double sign) const {
    const Eigen::Vector3d q = p - centre;
    const double s = q[x] / half_length, a = sign * 20 * M_PI / 180 * s, bend = 0.1 * half_length * s * s;
    Eigen::Vector3d out = q;
    // Forward: twist, then bend; back: unbend, then untwist.
    const double qy = sign > 0 ? q[y] : q[y] - bend;
    out[y] = std::cos(a) * qy - std::sin(a) * q[z] + (sign > 0 ? bend : 0.0);
    out[z] = std::sin(a) * qy + std::cos(a) * q[z];
    return out + centre;
  }
};

TEST(CommonTriangulation, TheMapBetweenTheLandmarksFollowsTheSurfaces) {
  // The cow against itself twisted and bent, with 10 exact landmarks: the right map is the identity.
  // The distortion phase measures each face of T lifted onto both surfaces; measured between the two
  // domains instead (the surfaces' term weighted 0), points slide 8.7 % of the diagonal on average
  // (the two sphere maps squeeze the legs differently); 5.4 % with it.
  const std::string data = MESHMORPH_DATA_DIR;
  const TriangleMesh cow = read_mesh(data + "/cow.off").mesh;
  const TwistAndBend d(cow.V);
  TriangleMesh bent = cow;
  for (Eigen::Index i = 0; i < bent.V.rows(); ++i) bent.V.row(i) = d.move(cow.V.row(i).transpose(), 1).transpose();
  std::vector<FeaturePair> pairs;
  for (int k = 0; k < 10; ++k) pairs.push_back({37 + 290 * k, 37 + 290 * k, "v" + std::to_string(37 + 290 * k)});
  const MorphResult r = common_morph(cow, bent, pairs);
  expect_certified(r);
  double sum = 0;
  for (Eigen::Index i = 0; i < r.source.rows(); ++i)
    sum += (d.move(r.target.row(i).transpose(), -1) - r.source.row(i).transpose()).norm();
  const double mean_percent = 100 * sum / static_cast<double>(r.source.rows()) / diagonal(cow.V);
  EXPECT_LT(mean_percent, 7.0);
}

TEST(CommonTriangulation, DisksGiveAValidDiskWithinTheToleranceAtBothEnds) {
  const std::string data = MESHMORPH_DATA_DIR;
  const TriangleMesh nefertiti = read_mesh(data + "/nefertiti.off").mesh, lion = read_mesh(data + "/lion-head.off").mesh;
  // The morph bench's automatic pairs for this disk pair.
  const std::vector<FeaturePair> pairs = {{200, 2222, "+y"}, {87, 8088, "-z"}};
  const MorphResult r = common_morph(nefertiti, lion, pairs);
  expect_certified(r);
  for (const MatrixX3d* shape : {&r.source, &r.target}) {
    const MeshReport report = validate_mesh(*shape, r.F);
    EXPECT_EQ(report.topology, Topology::kDisk) << (report.reasons.empty() ? "" : report.reasons.front());
  }
  EXPECT_LE(measure_fidelity(r.source, r.F, nefertiti.V, nefertiti.F).hausdorff_percent, 0.26);
  EXPECT_LE(measure_fidelity(r.target, r.F, lion.V, lion.F).hausdorff_percent, 0.26);
}

}  // namespace
}  // namespace meshmorph
