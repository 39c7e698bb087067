#include "io/read_stl.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <cstring>
#include <vector>

#include "io/tokens.h"
#include "meshmorph/error.h"

namespace meshmorph::detail {
namespace {

constexpr std::size_t kHeaderBytes = 84;  // 80 bytes of text and the triangle count
constexpr std::size_t kTriangleBytes = 50;

// Corners at one position (bit for bit, -0 as 0) become one vertex, numbered in order of first
// appearance. By sorting, not hashing: the file chooses the bits, and a hash it can make collide
// would turn the merge quadratic; a sort stays O(n log n) whatever the file.
class VertexMerger {
 public:
  explicit VertexMerger(PolygonSoup& soup) : soup_(soup) {}

  void add(const Eigen::Vector3d& p) {
    Key key;
    for (int k = 0; k < 3; ++k) {
      const double c = p[k] == 0 ? 0.0 : p[k];  // -0 and 0 are one position
      std::memcpy(&key[k], &c, sizeof c);       // bits, so that nan is a key like any other
    }
    keys_.push_back(key);
    soup_.corners.push_back(0);  // numbered by finish()
  }

  void finish() {
    const std::size_t n = keys_.size();
    MESHMORPH_REQUIRE(n <= static_cast<std::size_t>(INT_MAX), IoError, "holds ", n,
                      " triangle corners, more than meshmorph's limit of ", INT_MAX);
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
    std::sort(order.begin(), order.end(),
              [&](std::uint32_t a, std::uint32_t b) { return keys_[a] != keys_[b] ? keys_[a] < keys_[b] : a < b; });
    std::vector<std::uint32_t> first(n);  // each corner's first corner at the same position
    for (std::size_t k = 0; k < n; ++k)
      first[order[k]] = k > 0 && keys_[order[k]] == keys_[order[k - 1]] ? first[order[k - 1]] : order[k];
    const std::size_t base = soup_.corners.size() - n;
    for (std::size_t i = 0; i < n; ++i) {
      if (first[i] == i) {
        Eigen::Vector3d p;
        for (int k = 0; k < 3; ++k) std::memcpy(&p[k], &keys_[i][k], sizeof p[k]);
        soup_.corners[base + i] = static_cast<int>(soup_.points.size());
        soup_.points.push_back(p);
      } else {
        soup_.corners[base + i] = soup_.corners[base + first[i]];
      }
    }
  }

