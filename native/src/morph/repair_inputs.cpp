#include "repair_inputs.h"

#include <algorithm>

#include "meshmorph/error.h"
#include "meshmorph/metamesh/surface_distance.h"
#include "meshmorph/morph/check_pairs.h"
#include "meshmorph/repair/repair_mesh.h"
#include "meshmorph/validate/validate_mesh.h"

namespace meshmorph {
namespace {

int remapped(const RepairedMesh& mesh, const FacesRef& F, int vertex, const std::vector<FeaturePair>& pairs,
             std::size_t k, const char* side) {
  const int out = mesh.output_vertex[static_cast<std::size_t>(vertex)];
  MESHMORPH_REQUIRE(out >= 0 || (F.array() == vertex).any(), InvalidPairsError, pair_label(pairs, k), ": ", side,
                    " vertex ", vertex, " is used by no face of the ", side, " (an isolated vertex)");
  MESHMORPH_REQUIRE(out >= 0, InvalidPairsError, pair_label(pairs, k), ": ", side, " vertex ", vertex,
                    " is on a smaller piece of the ", side,
                    ", which is left out of the morph (only its largest piece is morphed); pick a vertex "
                    "of the largest piece");
  return out;
}

}  // namespace

RepairedInputs repair_inputs(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Vt, const FacesRef& Ft,
                             const std::vector<FeaturePair>& pairs, const RepairOptions& options) {
  // Range and repeats in the input's numbers, so that messages give the indices the user picked.
  check_pairs(pairs, Fs, Vs.rows(), Ft, Vt.rows(), false);
  RepairedInputs in;
  RepairOptions chosen = options;
  if (options.fill_holes != HoleFilling::kNone) {
    RepairOptions other_steps = options;
    other_steps.fill_holes = HoleFilling::kNone;
    const RepairedMesh s = repair_mesh(Vs, Fs, other_steps), t = repair_mesh(Vt, Ft, other_steps);
    const bool either_closed = validate_mesh(s.V, s.F).boundary_loops == 0 || validate_mesh(t.V, t.F).boundary_loops == 0;
    chosen.fill_holes = either_closed ? HoleFilling::kAll : HoleFilling::kAllButLargest;
  }
  in.source = repair_mesh(Vs, Fs, chosen);
  in.target = repair_mesh(Vt, Ft, chosen);
  in.changed = in.source.changed || in.target.changed || !in.source.report.notes.empty() ||
               !in.target.report.notes.empty();
  for (std::size_t k = 0; k < pairs.size(); ++k)
    in.pairs.push_back({remapped(in.source, Fs, pairs[k].source, pairs, k, "source"),
                        remapped(in.target, Ft, pairs[k].target, pairs, k, "target"), pairs[k].name});
  return in;
}

std::size_t drop_faces_filled_at_both_ends(MorphResult& result, const RepairedMesh& source,
                                           const RepairedMesh& target) {
  const auto any_filled = [](const RepairedMesh& m) { return std::count(m.filled.begin(), m.filled.end(), 1) > 0; };
  if (!any_filled(source) || !any_filled(target) || result.F.rows() == 0) return 0;
  const SurfaceDistanceField on_source(source.V, source.F), on_target(target.V, target.F);
  auto centroid = [&](const MatrixX3d& X, Eigen::Index f) -> Eigen::Vector3d {
    return (X.row(result.F(f, 0)) + X.row(result.F(f, 1)) + X.row(result.F(f, 2))).transpose() / 3.0;
  };
  std::vector<char> keep(static_cast<std::size_t>(result.F.rows()), 1);
  std::size_t dropped = 0;
  for (Eigen::Index f = 0; f < result.F.rows(); ++f) {
    const int s = on_source.closest(centroid(result.source, f)).face;
    if (s < 0 || !source.filled[static_cast<std::size_t>(s)]) continue;
    const int t = on_target.closest(centroid(result.target, f)).face;
    if (t < 0 || !target.filled[static_cast<std::size_t>(t)]) continue;
    keep[static_cast<std::size_t>(f)] = 0;
    ++dropped;
  }
  if (!dropped) return 0;
  std::vector<int> index(static_cast<std::size_t>(result.source.rows()), -1);
  for (Eigen::Index f = 0; f < result.F.rows(); ++f)
    if (keep[f])
      for (int k = 0; k < 3; ++k) index[static_cast<std::size_t>(result.F(f, k))] = 0;
  int vertices = 0;
  for (int& i : index)
    if (i == 0) i = vertices++;
  MatrixX3i F(result.F.rows() - static_cast<Eigen::Index>(dropped), 3);
  MatrixX3d S(vertices, 3), T(vertices, 3);
  for (Eigen::Index f = 0, g = 0; f < result.F.rows(); ++f)
    if (keep[f]) {
      for (int k = 0; k < 3; ++k) F(g, k) = index[static_cast<std::size_t>(result.F(f, k))];
      ++g;
    }
  for (Eigen::Index v = 0; v < result.source.rows(); ++v)
    if (index[v] >= 0) {
      S.row(index[v]) = result.source.row(v);
      T.row(index[v]) = result.target.row(v);
    }
  result.F = std::move(F);
  result.source = std::move(S);
  result.target = std::move(T);
  return dropped;
}

MorphResult morph_repaired(const RepairedInputs& inputs, Eigen::Index source_vertices, Eigen::Index source_faces,
                           Eigen::Index target_vertices, Eigen::Index target_faces,
                           const std::function<MorphResult(const RepairedInputs&)>& run) {
  // One list of sentences per side; in an error message each is said with its side.
  std::vector<std::string> notes;
  for (const auto& [side, mesh] : {std::pair{"source", &inputs.source}, std::pair{"target", &inputs.target}})
    for (const std::string& note : mesh->report.notes) notes.push_back(std::string(side) + ": " + note);
  MorphResult result;
  try {
    result = run(inputs);
  } catch (const InvalidMeshError& error) {
    // Say what was repaired first, and where the way out of the usual refusal lies.
    std::string message = error.what();
    const bool fill_off = inputs.source.report.holes_filled == 0 && inputs.target.report.holes_filled == 0;
    if (fill_off && message.find("boundary loops") != std::string::npos)
      message += "; the fill-holes repair (--repair fill-holes, repair='fill-holes') fills them";
    if (!notes.empty()) {
      message += " (after repairing: ";
      for (std::size_t k = 0; k < notes.size(); ++k) message += (k ? "; " : "") + notes[k];
      message += ")";
    }
    throw InvalidMeshError(message);
  }
  MorphReport& r = result.report;
  r.source_input = {source_vertices, source_faces};
  r.target_input = {target_vertices, target_faces};
  InputRepairReport repair;
  repair.source = {inputs.source.V.rows(), inputs.source.F.rows()};
  repair.target = {inputs.target.V.rows(), inputs.target.F.rows()};
  repair.source_steps = inputs.source.report;
  repair.target_steps = inputs.target.report;
  repair.dropped_faces = drop_faces_filled_at_both_ends(result, inputs.source, inputs.target);
  repair.source_notes = inputs.source.report.notes;
  repair.target_notes = inputs.target.report.notes;
  if (repair.dropped_faces) {
    repair.result_notes = {detail::concat("dropped ", repair.dropped_faces, repair.dropped_faces == 1 ? " face" : " faces",
                                          " that lie in filled holes at both ends")};
    r.metamesh = {result.source.rows(), result.F.rows()};
  }
  r.repair = std::move(repair);
  // The stages are of the repaired meshes: each says which input vertex every vertex of it is.
  for (MorphStage& stage : result.stages) {
    if (stage.name.rfind("common", 0) == 0) continue;
    const RepairedMesh& mesh = stage.name.rfind("source", 0) == 0 ? inputs.source : inputs.target;
    if (stage.index.empty())
      stage.index = mesh.input_vertex;  // a map: in the repaired mesh's order
    else
      for (int& i : stage.index) i = mesh.input_vertex[static_cast<std::size_t>(i)];
  }
  return result;
}

}  // namespace meshmorph
