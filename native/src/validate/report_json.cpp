#include "meshmorph/validate/report_json.h"

namespace meshmorph {

nlohmann::json to_json(const MeshReport& r) {
  nlohmann::json j;
  j["vertices"] = r.vertices;
  j["faces"] = r.faces;
  j["edges"] = r.edges;
  j["components"] = r.components;
  j["boundary_loops"] = r.boundary_loops;
  j["euler_characteristic"] = r.euler_characteristic;
  j["genus"] = r.genus ? nlohmann::json(*r.genus) : nlohmann::json(nullptr);
  j["manifold"] = r.manifold;
  j["consistently_oriented"] = r.consistently_oriented;
  j["non_manifold_edges"] = r.non_manifold_edges;
  j["non_manifold_vertices"] = r.non_manifold_vertices;
  j["inconsistent_edges"] = r.inconsistent_edges;
  j["degenerate_faces"] = r.degenerate_faces;
  j["duplicate_vertices"] = r.duplicate_vertices;
  j["isolated_vertices"] = r.isolated_vertices;
  j["non_finite_coordinates"] = r.non_finite_coordinates;
  j["invalid_indices"] = r.invalid_indices;
  j["topology"] = to_string(r.topology);
  j["reasons"] = r.reasons;
  j["warnings"] = r.warnings;
  return j;
}

}  // namespace meshmorph
