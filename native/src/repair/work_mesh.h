#pragma once
// The mesh the repair steps edit in turn, and the steps themselves (one source each). Vertices keep
// their input numbers; added ones (split copies, fill vertices) come after them, so the index map is
// only resolved once, at the end.

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include "meshmorph/repair/repair_mesh.h"

namespace meshmorph::repair {

using Face = std::array<int, 3>;

struct WorkMesh {
  std::vector<Eigen::Vector3d> V;
  std::vector<Face> F;
  std::vector<char> filled;  // per face; all 0 until fill_holes
  int inputs = 0;            // vertices 0 .. inputs-1 are the input's
  std::vector<int> origin;   // per added vertex (index - inputs): its input vertex, or -1
  std::vector<int> merged_into;  // per vertex: the vertex it became (itself unless welded or collapsed)

  int add_vertex(Eigen::Vector3d p, int input_vertex) {  // by value: p may be one of V
    V.push_back(p);
    origin.push_back(input_vertex);
    merged_into.push_back(static_cast<int>(V.size()) - 1);
    return static_cast<int>(V.size()) - 1;
  }
  int survivor(int v) const {
    while (merged_into[v] != v) v = merged_into[v];
    return v;
  }
  // Removes the faces marked in `drop` (one flag per face), keeping the order of the others.
  void remove_faces(const std::vector<char>& drop);
};

// Per face side s = 3 f + k (the edge from corner k to corner k + 1 of face f): the side of the other
// face on that edge when the edge has exactly two faces, kBoundarySide when it has one, kCrowdedSide
// when more (a non-manifold edge). One sort of the sides, no map: repairs run on every morph input.
constexpr int kBoundarySide = -1, kCrowdedSide = -2;
std::vector<int> opposite_sides(const WorkMesh& mesh);

// Twice the area is at most 1e-12 times the longest edge squared: validation's zero-area test.
bool is_zero_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// Faces with a repeated corner are removed; returns how many.
std::size_t remove_repeated_corner_faces(WorkMesh& mesh);

void weld_seams(WorkMesh& mesh, RepairReport& report);
void collapse_degenerate_faces(WorkMesh& mesh, double needle_ratio, RepairReport& report);
void split_non_manifold_vertices(WorkMesh& mesh, RepairReport& report);
void keep_largest_component(WorkMesh& mesh, bool drop_others, RepairReport& report);
// Consistent orientation per piece (the majority of each piece's faces keep theirs).
void orient_consistently(WorkMesh& mesh, RepairReport& report);
// Closed pieces with negative signed volume are flipped whole.
void orient_outward(WorkMesh& mesh, RepairReport& report);
// CGAL's hole filling (fill_holes.cpp, the one source of this folder that includes CGAL).
void fill_holes(WorkMesh& mesh, HoleFilling which, bool fair, RepairReport& report);

}  // namespace meshmorph::repair
