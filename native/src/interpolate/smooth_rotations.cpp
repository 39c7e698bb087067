#include "smooth_rotations.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCore>

#include <algorithm>
#include <vector>

#include "spd_solver.h"

namespace meshmorph::detail {
namespace {

Eigen::Matrix3d rotation(const Eigen::Vector3d& log) {
  const double angle = log.norm();
  return angle > 0 ? Eigen::AngleAxisd(angle, log / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

// The length of the edge faces f and g share (0 when they share none).
double shared_edge_length(const FacesRef& F, const VerticesRef& V, Eigen::Index f, Eigen::Index g) {
  int shared[2], count = 0;
  for (int k = 0; k < 3 && count < 2; ++k)
    for (int j = 0; j < 3; ++j)
      if (F(f, k) == F(g, j)) {
        shared[count++] = F(f, k);
        break;
      }
  return count == 2 ? (V.row(shared[0]) - V.row(shared[1])).norm() : 0.0;
}

}  // namespace

void smooth_rotations(const FacesRef& F, const VerticesRef& source, double length, PoissonSolver solver,
                      FaceRotations& rotations) {
  const Eigen::Index nf = F.rows();
  if (!(length > 0) || nf == 0) return;
  std::vector<Eigen::Vector3d> centroid(nf);
  std::vector<double> area(nf);
  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::RowVector3d a = source.row(F(f, 0)), b = source.row(F(f, 1)), c = source.row(F(f, 2));
    centroid[f] = ((a + b + c) / 3.0).transpose();
    area[f] = 0.5 * (b - a).cross(c - a).norm();
  }
  const double tau = length * length;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(nf * 7);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nf, 3);
  for (Eigen::Index f = 0; f < nf; ++f) {
    if (rotations.skipped[f]) {
      entries.emplace_back(f, f, 1.0);  // its own row, coupled to nothing: it stays as it is
      continue;
    }
    entries.emplace_back(f, f, area[f]);
    rhs.row(f) = area[f] * rotations.log_rotation[f].transpose();
    for (int g : rotations.neighbours[f]) {
      const double edge = shared_edge_length(F, source, f, g);
      // A sliver pair's centroids can nearly meet; the ratio is capped where no well-shaped pair reaches.
      const double distance = std::max((centroid[f] - centroid[g]).norm(), 0.1 * edge);
      const double w = distance > 0 ? tau * edge / distance : 0.0;
      entries.emplace_back(f, f, w);
      entries.emplace_back(f, g, -w);
    }
  }
  Eigen::SparseMatrix<double> A(nf, nf);
  A.setFromTriplets(entries.begin(), entries.end());
  entries = {};
  const Eigen::MatrixXd smoothed = SpdSolver(A, solver).solve(rhs);
  for (Eigen::Index f = 0; f < nf; ++f) {
    if (rotations.skipped[f]) continue;
    const Eigen::Vector3d w = smoothed.row(f).transpose();
    const Eigen::Matrix3d gradient = rotation(rotations.log_rotation[f]) * rotations.stretch[f];
    rotations.stretch[f] = rotation(w).transpose() * gradient;
    rotations.log_rotation[f] = w;
  }
}

}  // namespace meshmorph::detail
