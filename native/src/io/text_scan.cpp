#include "io/text_scan.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include <array>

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

bool parse_count(const std::string& token, long& value) {
  char* end = nullptr;
  value = std::strtol(token.c_str(), &end, 10);
  return !token.empty() && end == token.c_str() + token.size() && value >= 0;
}

// Reads x, y, z from three tokens; a non-finite number is kept in `out` and replaced by 0 in the
// tokens, since OpenMesh's reader cannot parse it.
bool take_coordinates(std::vector<std::string>& tokens, std::size_t first, std::array<std::size_t, 3> at,
                      std::vector<Eigen::Vector3d>& out) {
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k) {
    const std::size_t i = first + at[k];
    if (i >= tokens.size() || !parse_number(tokens[i], p[k])) return false;
    if (!std::isfinite(p[k])) tokens[i] = "0";
  }
  out.push_back(p);
  return true;
}

std::string joined(const std::vector<std::string>& tokens) {
  std::string line;
  for (std::size_t k = 0; k < tokens.size(); ++k) line += (k ? " " : "") + tokens[k];
  return line + '\n';
}

std::string strip_comment(std::string line) {
  const auto hash = line.find('#');
  if (hash != std::string::npos) line.erase(hash);
  return line;
}

}  // namespace

TextScan scan_off(const std::string& bytes) {
  std::istringstream in(bytes);
  TextScan scan;
  std::string line;
  enum class Part { kKeyword, kCounts, kVertices, kFaces } part = Part::kKeyword;
  long vertices_seen = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> tokens = words_of(strip_comment(line));
    if (tokens.empty()) continue;
    if (part == Part::kKeyword) {
      const std::string& keyword = tokens[0];
      if (keyword.size() < 3 || keyword.compare(keyword.size() - 3, 3, "OFF") != 0) {
        scan.problem = "does not start with an OFF header";
        return scan;
      }
      if (keyword.find('n') != std::string::npos || keyword.find('4') != std::string::npos) {
        scan.problem = "is an " + keyword + " file (only 3D OFF is read)";
        return scan;
      }
      if (tokens.size() > 1 && tokens[1] == "BINARY") {
        scan.problem = "is a binary OFF file (only text OFF is read)";
        return scan;
      }
      part = Part::kCounts;
      tokens.erase(tokens.begin());
      scan.text += keyword + '\n';
      if (tokens.empty()) continue;
    }
    if (part == Part::kCounts) {
      if (tokens.size() < 2 || !parse_count(tokens[0], scan.declared_vertices) ||
          !parse_count(tokens[1], scan.declared_faces)) {
        scan.problem = "has no vertex and face counts after the OFF keyword";
        return scan;
      }
      scan.text += joined(tokens);
      part = scan.declared_vertices > 0 ? Part::kVertices : Part::kFaces;
      continue;
    }
    if (part == Part::kVertices) {
      if (!take_coordinates(tokens, 0, {0, 1, 2}, scan.coordinates)) {
        scan.problem = "is malformed: vertex " + std::to_string(vertices_seen) + " does not have three numbers";
        return scan;
      }
      scan.text += joined(tokens);
      if (++vertices_seen == scan.declared_vertices) part = Part::kFaces;
      continue;
    }
    if (scan.face_records == scan.declared_faces) break;  // anything after the declared faces is ignored
    long corners = 0;
    if (!parse_count(tokens[0], corners) || tokens.size() < static_cast<std::size_t>(corners) + 1) {
      scan.problem = "is truncated or malformed: face " + std::to_string(scan.face_records) + " is cut short";
      return scan;
    }
    tokens.resize(static_cast<std::size_t>(corners) + 1);  // face colours follow the indices
    scan.text += joined(tokens);
    ++scan.face_records;
  }
  if (part == Part::kKeyword || part == Part::kCounts) {
    scan.problem = "does not start with an OFF header";
  } else if (vertices_seen < scan.declared_vertices || scan.face_records < scan.declared_faces) {
    scan.problem = "is truncated: its header declares " + std::to_string(scan.declared_vertices) + " vertices and " +
                   std::to_string(scan.declared_faces) + " faces, but the file ends after " +
                   std::to_string(vertices_seen) + " vertices and " + std::to_string(scan.face_records) + " faces";
  }
  return scan;
}

}  // namespace meshmorph::detail
