#pragma once
// Step 3 of the curvature-driven spherical parameterization (thesis §IV.3.2, Figure IV.29): undo
// the recorded collapses by vertex splits on the sphere, placing each re-inserted vertex where no
// face flips.

#include <functional>
#include <vector>

#include "detail/openmesh_mesh.h"
#include "meshmorph/simplify/simplify.h"

namespace meshmorph::detail {

struct InsertionStats {
  std::size_t by_candidates = 0;  // placed at the best of the subdivision candidates (the thesis's rule)
  std::size_t by_bisector = 0;    // no candidate was valid: placed close to the kept vertex, inside its wedge,
                                  // and its neighbourhood relaxed to give the wedge room
};

// @param[in,out] mesh  coarse mesh in input indices (all input vertices exist; the coarse ones carry
//                      points on the unit sphere forming an embedding)
// @param[in] collapses the simplification's log; undone newest first, the newest `count` of them
// @throws Error when a vertex finds no valid position (the embedding would fold)
// keep_going is polled between splits; returning false cancels (CancelledError).
InsertionStats insert_vertices_on_sphere(OmMesh& mesh, const std::vector<EdgeCollapse>& collapses, std::size_t count,
                                         const std::function<bool()>& keep_going = {});

// Sweeps of fold-free, shape-aware relaxation over every vertex: each moves toward the normalized
// mean of its neighbours with Floater's mean value weights of the 3D mesh V (so the map leans toward
// the 3D angles), as far as its faces stay positive and its smallest angle keeps a sine of at least
// min(current, 0.05): the map must keep room for the warp that follows, which folds flat slivers.
void relax_on_sphere(OmMesh& mesh, const VerticesRef& V, int sweeps, const std::function<bool()>& keep_going = {});

}  // namespace meshmorph::detail
