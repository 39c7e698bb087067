// meshmorph morph SOURCE TARGET --pairs PAIRS.json --out OUTDIR [--method common|thesis] [--tolerance PERCENT]
//                 [--repair none|safe|fill-holes]
//                 [--frames N] [--interpolation linear|arap] [--radius R] [--steps K] [--max-error PERCENT] [--stages DIR] [--json]

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "arguments.h"
#include "commands.h"
#include "meshmorph/error.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/io/write_file.h"
#include "meshmorph/io/write_mesh.h"
#include "meshmorph/interpolate/shape_interpolation.h"
#include "meshmorph/morph/morph.h"

namespace meshmorph::cli {
namespace {

// A finite number (kept as a function: the morph's options read numbers through it).
double number(const Arguments& args, const std::string& name) { return args.number(name); }

void create_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  std::error_code is_folder_ec;
  MESHMORPH_REQUIRE(std::filesystem::is_directory(folder, is_folder_ec), IoError, folder.string(),
                    ": cannot create the folder", ec ? " (" + ec.message() + ")" : std::string());
}

// Each intermediate mesh as NAME.obj; a simplified mesh's input indices as NAME_index.txt, one a line.
void write_stages(const std::filesystem::path& folder, const std::vector<MorphStage>& stages) {
  create_folder(folder);
  for (const MorphStage& stage : stages) {
    write_mesh((folder / (stage.name + ".obj")).string(), stage.mesh.V, stage.mesh.F);
    if (stage.index.empty()) continue;
    std::string index;
    for (const int i : stage.index) index += std::to_string(i) + '\n';
    write_file((folder / (stage.name + "_index.txt")).string(), index);
  }
}

}  // namespace

int run_morph(const std::vector<std::string>& words) {
  const Arguments args = parse_arguments(words, {"json"}, {"pairs", "out", "frames", "radius", "steps", "max-error", "stages", "method", "tolerance", "interpolation", "repair"});
  if (args.positional.size() != 2) throw UsageError("morph takes a source and a target mesh file");
  const std::string& source_path = args.positional[0];
  const std::string& target_path = args.positional[1];
  const std::filesystem::path out = args.value("out");
  const long frames = args.has("frames") ? args.integer("frames", 0, 1000) : 0;
  if (frames == 1) throw UsageError("--frames must be 0 (none) or 2 to 1000 (the first is t = 0, the last t = 1)");
  const std::string interpolation = args.has("interpolation") ? args.value("interpolation") : "linear";
  if (interpolation != "linear" && interpolation != "arap")
    throw UsageError("--interpolation must be linear or arap, not '" + interpolation + "'");
  MorphOptions options;
  if (args.has("steps")) options.align.steps = static_cast<int>(args.integer("steps", 1, 1000));
  if (args.has("radius")) {
    // In the map's units (chord on the unit sphere, whose diameter is 2; the unit disk's radius):
    // 4 already covers the whole domain, and a tiny radius only divides by nearly zero.
    options.align.support_radius = number(args, "radius");
    if (!(options.align.support_radius >= 0.01 && options.align.support_radius <= 4))
      throw UsageError("--radius must be from 0.01 to 4 (the support radius on the unit sphere or disk), not '" +
                       args.value("radius") + "'");
  }
  if (args.has("max-error")) {
    const double e = options.metamesh.max_error_percent = number(args, "max-error");
    if (!(e == 0 || (e >= 0.01 && e <= 100)))
      throw UsageError("--max-error must be 0 (off) or a percentage from 0.01 to 100, not '" +
                       args.value("max-error") + "'");
  }

  if (args.has("method")) {
    try {
      options.method = parse_morph_method(args.value("method"));
    } catch (const std::invalid_argument&) {
      throw UsageError("--method must be common or thesis, not '" + args.value("method") + "'");
    }
  }
  if (args.has("tolerance")) {
    options.common.tolerance_percent = number(args, "tolerance");
    if (!(options.common.tolerance_percent >= 0.01 && options.common.tolerance_percent <= 100))
      throw UsageError("--tolerance must be a percentage from 0.01 to 100, not '" + args.value("tolerance") + "'");
  }
  if (args.has("repair")) {
    try {
      options.repair = parse_repair_level(args.value("repair"));
    } catch (const std::invalid_argument&) {
      throw UsageError("--repair must be none, safe or fill-holes, not '" + args.value("repair") + "'");
    }
  }
  options.keep_stages = args.has("stages");
  // The folders first: a name the system refuses fails now, not after the morph's minutes.
  create_folder(out);
  if (args.has("stages")) create_folder(args.value("stages"));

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

  write_mesh((out / "metamesh_source.obj").string(), result.source, result.F);
  write_mesh((out / "metamesh_target.obj").string(), result.target, result.F);
  // In-betweens: the linear blend, or as-rigid-as-possible (one factorization, one solve a frame).
  std::unique_ptr<ArapInterpolator> arap;
  if (frames > 0 && interpolation == "arap") arap = std::make_unique<ArapInterpolator>(result.F, result.source, result.target);
  for (long k = 0; k < frames; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04ld.obj", k);
    const double t = static_cast<double>(k) / static_cast<double>(frames - 1);
    write_mesh((out / name).string(), arap ? arap->at(t) : result.at(t), result.F);
  }
  nlohmann::json report = to_json(result.report);
  report["interpolation"] = interpolation;
  if (args.has("stages")) write_stages(args.value("stages"), result.stages);
  report["source_file"] = source_path;
  report["target_file"] = target_path;
  // What reading changed, then what the repairs did (morph's own notes, when it repaired anything).
  nlohmann::json notes = {{"source", source.notes}, {"target", target.notes}};
  if (report.contains("notes"))
    for (const auto& [side, list] : report["notes"].items())
      for (const auto& note : list) notes[side].push_back(note);
  report["notes"] = notes;
  write_file((out / "report.json").string(), report.dump(2) + '\n');

  if (args.has("json")) {
    std::cout << report.dump(2) << '\n';
  } else {
    for (const auto& [side, list] : notes.items())
      for (const auto& note : list)
        std::cout << (side == "source" ? source_path : side == "target" ? target_path : out.string()) << ": "
                  << note.get<std::string>() << '\n';
    std::cout << source_path << " -> " << target_path << ": metamesh of " << result.source.rows() << " vertices and "
              << result.F.rows() << " faces, landmark gap " << result.report.landmark_gap << ", "
              << result.report.seconds.at("total") << " s; wrote " << out.string() << '\n';
  }
  return kOk;
}

}  // namespace meshmorph::cli
