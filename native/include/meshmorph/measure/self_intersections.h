#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "meshmorph/types.h"

namespace meshmorph {

// The number of pairs of faces that intersect other than along what they share (a corner or an edge),
// by CGAL's Polygon Mesh Processing with exact predicates. Degenerate (collinear) faces are not tested
// against the others and are not counted (measure_fidelity counts them as degenerate_faces).
// @param[in] V  #V by 3 vertex positions
// @param[in] F  #F by 3 triangles; the mesh must be an oriented manifold (with or without boundary)
// @throws InvalidMeshError when an index is out of range, a face repeats a vertex, or the faces do not
//         form an oriented manifold (an edge with three faces, or two faces walking it the same way)
std::size_t count_self_intersections(const VerticesRef& V, const FacesRef& F);

// The same pairs, each once, as rows of F (the smaller first).
std::vector<std::pair<int, int>> self_intersecting_pairs(const VerticesRef& V, const FacesRef& F);

}  // namespace meshmorph
