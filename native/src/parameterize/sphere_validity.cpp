#include "meshmorph/parameterize/sphere_validity.h"

#include <Eigen/Geometry>

#include <cmath>

#include "parameterize/spherical_triangle.h"

namespace meshmorph {

bool SphereValidity::valid() const {
  return flipped_faces == 0 && degenerate_faces == 0 && std::abs(total_signed_area - 4 * M_PI) < 1e-6;
}

SphereValidity check_sphere_embedding(const VerticesRef& S, const FacesRef& F) {
  SphereValidity out;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = S.row(F(f, 0)), b = S.row(F(f, 1)), c = S.row(F(f, 2));
    switch (detail::classify_spherical_triangle(a, b, c)) {
      case detail::TriangleSign::kPositive:
        break;
      case detail::TriangleSign::kNegative:
        ++out.flipped_faces;
        break;
      case detail::TriangleSign::kDegenerate:
        ++out.degenerate_faces;
        break;
    }
    out.total_signed_area += detail::signed_spherical_area(a, b, c);
  }
  return out;
}

}  // namespace meshmorph
