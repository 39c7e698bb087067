#pragma once
// As-rigid-as-possible in-betweens of one mesh in two shapes (the morph's t = 0 and t = 1), in the
// gradient domain: each face's deformation gradient A = R S (polar decomposition) is interpolated as
// G(t) = R(t) ((1 - t) I + t S) with R(t) = exp(t log R), and the vertices at t are the least-squares
// (Poisson) fit of those gradients (Alexa et al. 2000; Xu et al. 2005). The rotation logs are made
// consistent over the face adjacency, so that a limb turning by more than 180 degrees does not flip
// (Kircher and Garland 2008; Baek et al. 2015), and then smoothed over the surface (rotation_smoothing),
// R becoming the smoothed rotation and S the rest of A. By default each closed piece is then scaled about its
// centroid so that it encloses the blend of the two end volumes (see keep_blended_volume).

#include <functional>
#include <memory>

#include <Eigen/Core>

#include "meshmorph/types.h"

namespace meshmorph {

enum class PoissonSolver {
  kSimplicialLDLT,  // Eigen's own sparse LDL^T: the default, faster to factorize and as fast per frame
  kCholmod,         // SuiteSparse's supernodal Cholesky, only with the CMake option MESHMORPH_CHOLMOD
};

struct ArapInterpolationOptions {
  // The rotation of the first face visited is taken on the 2 pi k branch nearest this axis-angle
  // vector (radians). The two ends alone cannot tell a rigid turn by 270 degrees from one by -90; the
  // default (zero) takes the shortest. Every other face follows its neighbour's branch.
  Eigen::Vector3d rotation_hint = Eigen::Vector3d::Zero();
  // The rotation field is smoothed over this length (a fraction of the source's bounding-box diagonal)
  // before it is interpolated, and the rest of each face's gradient is blended linearly. Per-face
  // rotations between real shapes are noisy, and interpolating them one by one crumples the in-betweens
  // (see src/interpolate/smooth_rotations.h); at a tenth of the diagonal the turns of whole limbs are
  // kept. 0 interpolates each face's own rotation.
  double rotation_smoothing = 0.1;
  // Faces whose source area is below this fraction of the squared bounding-box diagonal carry no
  // gradient (their cotangent weights would be infinite); their vertices follow their other faces.
  double degenerate_area = 1e-14;
  PoissonSolver solver = PoissonSolver::kSimplicialLDLT;  // kCholmod falls back to it when not built in
  // Scale each closed piece uniformly about its centroid so that its signed volume at t is
  // (1 - t) V0 + t V1. The fit keeps each face's shape but not the enclosed volume (it overshoots by up
  // to 7 % on real pairs, and cannot follow the blend even for a uniform scale s, which it
  // interpolates as (1 - t) + t s); a uniform scale changes no angle, rotation or intersection and is
  // 1 at both ends. Pieces with a boundary (a disk encloses no volume) and frames whose volume has the
  // other sign than the blend are left as solved.
  bool keep_blended_volume = true;
  // Called with the fraction of the precomputation done; returning false cancels (CancelledError).
  std::function<bool(double)> progress;
};

// The precomputed interpolation: per-face rotations and stretches, and one factorized sparse system
// (the cotangent Laplacian of the source with one vertex per connected piece held), so that each
// frame costs one assembly of the right-hand side and one back-substitution for the three coordinates.
class ArapInterpolator {
 public:
  // @param[in] F       #F by 3 triangles (closed or open, any number of pieces; zero-area faces allowed)
  // @param[in] source  #V by 3 vertex positions at t = 0
  // @param[in] target  #V by 3 vertex positions at t = 1, in the same vertex order
  // @throws InvalidMeshError (shapes, indices, non-finite coordinates), CancelledError
  ArapInterpolator(const FacesRef& F, const VerticesRef& source, const VerticesRef& target,
                   const ArapInterpolationOptions& options = {});
  ~ArapInterpolator();
  ArapInterpolator(ArapInterpolator&&) noexcept;
  ArapInterpolator& operator=(ArapInterpolator&&) noexcept;

  // #V by 3 positions at t: exactly `source` at t = 0 and `target` at t = 1, continuous with them in
  // between. Each piece's centroid (vertices weighted by their mean source/target area) follows the
  // linear blend of its two end centroids; with keep_blended_volume, each closed piece's volume
  // follows the blend of its two end volumes. t outside [0, 1] extrapolates. Thread-safe (const).
  MatrixX3d at(double t) const;

  // The solver the factorization used (kSimplicialLDLT when CHOLMOD was asked for but not built in).
  PoissonSolver solver() const;
  // Seconds spent in analysing and factorizing the sparse system.
  double factorization_seconds() const;
  // Faces that carry no gradient (zero or nearly zero source area).
  int degenerate_faces() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace meshmorph
