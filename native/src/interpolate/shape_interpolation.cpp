#include "meshmorph/interpolate/shape_interpolation.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCore>

#include <array>
#include <chrono>
#include <cmath>
#include <vector>

#include "closed_pieces.h"
#include "detail/parallel_for.h"
#include "detail/union_find.h"
#include "face_rotations.h"
#include "smooth_rotations.h"
#include "meshmorph/error.h"
#include "spd_solver.h"

namespace meshmorph {

// One face that carries a gradient. The energy of a face is its cotangent-weighted sum over its three
// edges (k opposite corner k, from corner k+1 to k+2) of |x_to - x_from - G(t) e0|^2, the Dirichlet
// energy of the difference between the fitted and the wanted map on that triangle.
struct FaceTerm {
  Eigen::Matrix3d stretch;
  Eigen::Vector3d axis;
  double angle = 0;
  std::array<Eigen::Vector3d, 3> e0;     // source edge vectors
  std::array<Eigen::Vector3d, 3> delta;  // target minus source edge vectors
  std::array<double, 3> weight{};        // cot(angle at corner k) / 2
  std::array<int, 3> from{}, to{};
};

namespace {

// What the constructor computes and every frame reads (ArapInterpolator::State is this, named so that
// the helpers below can take it).
struct Precomputed {
  MatrixX3d source, target;
  MatrixX3i F;
  std::vector<FaceTerm> terms;
  std::vector<int> unknown;           // per vertex: its row in the system, or -1 (held, or in no face)
  std::vector<int> piece;             // per vertex: its connected piece, or -1 (in no face with a gradient)
  std::vector<double> vertex_weight;  // mean of the source and target vertex areas
  int pieces = 0;
  int unknowns = 0;
  int degenerate = 0;
  double factorization_seconds = 0;
  std::unique_ptr<detail::SpdSolver> solver;
  bool keep_blended_volume = true;
  detail::ClosedPieces closed;                   // the pieces whose volume is blended
  std::vector<double> six_volume0, six_volume1;  // per closed piece, at the two ends
};

// Each closed piece scaled about its weighted centroid so that six times its volume is `wanted`.
void scale_to_volumes(const Precomputed& s, const std::vector<double>& wanted, MatrixX3d& V) {
  if (s.closed.count == 0) return;
  const std::vector<double> now = detail::six_volumes(V, s.F, s.closed);
  std::vector<Eigen::RowVector3d> moment(s.closed.count, Eigen::RowVector3d::Zero());
  std::vector<double> mass(s.closed.count, 0.0), scale(s.closed.count, 1.0);
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (const int p = s.closed.of_vertex[v]; p >= 0) {
      moment[p] += s.vertex_weight[v] * V.row(v);
      mass[p] += s.vertex_weight[v];
    }
  for (int p = 0; p < s.closed.count; ++p) {
    if (mass[p] > 0) moment[p] /= mass[p];
    // A frame turned inside out (or a blend through zero) has no positive scale that fixes it.
    if (wanted[p] / now[p] > 0 && std::isfinite(wanted[p] / now[p])) scale[p] = std::cbrt(wanted[p] / now[p]);
  }
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (const int p = s.closed.of_vertex[v]; p >= 0 && scale[p] != 1.0)
      V.row(v) = moment[p] + scale[p] * (V.row(v) - moment[p]);
}

// The Poisson fit of the wanted gradients at t, added to `out` (the linear blend on entry).
void add_fitted_offset(const Precomputed& s, double t, MatrixX3d& out) {
  // Solved for the offset from the linear blend: its wanted edge is G(t) e0 minus the blend's edge
  // e0 + t delta, which is exactly zero at t = 0 and zero to rounding at t = 1, so the middle meets both ends.
  std::vector<std::array<Eigen::Vector3d, 3>> residual(s.terms.size());
  detail::parallel_for(s.terms.size(), [&](std::size_t i) {
    const FaceTerm& term = s.terms[i];
    const Eigen::Matrix3d R = Eigen::AngleAxisd(t * term.angle, term.axis).toRotationMatrix();
    const Eigen::Matrix3d G_minus_I =
        R * ((1.0 - t) * Eigen::Matrix3d::Identity() + t * term.stretch) - Eigen::Matrix3d::Identity();
    for (int k = 0; k < 3; ++k) residual[i][k] = term.weight[k] * (G_minus_I * term.e0[k] - t * term.delta[k]);
  });
  // Row-major while scattering: each update touches one contiguous row.
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> B = Eigen::MatrixXd::Zero(s.unknowns, 3);
  for (std::size_t i = 0; i < s.terms.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const int ia = s.unknown[s.terms[i].from[k]], ib = s.unknown[s.terms[i].to[k]];
      if (ib >= 0) B.row(ib) += residual[i][k].transpose();
      if (ia >= 0) B.row(ia) -= residual[i][k].transpose();
    }
  const Eigen::MatrixXd offset = s.solver->solve(B);

  // Each piece's weighted centroid of the offset goes to zero: the blend already has the blended centroid.
  std::vector<Eigen::Vector3d> moment(s.pieces, Eigen::Vector3d::Zero());
  std::vector<double> mass(s.pieces, 0.0);
  for (Eigen::Index v = 0; v < out.rows(); ++v) {
    if (s.piece[v] < 0) continue;
    mass[s.piece[v]] += s.vertex_weight[v];
    if (s.unknown[v] >= 0) moment[s.piece[v]] += s.vertex_weight[v] * offset.row(s.unknown[v]).transpose();
  }
  for (int p = 0; p < s.pieces; ++p)
    if (mass[p] > 0) moment[p] /= mass[p];
  for (Eigen::Index v = 0; v < out.rows(); ++v) {
    if (s.piece[v] < 0) continue;
    Eigen::RowVector3d d = -moment[s.piece[v]].transpose();
    if (s.unknown[v] >= 0) d += offset.row(s.unknown[v]);
    out.row(v) += d;
  }
}

void report(const ArapInterpolationOptions& options, double fraction) {
  if (options.progress && !options.progress(fraction)) throw CancelledError("shape interpolation cancelled");
}

double vertex_area_share(const VerticesRef& V, const Eigen::Vector3i& f) {
  return (V.row(f[1]) - V.row(f[0])).cross(V.row(f[2]) - V.row(f[0])).norm() / 6.0;
}

}  // namespace

struct ArapInterpolator::State : Precomputed {};

ArapInterpolator::ArapInterpolator(const FacesRef& F, const VerticesRef& source, const VerticesRef& target,
                                   const ArapInterpolationOptions& options)
    : state_(std::make_unique<State>()) {
  const Eigen::Index nv = source.rows();
  MESHMORPH_REQUIRE(target.rows() == nv, InvalidMeshError, "shape interpolation: the source has ", nv,
                    " vertices but the target ", target.rows(), "; both shapes must share one vertex order");
  MESHMORPH_REQUIRE(F.size() == 0 || (F.minCoeff() >= 0 && F.maxCoeff() < nv), InvalidMeshError,
                    "shape interpolation: a face refers to a vertex beyond the ", nv, " given");
  MESHMORPH_REQUIRE(source.allFinite() && target.allFinite(), InvalidMeshError, "shape interpolation: the ",
                    source.allFinite() ? "target" : "source", " has non-finite coordinates");
  MESHMORPH_REQUIRE(options.rotation_smoothing >= 0 && std::isfinite(options.rotation_smoothing), Error,
                    "shape interpolation: the rotation smoothing must be a length of 0 or more (a fraction of "
                    "the diagonal), not ", options.rotation_smoothing);
  State& s = *state_;
  s.source = source;
  s.target = target;
  s.F = F;
  report(options, 0.0);

  const double diagonal = nv ? (source.colwise().maxCoeff() - source.colwise().minCoeff()).norm() : 0.0;
  detail::FaceRotations rotations =
      detail::face_rotations(F, source, target, options.degenerate_area * diagonal * diagonal, options.rotation_hint);
  s.degenerate = rotations.skipped_count;
  report(options, 0.2);
  detail::smooth_rotations(F, source, options.rotation_smoothing * diagonal, options.solver, rotations);
  report(options, 0.3);

  // Pieces are the vertices linked by faces with a gradient; each has one vertex held (the energy does
  // not see translation) and its centroid set afterwards.
  detail::UnionFind sets(nv);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (!rotations.skipped[f]) {
      sets.unite(F(f, 0), F(f, 1));
      sets.unite(F(f, 0), F(f, 2));
    }
  std::vector<char> in_face(nv, 0);
  s.vertex_weight.assign(nv, 0.0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3i face = F.row(f).transpose();
    const double share = 0.5 * (vertex_area_share(source, face) + vertex_area_share(target, face));
    for (int k = 0; k < 3; ++k) {
      s.vertex_weight[face[k]] += share;
      if (!rotations.skipped[f]) in_face[face[k]] = 1;
    }
  }
  s.keep_blended_volume = options.keep_blended_volume;
  if (s.keep_blended_volume) {
    s.closed = detail::closed_pieces(F, nv);
    s.six_volume0 = detail::six_volumes(source, F, s.closed);
    s.six_volume1 = detail::six_volumes(target, F, s.closed);
  }
  s.piece.assign(nv, -1);
  s.unknown.assign(nv, -1);
  std::vector<int> piece_of_root(nv, -1);
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (!in_face[v]) continue;
    int& root_piece = piece_of_root[sets.find(v)];
    if (root_piece < 0) {
      root_piece = s.pieces++;  // the piece's first vertex is the one held
      s.piece[v] = root_piece;
      continue;
    }
    s.piece[v] = root_piece;
    s.unknown[v] = s.unknowns++;
  }

  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(12 * (F.rows() - rotations.skipped_count));
  s.terms.reserve(F.rows() - rotations.skipped_count);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (rotations.skipped[f]) continue;
    FaceTerm term;
    term.stretch = rotations.stretch[f];
    term.angle = rotations.log_rotation[f].norm();
    term.axis = term.angle > 0 ? Eigen::Vector3d(rotations.log_rotation[f] / term.angle) : Eigen::Vector3d::UnitX();
    const double twice_area =
        (source.row(F(f, 1)) - source.row(F(f, 0))).cross(source.row(F(f, 2)) - source.row(F(f, 0))).norm();
    for (int k = 0; k < 3; ++k) {
      const int corner = F(f, k), a = F(f, (k + 1) % 3), b = F(f, (k + 2) % 3);
      const Eigen::Vector3d u = (source.row(a) - source.row(corner)).transpose();
      const Eigen::Vector3d w = (source.row(b) - source.row(corner)).transpose();
      term.weight[k] = 0.5 * u.dot(w) / twice_area;
      term.from[k] = a;
      term.to[k] = b;
      term.e0[k] = (source.row(b) - source.row(a)).transpose();
      term.delta[k] = (target.row(b) - target.row(a)).transpose() - term.e0[k];
      const int ia = s.unknown[a], ib = s.unknown[b];
      const double c = term.weight[k];
      if (ia >= 0) entries.emplace_back(ia, ia, c);
      if (ib >= 0) entries.emplace_back(ib, ib, c);
      if (ia >= 0 && ib >= 0) {
        entries.emplace_back(ia, ib, -c);
        entries.emplace_back(ib, ia, -c);
      }
    }
    s.terms.push_back(term);
  }
  Eigen::SparseMatrix<double> L(s.unknowns, s.unknowns);
  L.setFromTriplets(entries.begin(), entries.end());
  entries = {};
  report(options, 0.4);

  const auto start = std::chrono::steady_clock::now();
  if (s.unknowns > 0) s.solver = std::make_unique<detail::SpdSolver>(L, options.solver);
  s.factorization_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report(options, 1.0);
}

