#include "correspond/barrier_newton.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <array>
#include <cmath>
#include <limits>

#include "correspond/map_walk.h"
#include "detail/orientation.h"
#include "detail/parallel_for.h"

namespace meshmorph::correspond {
namespace {

using Mat32 = Eigen::Matrix<double, 3, 2>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// The directions a vertex may move in: the sphere's tangent plane, the disk's plane, or the circle's
// tangent on the rim; columns beyond the vertex's unknowns are zero.
Mat32 tangent_basis(bool sphere, bool rim, int dofs, const Vec3& p) {
  Mat32 U = Mat32::Zero();
  if (dofs == 0) return U;
  if (sphere) {
    const Vec3 helper = std::abs(p.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 t1 = p.cross(helper).normalized();
    U.col(0) = t1;
    U.col(1) = p.cross(t1).normalized();
  } else if (rim) {
    U.col(0) = Vec3(-p.y(), p.x(), 0).normalized();
  } else {
    U.col(0) = Vec3::UnitX();
    U.col(1) = Vec3::UnitY();
  }
  return U;
}

// Moves p by U * d and back into the domain.
Vec3 retract(bool sphere, bool rim, const Vec3& p, const Mat32& U, const Eigen::Vector2d& d) {
  if (sphere) return (p + U * d).normalized();
  if (rim) {
    const double angle = std::atan2(p.y(), p.x()) + d.x();  // U's column is the unit tangent: d is arc length
    return Vec3(std::cos(angle), std::sin(angle), 0);
  }
  return p + U * d;
}

// The nearest positive semi-definite matrix: negative eigenvalues clamped to zero.
Mat6 project_positive(const Mat6& H) {
  Eigen::SelfAdjointEigenSolver<Mat6> eig(H);
  const Vec6 lambda = eig.eigenvalues().cwiseMax(0.0);
  return eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
}

// On the sphere a face is measured in the plane touching the sphere at the centre c of its corners,
// where they land by central projection p / (p . c): great circles become straight lines there, so
// the face's area there falls to zero exactly when its orientation test does (the chords' triangle
// keeps an area when the three corners reach one great circle, and would let a step fold a large face
// at a finite energy). The disk's faces are their own.
Vec3 face_centre(const Vec3& p, const Vec3& q, const Vec3& r) { return (p + q + r).normalized(); }

// The central projection of p onto the plane touching the sphere at c, and its Jacobian (I - p' c^T) / (p . c).
Vec3 onto_tangent_plane(const Vec3& p, const Vec3& c, Eigen::Matrix3d* jacobian = nullptr) {
  const double along = p.dot(c);
  const Vec3 projected = p / along;
  if (jacobian) *jacobian = (Eigen::Matrix3d::Identity() - projected * c.transpose()) / along;
  return projected;
}

// A face's corners as its energy sees them: on the sphere in the plane touching it at c (c: their own
// centre when null), with each projection's Jacobian where asked; in the disk as they are (Jacobians
// the identity). False where a corner lies on c's far hemisphere (no projection).
bool measured_corners(bool sphere, const std::array<Vec3, 3>& b, const Vec3* c, std::array<Vec3, 3>& out,
                      std::array<Eigen::Matrix3d, 3>* jacobians = nullptr) {
  const Vec3 centre = sphere ? (c ? *c : face_centre(b[0], b[1], b[2])) : Vec3::Zero();
  for (int k = 0; k < 3; ++k) {
    if (jacobians) (*jacobians)[k].setIdentity();
    if (!sphere) {
      out[k] = b[k];
      continue;
    }
    if (!(b[k].dot(centre) > 0)) return false;
    out[k] = onto_tangent_plane(b[k], centre, jacobians ? &(*jacobians)[k] : nullptr);
  }
  return true;
}

std::array<Vec3, 3> corners_of(const Face& f, const std::vector<Vec3>& P) { return {P[f[0]], P[f[1]], P[f[2]]}; }

}  // namespace

struct BarrierNewton::Solver {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  bool analyzed = false;
};

BarrierNewton::BarrierNewton(const CommonMesh& T, const std::vector<Vec3>& reference, const std::vector<char>& held,
                             const SurfaceTerm* surface)
    : solver_(std::make_unique<Solver>()) {
  if (surface) {
    surface_ = std::make_unique<SurfaceTerm>(*surface);
    hints_.assign(T.b.size(), -1);
  }
  const int n = T.vertices();
  dofs_.assign(static_cast<std::size_t>(n), 2);
  for (int i = 0; i < n; ++i)
    if (!T.sphere && T.rim[i]) dofs_[i] = 1;
  for (int i = 0; i < n; ++i)
    if (held[i]) dofs_[i] = 0;
  dof_.assign(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < n; ++i)
    if (dofs_[i]) {
      dof_[i] = unknowns_;
      unknowns_ += dofs_[i];
    }
  references_.reserve(T.faces.size());
  sphere_ = T.sphere;
  for (const Face& f : T.faces) {
    std::array<Vec3, 3> r;
    measured_corners(sphere_, corners_of(f, reference), nullptr, r);  // about their own centre: always
    references_.push_back(make_reference(r[0], r[1], r[2]));
    reference_area_ += references_.back().area;
  }
}

double BarrierNewton::face_energy(std::size_t f, const Face& face, const std::vector<Vec3>& b, const Vec3* centre) const {
  std::array<Vec3, 3> p;
  if (!measured_corners(sphere_, corners_of(face, b), centre, p)) return std::numeric_limits<double>::infinity();
  return symmetric_dirichlet(references_[f], p[0], p[1], p[2]);
}

BarrierNewton::~BarrierNewton() = default;

void BarrierNewton::lift_all(const CommonMesh& T, const std::vector<Vec3>& b, std::vector<Vec3>& x,
                             std::vector<Eigen::Matrix<double, 3, 2>>* derivative) const {
  const InputMap& target = *surface_->target;
  const double s = surface_->scale;
  x.resize(b.size());
  if (derivative) derivative->assign(b.size(), Eigen::Matrix<double, 3, 2>::Zero());
  detail::parallel_for(b.size(), [&](std::size_t i) {
    const SurfacePoint p = target.locate(b[i], hints_[i]);
    hints_[i] = p.face;
    x[i] = s * target.lift(p);
    if (!derivative || !dofs_[i]) return;
    constexpr double h = 1e-7;
    const bool rim = !T.sphere && T.rim[i];
    const Mat32 U = tangent_basis(T.sphere, rim, dofs_[i], b[i]);
    for (int k = 0; k < dofs_[i]; ++k) {
      const Eigen::Vector2d d = h * Eigen::Vector2d::Unit(k);
      const Vec3 moved = s * target.lift(target.locate(retract(T.sphere, rim, b[i], U, d), p.face));
      (*derivative)[i].col(k) = (moved - x[i]) / h;
    }
  });
}

double BarrierNewton::surface_energy(const CommonMesh& T, const std::vector<Vec3>& b) const {
  std::vector<Vec3> x;
  lift_all(T, b, x, nullptr);
  double sum = 0;
  for (std::size_t f = 0; f < T.faces.size(); ++f) {
    const ReferenceTriangle& r = surface_->references[f];
    if (!(r.area > 0)) continue;
    const Face& face = T.faces[f];
    sum += symmetric_dirichlet(r, x[face[0]], x[face[1]], x[face[2]]);
  }
  return surface_->weight * sum;
}

double BarrierNewton::energy(const CommonMesh& T, const std::vector<Vec3>& b, const std::vector<Pull>& pulls) const {
  return energy_with(T, b, pulls, nullptr);
}

double BarrierNewton::energy_with(const CommonMesh& T, const std::vector<Vec3>& b, const std::vector<Pull>& pulls,
                                  const std::vector<Vec3>* centres) const {
  // Faces are summed in blocks of a fixed size, so the total does not depend on the thread count.
  constexpr std::size_t kBlock = 4096;
  const std::size_t m = T.faces.size(), blocks = (m + kBlock - 1) / kBlock;
  std::vector<double> partial(blocks, 0.0);
  detail::parallel_for(blocks, [&](std::size_t k) {
    double sum = 0;
    for (std::size_t f = k * kBlock; f < std::min(m, (k + 1) * kBlock); ++f) {
      sum += face_energy(f, T.faces[f], b, centres ? &(*centres)[f] : nullptr);
    }
    partial[k] = sum;
  });
  double total = 0;
  for (const double p : partial) total += p;
  if (surface_) total = surface_->domain_weight * total + surface_energy(T, b);
  for (const Pull& p : pulls) total += p.weight * (b[p.vertex] - p.goal).squaredNorm();
  return total;
}

NewtonStep BarrierNewton::step(CommonMesh& T, const std::vector<Pull>& pulls) const {
  const int n = T.vertices();
  std::vector<Mat32> U(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) U[i] = tangent_basis(T.sphere, !T.sphere && T.rim[i], dofs_[i], T.b[i]);

  // Per face: gradient and projected Hessian in the corners' tangent unknowns.
  const std::size_t m = T.faces.size();
  std::vector<Vec6> g_local(m);
  std::vector<Mat6> H_local(m);
  // The tangent planes stay where they are for this step (and its line search): one energy throughout.
  std::vector<Vec3> centres;
  if (sphere_) {
    centres.resize(m);
    for (std::size_t f = 0; f < m; ++f)
      centres[f] = face_centre(T.b[T.faces[f][0]], T.b[T.faces[f][1]], T.b[T.faces[f][2]]);
  }
  std::vector<Vec3> lifted;
  std::vector<Eigen::Matrix<double, 3, 2>> lift_derivative;
  if (surface_) lift_all(T, T.b, lifted, &lift_derivative);
  detail::parallel_for(m, [&](std::size_t f) {
    const Face& face = T.faces[f];
    double e = 0;
    Eigen::Matrix<double, 9, 1> g9;
    Eigen::Matrix<double, 9, 9> H9;
    std::array<Vec3, 3> corner;
    std::array<Eigen::Matrix3d, 3> P;
    if (!measured_corners(sphere_, corners_of(face, T.b), sphere_ ? &centres[f] : nullptr, corner, &P) ||
        !symmetric_dirichlet(references_[f], corner[0], corner[1], corner[2], e, g9, H9)) {
      g_local[f].setZero();
      H_local[f].setZero();
      return;
    }
    // The chain through the projection; its own second derivative is left out (the Hessian is made
    // positive below, and the line search judges every step).
    Eigen::Matrix<double, 9, 6> J = Eigen::Matrix<double, 9, 6>::Zero();
    for (int c = 0; c < 3; ++c) J.block<3, 2>(3 * c, 2 * c) = P[c] * U[face[c]];
    g_local[f] = J.transpose() * g9;
    H_local[f] = project_positive(J.transpose() * H9 * J);
    if (!surface_) return;
    g_local[f] *= surface_->domain_weight;
    H_local[f] *= surface_->domain_weight;
    const ReferenceTriangle& r = surface_->references[f];
    if (!(r.area > 0) ||
        !symmetric_dirichlet(r, lifted[face[0]], lifted[face[1]], lifted[face[2]], e, g9, H9))
      return;
    // Through the lift, linear on each face of the target's map (its second derivative is zero there).
    J.setZero();
    for (int c = 0; c < 3; ++c) J.block<3, 2>(3 * c, 2 * c) = lift_derivative[face[c]];
    g_local[f] += surface_->weight * J.transpose() * g9;
    H_local[f] += surface_->weight * project_positive(J.transpose() * H9 * J);
  });

  Eigen::VectorXd g = Eigen::VectorXd::Zero(unknowns_);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(m * 36 + static_cast<std::size_t>(unknowns_));
  for (std::size_t f = 0; f < m; ++f) {
    const Face& face = T.faces[f];
    for (int r = 0; r < 6; ++r) {
      const int vr = face[r / 2];
      if (r % 2 >= dofs_[vr]) continue;
      const int row = dof_[vr] + r % 2;
      g[row] += g_local[f][r];
      for (int c = 0; c < 6; ++c) {
        const int vc = face[c / 2];
        if (c % 2 >= dofs_[vc]) continue;
        triplets.emplace_back(row, dof_[vc] + c % 2, H_local[f](r, c));
      }
    }
  }
  for (const Pull& p : pulls) {
    const Eigen::Vector2d pull = U[p.vertex].transpose() * (2 * p.weight * (T.b[p.vertex] - p.goal));
    for (int j = 0; j < dofs_[p.vertex]; ++j) {
      g[dof_[p.vertex] + j] += pull[j];
      triplets.emplace_back(dof_[p.vertex] + j, dof_[p.vertex] + j, 2 * p.weight);
    }
  }
  // A small ridge keeps the system definite where the projection left a null direction.
  double diagonal = 0;
  for (const auto& t : triplets)
    if (t.row() == t.col()) diagonal += t.value();
  const double ridge = 1e-9 * diagonal / std::max(unknowns_, 1) + 1e-300;
  for (int i = 0; i < unknowns_; ++i) triplets.emplace_back(i, i, ridge);

  Eigen::SparseMatrix<double> H(unknowns_, unknowns_);
  H.setFromTriplets(triplets.begin(), triplets.end());
  if (!solver_->analyzed) {
    solver_->ldlt.analyzePattern(H);
    solver_->analyzed = true;
  }
  solver_->ldlt.factorize(H);
  NewtonStep result;
  const std::vector<Vec3>* fixed = sphere_ ? &centres : nullptr;
  result.energy_before = energy_with(T, T.b, pulls, fixed);
  result.energy_after = result.energy_before;
  if (solver_->ldlt.info() != Eigen::Success) return result;
  const Eigen::VectorXd d = solver_->ldlt.solve(-g);
  const double slope = g.dot(d);
  if (!(slope < 0)) return result;

  // Backtracking: the largest fraction of the step that keeps every face positive and lowers the energy.
  std::vector<Vec3> trial = T.b;
  for (double alpha = 1.0; alpha > 1e-10; alpha *= 0.5) {
    for (int i = 0; i < n; ++i) {
      if (!dofs_[i]) continue;
      Eigen::Vector2d di(d[dof_[i]], dofs_[i] > 1 ? d[dof_[i] + 1] : 0.0);
      trial[i] = retract(T.sphere, !T.sphere && T.rim[i], T.b[i], U[i], alpha * di);
    }
    if (!all_positive(T, trial)) {
      continue;
    }
    const double e = energy_with(T, trial, pulls, fixed);
    if (e <= result.energy_before + 1e-4 * alpha * slope) {
      T.b.swap(trial);
      result.energy_after = e;
      result.step = alpha;
      return result;
    }
  }
  return result;
}

}  // namespace meshmorph::correspond
