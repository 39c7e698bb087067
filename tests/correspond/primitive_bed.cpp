// The primitive test bed of issue 11 for the common method (meshmorph/correspond/common_triangulation.h
// through morph() with MorphMethod::kCommon): Blender's default primitives, made here as Blender makes
// them, morphed into each other in every ordered pair, with 1, 2, 3, 4, 6 and 8 feature pairs picked by
// one rule on both meshes. Each morph must succeed, certified fold-free in both domains with exact
// landmarks, under 10,000 vertices; two identical meshes with exact pairs must give the identity (both
// ends within 1e-6 of the diagonal of the input, measured densely). Every case prints its outcome,
// vertices and seconds. Every case is held to the checks (the 44 that failed once pass since 2026-12-16:
// 36 identities, now exact as T starts as the source's map where the rotation aligns the landmarks, and
// 8 cones, now carried by the landmark cage).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "meshmorph/error.h"
#include "meshmorph/measure/fidelity.h"
#include "meshmorph/morph/morph.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

constexpr int kSegments = 32;  // Blender's default for the UV sphere, cylinder and cone

// Every face turned to face away from the origin: each primitive is convex around it.
TriangleMesh outward(MatrixX3d V, const std::vector<std::array<int, 3>>& faces) {
  TriangleMesh m{std::move(V), MatrixX3i(static_cast<Eigen::Index>(faces.size()), 3)};
  for (std::size_t f = 0; f < faces.size(); ++f) {
    auto [a, b, c] = faces[f];
    const Eigen::Vector3d pa = m.V.row(a), pb = m.V.row(b), pc = m.V.row(c);
    if ((pb - pa).cross(pc - pa).dot(pa + pb + pc) < 0) std::swap(b, c);
    m.F.row(static_cast<Eigen::Index>(f)) << a, b, c;
  }
  return m;
}

// An n-gon as Blender triangulates it by default (Beauty aside): a fan from its first corner.
void fan_from_corner(const std::vector<int>& ring, std::vector<std::array<int, 3>>& faces) {
  for (std::size_t i = 1; i + 1 < ring.size(); ++i) faces.push_back({ring[0], ring[i], ring[i + 1]});
}

void fan_from_centre(int centre, const std::vector<int>& ring, std::vector<std::array<int, 3>>& faces) {
  for (std::size_t i = 0; i < ring.size(); ++i) faces.push_back({centre, ring[i], ring[(i + 1) % ring.size()]});
}

// Quads between two rings of the same size, two triangles each.
void band(const std::vector<int>& lower, const std::vector<int>& upper, std::vector<std::array<int, 3>>& faces) {
  const std::size_t n = lower.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    faces.push_back({lower[i], lower[j], upper[j]});
    faces.push_back({lower[i], upper[j], upper[i]});
  }
}

