// The files of tests/data/regressions/: inputs that crashed, hung, exhausted memory or gave the
// wrong message (found by users and by the fuzz targets in native/fuzz), each with the one-line
// outcome that expected.txt gives it. Each is read in a child process limited in time and (outside
// sanitizer builds) address space, so a regression fails here instead of stalling the suite.

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "meshmorph/error.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/io/read_pairs.h"

namespace meshmorph {
namespace {

const std::string kFolder = std::string(MESHMORPH_TEST_DATA_DIR) + "/regressions/";

struct Regression {
  std::string file;
  std::string outcome;  // "ok V F" or "error TEXT"
};
std::ostream& operator<<(std::ostream& out, const Regression& r) { return out << r.file; }

std::vector<Regression> regressions() {
  std::vector<Regression> out;
  std::ifstream in(kFolder + "expected.txt");
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto gap = line.find("  ");
    if (gap == std::string::npos) continue;
    out.push_back({line.substr(0, gap), line.substr(gap + 2)});
  }
  return out;
}

bool ends_with(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

// What reading the file gives, as one line: "ok V F" (pairs: "ok N 0") or "error MESSAGE".
std::string outcome_of(const std::string& path) {
  try {
    if (ends_with(path, ".json")) return "ok " + std::to_string(read_pairs(path).size()) + " 0";
    const ReadMeshResult r = read_mesh(path);
    return "ok " + std::to_string(r.mesh.V.rows()) + " " + std::to_string(r.mesh.F.rows());
  } catch (const IoError& e) {
    return std::string("error ") + e.what();
  } catch (const InvalidPairsError& e) {
    return std::string("error ") + e.what();
  } catch (const std::exception& e) {
    return std::string("internal error ") + e.what();
  }
}

[[noreturn]] void check_under_limits(const Regression& r) {
  alarm(5);
#ifndef __SANITIZE_ADDRESS__
  rlimit limit;
  limit.rlim_cur = limit.rlim_max = rlim_t{1} << 30;
  setrlimit(RLIMIT_AS, &limit);
#endif
  const std::string path = kFolder + r.file;
  const std::string got = outcome_of(path);
  bool good = false;
  if (r.outcome.rfind("ok ", 0) == 0) {
    good = got == r.outcome;
  } else if (r.outcome.rfind("error ", 0) == 0) {
    // One line, naming the file, holding the expected text.
    good = got.rfind("error " + path + ": ", 0) == 0 && got.find(r.outcome.substr(6)) != std::string::npos &&
           got.find('\n') == std::string::npos;
  }
  if (!good) std::fprintf(stderr, "expected \"%s\", got \"%s\"\n", r.outcome.c_str(), got.c_str());
  std::fflush(stderr);
  std::_Exit(good ? 0 : 1);
}

class Regressions : public ::testing::TestWithParam<Regression> {};

TEST_P(Regressions, GiveTheirOneLineOutcome) {
  EXPECT_EXIT(check_under_limits(GetParam()), ::testing::ExitedWithCode(0), "")
      << GetParam().file << " must give \"" << GetParam().outcome << "\" within 5 s and 1 GiB";
}

INSTANTIATE_TEST_SUITE_P(Files, Regressions, ::testing::ValuesIn(regressions()), [](const auto& info) {
  std::string name = info.param.file;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
});

TEST(RegressionList, IsThere) { EXPECT_GE(regressions().size(), 30u) << kFolder << "expected.txt"; }

}  // namespace
}  // namespace meshmorph
