#include "meshmorph/io/write_mesh.h"

#include <OpenMesh/Core/IO/MeshIO.hh>

#include <filesystem>

#include "detail/openmesh_mesh.h"
#include "io/quiet_openmesh.h"
#include "meshmorph/error.h"

namespace meshmorph {

namespace {
void write_mesh_unnamed(const std::string& path, const VerticesRef& V, const FacesRef& F) {
  const std::string ext = std::filesystem::path(path).extension().string();
  MESHMORPH_REQUIRE(ext == ".off" || ext == ".obj" || ext == ".ply" || ext == ".stl", IoError,
                    "unknown mesh format '", ext, "' (meshmorph writes .off, .obj, .ply and .stl)");
  MESHMORPH_REQUIRE((F.array() >= 0).all() && (F.array() < V.rows()).all(), InvalidMeshError,
                    "faces refer to vertices that do not exist");
  const detail::OmMesh mesh = detail::to_openmesh(V, F);
  bool ok = false;
  {
    detail::QuietOpenMesh quiet;
    // 17 significant digits: parameterizations written as text must read back to the same doubles.
    ok = OpenMesh::IO::write_mesh(mesh, path, OpenMesh::IO::Options::Default, 17);
  }
  MESHMORPH_REQUIRE(ok, IoError, "cannot write the file");
}

}  // namespace

void write_mesh(const std::string& path, const VerticesRef& V, const FacesRef& F) {
  // Every message names the file, so a user of the CLI or of Blender sees which input failed.
  try {
    write_mesh_unnamed(path, V, F);
  } catch (const IoError& e) {
    throw IoError(path + ": " + e.what());
  } catch (const InvalidMeshError& e) {
    throw InvalidMeshError(path + ": " + e.what());
  }
}

}  // namespace meshmorph
