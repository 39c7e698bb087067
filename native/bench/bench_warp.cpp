// meshmorph_bench_warp [DATA_DIR] [--repeat N] [--quick]
//
// The feature-alignment figures of issue 4:
// - Tables V.2 and V.3 form: the thesis's test bed (§V.4.1 in the plane, §V.4.2 out of it) for the RBFs
//   CTPS C2a, CP C2 and Gaussian in steps and the Laplacian variants (classical, UFLC, TLC) in one solve,
//   with min/mean f_ss, dis, inverted triangles and seconds, the thesis's numbers beside ours; then a
//   sweep of support radius and steps for CTPS C2a on case 3.
// - Real sphere maps: 30 consistent pairs on two ~25k-vertex maps (diplodocus -> armadillo) aligned
//   under 1 s, and cow -> triceratops with 7 hand-picked pairs, with a sweep of radius and steps.
// Exit status 0 unless the default warp (CTPS C2a) folds the test bed's plain translation (2D case 1),
// or an alignment with default options fails, leaves a flip or a gap. PASS/FAIL of the 1 s target is
// printed but does not change it.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "bench_support.h"
#include "meshmorph/error.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/parameterize/sphere_map.h"
#include "meshmorph/parameterize/sphere_validity.h"
#include "meshmorph/warp/align_features.h"
#include "meshmorph/warp/laplacian_warp.h"
#include "meshmorph/warp/mesh_quality.h"
#include "meshmorph/warp/radial_basis.h"
#include "meshmorph/warp/rbf_interpolant.h"

