#pragma once
// The rim of a disk map: its boundary vertices in order around the centre, as a star-shaped polygon
// inscribed in the unit circle. The two inputs' rims are different polygons; the metamesh maps one
// onto the other along rays from the centre.

#include <vector>

#include <Eigen/Core>

#include "meshmorph/types.h"

namespace meshmorph::detail {

class RimPolygon {
 public:
  // @param[in] S  #V by 3 disk map ((u, v, 0) rows); F its faces. Copies what it needs.
  RimPolygon(const VerticesRef& S, const FacesRef& F);

  bool empty() const { return rim_.size() < 3; }

  // Where the ray from the centre at `angle` crosses the rim: the edge from rim vertex `from` to `to`
  // (input indices), the fraction s along it, and the distance from the centre.
  struct Crossing {
    int from = -1, to = -1;
    double s = 0, radius = 1;
  };
  Crossing crossing(double angle) const;

  // The rim's vertices (input indices), by angle.
  std::vector<int> vertices() const;

 private:
  struct RimVertex {
    double angle;
    int vertex;
    Eigen::Vector2d uv;
  };
  std::vector<RimVertex> rim_;  // by angle
};

double angle_on_disk(const Eigen::Vector3d& q);

}  // namespace meshmorph::detail
