#pragma once

#include <string>

#include "meshmorph/types.h"

namespace meshmorph {

// Writes a triangle mesh; the format follows the extension (off, obj, ply, stl, any case). Vertex
// order and faces are kept as given. OFF, OBJ and PLY (ASCII) keep full double precision; STL
// (ASCII) stores single precision, as the format does. The file is written to a temporary name
// beside it and renamed when complete (write_file), so a failure leaves no half-written mesh.
// @throws IoError when the format is unknown or the file cannot be written.
void write_mesh(const std::string& path, const VerticesRef& V, const FacesRef& F);

}  // namespace meshmorph
