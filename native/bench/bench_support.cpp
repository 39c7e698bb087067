#include "bench_support.h"

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <unordered_map>

namespace meshmorph::bench {
namespace {

[[noreturn]] void usage_error(const Usage& usage, const std::string& message) {
  std::cerr << usage.program << ": " << message << "\n"
            << "usage: " << usage.program << " [DATA_DIR] [--repeat N] [--quick]\n";
  std::exit(2);
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  }
  return "unknown";
}

}  // namespace

Options parse_options(int argc, char** argv, const Usage& usage) {
  Options options;
  options.repeat = usage.default_repeat;
  bool have_dir = false;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--quick") {
      options.quick = true;
    } else if (word == "--repeat") {
      if (i + 1 >= argc) usage_error(usage, "--repeat needs a number");
      char* end = nullptr;
      const long n = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || n < 1 || n > 1000) usage_error(usage, "--repeat must be a whole number from 1 to 1000");
      options.repeat = static_cast<int>(n);
    } else if (word == "--help" || word == "-h") {
      std::cout << "usage: " << usage.program << " [DATA_DIR] [--repeat N] [--quick]\n"
                << "  DATA_DIR   folder with the libcgal-demo *.off meshes (default " MESHMORPH_DATA_DIR ")\n"
                << "  --repeat N repetitions per measurement; medians are reported (default " << usage.default_repeat
                << ")\n"
                << "  --quick    smoke test: " << usage.quick_help << ", one repetition\n";
      std::exit(0);
    } else if (!word.empty() && word[0] == '-') {
      usage_error(usage, "unknown option " + word);
    } else if (!have_dir) {
      options.data_dir = word;
      have_dir = true;
    } else {
      usage_error(usage, "only one data folder may be given");
    }
  }
  if (options.quick) options.repeat = 1;
  return options;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

void print_machine_and_build() {
#ifdef NDEBUG
  const char* asserts = "NDEBUG (assertions off)";
#else
  const char* asserts = "assertions ON (no NDEBUG): timings are about twice a Release build's";
#endif
  const char* build_type = MESHMORPH_BUILD_TYPE;
  std::printf("machine: %ld cores online, CPU %s\n", sysconf(_SC_NPROCESSORS_ONLN), cpu_model().c_str());
  std::printf("build:   CMAKE_BUILD_TYPE=%s, %s, compiler %s\n", *build_type ? build_type : "(none)", asserts,
              __VERSION__);
}

TriangleMesh subdivide_midpoints(const TriangleMesh& in) {
  const auto n_vertices = in.V.rows();
  const auto n_faces = in.F.rows();
  std::unordered_map<std::uint64_t, int> midpoint;
  midpoint.reserve(static_cast<std::size_t>(3 * n_faces / 2 + 16));
  std::vector<double> new_points;  // xyz of the midpoints, in order of creation
  auto middle = [&](int a, int b) {
    const auto lo = static_cast<std::uint64_t>(std::min(a, b));
    const auto hi = static_cast<std::uint64_t>(std::max(a, b));
    const auto [it, added] = midpoint.try_emplace(lo << 32 | hi, static_cast<int>(n_vertices + new_points.size() / 3));
    if (added) {
      for (int c = 0; c < 3; ++c) new_points.push_back(0.5 * (in.V(a, c) + in.V(b, c)));
    }
    return it->second;
  };
  TriangleMesh out;
  out.F.resize(4 * n_faces, 3);
  for (Eigen::Index f = 0; f < n_faces; ++f) {
    const int a = in.F(f, 0), b = in.F(f, 1), c = in.F(f, 2);
    const int ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
    out.F.row(4 * f + 0) << a, ab, ca;
    out.F.row(4 * f + 1) << ab, b, bc;
    out.F.row(4 * f + 2) << ca, bc, c;
    out.F.row(4 * f + 3) << ab, bc, ca;
  }
  out.V.resize(n_vertices + static_cast<Eigen::Index>(new_points.size() / 3), 3);
  out.V.topRows(n_vertices) = in.V;
  out.V.bottomRows(static_cast<Eigen::Index>(new_points.size() / 3)) =
      Eigen::Map<const MatrixX3d>(new_points.data(), static_cast<Eigen::Index>(new_points.size() / 3), 3);
  return out;
}

std::vector<std::pair<int, int>> unique_edges(const MatrixX3i& F) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<std::size_t>(3 * F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

}  // namespace meshmorph::bench
