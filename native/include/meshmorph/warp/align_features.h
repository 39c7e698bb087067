#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshmorph/types.h"
#include "meshmorph/warp/radial_basis.h"

namespace meshmorph {

// A user's correspondence: vertex `source` of the source mesh belongs with vertex `target` of the
// target mesh (file or Blender vertex order), e.g. snout <-> snout.
struct FeaturePair {
  int source = -1;
  int target = -1;
  std::string name;  // for messages; "pair k" when empty
};

enum class WarpDomain { kSphere, kDisk };

struct AlignOptions {
  RadialBasis basis = RadialBasis::kCtpsC2a;  // thesis §V.5
  // In the domain's units (chord length on the unit sphere, the unit disk's radius). Measured on cow and
  // triceratops with 7 pairs: 0.5 and 1.0 fold every step (local compression), 1.5 and 2.0 align in 15
  // steps; 2.0 keeps the worst face better (f_ss 0.016 against 0.008).
  double support_radius = 2.0;
  int steps = 15;               // equal steps (§V.5); 5, 15 and 30 all align cow and triceratops, worst f_ss alike
  int max_halvings = 16;        // a step that would fold is halved at most this many times in a row
  bool meet_at_midpoint = true;  // false: the source's features move onto the target's, which stay
  std::function<bool()> keep_going;  // polled before each step; returning false cancels (CancelledError)
};

// What one warp did; the thesis's measures (V.24-V.32) against the map before warping.
struct WarpReport {
  int steps = 0;           // accepted steps, halved ones included
  int halvings = 0;        // steps halved because the full step would have folded the map
  double fss_min = 1.0;    // smallest f_ss = f_size * f_shape over the faces (V.31)
  double fss_mean = 1.0;
  double dis = 0.0;        // displacement error of the controls in % of their travel (V.32)
  double largest_travel = 0.0;  // the longest distance a control moved
  double seconds = 0.0;
};

// The report as JSON, for the morph's report.json and the Python dicts: steps, halvings, fss_min,
// fss_mean, dis_percent, largest_travel, seconds.
nlohmann::json to_json(const WarpReport& report);

struct AlignResult {
  MatrixX3d source;     // the source map after warping, same rows as given
  MatrixX3d target;     // the target map after warping (unchanged when meet_at_midpoint is false)
  double landmark_gap = 0.0;  // largest distance between paired vertices after warping
  WarpReport source_report, target_report;
};

// Warps both parameterizations so that every feature pair meets (thesis §V.5): in steps, with a
// radial basis displacement field fitted to the controls' moves, reprojected onto the sphere (or
// kept in the disk, boundary on the circle) after each step, and each step checked: one that would
// fold the map is halved until it does not. At the end paired vertices coincide exactly.
// @param[in] Ps, Fs  the source map (#V by 3: unit-sphere points, or (u, v, 0)) and its faces
// @param[in] Pt, Ft  the target map and its faces
// @throws InvalidPairsError for out-of-range, repeated or antipodal pairs and for pairs that cannot
//         be aligned without folding (the message names them)
AlignResult align_features(const VerticesRef& Ps, const FacesRef& Fs, const VerticesRef& Pt, const FacesRef& Ft,
                           WarpDomain domain, const std::vector<FeaturePair>& pairs, const AlignOptions& options = {});

// Warps one map so that its control vertices reach the goal points; the building block of
// align_features, and what the thesis's test bed runs. `fixed` vertices do not move.
// @param[in] controls  vertex indices;  goals  #controls by 3 points in the domain
MatrixX3d warp_to_goals(const VerticesRef& P, const FacesRef& F, WarpDomain domain, const std::vector<int>& controls,
                        const VerticesRef& goals, const std::vector<std::string>& names, const AlignOptions& options,
                        WarpReport& report);

}  // namespace meshmorph
