#pragma once

#include <optional>
#include <string>
#include <vector>

#include "meshmorph/types.h"

namespace meshmorph {

// What the pipeline can map onto a common domain (thesis §II.2.1, DESIGN step 1).
enum class Topology {
  kSphere,       // closed, connected, genus 0, manifold, consistently oriented
  kDisk,         // connected, genus 0, manifold, one boundary loop
  kUnsupported,  // anything else; MeshReport::reasons says why
};

const char* to_string(Topology topology);

// Everything validation measures. Counts are exact; each one is independent of the others so that a
// broken mesh still gets a full report.
struct MeshReport {
  std::size_t vertices = 0;              // rows of V
  std::size_t faces = 0;                 // rows of F
  std::size_t edges = 0;                 // distinct undirected edges of the valid faces
  std::size_t components = 0;            // connected pieces (through shared vertices), isolated vertices excluded
  std::size_t boundary_loops = 0;        // cycles of edges with exactly one face
  long euler_characteristic = 0;         // V - E + F over the vertices that faces use
  std::optional<int> genus;              // sum over components of (2 - chi_i - b_i) / 2; only for manifold meshes
  bool manifold = false;                 // every edge in at most two faces, every vertex's faces one fan
  bool consistently_oriented = false;    // every interior edge is walked in opposite directions by its faces
  std::size_t non_manifold_edges = 0;    // edges in three or more faces
  std::size_t non_manifold_vertices = 0;  // vertices whose faces form more than one fan
  std::size_t inconsistent_edges = 0;    // interior edges walked the same way by both faces
  std::size_t degenerate_faces = 0;      // a repeated corner or (numerically) zero area
  std::size_t duplicate_vertices = 0;    // vertices at exactly the position of an earlier vertex
  std::size_t isolated_vertices = 0;     // vertices no face uses
  std::size_t non_finite_coordinates = 0;  // vertices with a NaN or infinite coordinate
  std::size_t invalid_indices = 0;       // faces that refer to a vertex outside V
  Topology topology = Topology::kUnsupported;
  std::vector<std::string> reasons;      // plain sentences; empty unless unsupported
  std::vector<std::string> warnings;     // plain sentences about harmless oddities (duplicate positions)
};

// Measures the mesh and classifies it; never throws on bad geometry or connectivity.
// @param[in] V  #V by 3 vertex positions
// @param[in] F  #F by 3 triangle corner indices into V
MeshReport validate_mesh(const VerticesRef& V, const FacesRef& F);

// Throws InvalidMeshError when report.topology is unsupported, with every reason in one line.
// @param[in] what  the name of the mesh for the message (a file or object name); may be empty
void require_supported(const MeshReport& report, const std::string& what = {});

}  // namespace meshmorph
