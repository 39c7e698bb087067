// meshmorph_bench_morph [DATA_DIR] [--repeat N] [--quick]
//
// The end-to-end morph figures of issue 5 on the libcgal-demo data:
// - Table VI.1 form: `meshmorph::morph` on real pairs of one kind (five sphere pairs, two disk pairs):
//   input and metamesh counts, their ratio, split depth, crowded faces, the two-sided Hausdorff error at
//   t = 0 and t = 1, the landmark gap, seconds and peak memory; the thesis's rows after ours.
// - Speed: cow -> triceratops < 1 s, man -> armadillo < 5 s, and two ~150,000-vertex meshes < 30 s with
//   peak memory < 2 GiB, each with the library's split of the time by stage and against a floor timed in
//   the same run (one sparse Cholesky factorization and solve per input mesh).
// - Methods compared: every case also with MorphMethod::kCommon, the thesis as the baseline: metamesh size
//   and wall time with their ratios to the thesis, the dense fidelity (measure_fidelity, self-intersections
//   against the input's) at t = 0 and t = 1, the common report's fold_free flags, or the refusal.
// Every morph and every floor runs in a child process of its own (fork, then wait4), so that each peak
// resident size is that one run's and not the largest so far.
// Exit status 0 unless a thesis morph fails, its metamesh is not a valid mesh of the inputs' kind, or it
// does not reproduce the target at t = 1, or a common morph returns an invalid metamesh (its refusal is a
// result, not a failure). PASS/FAIL against the limits is printed but does not change it: timings on a
// shared machine are not a test.

#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <new>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_support.h"
#include "meshmorph/error.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/io/write_mesh.h"
#include "meshmorph/measure/fidelity.h"
#include "meshmorph/measure/fidelity_json.h"
#include "meshmorph/measure/self_intersections.h"
#include "meshmorph/morph/morph.h"
#include "meshmorph/normalize/normalize.h"
#include "meshmorph/parameterize/parameterize.h"
#include "meshmorph/validate/validate_mesh.h"

namespace {

using meshmorph::FeaturePair;
using meshmorph::MatrixX3d;
using meshmorph::TriangleMesh;
using meshmorph::bench::median;
using meshmorph::bench::Options;
using meshmorph::bench::seconds;
using json = nlohmann::json;

// ---------------------------------------------------------------------------------------------------
// Child processes

struct ChildResult {
  json value;           // what the child returned, or {"error": ...}
  double peak_mib = 0;  // ru_maxrss of the child
};

ChildResult run_in_child(const std::function<json()>& work);

std::vector<FeaturePair> pairs_from_json(const json& j) {
  std::vector<FeaturePair> out;
  for (const auto& p : j) out.push_back({p[0].get<int>(), p[1].get<int>(), p[2].get<std::string>()});
  return out;
}

// ---------------------------------------------------------------------------------------------------
// Meshes and pairs

// A real mesh of the data folder, optionally refined by `subdivisions` rounds of 1-to-4 midpoint
// subdivision (bench_support) and then, when `refine_to` is more than that gives, by splitting its
// longest edges at their midpoints until it has `refine_to` vertices (refine_longest_edges), so that a
// mesh lands on a wanted size: a round of subdivision multiplies the vertices by about 4.
struct MeshSpec {
  std::string name;
  int subdivisions = 0;
  std::size_t refine_to = 0;

