#pragma once
// meshmorph's own PLY reader (ASCII, binary_little_endian, binary_big_endian). OpenMesh's crashed,
// hung or exhausted memory on damaged files; this one checks every count against the bytes that
// are left before it allocates, so memory stays a small multiple of the file's size and time linear.

#include <string_view>

#include "io/polygon_soup.h"

namespace meshmorph::detail {

// Reads the vertex element's x, y, z (any numeric type) and the face element's vertex_indices or
// vertex_index list (any integer types); every other element and property is skipped.
// @throws IoError with one sentence (without the file name) saying what is wrong
PolygonSoup read_ply(std::string_view bytes);

}  // namespace meshmorph::detail
