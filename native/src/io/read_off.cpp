#include "io/read_off.h"

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "meshmorph/error.h"

namespace meshmorph::detail {
namespace {

std::vector<std::string> words_of(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

bool parse_number(const std::string& token, double& value) {
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return !token.empty() && end == token.c_str() + token.size();
}

bool parse_long(const std::string& token, long& value) {
  char* end = nullptr;
  errno = 0;
  value = std::strtol(token.c_str(), &end, 10);
  return !token.empty() && errno != ERANGE && end == token.c_str() + token.size();
}

bool parse_count(const std::string& token, long& value) { return parse_long(token, value) && value >= 0; }

std::string strip_comment(std::string line) {
  const auto hash = line.find('#');
  if (hash != std::string::npos) line.erase(hash);
  return line;
}

}  // namespace

PolygonSoup read_off(const std::string& bytes) {
  std::istringstream in(bytes);
  PolygonSoup soup;
  std::string line;
  enum class Part { kKeyword, kCounts, kVertices, kFaces } part = Part::kKeyword;
  long declared_vertices = 0;
  long declared_faces = 0;
  long faces_seen = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> tokens = words_of(strip_comment(line));
    if (tokens.empty()) continue;
    if (part == Part::kKeyword) {
      const std::string keyword = tokens[0];  // a copy: the erase below destroys tokens[0]
      MESHMORPH_REQUIRE(keyword.size() >= 3 && keyword.compare(keyword.size() - 3, 3, "OFF") == 0, IoError,
                        "does not start with an OFF header");
      MESHMORPH_REQUIRE(keyword.find('n') == std::string::npos && keyword.find('4') == std::string::npos, IoError,
                        "is an ", quoted(keyword), " file (only 3D OFF is read)");
      MESHMORPH_REQUIRE(tokens.size() < 2 || tokens[1] != "BINARY", IoError,
                        "is a binary OFF file (only text OFF is read)");
      part = Part::kCounts;
      tokens.erase(tokens.begin());
      if (tokens.empty()) continue;
    }
    if (part == Part::kCounts) {
      MESHMORPH_REQUIRE(
          tokens.size() >= 2 && parse_count(tokens[0], declared_vertices) && parse_count(tokens[1], declared_faces),
          IoError, "has no vertex and face counts after the OFF keyword");
      // Each vertex takes a line of at least 6 bytes and each face one of at least 2: a count beyond
      // that is refused before anything is reserved for it.
      MESHMORPH_REQUIRE(static_cast<unsigned long>(declared_vertices) <= bytes.size() / 6 &&
                            static_cast<unsigned long>(declared_faces) <= bytes.size() / 2,
                        IoError, "is truncated: its header declares ", declared_vertices, " vertices and ",
                        declared_faces, " faces, more than its ", bytes.size(), " bytes can hold");
      soup.points.reserve(static_cast<std::size_t>(declared_vertices));
      part = declared_vertices > 0 ? Part::kVertices : Part::kFaces;
      continue;
    }
    if (part == Part::kVertices) {
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k)
        MESHMORPH_REQUIRE(k < static_cast<int>(tokens.size()) && parse_number(tokens[k], p[k]), IoError,
                          "is malformed: vertex ", soup.points.size(), " does not have three numbers");
      soup.points.push_back(p);  // full precision, non-finite values kept for validation
      if (static_cast<long>(soup.points.size()) == declared_vertices) part = Part::kFaces;
      continue;
    }
    if (faces_seen == declared_faces) break;  // anything after the declared faces is ignored
    long corners = 0;
    MESHMORPH_REQUIRE(parse_count(tokens[0], corners) && tokens.size() >= static_cast<std::size_t>(corners) + 1,
                      IoError, "is truncated or malformed: face ", faces_seen, " is cut short");
    for (long k = 1; k <= corners; ++k) {  // face colours follow the indices
      long index = 0;
      MESHMORPH_REQUIRE(parse_long(tokens[static_cast<std::size_t>(k)], index) && index >= INT_MIN && index <= INT_MAX,
                        IoError, "is malformed: face ", faces_seen, " has the corner ",
                        quoted(tokens[static_cast<std::size_t>(k)]), ", not a vertex index");
      soup.corners.push_back(static_cast<int>(index));  // out of range kept, for validation to report
    }
    soup.end_polygon();
    ++faces_seen;
  }
  MESHMORPH_REQUIRE(part != Part::kKeyword && part != Part::kCounts, IoError, "does not start with an OFF header");
  MESHMORPH_REQUIRE(static_cast<long>(soup.points.size()) == declared_vertices && faces_seen == declared_faces, IoError,
                    "is truncated: its header declares ", declared_vertices, " vertices and ", declared_faces,
                    " faces, but the file ends after ", soup.points.size(), " vertices and ", faces_seen, " faces");
  return soup;
}

}  // namespace meshmorph::detail
