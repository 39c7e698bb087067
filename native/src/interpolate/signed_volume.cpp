#include "meshmorph/interpolate/signed_volume.h"

#include <Eigen/Geometry>

#include "meshmorph/error.h"

namespace meshmorph {

double signed_volume(const VerticesRef& V, const FacesRef& F) {
  MESHMORPH_REQUIRE(F.size() == 0 || (F.minCoeff() >= 0 && F.maxCoeff() < V.rows()), InvalidMeshError,
                    "signed_volume: a face refers to a vertex beyond the ", V.rows(), " given");
  // Measured about the first vertex rather than the origin: the same sum on a closed mesh, with far less
  // cancellation when the mesh lies far from the origin.
  const Eigen::RowVector3d o = V.rows() ? Eigen::RowVector3d(V.row(0)) : Eigen::RowVector3d::Zero();
  double six_volume = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = (V.row(F(f, 0)) - o).transpose();
    const Eigen::Vector3d b = (V.row(F(f, 1)) - o).transpose();
    const Eigen::Vector3d c = (V.row(F(f, 2)) - o).transpose();
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

}  // namespace meshmorph
