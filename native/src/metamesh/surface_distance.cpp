#include "meshmorph/metamesh/surface_distance.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <limits>
#include <vector>

#include "detail/box_grid.h"
#include "detail/cancel_check.h"
#include "detail/closest_point.h"
#include "detail/parallel_for.h"

namespace meshmorph {
namespace {

using Vec3 = Eigen::Vector3d;

// The faces in a uniform grid over the mesh's bounds (detail/box_grid.h), cells about two edges wide.
class TriangleGrid {
 public:
  TriangleGrid(const VerticesRef& V, const FacesRef& F)
      : V_(V), F_(F), grid_(bounds(V), cell_size(V, F), detail::face_boxes(V, F), 16 * static_cast<std::size_t>(F.rows()) + (1u << 20)) {
    normals_.resize(static_cast<std::size_t>(F.rows()));
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Vec3 a = V.row(F(f, 0)), n = (Vec3(V.row(F(f, 1))) - a).cross(Vec3(V.row(F(f, 2))) - a);
      const double length = n.norm();
      normals_[static_cast<std::size_t>(f)] = length > 0 ? Vec3(n / length) : Vec3::Zero();
    }
  }

  const Vec3& normal(int f) const { return normals_[static_cast<std::size_t>(f)]; }

  // Rings of cells around p until one holds a face; a closer face then overlaps the box of that
  // distance around p, whose cells the rings have not all covered. Ties go to the lowest face index.
  ClosestPoint closest(const Vec3& p) const {
    const detail::BoxGrid::Cell c = grid_.cell_of(p);
    double best = std::numeric_limits<double>::infinity();
    ClosestPoint found;
    auto visit = [&](int f) {
      keep_if_closer(p, f, best, found);
      return true;
    };
    const int largest = grid_.largest_side();
    int r = 0;
    for (; r <= largest && best == std::numeric_limits<double>::infinity(); ++r) visit_ring(c, r, visit);
    if (best < std::numeric_limits<double>::infinity()) {
      // Beyond the rings searched (r - 1 and within), the cells the box of the best distance reaches.
      const double radius = std::sqrt(best);
      const auto a = grid_.cell_of(Vec3(p.array() - radius)), b = grid_.cell_of(Vec3(p.array() + radius));
      int reach = 0;
      for (int k = 0; k < 3; ++k) reach = std::max({reach, c[k] - a[k], b[k] - c[k]});
      for (int ring = r; ring <= reach; ++ring) visit_ring(c, ring, visit, a, b);
    }
    found.distance = std::sqrt(best);
    return found;
  }

  ClosestPoint closest_within(const Vec3& p, double radius, const SurfaceDistanceField::Facing* facing) const {
    ClosestPoint found;
    double best = radius * radius;
    grid_.visit_cells(grid_.cell_of(Vec3(p.array() - radius)), grid_.cell_of(Vec3(p.array() + radius)), [&](int f) {
      if (!facing || (normals_[static_cast<std::size_t>(f)].dot(facing->direction) < 0) == facing->against)
        keep_if_closer(p, f, best, found);
      return true;
    });
    if (found.face >= 0) found.distance = std::sqrt(best);
    return found;
  }

  bool within(const Vec3& p, double radius) const {
    const double squared = radius * radius;
    return !grid_.visit_cells(grid_.cell_of(Vec3(p.array() - radius)), grid_.cell_of(Vec3(p.array() + radius)), [&](int f) {
      return (detail::closest_on_triangle(p, V_.row(F_(f, 0)), V_.row(F_(f, 1)), V_.row(F_(f, 2))) - p).squaredNorm() > squared;
    });
  }

 private:
  static detail::Box bounds(const VerticesRef& V) {
    return {V.colwise().minCoeff().transpose(), V.colwise().maxCoeff().transpose()};
  }
  static double cell_size(const VerticesRef& V, const FacesRef& F) {
    const detail::Box b = bounds(V);
    return std::max({2.0 * detail::mean_first_edge(V, F), (b.hi - b.lo).maxCoeff() / 200.0, 1e-12});
  }

  // Face f becomes `found` where it is closer to p than `best` (a squared distance), or as close with a
  // lower index (so the face found does not depend on the order of a cell's list).
  void keep_if_closer(const Vec3& p, int f, double& best, ClosestPoint& found) const {
    if (beyond_plane(p, f, best)) return;
    const Vec3 q = detail::closest_on_triangle(p, V_.row(F_(f, 0)), V_.row(F_(f, 1)), V_.row(F_(f, 2)));
    const double d = (q - p).squaredNorm();
    if (d < best || (d == best && (found.face < 0 || f < found.face))) {
      best = d;
      found.point = q;
      found.face = f;
    }
  }

  // Whether p lies farther from face f's plane than sqrt(squared), so farther from the face too: one dot
  // product saves most of the closest-point computations (a degenerate face has no plane, and is measured).
  bool beyond_plane(const Vec3& p, int f, double squared) const {
    const double d = normals_[static_cast<std::size_t>(f)].dot(p - Vec3(V_.row(F_(f, 0))));
    return d * d > squared;
  }

