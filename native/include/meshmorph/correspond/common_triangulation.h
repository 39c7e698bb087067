#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshmorph/metamesh/locate_points.h"
#include "meshmorph/types.h"
#include "meshmorph/warp/align_features.h"

namespace meshmorph {

// What one optimization phase of the common triangulation did.
struct CorrespondPhaseReport {
  int iterations = 0;         // Newton steps
  int edge_splits = 0;        // remeshing where the landmarks' pull stalled
  int weight_raises = 0;      // times the pull was made stronger
  double landmark_error = 0;  // largest distance of a landmark from its partner in the target's domain
  // Symmetric Dirichlet per unit area (4: rigid) of the map between the two embeddings (landmark phase),
  // or between T lifted onto the two surfaces (distortion phase).
  double energy = 0;
  bool carried_by_cage = false;  // landmarks: all carried at once by the landmark cage's map
  bool fold_free_source = false, fold_free_target = false;  // T after this phase, certified by exact tests
  double seconds = 0;
};

// The approximation phase: refinement until T lifted onto the target is within the tolerance.
struct ApproximationReport {
  int rounds = 0;
  int edge_splits = 0;
  int point_insertions = 0;              // splits at a face's worst point (an input vertex or crossing)
  int cap_splits = 0;                    // caps facing against an input split at their apex's foot, at the end
  int edge_flips = 0;
  int refused_splits = 0;                // midpoint splits that rounding would have folded, not made
  int edge_collapses = 0;                // vertices both shapes could do without (collapse_edges.h)
  int against_collapses = 0;             // of those, corners of faces facing against, at the end
  int mean_rounds = 0;                   // rounds of splits for the mean distance, after the tolerance held
  double max_error_percent = 0;          // the bound after refining on the target, % of its bounding-box diagonal
  double source_max_error = 0;           // the same on the source, % of its diagonal
  std::size_t faces_over = 0;            // faces still over the tolerance (when the vertex cap stopped it)
  std::size_t faces_facing_against = 0;  // lifted faces whose normal opposes the target's under their centre
  std::size_t source_faces_facing_against = 0;  // the same on the source
  bool capped = false;                   // the vertex cap stopped the refinement
  std::size_t sampled_edges = 0;         // edges measured at 15 points where the walk through a map gave up
  double seconds = 0;
};

struct CommonTriangulationReport {
  CorrespondPhaseReport landmarks, distortion;
  ApproximationReport approximation;
  int vertex_cap = 0;
  // The landmarks' pull stalled starting from the source's side, and T was built from the target's (the
  // figures stay by input: source is still the source).
  bool started_on_target = false;
  bool fold_free_source = false, fold_free_target = false;  // certified by exact orientation tests
  double seconds = 0;
};

nlohmann::json to_json(const CommonTriangulationReport& report);

struct CommonTriangulationOptions {
  // T lifted onto each input stays within this distance of it, in % of that input's bounding-box diagonal.
  double tolerance_percent = 0.25;
  // The most vertices T may get; 0: 2 (N_s + N_t) + 20,000. The report says when it stopped refining.
  int max_vertices = 0;
  // Flip edges toward the diagonal that follows both surfaces while refining (off: splits only, to compare).
  bool flips = true;
  // Split each face over the tolerance where it is furthest from the input (false: at its longest edge's
  // midpoint in the domain, to compare).
  bool insert_worst_points = true;
  // Once within the tolerance, flip edges of faces that face against an input where fewer then do
  // (false: to compare).
  bool flip_faces_against = true;
  // Before those flips, collapse corners of faces that face against an input where every collapse
  // rule holds (false: to compare).
  bool collapse_faces_against = true;
  // Before and between those collapses, split caps facing against an input (an angle over 150 degrees
  // on that surface) on their long edge at the apex's foot (false: to compare).
  bool split_caps_against = true;
  // After the collapses, split the faces holding most of the shapes' mean distance from their inputs
  // until its estimate is this share of the tolerance (0: none; see RefineOptions::mean_share).
  double mean_share = 0.16;
  // Called inside the long loops; returning false cancels (CancelledError).
  std::function<bool()> keep_going;
};

// One triangulation T with an embedding in each input's domain, bijective between the two maps and
// landmark-exact. T starts as the source's own map where the best rotation of the source's domain
// already puts every landmark on its partner (identical inputs, a single pair: exact at t = 0), else as
// a coarse, well-shaped triangulation of the domain (an icosphere, or rings of a disk) with the
// source's landmarks as vertices; its target embedding is that domain turned toward the target's
// landmarks. The landmarks are carried onto their partners (phase 1): on the sphere at once by the
// landmark cage's map where the landmarks' triangulation holds on both sides, else pulled under a
// symmetric Dirichlet barrier, with edge splits where the pull stalls; the distortion is lowered with
// the landmarks held (phase 2); then T is refined until, lifted onto each input through that input's
// map, it is within the tolerance of both everywhere (phase 3). Every step keeps every face positive,
// and both embeddings are certified after each phase. When the pull stalls, all of it is run once more
// with the inputs' roles exchanged (T started on the target's side; report.started_on_target).
struct CommonTriangulation {
  MatrixX3i F;              // counter-clockwise seen from outside, like the inputs
  MatrixX3d source;         // on the source surface (t = 0)
  MatrixX3d target;         // on the target surface (t = 1)
  MatrixX3d source_domain;  // T in the source's domain (unit sphere or disk)
  MatrixX3d target_domain;  // T in the target's domain
  std::vector<SurfacePoint> on_source, on_target;  // where each vertex was lifted onto each input (faces Fs, Ft)
  CommonTriangulationReport report;
};

// @param[in] Vs, Fs, Ps  the source mesh and its fold-free map (unit-sphere points, or (u, v, 0))
// @param[in] Vt, Ft, Pt  the target mesh and its fold-free map, in a domain of the same kind
// @param[in] pairs       checked feature pairs (indices in range, no vertex twice)
// @throws InvalidPairsError when the landmarks' order around one another differs between the two maps,
//         naming the pairs; CancelledError
CommonTriangulation build_common_triangulation(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Ps,
                                               const VerticesRef& Vt, const FacesRef& Ft, const VerticesRef& Pt,
                                               WarpDomain domain, const std::vector<FeaturePair>& pairs,
                                               const CommonTriangulationOptions& options = {});

}  // namespace meshmorph
