// Cancellation of a large morph (issue 12): two ~46,000-vertex meshes (cow and triceratops, 1-to-4
// subdivided twice; the demo's pairs keep their indices; or other files, see inputs()) morphed while
// another thread asks the progress callback to stop at a random moment of a chosen stage. The morph
// must end with CancelledError within 0.5 s of the request, whatever the stage, by either method. A
// long test (label "long"): one full morph first to learn how long each stage takes, then 20 cancelled
// ones.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <unordered_map>

#include "meshmorph/error.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/io/read_pairs.h"
#include "meshmorph/morph/morph.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

using Clock = std::chrono::steady_clock;

// 1-to-4 at the edge midpoints; the input's vertices keep their indices (new ones are appended).
TriangleMesh subdivide(const TriangleMesh& in) {
  std::vector<Eigen::RowVector3d> V;
  for (Eigen::Index i = 0; i < in.V.rows(); ++i) V.push_back(in.V.row(i));
  std::unordered_map<long long, int> middle;
  auto midpoint = [&](int a, int b) {
    const long long key = static_cast<long long>(std::min(a, b)) << 32 | static_cast<unsigned>(std::max(a, b));
    const auto [it, added] = middle.emplace(key, static_cast<int>(V.size()));
    if (added) V.push_back(0.5 * (V[a] + V[b]));
    return it->second;
  };
  TriangleMesh out;
  out.F.resize(4 * in.F.rows(), 3);
  for (Eigen::Index f = 0; f < in.F.rows(); ++f) {
    const int a = in.F(f, 0), b = in.F(f, 1), c = in.F(f, 2);
    const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    out.F.row(4 * f) << a, ab, ca;
    out.F.row(4 * f + 1) << ab, b, bc;
    out.F.row(4 * f + 2) << ca, bc, c;
    out.F.row(4 * f + 3) << ab, bc, ca;
  }
  out.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  for (std::size_t i = 0; i < V.size(); ++i) out.V.row(static_cast<Eigen::Index>(i)) = V[i];
  return out;
}

TriangleMesh large(const std::string& name) {
  // MESHMORPH_CANCEL_LEVELS picks another count (the default 2: ~46,000 vertices; 3 gives ~180,000,
  // on which the sphere map's simplification makes degenerate faces today and the morph is refused).
  const char* levels_env = std::getenv("MESHMORPH_CANCEL_LEVELS");
  const int levels = levels_env ? std::atoi(levels_env) : 2;
  TriangleMesh m = test::load_real_mesh(name);
  for (int k = 0; k < levels; ++k) m = subdivide(m);
  return m;
}

// A progress callback that says stop once `cancel` is set, and remembers the stage it was last told.
struct Canceller {
  std::atomic<bool> cancel{false};
  std::mutex mutex;
  std::string stage;
  std::map<std::string, Clock::time_point> entered;  // first call of each stage

  bool operator()(double, const std::string& s) {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      if (s != stage) stage = s;
      entered.emplace(s, Clock::now());
    }
    return !cancel.load();
  }
  bool in(const std::string& s) {
    const std::lock_guard<std::mutex> lock(mutex);
    return entered.count(s) > 0;
  }
};

// The inputs: cow and triceratops subdivided, or MESHMORPH_CANCEL_SOURCE, _TARGET and _PAIRS (mesh files
// and a pairs file, e.g. the 150,000-vertex man and armadillo that meshmorph_bench_morph writes).
struct Inputs {
  TriangleMesh source, target;
  std::vector<FeaturePair> pairs;
};

Inputs inputs() {
  const char* source = std::getenv("MESHMORPH_CANCEL_SOURCE");
  const char* target = std::getenv("MESHMORPH_CANCEL_TARGET");
  const char* pairs = std::getenv("MESHMORPH_CANCEL_PAIRS");
  if (source && target && pairs) {
    return {read_mesh(source).mesh, read_mesh(target).mesh, read_pairs(pairs)};
  }
  return {large("cow"), large("triceratops"),
          read_pairs(std::string(MESHMORPH_SOURCE_DIR) + "/examples/cow_triceratops.json")};
}

