#pragma once
// The closed pieces of a triangle mesh and their volumes, for ArapInterpolator's volume blend: only a
// piece without boundary encloses a volume that does not depend on where it is measured from.

#include <vector>

#include "meshmorph/types.h"

namespace meshmorph::detail {

struct ClosedPieces {
  int count = 0;
  std::vector<int> of_face;    // per face: its closed piece, or -1 (its piece has a boundary or a bad edge)
  std::vector<int> of_vertex;  // per vertex: the closed piece of its faces, or -1
};

// Pieces are the faces linked by shared vertices. A piece is closed when each of its directed edges
// (a, b) occurs once and its twin (b, a) once: a consistently oriented surface without boundary.
// @param[in] F   #F by 3 triangles
// @param[in] nv  number of vertices
ClosedPieces closed_pieces(const FacesRef& F, Eigen::Index nv);

// Per closed piece, six times its signed volume (sum of a . (b x c) about the piece's first vertex seen).
std::vector<double> six_volumes(const VerticesRef& V, const FacesRef& F, const ClosedPieces& pieces);

}  // namespace meshmorph::detail
