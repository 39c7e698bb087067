// meshmorph_bench_interpolate [DATA_DIR] [--repeat N] [--quick]
//
// The in-betweens of issue 13 on real morphs: each pair is one metamesh in two shapes, made here by
// meshmorph::morph (cow -> triceratops with examples/cow_triceratops.json; man -> armadillo with the
// automatic pairs bench_morph keeps in MESHMORPH_BENCH_WORKDIR as man_armadillo.json, skipped when that
// file is missing), and a large one: the last pair's metamesh 1-to-4 subdivided until it has at least
// 100,000 vertices (both shapes alike, so they stay one mesh).
// For fair volumes both shapes are first centred on their centroids and scaled to a unit bounding-box
// diagonal, and the target is turned onto the source by the best rotation over the corresponding
// vertices (Kabsch), so that no global turn between the two files counts against the linear blend.
// Per pair: the volume at t = 0.25, 0.5, 0.75 relative to the linear blend of the two end volumes, for
// the linear blend and for ArapInterpolator, in the same run; the precomputation and factorization
// seconds and the frames per second after it, with Eigen's SimplicialLDLT (the default) and, when the
// library was built with MESHMORPH_CHOLMOD=ON, with CHOLMOD.
// MESHMORPH_BENCH_FRAMES=DIR also writes the first pair's frames t = 0, .25, .5, .75, 1 of both methods
// as DIR/{linear,arap}_T.obj.
// Exit status 0 unless a morph fails or a frame is not finite; the 5 fps target (SimplicialLDLT) prints
// PASS or FAIL without changing it: timings on a shared machine are not a test.

#include <Eigen/LU>
#include <Eigen/SVD>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench_support.h"
#include "meshmorph/error.h"
#include "meshmorph/interpolate/shape_interpolation.h"
#include "meshmorph/interpolate/signed_volume.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/io/write_mesh.h"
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

struct Pair {
  std::string label;
  MatrixX3i F;
  MatrixX3d source, target;
};

// Centred on the centroid, scaled to a unit bounding-box diagonal.
MatrixX3d unit_diagonal(const MatrixX3d& V) {
  const MatrixX3d centred = V.rowwise() - V.colwise().mean();
  return centred / (centred.colwise().maxCoeff() - centred.colwise().minCoeff()).norm();
}

// Both shapes at unit diagonal, the target turned onto the source (Kabsch over corresponding vertices).
void upright(Pair& p) {
  p.source = unit_diagonal(p.source);
  p.target = unit_diagonal(p.target);
  const Eigen::Matrix3d H = p.target.transpose() * p.source;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  p.target = p.target * R.transpose();
}

Pair morphed(const Options& options, const std::string& label, const std::string& source, const std::string& target,
             const std::string& pairs_file) {
  const auto s = meshmorph::read_mesh(options.data_dir + "/" + source + ".off").mesh;
  const auto t = meshmorph::read_mesh(options.data_dir + "/" + target + ".off").mesh;
  const meshmorph::MorphResult m = meshmorph::morph(s.V, s.F, t.V, t.F, meshmorph::read_pairs(pairs_file));
  Pair p{label, m.F, m.source, m.target};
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
  return {in.label + " x" + std::to_string(rounds) + " subdivided", s.F, s.V, t.V};
}

struct SolverFigures {
  PoissonSolver used = PoissonSolver::kSimplicialLDLT;
  double precompute_s = 0, factor_s = 0, frame_s = 0;
};

struct PairFigures {
  double linear[3] = {}, arap[3] = {};  // volume / blend of end volumes at 0.25, 0.5, 0.75
  SolverFigures cholmod, ldlt;
  bool with_cholmod = false;  // the library was built with MESHMORPH_CHOLMOD
  bool finite = true;
};

