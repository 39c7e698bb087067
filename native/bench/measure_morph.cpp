// meshmorph_measure_morph METAMESH.obj INPUT.off [--samples N] [--seed S] [--json]
//
// How faithfully a morph's metamesh (metamesh_source.obj or metamesh_target.obj of `meshmorph morph`)
// takes the shape of its input: measure_fidelity's dense distances, faces against the input, area and
// angle figures, plus the self-intersecting face pairs of both meshes, and the seconds each part took.
// Exit status 0, 2 for wrong usage, 3 for a file that cannot be read or a mesh that cannot be measured.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_support.h"
#include "meshmorph/error.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/measure/fidelity.h"
#include "meshmorph/measure/fidelity_json.h"
#include "meshmorph/measure/self_intersections.h"

namespace {

constexpr const char* kUsage =
    "usage: meshmorph_measure_morph METAMESH.obj INPUT.off [--samples N] [--seed S] [--json]";

[[noreturn]] void usage_error(const std::string& message) {
  std::cerr << "meshmorph_measure_morph: " << message << "\n" << kUsage << "\n";
  std::exit(2);
}

unsigned long long whole_number(const char* text, const char* option) {
  char* end = nullptr;
  const unsigned long long n = std::strtoull(text, &end, 10);
  if (*text == '\0' || *text == '-' || *end != '\0') usage_error(std::string(option) + " needs a whole number");
  return n;
}

struct Arguments {
  std::string metamesh, input;
  meshmorph::FidelityOptions options;
  bool json = false;
};

Arguments parse(int argc, char** argv) {
  Arguments a;
  int positional = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--help" || word == "-h") {
      std::cout << kUsage << "\n"
                << "  --samples N  random points on each surface besides its vertices (default 50000)\n"
                << "  --seed S     seed of the random points (default 1); the same seed repeats the figures\n"
                << "  --json       one JSON object instead of text\n";
      std::exit(0);
    } else if (word == "--json") {
      a.json = true;
    } else if (word == "--samples" || word == "--seed") {
      if (i + 1 >= argc) usage_error(word + " needs a number");
      const unsigned long long n = whole_number(argv[++i], word.c_str());
      if (word == "--samples")
        a.options.samples = static_cast<std::size_t>(n);
      else
        a.options.seed = n;
    } else if (!word.empty() && word[0] == '-') {
      usage_error("unknown option " + word);
    } else if (positional == 0) {
      a.metamesh = word, ++positional;
    } else if (positional == 1) {
      a.input = word, ++positional;
    } else {
      usage_error("one metamesh and one input, not more");
    }
  }
  if (positional != 2) usage_error("a metamesh and its input are needed");
  return a;
}

// The metamesh's crossing pairs that lie (by the midpoint of their faces' centroids) within 1 % of the
// input's diagonal of a face of the input's own crossings: where the input passes through itself, an
// approximation of it does too, with its own count of pairs.
std::size_t pairs_near_the_inputs_own(const meshmorph::TriangleMesh& metamesh, const std::vector<std::pair<int, int>>& pairs,
                                      const meshmorph::TriangleMesh& input, const std::vector<std::pair<int, int>>& own) {
  const auto centroid = [](const meshmorph::TriangleMesh& m, int f) {
    return Eigen::Vector3d((m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))).transpose() / 3.0);
  };
  const double near = 0.01 * (input.V.colwise().maxCoeff() - input.V.colwise().minCoeff()).norm();
  std::vector<Eigen::Vector3d> crossing;
  for (const auto& [f, g] : own) {
    crossing.push_back(centroid(input, f));
    crossing.push_back(centroid(input, g));
  }
  std::size_t count = 0;
  for (const auto& [f, g] : pairs) {
    const Eigen::Vector3d x = 0.5 * (centroid(metamesh, f) + centroid(metamesh, g));
    count += std::any_of(crossing.begin(), crossing.end(), [&](const Eigen::Vector3d& y) { return (x - y).norm() <= near; });
  }
  return count;
}

