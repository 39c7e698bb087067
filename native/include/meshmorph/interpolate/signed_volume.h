#pragma once

#include "meshmorph/types.h"

namespace meshmorph {

// The volume a closed, consistently oriented triangle mesh encloses: the sum over faces of the signed
// tetrahedra (origin, a, b, c), each a . (b x c) / 6. Positive when the faces are counter-clockwise
// seen from outside; independent of the origin only for a closed mesh (on an open one it is the
// volume of the cone from the origin, and moves with it).
// @param[in] V  #V by 3 vertex positions
// @param[in] F  #F by 3 triangles
// @return the signed volume, in V's units cubed
double signed_volume(const VerticesRef& V, const FacesRef& F);

}  // namespace meshmorph
