#pragma once
// Step 1 and 2 of the curvature-driven spherical parameterization (thesis §IV.3.2): move the vertex
// of largest |K_S| (IV.62) to the barycentre of its neighbours (IV.61), with local curvature
// updates, then test whether the result is star-shaped from its centroid and project it (IV.63).

#include <functional>

#include "meshmorph/types.h"

namespace meshmorph::detail {

struct FlatteningOptions {
  double iterations_per_vertex = 5.0;  // the thesis's It = 5 N per round
  int max_rounds = 4;                  // rounds of It iterations before giving up on star-shapedness
  double move_threshold = 1e-3;        // relative to the mean edge length: smaller moves are skipped
  std::function<bool()> keep_going;    // polled in the loop; returning false cancels (CancelledError)
};

struct FlatteningResult {
  MatrixX3d S;              // on the unit sphere; valid only when star_shaped
  bool star_shaped = false;
  int rounds = 0;
  std::size_t moves = 0;
};

// @param[in] V  #V by 3 positions of a closed genus-0 mesh (normalized)
// @param[in] F  #F by 3 triangles
FlatteningResult flatten_to_sphere(const VerticesRef& V, const FacesRef& F, const FlatteningOptions& options);

// Radial projection from the centroid when every face is seen front-facing from it and the faces
// cover the sphere once (O(F)); returns false otherwise and leaves S untouched.
bool project_if_star_shaped(const VerticesRef& P, const FacesRef& F, MatrixX3d& S);

}  // namespace meshmorph::detail