// A ring of kSegments vertices of radius r at height z, appended to V.
std::vector<int> ring(std::vector<Eigen::RowVector3d>& V, double r, double z) {
  std::vector<int> out;
  for (int s = 0; s < kSegments; ++s) {
    const double a = 2 * M_PI * s / kSegments;
    out.push_back(static_cast<int>(V.size()));
    V.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
  return out;
}

MatrixX3d rows(const std::vector<Eigen::RowVector3d>& V) {
  MatrixX3d out(static_cast<Eigen::Index>(V.size()), 3);
  for (std::size_t i = 0; i < V.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = V[i];
  return out;
}

// Cube: 8 corners at +-1, each square face split along a diagonal.
TriangleMesh cube() {
  std::vector<Eigen::RowVector3d> V;
  for (int i = 0; i < 8; ++i) V.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
  std::vector<std::array<int, 3>> faces;
  for (const auto& q : {std::array<int, 4>{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}}) {
    faces.push_back({q[0], q[1], q[2]});
    faces.push_back({q[0], q[2], q[3]});
  }
  return outward(rows(V), faces);
}

// UV sphere: 32 segments, 16 rings, radius 1 (482 vertices), triangle fans at the poles.
TriangleMesh uv_sphere() {
  constexpr int kRings = 16;
  std::vector<Eigen::RowVector3d> V;
  std::vector<std::array<int, 3>> faces;
  V.emplace_back(0, 0, 1);
  std::vector<int> previous;
  for (int r = 1; r < kRings; ++r) {
    const double polar = M_PI * r / kRings;
    const std::vector<int> current = ring(V, std::sin(polar), std::cos(polar));
    if (previous.empty()) fan_from_centre(0, current, faces);
    else band(current, previous, faces);
    previous = current;
  }
  V.emplace_back(0, 0, -1);
  fan_from_centre(static_cast<int>(V.size()) - 1, previous, faces);
  return outward(rows(V), faces);
}

// Icosphere with Blender's default 2 subdivisions: the icosahedron refined once, 42 vertices.
TriangleMesh icosphere() { return test::icosphere(1); }

// Cylinder: radius 1, depth 2, 32 segments; caps either n-gons (triangulated as a fan from a corner,
// 64 vertices) or triangle fans around a centre vertex (66 vertices).
TriangleMesh cylinder(bool centre_fans) {
  std::vector<Eigen::RowVector3d> V;
  std::vector<std::array<int, 3>> faces;
  const std::vector<int> bottom = ring(V, 1, -1), top = ring(V, 1, 1);
  band(bottom, top, faces);
  if (centre_fans) {
    V.emplace_back(0, 0, -1);
    fan_from_centre(static_cast<int>(V.size()) - 1, bottom, faces);
    V.emplace_back(0, 0, 1);
    fan_from_centre(static_cast<int>(V.size()) - 1, top, faces);
  } else {
    fan_from_corner(bottom, faces);
    fan_from_corner(top, faces);
  }
  return outward(rows(V), faces);
}

// Cone: radius 1 at the base, depth 2, 32 segments, the base an n-gon (fan from a corner): 33 vertices.
TriangleMesh cone() {
  std::vector<Eigen::RowVector3d> V;
  std::vector<std::array<int, 3>> faces;
  const std::vector<int> base = ring(V, 1, -1);
  V.emplace_back(0, 0, 1);
  fan_from_centre(static_cast<int>(V.size()) - 1, base, faces);
  fan_from_corner(base, faces);
  return outward(rows(V), faces);
}

struct Primitive {
  std::string name;
  std::function<TriangleMesh()> make;
};

const std::vector<Primitive>& primitives() {
  static const std::vector<Primitive> all = {{"cube", cube},
                                             {"uv_sphere", uv_sphere},
                                             {"icosphere", icosphere},
                                             {"cylinder_ngon", [] { return cylinder(false); }},
                                             {"cylinder_fan", [] { return cylinder(true); }},
                                             {"cone", cone}};
  return all;
}

// The pair-picking rule, the same on every mesh: for each of eight fixed directions in turn, the vertex
// whose direction from the bounding-box centre is closest to it, among those not picked yet. The
// directions point to the corners of a cube, the first four to those of a tetrahedron, tilted so that
// no direction meets a symmetric tie.
std::vector<int> picked_vertices(const MatrixX3d& V, std::size_t n) {
  static const double kDirections[8][3] = {{1, 1, 1},  {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1},
                                           {-1, -1, -1}, {-1, 1, 1},  {1, -1, 1},  {1, 1, -1}};
  const Eigen::RowVector3d centre = 0.5 * (V.colwise().maxCoeff() + V.colwise().minCoeff());
  const Eigen::Matrix3d tilt = (Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX())).toRotationMatrix();
  std::vector<int> out;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d d = tilt * Eigen::Vector3d(kDirections[k][0], kDirections[k][1], kDirections[k][2]).normalized();
    int best = -1;
    double best_cos = -2;
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      const double c = (V.row(i) - centre).normalized().dot(d.transpose());
      if (c > best_cos && std::find(out.begin(), out.end(), static_cast<int>(i)) == out.end()) best_cos = c, best = static_cast<int>(i);
    }
    out.push_back(best);
  }
  return out;
}

std::vector<FeaturePair> picked_pairs(const TriangleMesh& s, const TriangleMesh& t, std::size_t n) {
  const std::vector<int> a = picked_vertices(s.V, n), b = picked_vertices(t.V, n);
  std::vector<FeaturePair> pairs;
  for (std::size_t k = 0; k < n; ++k) pairs.push_back({a[k], b[k], "direction " + std::to_string(k + 1)});
  return pairs;
}

