// meshmorph morph SOURCE TARGET --pairs PAIRS.json --out OUTDIR [--frames N] [--radius R] [--steps K] [--json]

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "arguments.h"
#include "commands.h"
#include "meshmorph/error.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/io/write_mesh.h"
#include "meshmorph/morph/morph.h"

namespace meshmorph::cli {

int run_morph(const std::vector<std::string>& words) {
  const Arguments args = parse_arguments(words, {"json"}, {"pairs", "out", "frames", "radius", "steps"});
  if (args.positional.size() != 2) throw UsageError("morph takes a source and a target mesh file");
  const std::string& source_path = args.positional[0];
  const std::string& target_path = args.positional[1];
  const std::filesystem::path out = args.value("out");
  const long frames = args.has("frames") ? args.integer("frames") : 0;
  if (frames < 0 || frames == 1 || frames > 10000) throw UsageError("--frames must be 0 or 2 to 10000");
  MorphOptions options;
  if (args.has("steps")) options.align.steps = static_cast<int>(args.integer("steps"));
  if (args.has("radius")) {
    try {
      options.align.support_radius = std::stod(args.value("radius"));
    } catch (const std::exception&) {
      throw UsageError("--radius expects a number");
    }
  }

  const ReadMeshResult source = read_mesh(source_path);
  const ReadMeshResult target = read_mesh(target_path);
  const std::vector<FeaturePair> pairs = read_pairs(args.value("pairs"));
  MorphResult result;
  try {
    result = morph(source.mesh.V, source.mesh.F, target.mesh.V, target.mesh.F, pairs, options);
  } catch (const InvalidMeshError& e) {
    // The library names the input as "source" or "target"; the files are what the user knows.
    std::string message = e.what();
    for (const auto& [word, path] : {std::pair{std::string("source"), source_path}, {std::string("target"), target_path}})
      if (message.rfind(word + ": ", 0) == 0) message = path + message.substr(word.size());
    throw InvalidMeshError(message);
  }

  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  MESHMORPH_REQUIRE(std::filesystem::is_directory(out), IoError, out.string(), ": cannot create the folder");
  write_mesh((out / "metamesh_source.obj").string(), result.source, result.F);
  write_mesh((out / "metamesh_target.obj").string(), result.target, result.F);
  for (long k = 0; k < frames; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04ld.obj", k);
    write_mesh((out / name).string(), result.at(static_cast<double>(k) / static_cast<double>(frames - 1)), result.F);
  }
  result.report["source_file"] = source_path;
  result.report["target_file"] = target_path;
  result.report["notes"] = {{"source", source.notes}, {"target", target.notes}};
  std::ofstream report(out / "report.json");
  MESHMORPH_REQUIRE(report.good(), IoError, (out / "report.json").string(), ": cannot open the file for writing");
  report << result.report.dump(2) << '\n';

  if (args.has("json")) {
    std::cout << result.report.dump(2) << '\n';
  } else {
    std::cout << source_path << " -> " << target_path << ": metamesh of " << result.source.rows() << " vertices and "
              << result.F.rows() << " faces, landmark gap " << result.report["alignment"]["landmark_gap"] << ", "
              << result.report["seconds"]["total"].get<double>() << " s; wrote " << out.string() << '\n';
  }
  return kOk;
}

}  // namespace meshmorph::cli