namespace {

using meshmorph::LaplacianVariant;
using meshmorph::MatrixX3d;
using meshmorph::MatrixX3i;
using meshmorph::RadialBasis;
using meshmorph::TriangleMesh;
using meshmorph::bench::median;
using meshmorph::bench::Options;
using meshmorph::bench::seconds;

// ---------------------------------------------------------------------------------------------------
// The test bed of §V.4.1: the unit square sampled by 35 points per side (34 intervals), triangulated
// by one diagonal per cell (the thesis's Figure V.8.a shows a regular triangulation; the direction of
// the diagonal is our choice), the 136 boundary nodes fixed.

constexpr int kSide = 35;
constexpr double kInterval = 1.0 / (kSide - 1);

struct TestBed {
  MatrixX3d P;                 // 1225 by 3, z = 0
  MatrixX3i F;                 // 2 * 34^2 faces, counter-clockwise seen from +z
  std::vector<int> boundary;   // 136
  std::vector<int> rectangle;  // the control rectangle's nodes
};

int node(int i, int j) { return j * kSide + i; }

// The control rectangle, 3 by 6 intervals (x by y). The thesis does not say where it starts; we put its
// lower-left corner at node (9, 12), centre (10.5, 15) intervals, so that all three motions stay at
// least 4.5 intervals (more than r) inside the square. Its controls are all 4 x 7 = 28 grid nodes of the
// rectangle ("a rectangular block"), not only its 18 perimeter nodes.
constexpr int kRectI0 = 9, kRectJ0 = 12, kRectW = 3, kRectH = 6;

TestBed make_test_bed() {
  TestBed bed;
  bed.P.resize(kSide * kSide, 3);
  for (int j = 0; j < kSide; ++j)
    for (int i = 0; i < kSide; ++i) {
      bed.P.row(node(i, j)) << i * kInterval, j * kInterval, 0.0;
      if (i == 0 || j == 0 || i == kSide - 1 || j == kSide - 1) bed.boundary.push_back(node(i, j));
      if (i >= kRectI0 && i <= kRectI0 + kRectW && j >= kRectJ0 && j <= kRectJ0 + kRectH) bed.rectangle.push_back(node(i, j));
    }
  bed.F.resize(2 * (kSide - 1) * (kSide - 1), 3);
  int f = 0;
  for (int j = 0; j + 1 < kSide; ++j)
    for (int i = 0; i + 1 < kSide; ++i) {
      bed.F.row(f++) << node(i, j), node(i + 1, j), node(i + 1, j + 1);
      bed.F.row(f++) << node(i, j), node(i + 1, j + 1), node(i, j + 1);
    }
  return bed;
}

// A motion of the rectangle about its centre: scale s, rotation by `degrees` (negative = clockwise, as
// §V.4.2 says; §V.4.1 gives no sense, we take the same), then a translation, in grid intervals.
struct Motion {
  const char* name;
  double dx, dy, dz, degrees, scale;
};
// §V.4.1 gives case 2's translation only for the 3D bed (7, 2); we use it in the plane as well.
const std::array<Motion, 3> kPlaneMotions = {{{"case 1: translate (6, 6)", 6, 6, 0, 0, 1},
                                              {"case 2: translate (7, 2), rotate 45, scale sqrt 2", 7, 2, 0, -45, std::sqrt(2.0)},
                                              {"case 3: translate (12, 4), rotate 90, scale 2", 12, 4, 0, -90, 2}}};
const std::array<Motion, 3> kSpaceMotions = {{{"case 1: translate (6, 6, 10)", 6, 6, 10, 0, 1},
                                              {"case 2: translate (7, 2, 10), rotate 45, scale sqrt 2", 7, 2, 10, -45, std::sqrt(2.0)},
                                              {"case 3: translate (12, 4, 10), rotate 90, scale 2", 12, 4, 10, -90, 2}}};

MatrixX3d rectangle_goals(const TestBed& bed, const Motion& m) {
  const Eigen::RowVector3d centre((kRectI0 + 0.5 * kRectW) * kInterval, (kRectJ0 + 0.5 * kRectH) * kInterval, 0.0);
  const double a = m.degrees * M_PI / 180.0;
  MatrixX3d goals(static_cast<Eigen::Index>(bed.rectangle.size()), 3);
  for (std::size_t k = 0; k < bed.rectangle.size(); ++k) {
    const Eigen::RowVector3d d = bed.P.row(bed.rectangle[k]) - centre;
    goals.row(static_cast<Eigen::Index>(k)) << centre.x() + m.dx * kInterval + m.scale * (std::cos(a) * d.x() - std::sin(a) * d.y()),
        centre.y() + m.dy * kInterval + m.scale * (std::sin(a) * d.x() + std::cos(a) * d.y()), m.dz * kInterval;
  }
  return goals;
}

// The stepped RBF deformation of §V.4: in each of `steps` equal steps the rectangle's nodes move by
// 1/steps of their straight path to the goal, the boundary nodes hold still (zero-displacement
// centres), and every vertex moves by the interpolant fitted to those displacements at the current
// positions. No reprojection (the square is not the unit disk); controls end where the field puts them,
// so dis measures the interpolation error.
MatrixX3d rbf_steps(const TestBed& bed, const MatrixX3d& goals, RadialBasis basis, double radius, int steps) {
  const Eigen::Index nb = static_cast<Eigen::Index>(bed.boundary.size());
  const Eigen::Index nr = static_cast<Eigen::Index>(bed.rectangle.size());
  MatrixX3d P = bed.P, C(nb + nr, 3), D = MatrixX3d::Zero(nb + nr, 3);
  for (Eigen::Index k = 0; k < nb; ++k) C.row(k) = bed.P.row(bed.boundary[k]);
  for (int s = 1; s <= steps; ++s) {
    const double t = static_cast<double>(s) / steps;
    for (Eigen::Index k = 0; k < nr; ++k) {
      const Eigen::RowVector3d start = bed.P.row(bed.rectangle[k]);
      C.row(nb + k) = P.row(bed.rectangle[k]);
      D.row(nb + k) = start + t * (goals.row(k) - start) - P.row(bed.rectangle[k]);
    }
    P += meshmorph::fit_rbf(C, D, basis, radius).evaluate(P);
  }
  return P;
}

MatrixX3d laplacian(const TestBed& bed, const MatrixX3d& goals, LaplacianVariant variant) {
  std::vector<int> handles = bed.boundary;
  handles.insert(handles.end(), bed.rectangle.begin(), bed.rectangle.end());
  MatrixX3d positions(static_cast<Eigen::Index>(handles.size()), 3);
  for (std::size_t k = 0; k < bed.boundary.size(); ++k) positions.row(static_cast<Eigen::Index>(k)) = bed.P.row(bed.boundary[k]);
  positions.bottomRows(goals.rows()) = goals;
  return meshmorph::laplacian_warp(bed.P, bed.F, handles, positions, variant, 1.0);
}

struct BedFigures {
  double fss_min = 0, fss_mean = 0, dis = 0, seconds = 0;
  int inverted = 0;
};

BedFigures measure(const TestBed& bed, const MatrixX3d& goals, const MatrixX3d& X, double secs) {
  BedFigures out;
  const meshmorph::MeshQuality q = meshmorph::size_shape_quality(bed.P, X, bed.F);
  out.fss_min = q.min;
  out.fss_mean = q.mean;
  double dis = 0;
  for (std::size_t k = 0; k < bed.rectangle.size(); ++k) {
    const Eigen::RowVector3d start = bed.P.row(bed.rectangle[k]), goal = goals.row(static_cast<Eigen::Index>(k));
    dis += (goal - X.row(bed.rectangle[k])).norm() / (goal - start).norm() * 100.0;  // V.32
  }
  out.dis = dis / static_cast<double>(bed.rectangle.size());
  for (Eigen::Index f = 0; f < bed.F.rows(); ++f) {
    const Eigen::RowVector3d a = X.row(bed.F(f, 0)), b = X.row(bed.F(f, 1)), c = X.row(bed.F(f, 2));
    if ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x() <= 0) ++out.inverted;  // in the xy plane
  }
  out.seconds = secs;
  return out;
}

