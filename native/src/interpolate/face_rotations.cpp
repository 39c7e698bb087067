#include "face_rotations.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <deque>
#include <utility>

#include "detail/edge_key.h"

namespace meshmorph::detail {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// Columns: the edges from corner 0 to corners 1 and 2, and the unit normal (or `fallback_normal` when
// the triangle has no area), so that the gradient also carries the normal and the 3x3 is invertible.
Eigen::Matrix3d frame(const VerticesRef& V, const Eigen::Vector3i& f, const Eigen::Vector3d& fallback_normal) {
  const Eigen::Vector3d e1 = (V.row(f[1]) - V.row(f[0])).transpose();
  const Eigen::Vector3d e2 = (V.row(f[2]) - V.row(f[0])).transpose();
  const Eigen::Vector3d n = e1.cross(e2);
  const double scale = std::max(e1.squaredNorm(), e2.squaredNorm());
  Eigen::Matrix3d P;
  P << e1, e2, (n.norm() > 1e-12 * scale && scale > 0) ? Eigen::Vector3d(n.normalized()) : fallback_normal;
  return P;
}

}  // namespace

Eigen::Vector3d nearest_branch(const Eigen::Vector3d& log, const Eigen::Vector3d& reference) {
  const double angle = log.norm();
  if (angle < 1e-9) {
    // No axis of its own: the identity is also a whole number of turns about the reference's axis.
    const double turns = std::round(reference.norm() / kTwoPi);
    return turns == 0 ? log : Eigen::Vector3d(log + turns * kTwoPi * reference.normalized());
  }
  const Eigen::Vector3d axis = log / angle;
  // Along the axis the candidates are (angle + 2 pi k) * axis; the nearest k rounds the projection.
  const double k = std::round((axis.dot(reference) - angle) / kTwoPi);
  return (angle + k * kTwoPi) * axis;
}

std::vector<std::vector<int>> face_neighbours(const FacesRef& F, const std::vector<char>& skipped) {
  // From the sorted (edge, face) list; a non-manifold edge links all of its faces.
  const Eigen::Index nf = F.rows();
  std::vector<std::pair<long long, int>> edge_faces;
  edge_faces.reserve(3 * nf);
  for (Eigen::Index f = 0; f < nf; ++f) {
    if (skipped[f]) continue;
    for (int k = 0; k < 3; ++k) edge_faces.emplace_back(edge_key(F(f, k), F(f, (k + 1) % 3)), static_cast<int>(f));
  }
  std::sort(edge_faces.begin(), edge_faces.end());
  std::vector<std::vector<int>> neighbours(nf);
  for (std::size_t i = 0; i < edge_faces.size();) {
    std::size_t j = i;
    while (j < edge_faces.size() && edge_faces[j].first == edge_faces[i].first) ++j;
    for (std::size_t a = i; a < j; ++a)
      for (std::size_t b = a + 1; b < j; ++b) {
        neighbours[edge_faces[a].second].push_back(edge_faces[b].second);
        neighbours[edge_faces[b].second].push_back(edge_faces[a].second);
      }
    i = j;
  }
  return neighbours;
}

FaceRotations face_rotations(const FacesRef& F, const VerticesRef& source, const VerticesRef& target, double min_area,
                             const Eigen::Vector3d& hint) {
  const Eigen::Index nf = F.rows();
  FaceRotations out;
  out.stretch.assign(nf, Eigen::Matrix3d::Identity());
  out.log_rotation.assign(nf, Eigen::Vector3d::Zero());
  out.skipped.assign(nf, 0);
  std::vector<double> angle(nf, 0.0);

  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::Vector3i face = F.row(f).transpose();
    const Eigen::Vector3d n0 =
        (source.row(face[1]) - source.row(face[0])).cross(source.row(face[2]) - source.row(face[0])).transpose();
    if (!(0.5 * n0.norm() >= min_area) || n0.norm() == 0) {
      out.skipped[f] = 1;
      ++out.skipped_count;
      continue;
    }
    const Eigen::Matrix3d P0 = frame(source, face, n0.normalized());
    const Eigen::Matrix3d P1 = frame(target, face, n0.normalized());
    const Eigen::Matrix3d A = P1 * P0.inverse();
    // Polar decomposition from the SVD A = U Sigma V^T: R = U D V^T, S = V D Sigma V^T, with D flipping
    // the weakest direction when A reverses orientation (a target face turned over), so R stays a rotation.
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Vector3d d(1, 1, (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1);
    const Eigen::Matrix3d R = svd.matrixU() * d.asDiagonal() * svd.matrixV().transpose();
    Eigen::Matrix3d S = svd.matrixV() * (d.cwiseProduct(svd.singularValues())).asDiagonal() * svd.matrixV().transpose();
    out.stretch[f] = 0.5 * (S + S.transpose());
    const Eigen::AngleAxisd aa(R);
    out.log_rotation[f] = aa.angle() * aa.axis();
    angle[f] = aa.angle();
  }

  out.neighbours = face_neighbours(F, out.skipped);
  const std::vector<std::vector<int>>& neighbours = out.neighbours;

  // Each piece starts from its least rotated face (its principal log is the least ambiguous), which
  // takes the branch nearest the hint; breadth first, every other face takes the branch nearest to its
  // neighbours placed before it, so the angle grows continuously past pi along a turning limb.
  std::vector<char> found(nf, 0), oriented(nf, 0);
  std::vector<int> piece_faces;
  std::deque<int> queue;
  for (Eigen::Index start = 0; start < nf; ++start) {
    if (out.skipped[start] || found[start]) continue;
    piece_faces.assign(1, static_cast<int>(start));
    found[start] = 1;
    for (std::size_t i = 0; i < piece_faces.size(); ++i)
      for (int g : neighbours[piece_faces[i]])
        if (!found[g]) {
          found[g] = 1;
          piece_faces.push_back(g);
        }
    int seed = piece_faces.front();
    for (int f : piece_faces)
      if (angle[f] < angle[seed]) seed = f;
    out.log_rotation[seed] = nearest_branch(out.log_rotation[seed], hint);
    oriented[seed] = 1;
    queue.assign(1, seed);
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop_front();
      for (int g : neighbours[f]) {
        if (oriented[g]) continue;
        // The reference is the mean of all of g's neighbours placed so far, not f's alone, so that one
        // odd face (a sliver turned over) does not pass a wrong branch on to everything behind it.
        Eigen::Vector3d reference = Eigen::Vector3d::Zero();
        int placed = 0;
        for (int h : neighbours[g])
          if (oriented[h]) {
            reference += out.log_rotation[h];
            ++placed;
          }
        out.log_rotation[g] = nearest_branch(out.log_rotation[g], reference / placed);
        oriented[g] = 1;
        queue.push_back(g);
      }
    }
  }
  return out;
}

}  // namespace meshmorph::detail
