#include "io/read_ply.h"

#include <climits>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "io/tokens.h"
#include "meshmorph/error.h"

namespace meshmorph::detail {
namespace {

enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };
enum class Format { kAscii, kLittleEndian, kBigEndian };

bool type_named(std::string_view name, Type& type) {
  static const struct {
    const char* name;
    Type type;
  } kNames[] = {
      {"char", Type::kInt8},     {"int8", Type::kInt8},       {"uchar", Type::kUint8},    {"uint8", Type::kUint8},
      {"short", Type::kInt16},   {"int16", Type::kInt16},     {"ushort", Type::kUint16},  {"uint16", Type::kUint16},
      {"int", Type::kInt32},     {"int32", Type::kInt32},     {"uint", Type::kUint32},    {"uint32", Type::kUint32},
      {"float", Type::kFloat32}, {"float32", Type::kFloat32}, {"double", Type::kFloat64}, {"float64", Type::kFloat64}};
  for (const auto& n : kNames)
    if (name == n.name) {
      type = n.type;
      return true;
    }
  return false;
}

std::size_t size_of(Type t) {
  switch (t) {
    case Type::kInt8:
    case Type::kUint8:
      return 1;
    case Type::kInt16:
    case Type::kUint16:
      return 2;
    case Type::kInt32:
    case Type::kUint32:
    case Type::kFloat32:
      return 4;
    case Type::kFloat64:
      return 8;
  }
  return 1;
}

bool is_integer(Type t) { return t != Type::kFloat32 && t != Type::kFloat64; }

struct Property {
  std::string name;
  Type type = Type::kFloat32;  // the value's type, or the type of a list's items
  bool list = false;
  Type count_type = Type::kUint8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Format format = Format::kAscii;
  std::vector<Element> elements;
  std::size_t body = 0;  // offset of the first byte after end_header's line
};

std::vector<std::string_view> words_of(std::string_view line) {
  std::vector<std::string_view> words;
  Tokens tokens(line);
  for (std::string_view w = tokens.next(); !w.empty(); w = tokens.next()) words.push_back(w);
  return words;
}

Header read_header(std::string_view bytes) {
  Header header;
  std::size_t pos = 0;
  bool first = true;
  bool have_format = false;
  while (pos < bytes.size()) {
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) end = bytes.size();
    const std::string_view line = bytes.substr(pos, end - pos);  // a '\r' of CRLF is whitespace to words_of
    // A header always ends with a line break after end_header: a last line without one was cut.
    MESHMORPH_REQUIRE(end < bytes.size(), IoError,
                      first ? "does not start with a PLY header ('ply' line)"
                            : "has a PLY header without an end_header line (is it truncated?)");
    pos = end + 1;
    const std::vector<std::string_view> w = words_of(line);
    if (first) {
      MESHMORPH_REQUIRE(w.size() == 1 && w[0] == "ply", IoError, "does not start with a PLY header ('ply' line)");
      first = false;
      continue;
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      MESHMORPH_REQUIRE(w.size() == 3, IoError, "has a malformed PLY format line ", quoted(line));
      if (w[1] == "ascii") {
        header.format = Format::kAscii;
      } else if (w[1] == "binary_little_endian") {
        header.format = Format::kLittleEndian;
      } else if (w[1] == "binary_big_endian") {
        header.format = Format::kBigEndian;
      } else {
        throw IoError(concat("has an unknown PLY format ", quoted(w[1])));
      }
      double version = 0;
      MESHMORPH_REQUIRE(parse_double(w[2], version) && version == 1.0, IoError, "has an unknown PLY version ",
                        quoted(w[2]), " (meshmorph reads 1.0)");
      have_format = true;
    } else if (w[0] == "element") {
      MESHMORPH_REQUIRE(w.size() == 3, IoError, "has a malformed PLY element line ", quoted(line));
      std::int64_t count = 0;
      MESHMORPH_REQUIRE(parse_int64(w[2], count) && count >= 0, IoError, "declares an element ", quoted(w[1]),
                        " with a count that is not a whole number of at most 2^63: ", quoted(w[2]));
      header.elements.push_back({std::string(w[1]), static_cast<std::uint64_t>(count), {}});
    } else if (w[0] == "property") {
      MESHMORPH_REQUIRE(!header.elements.empty(), IoError, "has a PLY property line before any element line");
      Property p;
      if (w.size() == 5 && w[1] == "list") {
        p.list = true;
        MESHMORPH_REQUIRE(type_named(w[2], p.count_type) && is_integer(p.count_type) && type_named(w[3], p.type),
                          IoError, "has a PLY list property with unknown types ", quoted(line));
        p.name = std::string(w[4]);
      } else {
        MESHMORPH_REQUIRE(w.size() == 3 && type_named(w[1], p.type), IoError, "has a malformed PLY property line ",
                          quoted(line));
        p.name = std::string(w[2]);
      }
      header.elements.back().properties.push_back(std::move(p));
    } else if (w[0] == "end_header") {
      MESHMORPH_REQUIRE(have_format, IoError, "has a PLY header without a format line");
      header.body = pos;
      return header;
    } else {
      throw IoError(concat("has an unknown PLY header line ", quoted(line)));
    }
  }
  throw IoError(first ? "is empty" : "has a PLY header without an end_header line (is it truncated?)");
}

