#pragma once
// The boundary of a consistently oriented manifold mesh, found one way for every stage that needs it:
// a directed edge (a, b) of a face lies on the boundary when its reverse (b, a) belongs to no face.
// (validate_mesh and the hole filler look at meshes not yet known to be manifold and keep their own.)

#include <utility>
#include <vector>

#include "meshmorph/types.h"

namespace meshmorph::detail {

// The boundary edges, each in the direction its face walks it, sorted.
std::vector<std::pair<int, int>> boundary_edges(const FacesRef& F, Eigen::Index vertices);

// Per vertex: 1 where it lies on a boundary edge.
std::vector<char> boundary_vertices(const FacesRef& F, Eigen::Index vertices);

// The boundary loop through the boundary edge of smallest first vertex, in the direction its faces walk
// it; empty for a closed mesh. On a disk-like mesh this is its rim.
std::vector<int> boundary_loop(const FacesRef& F, Eigen::Index vertices);

}  // namespace meshmorph::detail
