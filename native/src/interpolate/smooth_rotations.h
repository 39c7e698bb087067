#pragma once
// The per-face rotation field made smooth over the surface, before it is interpolated.
//
// Why: between the two shapes of a real morph the per-face rotations are noisy. On the bench's pairs
// half of the faces' normals swing by more than 60 degrees between the aligned ends, and neighbouring
// faces' rotations differ by more than 90 degrees across 5-9 % of the edges. Interpolating each face's
// own rotation asks for gradients that fit no surface, and the least-squares fit crumples (more
// self-intersections mid-way than the linear blend). A rotation field smoothed at the scale of limbs
// keeps the turns that whole parts make, and what is left of each face's gradient is blended linearly,
// which is what the linear blend does with all of it.

#include "face_rotations.h"
#include "meshmorph/interpolate/shape_interpolation.h"
#include "meshmorph/types.h"

namespace meshmorph::detail {

// Replaces each face's rotation log by the implicit heat diffusion of the logs over the faces (finite
// volumes on the source surface: (M + length^2 L) w = M log, M the face areas, L the dual Laplacian with
// weight shared edge / centroid distance), and its stretch by the rest of its gradient, R(w)^T A, so that
// R S is still the face's gradient A and both ends stay exact. The logs must be on consistent branches
// (face_rotations). Skipped faces are left as they are.
// @param[in] length  the smoothing length, in the source's units; 0 leaves `rotations` unchanged
void smooth_rotations(const FacesRef& F, const VerticesRef& source, double length, PoissonSolver solver,
                      FaceRotations& rotations);

}  // namespace meshmorph::detail
