// meshmorph_bench_interpolate [DATA_DIR] [--repeat N] [--quick]
//
// The in-betweens of issue 13 on real morphs: each pair is one metamesh in two shapes, made here by
// meshmorph::morph: cow -> triceratops with examples/cow_triceratops.json; dino -> camel, bull -> bear,
// homer -> man and man -> armadillo with the automatic pairs bench_morph keeps in MESHMORPH_BENCH_WORKDIR
// as SOURCE_TARGET.json (each skipped, with a note, when its file is missing); and a large one: the last
// pair's metamesh 1-to-4 subdivided until it has at least 100,000 vertices (both shapes alike, so they
// stay one mesh).
// For fair volumes both shapes are first centred on their centroids and scaled to a unit bounding-box
// diagonal, and the target is turned onto the source by the best rotation over the corresponding
// vertices (Kabsch), so that no global turn between the two files counts against the linear blend.
// Per pair, in the same run: the volume at t = 0.25, 0.5, 0.75 relative to the linear blend of the two
// end volumes, for the linear blend, for ArapInterpolator (default: closed pieces scaled to the blended
// volume) and for ArapInterpolator without that scale; the self-intersecting face pairs of the two ends
// and, mid-way (t = 0.5), of both methods; the drift of ARAP from the blend's position and orientation;
// the precomputation and factorization seconds and the frames per second after it, with Eigen's
// SimplicialLDLT (the default) and, when the library was built with MESHMORPH_CHOLMOD=ON, with CHOLMOD.
// MESHMORPH_BENCH_FRAMES=DIR also writes every pair's frames t = 0, .25, .5, .75, 1 of both methods as
// DIR/SOURCE_TARGET/{linear,arap}_T.obj (tools/render_inbetweens.py renders them side by side).
// Exit status 0 unless a morph fails, a frame is not finite or ARAP's ends are not exactly the inputs;
// the 5 fps target (SimplicialLDLT), the 5 % volume target and "fewer intersections than linear" print
// PASS or FAIL without changing it: timings on a shared machine are not a test, and the other two are
// findings to report, which the unit tests check on constructed cases.

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bench_support.h"
#include "meshmorph/error.h"
#include "meshmorph/interpolate/shape_interpolation.h"
#include "meshmorph/interpolate/signed_volume.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/io/write_mesh.h"
#include "meshmorph/measure/self_intersections.h"
#include "meshmorph/morph/morph.h"

