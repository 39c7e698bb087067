#pragma once

#include <string>
#include <vector>

#include "meshmorph/types.h"

namespace meshmorph {

struct ReadMeshResult {
  TriangleMesh mesh;
  // Polygons with more than three corners found in the file; each was split into triangles.
  std::size_t polygons_triangulated = 0;
  // Plain sentences about what was changed while reading (triangulation), for the report.
  std::vector<std::string> notes;
};

// Reads an OFF, OBJ, PLY or STL file through OpenMesh's readers, keeping the file's vertex order and
// every face as written (also faces a halfedge mesh would refuse, so that validation can see them).
// Quads and n-gons are fan-triangulated.
// @throws IoError when the file is missing, unreadable, of an unknown format, or truncated.
ReadMeshResult read_mesh(const std::string& path);

}  // namespace meshmorph
