#include "meshmorph/io/read_mesh.h"

#include <filesystem>
#include <fstream>

#include "io/mesh_format.h"
#include "io/polygon_soup.h"
#include "io/read_obj.h"
#include "io/read_off.h"
#include "io/read_ply.h"
#include "io/read_stl.h"
#include "meshmorph/error.h"

namespace meshmorph {
namespace {

detail::PolygonSoup read_soup(const std::string& bytes, const std::string& format) {
  if (format == "off") return detail::read_off(bytes);
  if (format == "obj") return detail::read_obj(bytes);
  if (format == "ply") return detail::read_ply(bytes);
  if (format == "stl") return detail::read_stl(bytes);
  throw IoError("unknown mesh format '" + format + "' (meshmorph uses off, obj, ply and stl)");
}

ReadMeshResult triangulate(const detail::PolygonSoup& soup) {
  ReadMeshResult result;
  auto& mesh = result.mesh;
  mesh.V.resize(static_cast<Eigen::Index>(soup.points.size()), 3);
  for (std::size_t i = 0; i < soup.points.size(); ++i)
    mesh.V.row(static_cast<Eigen::Index>(i)) = soup.points[i].transpose();

  std::vector<int> corners;
  std::size_t polygons_dropped = 0;
  std::size_t begin = 0;
  for (const std::size_t end : soup.ends) {
    const std::size_t n = end - begin;
    const int* polygon = soup.corners.data() + begin;
    begin = end;
    if (n < 3) {
      ++polygons_dropped;
      continue;
    }
    if (n > 3) ++result.polygons_triangulated;
    // A fan from the first corner; validation flags any triangle this leaves degenerate.
    for (std::size_t k = 1; k + 1 < n; ++k) corners.insert(corners.end(), {polygon[0], polygon[k], polygon[k + 1]});
  }
  mesh.F = Eigen::Map<const MatrixX3i>(corners.data(), static_cast<Eigen::Index>(corners.size() / 3), 3);

  if (result.polygons_triangulated > 0) {
    result.notes.push_back(detail::concat(result.polygons_triangulated,
                                          result.polygons_triangulated == 1 ? " polygon" : " polygons",
                                          " with more than three corners were split into triangles"));
  }
  if (polygons_dropped > 0) {
    result.notes.push_back(detail::concat(polygons_dropped, polygons_dropped == 1 ? " face" : " faces",
                                          " with fewer than three corners were ignored"));
  }
  return result;
}

std::string read_bytes(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  MESHMORPH_REQUIRE(fs::exists(path, ec), IoError, ec ? "cannot be looked up (" + ec.message() + ")" : "no such file");
  MESHMORPH_REQUIRE(!fs::is_directory(path, ec), IoError, "is a folder, not a mesh file");
  MESHMORPH_REQUIRE(fs::is_regular_file(path, ec), IoError, "not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  MESHMORPH_REQUIRE(!ec, IoError, "cannot be read (", ec.message(), ")");
  MESHMORPH_REQUIRE(size > 0, IoError, "the file is empty");
  std::ifstream in(path, std::ios::binary);
  MESHMORPH_REQUIRE(in.good(), IoError, "cannot open the file for reading");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  MESHMORPH_REQUIRE(in.gcount() == static_cast<std::streamsize>(size), IoError, "cannot read the whole file");
  return bytes;
}

}  // namespace

ReadMeshResult read_mesh_from_buffer(const std::string& bytes, const std::string& format) {
  try {
    const detail::PolygonSoup soup = read_soup(bytes, format);
    // Only OFF can say "no vertices" on purpose (an explicit 0 0 header); anything else read as empty
    // was not a mesh of that format.
    MESHMORPH_REQUIRE(format == "off" || !soup.points.empty(), IoError, "holds no vertices (is it a ", format,
                      " file?)");
    return triangulate(soup);
  } catch (const IoError& e) {
    throw IoError(std::string("the file ") + e.what());
  } catch (const std::bad_alloc&) {
    throw IoError("the file declares more data than fits in memory (is it malformed?)");
  }
}

ReadMeshResult read_mesh(const std::string& path) {
  // Every message names the file, so a user of the CLI or of Blender sees which input failed.
  try {
    const std::string format = detail::mesh_format(path);
    return read_mesh_from_buffer(read_bytes(path), format);
  } catch (const IoError& e) {
    throw IoError(path + ": " + e.what());
  } catch (const InvalidMeshError& e) {
    throw InvalidMeshError(path + ": " + e.what());
  } catch (const std::bad_alloc&) {
    throw IoError(path + ": the file is larger than the memory available");
  }
}

}  // namespace meshmorph
