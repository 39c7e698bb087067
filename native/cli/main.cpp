// meshmorph: the command-line face of the library. Every failure is one line on stderr naming the file
// and the problem, with an exit status below 128; no exception escapes main.

#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "arguments.h"
#include "commands.h"
#include "meshmorph/error.h"

namespace {

constexpr const char* kUsageText =
    "usage: meshmorph COMMAND [ARGS]\n"
    "\n"
    "commands:\n"
    "  info MESH [--json]\n"
    "      validate a mesh and print what was measured (topology: sphere, disk or unsupported)\n"
    "  simplify MESH --vertices N --out OUT [--keep i,j,k] [--collapses LOG.json] [--json]\n"
    "      simplify by edge collapses to N vertices, keeping topology and the listed vertices\n"
    "  param MESH [--method elrp|tutte|mvc|harmonic|curvature|alexa] --out OUT.obj [--report R.json] [--json]\n"
    "      map onto the unit disk (u v 0) or sphere; default ELRP for disks, curvature for closed meshes\n"
    "  morph SOURCE TARGET --pairs PAIRS.json --out OUTDIR [--method common|thesis] [--tolerance PERCENT]\n"
    "        [--frames N] [--interpolation linear|arap] [--radius R] [--steps K] [--max-error PERCENT]\n"
    "        [--stages DIR] [--repair none|safe|fill-holes] [--json]\n"
    "      one mesh in both shapes: OUTDIR/metamesh_source.obj, metamesh_target.obj, report.json, frames\n"
    "\n"
    "Ranges: --vertices 4 or more, --steps 1 to 1000, --radius 0.01 to 4, --max-error 0 or 0.01 to 100,\n"
    "--tolerance 0.01 to 100, --frames 0 or 2 to 1000.\n"
    "Meshes: .off, .obj, .ply, .stl. Exit status: 0 ok, 2 usage, 3 unreadable file, 4 unsupported mesh,\n"
    "5 a baseline map folded (its output is still written).\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace meshmorph::cli;
  const std::vector<std::string> words(argv + (argc > 1 ? 2 : 1), argv + argc);
  const std::string command = argc > 1 ? argv[1] : "";
  try {
    if (command == "info") return run_info(words);
    if (command == "simplify") return run_simplify(words);
    if (command == "param") return run_param(words);
    if (command == "morph") return run_morph(words);
    if (command == "--help" || command == "-h" || command == "help") {
      std::cout << kUsageText;
      return kOk;
    }
    throw UsageError(command.empty() ? "no command given" : "unknown command '" + command + "'");
  } catch (const UsageError& e) {
    // One line: the reason names the option; the usage text would bury it.
    std::cerr << "meshmorph: " << e.what() << " (see 'meshmorph --help')\n";
    return kUsage;
  } catch (const meshmorph::IoError& e) {
    std::cerr << "meshmorph: " << e.what() << '\n';
    return kIoError;
  } catch (const meshmorph::InvalidPairsError& e) {
    std::cerr << "meshmorph: " << e.what() << '\n';
    return kInvalidMesh;
  } catch (const meshmorph::InvalidMeshError& e) {
    std::cerr << "meshmorph: " << e.what() << '\n';
    return kInvalidMesh;
  } catch (const meshmorph::Error& e) {
    // A stage that could not finish within its stated bounds (a cap, a map that folded): not a bug.
    std::cerr << "meshmorph: " << e.what() << '\n';
    return kInternalError;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that the system refuses (too long, no permission): a file problem.
    const std::string path = e.path1().empty() ? std::string() : e.path1().string() + ": ";
    std::cerr << "meshmorph: " << path << e.code().message() << '\n';
    return kIoError;
  } catch (const std::bad_alloc&) {
    std::cerr << "meshmorph: out of memory (the inputs are too large for this machine)\n";
    return kInternalError;
  } catch (const std::exception& e) {
    std::cerr << "meshmorph: internal error: " << e.what() << '\n';
    return kInternalError;
  }
}
