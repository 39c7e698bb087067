#pragma once
// What every reader gives before triangulation: the vertices in file order and each polygon as the
// indices the file wrote (out-of-range ones too, so that validation can report them).

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace meshmorph::detail {

struct PolygonSoup {
  std::vector<Eigen::Vector3d> points;
  std::vector<int> corners;       // all polygons' corners, one after another
  std::vector<std::size_t> ends;  // polygon i is corners[ends[i - 1] .. ends[i])

  void end_polygon() { ends.push_back(corners.size()); }
};

// At most 40 characters of `text` for an error message, control bytes as '?', so that a message
// quoting a file stays one short line.
std::string quoted(std::string_view text);

}  // namespace meshmorph::detail
