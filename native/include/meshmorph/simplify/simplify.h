#pragma once

#include <functional>
#include <vector>

#include "meshmorph/types.h"

namespace meshmorph {

// One halfedge collapse, in the input's vertex indices: `removed` was merged into `kept`, which
// stayed where it was. `left` and `right` are the third corners of the two faces that vanished
// (left of the halfedge removed -> kept, and right of it); -1 where that side is the boundary.
// Replayed backward these are the vertex splits of thesis §IV.3.2 step 3.
struct EdgeCollapse {
  int removed = -1;
  int kept = -1;
  int left = -1;
  int right = -1;
};

struct SimplifyOptions {
  // Stop when this many vertices are left (or when no legal collapse remains).
  std::size_t target_vertices = 1000;
  // Vertices that must survive (feature vertices), as input indices.
  std::vector<int> keep;
  // Reject collapses that turn a face normal by more than this (degrees); OpenMesh's ModNormalFlipping.
  double max_normal_deviation_degrees = 90.0;
  // Called now and then with the fraction done; returning false cancels (CancelledError).
  std::function<bool(double)> progress;
  // The caller has validated this mesh (validate_mesh: supported) and it is not checked again: at
  // 150,000 vertices a check takes a few tenths of a second, and a morph made four of each input.
  bool validated = false;
};

struct SimplifyResult {
  // The simplified mesh. Vertices keep their input positions (halfedge collapses move nothing).
  TriangleMesh mesh;
  // original_index[i] is the input index of simplified vertex i; increasing.
  std::vector<int> original_index;
  // Every collapse, in the order performed.
  std::vector<EdgeCollapse> collapses;
  std::size_t input_vertices = 0;
  bool reached_target = false;  // false when the Decimater ran out of legal collapses first
};

// Quadric-error simplification by edge collapses only (thesis §III.5 step 2), on OpenMesh's
// Decimater with ModQuadric and ModNormalFlipping; topology (Euler characteristic, boundary loops,
// manifoldness) is never changed and `keep` vertices are never removed.
// @param[in] V  #V by 3 positions
// @param[in] F  #F by 3 triangles of a sphere- or disk-like mesh (validated here)
// @throws InvalidMeshError for unsupported meshes or bad keep indices; CancelledError on cancel
SimplifyResult simplify(const VerticesRef& V, const FacesRef& F, const SimplifyOptions& options);

// Undoes collapses by vertex splits, newest first, from the simplified mesh back toward the input.
// @param[in] result   what simplify returned
// @param[in] count    how many of the newest collapses to undo (all of them by default)
// @return the faces after those splits, in input vertex indices (vertices not yet re-inserted are
//         unused); after all splits the face set equals the input's, up to face order and rotation
MatrixX3i replay_vertex_splits(const SimplifyResult& result, std::size_t count = static_cast<std::size_t>(-1));

}  // namespace meshmorph
