#pragma once
// Where a point of the common domain lies on the source mesh (thesis VI.1): through the source's
// aligned map, and, for a point on the rim of a disk, along the source's rim at the same angle, so
// that the metamesh's boundary lies on the source's boundary at t = 0. (The two maps' rims are
// different polygons inscribed in the circle; locating a rim point of the target's polygon inside the
// source's map would put it slightly inside the source, or outside it.)

#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "meshmorph/metamesh/locate_points.h"
#include "meshmorph/types.h"
#include "meshmorph/warp/align_features.h"

namespace meshmorph::detail {

class SourceLookup {
 public:
  // @param[in] Vs, Fs  the source mesh; Ss its aligned map (all three must outlive this object)
  SourceLookup(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Ss, WarpDomain domain);

  // @param[in] q        a point of the domain
  // @param[in] on_rim   whether q is on the rim of the disk (ignored on the sphere)
  SurfacePoint locate(const Eigen::Vector3d& q, bool on_rim) const;
  Eigen::Vector3d position(const Eigen::Vector3d& q, bool on_rim) const;

 private:
  struct RimVertex {
    double angle;
    int vertex;
  };
  SurfacePoint locate_on_rim(const Eigen::Vector3d& q) const;

  VerticesRef Vs_;
  FacesRef Fs_;
  WarpDomain domain_;
  PointLocator in_map_;
  std::vector<RimVertex> rim_;                      // the source's boundary vertices by angle on the disk
  std::unordered_map<long long, int> rim_face_;     // the face of each boundary edge
};

}  // namespace meshmorph::detail
