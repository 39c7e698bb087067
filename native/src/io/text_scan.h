#pragma once
// A pass over a text mesh file before OpenMesh's reader parses it. OpenMesh reads coordinates in
// single precision, drops vertices written as nan or inf, does not accept the comments and face
// colours of CGAL's OFF files, and reads past the end of a truncated file; the scan keeps the exact
// coordinates, hands the reader a text it can parse, and gives the counts to check it against.

#include <Eigen/Core>

#include <string>
#include <vector>

namespace meshmorph::detail {

struct TextScan {
  std::string text;  // for OpenMesh's reader: comments and face colours stripped, non-finite numbers as 0
  std::vector<Eigen::Vector3d> coordinates;  // each vertex as written, by strtod (nan and inf kept)
  long declared_vertices = -1;               // from the header (OFF, PLY); -1 where there is none
  long declared_faces = -1;
  long face_records = 0;  // face lines present
  std::string problem;    // why the file cannot be read as this format; empty when it can
};

TextScan scan_off(const std::string& path);
TextScan scan_obj(const std::string& path);
// For a PLY file with an ASCII body; `binary` is set (and nothing else) when the body is binary.
TextScan scan_ply(const std::string& path, bool& binary);

}  // namespace meshmorph::detail
