#include "meshmorph/repair/repair_mesh.h"

#include <algorithm>
#include <stdexcept>

#include "meshmorph/error.h"
#include "work_mesh.h"

namespace meshmorph {
namespace {

std::string count(std::size_t n, const char* one, const char* many) {
  return detail::concat(n, ' ', n == 1 ? one : many);
}

void write_notes(RepairReport& r, const RepairOptions& options) {
  auto& notes = r.notes;
  if (r.welded_vertices)
    notes.push_back("welded " + count(r.welded_vertices, "duplicate vertex", "duplicate vertices") +
                    " along seams (boundary vertices at exactly the position of another)");
  if (r.removed_repeated_faces)
    notes.push_back("removed " + count(r.removed_repeated_faces, "face", "faces") + " with a repeated corner");
  if (r.collapsed_edges || r.flipped_edges) {
    std::string how;
    if (r.collapsed_edges)
      how = count(r.collapsed_edges, "edge", "edges") + " collapsed (" +
            count(r.removed_degenerate_faces, "face", "faces") + " fewer)";
    if (r.flipped_edges) how += (how.empty() ? "" : ", ") + count(r.flipped_edges, "edge", "edges") + " flipped";
    notes.push_back("removed zero-area and needle faces: " + how);
  }
  if (r.degenerate_faces_left)
    notes.push_back(count(r.degenerate_faces_left, "zero-area face", "zero-area faces") +
                    " could not be collapsed without breaking the surface");
  if (r.split_vertices)
    notes.push_back("split " + count(r.split_vertices, "non-manifold vertex", "non-manifold vertices") +
                    " into one vertex per fan of faces (" + count(r.added_vertex_copies, "copy", "copies") + ")");
  if (r.pieces_left_out)
    notes.push_back(detail::concat("morphing the largest of its ", r.components, " pieces; ",
                                   count(r.pieces_left_out, "smaller piece", "smaller pieces"), " (",
                                   count(r.vertices_left_out, "vertex", "vertices"), ") kept as ",
                                   r.pieces_left_out == 1 ? "it is" : "they are", ", left out of the morph"));
  if (r.isolated_vertices)
    notes.push_back("dropped " + count(r.isolated_vertices, "isolated vertex", "isolated vertices") +
                    " (used by no face)");
  if (r.inconsistent_faces_flipped)
    notes.push_back("flipped " + count(r.inconsistent_faces_flipped, "face", "faces") +
                    " to agree with their neighbours' orientation");
  if (r.turned_outward) notes.push_back("the faces pointed inward (the mesh was inside out); turned them outward");
  if (r.orientation_impossible)
    notes.push_back("the faces cannot be oriented consistently (the surface is not orientable); left as they were");
  if (r.holes_filled)
    notes.push_back(detail::concat("filled ", r.holes_filled, " of its ", count(r.holes, "hole", "holes"), " (",
                                   count(r.fill_faces, "triangle", "triangles"), ", ",
                                   count(r.fill_vertices, "new vertex", "new vertices"),
                                   ", marked as filled)",
                                   r.unfaired_holes ? detail::concat("; ", r.unfaired_holes, " not faired") : ""));
  if (options.fill_holes != HoleFilling::kNone && !r.fill_skipped.empty())
    notes.push_back("holes not filled: " + r.fill_skipped);
}

bool repairable(const VerticesRef& V, const FacesRef& F) {
  if (V.rows() == 0 || F.rows() == 0 || !V.allFinite()) return false;
  return F.minCoeff() >= 0 && F.maxCoeff() < V.rows();
}

RepairedMesh unchanged(const VerticesRef& V, const FacesRef& F) {
  RepairedMesh out;
  out.V = V;
  out.F = F;
  out.input_vertex.resize(static_cast<std::size_t>(V.rows()));
  for (std::size_t v = 0; v < out.input_vertex.size(); ++v) out.input_vertex[v] = static_cast<int>(v);
  out.output_vertex = out.input_vertex;
  out.filled.assign(static_cast<std::size_t>(F.rows()), 0);
  return out;
}

}  // namespace

bool RepairOptions::any() const {
  return weld || collapse_degenerate || split_non_manifold || largest_component || orient ||
         fill_holes != HoleFilling::kNone;
}

RepairOptions parse_repair_level(const std::string& name) {
  RepairOptions options;
  if (name == "safe") return options;
  if (name == "fill-holes") {
    options.fill_holes = HoleFilling::kAll;
    return options;
  }
  if (name == "none") {
    options.weld = options.collapse_degenerate = options.split_non_manifold = false;
    options.largest_component = options.orient = false;
    return options;
  }
  throw std::invalid_argument("unknown repair level '" + name + "' (none, safe or fill-holes)");
}

RepairedMesh repair_mesh(const VerticesRef& V, const FacesRef& F, const RepairOptions& options) {
  if (!repairable(V, F)) return unchanged(V, F);
  repair::WorkMesh mesh;
  mesh.inputs = static_cast<int>(V.rows());
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    mesh.V.emplace_back(V.row(v).transpose());
    mesh.merged_into.push_back(static_cast<int>(v));
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) mesh.F.push_back({F(f, 0), F(f, 1), F(f, 2)});
  mesh.filled.assign(mesh.F.size(), 0);
  RepairReport report;
  {
    std::vector<char> used(mesh.V.size(), 0);
    for (const auto& t : mesh.F)
      for (int v : t) used[v] = 1;
    report.isolated_vertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), 0));
  }

  const auto check_cancel = [&options] {
    if (options.keep_going && !options.keep_going()) throw CancelledError("the morph was cancelled");
  };
  if (options.weld) repair::weld_seams(mesh, report);
  check_cancel();
  if (options.collapse_degenerate) repair::collapse_degenerate_faces(mesh, options.needle_ratio, report);
  check_cancel();
  if (options.split_non_manifold) repair::split_non_manifold_vertices(mesh, report);
  check_cancel();
  repair::keep_largest_component(mesh, options.largest_component, report);
  check_cancel();
  if (options.orient) repair::orient_consistently(mesh, report);
  check_cancel();
  if (options.fill_holes != HoleFilling::kNone) repair::fill_holes(mesh, options.fill_holes, options.fair, report);
  check_cancel();
  if (options.orient) repair::orient_outward(mesh, report);
  check_cancel();

  // Only the vertices faces use remain, in their order.
  std::vector<int> new_index(mesh.V.size(), -1);
  int kept = 0;
  for (const auto& t : mesh.F)
    for (int v : t) new_index[v] = 0;
  RepairedMesh out;
  for (std::size_t v = 0; v < mesh.V.size(); ++v) {
    if (new_index[v] < 0) continue;
    new_index[v] = kept++;
    out.input_vertex.push_back(static_cast<int>(v) < mesh.inputs ? static_cast<int>(v)
                                                                 : mesh.origin[v - static_cast<std::size_t>(mesh.inputs)]);
  }
  out.V.resize(kept, 3);
  for (std::size_t v = 0; v < mesh.V.size(); ++v)
    if (new_index[v] >= 0) out.V.row(new_index[v]) = mesh.V[v].transpose();
  out.F.resize(static_cast<Eigen::Index>(mesh.F.size()), 3);
  for (std::size_t f = 0; f < mesh.F.size(); ++f)
    for (int k = 0; k < 3; ++k) out.F(static_cast<Eigen::Index>(f), k) = new_index[mesh.F[f][k]];
  out.output_vertex.resize(static_cast<std::size_t>(V.rows()));
  for (int v = 0; v < mesh.inputs; ++v) out.output_vertex[v] = new_index[mesh.survivor(v)];
  out.filled = std::move(mesh.filled);
  out.changed = out.V.rows() != V.rows() || out.F.rows() != F.rows() || out.V != V || out.F != F;
  write_notes(report, options);
  out.report = std::move(report);
  return out;
}

nlohmann::json to_json(const RepairReport& r) {
  return {{"welded_vertices", r.welded_vertices},
          {"removed_repeated_faces", r.removed_repeated_faces},
          {"collapsed_edges", r.collapsed_edges},
          {"flipped_edges", r.flipped_edges},
          {"removed_degenerate_faces", r.removed_degenerate_faces},
          {"degenerate_faces_left", r.degenerate_faces_left},
          {"split_vertices", r.split_vertices},
          {"added_vertex_copies", r.added_vertex_copies},
          {"components", r.components},
          {"pieces_left_out", r.pieces_left_out},
          {"vertices_left_out", r.vertices_left_out},
          {"faces_left_out", r.faces_left_out},
          {"isolated_vertices", r.isolated_vertices},
          {"holes", r.holes},
          {"holes_filled", r.holes_filled},
          {"fill_vertices", r.fill_vertices},
          {"fill_faces", r.fill_faces},
          {"unfaired_holes", r.unfaired_holes},
          {"inconsistent_faces_flipped", r.inconsistent_faces_flipped},
          {"turned_outward", r.turned_outward},
          {"orientation_impossible", r.orientation_impossible},
          {"notes", r.notes}};
}

}  // namespace meshmorph
