// meshmorph param MESH [--method METHOD] --out OUT.obj [--report R.json] [--json]

#include <iostream>

#include "arguments.h"
#include "commands.h"
#include "meshmorph/error.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/io/write_file.h"
#include "meshmorph/io/write_mesh.h"
#include "meshmorph/parameterize/parameterize.h"

namespace meshmorph::cli {

int run_param(const std::vector<std::string>& words) {
  const Arguments args = parse_arguments(words, {"json"}, {"method", "out", "report"});
  if (args.positional.size() != 1) throw UsageError("param takes exactly one mesh file");
  const std::string& path = args.positional[0];
  const std::string& out_path = args.value("out");
  require_mesh_extension(out_path, "out");
  ParamMethod method = ParamMethod::kDefault;
  try {
    if (args.has("method")) method = parse_param_method(args.value("method"));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }

  const ReadMeshResult input = read_mesh(path);
  Parameterization result;
  try {
    result = parameterize(input.mesh.V, input.mesh.F, method);
  } catch (const Error& e) {
    throw InvalidMeshError(path + ": " + e.what());
  }
  nlohmann::json report = to_json(result.report);
  report["input"] = path;
  report["notes"] = input.notes;
  write_mesh(out_path, result.P, input.mesh.F);
  if (args.has("report")) {
    write_file(args.value("report"), report.dump(2) + '\n');
  }
  if (args.has("json")) {
    std::cout << report.dump(2) << '\n';
  } else {
    std::cout << path << ": " << to_string(result.report.method) << " map onto the "
              << (result.report.disk ? "disk" : "sphere") << ", " << result.report.flipped_faces << " flipped and "
              << result.report.degenerate_faces << " degenerate faces, " << report["distortion"].dump() << ", "
              << result.report.seconds << " s; wrote " << out_path << '\n';
  }
  if (!result.valid) {
    std::cerr << "meshmorph: " << path << ": the " << to_string(method) << " map folds ("
              << result.report.flipped_faces << " flipped, " << result.report.degenerate_faces
              << " degenerate faces); written for comparison only\n";
    return kFolded;
  }
  return kOk;
}

}  // namespace meshmorph::cli
