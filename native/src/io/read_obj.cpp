#include "io/read_obj.h"

#include <climits>
#include <cstdint>

#include "io/tokens.h"
#include "meshmorph/error.h"

namespace meshmorph::detail {

PolygonSoup read_obj(std::string_view bytes) {
  PolygonSoup soup;
  std::size_t pos = 0;
  std::size_t line_number = 0;
  while (pos < bytes.size()) {
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) end = bytes.size();
    Tokens words(bytes.substr(pos, end - pos));
    pos = end + 1;
    ++line_number;
    const std::string_view keyword = words.next();
    if (keyword == "v") {
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k)
        MESHMORPH_REQUIRE(parse_double(words.next(), p[k]), IoError, "is malformed: vertex ", soup.points.size(),
                          " (line ", line_number, ") does not have three numbers");
      soup.points.push_back(p);  // a w or a colour after x y z is ignored
    } else if (keyword == "f") {
      for (std::string_view corner = words.next(); !corner.empty(); corner = words.next()) {
        std::int64_t index = 0;
        MESHMORPH_REQUIRE(parse_int64(corner.substr(0, corner.find('/')), index) && index != 0, IoError,
                          "is malformed: face ", soup.ends.size(), " (line ", line_number, ") has the corner ",
                          quoted(corner));
        // From 1, or negative: relative to the vertices read so far.
        const std::int64_t i = index > 0 ? index - 1 : static_cast<std::int64_t>(soup.points.size()) + index;
        MESHMORPH_REQUIRE(i >= INT_MIN && i <= INT_MAX, IoError, "is malformed: face ", soup.ends.size(), " (line ",
                          line_number, ") refers to vertex ", index, ", beyond meshmorph's limit of ", INT_MAX);
        soup.corners.push_back(static_cast<int>(i));
      }
      soup.end_polygon();
    }
  }
  MESHMORPH_REQUIRE(!soup.points.empty(), IoError, "holds no vertices (no 'v' lines; is it an OBJ file?)");
  return soup;
}

}  // namespace meshmorph::detail
