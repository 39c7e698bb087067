// meshmorph_bench_ground_truth [DATA_DIR] [--quick]
//
// The ground-truth bed of issue 11: a real mesh against its own remeshed, non-rigidly deformed copy,
// where the correct correspondence is known.
// - The copy: the mesh decimated to 30 % of its vertices (meshmorph::simplify, whose vertices are input
//   vertices), then 1-to-4 midpoint subdivision (so neither vertex set nor connectivity is the input's)
//   with each midpoint moved to the closest point of the input surface,
//   then a smooth deformation D: a twist about the mesh's long axis (up to 20° at its ends, 40° from end
//   to end) and a bend across it (a parabola, 10 % of the half length at the ends).
// - The control: the input itself deformed (same mesh), to tell the remeshing's part from the deformation's.
// - Landmarks: 10, 25 and 50 decimated vertices drawn with a fixed seed; each pairs an input vertex with
//   the copy's vertex made from it, an exact correspondence.
// - Both methods on each case (MorphMethod::kCommon, and kThesis as the baseline in the same run).
// - Map error: for every metamesh vertex, its t = 1 point undeformed (D^-1, exact) against its t = 0
//   point: mean and max in % of the input's bounding-box diagonal. The floor under it is the distance
//   between the input and the undeformed copy (decimation moves the surface), printed per mesh as
//   "remesh" (two-sided Hausdorff, vertices and face centroids).
// Exit status 0 unless the copy cannot be made; a failed morph is a row of the table, not an abort.

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bench_support.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/metamesh/surface_distance.h"
#include "meshmorph/morph/morph.h"
#include "meshmorph/simplify/simplify.h"
#include "meshmorph/validate/validate_mesh.h"

namespace {

using namespace meshmorph;

// The twist-and-bend field, in the mesh's principal frame (x along the longest axis, centred).
struct Deformation {
  Eigen::Vector3d centre;
  Eigen::Matrix3d frame;  // columns: principal axes, longest first
  double half_length = 1;
  double twist = 20 * M_PI / 180;  // at x = +-half_length
  double bend = 0.1;               // y offset at x = +-half_length, in units of half_length

  Eigen::Vector3d local(const Eigen::Vector3d& p) const { return frame.transpose() * (p - centre); }
  Eigen::Vector3d global(const Eigen::Vector3d& q) const { return frame * q + centre; }

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const {
    Eigen::Vector3d q = local(p);
    const double s = q.x() / half_length, a = twist * s;
    const double y = std::cos(a) * q.y() - std::sin(a) * q.z(), z = std::sin(a) * q.y() + std::cos(a) * q.z();
    return global({q.x(), y + bend * half_length * s * s, z});
  }
  // x is kept by both steps, so the inverse is exact: unbend, then untwist.
  Eigen::Vector3d undo(const Eigen::Vector3d& p) const {
    Eigen::Vector3d q = local(p);
    const double s = q.x() / half_length, a = -twist * s;
    const double y0 = q.y() - bend * half_length * s * s;
    return global({q.x(), std::cos(a) * y0 - std::sin(a) * q.z(), std::sin(a) * y0 + std::cos(a) * q.z()});
  }
};

Deformation deformation_for(const MatrixX3d& V) {
  Deformation d;
  d.centre = V.colwise().mean().transpose();
  const MatrixX3d C = V.rowwise() - d.centre.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C.transpose() * C);
  d.frame = eig.eigenvectors().rowwise().reverse();  // largest variance first
  if (d.frame.determinant() < 0) d.frame.col(2) *= -1;  // a rotation, so that D keeps orientation
  const Eigen::VectorXd x = C * d.frame.col(0);
  d.half_length = 0.5 * (x.maxCoeff() - x.minCoeff());
  return d;
}

struct Copy {
  TriangleMesh undeformed, deformed;
  std::vector<int> input_of;  // copy vertex i < input_of.size(): the input vertex it is
};

