#include "meshmorph/io/read_mesh.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/mesh_format.h"
#include "io/quiet_openmesh.h"
#include "io/raw_importer.h"
#include "io/text_scan.h"
#include "meshmorph/error.h"

namespace meshmorph {
namespace {

// Text formats go through the scan (exact coordinates, checked counts); binary PLY and STL go to
// OpenMesh's reader as they are.
detail::RawImporter read_with_openmesh(const std::string& path, const std::string& format) {
  detail::RawImporter importer;
  OpenMesh::IO::Options options;
  detail::TextScan scan;
  bool text = format == "off" || format == "obj";
  if (format == "off") scan = detail::scan_off(path);
  if (format == "obj") scan = detail::scan_obj(path);
  if (format == "ply") {
    bool binary = false;
    scan = detail::scan_ply(path, binary);
    text = !binary;
  }
  MESHMORPH_REQUIRE(scan.problem.empty(), IoError, "the file ", scan.problem);

  bool ok = false;
  {
    detail::QuietOpenMesh quiet;
    if (text) {
      std::istringstream in(scan.text);
      ok = OpenMesh::IO::IOManager().read(in, format, importer, options);
    } else {
      ok = OpenMesh::IO::IOManager().read(path, importer, options);
    }
  }
  MESHMORPH_REQUIRE(ok, IoError, "cannot be read as ", format, " (the file is malformed or truncated)");

  if (text && !scan.coordinates.empty()) {
    MESHMORPH_REQUIRE(importer.points.size() == scan.coordinates.size(), IoError, "the file is malformed: ",
                      scan.coordinates.size(), " vertices are written but ", importer.points.size(), " could be read");
    for (std::size_t i = 0; i < scan.coordinates.size(); ++i) {
      const Eigen::Vector3d& p = scan.coordinates[i];
      importer.points[i] = OpenMesh::Vec3d(p.x(), p.y(), p.z());  // full precision, non-finite values kept
    }
  }
  if (text && scan.declared_faces >= 0)
    MESHMORPH_REQUIRE(importer.polygons.size() == static_cast<std::size_t>(scan.declared_faces), IoError,
                      "the file is malformed: its header declares ", scan.declared_faces, " faces but ",
                      importer.polygons.size(), " could be read");
  // Only OFF can say "no vertices" on purpose (an explicit 0 0 header); anything else read as empty
  // was not a mesh of that format.
  MESHMORPH_REQUIRE(format == "off" || !importer.points.empty(), IoError, "holds no vertices (is it a ", format,
                    " file?)");
  return importer;
}

ReadMeshResult read_mesh_unnamed(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  MESHMORPH_REQUIRE(fs::exists(path, ec), IoError, "no such file");
  MESHMORPH_REQUIRE(fs::is_regular_file(path, ec), IoError, "not a regular file");
  MESHMORPH_REQUIRE(std::ifstream(path).good(), IoError, "cannot open the file for reading");
  MESHMORPH_REQUIRE(fs::file_size(path, ec) > 0, IoError, "the file is empty");
  const std::string format = detail::mesh_format(path);

  const detail::RawImporter importer = read_with_openmesh(path, format);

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
  } catch (const std::bad_alloc&) {
    throw IoError(path + ": the file declares more data than fits in memory (is it malformed?)");
  }
}

}  // namespace meshmorph
