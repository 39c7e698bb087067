#pragma once
// Per-face deformation gradients between two shapes of one mesh, split into rotation and stretch, with
// rotation logs chosen consistently over the face adjacency.

#include <vector>

#include <Eigen/Core>

#include "meshmorph/types.h"

namespace meshmorph::detail {

struct FaceRotations {
  // Per face: A = R S, where A is the gradient that maps the source triangle (its two edges from corner 0
  // and its unit normal) onto the target one and R = exp([log_rotation]x). From face_rotations, R S is
  // the polar decomposition (S symmetric, mapping the source plane to itself); after smooth_rotations, R
  // is the smoothed rotation and S = R^T A the rest. Faces marked in `skipped` hold identity values.
  std::vector<Eigen::Matrix3d> stretch;
  std::vector<Eigen::Vector3d> log_rotation;  // axis * angle, angle unbounded (branch chosen by propagation)
  std::vector<char> skipped;                  // source area below the threshold: no gradient
  int skipped_count = 0;
  std::vector<std::vector<int>> neighbours;   // face_neighbours(F, skipped)
};

// @param[in] F          #F by 3 triangles
// @param[in] source     #V by 3 positions at t = 0
// @param[in] target     #V by 3 positions at t = 1
// @param[in] min_area   faces of smaller source area are skipped
// @param[in] hint       axis-angle vector that each edge-connected piece's first face takes its
//   branch nearest to; the rest, breadth first, the mean of their neighbours placed before them
FaceRotations face_rotations(const FacesRef& F, const VerticesRef& source, const VerticesRef& target, double min_area,
                             const Eigen::Vector3d& hint);

// Per face not skipped: the faces across its edges that are not skipped either (all of them at a
// non-manifold edge).
std::vector<std::vector<int>> face_neighbours(const FacesRef& F, const std::vector<char>& skipped);

// The axis-angle vector equivalent to `log` (same rotation: angle changed by a multiple of 2 pi along
// its axis) that lies nearest to `reference`.
Eigen::Vector3d nearest_branch(const Eigen::Vector3d& log, const Eigen::Vector3d& reference);

}  // namespace meshmorph::detail
