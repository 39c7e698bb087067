#pragma once
// meshmorph's own OBJ reader: only `v` and `f` lines matter; everything else (normals, texture
// coordinates, groups, and `mtllib` material libraries above all) is ignored, so reading a mesh
// never opens another file (OpenMesh's reader followed mtllib to any path, /dev/urandom included).

#include <string_view>

#include "io/polygon_soup.h"

namespace meshmorph::detail {

// Coordinates keep full double precision (nan and inf as written, for validation to report);
// face corners are the vertex part of `v/vt/vn`, from 1, or negative counting back from the last
// vertex; an index past the vertices is kept for validation to see.
// @throws IoError with one sentence (without the file name)
PolygonSoup read_obj(std::string_view bytes);

}  // namespace meshmorph::detail
