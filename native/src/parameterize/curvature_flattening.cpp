#include "parameterize/curvature_flattening.h"

#include <Eigen/Geometry>

#include <cmath>
#include <queue>
#include <vector>

#include "detail/cancel_check.h"
#include "detail/triangle_angles.h"
#include "meshmorph/parameterize/sphere_validity.h"

namespace meshmorph::detail {
namespace {

using detail::angle_at;

// Vertex-to-face and vertex-to-vertex adjacency in compressed rows.
struct Adjacency {
  std::vector<int> face_start, faces, ring_start, ring;

  Adjacency(const FacesRef& F, std::size_t n) : face_start(n + 1, 0), ring_start(n + 1, 0) {
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) ++face_start[F(f, k) + 1];
    for (std::size_t v = 0; v < n; ++v) face_start[v + 1] += face_start[v];
    faces.resize(face_start[n]);
    std::vector<int> fill(face_start.begin(), face_start.end() - 1);
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) faces[fill[F(f, k)]++] = static_cast<int>(f);
    // In a closed manifold mesh a vertex has as many neighbours as faces.
    ring_start = face_start;
    ring.resize(faces.size());
    for (std::size_t v = 0; v < n; ++v)
      for (int k = face_start[v]; k < face_start[v + 1]; ++k) {
        const int f = faces[k];
        const int corner = F(f, 0) == static_cast<int>(v) ? 0 : (F(f, 1) == static_cast<int>(v) ? 1 : 2);
        ring[k] = F(f, (corner + 1) % 3);  // each neighbour follows v in exactly one face
      }
  }
};

}  // namespace

bool project_if_star_shaped(const VerticesRef& P, const FacesRef& F, MatrixX3d& S) {
  const Eigen::RowVector3d centre = P.colwise().mean();
  MatrixX3d projected = P.rowwise() - centre;
  for (Eigen::Index i = 0; i < projected.rows(); ++i) {
    const double r = projected.row(i).norm();
    if (!(r > 0)) return false;
    projected.row(i) /= r;
  }
  if (!check_sphere_embedding(projected, F).valid()) return false;
  S = std::move(projected);
  return true;
}

FlatteningResult flatten_to_sphere(const VerticesRef& V, const FacesRef& F, const FlatteningOptions& options) {
  const std::size_t n = static_cast<std::size_t>(V.rows());
  const Adjacency adjacency(F, n);
  MatrixX3d P = V;
  auto point = [&](int i) -> Eigen::Vector3d { return P.row(i).transpose(); };

  double total_area = 0, total_edge = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    total_area += 0.5 * (point(F(f, 1)) - point(F(f, 0))).cross(point(F(f, 2)) - point(F(f, 0))).norm();
    total_edge += (point(F(f, 1)) - point(F(f, 0))).norm();
  }
  const double chi_s = total_area / static_cast<double>(F.rows());  // mean triangle area (IV.62)
  const double threshold = options.move_threshold * total_edge / static_cast<double>(F.rows());

  // Each face's angle and area at each of its corners, as the curvature sums them; a move changes only
  // the faces around the vertex moved, so those are measured again and the sums read the rest.
  std::vector<double> angle(3 * static_cast<std::size_t>(F.rows())), area(3 * static_cast<std::size_t>(F.rows()));
  auto measure_face = [&](int f) {
    for (int corner = 0; corner < 3; ++corner) {
      const Eigen::Vector3d v = point(F(f, corner)), a = point(F(f, (corner + 1) % 3)), b = point(F(f, (corner + 2) % 3));
      angle[3 * f + corner] = angle_at(v, a, b);
      area[3 * f + corner] = 0.5 * (a - v).cross(b - v).norm();
    }
  };
  for (Eigen::Index f = 0; f < F.rows(); ++f) measure_face(static_cast<int>(f));
  auto curvature = [&](int v) {  // K_S of IV.62
    double angles = 0, around = 0;
    for (int k = adjacency.face_start[v]; k < adjacency.face_start[v + 1]; ++k) {
      const int f = adjacency.faces[k];
      const int corner = F(f, 0) == v ? 0 : (F(f, 1) == v ? 1 : 2);
      angles += angle[3 * f + corner];
      around += area[3 * f + corner];
    }
    return (2 * M_PI - angles) / (chi_s + around / 3.0);
  };

  // Max-heap on |K_S| with lazy deletion: an entry is current when its stamp matches.
  using Entry = std::pair<double, std::pair<int, unsigned>>;
  std::priority_queue<Entry> heap;
  std::vector<unsigned> stamp(n, 0);
  for (std::size_t v = 0; v < n; ++v) heap.push({std::abs(curvature(static_cast<int>(v))), {static_cast<int>(v), 0u}});

  FlatteningResult result;
  const std::size_t per_round = static_cast<std::size_t>(options.iterations_per_vertex * static_cast<double>(n));
  const CancelCheck cancel(options.keep_going, "flattening");
  for (result.rounds = 1; result.rounds <= options.max_rounds; ++result.rounds) {
    for (std::size_t it = 0; it < per_round && !heap.empty(); ++it) {
      if ((it & 255) == 0) cancel();
      const auto [priority, id] = heap.top();
      heap.pop();
      const auto [v, version] = id;
      if (version != stamp[v]) {
        --it;  // a stale entry is not an iteration
        continue;
      }
      Eigen::Vector3d barycentre = Eigen::Vector3d::Zero();
      const int begin = adjacency.ring_start[v], end = adjacency.ring_start[v + 1];
      for (int k = begin; k < end; ++k) barycentre += point(adjacency.ring[k]);
      barycentre /= static_cast<double>(end - begin);
      // A vertex that would hardly move waits until a neighbour moves and re-queues it.
      if ((barycentre - point(v)).norm() <= threshold) continue;
      P.row(v) = barycentre.transpose();
      ++result.moves;
      for (int k = adjacency.face_start[v]; k < adjacency.face_start[v + 1]; ++k) measure_face(adjacency.faces[k]);
      auto requeue = [&](int u) { heap.push({std::abs(curvature(u)), {u, ++stamp[u]}}); };
      requeue(v);
      for (int k = begin; k < end; ++k) requeue(adjacency.ring[k]);
    }
    // Size normalization against shrinkage, then the visibility test of step 2.
    const Eigen::RowVector3d centre = P.colwise().mean();
    P.rowwise() -= centre;
    P /= P.rowwise().norm().maxCoeff();
    for (Eigen::Index f = 0; f < F.rows(); ++f) measure_face(static_cast<int>(f));  // areas scale with P
    if (project_if_star_shaped(P, F, result.S)) {
      result.star_shaped = true;
      return result;
    }
  }
  result.rounds = options.max_rounds;
  return result;
}

}  // namespace meshmorph::detail
