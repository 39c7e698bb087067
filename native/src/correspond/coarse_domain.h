#pragma once
// The map between the two domains is optimized on a coarse, well-shaped triangulation C of the domain
// (an icosphere, or rings of a disk) with the landmarks as vertices, not on the inputs' maps: those
// crowd thousands of tiny triangles at every extremity, exactly where landmarks sit, and a landmark
// that must travel a thousand times its ring's size stalls any barrier method with fixed
// connectivity. C's embedding a is the source's domain, b the target's.

#include <vector>

#include "correspond/common_mesh.h"
#include "meshmorph/metamesh/locate_points.h"

namespace meshmorph::correspond {

// An icosphere of 642 vertices, or a disk of 331 vertices on 10 rings (rim on the unit circle);
// b = a.
CommonMesh coarse_domain(bool sphere);

// Makes each point a vertex of C (moving the nearest vertex onto it where its faces stay positive,
// else splitting the face or the rim edge that holds it) and returns the vertices, in order.
// Points must be distinct; on the disk a point on the unit circle becomes a rim vertex.
std::vector<int> insert_points(CommonMesh& C, const std::vector<Vec3>& points);

// The piecewise linear map from C's a-embedding to its b-embedding (central projection on the sphere).
class DomainMap {
 public:
  explicit DomainMap(const CommonMesh& C);
  // The image of domain point p; `hint` is a face of C near p, updated to the face that held it.
  Vec3 operator()(const Vec3& p, int& hint) const;

 private:
  const CommonMesh& C_;
  PointLocator locator_;
};

}  // namespace meshmorph::correspond