namespace {

using meshmorph::ArapInterpolationOptions;
using meshmorph::ArapInterpolator;
using meshmorph::MatrixX3d;
using meshmorph::MatrixX3i;
using meshmorph::PoissonSolver;
using meshmorph::bench::median;
using meshmorph::bench::Options;
using meshmorph::bench::seconds;

const char* kRepository = MESHMORPH_SOURCE_DIR;
constexpr double kQuarterTimes[] = {0.25, 0.5, 0.75};
constexpr std::size_t kLargeVertices = 100000;
constexpr double kLargeFpsTarget = 5.0;
constexpr double kVolumeTolerance = 0.05;  // issue 13: within 5 % of the blend of the end volumes

struct Pair {
  std::string label, name;  // "cow -> triceratops", "cow_triceratops"
  MatrixX3i F;
  MatrixX3d source, target;
};

// Centred on the centroid, scaled to a unit bounding-box diagonal.
MatrixX3d unit_diagonal(const MatrixX3d& V) {
  const MatrixX3d centred = V.rowwise() - V.colwise().mean();
  return centred / (centred.colwise().maxCoeff() - centred.colwise().minCoeff()).norm();
}

// The best rotation taking the rows of `from` onto those of `to`, both centred (Kabsch): to ~ from R^T.
Eigen::Matrix3d kabsch(const MatrixX3d& from, const MatrixX3d& to) {
  const Eigen::Matrix3d H = from.transpose() * to;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixV() * D * svd.matrixU().transpose();
}

// Both shapes at unit diagonal, the target turned onto the source (Kabsch over corresponding vertices).
void upright(Pair& p) {
  p.source = unit_diagonal(p.source);
  p.target = unit_diagonal(p.target);
  p.target = p.target * kabsch(p.target, p.source).transpose();
}

Pair morphed(const Options& options, const std::string& source, const std::string& target,
             const std::string& pairs_file) {
  const auto s = meshmorph::read_mesh(options.data_dir + "/" + source + ".off").mesh;
  const auto t = meshmorph::read_mesh(options.data_dir + "/" + target + ".off").mesh;
  const meshmorph::MorphResult m = meshmorph::morph(s.V, s.F, t.V, t.F, meshmorph::read_pairs(pairs_file));
  Pair p{source + " -> " + target, source + "_" + target, m.F, m.source, m.target};
  upright(p);
  return p;
}

// The pair 1-to-4 subdivided until it has at least `vertices`; midpoints depend on the faces only, so
// both shapes get the same new vertices and faces.
Pair subdivided(const Pair& in, std::size_t vertices) {
  meshmorph::TriangleMesh s{in.source, in.F}, t{in.target, in.F};
  int rounds = 0;
  while (static_cast<std::size_t>(s.V.rows()) < vertices) {
    s = meshmorph::bench::subdivide_midpoints(s);
    t = meshmorph::bench::subdivide_midpoints(t);
    ++rounds;
  }
  return {in.label + " x" + std::to_string(rounds) + " subdivided", in.name + "_x" + std::to_string(rounds), s.F, s.V,
          t.V};
}

struct SolverFigures {
  PoissonSolver used = PoissonSolver::kSimplicialLDLT;
  double precompute_s = 0, factor_s = 0, frame_s = 0;
};

struct PairFigures {
  // volume / blend of end volumes at 0.25, 0.5, 0.75: linear, ARAP, ARAP without the volume scale
  double linear[3] = {}, arap[3] = {}, unscaled[3] = {};
  // self-intersecting face pairs: the two ends, then both methods at t = 0.5 (-1: not countable)
  long long crossings_source = -1, crossings_target = -1, crossings_linear = -1, crossings_arap = -1;
  double drift_position = 0;         // largest distance of ARAP's surface centroid from the blended one, % of diagonal
  double linear_drift_position = 0;  // the same for the linear blend, for scale
  double drift_degrees = 0;          // largest turn of ARAP's frame against the blend's (Kabsch), degrees
  bool ends_exact = true;            // at(0) and at(1) are the inputs, bit for bit
  SolverFigures cholmod, ldlt;
  bool with_cholmod = false;  // the library was built with MESHMORPH_CHOLMOD
  bool finite = true;
};

double blended_volume_ratio(const Pair& p, const MatrixX3d& V, double t) {
  const double v0 = meshmorph::signed_volume(p.source, p.F), v1 = meshmorph::signed_volume(p.target, p.F);
  return meshmorph::signed_volume(V, p.F) / ((1 - t) * v0 + t * v1);
}

long long crossings(const MatrixX3d& V, const MatrixX3i& F) {
  try {
    return static_cast<long long>(meshmorph::count_self_intersections(V, F));
  } catch (const meshmorph::Error& e) {
    std::printf("  (self-intersections not counted: %s)\n", e.what());
    return -1;
  }
}

struct SolverTimes {
  PoissonSolver used = PoissonSolver::kSimplicialLDLT;
  std::vector<double> precompute, factor, frame;
};

// One repetition: construct, then ten in-betweens as an animation would ask for them (the ends are
// the inputs, free, and not counted).
void time_solver(const Pair& p, PoissonSolver solver, SolverTimes& times, bool& finite) {
  ArapInterpolationOptions o;
  o.solver = solver;
  std::unique_ptr<ArapInterpolator> arap;
  times.precompute.push_back(seconds([&] { arap = std::make_unique<ArapInterpolator>(p.F, p.source, p.target, o); }));
  times.factor.push_back(arap->factorization_seconds());
  times.used = arap->solver();
  const int frames = 10;
  times.frame.push_back(seconds([&] {
                          for (int k = 1; k <= frames; ++k) finite &= arap->at(k / (frames + 1.0)).allFinite();
                        }) /
                        frames);
}

SolverFigures medians(const SolverTimes& times) {
  return {times.used, median(times.precompute), median(times.factor), median(times.frame)};
}

// The centroid of the surface (faces weighted by their area in V).
Eigen::RowVector3d surface_centroid(const MatrixX3d& V, const MatrixX3i& F) {
  Eigen::RowVector3d moment = Eigen::RowVector3d::Zero();
  double area = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const double a = (V.row(F(f, 1)) - V.row(F(f, 0))).cross(V.row(F(f, 2)) - V.row(F(f, 0))).norm();
    moment += a * (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0;
    area += a;
  }
  return moment / area;
}

// How far ARAP's frame at t has moved as a whole: its surface centroid from the blend of the two end
// centroids, and its best turn (Kabsch) against the linear blend, which cannot turn the aligned inputs.
// Neither is zero for a change of shape (the surface centroid moves as faces stretch unevenly, and
// two different shapes have a best turn), so these are bounds on drift, not exact measures of it.
void add_drift(const Pair& p, double t, const MatrixX3d& arap, const MatrixX3d& linear, PairFigures& f) {
  const Eigen::RowVector3d wanted = (1 - t) * surface_centroid(p.source, p.F) + t * surface_centroid(p.target, p.F);
  const double diagonal = (linear.colwise().maxCoeff() - linear.colwise().minCoeff()).norm();
  f.drift_position = std::max(f.drift_position, 100 * (surface_centroid(arap, p.F) - wanted).norm() / diagonal);
  f.linear_drift_position =
      std::max(f.linear_drift_position, 100 * (surface_centroid(linear, p.F) - wanted).norm() / diagonal);
  const Eigen::Matrix3d R = kabsch(arap.rowwise() - arap.colwise().mean(), linear.rowwise() - linear.colwise().mean());
  f.drift_degrees = std::max(f.drift_degrees, Eigen::AngleAxisd(R).angle() * 180 / M_PI);
}

PairFigures measure(const Options& options, const Pair& p) {
  PairFigures f;
  const ArapInterpolator arap(p.F, p.source, p.target);
  ArapInterpolationOptions no_scale;
  no_scale.keep_blended_volume = false;
  const ArapInterpolator unscaled(p.F, p.source, p.target, no_scale);
  ArapInterpolationOptions ask_cholmod;
  ask_cholmod.solver = PoissonSolver::kCholmod;
  f.with_cholmod =
      ArapInterpolator(p.F.topRows(1), p.source, p.target, ask_cholmod).solver() == PoissonSolver::kCholmod;
  f.ends_exact = arap.at(0.0) == p.source && arap.at(1.0) == p.target;
  for (int k = 0; k < 3; ++k) {
    const double t = kQuarterTimes[k];
    const MatrixX3d V = arap.at(t), linear = (1 - t) * p.source + t * p.target;
    f.finite &= V.allFinite();
    f.arap[k] = blended_volume_ratio(p, V, t);
    f.unscaled[k] = blended_volume_ratio(p, unscaled.at(t), t);
    f.linear[k] = blended_volume_ratio(p, linear, t);
    add_drift(p, t, V, linear, f);
    if (t == 0.5) {
      f.crossings_linear = crossings(linear, p.F);
      f.crossings_arap = crossings(V, p.F);
    }
  }
  f.crossings_source = crossings(p.source, p.F);
  f.crossings_target = crossings(p.target, p.F);
  // The two solvers take turns at going first, so that drift on a shared machine hits both alike.
  SolverTimes cholmod, ldlt;
  for (int r = 0; r < options.repeat; ++r) {
    if (r % 2) time_solver(p, PoissonSolver::kSimplicialLDLT, ldlt, f.finite);
    if (f.with_cholmod) time_solver(p, PoissonSolver::kCholmod, cholmod, f.finite);
    if (r % 2 == 0) time_solver(p, PoissonSolver::kSimplicialLDLT, ldlt, f.finite);
  }
  if (f.with_cholmod) f.cholmod = medians(cholmod);
  f.ldlt = medians(ldlt);
  return f;
}

void write_frames(const Pair& p, const std::filesystem::path& root) {
  const std::filesystem::path folder = root / p.name;
  std::filesystem::create_directories(folder);
  const ArapInterpolator arap(p.F, p.source, p.target);
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    char name[32];
    std::snprintf(name, sizeof name, "%.2f.obj", t);
    meshmorph::write_mesh((folder / ("linear_" + std::string(name))).string(), (1 - t) * p.source + t * p.target, p.F);
    meshmorph::write_mesh((folder / ("arap_" + std::string(name))).string(), arap.at(t), p.F);
  }
  std::printf("frames:  wrote %s/{linear,arap}_{0.00,0.25,0.50,0.75,1.00}.obj\n", folder.c_str());
}

