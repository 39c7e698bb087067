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

// Reads an OFF, OBJ, PLY or STL file, keeping the file's vertex order and
// every face as written (also faces a halfedge mesh would refuse, so that validation can see them).
// Coordinates of text files keep full double precision, and nan or inf coordinates arrive as
// non-finite values for validation to report. Quads and n-gons are fan-triangulated.
// @throws IoError naming the file when it is missing, empty, of an unknown format, not of the format
//         its extension says, malformed or truncated.
// Every format is read by meshmorph's own reader (OpenMesh's crashed, hung or exhausted memory on
// damaged files): OFF, OBJ, PLY (ASCII and both binaries), STL (ASCII and binary). They never open
// another file, allocate at most a small multiple of the file's size and run in time linear in it.
ReadMeshResult read_mesh(const std::string& path);

// The same for a file's bytes held in memory (what read_mesh reads, and what the fuzz targets feed).
// @param[in] format  "off", "obj", "ply" or "stl"
// @throws IoError with one line starting "the file ..." (no name: there is none)
ReadMeshResult read_mesh_from_buffer(const std::string& bytes, const std::string& format);

}  // namespace meshmorph
