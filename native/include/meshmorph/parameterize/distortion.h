#pragma once

#include "meshmorph/parameterize/disk_map.h"
#include "meshmorph/types.h"

namespace meshmorph {

// The thesis's planar distortion measures (IV.47-49), 3D mesh against its disk map.
struct DiskDistortion {
  double angle = 0;   // D_A: sum over corners of ((alpha_3D - alpha_uv) / alpha_uv)^2; crushed triangles dominate it
  double area = 0;    // D_S: sum over faces of (A_3D / total_3D - A_uv / total_uv)^2
  double length = 0;  // D_L, squared form: sum over vertices and their edges of (l_ij / sum_k l_ik, 3D - uv)^2.
                      // IV.49 as printed has no square and sums to exactly 0, since both ratios sum to 1.
};

// The thesis's spherical distortion measures (IV.64-65) [Yos04], 3D mesh against its sphere map; the
// sphere side uses the flat triangles between the mapped points.
struct SphereDistortion {
  double angle = 0;  // AD: mean over corners of |alpha_3D - alpha_sphere| (radians)
  double area = 0;   // SD: sum over faces of |A_3D / total_3D - A_sphere / total_sphere|
};

// @param[in] V   #V by 3 positions;  F  #F by 3 triangles;  uv  #V by 2 disk coordinates
DiskDistortion disk_distortion(const VerticesRef& V, const FacesRef& F, const Eigen::Ref<const MatrixX2d>& uv);
// @param[in] V   #V by 3 positions;  F  #F by 3 triangles;  S  #V by 3 points on the unit sphere
SphereDistortion sphere_distortion(const VerticesRef& V, const FacesRef& F, const VerticesRef& S);

}  // namespace meshmorph
