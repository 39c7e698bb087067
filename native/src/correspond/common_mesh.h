#pragma once
// The common triangulation T while it is built: one connectivity with an embedding in each input's
// parameter domain (a in the source's, b in the target's). It only ever splits edges and faces, at
// points where both embeddings stay positive.

#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "meshmorph/types.h"

namespace meshmorph::correspond {

using Vec3 = Eigen::Vector3d;
using Face = std::array<int, 3>;

struct CommonMesh {
  bool sphere = true;       // the domain: unit sphere, or the unit disk in the xy plane
  std::vector<Face> faces;  // counter-clockwise seen from outside, like the inputs
  std::vector<Vec3> a;      // embedding in the source's domain (the source map, refined)
  std::vector<Vec3> b;      // embedding in the target's domain
  std::vector<char> rim;    // disk: the vertex lies on the boundary circle (in both embeddings)

  int vertices() const { return static_cast<int>(a.size()); }
};

// The faces on each side of every edge of T (-1 where there is none: the disk's rim). An open-addressing
// table (linear probing, at most half full): it is built once per refinement round and asked on every
// split, flip and collapse, where a node-based map spent most of its time allocating.
class EdgeFaces {
 public:
  explicit EdgeFaces(const std::vector<Face>& faces);
  std::array<int, 2> of(int u, int v) const;
  void set(int u, int v, int old_face, int new_face);  // old_face -1: add new_face

 private:
  struct Slot {
    long long key = -1;  // -1: empty
    std::array<int, 2> faces{-1, -1};
  };
  std::size_t home(long long key) const;
  std::size_t find(long long key) const;  // the key's slot, or the empty slot where it would go
  void grow();
  void erase_at(std::size_t slot);
  std::vector<Slot> slots_;
  std::size_t used_ = 0;
};

// The point half way along the edge (p, q) in a domain: the chord's midpoint, projected back onto the
// sphere, or onto the circle for a rim edge of the disk. Splitting a positive triangle there leaves
// two positive ones (on the sphere det(p, m, r) = det(p, q, r) / |p + q|).
Vec3 domain_midpoint(bool sphere, bool rim_edge, const Vec3& p, const Vec3& q);

// Whether splitting (u, v) at its midpoints leaves the faces beside it positive in both embeddings by the
// exact test: true in exact arithmetic, but the rounded midpoint of a sliver's edge can fall on its
// far side.
bool midpoint_split_keeps_positive(const CommonMesh& T, const EdgeFaces& edges, int u, int v);

// The same for a split of (u, v) at given points (a in T.a's domain, b in T.b's), and of face f at a
// point inside it.
bool split_keeps_positive(const CommonMesh& T, const EdgeFaces& edges, int u, int v, const Vec3& a, const Vec3& b);
bool face_split_keeps_positive(const CommonMesh& T, int f, const Vec3& a, const Vec3& b);

// Splits edge (u, v) and the faces on both sides of it at its midpoint in both embeddings.
// @return the new vertex; the faces split keep their index for the half at u, the half at v is new
int split_edge(CommonMesh& T, EdgeFaces& edges, int u, int v);

// The corners of `face`, which has edge (u, v) either way round: {p, q, w}, with p -> q that edge in
// the face's own direction and w the corner across it.
std::array<int, 3> corners_around_edge(const Face& face, int u, int v);

// The same at a given point of the edge, with the new vertex's positions given: for inserting a point
// that lies on an edge. The caller checks the orientations.
int split_edge_at(CommonMesh& T, EdgeFaces& edges, int u, int v, const Vec3& a, const Vec3& b);

// Splits face f 1-to-3 at a new vertex with the given positions (a point strictly inside it).
int split_face_at(CommonMesh& T, EdgeFaces& edges, int f, const Vec3& a, const Vec3& b);

// The two faces beside the interior edge (u, v) with their third corners: faces[0] = (u, v, w) and
// faces[1] = (v, u, z) in their own orientation; false for a rim edge or an edge not in T.
struct EdgeQuad {
  int faces[2];
  int w, z;
};
bool edge_quad(const CommonMesh& T, const EdgeFaces& edges, int u, int v, EdgeQuad& quad);

// Replaces the edge (u, v) by (w, z) where that keeps both embeddings positive (exact test), makes no
// face detail::flat_up_to_rounding, and (w, z) is not an edge already; the two faces keep their indices. Returns
// whether it flipped.
bool flip_edge(CommonMesh& T, EdgeFaces& edges, int u, int v);

// Positions and faces as the library's row-major arrays (for the point locator and the results).
MatrixX3d rows_of(const std::vector<Vec3>& points);
MatrixX3i rows_of(const std::vector<Face>& faces);

// Whether every face is positive in the embedding (exact predicates; detail/orientation.h).
bool all_positive(const CommonMesh& T, const std::vector<Vec3>& embedding);

}  // namespace meshmorph::correspond