 private:
  using Key = std::array<std::uint64_t, 3>;
  PolygonSoup& soup_;
  std::vector<Key> keys_;
};

std::uint32_t triangle_count(std::string_view bytes) {
  std::uint32_t n = 0;
  for (int k = 3; k >= 0; --k) n = n << 8 | static_cast<unsigned char>(bytes[80 + k]);  // little endian
  return n;
}

bool looks_binary(std::string_view bytes) {
  for (const char c : bytes.substr(0, 512))
    if (c == '\0') return true;
  return false;
}

// A wrong word that is the file's last was cut there: that is a truncation, not a malformed file.
[[noreturn]] void wrong_word(const Tokens& tokens, std::string_view word, std::size_t facet,
                             const std::string& expected) {
  if (word.empty() || tokens.remaining() == 0)
    throw IoError(concat("is truncated: the file ends inside facet ", facet));
  throw IoError(concat("is malformed: facet ", facet, " has ", quoted(word), " where ", expected, " belongs"));
}

void expect(Tokens& tokens, std::string_view keyword, std::size_t facet) {
  const std::string_view word = tokens.next();
  if (word.empty()) throw IoError(concat("is truncated: the file ends inside facet ", facet));
  if (!same_word(word, keyword)) wrong_word(tokens, word, facet, concat("'", keyword, "'"));
}

}  // namespace

PolygonSoup read_stl_ascii(std::string_view bytes) {
  PolygonSoup soup;
  VertexMerger merger(soup);
  Tokens tokens(bytes);
  MESHMORPH_REQUIRE(same_word(tokens.next(), "solid"), IoError,
                    "does not start with 'solid' (is it an ASCII STL file?)");
  tokens.skip_line();  // the solid's name
  std::size_t facet = 0;
  for (;;) {
    const std::string_view word = tokens.next();
    MESHMORPH_REQUIRE(!word.empty(), IoError, "is truncated: it ends after ", facet, " facets without 'endsolid'");
    if (same_word(word, "endsolid")) {
      tokens.skip_line();
      const std::string_view after = tokens.next();
      if (after.empty()) break;
      MESHMORPH_REQUIRE(same_word(after, "solid"), IoError, "is malformed: ", quoted(after), " follows 'endsolid'");
      tokens.skip_line();
      continue;
    }
    if (!same_word(word, "facet")) wrong_word(tokens, word, facet, "'facet' or 'endsolid'");
    expect(tokens, "normal", facet);
    for (int k = 0; k < 3; ++k) tokens.next();  // the normal follows from the corners
    expect(tokens, "outer", facet);
    expect(tokens, "loop", facet);
    for (;;) {
      const std::string_view corner = tokens.next();
      if (same_word(corner, "endloop")) break;
      if (!same_word(corner, "vertex")) wrong_word(tokens, corner, facet, "'vertex' or 'endloop'");
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k) {
        const std::string_view number = tokens.next();
        if (!parse_double(number, p[k])) wrong_word(tokens, number, facet, "a vertex coordinate");
      }
      merger.add(p);
    }
    expect(tokens, "endfacet", facet);
    soup.end_polygon();
    ++facet;
  }
  merger.finish();
  return soup;
}

PolygonSoup read_stl_binary(std::string_view bytes) {
  MESHMORPH_REQUIRE(bytes.size() >= kHeaderBytes, IoError, "is too short for a binary STL file (", bytes.size(),
                    " bytes, less than the 84-byte header)");
  const std::uint64_t n = triangle_count(bytes);
  const std::uint64_t expected = kHeaderBytes + kTriangleBytes * n;
  MESHMORPH_REQUIRE(expected == bytes.size(), IoError, "is not a valid binary STL file: its header declares ", n,
                    " triangles, which take ", expected, " bytes, but the file has ", bytes.size(), " bytes");
  PolygonSoup soup;
  VertexMerger merger(soup);
  soup.corners.reserve(static_cast<std::size_t>(3 * n));
  for (std::uint64_t t = 0; t < n; ++t) {
    const char* record = bytes.data() + kHeaderBytes + kTriangleBytes * t;
    for (int c = 0; c < 3; ++c) {
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k) {
        std::uint32_t bits = 0;
        for (int b = 3; b >= 0; --b) bits = bits << 8 | static_cast<unsigned char>(record[12 + 12 * c + 4 * k + b]);
        float f;
        std::memcpy(&f, &bits, sizeof f);
        p[k] = f;
      }
      merger.add(p);
    }
    soup.end_polygon();
  }
  merger.finish();
  return soup;
}

PolygonSoup read_stl(std::string_view bytes) {
  if (bytes.size() >= kHeaderBytes &&
      kHeaderBytes + kTriangleBytes * std::uint64_t{triangle_count(bytes)} == bytes.size())
    return read_stl_binary(bytes);
  Tokens first(bytes);
  if (same_word(first.next(), "solid")) {
    // Many binary STL headers start with "solid" too; a damaged one is best described as binary.
    if (bytes.size() >= kHeaderBytes && looks_binary(bytes)) return read_stl_binary(bytes);
    return read_stl_ascii(bytes);
  }
  MESHMORPH_REQUIRE(bytes.size() >= kHeaderBytes, IoError,
                    "is not an STL file: it does not start with 'solid' (ASCII) and is shorter than a binary STL's "
                    "84-byte header");
  return read_stl_binary(bytes);
}

}  // namespace meshmorph::detail
