#pragma once
// The mesh format of a path, from its extension (any case): off, obj, ply or stl.

#include <string>

namespace meshmorph::detail {

// @throws IoError naming the extension (or its absence) when it is none of the four
std::string mesh_format(const std::string& path);

}  // namespace meshmorph::detail
