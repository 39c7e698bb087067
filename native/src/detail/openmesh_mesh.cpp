#include "detail/openmesh_mesh.h"

#include "meshmorph/error.h"

namespace meshmorph::detail {

OmMesh to_openmesh(const VerticesRef& V, const FacesRef& F) {
  OmMesh mesh;
  mesh.reserve(V.rows(), 3 * F.rows() / 2 + 3, F.rows());
  for (Eigen::Index i = 0; i < V.rows(); ++i) mesh.add_vertex(OmMesh::Point(V(i, 0), V(i, 1), V(i, 2)));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const auto face = mesh.add_face(OpenMesh::VertexHandle(F(f, 0)), OpenMesh::VertexHandle(F(f, 1)),
                                    OpenMesh::VertexHandle(F(f, 2)));
    MESHMORPH_REQUIRE(face.is_valid(), InvalidMeshError, "face ", f, " (", F(f, 0), ", ", F(f, 1), ", ", F(f, 2),
                      ") cannot be added to a manifold mesh");
  }
  return mesh;
}

TriangleMesh from_openmesh(const OmMesh& mesh, std::vector<int>* kept) {
  std::vector<int> new_index(mesh.n_vertices(), -1);
  std::vector<int> old_index;
  old_index.reserve(mesh.n_vertices());
  for (const auto v : mesh.vertices()) {  // skips deleted vertices
    new_index[v.idx()] = static_cast<int>(old_index.size());
    old_index.push_back(v.idx());
  }
  TriangleMesh out;
  out.V.resize(static_cast<Eigen::Index>(old_index.size()), 3);
  for (std::size_t i = 0; i < old_index.size(); ++i) {
    const auto& p = mesh.point(OpenMesh::VertexHandle(old_index[i]));
    out.V.row(static_cast<Eigen::Index>(i)) << p[0], p[1], p[2];
  }
  std::vector<int> corners;
  corners.reserve(3 * mesh.n_faces());
  for (const auto f : mesh.faces()) {
    for (const auto v : f.vertices()) corners.push_back(new_index[v.idx()]);
  }
  out.F = Eigen::Map<const MatrixX3i>(corners.data(), static_cast<Eigen::Index>(corners.size() / 3), 3);
  if (kept) *kept = std::move(old_index);
  return out;
}

}  // namespace meshmorph::detail