// The thesis's rows, Table V.2 (2D) and V.3 (3D, which has no inverted-triangle column: -1).
struct ThesisRow {
  double fss_min, fss_mean, dis;
  int inverted;
  double seconds;
};
const ThesisRow kTableV2[3][6] = {
    {{0.148, 0.271, 6.51e-5, 0, 18.9}, {0.152, 0.270, 0.230, 0, 21.6}, {0.103, 0.258, 0.013, 0, 20.7},
     {0.091, 0.366, 6.030, 0, 0.9}, {0, 0.379, 9.53e-9, 21, 1}, {0, 0.381, 1.41e-9, 15, 1.3}},
    {{0.091, 0.271, 1.13e-5, 0, 19.1}, {0.089, 0.271, 0.456, 0, 17.8}, {0.051, 0.304, 0.031, 0, 20.8},
     {0.106, 0.373, 14.276, 0, 0.9}, {0, 0.386, 1.01e-8, 23, 1}, {0, 0.388, 1.56e-9, 17, 1.9}},
    {{0.021, 0.247, 8.34e-6, 0, 21.1}, {0.017, 0.232, 0.334, 0, 18.6}, {0, 0.198, 0.043, 22, 21.3},
     {0.001, 0.331, 20.501, 0, 0.8}, {0, 0.354, 6.26e-9, 60, 0.9}, {0, 0.355, 1.03e-9, 51, 1.5}}};
const ThesisRow kTableV3[3][6] = {
    {{0.232, 0.598, 0.001, -1, 19.8}, {0.251, 0.597, 0.249, -1, 19.3}, {0.135, 0.605, 0.010, -1, 23.1},
     {0.291, 0.672, 6.031, -1, 0.21}, {0.075, 0.676, 5.50e-9, -1, 0.19}, {0.091, 0.672, 1.01e-9, -1, 0.49}},
    {{0.228, 0.583, 5.64e-6, -1, 21.2}, {0.227, 0.577, 0.331, -1, 18.4}, {0.127, 0.544, 0.020, -1, 21.1},
     {0.301, 0.675, 9.488, -1, 0.22}, {0.081, 0.683, 5.58e-9, -1, 0.21}, {0.092, 0.679, 1.03e-9, -1, 0.73}},
    {{0.118, 0.465, 3.36e-6, -1, 19.7}, {0.104, 0.438, 0.168, -1, 19.1}, {0.064, 0.426, 0.012, -1, 23.8},
     {0.228, 0.613, 14.751, -1, 1.12}, {0.047, 0.623, 4.53e-9, -1, 0.31}, {0.045, 0.618, 8.82e-10, -1, 0.89}}};

