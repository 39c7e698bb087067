#pragma once

#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "meshmorph/types.h"
#include "meshmorph/warp/align_features.h"

namespace meshmorph {

// Where a point lies on a parametric mesh: a face and barycentric coordinates in it (they sum to 1
// and are all >= 0 up to rounding). The metamesh records this per input, as geometry-central's
// common-subdivision points do.
struct SurfacePoint {
  int face = -1;
  Eigen::Vector3d bary = Eigen::Vector3d::Zero();
};

// Locates points in one map, many times: the uniform grid over the faces' bounds is built once, when
// a point is first located without a hint or its walk fails. locate() may be called from many threads.
class PointLocator {
 public:
  // @param[in] S  #V by 3 map: unit-sphere points, or (u, v, 0) in the disk; must be an embedding
  // @param[in] F  #F by 3 faces (at least one); both are copied
  PointLocator(const VerticesRef& S, const FacesRef& F, WarpDomain domain);
  ~PointLocator();
  PointLocator(PointLocator&&) noexcept;
  PointLocator& operator=(PointLocator&&) noexcept;

  // The face holding q and q's barycentric coordinates in it; a point in no face (outside the disk,
  // or lost to rounding on an edge) gets the face whose coordinates are least negative, clamped onto it.
  SurfacePoint locate(const Eigen::Vector3d& q) const;
  // The same, starting with a walk across the faces from face `hint` (where a point near q was
  // found): a few faces instead of a cell's list where q is near the hint, the grid otherwise.
  SurfacePoint locate(const Eigen::Vector3d& q, int hint) const;
  // Builds the grid now rather than at the first point that needs it (a caller that polls for a
  // cancel can then poll between the two).
  void build_grid() const { built_grid(); }

 private:
  bool walk(const Eigen::Vector3d& q, int from, SurfacePoint& found) const;

  struct Grid;
  const Grid& built_grid() const;  // grid_, its faces listed once
  MatrixX3d S_;
  MatrixX3i F_;
  WarpDomain domain_;
  std::vector<int> across_;  // 3 * f + k: the face across edge k (corner k to k + 1) of face f, or -1
  std::unique_ptr<Grid> grid_;
};

// Locates each query point in the map (thesis §VI.3: point in triangle in the plane, VI.8-9; the ray
// from the centre through the point against the flat triangle on the sphere, VI.10-16) through a
// uniform grid over the faces' bounds, never a scan of all faces.
// @param[in] S       #V by 3 map: unit-sphere points, or (u, v, 0) in the disk; must be an embedding
// @param[in] F       #F by 3 faces
// @param[in] Q       #Q by 3 points in the same domain
// @return #Q surface points; a point in no face (outside the disk, or lost to rounding on an edge)
//         gets the face whose barycentric coordinates are least negative, clamped onto it
// keep_going is polled as the points are located; returning false cancels (CancelledError).
std::vector<SurfacePoint> locate_points(const VerticesRef& S, const FacesRef& F, const VerticesRef& Q,
                                        WarpDomain domain, const std::function<bool()>& keep_going = {});

// Barycentric coordinates of q against the triangle (a, b, c): in the plane, or on the sphere of the
// point where the ray from the centre through q meets the triangle's plane (VI.10-16). They sum to 1;
// all are >= 0 exactly when q lies in the (spherical) triangle.
Eigen::Vector3d barycentric(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                            const Eigen::Vector3d& q, WarpDomain domain);

// Positions on the 3D mesh: sum_k bary_k * V(F(face, k)) (VI.1).
MatrixX3d interpolate_positions(const VerticesRef& V, const FacesRef& F, const std::vector<SurfacePoint>& points);

}  // namespace meshmorph
