#pragma once

#include <string>

#include "meshmorph/types.h"

namespace meshmorph {

// Writes a triangle mesh through OpenMesh's writers; the format follows the extension (off, obj, ply,
// stl). Vertex order and faces are kept as given.
// @throws IoError when the format is unknown or the file cannot be written.
void write_mesh(const std::string& path, const VerticesRef& V, const FacesRef& F);

}  // namespace meshmorph
