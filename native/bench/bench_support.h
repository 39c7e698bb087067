#pragma once
// What the benchmarks share: the command line, timing, the machine/build lines of the header and the
// 1-to-4 midpoint subdivision that makes a large mesh from a real one.

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "meshmorph/types.h"

namespace meshmorph::bench {

struct Options {
  std::string data_dir = MESHMORPH_DATA_DIR;
  int repeat = 5;
  bool quick = false;
};

// How a program describes itself in its usage and --help text.
struct Usage {
  std::string program;  // e.g. "meshmorph_bench_simplify"
  int default_repeat = 5;
  std::string quick_help;  // what --quick runs, e.g. "one small mesh"
};

// Parses [DATA_DIR] [--repeat N] [--quick] [--help]; a bad word prints the usage and exits with 2,
// --help prints it and exits with 0. --quick sets the repetitions to one.
Options parse_options(int argc, char** argv, const Usage& usage);

template <typename Function>
double seconds(Function&& function) {
  const auto start = std::chrono::steady_clock::now();
  function();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double median(std::vector<double> values);

// The "machine:" and "build:" lines that open every benchmark's output.
void print_machine_and_build();

// One round of 1-to-4 midpoint subdivision: a new vertex at the middle of every edge, each triangle
// replaced by four with the same orientation. Topology is kept, so the result is as valid as the input;
// a boundary edge gets one midpoint, so a disk stays a disk.
TriangleMesh subdivide_midpoints(const TriangleMesh& in);

// Each edge of the faces once, as (smaller, larger) vertex index, sorted: for the floors' Laplacians.
std::vector<std::pair<int, int>> unique_edges(const MatrixX3i& F);

}  // namespace meshmorph::bench
