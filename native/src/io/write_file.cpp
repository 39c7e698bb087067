#include "meshmorph/io/write_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "meshmorph/error.h"

namespace meshmorph {
namespace {

// A short name, whatever the length of the destination's: a name near the system's limit must fail
// on the destination (where the message names it), not on its temporary file.
std::filesystem::path temporary_beside(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  const std::string name = detail::concat(".meshmorph-", getpid(), "-", counter++, ".tmp");
  return path.parent_path() / name;
}

}  // namespace

void write_file(const std::string& path, std::string_view contents) {
  namespace fs = std::filesystem;
  std::error_code ec;
  MESHMORPH_REQUIRE(!fs::is_directory(path, ec), IoError, path, ": is a folder, cannot write a file there");
  const fs::path temporary = temporary_beside(path);
  std::FILE* out = std::fopen(temporary.c_str(), "wb");
  MESHMORPH_REQUIRE(out != nullptr, IoError, path, ": cannot open the file for writing (", std::strerror(errno), ")");
  const bool written = std::fwrite(contents.data(), 1, contents.size(), out) == contents.size();
  int error = written ? 0 : errno;
  if (std::fclose(out) != 0 && error == 0) error = errno;  // a full disk may only show when the buffer is flushed
  if (!written || error != 0) {
    fs::remove(temporary, ec);
    throw IoError(detail::concat(path, ": cannot write the file (", std::strerror(error ? error : EIO), ")"));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    error = errno;
    fs::remove(temporary, ec);
    throw IoError(detail::concat(path, ": cannot write the file (", std::strerror(error), ")"));
  }
}

}  // namespace meshmorph