struct Method {
  const char* name;
  bool rbf;
  RadialBasis basis;
  LaplacianVariant variant;
};
const std::array<Method, 6> kMethods = {{{"RBF CTPS C2a", true, RadialBasis::kCtpsC2a, LaplacianVariant::kClassical},
                                         {"RBF CP C2", true, RadialBasis::kCpC2, LaplacianVariant::kClassical},
                                         {"RBF Gaussian", true, RadialBasis::kGaussian, LaplacianVariant::kClassical},
                                         {"classical Laplacian", false, RadialBasis::kCtpsC2a, LaplacianVariant::kClassical},
                                         {"UFLC", false, RadialBasis::kCtpsC2a, LaplacianVariant::kUflc},
                                         {"TLC", false, RadialBasis::kCtpsC2a, LaplacianVariant::kTlc}}};

constexpr double kThesisRadius = 4 * kInterval;  // r = 4 grid intervals (§V.4.1), as the brief reads it
// The thesis never gives r's unit. Read as 4 sides of the unit square (a support wider than the whole
// bed, nearly global), the RBF rows reproduce the thesis's pattern (no fold for CTPS C2a and CP C2 in
// any case, Gaussian folding in case 3, min f_ss near 0.02 in case 3, mean f_ss 0.25-0.3); read as 4
// intervals every RBF folds in cases 2 and 3. Both readings are printed.
constexpr double kSquareRadius = 4.0;
constexpr int kThesisSteps = 15;

BedFigures run_method(const TestBed& bed, const MatrixX3d& goals, const Method& method, int repeat, double radius,
                      int steps) {
  MatrixX3d X;
  std::vector<double> times;
  for (int r = 0; r < repeat; ++r)
    times.push_back(seconds([&] {
      X = method.rbf ? rbf_steps(bed, goals, method.basis, radius, steps) : laplacian(bed, goals, method.variant);
    }));
  return measure(bed, goals, X, median(times));
}

std::string inverted_text(int n) { return n < 0 ? "-" : std::to_string(n); }

// Returns whether the default (CTPS C2a) folded anywhere.
bool test_bed_tables(const TestBed& bed, const Options& options) {
  bool default_folded = false;
  for (const bool space : {false, true}) {
    if (options.quick && space) break;
    std::printf("\n== Table %s form: the %s test bed (§V.4.%d) ==\n", space ? "V.3" : "V.2",
                space ? "3D (out of plane)" : "2D", space ? 2 : 1);
    std::printf("RBFs in %d steps, r4h: r = 4 grid intervals (%.4f), r4: r = 4 sides of the square (see the README);\n",
                kThesisSteps, kThesisRadius);
    std::printf("Laplacians: one solve, omega = 1 for the classical one. Thesis: its row for the method (either r).\n");
    std::printf("inv = faces with signed area <= 0 in the xy plane%s; s = median seconds of %d.\n",
                space ? " (seen from above: folds of the projection, not of the surface)" : "", options.repeat);
    std::printf("%-20s | %8s %8s %10s %5s %9s | thesis: %7s %7s %9s %5s %6s\n", "method", "min fss", "mean fss", "dis %",
                "inv", "s", "min", "mean", "dis", "inv", "s");
    const auto& motions = space ? kSpaceMotions : kPlaneMotions;
    for (int c = 0; c < 3; ++c) {
      if (options.quick && c > 0) break;
      std::printf("%s\n", motions[c].name);
      const MatrixX3d goals = rectangle_goals(bed, motions[c]);
      for (std::size_t m = 0; m < kMethods.size(); ++m) {
        if (options.quick && m > 0) break;
        const ThesisRow& t = space ? kTableV3[c][m] : kTableV2[c][m];
        for (const double radius : {kThesisRadius, kSquareRadius}) {
          if (!kMethods[m].rbf && radius != kThesisRadius) continue;
          const BedFigures f = run_method(bed, goals, kMethods[m], options.repeat, radius, kThesisSteps);
          std::string name = kMethods[m].name;
          if (kMethods[m].rbf) name += radius == kThesisRadius ? " r4h" : " r4";
          std::printf("%-20s | %8.3g %8.3f %10.3g %5d %9.4f | thesis: %7.3f %7.3f %9.3g %5s %6.2f\n", name.c_str(),
                      f.fss_min, f.fss_mean, f.dis, f.inverted, f.seconds, t.fss_min, t.fss_mean, t.dis,
                      inverted_text(t.inverted).c_str(), t.seconds);
          // The regression guard: the default warp keeps the plain translation (2D case 1) fold-free
          // under both readings of r.
          if (m == 0 && !space && c == 0 && (f.inverted > 0 || f.fss_min <= 0)) default_folded = true;
          if (options.quick) break;
        }
      }
    }
    std::fflush(stdout);
  }
  return default_folded;
}

