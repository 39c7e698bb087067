#include "detail/orientation.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace meshmorph::detail {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
}

bool positive_on_sphere(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // CGAL's orientation(p, q, r, s) is POSITIVE when s lies on the positive side of the plane (p, q, r),
  // i.e. det(q - p, r - p, s - p) > 0; with p the origin and s = c that is det(a, b, c) > 0.
  const Kernel::Point_3 o(0, 0, 0), p(a.x(), a.y(), a.z()), q(b.x(), b.y(), b.z()), r(c.x(), c.y(), c.z());
  return CGAL::orientation(o, p, q, r) == CGAL::POSITIVE;
}

bool positive_in_plane(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Kernel::Point_2 p(a.x(), a.y()), q(b.x(), b.y()), r(c.x(), c.y());
  return CGAL::orientation(p, q, r) == CGAL::LEFT_TURN;
}

}  // namespace meshmorph::detail
