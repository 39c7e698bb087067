// meshmorph_bench_param [DATA_DIR] [--repeat N] [--quick]
//
// The parameterization figures of issue 3 on the libcgal-demo data:
// - Table IV.2 form: the four planar methods (ELRP, Tutte, mean value, harmonic) on the disk meshes,
//   with D_S, D_A, D_L, flips and seconds; which method is least distorted how often.
// - Table IV.5 form: curvature-driven against Alexa's relaxation on the sphere meshes, with AD, SD,
//   folds, seconds and the route the curvature method took; the thesis's figures beside ours.
// - Speed: ELRP on a ~52k-vertex disk (mannequin-devil, subdivided once) under 1 s, the sphere maps of
//   man and armadillo under 3 s and 5 s, each against a sparse Cholesky factorization and solve of a
//   Laplacian of the same mesh timed in the same run.
// Exit status 0 unless a default-method map (ELRP, curvature) folds or a mesh cannot be measured.

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bench_support.h"
#include "meshmorph/error.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/parameterize/disk_map.h"
#include "meshmorph/parameterize/distortion.h"
#include "meshmorph/parameterize/sphere_map.h"
#include "meshmorph/parameterize/sphere_validity.h"
#include "meshmorph/validate/validate_mesh.h"

namespace {

using meshmorph::DiskWeights;
using meshmorph::MatrixX2d;
using meshmorph::TriangleMesh;
using meshmorph::bench::median;
using meshmorph::bench::Options;
using meshmorph::bench::seconds;
using SparseMatrix = Eigen::SparseMatrix<double>;

// All the disk-like real meshes of the data set named in issue 3 and the brief (validate_mesh says 'disk').
const std::vector<std::string> kDiskMeshes = {"mushroom",  "nefertiti",   "mannequin-devil",
                                              "lion-head", "three_peaks", "cylinder",
                                              "patch-01",  "plane",       "mesh_with_border"};
// The closed genus-0 meshes of issue 3, then others of the folder that test something the first do not:
// CAD models with sharp creases (fandisk, fandisk_large), a second bear, a needle-thin ellipsoid
// (ellipe0.003), and two small shapes on which Alexa's relaxation folds (u, part), and retinal.
const std::vector<std::string> kSphereMeshes = {
    "cow",     "triceratops",   "dino",     "hand",    "homer",       "bull",   "camel",
    "man",     "armadillo",     "bunny00",  "bear",    "diplodocus",  "blobby", "cactus",
    "fandisk", "fandisk_large", "bear_bis", "retinal", "ellipe0.003", "u",      "part"};
const std::string kQuickDisk = "nefertiti";
const std::string kQuickSphere = "hand";
// Subdivided once for the disk speed target: 12977 vertices -> about 51.8k.
const std::string kSpeedDisk = "mannequin-devil";
constexpr double kDiskTargetSeconds = 1.0;
// The sphere speed targets of issue 3.
const std::vector<std::pair<std::string, double>> kSpeedSpheres = {{"man", 3.0}, {"armadillo", 5.0}};
constexpr double kAimRatio = 3.0;  // issue 3: a fast method approaches the floor; aim for 3x

struct PlanarMethod {
  DiskWeights weights;
  const char* name;
};
const std::array<PlanarMethod, 4> kPlanarMethods = {{{DiskWeights::kElrp, "ELRP"},
                                                     {DiskWeights::kTutte, "Tutte"},
                                                     {DiskWeights::kMeanValue, "mean value"},
                                                     {DiskWeights::kHarmonic, "harmonic"}}};

// Table IV.5 of the thesis, for the meshes that share a name (or a subject) with ours. The thesis's
// meshes came from the Princeton and MPEG-7 sets, at other resolutions.
struct ThesisSphereFigures {
  const char* thesis_name;
  int vertices;
  double ad, sd;                                   // proposed (curvature) method
  std::optional<std::pair<double, double>> alexa;  // none: "Overlapping"
};
const std::map<std::string, ThesisSphereFigures> kThesisSphere = {
    {"man", {"Man", 14603, 0.454, 1.417, std::make_pair(0.793, 1.431)}},
    {"hand", {"Hand", 25001, 0.353, 1.126, std::nullopt}},
    {"dino", {"Dino", 16995, 0.384, 1.417, std::make_pair(0.962, 1.552)}},
    {"bunny00", {"Rabbit", 453, 0.311, 0.682, std::make_pair(0.362, 0.891)}},
};

TriangleMesh load(const Options& options, const std::string& name) {
  return meshmorph::read_mesh(options.data_dir + "/" + name + ".off").mesh;
}

// Throws unless validate_mesh puts the mesh in the expected class, so that a table never silently
// holds a mesh of the wrong kind.
void require_topology(const TriangleMesh& mesh, meshmorph::Topology expected, const std::string& name) {
  const meshmorph::MeshReport report = meshmorph::validate_mesh(mesh.V, mesh.F);
  if (report.topology != expected)
    throw meshmorph::InvalidMeshError(name + " is classified '" + meshmorph::to_string(report.topology) + "', not '" +
                                      meshmorph::to_string(expected) + "'");
}

// %.3g in a field of `width`, with a mark after it (the thesis's bold), or the text for no value.
std::string number(double value, int width = 8, char mark = ' ') {
  char text[64];
  std::snprintf(text, sizeof text, "%*.3g%c", width, value, mark);
  return text;
}
std::string folds(std::size_t flipped, std::size_t degenerate) {
  return degenerate ? std::to_string(flipped) + "+" + std::to_string(degenerate) + "d" : std::to_string(flipped);
}

// ---------------------------------------------------------------------------------------------------
// Table IV.2: disk maps

struct DiskCell {
  meshmorph::DiskDistortion distortion;
  std::size_t flipped = 0, degenerate = 0;
  double seconds = 0;
  std::string error;  // what map_to_disk threw, if it threw
  bool folded() const { return !error.empty() || flipped > 0 || degenerate > 0; }
};

struct DiskRow {
  std::string name;
  std::size_t vertices = 0;
  std::array<DiskCell, 4> cells;
};

// Each method `repeat` times, the method that goes first rotating per repetition; distortion from the
// last map (the maps are deterministic).
DiskRow measure_disk(const std::string& name, const TriangleMesh& mesh, int repeat) {
  DiskRow row;
  row.name = name;
  row.vertices = static_cast<std::size_t>(mesh.V.rows());
  std::array<std::vector<double>, 4> times;
  std::array<std::optional<meshmorph::DiskMap>, 4> maps;
  for (int r = 0; r < repeat; ++r) {
    for (std::size_t k = 0; k < kPlanarMethods.size(); ++k) {
      const std::size_t m = (k + static_cast<std::size_t>(r)) % kPlanarMethods.size();
      if (!row.cells[m].error.empty()) continue;
      try {
        meshmorph::DiskMap map;
        times[m].push_back(seconds([&] { map = meshmorph::map_to_disk(mesh.V, mesh.F, kPlanarMethods[m].weights); }));
        maps[m] = std::move(map);
      } catch (const std::exception& e) {
        row.cells[m].error = e.what();
      }
    }
  }
  for (std::size_t m = 0; m < kPlanarMethods.size(); ++m) {
    DiskCell& cell = row.cells[m];
    if (!cell.error.empty()) continue;
    cell.seconds = median(times[m]);
    cell.flipped = maps[m]->flipped_faces;
    cell.degenerate = maps[m]->degenerate_faces;
    cell.distortion = meshmorph::disk_distortion(mesh.V, mesh.F, maps[m]->uv);
  }
  return row;
}

// Index of the fold-free method with the smallest value, or -1 when all folded.
template <typename Value>
int lowest(const DiskRow& row, Value value) {
  int best = -1;
  for (std::size_t m = 0; m < row.cells.size(); ++m)
    if (!row.cells[m].folded() && (best < 0 || value(row.cells[m]) < value(row.cells[best])))
      best = static_cast<int>(m);
  return best;
}

void print_disk_header() {
  std::printf("== Table IV.2 form: maps onto the unit disk (boundary on the circle by chord length) ==\n");
  std::printf("D_S = sum over faces of (3D area share - uv area share)^2 (IV.48).\n");
  std::printf("D_A = sum over corners of ((angle_3D - angle_uv) / angle_uv)^2 (IV.47; a sum, not a mean).\n");
  std::printf("D_L = IV.49 in SQUARED form, sum over vertices and edges of (3D length share - uv length share)^2\n");
  std::printf("      (as printed IV.49 has no square and sums to exactly 0).\n");
  std::printf(
      "flip = flipped faces (+ degenerate, as 'Nd'); s = median seconds of map_to_disk; '*' = lowest D_S, D_A\n");
  std::printf("or D_L of the fold-free methods on that mesh (the thesis's bold).\n\n");
  std::string groups(24, ' ');
  for (const auto& method : kPlanarMethods) {
    char group[64];
    std::snprintf(group, sizeof group, " | %-37s", method.name);
    groups += group;
  }
  std::printf("%s\n%-17s %6s", groups.substr(0, groups.find_last_not_of(' ') + 1).c_str(), "mesh", "verts");
  for (std::size_t m = 0; m < kPlanarMethods.size(); ++m)
    std::printf(" |%9s%9s%9s%5s%6s", "D_S", "D_A", "D_L", "flip", "s");
  std::printf("\n");
  std::fflush(stdout);
}

void print_disk_row(const DiskRow& row) {
  const int best_area = lowest(row, [](const DiskCell& c) { return c.distortion.area; });
  const int best_angle = lowest(row, [](const DiskCell& c) { return c.distortion.angle; });
  const int best_length = lowest(row, [](const DiskCell& c) { return c.distortion.length; });
  std::printf("%-17s %6zu", row.name.c_str(), row.vertices);
  for (std::size_t m = 0; m < row.cells.size(); ++m) {
    const DiskCell& c = row.cells[m];
    const int i = static_cast<int>(m);
    if (!c.error.empty()) {
      std::printf(" | %-37s", ("error: " + c.error).substr(0, 37).c_str());
      continue;
    }
    std::printf(" |%s%s%s%5s%6.3f", number(c.distortion.area, 8, i == best_area ? '*' : ' ').c_str(),
                number(c.distortion.angle, 8, i == best_angle ? '*' : ' ').c_str(),
                number(c.distortion.length, 8, i == best_length ? '*' : ' ').c_str(),
                folds(c.flipped, c.degenerate).c_str(), c.seconds);
  }
  std::printf("\n");
  std::fflush(stdout);
}

void print_disk_summary(const std::vector<DiskRow>& rows) {
  std::printf("\nper method over %zu meshes (lowest among the fold-free methods of each mesh):\n", rows.size());
  std::printf("  %-12s %11s %11s %11s %12s %8s %10s %9s\n", "method", "lowest D_S", "lowest D_A", "lowest D_L",
              "folded maps", "flipped", "degenerate", "total s");
  for (std::size_t m = 0; m < kPlanarMethods.size(); ++m) {
    int area = 0, angle = 0, length = 0, folded = 0;
    std::size_t flipped = 0, degenerate = 0;
    double total = 0;
    for (const DiskRow& row : rows) {
      const int i = static_cast<int>(m);
      area += lowest(row, [](const DiskCell& c) { return c.distortion.area; }) == i;
      angle += lowest(row, [](const DiskCell& c) { return c.distortion.angle; }) == i;
      length += lowest(row, [](const DiskCell& c) { return c.distortion.length; }) == i;
      folded += row.cells[m].folded();
      flipped += row.cells[m].flipped;
      degenerate += row.cells[m].degenerate;
      total += row.cells[m].seconds;
    }
    const auto n = rows.size();
    std::printf("  %-12s %8d/%-2zu %8d/%-2zu %8d/%-2zu %9d/%-2zu %8zu %10zu %9.3f\n", kPlanarMethods[m].name, area, n,
                angle, n, length, n, folded, n, flipped, degenerate, total);
  }
  std::fflush(stdout);
}

// ---------------------------------------------------------------------------------------------------
// Table IV.5: sphere maps

struct SphereCell {
  meshmorph::SphereDistortion distortion;
  meshmorph::SphereValidity validity;  // from check_sphere_embedding on the returned points
  double seconds = 0;
  double seconds_simplify = 0, seconds_flatten = 0, seconds_insert = 0;  // medians of the library's own split
  std::string route;  // "flattened" or "progressive" (curvature), "relaxation" (alexa)
  int rounds = 0;
  std::size_t coarse_vertices = 0, by_candidates = 0, by_bisector = 0;
  std::string error;
  bool folded() const { return !error.empty() || !validity.valid(); }
};

struct SphereRow {
  std::string name;
  std::size_t vertices = 0;
  SphereCell curvature, alexa;
  std::optional<double> floor_seconds;  // for the speed meshes: the Cholesky floor, timed in the same loop
};

// The floor for a sphere map of this size: SimplicialLDLT (analyze, factorize) and solve of the uniform
// graph Laplacian with vertex 0 pinned (its row and column dropped, which leaves it SPD), right-hand
// sides the centred positions. Matrix assembly is not timed.
struct UniformLaplacianFloor {
  SparseMatrix A;
  Eigen::MatrixXd rhs;