void radius_steps_sweep(const TestBed& bed, const Options& options) {
  const MatrixX3d goals = rectangle_goals(bed, kPlaneMotions[2]);
  for (const bool sides : {false, true}) {
    std::printf("\n== CTPS C2a on the 2D case 3: support radius r (%s) x steps ==\n",
                sides ? "sides of the unit square" : "grid intervals");
    std::printf("%4s %6s | %8s %8s %10s %5s %9s\n", "r", "steps", "min fss", "mean fss", "dis %", "inv", "s");
    for (const int r : {2, 4, 6, 10})
      for (const int steps : {1, 5, 15, 50}) {
        const BedFigures f = run_method(bed, goals, kMethods[0], options.repeat, r * (sides ? 1.0 : kInterval), steps);
        std::printf("%4d %6d | %8.3g %8.3f %10.3g %5d %9.4f\n", r, steps, f.fss_min, f.fss_mean, f.dis, f.inverted,
                    f.seconds);
      }
    std::fflush(stdout);
  }
}

// How our test-bed figures differ from the thesis's, and why (the figures are deterministic).
void print_test_bed_notes() {
  std::printf(
      "\nDifferences from Tables V.2/V.3:\n"
      "- r's unit. With r = 4 grid intervals (r4h) every RBF folds the plane in cases 2 and 3: a field of radius 4\n"
      "  intervals moves a node one interval from the block by less than the block, and the lag adds up over the\n"
      "  steps until the node is overrun. Read as 4 sides of the square (r4, a nearly global field) CTPS C2a and\n"
      "  CP C2 stay fold-free in all three plane cases and the Gaussian folds in case 3, as in Table V.2, with min\n"
      "  f_ss 0.013/0.008 in case 3 (thesis 0.021/0.017). The sweeps above show the same for every r and steps >= 5.\n"
      "- mean f_ss: our grid scores 0.866 before any motion (right isosceles faces measured at their first corner);\n"
      "  the thesis's plane means (0.20-0.39) lie below its own out-of-plane ones (0.43-0.68), so it normalized\n"
      "  differently. Compare orderings, not values.\n"
      "- dis: our RBF systems are solved exactly (complete orthogonal decomposition), so dis is round-off, except the\n"
      "  Gaussian at r4 (nearly flat, ill-conditioned: 1-2.4 %%); the thesis's 1e-6..0.5 come from its SVD pseudo-\n"
      "  inverse. UFLC/TLC copy the handles (dis 0; thesis 1e-9). The classical Laplacian misses by 0.5-1.1 %% with\n"
      "  omega = 1 on the row-normalized L, the thesis by 6-20 %% (its omega and normalization are not given).\n"
      "- UFLC and TLC fold the plane as the thesis says (ours 2/4, 22/20, 88/79 faces; thesis 21/15, 23/17, 60/51);\n"
      "  the classical Laplacian folds case 3 here (189 faces) where the thesis reports none.\n"
      "- In 3D the inverted column counts folds of the projection onto the plane (Table V.3 has none).\n"
      "- Seconds: C++ on this machine against the thesis's 2.13 GHz Core2Duo.\n");
}

