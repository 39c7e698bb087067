#include "meshmorph/metamesh/surface_distance.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <vector>

#include "detail/cancel_check.h"
#include "detail/closest_point.h"
#include "detail/parallel_for.h"

namespace meshmorph {
namespace {

using Vec3 = Eigen::Vector3d;

// Faces binned by their bounding boxes in a uniform grid over the mesh's bounds.
class TriangleGrid {
 public:
  TriangleGrid(const VerticesRef& V, const FacesRef& F) : V_(V), F_(F) {
    lo_ = V.colwise().minCoeff().transpose();
    const Vec3 hi = V.colwise().maxCoeff().transpose();
    double mean_edge = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f) mean_edge += (V.row(F(f, 1)) - V.row(F(f, 0))).norm();
    mean_edge /= std::max<Eigen::Index>(F.rows(), 1);
    cell_ = std::max({2.0 * mean_edge, (hi - lo_).maxCoeff() / 200.0, 1e-12});
    // A mesh of a few long faces among many small ones (a crumpled metamesh) would list each long face
    // in millions of cells: the cells are made larger until the lists hold at most kMaxEntries.
    const std::size_t kMaxEntries = 16 * static_cast<std::size_t>(F.rows()) + (1u << 20);
    std::vector<std::array<Vec3, 2>> box(static_cast<std::size_t>(F.rows()));
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      Vec3 a = V.row(F(f, 0)), b = a;
      for (int k = 1; k < 3; ++k) {
        a = a.cwiseMin(Vec3(V.row(F(f, k))));
        b = b.cwiseMax(Vec3(V.row(F(f, k))));
      }
      box[static_cast<std::size_t>(f)] = {a, b};
    }
    for (;;) {
      for (int k = 0; k < 3; ++k) size_[k] = std::max(1, static_cast<int>(std::ceil((hi[k] - lo_[k]) / cell_)) + 1);
      std::size_t entries = 0;
      for (const auto& [a, b] : box) {
        const auto ca = cell_of(a), cb = cell_of(b);
        entries += static_cast<std::size_t>(cb[0] - ca[0] + 1) * (cb[1] - ca[1] + 1) * (cb[2] - ca[2] + 1);
        if (entries > kMaxEntries) break;
      }
      if (entries <= kMaxEntries || std::max({size_[0], size_[1], size_[2]}) <= 1) break;
      cell_ *= 2;
    }
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const auto& [a, b] = box[static_cast<std::size_t>(f)];
      const auto ca = cell_of(a), cb = cell_of(b);
      for (int x = ca[0]; x <= cb[0]; ++x)
        for (int y = ca[1]; y <= cb[1]; ++y)
          for (int z = ca[2]; z <= cb[2]; ++z) cells_[key(x, y, z)].push_back(static_cast<int>(f));
    }
  }

  // Rings of cells around p until one holds a face; a closer face then overlaps the box of that
  // distance around p, whose cells the rings have not all covered. Ties go to the lowest face index,
  // so the face found does not depend on the order of a cell's list.
  ClosestPoint closest(const Vec3& p) const {
    const auto c = cell_of(p);
    double best = std::numeric_limits<double>::infinity();
    ClosestPoint found;
    auto visit = [&](int x, int y, int z) {
      const auto it = cells_.find(key(x, y, z));
      if (it == cells_.end()) return;
      for (const int f : it->second) {
        const Vec3 q = detail::closest_on_triangle(p, V_.row(F_(f, 0)), V_.row(F_(f, 1)), V_.row(F_(f, 2)));
        const double d = (q - p).squaredNorm();
        if (d < best || (d == best && f < found.face)) {
          best = d;
          found.point = q;
          found.face = f;
        }
      }
    };
    auto ring = [&](int x, int y, int z) { return std::max({std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2])}); };
    const int largest = std::max({size_[0], size_[1], size_[2]});
    for (int r = 0; r <= largest; ++r) {
      for (int x = c[0] - r; x <= c[0] + r; ++x)
        for (int y = c[1] - r; y <= c[1] + r; ++y)
          for (int z = c[2] - r; z <= c[2] + r; ++z)
            if (ring(x, y, z) == r) visit(x, y, z);
      if (best == std::numeric_limits<double>::infinity()) continue;
      const double radius = std::sqrt(best);
      const auto a = cell_of(Vec3(p.array() - radius)), b = cell_of(Vec3(p.array() + radius));
      for (int x = a[0]; x <= b[0]; ++x)
        for (int y = a[1]; y <= b[1]; ++y)
          for (int z = a[2]; z <= b[2]; ++z)
            if (ring(x, y, z) > r) visit(x, y, z);
      break;
    }
    found.distance = std::sqrt(best);
    return found;
  }

  bool within(const Vec3& p, double radius) const {
    const auto a = cell_of(Vec3(p.array() - radius)), b = cell_of(Vec3(p.array() + radius));
    const double squared = radius * radius;
    for (int x = a[0]; x <= b[0]; ++x)
      for (int y = a[1]; y <= b[1]; ++y)
        for (int z = a[2]; z <= b[2]; ++z) {
          const auto it = cells_.find(key(x, y, z));
          if (it == cells_.end()) continue;
          for (const int f : it->second)
            if ((detail::closest_on_triangle(p, V_.row(F_(f, 0)), V_.row(F_(f, 1)), V_.row(F_(f, 2))) - p)
                    .squaredNorm() <= squared)
              return true;
        }
    return false;
  }

 private:
  std::array<int, 3> cell_of(const Vec3& p) const {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k) c[k] = std::clamp(static_cast<int>((p[k] - lo_[k]) / cell_), 0, size_[k] - 1);
    return c;
  }
  long long key(int x, int y, int z) const {
    return (static_cast<long long>(x) * (size_[1] + 2) + y) * (size_[2] + 2) + z;
  }

  VerticesRef V_;  // views, not references to views: the caller's Ref may be a temporary
  FacesRef F_;
  Vec3 lo_;
  double cell_ = 1;
  std::array<int, 3> size_{};
  std::unordered_map<long long, std::vector<int>> cells_;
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
