#pragma once

#include "meshmorph/types.h"

namespace meshmorph {

// Distances from sample points to a triangle mesh's surface (the closest point on any face).
struct SurfaceDistance {
  double max = 0;
  double mean = 0;
};

// One side: from the points P to the surface (V, F), through a uniform grid over the faces.
SurfaceDistance distance_to_surface(const VerticesRef& P, const VerticesRef& V, const FacesRef& F);

// Two-sided Hausdorff distance between two surfaces, sampled at their vertices and face centroids, in
// percent of the bounding-box diagonal of B (the reference shape).
double hausdorff_percent(const VerticesRef& VA, const FacesRef& FA, const VerticesRef& VB, const FacesRef& FB);

}  // namespace meshmorph
