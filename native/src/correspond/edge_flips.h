#pragma once
// Edge flips that make T follow both surfaces: where the diagonal across two faces of T cuts through
// a crease or a ridge of an input (a horn's edge, a cube's edge), the lifted faces bend away from the
// surface and only many small splits would bring them back. Flipping to the other diagonal, where it
// lies along the surface, does that with no new vertex (data-dependent triangulation).

#include <vector>

#include "correspond/approximation_phase.h"

namespace meshmorph::correspond {

// How far the edge (u, v), lifted onto each input, strays from the straight chord between its lifted
// ends, at a quarter, half and three quarters of the way; the larger of the two sides, each in units of
// its tolerance.
double edge_deviation(const CommonMesh& T, int u, int v, const InputMap& source, const InputMap& target,
                      const Lifting& on_source, const Lifting& on_target, double source_tolerance,
                      double target_tolerance);

// One sweep over the interior edges of the faces marked in `near` (every face where it is empty):
// each edge whose deviation is above a tenth of the tolerance is flipped where the other diagonal
// strays less than 0.7 of it and the flip keeps both embeddings positive. An edge beside a face
// flipped earlier in the sweep waits for the next one. `edges` holds T's edges and is kept so. Returns
// the number of flips.
int flip_toward_surfaces(CommonMesh& T, const InputMap& source, const InputMap& target, const Lifting& on_source,
                         const Lifting& on_target, double source_tolerance, double target_tolerance,
                         EdgeFaces& edges, const std::vector<char>& near, const KeepGoing& keep_going = {});

// Faces of no area on a lifted surface (three corners lifted onto one line: where T's vertices sit on a
// straight crease of an input, or two on one input point) have their longest edge flipped, where both
// embeddings allow and the two new faces have area on both surfaces; `edges` as above. Returns the
// number of flips.
int flip_degenerate_faces(CommonMesh& T, EdgeFaces& edges, const Lifting& on_source, const Lifting& on_target);

// At the end, faces that face against an input: a thin face can lie within the tolerance of the surface
// and still be folded over on it, its normal decided by its tiny height. Each has its edges flipped
// where that leaves fewer faces against (on both inputs together), keeps both embeddings positive
// (exact test), both shapes within their tolerances (patch_error, over the input vertices the two faces
// held and the new edge's crossings), and makes no sliver in a domain (under 5 degrees, or the old
// faces' smallest) nor on a surface (1 degree). A few sweeps, each over the faces the one before left
// against. Both in_T follow the flipped faces; `largest_error` (source, target) rises to the new
// faces' errors where those are larger, and `facing_against` gets the faces facing against each input
// after the flips. Returns the number of flips.
int flip_faces_against(CommonMesh& T, const ApproximatedSide& source, const ApproximatedSide& target,
                       double largest_error[2], std::size_t facing_against[2], const KeepGoing& keep_going = {});

}  // namespace meshmorph::correspond
