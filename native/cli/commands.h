#pragma once
// The subcommands of `meshmorph`; each returns the process exit status.

#include <string>
#include <vector>

namespace meshmorph::cli {

// Exit statuses, all below 128 so that a shell never mistakes them for a signal.
enum ExitStatus : int {
  kOk = 0,
  kInternalError = 1,
  kUsage = 2,
  kIoError = 3,
  kInvalidMesh = 4,
  kFolded = 5,  // a baseline parameterization folded; its output is written for comparison
};

int run_info(const std::vector<std::string>& words);
int run_simplify(const std::vector<std::string>& words);
int run_param(const std::vector<std::string>& words);
int run_morph(const std::vector<std::string>& words);

}  // namespace meshmorph::cli