const char* solver_name(PoissonSolver s) { return s == PoissonSolver::kCholmod ? "CHOLMOD" : "LDLT"; }

void print_header() {
  std::printf("vol = volume at t / ((1 - t) V0 + t V1), %% at t = .25/.5/.75 (100 = the blend of the end volumes):\n");
  std::printf("  linear, arap (the default: each closed piece scaled to the blended volume), arap unscaled\n");
  std::printf("  (keep_blended_volume = false); X = self-intersecting face pairs at t = 0/1 and, mid-way, of\n");
  std::printf("  linear / arap; drift = ARAP's largest offset of its surface centroid from the blend of the end\n");
  std::printf("  centroids (%% of diagonal; the linear blend's own offset in brackets) and turn against the\n");
  std::printf("  linear frame (degrees), largest over t = .25/.5/.75;\n");
  std::printf("  ends = at(0), at(1) are the inputs exactly;\n");
  std::printf("  pre s = constructor (gradients, polar decompositions, propagation, assembly, factorization),\n");
  std::printf("  fac s = its analyse + factorize, ms = one at(t) (right-hand side, 3 solves, volume scale),\n");
  std::printf("  fps = 1 / ms; medians; CHOLMOD = supernodal LLT, LDLT = Eigen::SimplicialLDLT.\n\n");
  std::printf("%-34s %6s %6s | %-17s | %-17s | %-17s | %-13s | %-13s | %-17s %4s | %-7s %6s %6s %6s %6s\n", "pair", "V",
              "F", "linear vol %", "arap vol %", "unscaled vol %", "X t=0/1", "X .5 lin/arap", "drift % (lin) deg",
              "ends", "solver", "pre s", "fac s", "ms", "fps");
}