// Decimation to 30 % keeps input vertices (first in the copy, in increasing input order); the 1-to-4
// subdivision appends the edge midpoints after them.
Copy make_copy(const TriangleMesh& input, const Deformation& d) {
  SimplifyOptions options;
  options.target_vertices = static_cast<std::size_t>(0.3 * static_cast<double>(input.V.rows()));
  const SimplifyResult simplified = simplify(input.V, input.F, options);
  Copy c;
  c.undeformed = bench::subdivide_midpoints(simplified.mesh);
  c.input_of = simplified.original_index;
  // Each midpoint moved to the closest point of the input surface, so that the copy is a remesh of the
  // input (its vertices on it) and, left on its edge, no midpoint is in line with two of its neighbours:
  // parameterize's own decimation of the copy collapses such lines into zero-area faces and refuses.
  const SurfaceDistanceField surface(input.V, input.F);
  for (Eigen::Index i = static_cast<Eigen::Index>(c.input_of.size()); i < c.undeformed.V.rows(); ++i)
    c.undeformed.V.row(i) = surface.closest(c.undeformed.V.row(i).transpose()).point.transpose();
  double off = 0;  // the kept vertices must sit where their input vertices are
  for (std::size_t i = 0; i < c.input_of.size(); ++i)
    off = std::max(off, (c.undeformed.V.row(static_cast<Eigen::Index>(i)) - input.V.row(c.input_of[i])).norm());
  if (off > 0) throw std::runtime_error("decimated vertices moved by " + std::to_string(off));
  const MeshReport report = validate_mesh(c.undeformed.V, c.undeformed.F);
  if (report.topology != Topology::kSphere)
    throw std::runtime_error("the copy is not a valid closed mesh: " + (report.reasons.empty() ? "" : report.reasons.front()));
  c.deformed = c.undeformed;
  for (Eigen::Index i = 0; i < c.deformed.V.rows(); ++i)
    c.deformed.V.row(i) = d.apply(c.undeformed.V.row(i).transpose()).transpose();
  return c;
}

// The control: the input itself deformed, same vertices and faces (the correspondence is the identity),
// which tells the remeshing's part of a failure from the deformation's.
Copy deformed_only(const TriangleMesh& input, const Deformation& d) {
  Copy c;
  c.undeformed = input;
  c.input_of.resize(static_cast<std::size_t>(input.V.rows()));
  for (std::size_t i = 0; i < c.input_of.size(); ++i) c.input_of[i] = static_cast<int>(i);
  c.deformed = input;
  for (Eigen::Index i = 0; i < c.deformed.V.rows(); ++i) c.deformed.V.row(i) = d.apply(input.V.row(i).transpose()).transpose();
  return c;
}

