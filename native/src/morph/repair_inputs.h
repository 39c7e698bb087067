#pragma once
// The morph's input preparation: both meshes repaired (repair_mesh.h) before validation, the pairs
// carried into the repaired meshes' numbering, and the result told what was done.

#include <string>
#include <vector>

#include "meshmorph/morph/morph.h"
#include "meshmorph/repair/repair_mesh.h"

namespace meshmorph {

struct RepairedInputs {
  RepairedMesh source, target;
  std::vector<FeaturePair> pairs;  // in the repaired meshes' vertex numbers
  bool changed = false;            // either mesh changed, or a step has something to say
};

// Repairs both inputs with `options`. With hole filling asked for, both become closed when either is
// closed after the other repairs (every hole filled), else both disk-like (every hole but the longest).
// @throws InvalidPairsError for a pair out of range or on a piece left out of the morph
RepairedInputs repair_inputs(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Vt, const FacesRef& Ft,
                             const std::vector<FeaturePair>& pairs, const RepairOptions& options);

// The morph of repaired inputs, as morph() returns it for the originals: the report gets `repair` (each
// side's counts and notes, "welded 24 duplicate vertices ...", and result_notes when faces were
// dropped), and the input counts are the originals'; faces that lie in filled faces at both ends are
// dropped (a hole of both inputs stays a hole); the stages' index is the input's again (-1 for fill
// vertices), and the maps, which are in the repaired meshes' order, get one too.
// @param[in] run  morph() of the repaired inputs with the repairs off
MorphResult morph_repaired(const RepairedInputs& inputs, Eigen::Index source_vertices, Eigen::Index source_faces,
                           Eigen::Index target_vertices, Eigen::Index target_faces,
                           const std::function<MorphResult(const RepairedInputs&)>& run);

// Removes the faces whose centroid lies on a filled face of the source at t = 0 and of the target at
// t = 1, and the vertices only they used; returns how many faces.
std::size_t drop_faces_filled_at_both_ends(MorphResult& result, const RepairedMesh& source,
                                           const RepairedMesh& target);

}  // namespace meshmorph