  explicit UniformLaplacianFloor(const TriangleMesh& mesh) {
    const Eigen::Index n = mesh.V.rows();
    const std::vector<std::pair<int, int>> edges = meshmorph::bench::unique_edges(mesh.F);
    std::vector<Eigen::Triplet<double>> entries;
    for (const auto& [a, b] : edges) {
      for (const int v : {a, b})
        if (v > 0) entries.emplace_back(v - 1, v - 1, 1.0);
      if (a > 0) {
        entries.emplace_back(a - 1, b - 1, -1.0);
        entries.emplace_back(b - 1, a - 1, -1.0);
      }
    }
    A.resize(n - 1, n - 1);
    A.setFromTriplets(entries.begin(), entries.end());
    const Eigen::RowVector3d centre = mesh.V.colwise().mean();
    rhs = (mesh.V.bottomRows(n - 1).rowwise() - centre);
  }

  double run() const {
    Eigen::MatrixXd x;
    const double s = seconds([&] {
      Eigen::SimplicialLDLT<SparseMatrix> ldlt(A);
      if (ldlt.info() != Eigen::Success) throw meshmorph::Error("the floor's uniform Laplacian did not factorize");
      x = ldlt.solve(rhs);
    });
    if (!x.allFinite()) throw meshmorph::Error("the floor's solve gave non-finite values");
    return s;
  }
};

void finish_sphere_cell(SphereCell& cell, const TriangleMesh& mesh, const meshmorph::SphereMap& map,
                        const std::vector<double>& times, const std::array<std::vector<double>, 3>& steps) {
  cell.seconds = median(times);
  cell.seconds_simplify = median(steps[0]);
  cell.seconds_flatten = median(steps[1]);
  cell.seconds_insert = median(steps[2]);
  cell.validity = meshmorph::check_sphere_embedding(map.S, mesh.F);
  cell.distortion = meshmorph::sphere_distortion(mesh.V, mesh.F, map.S);
  cell.rounds = map.flattening_rounds;
  cell.coarse_vertices = map.coarse_vertices;
  cell.by_candidates = map.inserted_by_candidates;
  cell.by_bisector = map.inserted_by_bisector;
  if (map.route.rfind("progressive", 0) == 0)
    cell.route = "progressive";
  else if (map.route.rfind("curvature flattening", 0) == 0)
    cell.route = "flattened";
  else
    cell.route = "relaxation";
}

// Curvature and Alexa `repeat` times, alternating which goes first; for the speed meshes the floor too.
SphereRow measure_sphere(const std::string& name, const TriangleMesh& mesh, int repeat, bool with_floor) {
  SphereRow row;
  row.name = name;
  row.vertices = static_cast<std::size_t>(mesh.V.rows());
  meshmorph::SphereMapOptions curvature_options;  // the defaults: what `meshmorph param` runs
  meshmorph::SphereMapOptions alexa_options;
  alexa_options.method = meshmorph::SphereMethod::kAlexa;
  alexa_options.allow_folds = true;
  std::optional<UniformLaplacianFloor> floor;
  if (with_floor) floor.emplace(mesh);

  struct Run {
    SphereCell* cell;
    const meshmorph::SphereMapOptions* options;
    std::vector<double> times;
    std::array<std::vector<double>, 3> steps;
    meshmorph::SphereMap last;
  };
  std::array<Run, 2> runs = {
      {{&row.curvature, &curvature_options, {}, {}, {}}, {&row.alexa, &alexa_options, {}, {}, {}}}};
  std::vector<double> floor_times;
  for (int r = 0; r < repeat; ++r) {
    for (int k = 0; k < 2; ++k) {
      Run& run = runs[(k + r) % 2];
      if (!run.cell->error.empty()) continue;
      try {
        meshmorph::SphereMap map;
        run.times.push_back(seconds([&] { map = meshmorph::map_to_sphere(mesh.V, mesh.F, *run.options); }));
        run.steps[0].push_back(map.seconds_simplify);
        run.steps[1].push_back(map.seconds_flatten);
        run.steps[2].push_back(map.seconds_insert);
        run.last = std::move(map);
      } catch (const std::exception& e) {
        run.cell->error = e.what();
      }
    }
    if (floor) floor_times.push_back(floor->run());
  }
  for (Run& run : runs)
    if (run.cell->error.empty()) finish_sphere_cell(*run.cell, mesh, run.last, run.times, run.steps);
  if (floor) row.floor_seconds = median(floor_times);
  return row;
}

void print_sphere_header() {
  std::printf("\n== Table IV.5 form: maps onto the unit sphere, curvature-driven (default options) against Alexa ==\n");
  std::printf("AD = mean over corners of |angle_3D - angle_sphere| in radians (IV.64); SD = sum over faces of\n");
  std::printf("|3D area share - sphere area share| (IV.65), sphere side on the flat triangles between the points.\n");
  std::printf(
      "folds = flipped + degenerate faces by check_sphere_embedding ('!' if the signed areas do not add up to\n");
  std::printf("4 pi); s = median seconds of map_to_sphere; route: flattened = star-shaped after <rounds> rounds of\n");
  std::printf(
      "curvature flattening, progressive = fallback from a tetrahedron; bisect = vertex splits placed by the\n");
  std::printf("bisector fallback. Alexa: 300 sweeps, allow_folds. thesis = Table IV.5, proposed AD/SD | Alexa AD/SD\n");
  std::printf("(its meshes share only the name: other sources, other vertex counts). '*' = better of the two.\n\n");
  std::printf("%-14s %6s |%-55s |%-30s | %s\n", "", "", " curvature", " alexa", "thesis");
  std::printf("%-14s %6s |%8s %8s %6s %6s %-11s %3s %6s |%8s %8s %6s %6s |\n", "mesh", "verts", "AD", "SD", "folds",
              "s", " route", "rnd", "bisect", "AD", "SD", "folds", "s");
  std::fflush(stdout);
}

std::string sphere_folds(const SphereCell& c) {
  std::string out = folds(c.validity.flipped_faces, c.validity.degenerate_faces);
  if (std::abs(c.validity.total_signed_area - 4 * M_PI) >= 1e-6) out += "!";
  return out;
}

void print_sphere_row(const SphereRow& row) {
  std::printf("%-14s %6zu |", row.name.c_str(), row.vertices);
  const SphereCell& c = row.curvature;
  const SphereCell& a = row.alexa;
  const bool both = c.error.empty() && a.error.empty();
  if (!c.error.empty()) {
    std::printf(" %-54s |", ("error: " + c.error).substr(0, 54).c_str());
  } else {
    std::printf("%s%s%6s %6.3f %-11s %3d %6zu |",
                number(c.distortion.angle, 7, both && c.distortion.angle < a.distortion.angle ? '*' : ' ').c_str(),
                number(c.distortion.area, 7, both && c.distortion.area < a.distortion.area ? '*' : ' ').c_str(),
                sphere_folds(c).c_str(), c.seconds, (" " + c.route).c_str(), c.rounds, c.by_bisector);
  }
  if (!a.error.empty()) {
    std::printf(" %-29s |", ("error: " + a.error).substr(0, 29).c_str());
  } else {
    std::printf("%s%s%6s %6.3f |",
                number(a.distortion.angle, 7, both && a.distortion.angle < c.distortion.angle ? '*' : ' ').c_str(),
                number(a.distortion.area, 7, both && a.distortion.area < c.distortion.area ? '*' : ' ').c_str(),
                sphere_folds(a).c_str(), a.seconds);
  }
  const auto thesis = kThesisSphere.find(row.name);
  if (thesis != kThesisSphere.end()) {
    const ThesisSphereFigures& t = thesis->second;
    char alexa[32] = "overlapping";
    if (t.alexa) std::snprintf(alexa, sizeof alexa, "%.3f/%.3f", t.alexa->first, t.alexa->second);
    std::printf(" %.3f/%.3f | %s (%s, %d v)", t.ad, t.sd, alexa, t.thesis_name, t.vertices);
  }
  std::printf("\n");
  std::fflush(stdout);
}

void print_sphere_summary(const std::vector<SphereRow>& rows) {
  int compared = 0, ad_wins = 0, sd_wins = 0, clean = 0, clean_ad = 0, clean_sd = 0;
  int curvature_folded = 0, alexa_folded = 0;
  std::size_t curvature_faces = 0, alexa_faces = 0;
  double ad_gain = 0, sd_gain = 0;
  for (const SphereRow& row : rows) {
    const SphereCell &c = row.curvature, &a = row.alexa;
    curvature_folded += c.folded();
    alexa_folded += a.folded();
    curvature_faces += c.validity.flipped_faces + c.validity.degenerate_faces;
    alexa_faces += a.validity.flipped_faces + a.validity.degenerate_faces;
    if (!c.error.empty() || !a.error.empty()) continue;
    ++compared;
    ad_wins += c.distortion.angle < a.distortion.angle;
    sd_wins += c.distortion.area < a.distortion.area;
    ad_gain += 1 - c.distortion.angle / a.distortion.angle;
    sd_gain += 1 - c.distortion.area / a.distortion.area;
    if (!a.folded()) {
      ++clean;
      clean_ad += c.distortion.angle < a.distortion.angle;
      clean_sd += c.distortion.area < a.distortion.area;
    }
  }
  std::printf("\ncurvature beats alexa on AD on %d of %d meshes, on SD on %d of %d", ad_wins, compared, sd_wins,
              compared);
  std::printf(" (where alexa does not fold: AD %d of %d, SD %d of %d)\n", clean_ad, clean, clean_sd, clean);
  if (compared > 0)
    std::printf("mean gain of curvature over alexa: AD %+.1f %%, SD %+.1f %% (thesis: AD 36.72 %%, SD 19.04 %%)\n",
                100 * ad_gain / compared, 100 * sd_gain / compared);
  std::printf("folded maps: curvature %d of %zu (%zu faces), alexa %d of %zu (%zu faces)\n", curvature_folded,
              rows.size(), curvature_faces, alexa_folded, rows.size(), alexa_faces);
  std::fflush(stdout);
}

// ---------------------------------------------------------------------------------------------------
// Speed

// The floor for ELRP: the interior system ELRP solves (edge-length weights, boundary fixed where the
// map put it, so the right-hand sides are the same), assembled here from the mesh and solved by one
// SimplicialLDLT (analyze, factorize) and solve. Matrix assembly is not timed.
struct ElrpFloor {
  SparseMatrix A;
  Eigen::MatrixXd rhs;
  std::vector<int> unknown;  // row of each interior vertex, -1 on the boundary
  Eigen::MatrixXd x;

