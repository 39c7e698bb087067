// One fuzz target per reader entry point: the build defines MESHMORPH_FUZZ_FORMAT (off, obj, ply,
// stl) and MESHMORPH_FUZZ_SHAPE, which steers the bytes to one of a reader's two ways in so that
// each target spends its time there (PLY's ASCII or binary body, STL's ASCII or binary records).

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "meshmorph/io/read_mesh.h"

namespace {

enum Shape { kAsIs, kPlyBinary, kStlAscii, kStlBinary };

std::string shaped(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  switch (MESHMORPH_FUZZ_SHAPE) {
    case kPlyBinary: {
      // The first byte picks the byte order; the rest is the header from its element lines on.
      const bool big = size > 0 && (data[0] & 1);
      return std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") + " 1.0\n" +
             bytes.substr(size > 0 ? 1 : 0);
    }
    case kStlAscii:
      return "solid fuzz\n" + bytes;
    case kStlBinary: {
      // Odd first byte: the triangle count is made to fit the size, so the records are read;
      // even: left as fuzzed, for the wrong-count path.
      if (size < 84 || !(data[0] & 1)) return bytes;
      const std::size_t n = (size - 84) / 50;
      bytes.resize(84 + 50 * n);
      for (int k = 0; k < 4; ++k) bytes[80 + k] = static_cast<char>((n >> (8 * k)) & 0xff);
      return bytes;
    }
    default:
      return bytes;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  meshmorph::fuzz::checked(size, [&] {
    const std::string bytes = shaped(data, size);
    const meshmorph::ReadMeshResult result = meshmorph::read_mesh_from_buffer(bytes, MESHMORPH_FUZZ_FORMAT);
    (void)result;
  });
  return 0;
}
