#pragma once

#include <string>
#include <string_view>

namespace meshmorph {

// Writes `contents` to `path` all or nothing: into a temporary file in the destination folder,
// checked after closing (a full disk shows only there), then renamed over `path`. On any failure
// the temporary file is removed and `path` is left as it was.
// @throws IoError naming `path` and the reason (the system's words)
void write_file(const std::string& path, std::string_view contents);

}  // namespace meshmorph