void print_row(const Pair& p, const PairFigures& f) {
  std::vector<const SolverFigures*> rows{&f.ldlt};
  if (f.with_cholmod) rows.push_back(&f.cholmod);
  for (const SolverFigures* s : rows) {
    if (s == rows.front()) {
      char ends[16], middle[16];
      std::snprintf(ends, sizeof ends, "%lld/%lld", f.crossings_source, f.crossings_target);
      std::snprintf(middle, sizeof middle, "%lld/%lld", f.crossings_linear, f.crossings_arap);
      std::printf(
          "%-34s %6td %6td | %5.1f %5.1f %5.1f | %5.1f %5.1f %5.1f | %5.1f %5.1f %5.1f | %-13s | %-13s | %5.2f (%5.2f) "
          "%5.2f %4s |",
          p.label.c_str(), p.source.rows(), p.F.rows(), 100 * f.linear[0], 100 * f.linear[1], 100 * f.linear[2],
          100 * f.arap[0], 100 * f.arap[1], 100 * f.arap[2], 100 * f.unscaled[0], 100 * f.unscaled[1],
          100 * f.unscaled[2], ends, middle, f.drift_position, f.linear_drift_position, f.drift_degrees,
          f.ends_exact ? "yes" : "NO");
    } else {
      std::printf("%-34s %6s %6s | %17s | %17s | %17s | %13s | %13s | %17s %4s |", "", "", "", "", "", "", "", "", "",
                  "");
    }
    std::printf(" %-7s %6.3f %6.3f %6.1f %6.1f\n", solver_name(s->used), s->precompute_s, s->factor_s, 1e3 * s->frame_s,
                1 / s->frame_s);
  }
  std::fflush(stdout);
}

bool volumes_within(const PairFigures& f) {
  for (double r : f.arap)
    if (std::abs(r - 1) > kVolumeTolerance) return false;
  return true;
}

