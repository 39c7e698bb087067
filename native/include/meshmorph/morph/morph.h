#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshmorph/correspond/common_triangulation.h"
#include "meshmorph/io/read_pairs.h"  // read_pairs, for the pairs file a morph takes
#include "meshmorph/metamesh/pseudo_metamesh.h"
#include "meshmorph/repair/repair_mesh.h"
#include "meshmorph/types.h"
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
  nlohmann::json report;  // counts, seconds per stage, map flips and distortion, warp figures, landmark gap
  std::vector<MorphStage> stages;  // with MorphOptions::keep_stages

  // (1 - t) * source + t * target
  MatrixX3d at(double t) const;
};

// The whole pipeline (thesis §III.5): validate both inputs (of the same kind), parameterize both onto
// the sphere or the disk (which normalizes and simplifies as the method needs), align the feature
// pairs, build the pseudo-metamesh. Before all that, options.repair repairs each input; the report's
// "notes" say what it did ({"source": ["welded 24 duplicate vertices ...", ...], "target": [...]}),
// "repair" counts it; absent when neither input needed anything.
// @throws InvalidMeshError naming "source" or "target", InvalidPairsError, CancelledError
MorphResult morph(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Vt, const FacesRef& Ft,
                  const std::vector<FeaturePair>& pairs, const MorphOptions& options = {});

}  // namespace meshmorph