// ---------------------------------------------------------------------------------------------------
// Real sphere maps

TriangleMesh load(const Options& options, const std::string& name) {
  return meshmorph::read_mesh(options.data_dir + "/" + name + ".off").mesh;
}

struct Mapped {
  std::string name;
  TriangleMesh mesh;
  MatrixX3d S;
};

Mapped map(const Options& options, const std::string& name) {
  Mapped out{name, load(options, name), {}};
  const double secs = seconds([&] { out.S = meshmorph::map_to_sphere(out.mesh.V, out.mesh.F).S; });
  std::printf("sphere map of %s (%td vertices): %.2f s (not timed below)\n", name.c_str(), out.mesh.V.rows(), secs);
  std::fflush(stdout);
  return out;
}

// `count` source vertices by farthest-point sampling (chords) on the source map from vertex 0, each
// paired with the target vertex nearest the same point of the sphere. align_features turns the source
// by the Kabsch rotation of the pairs first; for pairs picked this way it is the identity up to the
// sampling offset, so "the same point after the best rotation" is the same point, and the pairs keep
// their order around each other on both maps (consistent, alignable).
std::vector<meshmorph::FeaturePair> sampled_pairs(const MatrixX3d& Ss, const MatrixX3d& St, int count) {
  std::vector<meshmorph::FeaturePair> pairs;
  Eigen::VectorXd distance = Eigen::VectorXd::Constant(Ss.rows(), 1e300);
  int next = 0;
  for (int k = 0; k < count; ++k) {
    Eigen::Index target = 0;
    (St.rowwise() - Ss.row(next)).rowwise().squaredNorm().minCoeff(&target);
    pairs.push_back({next, static_cast<int>(target), "fps " + std::to_string(k)});
    distance = distance.cwiseMin((Ss.rowwise() - Ss.row(next)).rowwise().norm());
    Eigen::Index farthest = 0;
    distance.maxCoeff(&farthest);
    next = static_cast<int>(farthest);
  }
  return pairs;
}

struct AlignFigures {
  std::optional<meshmorph::AlignResult> result;
  std::string error;
  double seconds = 0;
  std::size_t flips = 0;
  bool embedded = false;
};

AlignFigures run_align(const Mapped& s, const Mapped& t, const std::vector<meshmorph::FeaturePair>& pairs,
                       const meshmorph::AlignOptions& align_options, int repeat) {
  AlignFigures out;
  std::vector<double> times;
  try {
    for (int r = 0; r < repeat; ++r)
      times.push_back(seconds([&] {
        out.result = meshmorph::align_features(s.S, s.mesh.F, t.S, t.mesh.F, meshmorph::WarpDomain::kSphere, pairs,
                                               align_options);
      }));
  } catch (const std::exception& e) {
    out.error = e.what();
    return out;
  }
  out.seconds = median(times);
  const meshmorph::SphereValidity vs = meshmorph::check_sphere_embedding(out.result->source, s.mesh.F);
  const meshmorph::SphereValidity vt = meshmorph::check_sphere_embedding(out.result->target, t.mesh.F);
  out.flips = vs.flipped_faces + vt.flipped_faces + vs.degenerate_faces + vt.degenerate_faces;
  out.embedded = vs.valid() && vt.valid();
  return out;
}

constexpr double kGapLimit = 1e-9;