struct PairSpec {
  std::string source, target;
  std::string pairs_file;  // empty: SOURCE_TARGET.json in MESHMORPH_BENCH_WORKDIR
};

// The pairs file of a spec, or none (with a note) when an automatic one was not kept.
std::optional<std::string> pairs_file(const PairSpec& spec) {
  if (!spec.pairs_file.empty()) return spec.pairs_file;
  const char* kept = std::getenv("MESHMORPH_BENCH_WORKDIR");
  const std::filesystem::path file =
      std::filesystem::path(kept ? kept : "") / (spec.source + "_" + spec.target + ".json");
  if (kept && std::filesystem::exists(file)) return file.string();
  std::printf("%s -> %s skipped: no %s (run meshmorph_bench_morph with MESHMORPH_BENCH_WORKDIR set)\n",
              spec.source.c_str(), spec.target.c_str(), file.c_str());
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options =
      meshmorph::bench::parse_options(argc, argv, {"meshmorph_bench_interpolate", 3, "cow -> triceratops only"});
  try {
    meshmorph::bench::print_machine_and_build();
    std::printf("data:    %s\n", options.data_dir.c_str());
    std::printf("run:     median of %d repetition%s%s\n\n", options.repeat, options.repeat == 1 ? "" : "s",
                options.quick ? " (quick: cow -> triceratops only)" : "");
    std::vector<PairSpec> specs = {{"cow", "triceratops", std::string(kRepository) + "/examples/cow_triceratops.json"}};
    if (!options.quick)  // man -> armadillo last: it is the one subdivided to ~150k vertices
      for (const auto& [s, t] : std::vector<std::pair<std::string, std::string>>{
               {"dino", "camel"}, {"bull", "bear"}, {"homer", "man"}, {"man", "armadillo"}})
        specs.push_back({s, t, ""});
    bool ok = true;
    std::vector<Pair> pairs;
    const char* frames = std::getenv("MESHMORPH_BENCH_FRAMES");
    for (const PairSpec& spec : specs) {
      const std::optional<std::string> file = pairs_file(spec);
      if (!file) continue;
      try {
        pairs.push_back(morphed(options, spec.source, spec.target, *file));
      } catch (const meshmorph::Error& e) {
        std::printf("%s -> %s: the morph failed: %s\n", spec.source.c_str(), spec.target.c_str(), e.what());
        ok = false;
        continue;
      }
      if (frames && *frames) write_frames(pairs.back(), frames);
    }
    if (!options.quick && !pairs.empty()) pairs.push_back(subdivided(pairs.back(), kLargeVertices));
    std::printf("\n");
    print_header();
    double large_fps = 0;
    std::vector<std::string> over_volume, not_fewer;
    for (const Pair& p : pairs) {
      const PairFigures f = measure(options, p);
      print_row(p, f);
      ok &= f.finite && f.ends_exact;
      large_fps = 1 / f.ldlt.frame_s;
      if (!volumes_within(f)) over_volume.push_back(p.label);
      if (f.crossings_arap < 0 || f.crossings_linear < 0 || f.crossings_arap >= f.crossings_linear)
        not_fewer.push_back(p.label);
    }
    auto verdict = [](const std::vector<std::string>& failed) {
      std::string out = failed.empty() ? "PASS" : "FAIL:";
      for (const std::string& label : failed) out += " " + label + ";";
      return out;
    };
    std::printf("\nARAP volume within %.0f %% of the blend at t = .25, .5, .75 on every pair: %s\n",
                100 * kVolumeTolerance, verdict(over_volume).c_str());
    std::printf("ARAP fewer self-intersecting face pairs than linear at t = 0.5 on every pair: %s\n",
                verdict(not_fewer).c_str());
    if (!options.quick && !pairs.empty())
      std::printf("%s at %td vertices: %.1f frames per second after the factorization, target >= %.0f: %s\n",
                  pairs.back().label.c_str(), pairs.back().source.rows(), large_fps, kLargeFpsTarget,
                  large_fps >= kLargeFpsTarget ? "PASS" : "FAIL");
    if (!ok) std::printf("FAIL: a morph failed, a frame is not finite or an end is not the input\n");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshmorph_bench_interpolate: %s\n", e.what());
    return 1;
  }
}
