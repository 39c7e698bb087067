#pragma once

#include <Eigen/Core>

#include "meshmorph/types.h"

namespace meshmorph {

// A similarity x -> scale * R^T (x - center) that puts a mesh in its principal frame inside the unit
// sphere (thesis §III.5 step 1). R is a proper rotation (det +1), so face orientation survives.
struct Normalization {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // mean of the vertices
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // columns: principal axes, largest variance first
  double scale = 1.0;  // 1 / (largest distance of a vertex from center)

  // @param[in] V  #V by 3 positions in the input's coordinates
  // @return #V by 3 positions in the normalized frame
  MatrixX3d apply(const VerticesRef& V) const;
  // The inverse of apply: normalized positions back to the input's coordinates.
  MatrixX3d invert(const VerticesRef& Vn) const;
};

// PCA normalization of a point set. Axis signs are fixed so that the result does not depend on the
// eigen solver: the first two axes point where the vertex distribution has its longer tail (positive
// third moment; ties broken toward the vertex farthest along the axis); the third is their cross
// product.
// @throws InvalidMeshError for no vertices, non-finite coordinates, or all vertices at one point
Normalization compute_normalization(const VerticesRef& V);

}  // namespace meshmorph
