// meshmorph info MESH [--json]

#include <iomanip>
#include <iostream>

#include "arguments.h"
#include "commands.h"
#include "meshmorph/error.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/validate/report_json.h"

namespace meshmorph::cli {
namespace {

void print_for_a_person(const std::string& path, const nlohmann::json& report) {
  std::cout << path << '\n';
  for (const auto& [key, value] : report.items()) {
    if (key == "reasons" || key == "notes" || key == "warnings") continue;
    std::cout << "  " << std::left << std::setw(24) << key << (value.is_string() ? value.get<std::string>() : value.dump())
              << '\n';
  }
  for (const auto& note : report["notes"]) std::cout << "  note: " << note.get<std::string>() << '\n';
  for (const auto& warning : report["warnings"]) std::cout << "  warning: " << warning.get<std::string>() << '\n';
  for (const auto& reason : report["reasons"]) std::cout << "  unsupported: " << reason.get<std::string>() << '\n';
}

}  // namespace

int run_info(const std::vector<std::string>& words) {
  const Arguments args = parse_arguments(words, {"json"}, {});
  if (args.positional.size() != 1) throw UsageError("info takes exactly one mesh file");
  const std::string& path = args.positional[0];

  const ReadMeshResult input = read_mesh(path);
  const MeshReport report = validate_mesh(input.mesh.V, input.mesh.F);
  nlohmann::json j = to_json(report);
  j["notes"] = input.notes;
  if (args.has("json")) {
    std::cout << j.dump(2) << '\n';
  } else {
    print_for_a_person(path, j);
  }
  // The report is out; an unsupported mesh still fails the command, with the reasons on one line.
  require_supported(report, path);
  return kOk;
}

}  // namespace meshmorph::cli
