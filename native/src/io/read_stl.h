#pragma once
// meshmorph's own STL reader. STL stores loose triangles: corners at the same position (bit for
// bit, -0 as 0) become one vertex, numbered in order of first appearance.

#include <string_view>

#include "io/polygon_soup.h"

namespace meshmorph::detail {

// Binary when the size is what the triangle count in the header says (84 + 50 per triangle), ASCII
// when the text starts with "solid"; otherwise says which of the two the file fails to be.
// @throws IoError with one sentence (without the file name)
PolygonSoup read_stl(std::string_view bytes);
PolygonSoup read_stl_ascii(std::string_view bytes);
PolygonSoup read_stl_binary(std::string_view bytes);

}  // namespace meshmorph::detail
