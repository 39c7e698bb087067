// The pairs JSON: any bytes give pairs or one InvalidPairsError / IoError line.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_support.h"
#include "meshmorph/io/read_pairs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  meshmorph::fuzz::checked(size, [&] {
    const auto pairs = meshmorph::parse_pairs(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
    (void)pairs;
  });
  return 0;
}
