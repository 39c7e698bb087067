#include "meshmorph/parameterize/disk_map.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

#include <cmath>
#include <algorithm>

#include "detail/boundary.h"
#include "detail/triangle_angles.h"
#include "meshmorph/error.h"
#include "meshmorph/validate/validate_mesh.h"

namespace meshmorph {

using detail::angle_at;

DiskMap map_to_disk(const VerticesRef& V, const FacesRef& F, DiskWeights weights) {
  const MeshReport report = validate_mesh(V, F);
  require_supported(report);
  MESHMORPH_REQUIRE(report.topology == Topology::kDisk, InvalidMeshError,
                    "a disk map needs a disk-like mesh (one boundary loop); this mesh has ", report.boundary_loops,
                    " boundary loops");
  const std::size_t n = static_cast<std::size_t>(V.rows());
  auto p = [&](int i) -> Eigen::Vector3d { return V.row(i).transpose(); };

  DiskMap map;
  map.uv = MatrixX2d::Zero(static_cast<Eigen::Index>(n), 2);
  map.boundary = detail::boundary_loop(F, V.rows());
  std::vector<char> on_boundary(n, 0);
  for (const int v : map.boundary) on_boundary[v] = 1;

  // Chord-length boundary on the unit circle (IV.41-43).
  double perimeter = 0;
  std::vector<double> arc(map.boundary.size() + 1, 0.0);
  for (std::size_t k = 0; k < map.boundary.size(); ++k) {
    perimeter += (p(map.boundary[(k + 1) % map.boundary.size()]) - p(map.boundary[k])).norm();
    arc[k + 1] = perimeter;
  }
  for (std::size_t k = 0; k < map.boundary.size(); ++k) {
    const double alpha = 2 * M_PI * arc[k] / perimeter;
    map.uv.row(map.boundary[k]) << std::cos(alpha), std::sin(alpha);
  }

  std::vector<int> unknown(n, -1);
  int m = 0;
  for (std::size_t v = 0; v < n; ++v)
    if (!on_boundary[v]) unknown[v] = m++;

  // Each face adds its share of the weights w_ij of the rows of interior vertices i: to the diagonal,
  // to the off-diagonal entry of an interior j, or to the right-hand side for a boundary j (whose
  // position is fixed). setFromTriplets sums the duplicates.
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(12 * static_cast<std::size_t>(F.rows()));
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(m, 2);
  auto add = [&](int i, int j, double w) {
    if (unknown[i] < 0) return;
    entries.emplace_back(unknown[i], unknown[i], w);
    if (unknown[j] >= 0)
      entries.emplace_back(unknown[i], unknown[j], -w);
    else
      rhs.row(unknown[i]) += w * map.uv.row(j);
  };
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = F(f, k), j = F(f, (k + 1) % 3), l = F(f, (k + 2) % 3);
      switch (weights) {
        case DiskWeights::kElrp: {  // an edge at an interior vertex is seen by two faces: half each
          const double w = 0.5 * (p(i) - p(j)).norm();
          add(i, j, w);
          add(j, i, w);
          break;
        }
        case DiskWeights::kTutte:
          add(i, j, 0.5);
          add(j, i, 0.5);
          break;
        case DiskWeights::kHarmonic: {  // the angle at l faces edge ij
          const double cot = 0.5 / std::tan(angle_at(p(l), p(i), p(j)));
          add(i, j, cot);
          add(j, i, cot);
          break;
        }
        case DiskWeights::kMeanValue: {  // tan(half the angle at i) for both edges of i in this face
          const double half_tan = std::tan(0.5 * angle_at(p(i), p(j), p(l)));
          add(i, j, half_tan / (p(i) - p(j)).norm());
          add(i, l, half_tan / (p(i) - p(l)).norm());
          break;
        }
      }
    }
  }
  if (m > 0) {
    Eigen::SparseMatrix<double> A(m, m);
    A.setFromTriplets(entries.begin(), entries.end());
    Eigen::MatrixXd x;
    if (weights == DiskWeights::kMeanValue) {
      Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(A);
      MESHMORPH_REQUIRE(lu.info() == Eigen::Success, Error, "the mean value system could not be factorized");
      x = lu.solve(rhs);
    } else {
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
      MESHMORPH_REQUIRE(ldlt.info() == Eigen::Success, Error, "the disk map system could not be factorized");
      x = ldlt.solve(rhs);
    }
    for (std::size_t v = 0; v < n; ++v)
      if (unknown[v] >= 0) map.uv.row(static_cast<Eigen::Index>(v)) = x.row(unknown[v]);
  }

  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector2d a = map.uv.row(F(f, 0)), b = map.uv.row(F(f, 1)), c = map.uv.row(F(f, 2));
    const Eigen::Vector2d e0 = b - a, e1 = c - a;
    const double twice_area = e0.x() * e1.y() - e0.y() * e1.x();
    const double scale = std::max({e0.squaredNorm(), e1.squaredNorm(), (c - b).squaredNorm()});
    if (std::abs(twice_area) <= 1e-14 * scale)
      ++map.degenerate_faces;
    else if (twice_area < 0)
      ++map.flipped_faces;
  }
  return map;
}

}  // namespace meshmorph
