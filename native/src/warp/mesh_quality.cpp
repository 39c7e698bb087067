#include "meshmorph/warp/mesh_quality.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace meshmorph {

MeshQuality size_shape_quality(const VerticesRef& reference, const VerticesRef& deformed, const FacesRef& F) {
  MeshQuality q;
  if (F.rows() == 0) return q;
  double total = 0;
  q.min = 1.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = deformed.row(F(f, 0)), b = deformed.row(F(f, 1)), c = deformed.row(F(f, 2));
    const Eigen::Vector3d e1 = b - a, e2 = c - a;
    const double alpha = e1.cross(e2).norm();  // twice the area (V.24, V.27)
    const Eigen::Vector3d r1 = reference.row(F(f, 1)) - reference.row(F(f, 0));
    const Eigen::Vector3d r2 = reference.row(F(f, 2)) - reference.row(F(f, 0));
    const double w = r1.cross(r2).norm();
    const double tau = w > 0 ? alpha / w : 0.0;
    const double f_size = tau > 0 ? std::min(tau, 1.0 / tau) : 0.0;  // V.28
    const double l11 = e1.squaredNorm(), l22 = e2.squaredNorm(), l12 = e1.dot(e2);
    const double denominator = l11 + l22 - l12;
    const double f_shape = denominator > 0 ? std::sqrt(3.0) * alpha / denominator : 0.0;  // V.29
    const double fss = f_size * f_shape;  // V.31
    q.min = std::min(q.min, fss);
    total += fss;
  }
  q.mean = total / static_cast<double>(F.rows());
  return q;
}

}  // namespace meshmorph
