#pragma once
// Edge collapses for the approximation phase: vertices of T that both lifted shapes can do without
// go. Refinement inserts points where the error is largest, on each input in turn, so T ends with
// more vertices than either input needs, and the points of one input sit next to those of the other
// (needles); a collapse that keeps both shapes within their tolerances removes both.

#include <vector>

#include "correspond/approximation_phase.h"

namespace meshmorph::correspond {

struct Collapses {
  int count = 0;
  std::vector<int> vertex_map;  // old vertex -> new, -1 for one collapsed away (empty: nothing changed)
  std::vector<int> face_map;    // old face -> new, -1 for one removed
  std::vector<char> changed;    // per new face: a corner changed (its errors must be measured again)
  // Per new vertex: whether the next sweep should try it (its star changed, or its collapse waited);
  // the others would be refused again.
  std::vector<char> next_candidates;
};

// How much lifted area each surface may still lose to collapses (chords across a curved patch lie
// inside it, so most collapses shrink the shape a little, and many add up).
struct AreaBudget {
  double source = 0, target = 0;
};

// How far a sweep looks: the neighbours tried, nearest first, and the share of the shape rule below
// the new faces must keep (1: no worse shaped than v's faces or a sliver of 5 degrees).
struct CollapseReach {
  std::size_t neighbours = 2;
  double shape_share = 1.0;
};

// One sweep: each vertex v marked in `candidates` (all where it is empty) and not in `fixed` (landmarks; on the disk also the rim) is merged into
// the neighbour u nearest on the lifted surfaces (of reach.neighbours) where the edge passes the link condition, the faces
// that take v's place are positive in both domains (exact test), within both tolerances
// (patch_error), no worse shaped than v's faces or a sliver of 5 degrees (times reach.shape_share), and turn no more faces
// against an input than v's did, and lose no more area than the budget has left (those that lose least
// are made first; the budget is charged). A collapse whose v or u lies in the star of one made before
// it waits for the next sweep. T,
// both liftings and both in_T are renumbered; `fixed` too.
Collapses collapse_edges(CommonMesh& T, const ApproximatedSide& source, const ApproximatedSide& target,
                         std::vector<char>& fixed, const std::vector<char>& candidates, AreaBudget& area_budget,
                         const KeepGoing& keep_going = {}, const CollapseReach& reach = {});

}  // namespace meshmorph::correspond
