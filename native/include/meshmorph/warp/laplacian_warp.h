#pragma once

#include <vector>

#include "meshmorph/types.h"

namespace meshmorph {

// The Laplacian deformations the thesis compares with the RBF warp (§V.2.5, §V.4). All three keep the
// Laplacian coordinates delta = L P of the input (V.3, V.12) as well as they can while the handles move.
enum class LaplacianVariant {
  // Uniform Laplacian L = I - D^-1 A (V.5), handles as soft constraints of weight omega (V.15), solved
  // in the least-squares sense (V.16) through the normal equations L^T L + omega^2 C^T C with a sparse
  // LDL^T factorization. Handles land only near their positions (the thesis's large dis).
  kClassical,
  // Uniform fixed Laplacian coordinates (UFLC): the rows of the handles are replaced by the hard
  // constraints x_c = c, so handles land exactly; the other rows keep L x = delta.
  kUflc,
  // Tangential Laplacian coordinates (TLC): as UFLC, with mean value (tangent) weights in L (V.12).
  kTlc,
};

// Deforms a triangle mesh so that its handle vertices move to the given positions.
// @param[in] P  #V by 3 positions (a planar mesh has z = 0; the solve is per coordinate, so it stays planar
//               when the handles do)
// @param[in] F  #F by 3 triangles
// @param[in] handles  distinct vertex indices that are constrained (fixed ones included, with their own
//                     positions as targets)
// @param[in] handle_positions  #handles by 3 positions the handles should reach
// @param[in] variant  which of the thesis's three methods
// @param[in] weight  omega of V.15-V.16 (kClassical only; the hard-constraint variants ignore it)
// @return #V by 3 deformed positions; with kUflc and kTlc rows of handles equal handle_positions exactly
// @throws InvalidMeshError for bad face indices, vertices in no face or degenerate corners (kTlc);
//         Error for out-of-range or repeated handles, a handle_positions of the wrong size, a weight <= 0
//         (kClassical), or a connected part of the mesh without a handle (its system would be singular)
MatrixX3d laplacian_warp(const VerticesRef& P, const FacesRef& F, const std::vector<int>& handles,
                         const VerticesRef& handle_positions, LaplacianVariant variant, double weight = 1.0);

const char* to_string(LaplacianVariant variant);  // "classical", "uflc", "tlc"

}  // namespace meshmorph
