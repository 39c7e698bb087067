#pragma once

#include <functional>
#include <limits>
#include <memory>

#include <Eigen/Core>

#include "meshmorph/types.h"

namespace meshmorph {

// Distances from sample points to a triangle mesh's surface (the closest point on any face).
struct SurfaceDistance {
  double max = 0;
  double mean = 0;
};

// The point of a surface closest to a query point, and the face it lies on (on a shared edge or
// corner, one of the faces there: the lowest-numbered among exact ties). face is -1 and distance
// infinite on a surface without faces.
struct ClosestPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  int face = -1;
  double distance = std::numeric_limits<double>::infinity();
};

// Distances from points to one triangle mesh's surface, many times: the grid over the faces is built once.
class SurfaceDistanceField {
 public:
  // @param[in] V, F  the surface (copied)
  SurfaceDistanceField(const VerticesRef& V, const FacesRef& F);
  ~SurfaceDistanceField();
  SurfaceDistanceField(SurfaceDistanceField&&) noexcept;
  SurfaceDistanceField& operator=(SurfaceDistanceField&&) noexcept;

  // The distance from p to the closest point of any face.
  double operator()(const Eigen::Vector3d& p) const;
  // The closest point of any face to p, with its face.
  ClosestPoint closest(const Eigen::Vector3d& p) const;
  // The same among the faces within `radius` of p (searching only the cells that close), and, where
  // `facing` is given, only those whose normal turns against its direction (or only the others); face
  // -1 and distance infinite where none is.
  struct Facing {
    Eigen::Vector3d direction;
    bool against;  // normal . direction < 0
  };
  ClosestPoint closest_within(const Eigen::Vector3d& p, double radius, const Facing* facing = nullptr) const;
  // The unit normal of face `face` (zero where it has no area).
  const Eigen::Vector3d& normal(int face) const;
  // Whether some face comes within `radius` of p: searches only the cells that close, and stops at
  // the first such face, so it is much cheaper than the distance where the answer is yes.
  bool within(const Eigen::Vector3d& p, double radius) const;

 private:
  struct Grid;
  MatrixX3d V_;
  MatrixX3i F_;
  std::unique_ptr<Grid> grid_;
};

// One side: from the points P to the surface (V, F), through a uniform grid over the faces.
// keep_going is polled as the points are measured; returning false cancels (CancelledError).
SurfaceDistance distance_to_surface(const VerticesRef& P, const VerticesRef& V, const FacesRef& F,
                                    const std::function<bool()>& keep_going = {});

// Two-sided Hausdorff distance between two surfaces, sampled at their vertices and face centroids, in
// percent of the bounding-box diagonal of B (the reference shape).
double hausdorff_percent(const VerticesRef& VA, const FacesRef& FA, const VerticesRef& VB, const FacesRef& FB,
                         const std::function<bool()>& keep_going = {});

}  // namespace meshmorph
