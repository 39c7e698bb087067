#include "io/mesh_format.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "meshmorph/error.h"

namespace meshmorph::detail {

std::string mesh_format(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  MESHMORPH_REQUIRE(ext.size() > 1, IoError, "the file name has no extension (meshmorph uses .off, .obj, .ply and .stl)");
  ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  MESHMORPH_REQUIRE(ext == "off" || ext == "obj" || ext == "ply" || ext == "stl", IoError, "unknown mesh format '.",
                    ext, "' (meshmorph uses .off, .obj, .ply and .stl)");
  return ext;
}

}  // namespace meshmorph::detail