std::vector<FeaturePair> random_landmarks(const Copy& c, std::size_t count, unsigned seed) {
  std::mt19937 random(seed);
  std::vector<int> order(c.input_of.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::shuffle(order.begin(), order.end(), random);
  std::vector<FeaturePair> pairs;
  for (std::size_t k = 0; k < count && k < order.size(); ++k)
    pairs.push_back({c.input_of[static_cast<std::size_t>(order[k])], order[k], ""});
  return pairs;
}

struct Row {
  bool ok = false;
  std::string failure;
  double seconds = 0, mean_percent = 0, max_percent = 0;
  Eigen::Index vertices = 0;
};

Row run(const TriangleMesh& input, const Copy& c, const Deformation& d, const std::vector<FeaturePair>& pairs,
        MorphMethod method, double diagonal) {
  Row row;
  MorphOptions options;
  options.method = method;
  try {
    const auto start = std::chrono::steady_clock::now();
    const auto since = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    MorphResult r;
    try {
      r = morph(input.V, input.F, c.deformed.V, c.deformed.F, pairs, options);
    } catch (...) {
      row.seconds = since();
      throw;
    }
    row.seconds = since();
    row.ok = true;
    row.vertices = r.source.rows();
    double sum = 0;
    for (Eigen::Index i = 0; i < r.source.rows(); ++i) {
      const double e = (d.undo(r.target.row(i).transpose()) - r.source.row(i).transpose()).norm();
      sum += e;
      row.max_percent = std::max(row.max_percent, e);
    }
    row.mean_percent = 100 * sum / static_cast<double>(std::max<Eigen::Index>(1, r.source.rows())) / diagonal;
    row.max_percent *= 100 / diagonal;
  } catch (const std::exception& e) {
    row.failure = e.what();
  }
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  const bench::Options options = bench::parse_options(
      argc, argv, {"meshmorph_bench_ground_truth", 1, "cow with 10 landmarks"});
  bench::print_machine_and_build();
  const std::vector<std::string> meshes = options.quick ? std::vector<std::string>{"cow"}
                                                        : std::vector<std::string>{"cow", "bull"};
  const std::vector<std::size_t> counts = options.quick ? std::vector<std::size_t>{10}
                                                        : std::vector<std::size_t>{10, 25, 50};
  std::printf("%-6s %-8s %6s %6s %5s  %-7s %-4s %7s %8s %8s %8s\n", "mesh", "copy", "input", "copy V", "marks",
              "method", "ok", "seconds", "vertices", "mean %", "max %");
  std::vector<std::string> failures;
  for (const std::string& name : meshes) {
    TriangleMesh input;
    try {
      input = read_mesh(options.data_dir + "/" + name + ".off").mesh;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
      return 1;
    }
    const Deformation d = deformation_for(input.V);
    const double diagonal = (input.V.colwise().maxCoeff() - input.V.colwise().minCoeff()).norm();
    Copy remeshed;
    try {
      remeshed = make_copy(input, d);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
      return 1;
    }
    const Copy control = deformed_only(input, d);
    double inverse_error = 0;  // D^-1 (D (x)) = x, or the figures below measure the wrong thing
    for (Eigen::Index i = 0; i < input.V.rows(); ++i)
      inverse_error = std::max(inverse_error, (d.undo(d.apply(input.V.row(i).transpose())) - input.V.row(i).transpose()).norm());
    if (inverse_error > 1e-9 * diagonal) {
      std::fprintf(stderr, "%s: the deformation's inverse is off by %g\n", name.c_str(), inverse_error);
      return 1;
    }
    std::printf("%s: copy of %lld vertices (%zu kept input vertices); remesh floor %.3f %% (Hausdorff, input vs undeformed copy)\n",
                name.c_str(), static_cast<long long>(remeshed.undeformed.V.rows()), remeshed.input_of.size(),
                hausdorff_percent(remeshed.undeformed.V, remeshed.undeformed.F, input.V, input.F));
    for (const Copy* copy : {static_cast<const Copy*>(&control), static_cast<const Copy*>(&remeshed)})
    for (const std::size_t count : counts) {
      const Copy& c = *copy;
      const std::string kind = copy == &control ? "deformed" : "remeshed";
      const std::vector<FeaturePair> pairs = random_landmarks(c, count, 1);
      for (const MorphMethod method : {MorphMethod::kCommon, MorphMethod::kThesis}) {
        const Row row = run(input, c, d, pairs, method, diagonal);
        std::printf("%-6s %-8s %6lld %6lld %5zu  %-7s %-4s %7.2f %8lld %8.3f %8.3f\n", name.c_str(), kind.c_str(),
                    static_cast<long long>(input.V.rows()), static_cast<long long>(c.deformed.V.rows()), count,
                    to_string(method), row.ok ? "yes" : "NO", row.seconds, static_cast<long long>(row.vertices),
                    row.mean_percent, row.max_percent);
        std::fflush(stdout);
        if (!row.ok) failures.push_back(name + " " + kind + ", " + std::to_string(count) + " landmarks, " + to_string(method) + ": " + row.failure);
      }
    }
  }
  for (const std::string& f : failures) std::printf("failed: %s\n", f.c_str());
  return 0;
}
