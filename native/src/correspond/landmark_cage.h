#pragma once
// A proposal for the landmark phase that cannot tangle, for the sphere: the landmarks' convex hull cuts
// the sphere into spherical triangles (the cage); where the same triangles, with every landmark at its
// goal, are still all positive and cover the sphere once, mapping each triangle onto its partner by
// barycentric coordinates (of the central projection) is a homeomorphism of the sphere that carries
// every landmark exactly onto its goal. It squeezes or stretches whole regions linearly, where the
// thesis's RBF field bends the domain until it folds (landmarks whose goals lie close together, as on a
// cone's crowded map). Inconsistent or degenerate sets (landmarks on one great circle, or in one
// hemisphere without a cage around the far side) give no cage; the caller falls back on the RBF field.

#include <array>
#include <optional>
#include <vector>

#include "correspond/common_mesh.h"

namespace meshmorph::correspond {

class LandmarkCage {
 public:
  // @param[in] from, to  unit vectors, from[k] to be carried onto to[k]
  // @return no cage where the hull of `from` is degenerate or its triangles fold at `to`
  static std::optional<LandmarkCage> build(const std::vector<Vec3>& from, const std::vector<Vec3>& to);

  // The image of the unit vector p.
  Vec3 operator()(const Vec3& p) const;

  // The cage's triangles, as indices into `from` (counter-clockwise seen from outside). Each is mapped
  // linearly, so a triangulation whose every face lies inside one of them maps without a fold.
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }

 private:
  std::vector<Vec3> from_, to_;
  std::vector<std::array<int, 3>> triangles_;  // counter-clockwise seen from outside
};

}  // namespace meshmorph::correspond
