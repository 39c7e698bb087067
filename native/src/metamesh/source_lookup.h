#pragma once
// Where a point of the common domain lies on the source mesh (thesis VI.1): through the source's
// aligned map. On the disk the two maps' rims are different polygons inscribed in the circle, so a
// point of the target's domain near the rim is first carried into the source's along its ray from
// the centre (scaled towards the ratio of the two rims' radii at its angle): rim to rim, inside to
// inside, and the identity farther in, where the aligned features are. Without
// it a rim point of the metamesh would land slightly inside the source, or outside it, where
// clamping lays faces flat along the source's rim.

#include <unordered_map>

#include <Eigen/Core>

#include "meshmorph/metamesh/locate_points.h"
#include "meshmorph/types.h"
#include "meshmorph/warp/align_features.h"
#include "metamesh/rim_polygon.h"

namespace meshmorph::detail {

class SourceLookup {
 public:
  // @param[in] Vs, Fs  the source mesh and Ss its aligned map; St, Ft the target's aligned map
  //                    (Vs and Fs must outlive this object)
  SourceLookup(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Ss, const VerticesRef& St,
               const FacesRef& Ft, WarpDomain domain);

  // A point of the source's domain in the target's, and back (the identity on the sphere; on the disk
  // the identity inside 90 % of the rim's radius).
  Eigen::Vector3d to_target_domain(const Eigen::Vector3d& q) const;
  Eigen::Vector3d to_source_domain(const Eigen::Vector3d& q) const;

  // @param[in] q       a point of the target's domain (where the metamesh lives)
  // @param[in] on_rim  whether q is on the rim of the disk: it then goes to the source's rim exactly
  // @param[in] hint    a source face near q's place (where a point nearby was found), or -1
  SurfacePoint locate(const Eigen::Vector3d& q, bool on_rim, int hint = -1) const;
  // The 3D position on the source of a point that locate found.
  Eigen::Vector3d position(const SurfacePoint& p) const;

 private:
  double radial_scale(double angle, double r) const;

  VerticesRef Vs_;
  FacesRef Fs_;
  WarpDomain domain_;
  PointLocator in_map_;
  RimPolygon source_rim_, target_rim_;
  std::unordered_map<long long, int> rim_face_;  // the source face of each rim edge
};

}  // namespace meshmorph::detail