double blended_volume_ratio(const Pair& p, const MatrixX3d& V, double t) {
  const double v0 = meshmorph::signed_volume(p.source, p.F), v1 = meshmorph::signed_volume(p.target, p.F);
  return meshmorph::signed_volume(V, p.F) / ((1 - t) * v0 + t * v1);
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

PairFigures measure(const Options& options, const Pair& p) {
  PairFigures f;
  const ArapInterpolator arap(p.F, p.source, p.target);
  ArapInterpolationOptions ask_cholmod;
  ask_cholmod.solver = PoissonSolver::kCholmod;
  f.with_cholmod =
      ArapInterpolator(p.F.topRows(1), p.source, p.target, ask_cholmod).solver() == PoissonSolver::kCholmod;
  for (int k = 0; k < 3; ++k) {
    const double t = kQuarterTimes[k];
    const MatrixX3d V = arap.at(t);
    f.finite &= V.allFinite();
    f.arap[k] = blended_volume_ratio(p, V, t);
    f.linear[k] = blended_volume_ratio(p, (1 - t) * p.source + t * p.target, t);
  }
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

void write_frames(const Pair& p, const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  const ArapInterpolator arap(p.F, p.source, p.target);
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    char name[32];
    std::snprintf(name, sizeof name, "%.2f.obj", t);
    meshmorph::write_mesh((folder / ("linear_" + std::string(name))).string(), (1 - t) * p.source + t * p.target, p.F);
    meshmorph::write_mesh((folder / ("arap_" + std::string(name))).string(), arap.at(t), p.F);
  }
  std::printf("frames:  wrote %s/{linear,arap}_{0.00,0.25,0.50,0.75,1.00}.obj (%s)\n", folder.c_str(), p.label.c_str());
}

const char* solver_name(PoissonSolver s) { return s == PoissonSolver::kCholmod ? "CHOLMOD" : "LDLT"; }

void print_header() {
  std::printf("volume = volume at t / ((1 - t) V0 + t V1), %% (100 = the blend of the end volumes);\n");
  std::printf("pre s = ArapInterpolator constructor (gradients, polar decompositions, propagation, assembly,\n");
  std::printf("  factorization), fac s = its analyse + factorize, ms = one at(t) (right-hand side + 3 solves),\n");
  std::printf("  fps = 1 / ms; medians; CHOLMOD = supernodal LLT, LDLT = Eigen::SimplicialLDLT.\n\n");
  std::printf("%-38s %7s %7s | %-19s | %-19s | %-8s %6s %6s %7s %6s\n", "pair", "V", "F", "linear vol % .25/.5/.75",
              "arap vol % .25/.5/.75", "solver", "pre s", "fac s", "ms", "fps");
}

void print_row(const Pair& p, const PairFigures& f) {
  std::vector<const SolverFigures*> rows{&f.ldlt};
  if (f.with_cholmod) rows.push_back(&f.cholmod);
  for (const SolverFigures* s : rows) {
    const bool first = s == rows.front();
    if (first)
      std::printf("%-38s %7td %7td | %5.1f %5.1f %5.1f   | %5.1f %5.1f %5.1f   |", p.label.c_str(), p.source.rows(),
                  p.F.rows(), 100 * f.linear[0], 100 * f.linear[1], 100 * f.linear[2], 100 * f.arap[0], 100 * f.arap[1],
                  100 * f.arap[2]);
    else
      std::printf("%-38s %7s %7s | %19s | %19s |", "", "", "", "", "");
    std::printf(" %-8s %6.3f %6.3f %7.1f %6.1f\n", solver_name(s->used), s->precompute_s, s->factor_s, 1e3 * s->frame_s,
                1 / s->frame_s);
  }
  std::fflush(stdout);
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
    std::vector<Pair> pairs;
    pairs.push_back(morphed(options, "cow -> triceratops", "cow", "triceratops",
                            std::string(kRepository) + "/examples/cow_triceratops.json"));
    if (const char* frames = std::getenv("MESHMORPH_BENCH_FRAMES"); frames && *frames) write_frames(pairs[0], frames);
    if (!options.quick) {
      const char* kept = std::getenv("MESHMORPH_BENCH_WORKDIR");
      const std::filesystem::path file = std::filesystem::path(kept ? kept : "") / "man_armadillo.json";
      if (kept && std::filesystem::exists(file))
        pairs.push_back(morphed(options, "man -> armadillo", "man", "armadillo", file.string()));
      else
        std::printf("man -> armadillo skipped: no %s (run meshmorph_bench_morph with MESHMORPH_BENCH_WORKDIR set)\n\n",
                    file.c_str());
      pairs.push_back(subdivided(pairs.back(), kLargeVertices));
    }
    print_header();
    bool ok = true;
    double large_fps = 0;
    for (const Pair& p : pairs) {
      const PairFigures f = measure(options, p);
      print_row(p, f);
      ok &= f.finite;
      large_fps = 1 / f.ldlt.frame_s;
    }
    if (!options.quick)
      std::printf("\n%s at %td vertices: %.1f frames per second after the factorization, target >= %.0f: %s\n",
                  pairs.back().label.c_str(), pairs.back().source.rows(), large_fps, kLargeFpsTarget,
                  large_fps >= kLargeFpsTarget ? "PASS" : "FAIL");
    if (!ok) std::printf("FAIL: a frame has non-finite coordinates\n");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshmorph_bench_interpolate: %s\n", e.what());
    return 1;
  }
}
