#pragma once

#include <vector>

#include "meshmorph/metamesh/locate_points.h"
#include "meshmorph/types.h"
#include "meshmorph/warp/align_features.h"

namespace meshmorph {

// One mesh that takes both shapes (thesis §VI.3): the target's aligned map, its triangles split
// 1-to-4 until each holds at most one vertex of the source's aligned map, the T-junctions closed.
struct PseudoMetamesh {
  MatrixX3i F;      // faces, oriented like the inputs
  MatrixX3d param;  // vertex positions on the common domain
  MatrixX3d source;  // on the source's surface, in the source's coordinates (t = 0)
  MatrixX3d target;  // on the target's surface, in the target's coordinates (t = 1)
  std::vector<SurfacePoint> on_source;  // where each vertex lies on the source mesh
  int max_depth = 0;              // deepest 1-to-4 split of a target face
  std::size_t crowded_faces = 0;  // faces still holding two or more source vertices at the depth limit
  std::size_t red_splits = 0, green_splits = 0;
};

struct MetameshOptions {
  int max_depth = 10;  // splits of one target face; coincident source vertices would split forever
};

// @param[in] Vs, Fs  the source mesh (3D) and Ss its aligned map
// @param[in] Vt, Ft  the target mesh (3D) and St its aligned map; St and Ss are embeddings of one domain
PseudoMetamesh build_pseudo_metamesh(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Ss,
                                     const VerticesRef& Vt, const FacesRef& Ft, const VerticesRef& St,
                                     WarpDomain domain, const MetameshOptions& options = {});

}  // namespace meshmorph
