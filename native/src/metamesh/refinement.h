#pragma once
// The pseudo-metamesh while it is refined (thesis §VI.3): the target's aligned map, its faces split
// 1-to-4 ("red"), split 1-to-3 at a sample point, and halved to close T-junctions ("green"). Every
// new vertex lies in a face of the target's map and gets its target position by interpolation in it
// (edge midpoints, VI.17), so the metamesh at t = 1 stays on the target surface.

#include <array>
#include <cstddef>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <Eigen/Core>

#include "detail/cancel_check.h"
#include "detail/edge_key.h"
#include "meshmorph/types.h"
#include "meshmorph/warp/align_features.h"

namespace meshmorph::detail {

class MetameshRefinement {
 public:
  struct Face {
    std::array<int, 3> v;
    // Halvings of the area since the target face it came from: 2 per 1-to-4 split, 1 per bisection,
    // green or blue split (whose children have at most half the area), 0 for a 1-to-3 split at a
    // sample (at most once per sample). Bounding it bounds the refinement.
    int halvings;
    std::vector<int> points;  // the sample points (rows of Q) that lie inside
    bool alive;               // false once split; split faces stay in the list, so indices are stable
    int depth() const { return (halvings + 1) / 2; }  // in 1-to-4 splits
  };

  // @param[in] St, Vt, Ft  the target's aligned map, its 3D positions and faces (copied)
  // @param[in] Q           sample points on the domain that the faces hold and hand down to their
  //                        children (copied); the caller puts them into their first faces
  MetameshRefinement(const VerticesRef& St, const VerticesRef& Vt, const FacesRef& Ft, const VerticesRef& Q,
                     WarpDomain domain);

  std::vector<Face>& faces() { return faces_; }
  const std::vector<Face>& faces() const { return faces_; }
  const std::vector<Eigen::Vector3d>& param() const { return param_; }
  const std::vector<Eigen::Vector3d>& target() const { return target_; }
  WarpDomain domain() const { return domain_; }
  // Whether vertex v lies on the rim: a boundary vertex of the target or a midpoint of a boundary edge.
  bool on_boundary(int v) const { return on_boundary_[static_cast<std::size_t>(v)] != 0; }
  bool is_boundary_edge(int a, int b) const { return boundary_edges_.count(edge_key(a, b)) > 0; }

  // Barycentric coordinates of sample p in face f.
  Eigen::Vector3d barycentric_of(std::size_t f, int p) const;

  // 1-to-4 at the edge midpoints; the children keep the face's orientation.
  void red_split(std::size_t f);

  // New rim vertices on the target's rim edges, made before any split: each at domain point q, the
  // fraction s of the way along the rim edge from target vertex `from` to `to`. Each rim face becomes
  // a fan around its inner corner. Returns the new vertices' indices in the order given.
  struct RimPoint {
    int from, to;
    double s;
    Eigen::Vector3d q;
  };
  std::vector<int> insert_on_rim(const std::vector<RimPoint>& points);

  // Halves face f at the midpoint of its edge from corner `edge` to the next (a generation deeper);
  // the neighbour across that edge is left with a T-junction until close_t_junctions.
  void bisect(std::size_t f, int edge);

  // 1-to-3 at sample p, which face f holds: a new vertex at p's place on the domain. Returns its index.
  int insert_sample(std::size_t f, int p);

  // Closes the T-junctions that splits left: a face with three split edges is split 1-to-4, one
  // with two into three ("blue": the corner between them cut off, the rest halved along the shorter
  // diagonal), one with one is halved ("green"). The thesis's closure makes no new vertex. With
  // `longest_edge` a face split on an edge other than its longest has its longest edge split too
  // (Rivara's rule), which the neighbour across it closes in turn (by calling this again): repeated
  // greens on short edges otherwise leave slivers along a long edge that no split ever reaches.
  // Rivara's extra splits are made only on faces of fewer than `max_halvings` halvings, which bounds
  // them: without that bound they went on for ever on some maps (a tetrahedron against cow).
  void close_t_junctions(bool longest_edge = false, int max_halvings = 0);

  // Refinement stops with an Error naming the metamesh stage once it would make more than `cap`
  // vertices, and polls `cancel` as it goes.
  void set_limits(std::size_t cap, const CancelCheck* cancel) { vertex_cap_ = cap, cancel_ = cancel; }
  void poll_cancel() const {
    if (cancel_) (*cancel_)();
  }

  // Live faces as an #F by 3 array.
  MatrixX3i live_faces() const;

  std::size_t red_splits() const { return red_; }
  std::size_t green_splits() const { return green_; }
  std::size_t blue_splits() const { return blue_; }

 private:
  // A new vertex's index, after checking the cap.
  int next_vertex();
  bool has_midpoint(int a, int b) const { return midpoint_.count(edge_key(a, b)) > 0; }
  int midpoint(int a, int b);
  void green_split(std::size_t f, int edge);
  void blue_split(std::size_t f, int unsplit_edge);
  // Replaces face f by the children, each holding the samples of f that lie in it.
  // `guess`, given a point's barycentric coordinates in f, names the child likely to hold it.
  template <typename Children>
  void replace(std::size_t f, const Children& children, int halvings, int (*guess)(const Eigen::Vector3d&) = nullptr);

  WarpDomain domain_;
  MatrixX3d Q_;
  std::vector<Eigen::Vector3d> param_, target_;
  std::vector<Face> faces_;
  std::unordered_map<long long, int> midpoint_;
  std::unordered_set<long long> boundary_edges_;
  std::vector<char> on_boundary_;
  std::size_t red_ = 0, green_ = 0, blue_ = 0;
  std::size_t vertex_cap_ = static_cast<std::size_t>(-1);
  const CancelCheck* cancel_ = nullptr;
};

}  // namespace meshmorph::detail
