#pragma once
// One uniform grid for every stage that looks up faces near a point: the distance to a surface in 3D
// (metamesh/surface_distance.cpp) and the point location in a map on the sphere or disk
// (metamesh/locate_points.cpp). Items (faces) are listed in each cubic cell their box touches.

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace meshmorph::detail {

struct Box {
  Eigen::Vector3d lo;
  Eigen::Vector3d hi;
};

class BoxGrid {
 public:
  using Cell = std::array<int, 3>;

  // @param[in] region       the space the grid covers; points and boxes beyond it fall in its border cells
  // @param[in] cell         the cells' edge length wanted; doubled while the boxes would be listed more
  //                         than max_entries times (a few long faces among many small ones would
  //                         otherwise fill millions of cells)
  // @param[in] boxes        one box per item; item i is boxes[i]
  BoxGrid(const Box& region, double cell, const std::vector<Box>& boxes, std::size_t max_entries);

  // The cell holding p, clamped into the grid.
  Cell cell_of(const Eigen::Vector3d& p) const {
    Cell c{};
    for (int k = 0; k < 3; ++k) {
      const double t = std::floor((p[k] - lo_[k]) / cell_);
      // Clamped as a double, so a far or non-finite point never overflows the cast.
      c[k] = t >= 0 ? static_cast<int>(std::min(t, static_cast<double>(size_[k] - 1))) : 0;
    }
    return c;
  }
  // The most cells along any axis.
  int largest_side() const { return std::max({size_[0], size_[1], size_[2]}); }

  // Calls visit(item) for the items listed in the cells (x, y, z0..z1) (clamped into the grid), each
  // cell's in ascending order, until visit returns false; returns false then.
  template <typename Visit>
  bool visit_run(int x, int y, int z0, int z1, Visit&& visit) const {
    if (x < 0 || x >= size_[0] || y < 0 || y >= size_[1]) return true;
    z0 = std::max(z0, 0);
    z1 = std::min(z1, size_[2] - 1);
    if (z0 > z1) return true;
    // Cells are numbered z fastest, so a run of z is one range of the sorted keys.
    const long long last = key(x, y, z1);
    auto it = std::lower_bound(keys_.begin(), keys_.end(), key(x, y, z0));
    for (; it != keys_.end() && *it <= last; ++it) {
      const auto cell = static_cast<std::size_t>(it - keys_.begin());
      for (int i = first_[cell]; i < first_[cell + 1]; ++i)
        if (!visit(items_[static_cast<std::size_t>(i)])) return false;
    }
    return true;
  }

  // The same for every cell from a to b (corners included).
  template <typename Visit>
  bool visit_cells(const Cell& a, const Cell& b, Visit&& visit) const {
    for (int x = std::max(a[0], 0); x <= std::min(b[0], size_[0] - 1); ++x)
      for (int y = std::max(a[1], 0); y <= std::min(b[1], size_[1] - 1); ++y)
        if (!visit_run(x, y, a[2], b[2], visit)) return false;
    return true;
  }

 private:
  long long key(int x, int y, int z) const { return (static_cast<long long>(x) * size_[1] + y) * size_[2] + z; }

  Eigen::Vector3d lo_;
  double cell_ = 1;
  Cell size_{1, 1, 1};
  std::vector<long long> keys_;  // the cells that list an item, ascending
  std::vector<int> first_;       // keys_.size() + 1 offsets: cell keys_[j] lists items_[first_[j] .. first_[j + 1])
  std::vector<int> items_;
};

// The faces' boxes: box f bounds the corners of face f.
template <typename Vertices, typename Faces>
std::vector<Box> face_boxes(const Vertices& V, const Faces& F) {
  std::vector<Box> boxes(static_cast<std::size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    Eigen::Vector3d a = V.row(F(f, 0)).transpose(), b = a;
    for (int k = 1; k < 3; ++k) {
      a = a.cwiseMin(Eigen::Vector3d(V.row(F(f, k)).transpose()));
      b = b.cwiseMax(Eigen::Vector3d(V.row(F(f, k)).transpose()));
    }
    boxes[static_cast<std::size_t>(f)] = {a, b};
  }
  return boxes;
}

// The mean edge length over the faces' first edges (the grids' cell size follows it).
template <typename Vertices, typename Faces>
double mean_first_edge(const Vertices& V, const Faces& F) {
  double sum = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) sum += (V.row(F(f, 1)) - V.row(F(f, 0))).norm();
  return sum / static_cast<double>(std::max<Eigen::Index>(F.rows(), 1));
}

}  // namespace meshmorph::detail
