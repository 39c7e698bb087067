#pragma once

#include "meshmorph/types.h"

namespace meshmorph {

// Knupp's size-shape metric as the thesis uses it (V.24-V.31): per face f_ss = f_size * f_shape,
// f_size = min(tau, 1/tau) for tau = area / reference area, f_shape = sqrt(3) alpha /
// (l11 + l22 - l12) from the face's metric tensor at its first corner (1 for an equilateral face,
// 0 for a degenerate one). Faces are taken as flat triangles in 3D, so this serves the plane and the
// sphere's chords alike.
struct MeshQuality {
  double min = 1.0;
  double mean = 1.0;
};

// @param[in] reference  #V by 3 positions before the deformation;  deformed  #V by 3 after it
MeshQuality size_shape_quality(const VerticesRef& reference, const VerticesRef& deformed, const FacesRef& F);

}  // namespace meshmorph