constexpr std::size_t kPairCounts[] = {1, 2, 3, 4, 6, 8};

// "source -> target, n pairs"
std::string case_name(const std::string& s, const std::string& t, std::size_t n) {
  return s + " -> " + t + ", " + std::to_string(n) + (n == 1 ? " pair" : " pairs");
}

// Runs one case; returns what is wrong ("" when it passes every check) and prints one line.
std::string run_case(const Primitive& sp, const Primitive& tp, std::size_t n) {
  const TriangleMesh s = sp.make(), t = tp.make();
  const bool identical = sp.name == tp.name;
  // Identical meshes take exact pairs: the same vertices on both.
  const std::vector<FeaturePair> pairs = picked_pairs(s, identical ? s : t, n);
  MorphOptions options;
  options.method = MorphMethod::kCommon;
  const auto start = std::chrono::steady_clock::now();
  std::ostringstream problem;
  std::size_t vertices = 0;
  try {
    const MorphResult r = morph(s.V, s.F, t.V, t.F, pairs, options);
    vertices = static_cast<std::size_t>(r.source.rows());
    const CommonTriangulationReport& c = r.report.correspondence.value();
    if (!c.fold_free_source || !c.fold_free_target) problem << "not certified fold-free; ";
    if (c.landmarks.landmark_error != 0.0) problem << "landmarks not exact; ";
    if (vertices >= 10000) problem << vertices << " vertices; ";
    if (identical) {
      // 1e-6 of the diagonal is 1e-4 %.
      const double at0 = measure_fidelity(r.source, r.F, s.V, s.F).hausdorff_percent;
      const double at1 = measure_fidelity(r.target, r.F, t.V, t.F).hausdorff_percent;
      if (at0 > 1e-4 || at1 > 1e-4) problem << "not the identity: Hausdorff " << at0 << " % at t = 0, " << at1 << " % at t = 1; ";
    }
  } catch (const std::exception& e) {
    problem << "threw: " << e.what();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << std::left << std::setw(40) << case_name(sp.name, tp.name, n) << (problem.str().empty() ? "ok    " : "FAIL  ")
            << std::setw(6) << vertices << " vertices " << std::fixed << std::setprecision(2) << seconds << " s"
            << (problem.str().empty() ? "" : "  " + problem.str()) << std::endl;
  return problem.str();
}

class PrimitiveBed : public ::testing::TestWithParam<std::pair<std::size_t, std::size_t>> {};

TEST_P(PrimitiveBed, MorphsWithOneToEightPairsFoldFreeUnderTenThousandVertices) {
  const Primitive& s = primitives()[GetParam().first];
  const Primitive& t = primitives()[GetParam().second];
  for (const std::size_t n : kPairCounts) {
    EXPECT_EQ(run_case(s, t, n), "") << case_name(s.name, t.name, n);
  }
}

std::vector<std::pair<std::size_t, std::size_t>> every_ordered_pair() {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t s = 0; s < primitives().size(); ++s)
    for (std::size_t t = 0; t < primitives().size(); ++t) out.emplace_back(s, t);
  return out;
}

INSTANTIATE_TEST_SUITE_P(EveryOrderedPair, PrimitiveBed, ::testing::ValuesIn(every_ordered_pair()),
                         [](const auto& info) {
                           return primitives()[info.param.first].name + "_to_" + primitives()[info.param.second].name;
                         });

TEST(PrimitiveBedMeshes, AreClosedAndOfBlendersSizes) {
  const std::size_t expected[] = {8, 482, 42, 64, 66, 33};
  for (std::size_t k = 0; k < primitives().size(); ++k) {
    const TriangleMesh m = primitives()[k].make();
    EXPECT_EQ(static_cast<std::size_t>(m.V.rows()), expected[k]) << primitives()[k].name;
    EXPECT_EQ(m.F.rows(), 2 * m.V.rows() - 4) << primitives()[k].name;  // closed genus 0: F = 2V - 4
  }
}

}  // namespace
}  // namespace meshmorph
