#pragma once
// Walks along a segment of a parameter domain across the faces of one input's map (the straight
// walk): the input's faces crossed by an edge of T, and where. The lifting of T onto that input
// is piecewise linear between these crossings, which is what makes its error checkable exactly.

#include <vector>

#include "meshmorph/metamesh/locate_points.h"
#include "meshmorph/metamesh/surface_distance.h"
#include "meshmorph/types.h"

namespace meshmorph::correspond {

using Vec3 = Eigen::Vector3d;

// One input: its surface V, its map S (an embedding of its faces F in the domain), with the faces'
// neighbours and a point locator.
class InputMap {
 public:
  InputMap(const VerticesRef& V, const VerticesRef& S, const FacesRef& F, bool sphere);

  // The point of the input's surface at domain point q, starting the search at face `hint`.
  SurfacePoint locate(const Vec3& q, int hint = -1) const {
    return locator_.locate(to_map(q), hint < 0 ? 0 : hint);
  }
  // The disk's domain for T is the unit disk, the input's map fills the polygon of its rim vertices
  // inscribed in the circle. These two carry points between them by stretching each ray from the
  // centre (a bijection, the identity on the sphere): to_map(q) = q rho(angle), rho the polygon's
  // radius at that angle; from_map inverts it.
  Vec3 to_map(const Vec3& q) const;
  Vec3 from_map(const Vec3& p) const;
  Vec3 lift(const SurfacePoint& p) const;
  const Vec3& normal(int face) const { return surface_.normal(face); }  // unit, on its surface
  // The input's surface in 3D, for the face closest to a point (as the fidelity measure finds it).
  const SurfaceDistanceField& surface() const { return surface_; }

  // Every crossing of the segment from p (in face `from`) to q with the map's edges: the surface point
  // there and the fraction mu in [0, 1] of the way along the chord from p to q (whose central
  // projection, on the sphere, is the segment). Returns false where the walk gave up (step bound).
  struct Crossing {
    Vec3 position;  // on the input surface
    double mu;
    int face_before, face_after;  // input faces on either side; -1 beyond the rim
  };
  bool crossings(const Vec3& p, int from, const Vec3& q, std::vector<Crossing>& out) const;

  const MatrixX3d& V() const { return V_; }
  const MatrixX3d& S() const { return S_; }
  const MatrixX3i& F() const { return F_; }
  bool sphere() const { return sphere_; }

 private:
  MatrixX3d V_, S_;
  MatrixX3i F_;
  bool sphere_;
  PointLocator locator_;
  SurfaceDistanceField surface_;
  std::vector<int> across_;  // 3 * f + k: the face across edge (corner k, corner k + 1) of face f, or -1
  std::vector<std::pair<double, int>> rim_;  // disk: (angle, vertex) of the rim vertices, by angle
  double polygon_radius(const Vec3& direction) const;
};

}  // namespace meshmorph::correspond