  ElrpFloor(const TriangleMesh& mesh, const meshmorph::DiskMap& map) {
    const Eigen::Index n = mesh.V.rows();
    unknown.assign(static_cast<std::size_t>(n), 0);
    for (const int v : map.boundary) unknown[v] = -1;
    int m = 0;
    for (int& u : unknown)
      if (u == 0) u = m++;
    const std::vector<std::pair<int, int>> edges = meshmorph::bench::unique_edges(mesh.F);
    std::vector<Eigen::Triplet<double>> entries;
    rhs = Eigen::MatrixXd::Zero(m, 2);
    for (const auto& [a, b] : edges) {
      const double l = (mesh.V.row(a) - mesh.V.row(b)).norm();
      for (const auto& [i, j] : {std::make_pair(a, b), std::make_pair(b, a)}) {
        if (unknown[i] < 0) continue;
        entries.emplace_back(unknown[i], unknown[i], l);
        if (unknown[j] >= 0)
          entries.emplace_back(unknown[i], unknown[j], -l);
        else
          rhs.row(unknown[i]) += l * map.uv.row(j);
      }
    }
    A.resize(m, m);
    A.setFromTriplets(entries.begin(), entries.end());
  }

  double run() {
    return seconds([&] {
      Eigen::SimplicialLDLT<SparseMatrix> ldlt(A);
      if (ldlt.info() != Eigen::Success) throw meshmorph::Error("the floor's ELRP system did not factorize");
      x = ldlt.solve(rhs);
    });
  }

