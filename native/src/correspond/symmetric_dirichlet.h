#pragma once
// The symmetric Dirichlet energy of the affine map from a reference triangle to a triangle in 3D
// (a chord triangle of the sphere, or a triangle in the disk's plane):
//   E = A_ref * (|J|_F^2 + |J^-1|_F^2),
// 4 * A_ref for a rotation, growing without bound as the image degenerates, which makes it the
// barrier that keeps the common triangulation's triangles from collapsing.

#include <Eigen/Core>

namespace meshmorph::correspond {

// What the energy needs of a reference triangle, made once: its area and M = R^-1 R^-T for its edge
// matrix R in a frame of its own plane, so that |J|_F^2 = tr(E^T E M) for the image's edges E.
struct ReferenceTriangle {
  double area = 0;
  Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
};

// @param[in] a0, a1, a2  the reference triangle's corners (non-degenerate)
ReferenceTriangle make_reference(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& a2);

// The energy of the image (b0, b1, b2); +infinity where the image has no area.
double symmetric_dirichlet(const ReferenceTriangle& ref, const Eigen::Vector3d& b0, const Eigen::Vector3d& b1,
                           const Eigen::Vector3d& b2);

// The energy with its gradient and Hessian with respect to the 9 image coordinates (b0, b1, b2).
// Returns false (and leaves g, H alone) where the image has no area.
bool symmetric_dirichlet(const ReferenceTriangle& ref, const Eigen::Vector3d& b0, const Eigen::Vector3d& b1,
                         const Eigen::Vector3d& b2, double& energy, Eigen::Matrix<double, 9, 1>& g,
                         Eigen::Matrix<double, 9, 9>& H);

}  // namespace meshmorph::correspond