// A value of any PLY type; integers keep their exact value.
struct Value {
  bool integer = true;
  std::int64_t i = 0;
  double d = 0;
  double as_double() const { return integer ? static_cast<double>(i) : d; }
};

// The body as a stream of values: words of the ASCII body or bytes of a binary one.
class Body {
 public:
  Body(std::string_view bytes, const Header& header)
      : bytes_(bytes), pos_(header.body), format_(header.format), words_(bytes, header.body) {}

  std::size_t remaining() const { return format_ == Format::kAscii ? words_.remaining() : bytes_.size() - pos_; }
  bool ascii() const { return format_ == Format::kAscii; }

  enum Read { kRead, kEnd, kNotANumber };

  Read read(Type type, Value& value) {
    if (format_ == Format::kAscii) {
      const std::string_view word = words_.next();
      if (word.empty()) return kEnd;
      value.integer = is_integer(type);
      return (value.integer ? parse_int64(word, value.i) : parse_double(word, value.d)) ? kRead : kNotANumber;
    }
    const std::size_t n = size_of(type);
    if (bytes_.size() - pos_ < n) return kEnd;
    std::uint64_t bits = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const auto byte = static_cast<unsigned char>(bytes_[pos_ + (format_ == Format::kBigEndian ? k : n - 1 - k)]);
      bits = bits << 8 | byte;
    }
    pos_ += n;
    value.integer = is_integer(type);
    switch (type) {
      case Type::kInt8:
        value.i = static_cast<std::int8_t>(bits);
        break;
      case Type::kUint8:
        value.i = static_cast<std::uint8_t>(bits);
        break;
      case Type::kInt16:
        value.i = static_cast<std::int16_t>(bits);
        break;
      case Type::kUint16:
        value.i = static_cast<std::uint16_t>(bits);
        break;
      case Type::kInt32:
        value.i = static_cast<std::int32_t>(bits);
        break;
      case Type::kUint32:
        value.i = static_cast<std::uint32_t>(bits);
        break;
      case Type::kFloat32: {
        const auto b32 = static_cast<std::uint32_t>(bits);
        float f;
        std::memcpy(&f, &b32, sizeof f);
        value.d = f;
        break;
      }
      case Type::kFloat64:
        std::memcpy(&value.d, &bits, sizeof value.d);
        break;
    }
    return kRead;
  }

  // Skips `count` values of one type; false when fewer are left.
  bool skip(Type type, std::uint64_t count) {
    if (format_ == Format::kAscii) {
      for (std::uint64_t k = 0; k < count; ++k)
        if (words_.next().empty()) return false;
      return true;
    }
    if (count > (bytes_.size() - pos_) / size_of(type)) return false;
    pos_ += static_cast<std::size_t>(count * size_of(type));
    return true;
  }

 private:
  std::string_view bytes_;
  std::size_t pos_;
  Format format_;
  Tokens words_;
};

// The fewest bytes (binary) or words (ASCII) one record of the element can take: lists may be empty.
std::uint64_t smallest_record(const Element& element, bool ascii) {
  std::uint64_t size = 0;
  for (const Property& p : element.properties) size += ascii ? 1 : size_of(p.list ? p.count_type : p.type);
  return size;
}

