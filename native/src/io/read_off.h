#pragma once
// meshmorph's OFF reader: the pass over the file that once only prepared it for OpenMesh's reader
// (which read coordinates in single precision, dropped nan and inf vertices, refused CGAL's comments
// and face colours, read past the end of a truncated file, and took a stray number in the counts
// line for a face's corner count) now reads it whole, line by line, with the same checks.

#include <string>

#include "io/polygon_soup.h"

namespace meshmorph::detail {

// Exact coordinates (strtod; nan and inf kept for validation), faces as written (colours after the
// indices ignored), the header's counts checked against what follows.
// @throws IoError with one sentence (without the file name)
PolygonSoup read_off(const std::string& bytes);

}  // namespace meshmorph::detail