// One full morph first to learn how long each stage takes, so that the moments fall inside the stages;
// then 20 morphs cancelled at random moments, the stages in turn.
void cancel_at_twenty_moments(MorphMethod method, const std::vector<std::string>& stages) {
  const Inputs in = inputs();
  const TriangleMesh& source = in.source;
  const TriangleMesh& target = in.target;
  const std::vector<FeaturePair>& pairs = in.pairs;
  std::printf("%s method: source %lld, target %lld vertices\n", to_string(method),
              static_cast<long long>(source.V.rows()), static_cast<long long>(target.V.rows()));
  std::map<std::string, double> seconds;
  {
    const auto start = Clock::now();
    MorphOptions options;
    options.method = method;
    const MorphResult full = morph(source.V, source.F, target.V, target.F, pairs, options);
    for (const auto& s : stages) seconds[s] = full.report.seconds.at(s);
    std::printf("full morph %.1f s:", std::chrono::duration<double>(Clock::now() - start).count());
    for (const auto& s : stages) std::printf(" %s %.2f s", s.c_str(), seconds[s]);
    std::printf("\n");
  }

  std::mt19937 random(12);
  std::map<std::string, double> worst;
  for (int trial = 0; trial < 20; ++trial) {
    const std::string& stage = stages[static_cast<std::size_t>(trial) % stages.size()];
    double delay = std::uniform_real_distribution<double>(0.0, 0.9)(random) * seconds[stage];
    // On a shared machine a stage can run faster than it did in the full morph and end before the
    // moment: then the trial is run again with half the delay (the moment stays inside the stage).
    for (int attempt = 0;; ++attempt, delay *= 0.5) {
      Canceller canceller;
      MorphOptions options;
      options.method = method;
      options.progress = [&](double f, const std::string& s) { return canceller(f, s); };
      Clock::time_point asked = Clock::now();
      std::string asked_in;
      std::atomic<bool> finished{false};
      std::thread watcher([&] {
        while (!canceller.in(stage))
          if (finished)
            return;
          else
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        std::this_thread::sleep_for(std::chrono::duration<double>(delay));
        {
          const std::lock_guard<std::mutex> lock(canceller.mutex);
          asked_in = canceller.stage;
        }
        asked = Clock::now();
        canceller.cancel = true;
      });
      bool cancelled = false;
      try {
        morph(source.V, source.F, target.V, target.F, pairs, options);
      } catch (const CancelledError&) {
        cancelled = true;
      }
      const auto returned = Clock::now();
      finished = true;
      watcher.join();
      if (!cancelled && attempt < 4) continue;
      ASSERT_TRUE(cancelled) << "trial " << trial << ": the morph ended before the cancel in " << stage;
      const double latency = std::chrono::duration<double>(returned - asked).count();
      std::printf("trial %2d: cancel %.2f s into %-12s (seen in %-12s) returned after %.3f s\n", trial, delay,
                  stage.c_str(), asked_in.c_str(), latency);
      std::fflush(stdout);
      worst[asked_in] = std::max(worst[asked_in], latency);
      EXPECT_LT(latency, 0.5) << "trial " << trial << " in " << asked_in;
      break;
    }
  }
  for (const auto& [stage, latency] : worst) std::printf("worst latency in %s: %.3f s\n", stage.c_str(), latency);
}

TEST(CancelMorph, StopsWithinHalfASecondInEveryStage) {
  cancel_at_twenty_moments(MorphMethod::kThesis, {"parameterize", "align", "metamesh", "measure"});
}

TEST(CancelMorph, CommonMethodStopsWithinHalfASecondInEveryStage) {
  // The default method: its correspondence phases poll the callback from their own loops.
  cancel_at_twenty_moments(MorphMethod::kCommon, {"parameterize", "correspond", "measure"});
}

}  // namespace
}  // namespace meshmorph
