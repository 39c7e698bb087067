#include "meshmorph/io/write_mesh.h"

#include <OpenMesh/Core/IO/MeshIO.hh>

#include <cstdio>
#include <fstream>

#include "detail/openmesh_mesh.h"
#include "io/mesh_format.h"
#include "io/quiet_openmesh.h"
#include "meshmorph/error.h"

namespace meshmorph {
namespace {

// OFF, OBJ and PLY (ASCII, double properties) are written here rather than by OpenMesh, whose
// writers (9.0) round coordinates to single precision: a sphere map written that way can fold its
// thinnest triangles. %.17g reads back to the same double.
void write_text_mesh(const std::string& path, const std::string& format, const VerticesRef& V, const FacesRef& F) {
  std::ofstream out(path);
  MESHMORPH_REQUIRE(out.good(), IoError, "cannot open the file for writing");
  char buffer[96];
  if (format == "off") {
    out << "OFF\n" << V.rows() << ' ' << F.rows() << " 0\n";
  } else if (format == "ply") {
    out << "ply\nformat ascii 1.0\ncomment meshmorph\nelement vertex " << V.rows()
        << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << F.rows()
        << "\nproperty list uchar int vertex_indices\nend_header\n";
  } else {
    out << "# " << V.rows() << " vertices, " << F.rows() << " faces (meshmorph)\n";
  }
  const char* vertex = format == "obj" ? "v %.17g %.17g %.17g\n" : "%.17g %.17g %.17g\n";
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    std::snprintf(buffer, sizeof buffer, vertex, V(i, 0), V(i, 1), V(i, 2));
    out << buffer;
  }
  const int base = format == "obj" ? 1 : 0;  // OBJ counts vertices from 1
  const char* face = format == "obj" ? "f " : "3 ";
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    out << face << F(f, 0) + base << ' ' << F(f, 1) + base << ' ' << F(f, 2) + base << '\n';
  MESHMORPH_REQUIRE(out.good(), IoError, "cannot write the file");
}

void write_mesh_unnamed(const std::string& path, const VerticesRef& V, const FacesRef& F) {
  const std::string format = detail::mesh_format(path);
  MESHMORPH_REQUIRE((F.array() >= 0).all() && (F.array() < V.rows()).all(), InvalidMeshError,
                    "faces refer to vertices that do not exist");
  if (format != "stl") {
    write_text_mesh(path, format, V, F);
    return;
  }
  detail::OmMesh mesh = detail::to_openmesh(V, F);
  mesh.update_face_normals();  // STL stores a normal per facet
  OpenMesh::IO::Options options = OpenMesh::IO::Options::FaceNormal;
  bool ok = false;
  {
    detail::QuietOpenMesh quiet;
    ok = OpenMesh::IO::write_mesh(mesh, path, options, 17);
  }
  MESHMORPH_REQUIRE(ok, IoError, "cannot write the file");
}

}  // namespace

void write_mesh(const std::string& path, const VerticesRef& V, const FacesRef& F) {
  // Every message names the file, so a user of the CLI or of Blender sees which output failed.
  try {
    write_mesh_unnamed(path, V, F);
  } catch (const IoError& e) {
    throw IoError(path + ": " + e.what());
  } catch (const InvalidMeshError& e) {
    throw InvalidMeshError(path + ": " + e.what());
  }
}

}  // namespace meshmorph