// One line: seconds, halvings, f_ss (min over both maps, mean of the two means), gap, flips; PASS/FAIL
// against `limit` seconds when given. Returns whether the maps came out right (aligned, no flip, no gap);
// the time does not count, as in bench_param: timings on a shared machine are not a test.
bool print_align(const char* label, const AlignFigures& a, double limit) {
  if (!a.result) {
    std::printf("%-28s fails: %s\n", label, a.error.c_str());
    return false;
  }
  const meshmorph::AlignResult& r = *a.result;
  const bool ok = a.flips == 0 && a.embedded && r.landmark_gap < kGapLimit;
  std::printf("%-28s %8.3f %4d+%-4d %8.4f %8.3f %10.2g %6zu %s", label, a.seconds, r.source_report.halvings,
              r.target_report.halvings, std::min(r.source_report.fss_min, r.target_report.fss_min),
              0.5 * (r.source_report.fss_mean + r.target_report.fss_mean), r.landmark_gap, a.flips,
              a.embedded ? "yes" : "NO");
  if (limit > 0) std::printf("  %s (< %.0f s)", ok && a.seconds < limit ? "PASS" : "FAIL", limit);
  std::printf("\n");
  return ok;
}

void print_align_header() {
  std::printf("%-28s %8s %9s %8s %8s %10s %6s %s\n", "", "s", "halv s+t", "min fss", "mean fss", "gap", "flips",
              "embedded");
}

const std::vector<meshmorph::FeaturePair> kCowTriceratops = {
    {1156, 409, "snout"}, {2334, 2148, "tail"},  {2125, 1366, "foot 1"}, {771, 1239, "foot 2"},
    {2255, 1342, "foot 3"}, {901, 1263, "foot 4"}, {1294, 1181, "horn"}};

bool cow_triceratops(const Options& options) {
  std::printf("\n== cow -> triceratops, 7 pairs (snout, tail, 4 feet, horn), default options ==\n");
  const Mapped cow = map(options, "cow"), tri = map(options, "triceratops");
  print_align_header();
  bool ok = print_align("default (r 2.0, 15 steps)", run_align(cow, tri, kCowTriceratops, {}, options.repeat), 0);
  if (options.quick) return ok;
  std::printf("\nsupport radius x steps (chord units on the unit sphere; one run each):\n");
  print_align_header();
  for (const double radius : {0.5, 1.0, 1.5, 2.0, 3.0})
    for (const int steps : {5, 15, 30}) {
      meshmorph::AlignOptions o;
      o.support_radius = radius;
      o.steps = steps;
      char label[64];
      std::snprintf(label, sizeof label, "r %.1f, %d steps", radius, steps);
      print_align(label, run_align(cow, tri, kCowTriceratops, o, 1), 0);
      std::fflush(stdout);
    }
  return ok;
}

bool large_pairs(const Options& options) {
  std::printf("\n== 30 farthest-point pairs on two ~25k-vertex sphere maps, default options (median of %d) ==\n",
              options.repeat);
  const Mapped s = map(options, "diplodocus"), t = map(options, "armadillo");
  const std::vector<meshmorph::FeaturePair> pairs = sampled_pairs(s.S, t.S, 30);
  double largest = 0;
  for (const auto& p : pairs) largest = std::max(largest, (s.S.row(p.source) - t.S.row(p.target)).norm());
  std::printf("largest chord between paired vertices before warping: %.3g\n", largest);
  print_align_header();
  return print_align("diplodocus -> armadillo", run_align(s, t, pairs, {}, options.repeat), 1.0);
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = meshmorph::bench::parse_options(
      argc, argv, {"meshmorph_bench_warp", 3, "the 2D test bed's case 1 with CTPS C2a and cow -> triceratops"});
  try {
    meshmorph::bench::print_machine_and_build();
    const TestBed bed = make_test_bed();
    std::printf("test bed: %td vertices, %td faces, %zu boundary nodes fixed, %zu control nodes (3 x 6 intervals)\n",
                bed.P.rows(), bed.F.rows(), bed.boundary.size(), bed.rectangle.size());
    bool ok = !test_bed_tables(bed, options);
    if (!options.quick) {
      radius_steps_sweep(bed, options);
      print_test_bed_notes();
    }
    ok &= cow_triceratops(options);
    if (!options.quick) ok &= large_pairs(options);
    std::printf("\n%s\n", ok ? "no fold, no gap: exit 0" : "a default warp folded, failed or left a gap: exit 1");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshmorph_bench_warp: %s\n", e.what());
    return 1;
  }
}