ArapInterpolator::~ArapInterpolator() = default;
ArapInterpolator::ArapInterpolator(ArapInterpolator&&) noexcept = default;
ArapInterpolator& ArapInterpolator::operator=(ArapInterpolator&&) noexcept = default;

PoissonSolver ArapInterpolator::solver() const {
  return state_->solver ? state_->solver->kind() : PoissonSolver::kSimplicialLDLT;
}
double ArapInterpolator::factorization_seconds() const { return state_->factorization_seconds; }
int ArapInterpolator::degenerate_faces() const { return state_->degenerate; }

MatrixX3d ArapInterpolator::at(double t) const {
  const State& s = *state_;
  // The ends are the inputs themselves, not a solve that reproduces them to rounding.
  if (t == 0.0) return s.source;
  if (t == 1.0) return s.target;
  MatrixX3d out = (1.0 - t) * s.source + t * s.target;
  if (s.unknowns > 0) add_fitted_offset(s, t, out);
  if (s.keep_blended_volume) {
    std::vector<double> wanted(s.closed.count);
    for (int p = 0; p < s.closed.count; ++p) wanted[p] = (1.0 - t) * s.six_volume0[p] + t * s.six_volume1[p];
    scale_to_volumes(s, wanted, out);
  }
  return out;
}

}  // namespace meshmorph
