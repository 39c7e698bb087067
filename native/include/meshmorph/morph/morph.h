#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshmorph/correspond/common_triangulation.h"
#include "meshmorph/io/read_pairs.h"  // read_pairs, for the pairs file a morph takes
#include "meshmorph/metamesh/pseudo_metamesh.h"
#include "meshmorph/morph/check_landmark_order.h"
#include "meshmorph/parameterize/parameterize.h"
#include "meshmorph/repair/repair_mesh.h"
#include "meshmorph/types.h"
#include "meshmorph/validate/validate_mesh.h"
#include "meshmorph/warp/align_features.h"

namespace meshmorph {

// How the two maps are brought into correspondence and the metamesh made:
//   kCommon: one common triangulation optimized under an injectivity barrier (common_triangulation.h);
//            it never folds, and lifted onto the source it is the source surface;
//   kThesis: the thesis's stepped RBF warp (§V) and pseudo-metamesh (§VI.3), for its tables.
enum class MorphMethod { kCommon, kThesis };

// "common" or "thesis"; throws std::invalid_argument.
MorphMethod parse_morph_method(const std::string& name);
const char* to_string(MorphMethod method);

struct MorphOptions {
  MorphMethod method = MorphMethod::kCommon;
  CommonTriangulationOptions common;  // its keep_going is set by morph() from `progress`
  AlignOptions align;         // kThesis; its keep_going is set by morph() from `progress`
  MetameshOptions metamesh;   // kThesis; likewise
  // Each input is repaired before validation (repair_mesh.h): by default the lossless steps (weld seam
  // duplicates, collapse zero-area faces, split non-manifold vertices, keep the largest piece, orient
  // outward); hole filling is asked for (fill_holes: kAll or kAllButLargest both mean "fill", the morph
  // picks which so that both inputs become of one kind). Pairs are given in the inputs' numbers.
  RepairOptions repair;
  // Called between stages with the fraction done and the stage's name, and from inside each stage's
  // long loops (through the stage's keep_going, at most every 5 ms, from the stage's worker threads
  // too: it must be thread-safe); returning false cancels (CancelledError) within 0.5 s.
  std::function<bool(double, const std::string&)> progress;
  // Keep the intermediate meshes in MorphResult::stages, for inspection and previews.
  bool keep_stages = false;
};

// An intermediate mesh of the morph, in the order the pipeline makes them:
//   "source_simplified", "source_map", "source_aligned", then the same for "target_"; with kCommon
//   also "common_source_domain" and "common_target_domain", T in each input's domain.
// *_simplified: the simplified mesh the sphere map started from, in the input's coordinates, with
//   index[i] the input index of its vertex i (absent on the disk, which is mapped unsimplified);
// *_map: the parameterization before alignment, *_aligned: after it (kThesis only); both in the
//   input's vertex order and faces (index empty); when MorphOptions::repair changed an input, its maps are
//   of the repaired mesh and index[i] is the input index of vertex i (-1 for a hole-filling vertex).
struct MorphStage {
  std::string name;
  TriangleMesh mesh;
  std::vector<int> index;
};

struct MeshCounts {
  Eigen::Index vertices = 0, faces = 0;
};

// The thesis metamesh's own counts (pseudo_metamesh.h).
struct ThesisMetameshReport {
  int max_split_depth = 0;
  std::size_t crowded_faces = 0, inserted_vertices = 0, error_splits = 0, coarse_faces = 0;
  std::size_t red_splits = 0, green_splits = 0, blue_splits = 0;
  double max_error_percent = 0;  // the tolerance it was made to
};

// What MorphOptions::repair did to the inputs before they were morphed (repair_inputs.h).
struct InputRepairReport {
  MeshCounts source, target;  // the repaired meshes
  RepairReport source_steps, target_steps;
  std::size_t dropped_faces = 0;  // metamesh faces lying in filled holes at both ends
  // What was done, in sentences, per input; `result`: what was done to the metamesh.
  std::vector<std::string> source_notes, target_notes, result_notes;
};

// What the morph did and measured, stage by stage. Each optional part is there when its stage ran.
struct MorphReport {
  Topology domain = Topology::kSphere;  // kSphere or kDisk
  MorphMethod method = MorphMethod::kCommon;
  MeshCounts source_input, target_input;  // the inputs as given
  // Inputs under 500 vertices are subdivided first (levels of 1-to-4 splits); the rest is of the finer meshes.
  std::optional<std::pair<int, int>> subdivided;
  std::optional<InputRepairReport> repair;
  std::optional<LandmarkOrderReport> landmark_order;  // kCommon
  ParameterizationReport source_map, target_map;
  std::size_t pairs = 0;
  double landmark_gap = 0;  // the largest distance between paired vertices in the domain after alignment
  std::optional<WarpReport> source_warp, target_warp;       // kThesis
  std::optional<CommonTriangulationReport> correspondence;  // kCommon
  MeshCounts metamesh;
  double tolerance_percent = 0;                     // kCommon: the approximation tolerance asked for
  std::optional<ThesisMetameshReport> thesis_metamesh;  // kThesis
  // Two-sided Hausdorff distance of each end from its input (vertices and face centroids), % of its diagonal.
  double source_hausdorff_percent = 0, target_hausdorff_percent = 0;
  // Seconds per stage that ran (validate, landmark_order, parameterize, correspond or align and
  // metamesh, measure), and the total.
  std::map<std::string, double> seconds;
};

// The report as report.json and the Python dicts give it: domain, method, input, subdivided, repaired,
// repair, notes, landmark_order, parameterization, alignment, correspondence, metamesh, approximation,
// seconds.
nlohmann::json to_json(const MorphReport& report);

// One mesh in two shapes: the metamesh's faces and its vertices at t = 0 (on the source, in the
// source's coordinates) and at t = 1 (on the target, in the target's). Any shape in between is the
// linear blend (VI.18).
struct MorphResult {
  MatrixX3i F;
  MatrixX3d source;
  MatrixX3d target;
  // Where each metamesh vertex lies on each input: a face of the faces given to morph() (Fs, Ft) and
  // barycentric coordinates in it, for carrying per-corner attributes (transfer_corners.h). kCommon:
  // the lift's own points (through the subdivided inputs, mapped back to the faces given); kThesis: the
  // source's from the source map's lookup, the target's the closest point to `target` on the target
  // surface (it lies on it: the metamesh is made by splitting target faces).
  std::vector<SurfacePoint> on_source, on_target;
  MorphReport report;
  std::vector<MorphStage> stages;  // with MorphOptions::keep_stages

  // (1 - t) * source + t * target
  MatrixX3d at(double t) const;
};

// The whole pipeline (thesis §III.5): validate both inputs (of the same kind), parameterize both onto
// the sphere or the disk (which normalizes and simplifies as the method needs), align the feature
// pairs, build the pseudo-metamesh. Before all that, options.repair repairs each input; the report's
// `repair` says what it did (absent when neither input needed anything).
// @throws InvalidMeshError naming "source" or "target", InvalidPairsError, CancelledError
MorphResult morph(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Vt, const FacesRef& Ft,
                  const std::vector<FeaturePair>& pairs, const MorphOptions& options = {});

}  // namespace meshmorph
