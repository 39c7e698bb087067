#include "meshmorph/io/write_mesh.h"

#include <Eigen/Geometry>

#include <cstdio>
#include <string>

#include "io/mesh_format.h"
#include "meshmorph/error.h"
#include "meshmorph/io/write_file.h"

namespace meshmorph {
namespace {

void append(std::string& out, const char* format, double a, double b, double c) {
  char buffer[96];
  const int n = std::snprintf(buffer, sizeof buffer, format, a, b, c);
  out.append(buffer, static_cast<std::size_t>(n));
}

// OFF, OBJ and PLY (ASCII, double properties) are written here rather than by OpenMesh, whose
// writers (9.0) round coordinates to single precision: a sphere map written that way can fold its
// thinnest triangles. %.17g reads back to the same double.
std::string text_mesh(const std::string& format, const VerticesRef& V, const FacesRef& F) {
  std::string out;
  if (format == "off") {
    out += detail::concat("OFF\n", V.rows(), ' ', F.rows(), " 0\n");
  } else if (format == "ply") {
    out += detail::concat("ply\nformat ascii 1.0\ncomment meshmorph\nelement vertex ", V.rows(),
                          "\nproperty double x\nproperty double y\nproperty double z\nelement face ", F.rows(),
                          "\nproperty list uchar int vertex_indices\nend_header\n");
  } else {
    out += detail::concat("# ", V.rows(), " vertices, ", F.rows(), " faces (meshmorph)\n");
  }
  const char* vertex = format == "obj" ? "v %.17g %.17g %.17g\n" : "%.17g %.17g %.17g\n";
  for (Eigen::Index i = 0; i < V.rows(); ++i) append(out, vertex, V(i, 0), V(i, 1), V(i, 2));
  const int base = format == "obj" ? 1 : 0;  // OBJ counts vertices from 1
  const char* face = format == "obj" ? "f " : "3 ";
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    out += detail::concat(face, F(f, 0) + base, ' ', F(f, 1) + base, ' ', F(f, 2) + base, '\n');
  return out;
}

// ASCII STL in single precision, as the format stores it (%.9g reads back to the same float).
std::string stl_mesh(const VerticesRef& V, const FacesRef& F) {
  std::string out = "solid meshmorph\n";
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    Eigen::Vector3d n = (b - a).cross(c - a);
    n = n.norm() > 0 ? n.normalized() : Eigen::Vector3d::Zero();
    append(out, "facet normal %.9g %.9g %.9g\n outer loop\n", n.x(), n.y(), n.z());
    for (const Eigen::Vector3d& p : {a, b, c})
      append(out, "  vertex %.9g %.9g %.9g\n", static_cast<float>(p.x()), static_cast<float>(p.y()),
             static_cast<float>(p.z()));
    out += " endloop\nendfacet\n";
  }
  return out + "endsolid meshmorph\n";
}

}  // namespace

void write_mesh(const std::string& path, const VerticesRef& V, const FacesRef& F) {
  // Every message names the file, so a user of the CLI or of Blender sees which output failed.
  std::string format;
  try {
    format = detail::mesh_format(path);
  } catch (const IoError& e) {
    throw IoError(path + ": " + e.what());
  }
  MESHMORPH_REQUIRE((F.array() >= 0).all() && (F.array() < V.rows()).all(), InvalidMeshError, path,
                    ": faces refer to vertices that do not exist");
  write_file(path, format == "stl" ? stl_mesh(V, F) : text_mesh(format, V, F));
}

}  // namespace meshmorph