  // The same system by conjugate gradients, the solver the thesis names (§IV.2.3), to choose ELRP's
  // solver by measurement: seconds and the largest difference from the direct solution.
  template <typename Preconditioner>
  std::pair<double, double> run_conjugate_gradient() const {
    Eigen::MatrixXd y;
    const double t = seconds([&] {
      Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Preconditioner> cg(A);
      cg.setTolerance(1e-12);
      y = cg.solve(rhs);
    });
    return {t, (y - x).cwiseAbs().maxCoeff()};
  }

  // Largest difference between the floor's solution and the map's interior: shows both solved one system.
  double difference(const meshmorph::DiskMap& map) const {
    double worst = 0;
    for (std::size_t v = 0; v < unknown.size(); ++v)
      if (unknown[v] >= 0)
        worst = std::max(worst, (map.uv.row(static_cast<Eigen::Index>(v)) - x.row(unknown[v])).cwiseAbs().maxCoeff());
    return worst;
  }
};

struct DiskSpeed {
  std::size_t vertices = 0, interior = 0;
  double ours = 0, floor = 0, validate = 0, difference = 0;
  std::size_t flipped = 0, degenerate = 0;
};

// ELRP and its floor `repeat` times, alternating which goes first (ours goes first in the first
// repetition: the floor takes its boundary from it); validate_mesh timed alone, as part of ours' cost.
DiskSpeed measure_disk_speed(const TriangleMesh& mesh, int repeat) {
  DiskSpeed out;
  out.vertices = static_cast<std::size_t>(mesh.V.rows());
  std::vector<double> ours, floor, validate;
  meshmorph::DiskMap map;
  std::optional<ElrpFloor> solver;
  for (int r = 0; r < repeat; ++r) {
    auto run_ours = [&] {
      ours.push_back(seconds([&] { map = meshmorph::map_to_disk(mesh.V, mesh.F, DiskWeights::kElrp); }));
      if (!solver) solver.emplace(mesh, map);
    };
    if (r % 2 == 0) {
      run_ours();
      floor.push_back(solver->run());
    } else {
      floor.push_back(solver->run());
      run_ours();
    }
    validate.push_back(seconds([&] { meshmorph::validate_mesh(mesh.V, mesh.F); }));
  }
  out.interior = static_cast<std::size_t>(solver->A.rows());
  out.ours = median(ours);
  out.floor = median(floor);
  out.validate = median(validate);
  out.difference = solver->difference(map);
  out.flipped = map.flipped_faces;
  out.degenerate = map.degenerate_faces;
  return out;
}

bool print_target(const std::string& what, double value, double target, double floor, bool quick) {
  const bool pass = value < target;
  std::printf("%-46s %7.3f s, target < %.0f s: %s (%.1fx the floor, aim %.0fx)%s\n", what.c_str(), value, target,
              pass ? "PASS" : "FAIL", value / floor, kAimRatio, quick ? " (quick run: not the target mesh)" : "");
  return pass;
}

void print_header(const Options& options) {
  meshmorph::bench::print_machine_and_build();
  std::printf("data:    %s\n", options.data_dir.c_str());
  std::printf("run:     median of %d repetition%s%s\n\n", options.repeat, options.repeat == 1 ? "" : "s",
              options.quick ? " (quick: one disk and one sphere mesh)" : "");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = meshmorph::bench::parse_options(
      argc, argv, {"meshmorph_bench_param", 3, "one small disk and one small sphere mesh"});
  try {
    print_header(options);
    bool default_folded = false;

    // Table IV.2
    print_disk_header();
    std::vector<DiskRow> disk_rows;
    for (const std::string& name : options.quick ? std::vector<std::string>{kQuickDisk} : kDiskMeshes) {
      const TriangleMesh mesh = load(options, name);
      require_topology(mesh, meshmorph::Topology::kDisk, name);
      disk_rows.push_back(measure_disk(name, mesh, options.repeat));
      print_disk_row(disk_rows.back());
      default_folded |= disk_rows.back().cells[0].folded();
    }
    print_disk_summary(disk_rows);

    // Table IV.5
    print_sphere_header();
    std::vector<SphereRow> sphere_rows;
    std::vector<std::pair<std::string, double>> speed_spheres = kSpeedSpheres;
    if (options.quick) speed_spheres = {{kQuickSphere, kSpeedSpheres.front().second}};
    for (const std::string& name : options.quick ? std::vector<std::string>{kQuickSphere} : kSphereMeshes) {
      const TriangleMesh mesh = load(options, name);
      require_topology(mesh, meshmorph::Topology::kSphere, name);
      const bool with_floor = std::any_of(speed_spheres.begin(), speed_spheres.end(),
                                          [&](const auto& target) { return target.first == name; });
      sphere_rows.push_back(measure_sphere(name, mesh, options.repeat, with_floor));
      print_sphere_row(sphere_rows.back());
      default_folded |= sphere_rows.back().curvature.folded();
    }
    print_sphere_summary(sphere_rows);
    for (const SphereRow& row : sphere_rows)
      if (!row.curvature.error.empty())
        std::printf("curvature on %s: %s\n", row.name.c_str(), row.curvature.error.c_str());

    // Speed
    std::printf("\n== Speed (median of %d) ==\n", options.repeat);
    std::printf("floor = Eigen::SimplicialLDLT analyze + factorize + solve, matrix assembled beforehand, same run.\n");
    const std::string disk_source = options.quick ? kQuickDisk : kSpeedDisk;
    const TriangleMesh dense = meshmorph::bench::subdivide_midpoints(load(options, disk_source));
    const DiskSpeed disk = measure_disk_speed(dense, options.repeat);
    default_folded |= disk.flipped > 0 || disk.degenerate > 0;
    std::printf("ELRP on %s subdivided once (%zu vertices, %zu interior): map_to_disk %.3f s (of which validate_mesh\n",
                disk_source.c_str(), disk.vertices, disk.interior, disk.ours);
    std::printf("  alone takes %.3f s); floor %.3f s on the same edge-length-weighted interior system with the same\n",
                disk.validate, disk.floor);
    std::printf("  right-hand sides (max |uv_ours - uv_floor| = %.1e); flip %s\n", disk.difference,
                folds(disk.flipped, disk.degenerate).c_str());
    {
      // The solver choice: direct LDLT (what map_to_disk uses) against conjugate gradients.
      const meshmorph::DiskMap map = meshmorph::map_to_disk(dense.V, dense.F, DiskWeights::kElrp);
      ElrpFloor system(dense, map);
      const double direct = system.run();
      const auto jacobi = system.run_conjugate_gradient<Eigen::DiagonalPreconditioner<double>>();
      const auto ichol = system.run_conjugate_gradient<Eigen::IncompleteCholesky<double>>();
      std::printf("  solver choice on this system: SimplicialLDLT %.3f s; CG + Jacobi %.3f s (max diff %.1e);\n"
                  "  CG + incomplete Cholesky %.3f s (max diff %.1e), tolerance 1e-12\n",
                  direct, jacobi.first, jacobi.second, ichol.first, ichol.second);
    }
    std::vector<std::pair<std::string, SphereRow>> speed_rows;
    for (const auto& [name, target] : speed_spheres) {
      const auto row =
          std::find_if(sphere_rows.begin(), sphere_rows.end(), [&](const SphereRow& r) { return r.name == name; });
      const SphereCell& c = row->curvature;
      if (!c.error.empty()) continue;
      std::printf("curvature sphere map of %s (%zu vertices): %.3f s (simplify %.3f, flatten %.3f, insert %.3f; %s,\n",
                  name.c_str(), row->vertices, c.seconds, c.seconds_simplify, c.seconds_flatten, c.seconds_insert,
                  c.route.c_str());
      std::printf("  %zu coarse vertices, %zu splits by candidates, %zu by bisector); floor %.3f s on the uniform\n",
                  c.coarse_vertices, c.by_candidates, c.by_bisector, *row->floor_seconds);
      std::printf("  Laplacian with vertex 0 pinned (%zu unknowns, 3 right-hand sides)\n", row->vertices - 1);
    }
    std::printf("\n");
    print_target("ELRP, " + std::to_string(disk.vertices) + "-vertex disk", disk.ours, kDiskTargetSeconds, disk.floor,
                 options.quick);
    for (const auto& [name, target] : speed_spheres) {
      const auto row =
          std::find_if(sphere_rows.begin(), sphere_rows.end(), [&](const SphereRow& r) { return r.name == name; });
      const std::string what = "sphere map, " + name + " (" + std::to_string(row->vertices) + " vertices)";
      if (!row->curvature.error.empty()) {
        std::printf("%-46s FAIL (no map: %s)\n", what.c_str(), row->curvature.error.c_str());
        continue;
      }
      print_target(what, row->curvature.seconds, target, *row->floor_seconds, options.quick);
    }

    std::printf("\ndefault methods (ELRP, curvature): %s\n", default_folded
                                                                 ? "FOLDED on at least one mesh (exit status 1)"
                                                                 : "no flipped or degenerate face on any mesh");
    return default_folded ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "meshmorph_bench_param: " << e.what() << " (is the data folder laid out by tools/setup.sh?)\n";
    return 1;
  }
}