  bool prepared() const { return subdivisions > 0 || refine_to > 0; }
};

enum class Landmarks { kFile, kExtremal };

struct Case {
  std::string label;
  MeshSpec source, target;
  meshmorph::Topology kind;
  Landmarks landmarks = Landmarks::kExtremal;
  std::string pairs_file;  // for kFile, relative to the repository
  double limit_seconds = 0;  // 0: no target of the issue
};

const char* kRepository = MESHMORPH_SOURCE_DIR;

// Pairs for the Table VI.1 form: the demo's hand-picked pairs for cow -> triceratops; for the others
// automatic ones (extremal vertices in the principal frame, see extremal_pairs), not anatomical.
Case extremal(const std::string& source, const std::string& target, meshmorph::Topology kind, double limit = 0) {
  return {source + " -> " + target, {source}, {target}, kind, Landmarks::kExtremal, "", limit};
}

const std::vector<Case> kTableCases = {
    {"cow -> triceratops", {"cow"}, {"triceratops"}, meshmorph::Topology::kSphere, Landmarks::kFile,
     "examples/cow_triceratops.json", 1.0},
    extremal("dino", "camel", meshmorph::Topology::kSphere),
    extremal("bull", "bear", meshmorph::Topology::kSphere),
    extremal("homer", "man", meshmorph::Topology::kSphere),
    extremal("man", "armadillo", meshmorph::Topology::kSphere, 5.0),
    extremal("nefertiti", "lion-head", meshmorph::Topology::kDisk),
    extremal("lion-head", "mannequin-devil", meshmorph::Topology::kDisk),
};

// Two ~150,000-vertex meshes: man and armadillo subdivided once (69,974 and 104,002 vertices), then their
// longest edges split until each has 150,000 (a second round would overshoot: 279,890 and 416,002).
constexpr std::size_t kLargeVertices = 150000;
const Case kLargeCase = {"man -> armadillo, 150k each",
                         {"man", 1, kLargeVertices},
                         {"armadillo", 1, kLargeVertices},
                         meshmorph::Topology::kSphere,
                         Landmarks::kExtremal,
                         "",
                         30.0};
constexpr double kLargeMemoryLimitMiB = 2048.0;
constexpr unsigned kLargeCommonWallSeconds = 120;

TriangleMesh load(const Options& options, const std::string& name) {
  return meshmorph::read_mesh(options.data_dir + "/" + name + ".off").mesh;
}

// Extremal landmarks: both meshes put in their own principal frame (meshmorph::compute_normalization:
// axes by decreasing variance, signs fixed by the third moment), then on each the vertex farthest along
// +x, -x, +y, -y, +z, -z: six candidate pairs (a vertex extreme in two directions is used once). They are
// reproducible and need no user, but geometric, not anatomical: the principal frames of two shapes need
// not match up, and the six points need not lie in the same order on the two maps. So the candidates are
// taken in that order and each kept only if align_features, on the same maps the morph will compute,
// aligns it together with those kept before it (a pair whose order on the maps differs folds the warp).
struct ChosenPairs {
  std::vector<FeaturePair> pairs;
  std::vector<std::string> dropped;  // candidates the warp could not align with the ones kept
};

ChosenPairs extremal_pairs(const TriangleMesh& source, const TriangleMesh& target, meshmorph::Topology kind) {
  const MatrixX3d S = meshmorph::compute_normalization(source.V).apply(source.V);
  const MatrixX3d T = meshmorph::compute_normalization(target.V).apply(target.V);
  const std::array<const char*, 6> names = {"+x", "-x", "+y", "-y", "+z", "-z"};
  const meshmorph::Parameterization Ps = meshmorph::parameterize(source.V, source.F);
  const meshmorph::Parameterization Pt = meshmorph::parameterize(target.V, target.F);
  const auto domain = kind == meshmorph::Topology::kSphere ? meshmorph::WarpDomain::kSphere : meshmorph::WarpDomain::kDisk;
  ChosenPairs out;
  for (int k = 0; k < 6; ++k) {
    const int axis = k / 2;
    const double sign = k % 2 ? -1.0 : 1.0;
    Eigen::Index s = 0, t = 0;
    (sign * S.col(axis)).maxCoeff(&s);
    (sign * T.col(axis)).maxCoeff(&t);
    const bool repeated = std::any_of(out.pairs.begin(), out.pairs.end(), [&](const FeaturePair& p) {
      return p.source == static_cast<int>(s) || p.target == static_cast<int>(t);
    });
    if (repeated) {
      out.dropped.push_back(std::string(names[k]) + " (repeated vertex)");
      continue;
    }
    std::vector<FeaturePair> candidate = out.pairs;
    candidate.push_back({static_cast<int>(s), static_cast<int>(t), names[k]});
    try {
      meshmorph::align_features(Ps.P, source.F, Pt.P, target.F, domain, candidate);
      out.pairs = std::move(candidate);
    } catch (const meshmorph::InvalidPairsError&) {
      out.dropped.push_back(names[k]);
    }
  }
  return out;
}

// A case's pairs in the pairs JSON format, so that it reruns with `meshmorph morph --pairs`.
void write_pairs(const std::filesystem::path& path, const std::vector<FeaturePair>& pairs) {
  json file = {{"pairs", json::array()}};
  for (const FeaturePair& p : pairs) file["pairs"].push_back({{"source", p.source}, {"target", p.target}, {"name", p.name}});
  std::ofstream(path) << file.dump(2) << "\n";
}

// The folder MESHMORPH_BENCH_WORKDIR names (made if missing), where the bench keeps what a rerun of a
// case needs: the large case's meshes and every case's pairs; none when it is unset.
std::optional<std::filesystem::path> kept_workdir() {
  const char* keep = std::getenv("MESHMORPH_BENCH_WORKDIR");
  if (!keep || !*keep) return std::nullopt;
  std::filesystem::create_directories(keep);
  return std::filesystem::path(keep);
}

// The pairs of a table case. Extremal pairs are chosen
// in a child (two maps and up to six warps, not timed), so that their memory stays out of this process.
ChosenPairs case_pairs(const Options& options, const Case& c) {
  ChosenPairs out;
  if (c.landmarks == Landmarks::kFile) {
    out.pairs = meshmorph::read_pairs(std::string(kRepository) + "/" + c.pairs_file);
    return out;
  }
  const ChildResult child = run_in_child([&] {
    const ChosenPairs chosen = extremal_pairs(load(options, c.source.name), load(options, c.target.name), c.kind);
    json pairs = json::array();
    for (const FeaturePair& p : chosen.pairs) pairs.push_back({p.source, p.target, p.name});
    return json{{"pairs", pairs}, {"dropped", chosen.dropped}};
  });
  if (child.value.contains("error"))
    throw meshmorph::Error("choosing pairs for " + c.label + ": " + child.value["error"].get<std::string>());
  out.pairs = pairs_from_json(child.value["pairs"]);
  out.dropped = child.value["dropped"].get<std::vector<std::string>>();
  if (const auto folder = kept_workdir()) write_pairs(*folder / (c.source.name + "_" + c.target.name + ".json"), out.pairs);
  return out;
}

// Splits the `count` longest edges of the mesh at their midpoints (ties by vertex indices, so the choice
// is reproducible); each face is cut by how many of its edges were split: 1 into 2, 2 into 3 (the
// trapezoid by its shorter diagonal), 3 into 4 as in 1-to-4 subdivision. Orientation, topology and the
// input's vertices and indices are kept, new vertices come after them; no T-junction is left, and since
// every new vertex lies on an input edge the surface is the input's.
TriangleMesh refine_longest_edges(const TriangleMesh& in, std::size_t count) {
  using Edge = std::pair<int, int>;
  std::vector<Edge> edges;
  for (Eigen::Index f = 0; f < in.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = in.F(f, k), b = in.F(f, (k + 1) % 3);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  auto length = [&](const Edge& e) { return (in.V.row(e.first) - in.V.row(e.second)).squaredNorm(); };
  std::stable_sort(edges.begin(), edges.end(), [&](const Edge& x, const Edge& y) { return length(x) > length(y); });
  edges.resize(std::min(count, edges.size()));
  std::map<Edge, int> midpoint;
  TriangleMesh out;
  out.V.resize(in.V.rows() + static_cast<Eigen::Index>(edges.size()), 3);
  out.V.topRows(in.V.rows()) = in.V;
  Eigen::Index next = in.V.rows();
  for (const Edge& e : edges) {
    out.V.row(next) = 0.5 * (in.V.row(e.first) + in.V.row(e.second));
    midpoint[e] = static_cast<int>(next++);
  }
  auto split = [&](int a, int b) {
    const auto it = midpoint.find({std::min(a, b), std::max(a, b)});
    return it == midpoint.end() ? -1 : it->second;
  };
  std::vector<std::array<int, 3>> faces;
  for (Eigen::Index f = 0; f < in.F.rows(); ++f) {
    std::array<int, 3> c = {in.F(f, 0), in.F(f, 1), in.F(f, 2)};
    std::array<int, 3> m = {split(c[0], c[1]), split(c[1], c[2]), split(c[2], c[0])};  // m[k] on edge k, k+1
    const int n = (m[0] >= 0) + (m[1] >= 0) + (m[2] >= 0);
    if (n == 0) {
      faces.push_back(c);
    } else if (n == 3) {
      faces.push_back({c[0], m[0], m[2]});
      faces.push_back({m[0], c[1], m[1]});
      faces.push_back({m[2], m[1], c[2]});
      faces.push_back({m[0], m[1], m[2]});
    } else {
      // Rotate so that edge 0 (c0, c1) is split and, with two splits, edge 1 (c1, c2) is the other one.
      int r = 0;
      while (!(m[r] >= 0 && (n == 1 || m[(r + 1) % 3] >= 0))) ++r;
      std::rotate(c.begin(), c.begin() + r, c.end());
      std::rotate(m.begin(), m.begin() + r, m.end());
      if (n == 1) {
        faces.push_back({c[0], m[0], c[2]});
        faces.push_back({m[0], c[1], c[2]});
      } else {
        faces.push_back({m[0], c[1], m[1]});
        // The trapezoid c0, m0, m1, c2 by its shorter diagonal.
        if ((out.V.row(c[0]) - out.V.row(m[1])).squaredNorm() <= (out.V.row(m[0]) - out.V.row(c[2])).squaredNorm()) {
          faces.push_back({c[0], m[0], m[1]});
          faces.push_back({c[0], m[1], c[2]});
        } else {
          faces.push_back({c[0], m[0], c[2]});
          faces.push_back({m[0], m[1], c[2]});
        }
      }
    }
  }
  out.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    out.F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  return out;
}

// Builds a MeshSpec's mesh. Both refinements keep the input's vertices first, with their indices.
TriangleMesh prepare(const Options& options, const MeshSpec& spec) {
  TriangleMesh mesh = load(options, spec.name);
  for (int s = 0; s < spec.subdivisions; ++s) mesh = meshmorph::bench::subdivide_midpoints(mesh);
  const auto n = static_cast<std::size_t>(mesh.V.rows());
  if (spec.refine_to > n) mesh = refine_longest_edges(mesh, spec.refine_to - n);
  return mesh;
}

// ---------------------------------------------------------------------------------------------------
// Child processes, continued

constexpr rlim_t kChildMemoryLimitMiB = 4096;
constexpr rlim_t kChildCpuSeconds = 600;

// Runs `work` in a forked child (address space capped at 4 GiB, CPU time at 10 minutes) and returns its
// JSON through a pipe, with the child's peak resident set size from wait4. The child starts as a copy of this process, so its peak includes what this process
// holds at the fork (printed in the header: a few MiB, since the parent never loads a large mesh).
ChildResult run_in_child(const std::function<json()>& work) {
  std::fflush(stdout);
  int fds[2];
  if (pipe(fds) != 0) throw meshmorph::Error(std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) throw meshmorph::Error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    close(fds[0]);
    // A runaway case must not take the shared machine down: address space and CPU time are capped.
    const rlimit memory{kChildMemoryLimitMiB << 20, kChildMemoryLimitMiB << 20};
    const rlimit cpu{kChildCpuSeconds, kChildCpuSeconds};
    setrlimit(RLIMIT_AS, &memory);
    setrlimit(RLIMIT_CPU, &cpu);
    std::string text;
    try {
      text = work().dump();
    } catch (const std::bad_alloc&) {
      text = json{{"error", "out of memory (the child's address space is capped at " +
                                std::to_string(kChildMemoryLimitMiB) + " MiB)"}}.dump();
    } catch (const std::exception& e) {
      text = json{{"error", e.what()}}.dump();
    }
    const char* p = text.data();
    std::size_t left = text.size();
    while (left > 0) {
      const ssize_t n = write(fds[1], p, left);
      if (n <= 0) _exit(3);
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string text;
  char buffer[65536];
  for (;;) {
    const ssize_t n = read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  rusage usage{};
  while (wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  ChildResult out;
  out.peak_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // KiB on Linux
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    out.value = {{"error", signal == SIGXCPU   ? "over the CPU time cap of " + std::to_string(kChildCpuSeconds) + " s"
                           : signal == SIGALRM ? std::string("over the wall-time limit of the morph (skipped)")
                                               : "the child was killed by signal " + std::to_string(signal)}};
  } else if (text.empty()) {
    out.value = {{"error", "the child exited with status " + std::to_string(WEXITSTATUS(status)) + " and no result"}};
  } else {
    out.value = json::parse(text);
  }
  return out;
}

// The machine's 1-minute load average: on 2 cores shared with other work, wall times stretch with it.
double load_average() {
  double load[1] = {-1};
  return getloadavg(load, 1) == 1 ? load[0] : -1;
}

double own_peak_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// ---------------------------------------------------------------------------------------------------
// One morph, one floor

// Where a case's inputs come from in a child: the data folder, or (for the large case) OFF files that
// one preparing child wrote, so the refinement is done once and never timed.
struct Inputs {
  std::string source_file, target_file;  // empty: prepare in the child from the specs
  std::vector<FeaturePair> pairs;        // in the indices of the meshes the child morphs
};

std::pair<TriangleMesh, TriangleMesh> input_meshes(const Options& options, const Case& c, const Inputs& in) {
  if (!in.source_file.empty())
    return {meshmorph::read_mesh(in.source_file).mesh, meshmorph::read_mesh(in.target_file).mesh};
  return {prepare(options, c.source), prepare(options, c.target)};
}

// CPU time of this process (user + system, all threads): on a machine shared with other work the wall
// clock stretches with the load, CPU time much less. Once morph() maps both inputs on two threads, CPU
// time is the sum of both, so judging a limit on it is the stricter reading.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::string validity(const meshmorph::MeshReport& r, meshmorph::Topology kind) {
  if (r.topology != kind) return meshmorph::to_string(r.topology);
  if (r.degenerate_faces > 0) return std::to_string(r.degenerate_faces) + "deg";
  return "ok";
}

// Self-intersecting face pairs, or -1 when the mesh is not one count_self_intersections accepts (an
// edge with three faces, or two faces walking it the same way); the message is then in `why`.
json self_intersections(const MatrixX3d& V, const meshmorph::MatrixX3i& F) {
  try {
    return {{"pairs", meshmorph::count_self_intersections(V, F)}};
  } catch (const std::exception& e) {
    return {{"pairs", -1}, {"why", e.what()}};
  }
}

// What one morph is asked to do besides the timed call.
struct MorphRun {
  meshmorph::MorphMethod method = meshmorph::MorphMethod::kThesis;
  bool measure = false;        // dense fidelity and self-intersections of the metamesh at both ends
  bool measure_inputs = false; // and the inputs' own self-intersections
  unsigned wall_limit = 0;     // seconds; 0: none. Over it, SIGALRM ends the child (the fidelity is not under it)
};

// In a child: the morph (timed around the call), then checks of its result that are not timed.
json morph_once(const Options& options, const Case& c, const Inputs& in, const MorphRun& run) {
  const std::pair<TriangleMesh, TriangleMesh> meshes = input_meshes(options, c, in);
  const TriangleMesh& source = meshes.first;
  const TriangleMesh& target = meshes.second;
  meshmorph::MorphResult result;
  meshmorph::MorphOptions morph_options;
  morph_options.method = run.method;
  const double cpu_before = cpu_seconds();
  if (run.wall_limit > 0) alarm(run.wall_limit);
  const double wall = seconds(
      [&] { result = meshmorph::morph(source.V, source.F, target.V, target.F, in.pairs, morph_options); });
  alarm(0);
  const double cpu = cpu_seconds() - cpu_before;
  const double morph_peak_mib = own_peak_mib();  // before the measuring below, which is not the morph's
  const meshmorph::MeshReport at0 = meshmorph::validate_mesh(result.source, result.F);
  const meshmorph::MeshReport at1 = meshmorph::validate_mesh(result.target, result.F);
  json out = {{"seconds", wall},
              {"cpu_seconds", cpu},
              {"report", meshmorph::to_json(result.report)},
              {"source_vertices", source.V.rows()},
              {"target_vertices", target.V.rows()},
              {"valid_t0", validity(at0, c.kind)},
              {"valid_t1", validity(at1, c.kind)},
              {"peak_mib", morph_peak_mib}};
  if (run.measure) {
    // Metamesh at t = 0 against the source, at t = 1 against the target; 50,000 samples, seed 1.
    out["fidelity"] = {
        {"t0", meshmorph::to_json(meshmorph::measure_fidelity(result.source, result.F, source.V, source.F))},
        {"t1", meshmorph::to_json(meshmorph::measure_fidelity(result.target, result.F, target.V, target.F))}};
    out["self_intersections"] = {{"t0", self_intersections(result.source, result.F)},
                                 {"t1", self_intersections(result.target, result.F)}};
    if (run.measure_inputs)
      out["input_self_intersections"] = {{"source", self_intersections(source.V, source.F)},
                                         {"target", self_intersections(target.V, target.F)}};
  }
  return out;
}

// The floor of a morph of these two meshes: for each, Eigen::SimplicialLDLT (analyze, factorize) and
// solve of its uniform graph Laplacian with vertex 0 pinned (row and column dropped: SPD, #V - 1
// unknowns), right-hand sides the centred positions. Every parameterization here solves at least one
// such system per mesh, so no morph can be faster than this. Matrix assembly is not timed.
double laplacian_floor_seconds(const TriangleMesh& mesh) {
  using Sparse = Eigen::SparseMatrix<double>;
  const Eigen::Index n = mesh.V.rows();
  const std::vector<std::pair<int, int>> edges = meshmorph::bench::unique_edges(mesh.F);
  std::vector<Eigen::Triplet<double>> entries;
  for (const auto& [a, b] : edges) {
    if (a > 0) {
      entries.emplace_back(a - 1, a - 1, 1.0);
      entries.emplace_back(a - 1, b - 1, -1.0);
      entries.emplace_back(b - 1, a - 1, -1.0);
    }
    entries.emplace_back(b - 1, b - 1, 1.0);  // b > a >= 0
  }
  Sparse A(n - 1, n - 1);
  A.setFromTriplets(entries.begin(), entries.end());
  const Eigen::MatrixXd rhs = mesh.V.bottomRows(n - 1).rowwise() - mesh.V.colwise().mean();
  Eigen::MatrixXd x;
  const double s = seconds([&] {
    Eigen::SimplicialLDLT<Sparse> ldlt(A);
    if (ldlt.info() != Eigen::Success) throw meshmorph::Error("the floor's Laplacian did not factorize");
    x = ldlt.solve(rhs);
  });
  if (!x.allFinite()) throw meshmorph::Error("the floor's solve gave non-finite values");
  return s;
}

json floor_once(const Options& options, const Case& c, const Inputs& in) {
  const std::pair<TriangleMesh, TriangleMesh> meshes = input_meshes(options, c, in);
  return {{"seconds", laplacian_floor_seconds(meshes.first) + laplacian_floor_seconds(meshes.second)}};
}

// ---------------------------------------------------------------------------------------------------
// Measuring a case

struct CaseFigures {
  std::string error;
  json report;  // of the last run (the morph is deterministic)
  std::size_t source_vertices = 0, target_vertices = 0;
  std::string valid_t0, valid_t1;
  double seconds = 0, cpu = 0, floor = 0;  // medians
  double peak_mib = 0, floor_peak_mib = 0;  // largest over the repetitions
  std::map<std::string, double> stage;  // median seconds per stage and parameterization step
  json fidelity, self_intersections, input_self_intersections;  // of the last run (MorphRun::measure)
};

double at(const json& j, std::initializer_list<const char*> path, double otherwise = -1) {
  const json* p = &j;
  for (const char* key : path) {
    if (!p->is_object() || !p->contains(key)) return otherwise;
    p = &(*p)[key];
  }
  return p->is_number() ? p->get<double>() : otherwise;
}

// The stages of report["seconds"] and the steps of each map's seconds_by_step, by name.
std::map<std::string, double> stage_seconds(const json& report) {
  std::map<std::string, double> out;
  for (const char* stage : {"validate", "parameterize", "align", "metamesh", "measure", "total"})
    out[stage] = at(report, {"seconds", stage});
  for (const char* side : {"source", "target"}) {
    out[std::string("map ") + side] = at(report, {"parameterization", side, "seconds"});
    for (const char* step : {"simplify", "flatten", "insert"})
      out[std::string(side) + " " + step] = at(report, {"parameterization", side, "seconds_by_step", step});
  }
  return out;
}

// `repeat` morphs and (with_floor) floors, each in its own child, alternating which goes first; the last
// morph also measures its metamesh densely (untimed).
CaseFigures measure_case(const Options& options, const Case& c, const Inputs& in, MorphRun run, bool with_floor) {
  CaseFigures out;
  std::vector<double> morph_times, cpu_times, floor_times;
  std::map<std::string, std::vector<double>> stages;
  for (int r = 0; r < options.repeat; ++r) {
    for (int k = 0; k < 2; ++k) {
      const bool morph_now = (k + r) % 2 == 0;
      if (!morph_now && !with_floor) continue;
      if (morph_now) {
        run.measure = r == options.repeat - 1;
        const ChildResult child = run_in_child([&] { return morph_once(options, c, in, run); });
        if (child.value.contains("error")) {
          out.error = child.value["error"].get<std::string>();
          return out;
        }
        morph_times.push_back(child.value["seconds"].get<double>());
        cpu_times.push_back(child.value["cpu_seconds"].get<double>());
        out.peak_mib = std::max(out.peak_mib, child.value["peak_mib"].get<double>());
        out.report = child.value["report"];
        out.source_vertices = child.value["source_vertices"].get<std::size_t>();
        out.target_vertices = child.value["target_vertices"].get<std::size_t>();
        out.valid_t0 = child.value["valid_t0"].get<std::string>();
        out.valid_t1 = child.value["valid_t1"].get<std::string>();
        for (const auto& [name, value] : stage_seconds(out.report)) stages[name].push_back(value);
        if (run.measure) {
          out.fidelity = child.value["fidelity"];
          out.self_intersections = child.value["self_intersections"];
          if (child.value.contains("input_self_intersections"))
            out.input_self_intersections = child.value["input_self_intersections"];
        }
      } else {
        const ChildResult child = run_in_child([&] { return floor_once(options, c, in); });
        if (child.value.contains("error")) {
          out.error = "floor: " + child.value["error"].get<std::string>();
          return out;
        }
        floor_times.push_back(child.value["seconds"].get<double>());
        out.floor_peak_mib = std::max(out.floor_peak_mib, child.peak_mib);
      }
    }
  }
  out.seconds = median(morph_times);
  out.cpu = median(cpu_times);
  out.floor = floor_times.empty() ? -1 : median(floor_times);
  for (const auto& [name, values] : stages) out.stage[name] = median(values);
  return out;
}

// The t = 1 shape must be the target (its vertices and midpoints of its edges): anything above round-off
// means the metamesh lost the target.
constexpr double kTargetHausdorffPercent = 1e-6;

bool figures_ok(const CaseFigures& f) {
  return f.error.empty() && f.valid_t0 == "ok" && f.valid_t1 == "ok" &&
         at(f.report, {"approximation", "target_hausdorff_percent"}, 1e300) < kTargetHausdorffPercent;
}

// The common method may refuse (e.g. pairs whose order differs on the two maps): that is a result of
// the comparison, not a failure of the bench. What it returns must be a valid mesh in both shapes.
bool common_ok(const CaseFigures& f) { return !f.error.empty() || (f.valid_t0 == "ok" && f.valid_t1 == "ok"); }

// ---------------------------------------------------------------------------------------------------
// Output

std::string optional_number(double value, const char* format) {
  if (value < 0) return "-";
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

void print_table_header(const Options& options) {
  std::printf("== Table VI.1 form: meshmorph::morph, MorphMethod::kThesis, default options otherwise (median of %d) ==\n", options.repeat);
  std::printf("pairs: cow -> triceratops from examples/cow_triceratops.json (7 hand-picked: snout, tail, 4 feet,\n");
  std::printf("  horn); every other case: automatic extremal pairs (each mesh in its PCA frame by\n");
  std::printf("  meshmorph::compute_normalization, the vertex farthest along +-x, +-y, +-z, each kept only if\n");
  std::printf("  align_features aligns it with those kept before; chosen untimed), geometric, not anatomical.\n");
  std::printf("N_s, N_t = input vertices; N_mm = metamesh vertices, ratio = N_mm / (N_s + N_t); depth = max split depth;\n");
  std::printf("crowd = faces still holding 2+ source vertices at the depth limit; H0, H1 = two-sided Hausdorff distance\n");
  std::printf("  of the metamesh at t = 0 to the source and at t = 1 to the target, %% of that input's bbox diagonal;\n");
  std::printf("gap = landmark gap after alignment (domain units); valid = validate_mesh of the metamesh at t = 0 / t = 1\n");
  std::printf("  (ok: same kind as the inputs, no degenerate face; else the kind, or N degenerate faces as Ndeg);\n");
  std::printf("  s, cpu s = median wall and CPU seconds (all threads) of morph();\n");
  std::printf("  MiB = the largest peak resident size of a child running one morph; np = pairs.\n\n");
  std::printf("%-29s %6s %6s %7s %7s %6s %5s %5s %6s %8s %7s %-14s %7s %7s %5s %3s\n", "pair", "N_s", "N_t", "N_s+N_t",
              "N_mm", "ratio", "depth", "crowd", "H0 %", "H1 %", "gap", "valid", "s", "cpu s", "MiB", "np");
  std::fflush(stdout);
}

void print_table_row(const Case& c, const CaseFigures& f, std::size_t pairs) {
  if (!f.error.empty()) {
    std::printf("%-29s fails: %s\n", c.label.c_str(), f.error.c_str());
    std::fflush(stdout);
    return;
  }
  const json& r = f.report;
  const std::size_t sum = f.source_vertices + f.target_vertices;
  const double n_mm = at(r, {"metamesh", "vertices"});
  const std::string valid = f.valid_t0 == f.valid_t1 ? f.valid_t0 : f.valid_t0 + "/" + f.valid_t1;
  std::printf("%-29s %6zu %6zu %7zu %7.0f %6.3f %5s %5s %6.3f %8.2g %7.2g %-14s %7.3f %7.3f %5.0f %3zu\n",
              c.label.c_str(),
              f.source_vertices, f.target_vertices, sum, n_mm, n_mm / static_cast<double>(sum),
              optional_number(at(r, {"metamesh", "max_split_depth"}), "%.0f").c_str(),
              optional_number(at(r, {"metamesh", "crowded_faces"}), "%.0f").c_str(),
              at(r, {"approximation", "source_hausdorff_percent"}), at(r, {"approximation", "target_hausdorff_percent"}),
              at(r, {"alignment", "landmark_gap"}), valid.c_str(), f.seconds, f.cpu, f.peak_mib, pairs);
  std::fflush(stdout);
}

// Table VI.1 of the thesis (its meshes, from the Princeton and MPEG-7 sets, are not ours).
void print_thesis_table() {
  struct Row {
    const char *source, *target;
    int ns, nt, nmm;
  };
  const std::array<Row, 5> rows = {{{"Man", "Alien", 14603, 16267, 34796},
                                    {"Head1", "Head2", 17358, 7896, 22467},
                                    {"Dino", "Horse", 16996, 19851, 31082},
                                    {"Cow", "TRex", 11610, 2832, 13386},
                                    {"Igea", "Head1", 15002, 17358, 24789}}};
  std::printf("\nthesis, Table VI.1 (its meshes; no times, depths or errors given):\n");
  for (const Row& t : rows)
    std::printf("%-29s %6d %6d %7d %7d %6.3f\n", (std::string(t.source) + " -> " + t.target).c_str(), t.ns, t.nt,
                t.ns + t.nt, t.nmm, static_cast<double>(t.nmm) / (t.ns + t.nt));
  std::fflush(stdout);
}

void print_stages(const CaseFigures& f) {
  const auto s = [&](const std::string& name) { return f.stage.count(name) ? f.stage.at(name) : -1.0; };
  std::printf("  stages (median s): validate %.3f, parameterize %.3f, align %.3f, metamesh %.3f, measure %.3f;"
              " total %.3f\n",
              s("validate"), s("parameterize"), s("align"), s("metamesh"), s("measure"), s("total"));
  for (const char* side : {"source", "target"}) {
    const std::string p = side;
    std::printf("  %s map %.3f s: simplify %.3f, flatten %.3f, insert %.3f\n", side, s("map " + p),
                s(p + " simplify"), s(p + " flatten"), s(p + " insert"));
  }
  std::vector<std::pair<double, std::string>> top;
  for (const char* stage : {"validate", "parameterize", "align", "metamesh", "measure"}) top.push_back({s(stage), stage});
  std::sort(top.rbegin(), top.rend());
  std::printf("  slowest stage: %s (%.0f %% of the total)\n", top.front().second.c_str(),
              100.0 * top.front().first / std::max(s("total"), 1e-12));
}

bool print_speed(const Case& c, const CaseFigures& f, double memory_limit_mib) {
  std::printf("%s (%zu + %zu vertices):\n", c.label.c_str(), f.source_vertices, f.target_vertices);
  if (!f.error.empty()) {
    std::printf("  FAIL (no morph: %s)\n", f.error.c_str());
    return false;
  }
  print_stages(f);
  const bool time_ok = f.seconds < c.limit_seconds;
  std::printf("  morph %.3f s wall (%.3f s CPU), target < %.0f s: %s (on CPU time: %s); floor %.3f s (%.1fx the floor)\n",
              f.seconds, f.cpu, c.limit_seconds, time_ok ? "PASS" : "FAIL", f.cpu < c.limit_seconds ? "PASS" : "FAIL",
              f.floor, f.seconds / f.floor);
  bool memory_ok = true;
  if (memory_limit_mib > 0) {
    memory_ok = f.peak_mib < memory_limit_mib;
    std::printf("  peak memory %.0f MiB, target < %.0f MiB: %s (floor's child: %.0f MiB)\n", f.peak_mib,
                memory_limit_mib, memory_ok ? "PASS" : "FAIL", f.floor_peak_mib);
  } else {
    std::printf("  peak memory %.0f MiB (floor's child: %.0f MiB)\n", f.peak_mib, f.floor_peak_mib);
  }
  std::fflush(stdout);
  return time_ok && memory_ok;
}

// ---------------------------------------------------------------------------------------------------
// The two methods compared, the thesis as the baseline

struct Compared {
  std::string label;
  CaseFigures thesis, common;
  std::string common_note;  // why the common method did not run, if it did not
};

void print_comparison_header(const Options& options) {
  std::printf("\n== Methods compared: MorphMethod::kThesis (baseline) and kCommon, default options (median of %d) ==\n",
              options.repeat);
  std::printf("same inputs and pairs as above; N_mm = metamesh vertices, /N = N_mm / (N_s + N_t); s = median wall\n");
  std::printf("  seconds of morph(); NxT, sxT = the common method's N_mm and s / the thesis's; per end (t=0: metamesh source\n");
  std::printf("  shape vs the source mesh, t=1: target shape vs the target) measure_fidelity, 50,000 samples, seed 1:\n");
  std::printf("  H, mean = sampled two-sided Hausdorff and mean distance, %% of the input's bbox diagonal; against =\n");
  std::printf("  faces facing against the input (count, %% of faces); area = area ratio; SI = self-intersecting face\n");
  std::printf("  pairs of the metamesh (input's own in brackets); fold-free = correspondence.fold_free of the report\n");
  std::printf("  (source/target domain; common only); valid = validate_mesh of that shape (as in the table above).\n");
  std::printf("%-29s %-6s %7s %6s %5s %8s %5s %4s %8s %8s %7s %7s %6s %14s %-6s %s\n", "pair", "method", "N_mm", "/N", "NxT", "s", "sxT",
              "end", "H %", "mean %", "against", "%", "area", "SI (input)", "valid", "fold-free");
}

std::string si_text(const json& metamesh, const json& input) {
  const auto count = [](const json& j) -> std::string {
    if (!j.is_object() || !j.contains("pairs")) return "-";
    const long long n = j["pairs"].get<long long>();
    return n < 0 ? "n/a" : std::to_string(n);
  };
  return count(metamesh) + " (" + count(input) + ")";
}

std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

void print_comparison_rows(const std::string& label, const char* method, const CaseFigures& f, const CaseFigures& base,
                           const std::string& note) {
  if (!note.empty() || !f.error.empty()) {
    std::printf("%-29s %-6s %s\n", label.c_str(), method,
                one_line(note.empty() ? "refused: " + f.error : note).c_str());
    return;
  }
  const double n_mm = at(f.report, {"metamesh", "vertices"});
  const double sum = static_cast<double>(f.source_vertices + f.target_vertices);
  const bool baseline = std::string(method) == "thesis";
  const bool ratios = !baseline && base.error.empty();
  const std::string n_ratio = ratios ? optional_number(n_mm / at(base.report, {"metamesh", "vertices"}), "%.2f") : "1";
  const std::string s_ratio = ratios ? optional_number(f.seconds / base.seconds, "%.2f") : "1";
  std::string fold = "-";
  if (f.report.contains("correspondence")) {
    const json& ff = f.report["correspondence"]["fold_free"];
    fold = std::string(ff["source_domain"].get<bool>() ? "yes" : "NO") + "/" + (ff["target_domain"].get<bool>() ? "yes" : "NO");
  }
  const json& inputs = baseline ? f.input_self_intersections : base.input_self_intersections;
  for (const char* end : {"t0", "t1"}) {
    const bool first = std::string(end) == "t0";
    const json& d = f.fidelity[end];
    const double faces = d["metamesh_faces"].get<double>();
    const std::string si = si_text(f.self_intersections[end], inputs.is_object() ? inputs[first ? "source" : "target"] : json());
    if (first)
      std::printf("%-29s %-6s %7.0f %6.3f %5s %8.3f %5s", label.c_str(), method, n_mm, n_mm / sum, n_ratio.c_str(),
                  f.seconds, s_ratio.c_str());
    else
      std::printf("%-29s %-6s %7s %6s %5s %8s %5s", "", "", "", "", "", "", "");
    std::printf(" %4s %8.3f %8.4f %7.0f %7.3f %6.3f %14s %-6s %s\n", first ? "t=0" : "t=1", d["hausdorff_percent"].get<double>(),
                d["mean_percent"].get<double>(), d["facing_against"].get<double>(),
                100.0 * d["facing_against"].get<double>() / std::max(faces, 1.0), d["area_ratio"].get<double>(), si.c_str(),
                (first ? f.valid_t0 : f.valid_t1).c_str(), first ? fold.c_str() : "");
  }
}

void print_comparison(const Options& options, const std::vector<Compared>& rows) {
  print_comparison_header(options);
  for (const Compared& r : rows) {
    print_comparison_rows(r.label, "thesis", r.thesis, r.thesis, "");
    print_comparison_rows(r.label, "common", r.common, r.thesis, r.common_note);
  }
  std::fflush(stdout);
}

// The large case's meshes, made once in a child and written as OFF (full precision) to a scratch folder,
// with their extremal pairs chosen on the refined meshes (the pairs of the unrefined ones do not carry
// over: the maps of the refined meshes differ, and the warp folds them); the timed children read the
// files back.
Inputs prepare_large(const Options& options, const Case& c, const std::filesystem::path& folder) {
  Inputs in;
  in.source_file = (folder / (c.source.name + "_source.off")).string();
  in.target_file = (folder / (c.target.name + "_target.off")).string();
  const ChildResult child = run_in_child([&] {
    json out = json::object();
    out["seconds"] = seconds([&] {
      const TriangleMesh s = prepare(options, c.source), t = prepare(options, c.target);
      meshmorph::require_supported(meshmorph::validate_mesh(s.V, s.F), c.source.name + " refined");
      meshmorph::require_supported(meshmorph::validate_mesh(t.V, t.F), c.target.name + " refined");
      meshmorph::write_mesh(in.source_file, s.V, s.F);
      meshmorph::write_mesh(in.target_file, t.V, t.F);
      out["vertices"] = {{"source", s.V.rows()}, {"target", t.V.rows()}};
      const ChosenPairs chosen = extremal_pairs(s, t, c.kind);
      json pairs = json::array();
      for (const FeaturePair& p : chosen.pairs) pairs.push_back({p.source, p.target, p.name});
      out["pairs"] = pairs;
      out["dropped"] = chosen.dropped;
      write_pairs(folder / "pairs.json", chosen.pairs);
    });
    return out;
  });
  if (child.value.contains("error"))
    throw meshmorph::Error("preparing " + c.label + ": " + child.value["error"].get<std::string>());
  in.pairs = pairs_from_json(child.value["pairs"]);
  std::string dropped;
  for (const auto& name : child.value["dropped"]) dropped += (dropped.empty() ? "" : ", ") + name.get<std::string>();
  std::printf("prepared %s: %s and %s subdivided %d time(s), then their longest edges split until %zu and %zu\n"
              "  vertices; %zu extremal pairs chosen on the refined meshes (dropped: %s) (%.1f s, not timed; peak %.0f MiB)\n",
              c.label.c_str(), c.source.name.c_str(), c.target.name.c_str(), c.source.subdivisions,
              child.value["vertices"]["source"].get<std::size_t>(), child.value["vertices"]["target"].get<std::size_t>(),
              in.pairs.size(), dropped.empty() ? "none" : dropped.c_str(), child.value["seconds"].get<double>(),
              child.peak_mib);
  std::fflush(stdout);
  return in;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = meshmorph::bench::parse_options(argc, argv, {"meshmorph_bench_morph", 3, "cow -> triceratops"});
  std::optional<std::filesystem::path> scratch;
  try {
    meshmorph::bench::print_machine_and_build();
    std::printf("data:    %s\n", options.data_dir.c_str());
    std::printf("run:     median of %d repetition%s%s; every morph and floor in a child process of its own\n",
                options.repeat, options.repeat == 1 ? "" : "s", options.quick ? " (quick: cow -> triceratops only, both methods)" : "");
    std::printf("         (this process holds %.0f MiB at its first fork; each child's peak includes that)\n",
                own_peak_mib());
    std::printf("load:    1-minute load average %.2f at the start (%ld cores)\n\n", load_average(),
                sysconf(_SC_NPROCESSORS_ONLN));
    bool ok = true;

    print_table_header(options);
    MorphRun thesis_run, common_run;
    thesis_run.measure_inputs = true;
    common_run.method = meshmorph::MorphMethod::kCommon;
    std::vector<std::pair<Case, CaseFigures>> measured;
    std::vector<Compared> compared;
    std::vector<std::pair<std::string, std::vector<std::string>>> dropped;
    for (const Case& c : kTableCases) {
      if (options.quick && c.label != kTableCases.front().label) continue;
      const ChosenPairs chosen = case_pairs(options, c);
      if (!chosen.dropped.empty()) dropped.emplace_back(c.label, chosen.dropped);
      Inputs in;
      in.pairs = chosen.pairs;
      const CaseFigures f = measure_case(options, c, in, thesis_run, true);
      print_table_row(c, f, in.pairs.size());
      ok &= figures_ok(f);
      measured.emplace_back(c, f);
      Compared row{c.label, f, measure_case(options, c, in, common_run, false), ""};
      ok &= common_ok(row.common);
      compared.push_back(std::move(row));
    }
    if (!dropped.empty()) {
      std::printf("extremal candidates dropped (the warp could not align them with the pairs kept before):\n");
      for (const auto& [label, names] : dropped) {
        std::string list;
        for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
        std::printf("  %-27s %s\n", label.c_str(), list.c_str());
      }
    }
    print_thesis_table();

    std::printf("\n== Speed (median of %d; floor = Eigen::SimplicialLDLT analyze + factorize + solve of each input's\n"
                "   uniform Laplacian, vertex 0 pinned, 3 right-hand sides, summed over both inputs; same run) ==\n",
                options.repeat);
    for (const auto& [c, f] : measured)
      if (c.limit_seconds > 0) print_speed(c, f, 0);
    if (!options.quick) {
      std::filesystem::path folder;
      if (const auto kept = kept_workdir()) {
        folder = *kept;
      } else {
        char pattern[] = "/tmp/meshmorph_bench_morph.XXXXXX";
        if (!mkdtemp(pattern)) throw meshmorph::Error(std::string("mkdtemp: ") + std::strerror(errno));
        folder = pattern;
        scratch = folder;
      }
      const Inputs in = prepare_large(options, kLargeCase, folder);
      const CaseFigures f = measure_case(options, kLargeCase, in, thesis_run, true);
      print_table_row(kLargeCase, f, in.pairs.size());
      print_speed(kLargeCase, f, kLargeMemoryLimitMiB);
      ok &= figures_ok(f);
      // The common method on the 150k pair only if its morph ends within kLargeCommonWallSeconds.
      MorphRun large_common = common_run;
      large_common.wall_limit = kLargeCommonWallSeconds;
      Compared row{kLargeCase.label, f, measure_case(options, kLargeCase, in, large_common, false), ""};
      if (row.common.error.find("wall-time limit") != std::string::npos)
        row.common_note = "skipped: the morph took more than " + std::to_string(kLargeCommonWallSeconds) + " s";
      else
        ok &= common_ok(row.common);
      compared.push_back(std::move(row));
    }
    print_comparison(options, compared);
    if (scratch) std::filesystem::remove_all(*scratch);
    std::printf("\nload: 1-minute load average %.2f at the end\n", load_average());
    std::printf("%s\n", ok ? "every thesis morph valid, t = 1 reproduces the target, every common metamesh valid: exit 0"
                             : "a thesis morph failed, is not a valid mesh, or misses the target at t = 1, or a common"
                               " metamesh is not valid: exit 1");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    if (scratch) std::filesystem::remove_all(*scratch);
    std::fprintf(stderr, "meshmorph_bench_morph: %s (is the data folder laid out by tools/setup.sh?)\n", e.what());
    return 1;
  }
}
