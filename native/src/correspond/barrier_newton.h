#pragma once
// Projected Newton on the embedding b of the common triangulation: the symmetric Dirichlet energy of
// every face's map from its a-triangle to its b-triangle (a barrier against degenerating; on the sphere
// both triangles taken in the plane touching it at their centre, see barrier_newton.cpp), plus a
// quadratic pull of free landmark vertices toward their goals. Each vertex moves in its tangent
// plane (sphere: then back onto the sphere; disk: in the plane, rim vertices along the circle), and a
// step is taken only where every face stays positive by the exact orientation test, so no step
// ever folds the embedding.

#include <functional>
#include <vector>

#include <memory>

#include "correspond/common_mesh.h"
#include "correspond/symmetric_dirichlet.h"

namespace meshmorph::correspond {

// A vertex pulled toward a goal in the target's domain: weight * |b - goal|^2.
struct Pull {
  int vertex = -1;
  Vec3 goal;
  double weight = 0;
};

struct NewtonStep {
  double energy_before = 0, energy_after = 0;
  double step = 0;  // the line search's fraction of the Newton step; 0: no progress possible
};

class InputMap;

// A term on the surfaces: each face's symmetric Dirichlet from its triangle lifted onto the source
// (fixed: `references`) to its triangle lifted onto the target through T.b (the corners' points on
// the target's surface, times `scale`), weighted by `weight`; the domain term is weighted by
// `domain_weight` beside it and keeps its barrier. A face whose reference has no area is left out.
struct SurfaceTerm {
  const InputMap* target = nullptr;
  std::vector<ReferenceTriangle> references;
  double scale = 1, weight = 1, domain_weight = 1;
};

class BarrierNewton {
 public:
  // @param[in] reference  per vertex of T: the positions whose triangles the energy compares T.b's with
  //                       (T.a for the map's distortion, or T.b itself for one step of a larger motion)
  // @param[in] held       per vertex: 1 where it does not move (a landmark that arrived)
  // @param[in] surface    where given, the energy is the surface term beside the domain's (SurfaceTerm)
  BarrierNewton(const CommonMesh& T, const std::vector<Vec3>& reference, const std::vector<char>& held,
                const SurfaceTerm* surface = nullptr);
  ~BarrierNewton();

  // The energy of an embedding of T (+infinity when a face has no area).
  double energy(const CommonMesh& T, const std::vector<Vec3>& b, const std::vector<Pull>& pulls) const;
  // One damped Newton step on T.b.
  NewtonStep step(CommonMesh& T, const std::vector<Pull>& pulls) const;
  // The reference's total area (of its flat triangles).
  double reference_area() const { return reference_area_; }

 private:
  // One face's energy; on the sphere measured in its tangent plane at `centre` (its corners' own when null).
  double face_energy(std::size_t f, const Face& face, const std::vector<Vec3>& b, const Vec3* centre) const;
  double energy_with(const CommonMesh& T, const std::vector<Vec3>& b, const std::vector<Pull>& pulls,
                     const std::vector<Vec3>* centres) const;

  bool sphere_ = false;
  std::vector<int> dof_;    // first unknown of each vertex, -1 for a vertex that holds still
  std::vector<char> dofs_;  // 0, 1 (rim) or 2 unknowns per vertex
  int unknowns_ = 0;
  double reference_area_ = 0;
  std::vector<ReferenceTriangle> references_;
  std::unique_ptr<SurfaceTerm> surface_;
  mutable std::vector<int> hints_;  // per vertex: the target face its lifting was last found in
  // Every vertex of b lifted onto the target (times the scale), and where asked the derivative of its
  // lift along its unknowns (3 x 2, columns past its unknowns zero; by a difference of 1e-7).
  void lift_all(const CommonMesh& T, const std::vector<Vec3>& b, std::vector<Vec3>& x,
                std::vector<Eigen::Matrix<double, 3, 2>>* derivative) const;
  double surface_energy(const CommonMesh& T, const std::vector<Vec3>& b) const;
  struct Solver;
  std::unique_ptr<Solver> solver_;  // the factorization's symbolic part, kept across steps
};

}  // namespace meshmorph::correspond
