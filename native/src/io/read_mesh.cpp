#include "meshmorph/io/read_mesh.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "io/quiet_openmesh.h"
#include "io/raw_importer.h"
#include "meshmorph/error.h"

namespace meshmorph {
namespace {

std::string lowercase_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// OFF text without '#' comments and blank lines, and with face lines cut after their corner indices.
// CGAL's data writes comments before the header and between sections, and face colours as floats;
// OpenMesh's OFF reader accepts neither, but it still does the parsing of what is left.
struct OffText {
  std::string text;
  long declared_vertices = -1;
  long declared_faces = -1;
  long face_lines = 0;        // lines after the vertex block
  bool short_face = false;    // a face line with fewer indices than it announces
  std::vector<std::size_t> non_finite_vertices;  // written as nan or inf, which iostreams cannot parse
};

bool is_non_finite_number(const std::string& token) {
  char* end = nullptr;
  const double value = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size() && !std::isfinite(value);
}

OffText normalized_off_text(const std::string& path) {
  std::ifstream in(path);
  OffText off;
  std::string& text = off.text;
  std::string line;
  long line_number = 0, vertices = -1;
  while (std::getline(in, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> tokens;
    for (std::string w; words >> w;) tokens.push_back(w);
    if (tokens.empty()) continue;
    if (line_number == 0 && tokens.size() >= 3 && tokens[0].find("OFF") != std::string::npos) {
      vertices = std::atol(tokens[1].c_str());  // header and counts on one line
      off.declared_faces = std::atol(tokens[2].c_str());
      ++line_number;
    } else if (line_number == 1 && vertices < 0) {
      vertices = std::atol(tokens[0].c_str());
      if (tokens.size() > 1) off.declared_faces = std::atol(tokens[1].c_str());
    } else if (vertices >= 0 && line_number >= 2 && line_number <= vertices + 1) {
      for (std::size_t k = 0; k < std::min<std::size_t>(tokens.size(), 3); ++k) {
        if (is_non_finite_number(tokens[k])) {
          tokens[k] = "0";  // restored as NaN after reading, so that validation can report it
          if (off.non_finite_vertices.empty() || off.non_finite_vertices.back() != std::size_t(line_number - 2))
            off.non_finite_vertices.push_back(static_cast<std::size_t>(line_number - 2));
        }
      }
    } else if (vertices >= 0 && line_number > vertices + 1) {
      const std::size_t corners = static_cast<std::size_t>(std::max(0L, std::atol(tokens[0].c_str())));
      if (tokens.size() > corners + 1) tokens.resize(corners + 1);
      if (tokens.size() < corners + 1) off.short_face = true;
      ++off.face_lines;
    }
    ++line_number;
    for (std::size_t k = 0; k < tokens.size(); ++k) text += (k ? " " : "") + tokens[k];
    text += '\n';
  }
  off.declared_vertices = vertices;
  return off;
}

bool is_binary_off(const std::string& path) {
  std::ifstream in(path);
  std::string first, second;
  in >> first >> second;
  return first.find("OFF") != std::string::npos && second == "BINARY";
}

}  // namespace

namespace {
ReadMeshResult read_mesh_unnamed(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  MESHMORPH_REQUIRE(fs::exists(path, ec), IoError, "no such file");
  MESHMORPH_REQUIRE(fs::is_regular_file(path, ec), IoError, "not a regular file");
  MESHMORPH_REQUIRE(std::ifstream(path).good(), IoError, "cannot open the file for reading");
  MESHMORPH_REQUIRE(fs::file_size(path, ec) > 0, IoError, "the file is empty");

  const std::string ext = lowercase_extension(path);
  MESHMORPH_REQUIRE(ext == "off" || ext == "obj" || ext == "ply" || ext == "stl", IoError, "unknown mesh format '.",
                    ext, "' (meshmorph reads .off, .obj, .ply and .stl)");

  detail::RawImporter importer;
  OpenMesh::IO::Options options;
  const bool plain_off = ext == "off" && !is_binary_off(path);
  const OffText off = plain_off ? normalized_off_text(path) : OffText();
  bool ok = false;
  {
    detail::QuietOpenMesh quiet;
    if (plain_off) {
      std::istringstream in(off.text);
      ok = OpenMesh::IO::IOManager().read(in, "off", importer, options);
    } else {
      ok = OpenMesh::IO::IOManager().read(path, importer, options);
    }
  }
  MESHMORPH_REQUIRE(ok, IoError, "cannot be read as ", ext, " (the file is malformed or truncated)");

  // OpenMesh's OFF reader does not stop at the end of a truncated file (it repeats the last values),
  // so the declared counts are checked against the lines that are really there.
  if (plain_off && off.declared_faces >= 0) {
    const bool complete = !off.short_face && off.face_lines >= off.declared_faces &&
                          importer.points.size() == static_cast<std::size_t>(off.declared_vertices) &&
                          importer.polygons.size() == static_cast<std::size_t>(off.declared_faces);
    MESHMORPH_REQUIRE(complete, IoError, "the file is truncated or malformed: its header declares ",
                      off.declared_vertices, " vertices and ", off.declared_faces, " faces, but only ",
                      std::min(off.face_lines, off.declared_faces), " complete face lines follow the vertices");
  }

  for (const std::size_t v : off.non_finite_vertices)
    if (v < importer.points.size()) importer.points[v][0] = std::numeric_limits<double>::quiet_NaN();

  ReadMeshResult result;
  auto& mesh = result.mesh;
  mesh.V.resize(static_cast<Eigen::Index>(importer.points.size()), 3);
  for (std::size_t i = 0; i < importer.points.size(); ++i) {
    const auto& p = importer.points[i];
    mesh.V.row(static_cast<Eigen::Index>(i)) << p[0], p[1], p[2];
  }

  std::vector<int> corners;
  std::size_t polygons_dropped = 0;
  for (const auto& polygon : importer.polygons) {
    if (polygon.size() < 3) {
      ++polygons_dropped;
      continue;
    }
    if (polygon.size() > 3) ++result.polygons_triangulated;
    // A fan from the first corner; validation flags any triangle this leaves degenerate.
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
      corners.insert(corners.end(), {polygon[0], polygon[k], polygon[k + 1]});
    }
  }
  mesh.F = Eigen::Map<const MatrixX3i>(corners.data(), static_cast<Eigen::Index>(corners.size() / 3), 3);

  if (result.polygons_triangulated > 0) {
    result.notes.push_back(detail::concat(result.polygons_triangulated, result.polygons_triangulated == 1 ? " polygon" : " polygons",
                                          " with more than three corners were split into triangles"));
  }
  if (polygons_dropped > 0) {
    result.notes.push_back(detail::concat(polygons_dropped, polygons_dropped == 1 ? " face" : " faces",
                                          " with fewer than three corners were ignored"));
  }
  return result;
}

}  // namespace

ReadMeshResult read_mesh(const std::string& path) {
  // Every message names the file, so a user of the CLI or of Blender sees which input failed.
  try {
    return read_mesh_unnamed(path);
  } catch (const IoError& e) {
    throw IoError(path + ": " + e.what());
  } catch (const InvalidMeshError& e) {
    throw InvalidMeshError(path + ": " + e.what());
  }
}

}  // namespace meshmorph
