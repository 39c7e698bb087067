#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "meshmorph/metamesh/locate_points.h"
#include "meshmorph/types.h"
#include "meshmorph/warp/align_features.h"

namespace meshmorph {

// One mesh that takes both shapes (thesis §VI.3): the target's aligned map, its triangles split
// 1-to-4 until each holds at most one vertex of the source's aligned map, then (our addition) until
// each is close to the source surface at t = 0, the T-junctions closed.
struct PseudoMetamesh {
  MatrixX3i F;      // faces, oriented like the inputs
  MatrixX3d param;  // vertex positions on the common domain
  MatrixX3d source;  // on the source's surface, in the source's coordinates (t = 0)
  MatrixX3d target;  // on the target's surface, in the target's coordinates (t = 1)
  std::vector<SurfacePoint> on_source;  // where each vertex lies on the source mesh
  int max_depth = 0;              // deepest 1-to-4 split of a target face
  std::size_t crowded_faces = 0;  // faces still holding two or more source vertices at the depth limit
  // Error-driven refinement: source vertices made metamesh vertices, and 1-to-4 splits of faces too
  // far from the source.
  std::size_t inserted_vertices = 0;
  std::size_t error_splits = 0;
  std::size_t coarse_faces = 0;   // faces still farther than the tolerance at the depth limit
  std::size_t red_splits = 0, green_splits = 0, blue_splits = 0;
};

struct MetameshOptions {
  // 1-to-4 splits of one target face by the thesis's rule (coincident source vertices would split
  // forever). Where the source's map is much denser, deeper splits only add vertices: the
  // error-driven refinement below goes two levels further where the error needs it. 8 keeps the
  // count at most N_s + N_t on man -> armadillo (42,782 of 43,497; 10 made 43,989) with the same
  // error bound on the bench's pairs.
  int max_depth = 8;
  // Error-driven refinement: faces farther than this from the source surface at t = 0 (at the source
  // vertex they hold and at their centroid), in % of the source's bounding-box diagonal, are split
  // further. 0 turns it off and leaves the thesis's construction.
  double max_error_percent = 0.45;
  // The most vertices the metamesh may get; 0: 4 (N_s + N_t) + 20,000. Where one input is far coarser
  // than the other (a tetrahedron against a cow) the refinement could otherwise grow by millions of
  // vertices; reaching the cap is an Error naming the stage and the way out (a larger max_error_percent).
  std::size_t max_vertices = 0;
  // Called inside the long loops; returning false cancels (CancelledError).
  std::function<bool()> keep_going;
};

// MetameshOptions::max_vertices with its default resolved for inputs of ns and nt vertices.
std::size_t metamesh_vertex_cap(const MetameshOptions& options, std::size_t ns, std::size_t nt);

// @param[in] Vs, Fs  the source mesh (3D) and Ss its aligned map
// @param[in] Vt, Ft  the target mesh (3D) and St its aligned map; St and Ss are embeddings of one domain
PseudoMetamesh build_pseudo_metamesh(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Ss,
                                     const VerticesRef& Vt, const FacesRef& Ft, const VerticesRef& St,
                                     WarpDomain domain, const MetameshOptions& options = {});

}  // namespace meshmorph
