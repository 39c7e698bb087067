#pragma once
// Array types at the library's boundary. Row-major, so numpy arrays pass through the bindings
// without copies.

#include <Eigen/Core>

namespace meshmorph {

// #V by 3 vertex positions.
using MatrixX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
// #F by 3 vertex indices of triangles, counter-clockwise seen from outside.
using MatrixX3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

using VerticesRef = Eigen::Ref<const MatrixX3d>;
using FacesRef = Eigen::Ref<const MatrixX3i>;

// A triangle mesh as two arrays; connectivity and geometry stay separate everywhere else.
struct TriangleMesh {
  MatrixX3d V;
  MatrixX3i F;
};

}  // namespace meshmorph
