#include "detail/box_grid.h"

#include <utility>

namespace meshmorph::detail {

BoxGrid::BoxGrid(const Box& region, double cell, const std::vector<Box>& boxes, std::size_t max_entries)
    : lo_(region.lo), cell_(std::max(cell, 1e-12)) {
  const Eigen::Vector3d extent = (region.hi - region.lo).cwiseMax(0.0);
  auto span = [&](const Box& box) {
    const Cell a = cell_of(box.lo), b = cell_of(box.hi);
    return static_cast<std::size_t>(b[0] - a[0] + 1) * static_cast<std::size_t>(b[1] - a[1] + 1) *
           static_cast<std::size_t>(b[2] - a[2] + 1);
  };
  std::size_t entries = 0;
  for (;;) {
    for (int k = 0; k < 3; ++k)
      size_[k] = static_cast<int>(std::min(std::ceil(extent[k] / cell_) + 1, 1e6));
    entries = 0;
    for (const Box& box : boxes) {
      entries += span(box);
      if (entries > max_entries) break;
    }
    if (entries <= max_entries || largest_side() <= 1) break;
    cell_ *= 2;
  }
  std::vector<std::pair<long long, int>> listed;  // (cell key, item)
  listed.reserve(entries);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Cell a = cell_of(boxes[i].lo), b = cell_of(boxes[i].hi);
    for (int x = a[0]; x <= b[0]; ++x)
      for (int y = a[1]; y <= b[1]; ++y)
        for (int z = a[2]; z <= b[2]; ++z) listed.emplace_back(key(x, y, z), static_cast<int>(i));
  }
  std::sort(listed.begin(), listed.end());
  items_.reserve(listed.size());
  for (std::size_t i = 0; i < listed.size(); ++i) {
    if (i == 0 || listed[i].first != listed[i - 1].first) {
      keys_.push_back(listed[i].first);
      first_.push_back(static_cast<int>(i));
    }
    items_.push_back(listed[i].second);
  }
  first_.push_back(static_cast<int>(items_.size()));
}

}  // namespace meshmorph::detail
