#include <string>

#include "meshmorph/morph/morph.h"
#include "meshmorph/repair/repair_mesh.h"

namespace meshmorph {
namespace {

nlohmann::json counts(const MeshCounts& c) { return {{"vertices", c.vertices}, {"faces", c.faces}}; }

nlohmann::json metamesh_json(const MorphReport& r) {
  nlohmann::json j = counts(r.metamesh);
  if (const auto& m = r.thesis_metamesh) {
    j["max_split_depth"] = m->max_split_depth;
    j["crowded_faces"] = m->crowded_faces;
    j["inserted_vertices"] = m->inserted_vertices;
    j["error_splits"] = m->error_splits;
    j["coarse_faces"] = m->coarse_faces;
    j["max_error_percent"] = m->max_error_percent;
    j["red_splits"] = m->red_splits;
    j["green_splits"] = m->green_splits;
    j["blue_splits"] = m->blue_splits;
  } else {
    j["tolerance_percent"] = r.tolerance_percent;
  }
  return j;
}

}  // namespace

nlohmann::json to_json(const MorphReport& r) {
  nlohmann::json j;
  j["domain"] = to_string(r.domain);
  j["method"] = to_string(r.method);
  j["input"] = {{"source", counts(r.source_input)}, {"target", counts(r.target_input)}};
  if (r.subdivided) j["subdivided"] = {{"source_levels", r.subdivided->first}, {"target_levels", r.subdivided->second}};
  if (const auto& repair = r.repair) {
    j["repaired"] = {{"source", counts(repair->source)}, {"target", counts(repair->target)}};
    j["repair"] = {{"source", to_json(repair->source_steps)},
                   {"target", to_json(repair->target_steps)},
                   {"dropped_faces", repair->dropped_faces}};
    j["notes"] = {{"source", repair->source_notes}, {"target", repair->target_notes}};
    if (!repair->result_notes.empty()) j["notes"]["result"] = repair->result_notes;
  }
  if (const auto& order = r.landmark_order)
    j["landmark_order"] = {{"judged_triples", order->judged_triples},
                           {"reversed_triples", order->reversed_triples},
                           {"worst_share", order->worst_share}};
  j["parameterization"] = {{"source", to_json(r.source_map)}, {"target", to_json(r.target_map)}};
  j["alignment"] = {{"pairs", r.pairs}, {"landmark_gap", r.landmark_gap}};
  if (r.source_warp) j["alignment"]["source"] = to_json(*r.source_warp);
  if (r.target_warp) j["alignment"]["target"] = to_json(*r.target_warp);
  if (r.correspondence) j["correspondence"] = to_json(*r.correspondence);
  j["metamesh"] = metamesh_json(r);
  j["approximation"] = {{"source_hausdorff_percent", r.source_hausdorff_percent},
                        {"target_hausdorff_percent", r.target_hausdorff_percent}};
  j["seconds"] = r.seconds;
  return j;
}

}  // namespace meshmorph
