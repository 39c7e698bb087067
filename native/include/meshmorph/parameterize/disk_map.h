#pragma once

#include <vector>

#include <Eigen/Core>

#include "meshmorph/types.h"

namespace meshmorph {

// Interior weights of a convex-combination map onto the unit disk (thesis §IV.2).
enum class DiskWeights {
  kElrp,       // edge length ratio preserving, w_ij = l_ij / sum_k l_ik (IV.44), symmetric as IV.45-46
  kTutte,      // uniform, 1 / deg(i) (IV.14)
  kMeanValue,  // Floater's mean value weights (IV.30); not symmetric
  kHarmonic,   // cotangent weights (IV.19); can be negative, so the map can fold
};

// #V by 2 disk coordinates.
using MatrixX2d = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

struct DiskMap {
  MatrixX2d uv;                  // row i: position of input vertex i in the unit disk
  std::vector<int> boundary;     // the boundary loop in the order the faces walk it (counter-clockwise in uv)
  std::size_t flipped_faces = 0;     // faces with negative signed area in uv
  std::size_t degenerate_faces = 0;  // faces with (numerically) zero area in uv
};

// Maps a disk-like mesh onto the unit disk: boundary on the unit circle by chord length (IV.41-43),
// interior by one sparse solve of the chosen weights. With positive weights (ELRP, Tutte, mean
// value) the map is a bijection by Tutte's and Floater's theorem (IV.1); the counts say whether it is.
// @param[in] V  #V by 3 positions
// @param[in] F  #F by 3 triangles of a disk-like mesh (validated here)
// @throws InvalidMeshError for a mesh that is not disk-like
DiskMap map_to_disk(const VerticesRef& V, const FacesRef& F, DiskWeights weights = DiskWeights::kElrp);

}  // namespace meshmorph