// Throws for a value that could not be read: the file ends, or (ASCII) the word is not a number.
void require_read(Body::Read read, const char* what, std::uint64_t record, const Element& element) {
  if (read == Body::kEnd)
    throw IoError(concat("is truncated: ", what, record, " of ", element.count, " ", quoted(element.name),
                         " records is cut short"));
  if (read == Body::kNotANumber)
    throw IoError(concat("is malformed: ", what, record, " has a value that is not a number of its property's type"));
}

void read_element(const Element& element, Body& body, PolygonSoup& soup) {
  const bool is_vertex = element.name == "vertex";
  const bool is_face = element.name == "face";
  int xyz[3] = {-1, -1, -1};
  int indices = -1;
  for (std::size_t k = 0; k < element.properties.size(); ++k) {
    const Property& p = element.properties[k];
    if (is_vertex && !p.list && p.name.size() == 1 && p.name[0] >= 'x' && p.name[0] <= 'z')
      xyz[p.name[0] - 'x'] = static_cast<int>(k);
    if (is_face && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
      MESHMORPH_REQUIRE(is_integer(p.type), IoError, "has a PLY face list ", quoted(p.name), " of non-integer type");
      indices = static_cast<int>(k);
    }
  }
  if (element.count == 0) return;
  MESHMORPH_REQUIRE(!is_vertex || (xyz[0] >= 0 && xyz[1] >= 0 && xyz[2] >= 0), IoError,
                    "has a PLY vertex element without x, y and z properties");
  MESHMORPH_REQUIRE(!is_face || indices >= 0, IoError, "has a PLY face element without a vertex_indices list");
  const std::uint64_t smallest = smallest_record(element, body.ascii());
  if (smallest == 0) return;  // no properties: nothing is stored for it
  // Checked before anything is allocated or looped over: a huge count in a small file is refused at once.
  MESHMORPH_REQUIRE(element.count <= body.remaining() / smallest, IoError,
                    "is truncated or malformed: its header declares ", element.count, " ", quoted(element.name),
                    " records, but only ", body.remaining(), body.ascii() ? " characters" : " bytes",
                    " follow the header");
  if (is_vertex) soup.points.reserve(soup.points.size() + static_cast<std::size_t>(element.count));

  const char* what = is_vertex ? "vertex " : is_face ? "face " : "record ";
  Value value;
  for (std::uint64_t r = 0; r < element.count; ++r) {
    Eigen::Vector3d point(0, 0, 0);
    for (std::size_t k = 0; k < element.properties.size(); ++k) {
      const Property& p = element.properties[k];
      if (!p.list) {
        require_read(body.read(p.type, value), what, r, element);
        for (int c = 0; c < 3; ++c)
          if (xyz[c] == static_cast<int>(k)) point[c] = value.as_double();
        continue;
      }
      require_read(body.read(p.count_type, value), what, r, element);
      MESHMORPH_REQUIRE(value.i >= 0, IoError, "is malformed: ", what, r, " has a list of ", value.i, " entries");
      const auto n = static_cast<std::uint64_t>(value.i);
      const std::uint64_t item = body.ascii() ? 1 : size_of(p.type);
      MESHMORPH_REQUIRE(n <= body.remaining() / item, IoError, "is truncated or malformed: ", what, r,
                        " has a list of ", n, " entries, more than the rest of the file holds");
      if (static_cast<int>(k) != indices) {
        if (!body.skip(p.type, n)) require_read(Body::kEnd, what, r, element);
        continue;
      }
      for (std::uint64_t c = 0; c < n; ++c) {
        require_read(body.read(p.type, value), what, r, element);
        MESHMORPH_REQUIRE(value.i >= INT_MIN && value.i <= INT_MAX, IoError, "is malformed: face ", r,
                          " refers to vertex ", value.i, ", beyond meshmorph's limit of ", INT_MAX);
        soup.corners.push_back(static_cast<int>(value.i));
      }
      soup.end_polygon();
    }
    if (is_vertex) soup.points.push_back(point);
  }
}

}  // namespace

PolygonSoup read_ply(std::string_view bytes) {
  const Header header = read_header(bytes);
  int vertex_elements = 0;
  for (const Element& e : header.elements) vertex_elements += e.name == "vertex";
  MESHMORPH_REQUIRE(vertex_elements == 1, IoError, "has ", vertex_elements,
                    " PLY vertex elements (meshmorph reads one)");
  Body body(bytes, header);
  PolygonSoup soup;
  for (const Element& element : header.elements) read_element(element, body, soup);
  return soup;
}

}  // namespace meshmorph::detail
