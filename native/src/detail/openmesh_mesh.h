#pragma once
// The one OpenMesh mesh type of the library; it never appears in a public header.

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>


#include "meshmorph/types.h"

namespace meshmorph::detail {

struct MeshTraits : public OpenMesh::DefaultTraitsDouble {
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge);
  FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
};

using OmMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

// Builds a halfedge mesh with vertex i = row i of V. Throws InvalidMeshError when OpenMesh refuses a
// face (the input must have passed validation).
OmMesh to_openmesh(const VerticesRef& V, const FacesRef& F);

// Compacts a (possibly decimated) mesh into arrays; kept[i] is the OpenMesh index of output vertex i.
TriangleMesh from_openmesh(const OmMesh& mesh, std::vector<int>* kept = nullptr);

}  // namespace meshmorph::detail