void print_for_a_person(const Arguments& a, const nlohmann::json& j) {
  const nlohmann::json& f = j["fidelity"];
  std::printf("metamesh %s (%zu faces) against %s\n", a.metamesh.c_str(), f["metamesh_faces"].get<std::size_t>(),
              a.input.c_str());
  std::printf("samples: %zu on the metamesh, %zu on the input (vertices + %zu random each, seed %llu)\n",
              f["metamesh_samples"].get<std::size_t>(), f["input_samples"].get<std::size_t>(), a.options.samples,
              static_cast<unsigned long long>(a.options.seed));
  std::printf(
      "distance, %% of the input's diagonal: hausdorff %.4f  mean %.4f  metamesh->input %.4f  "
      "input->metamesh %.4f\n",
      f["hausdorff_percent"].get<double>(), f["mean_percent"].get<double>(),
      f["metamesh_to_input_percent"].get<double>(), f["input_to_metamesh_percent"].get<double>());
  std::printf("faces facing against the input: %zu   degenerate: %zu   area ratio: %.5f\n",
              f["facing_against"].get<std::size_t>(), f["degenerate_faces"].get<std::size_t>(),
              f["area_ratio"].get<double>());
  std::printf("smallest angle, faces:");
  for (const auto& bin : f["min_angle_histogram"])
    std::printf("  [%g,%g) %zu", bin["from"].get<double>(), bin["to"].get<double>(), bin["faces"].get<std::size_t>());
  std::printf("\nself-intersecting face pairs: metamesh %zu (%zu within 1 %% of the diagonal of the input's own), input %zu\n",
              j["self_intersections"]["metamesh"].get<std::size_t>(),
              j["self_intersections"]["metamesh_near_input_crossings"].get<std::size_t>(),
              j["self_intersections"]["input"].get<std::size_t>());
  std::printf("seconds: fidelity %.3f, self-intersections %.3f (metamesh) + %.3f (input)\n",
              j["seconds"]["fidelity"].get<double>(), j["seconds"]["self_intersections_metamesh"].get<double>(),
              j["seconds"]["self_intersections_input"].get<double>());
}

}  // namespace

int main(int argc, char** argv) {
  const Arguments a = parse(argc, argv);
  try {
    const meshmorph::TriangleMesh metamesh = meshmorph::read_mesh(a.metamesh).mesh;
    const meshmorph::TriangleMesh input = meshmorph::read_mesh(a.input).mesh;
    meshmorph::Fidelity fidelity;
    std::vector<std::pair<int, int>> crossings_metamesh, crossings_input;
    using meshmorph::bench::seconds;
    const double fidelity_s =
        seconds([&] { fidelity = meshmorph::measure_fidelity(metamesh.V, metamesh.F, input.V, input.F, a.options); });
    const double metamesh_s =
        seconds([&] { crossings_metamesh = meshmorph::self_intersecting_pairs(metamesh.V, metamesh.F); });
    const double input_s = seconds([&] { crossings_input = meshmorph::self_intersecting_pairs(input.V, input.F); });
    const std::size_t near_input = pairs_near_the_inputs_own(metamesh, crossings_metamesh, input, crossings_input);
    const nlohmann::json j = {{"metamesh", a.metamesh},
                              {"input", a.input},
                              {"seed", a.options.seed},
                              {"fidelity", meshmorph::to_json(fidelity)},
                              {"self_intersections",
                               {{"metamesh", crossings_metamesh.size()},
                                {"input", crossings_input.size()},
                                {"metamesh_near_input_crossings", near_input}}},
                              {"seconds",
                               {{"fidelity", fidelity_s},
                                {"self_intersections_metamesh", metamesh_s},
                                {"self_intersections_input", input_s}}}};
    if (a.json)
      std::cout << j.dump(2) << "\n";
    else
      print_for_a_person(a, j);
  } catch (const meshmorph::Error& e) {
    std::cerr << "meshmorph_measure_morph: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
