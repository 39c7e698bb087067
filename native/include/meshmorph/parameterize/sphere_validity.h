#pragma once

#include "meshmorph/types.h"

namespace meshmorph {

// Whether points on the unit sphere with the mesh's faces form an embedding (thesis IV.1 on the
// sphere): every face keeps its orientation, det(p0, p1, p2) > 0, and the signed spherical areas add
// up to 4*pi, i.e. the map covers the sphere exactly once.
struct SphereValidity {
  std::size_t flipped_faces = 0;     // det < 0
  std::size_t degenerate_faces = 0;  // |det| tiny against the edge lengths (sine of an angle below 1e-12)
  double total_signed_area = 0;      // sum of signed spherical triangle areas; 4*pi for an embedding
  bool valid() const;
};

// @param[in] S  #V by 3 points on the unit sphere
// @param[in] F  #F by 3 triangles, counter-clockwise seen from outside
SphereValidity check_sphere_embedding(const VerticesRef& S, const FacesRef& F);

}  // namespace meshmorph
