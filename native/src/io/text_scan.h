#pragma once
// A pass over an OFF file before OpenMesh's reader parses it. OpenMesh reads coordinates in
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
  long declared_vertices = -1;               // from the header; -1 before it is read
  long declared_faces = -1;
  long face_records = 0;  // face lines present
  std::string problem;    // why the file cannot be read as this format; empty when it can
};

// @param[in] bytes  the whole OFF file
TextScan scan_off(const std::string& bytes);

}  // namespace meshmorph::detail