  // The cells at Chebyshev distance r from c (within the cells lo..hi, when given).
  template <typename Visit>
  void visit_ring(const detail::BoxGrid::Cell& c, int r, Visit& visit, detail::BoxGrid::Cell lo = {INT_MIN, INT_MIN, INT_MIN},
                  detail::BoxGrid::Cell hi = {INT_MAX, INT_MAX, INT_MAX}) const {
    const int x0 = std::max(c[0] - r, lo[0]), x1 = std::min(c[0] + r, hi[0]);
    const int y0 = std::max(c[1] - r, lo[1]), y1 = std::min(c[1] + r, hi[1]);
    const int z0 = std::max(c[2] - r, lo[2]), z1 = std::min(c[2] + r, hi[2]);
    for (int x = x0; x <= x1; ++x)
      for (int y = y0; y <= y1; ++y) {
        if (std::abs(x - c[0]) == r || std::abs(y - c[1]) == r) {
          grid_.visit_run(x, y, z0, z1, visit);  // a side of the ring: the whole run of z
        } else {
          if (c[2] - r >= z0) grid_.visit_run(x, y, c[2] - r, c[2] - r, visit);  // its top and bottom
          if (r > 0 && c[2] + r <= z1) grid_.visit_run(x, y, c[2] + r, c[2] + r, visit);
        }
      }
  }

  VerticesRef V_;  // views, not references to views: the caller's Ref may be a temporary
  FacesRef F_;
  detail::BoxGrid grid_;
  std::vector<Vec3> normals_;  // unit, per face; zero for a degenerate face
};

MatrixX3d samples_of(const VerticesRef& V, const FacesRef& F) {
  MatrixX3d S(V.rows() + F.rows(), 3);
  S.topRows(V.rows()) = V;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    S.row(V.rows() + f) = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0;
  return S;
}

}  // namespace

struct SurfaceDistanceField::Grid {
  TriangleGrid faces;
};

SurfaceDistanceField::SurfaceDistanceField(const VerticesRef& V, const FacesRef& F)
    : V_(V), F_(F), grid_(std::make_unique<Grid>(Grid{TriangleGrid(V_, F_)})) {}
SurfaceDistanceField::~SurfaceDistanceField() = default;
SurfaceDistanceField::SurfaceDistanceField(SurfaceDistanceField&&) noexcept = default;
SurfaceDistanceField& SurfaceDistanceField::operator=(SurfaceDistanceField&&) noexcept = default;

double SurfaceDistanceField::operator()(const Vec3& p) const { return closest(p).distance; }

ClosestPoint SurfaceDistanceField::closest(const Vec3& p) const {
  return F_.rows() > 0 ? grid_->faces.closest(p) : ClosestPoint{};
}

ClosestPoint SurfaceDistanceField::closest_within(const Vec3& p, double radius, const SurfaceDistanceField::Facing* facing) const {
  return F_.rows() > 0 && radius >= 0 ? grid_->faces.closest_within(p, radius, facing) : ClosestPoint{};
}

const Vec3& SurfaceDistanceField::normal(int face) const { return grid_->faces.normal(face); }

bool SurfaceDistanceField::within(const Vec3& p, double radius) const {
  return F_.rows() > 0 && grid_->faces.within(p, radius);
}

SurfaceDistance distance_to_surface(const VerticesRef& P, const VerticesRef& V, const FacesRef& F,
                                    const std::function<bool()>& keep_going) {
  SurfaceDistance d;
  if (P.rows() == 0 || F.rows() == 0) return d;
  const detail::CancelCheck cancel(keep_going, "measure");
  cancel();
  const SurfaceDistanceField distance(V, F);
  std::vector<double> each(static_cast<std::size_t>(P.rows()));
  detail::parallel_for(each.size(), [&](std::size_t i) {
    if ((i & 255) == 0) cancel();
    each[i] = distance(P.row(static_cast<Eigen::Index>(i)).transpose());
  });
  for (const double e : each) {
    d.max = std::max(d.max, e);
    d.mean += e;
  }
  d.mean /= static_cast<double>(P.rows());
  return d;
}

double hausdorff_percent(const VerticesRef& VA, const FacesRef& FA, const VerticesRef& VB, const FacesRef& FB,
                         const std::function<bool()>& keep_going) {
  const double diagonal = (VB.colwise().maxCoeff() - VB.colwise().minCoeff()).norm();
  const double ab = distance_to_surface(samples_of(VA, FA), VB, FB, keep_going).max;
  const double ba = distance_to_surface(samples_of(VB, FB), VA, FA, keep_going).max;
  return diagonal > 0 ? 100.0 * std::max(ab, ba) / diagonal : 0.0;
}

}  // namespace meshmorph
