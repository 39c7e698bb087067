// validate_mesh on arbitrary arrays: the first byte says how many vertices (up to 255) the next
// 24-byte records give (any doubles: nan, inf, denormals), the rest are faces of three int32s (any
// indices: negative, out of range, repeated).

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_support.h"
#include "meshmorph/validate/validate_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t vertices = std::min<std::size_t>(data[0], (size - 1) / 24);
  const std::uint8_t* faces_at = data + 1 + 24 * vertices;
  const std::size_t faces = (size - 1 - 24 * vertices) / 12;
  meshmorph::fuzz::checked(size, [&] {
    meshmorph::MatrixX3d V(static_cast<Eigen::Index>(vertices), 3);
    meshmorph::MatrixX3i F(static_cast<Eigen::Index>(faces), 3);
    if (vertices) std::memcpy(V.data(), data + 1, 24 * vertices);  // row-major: x y z per vertex
    if (faces) std::memcpy(F.data(), faces_at, 12 * faces);
    const meshmorph::MeshReport report = meshmorph::validate_mesh(V, F);
    (void)report;
  });
  return 0;
}
