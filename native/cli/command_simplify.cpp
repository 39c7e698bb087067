// meshmorph simplify MESH --vertices N --out OUT [--keep i,j,k] [--collapses LOG.json] [--json]

#include <chrono>
#include <iostream>

#include <nlohmann/json.hpp>

#include "arguments.h"
#include "commands.h"
#include "meshmorph/error.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/io/write_file.h"
#include "meshmorph/io/write_mesh.h"
#include "meshmorph/simplify/simplify.h"

namespace meshmorph::cli {
namespace {

void write_collapse_log(const std::string& path, const SimplifyResult& result) {
  nlohmann::json log;
  log["input_vertices"] = result.input_vertices;
  log["original_index"] = result.original_index;
  auto& collapses = log["collapses"] = nlohmann::json::array();
  for (const EdgeCollapse& c : result.collapses) collapses.push_back({c.removed, c.kept, c.left, c.right});
  write_file(path, log.dump() + '\n');
}

}  // namespace

int run_simplify(const std::vector<std::string>& words) {
  const Arguments args = parse_arguments(words, {"json"}, {"vertices", "out", "keep", "collapses"});
  if (args.positional.size() != 1) throw UsageError("simplify takes exactly one mesh file");
  const std::string& path = args.positional[0];
  const long vertices = args.integer("vertices", 4, 2147483647L);
  const std::string& out_path = args.value("out");
  require_mesh_extension(out_path, "out");

  SimplifyOptions options;
  options.target_vertices = static_cast<std::size_t>(vertices);
  if (args.has("keep")) options.keep = parse_index_list(args.value("keep"), "keep");

  const ReadMeshResult input = read_mesh(path);

  const auto start = std::chrono::steady_clock::now();
  SimplifyResult result;
  try {
    result = simplify(input.mesh.V, input.mesh.F, options);
  } catch (const InvalidMeshError& e) {
    throw InvalidMeshError(path + ": " + e.what());
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  write_mesh(out_path, result.mesh.V, result.mesh.F);
  if (args.has("collapses")) write_collapse_log(args.value("collapses"), result);

  nlohmann::json summary = {{"input", path},
                            {"output", out_path},
                            {"input_vertices", result.input_vertices},
                            {"input_faces", input.mesh.F.rows()},
                            {"vertices", result.mesh.V.rows()},
                            {"faces", result.mesh.F.rows()},
                            {"collapses", result.collapses.size()},
                            {"reached_target", result.reached_target},
                            {"seconds", seconds},
                            {"notes", input.notes}};
  if (args.has("json")) {
    std::cout << summary.dump(2) << '\n';
  } else {
    std::cout << path << ": " << result.input_vertices << " -> " << result.mesh.V.rows() << " vertices ("
              << result.mesh.F.rows() << " faces) by " << result.collapses.size() << " edge collapses in " << seconds
              << " s; wrote " << out_path << '\n';
    if (!result.reached_target)
      std::cout << "note: no further collapse keeps the topology; stopped above " << vertices << " vertices\n";
  }
  return kOk;
}

}  // namespace meshmorph::cli
