#pragma once
// Phase 3 of the common triangulation: T lifted onto each input through that input's map, refined by
// edge splits until both lifted shapes are within a tolerance of their inputs everywhere.
//
// The bound: on each face of T, the lifted face and the target surface over it are both piecewise
// linear in the domain, with breaks only at T's corners (where they agree), at the target's vertices
// inside the face and where the target's edges cross T's edges. Their largest distance is at those
// points, and each is measured; in the disk this is exact, on the sphere up to the curvature of the
// domain over one face.

#include <cstddef>
#include <functional>
#include <vector>

#include "correspond/common_mesh.h"
#include "correspond/landmark_phase.h"
#include "correspond/map_walk.h"
#include "detail/int_lists.h"

namespace meshmorph::correspond {

// Runs body(i) for i in [0, n) on the machine's cores, polling keep_going (detail::CancelCheck) so that
// a cancel need not wait for a long loop over all of T to end; throws CancelledError.
void for_each_until_cancelled(std::size_t n, const KeepGoing& keep_going, const std::function<void(std::size_t)>& body);
// The same by contiguous blocks, one per core (a block can carry state from one index to the next,
// e.g. the face the point before was found in): block(begin, end, poll), poll() now and then.
using Block = std::function<void(std::size_t begin, std::size_t end, const std::function<void()>& poll)>;
void for_blocks_until_cancelled(std::size_t n, const KeepGoing& keep_going, const Block& block);

// Where T's vertices lie on one input: a surface point and its 3D position each.
struct Lifting {
  std::vector<SurfacePoint> on;
  std::vector<Vec3> x;
};

// One input as the approximation phase holds it: T's embedding in its domain, T lifted onto it, the
// face of T holding each of its vertices, and its tolerance.
struct ApproximatedSide {
  const std::vector<Vec3>& E;
  const InputMap& input;
  Lifting& lifted;
  std::vector<int>& in_T;
  double tolerance;
};

// Per face of T (of `faces`), the input vertices in_T puts in it, in their order.
detail::IntLists held_by_faces(std::size_t faces, const std::vector<int>& in_T);

// Lifts the vertices of T that l does not hold yet through their embedding E (T.a or T.b) onto the
// input; l.on[i].face, where given, is the face its search starts from.
void lift(const CommonMesh& T, const std::vector<Vec3>& E, const InputMap& input, Lifting& l,
          const KeepGoing& keep_going = {});

// How far the lifted edge (u, v) of T (embedded by E) strays from the input surface over it: the
// largest distance at its crossings with the input's edges, and where (mu of the way from u); sampled
// where the walk through the map gave up.
struct EdgeError {
  double error = 0;
  double mu = 0;
  bool sampled = false;
};
EdgeError edge_error(bool sphere, const std::vector<Vec3>& E, const InputMap& input, const Lifting& lifted, int u,
                     int v);

// The same bound for faces not yet in T (an edge collapsed): over the input vertices
// `inside` (indices into the input, all lying in the faces' region of the domain) and the crossings
// of `new_edges`; the other edges are assumed unchanged. landed[i]: the face of `faces` holding
// inside[i]. +infinity where one of them lies in none of the faces.
double patch_error(bool sphere, const std::vector<Vec3>& E, const InputMap& input, const Lifting& lifted,
                   const std::vector<Face>& faces, const std::vector<int>& inside,
                   const std::vector<std::pair<int, int>>& new_edges, std::vector<int>& landed);

// The area of faces of T lifted onto one input.
double lifted_area(const std::vector<Face>& faces, const Lifting& l);

// Whether the lifted face (corners of T, embedded by E) faces against the input face under its centre,
// or against the input face closest to its centroid in 3D.
bool faces_against(const CommonMesh& T, const std::vector<Vec3>& E, const InputMap& input, const Lifting& lifted,
                   const Face& face);

struct RefineOptions {
  bool insert_worst_points = true;  // split at each face's worst point; false: longest-edge bisection only
  bool flips = true;                // flip toward the diagonal that follows both surfaces (edge_flips.h)
  // Once within the tolerance, this many times: edges whose collapse keeps both shapes within it go
  // (collapse_edges.h), and the faces that changed are refined again.
  int collapse_passes = 2;
  std::vector<char> fixed;  // vertices that never move: the landmarks
  // At the end, flip the edges of faces that face against an input where fewer then do (edge_flips.h).
  // Before those flips, collapse corners of faces that face against an input (collapse_edges.h).
  bool collapse_against = true;
  bool split_caps = true;  // split caps facing against an input at the end, before those collapses
  bool flip_faces_against = true;
  // Then, while the shapes' mean distance from their inputs is over this share of the tolerance, the
  // faces holding most of it are split, up to 0.95 times both inputs' vertex count together. Issue 11
  // asks for a mean of 0.02 % of the diagonal beside the 0.25 % bound. The estimate, at the inputs'
  // vertices along the maps, runs about 2.6 times the dense measure (closest points, both ways), so
  // 0.16 of 0.25 % lands near 0.015 %; on the 11 example sets 16 of 22 ends come within 0.02 % (the
  // others stopped by the vertex bound) at 1.8 times the vertices and 1.2 times the time.
  double mean_share = 0.16;
};

// Refines T until every face is within its tolerance of both inputs by the bound above (in each
// input's units) and faces the same way as each input under its centre, or T reaches `max_vertices`.
// The report's errors are in the inputs' units until the caller scales them. Collapses renumber T's
// vertices: vertex_map, where given, receives each original vertex's new number (-1: collapsed).
ApproximationReport refine_onto_both(CommonMesh& T, const InputMap& source, const InputMap& target,
                                     double source_tolerance, double target_tolerance, int max_vertices,
                                     Lifting& on_source, Lifting& on_target, const KeepGoing& keep_going,
                                     const RefineOptions& options = {}, std::vector<int>* vertex_map = nullptr);

}  // namespace meshmorph::correspond
