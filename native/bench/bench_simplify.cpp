// meshmorph_bench_simplify [DATA_DIR] [--repeat N] [--quick]
//
// Medians of load, validate and simplify (target 1000 vertices) on the largest real sphere/disk meshes
// of the libcgal-demo data and on a ~100k-vertex mesh made by one 1-to-4 midpoint subdivision of the
// armadillo, each against a plain OpenMesh Decimater with the same modules on the same OmMesh type.
// The requirement (issue 2): ours, with the recording, costs at most 1.3x the baseline on the 100k mesh.

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "bench_support.h"
#include "detail/openmesh_mesh.h"
#include "meshmorph/error.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/simplify/simplify.h"
#include "meshmorph/validate/validate_mesh.h"

namespace {

using meshmorph::TriangleMesh;
using meshmorph::bench::median;
using meshmorph::bench::Options;
using meshmorph::bench::seconds;
using meshmorph::bench::subdivide_midpoints;

constexpr std::size_t kTargetVertices = 1000;
constexpr double kMaxNormalDeviationDegrees = 90.0;
constexpr double kAllowedRatio = 1.3;

// The largest real meshes of the data set that are spheres or disks, largest first.
const std::vector<std::string> kRealMeshes = {"bunny00", "armadillo", "diplodocus", "man", "lion-head"};
// Subdivided once: 26002 vertices -> 104002.
const std::string kSubdivisionSource = "armadillo";
const std::string kQuickMesh = "lion-head";

// A plain OpenMesh Decimater with the modules simplify() uses, on the same mesh type and from the same
// arrays, without validation, recording or compaction into arrays. Returns the vertices left.
std::size_t baseline_decimate(const TriangleMesh& input) {
  using Mesh = meshmorph::detail::OmMesh;
  Mesh mesh = meshmorph::detail::to_openmesh(input.V, input.F);
  mesh.update_face_normals();
  OpenMesh::Decimater::DecimaterT<Mesh> decimater(mesh);
  OpenMesh::Decimater::ModQuadricT<Mesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<Mesh>::Handle normal_flipping;
  decimater.add(quadric);
  decimater.add(normal_flipping);
  decimater.module(quadric).unset_max_err();
  decimater.module(normal_flipping).set_max_normal_deviation(kMaxNormalDeviationDegrees);
  if (!decimater.initialize()) throw meshmorph::Error("OpenMesh's Decimater could not be initialized");
  decimater.decimate_to(kTargetVertices);
  mesh.garbage_collection();
  return mesh.n_vertices();
}

std::size_t ours_simplify(const TriangleMesh& input) {
  meshmorph::SimplifyOptions options;
  options.target_vertices = kTargetVertices;
  options.max_normal_deviation_degrees = kMaxNormalDeviationDegrees;
  const meshmorph::SimplifyResult result = meshmorph::simplify(input.V, input.F, options);
  return static_cast<std::size_t>(result.mesh.V.rows());
}

struct Row {
  std::string name;
  std::size_t vertices = 0;
  std::optional<double> load;  // none for the subdivided mesh, which is made in memory
  double validate = 0;
  double baseline = 0;
  double ours = 0;
  std::size_t baseline_left = 0;  // vertices left, to show both did the same work
  std::size_t ours_left = 0;
  std::string note;  // why simplification was skipped, if it was
};

// Loads (when a path is given), validates and simplifies `repeat` times; baseline and ours alternate
// which goes first so that drift on a shared machine hits both alike.
Row measure(const std::string& name, const std::string& path, const TriangleMesh* given, int repeat) {
  Row row;
  row.name = name;
  std::vector<double> load, validate, baseline, ours;
  TriangleMesh loaded;
  for (int r = 0; r < repeat; ++r) {
    if (!given) load.push_back(seconds([&] { loaded = meshmorph::read_mesh(path).mesh; }));
    const TriangleMesh& mesh = given ? *given : loaded;
    meshmorph::MeshReport report;
    validate.push_back(seconds([&] { report = meshmorph::validate_mesh(mesh.V, mesh.F); }));
    row.vertices = static_cast<std::size_t>(mesh.V.rows());
    if (report.topology == meshmorph::Topology::kUnsupported) {
      row.note = "unsupported topology, not simplified";
      continue;
    }
    auto run_baseline = [&] { baseline.push_back(seconds([&] { row.baseline_left = baseline_decimate(mesh); })); };
    auto run_ours = [&] { ours.push_back(seconds([&] { row.ours_left = ours_simplify(mesh); })); };
    if (r % 2 == 0) {
      run_baseline();
      run_ours();
    } else {
      run_ours();
      run_baseline();
    }
  }
  if (!load.empty()) row.load = median(load);
  row.validate = median(validate);
  if (!baseline.empty()) {
    row.baseline = median(baseline);
    row.ours = median(ours);
  }
  return row;
}

void print_header(const Options& options) {
  meshmorph::bench::print_machine_and_build();
  std::printf("data:    %s\n", options.data_dir.c_str());
  std::printf("run:     target %zu vertices, median of %d repetition%s%s\n\n", kTargetVertices, options.repeat,
              options.repeat == 1 ? "" : "s", options.quick ? " (quick)" : "");
  std::printf("%-22s %8s %8s %10s %11s %8s %7s %11s\n", "mesh", "vertices", "load s", "validate s", "baseline s",
              "ours s", "ratio", "left b/o");
  std::fflush(stdout);
}

void print_row(const Row& row) {
  char load[32] = "-";
  if (row.load) std::snprintf(load, sizeof load, "%.3f", *row.load);
  if (!row.note.empty()) {
    std::printf("%-22s %8zu %8s %10.3f  %s\n", row.name.c_str(), row.vertices, load, row.validate, row.note.c_str());
  } else {
    const std::string left = std::to_string(row.baseline_left) + "/" + std::to_string(row.ours_left);
    std::printf("%-22s %8zu %8s %10.3f %11.3f %8.3f %7.3f %11s\n", row.name.c_str(), row.vertices, load,
                row.validate, row.baseline, row.ours, row.ours / row.baseline, left.c_str());
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const Options options =
      meshmorph::bench::parse_options(argc, argv, {"meshmorph_bench_simplify", 5, "one small mesh"});
  try {
    print_header(options);
    auto path_of = [&](const std::string& name) { return options.data_dir + "/" + name + ".off"; };
    std::vector<Row> rows;
    const std::vector<std::string> names = options.quick ? std::vector<std::string>{kQuickMesh} : kRealMeshes;
    for (const std::string& name : names) {
      rows.push_back(measure(name, path_of(name), nullptr, options.repeat));
      print_row(rows.back());
    }
    if (!options.quick) {
      const TriangleMesh dense = subdivide_midpoints(meshmorph::read_mesh(path_of(kSubdivisionSource)).mesh);
      rows.push_back(measure(kSubdivisionSource + " subdivided", "", &dense, options.repeat));
      print_row(rows.back());
    }
    const Row& judged = rows.back();
    if (!judged.note.empty()) {
      std::printf("\n%s: %s; no ratio to judge\n", judged.name.c_str(), judged.note.c_str());
      return 1;
    }
    const double ratio = judged.ours / judged.baseline;
    const bool pass = ratio <= kAllowedRatio;
    std::printf("\nratio ours/baseline on %s (%zu -> %zu vertices): %.3f, limit %.1f: %s%s\n", judged.name.c_str(),
                judged.vertices, kTargetVertices, ratio, kAllowedRatio, pass ? "PASS" : "FAIL",
                options.quick ? " (quick run: not the 100k mesh)" : "");
    return 0;  // the verdict is a figure to read, not a test: timings on a shared machine vary
  } catch (const std::exception& e) {
    std::cerr << "meshmorph_bench_simplify: " << e.what() << " (is the data folder laid out by tools/setup.sh?)\n";
    return 1;
  }
}
