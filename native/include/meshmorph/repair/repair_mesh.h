#pragma once
// Cleaning before validation: the meshes animators have (seam duplicates, a zero-area face, inside-out
// normals, extra pieces, holes) made into ones the pipeline accepts, each change said in a note, with
// an index map both ways so that feature pairs picked on the input still point at the same places.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshmorph/types.h"

namespace meshmorph {

enum class HoleFilling {
  kNone,            // holes stay
  kAll,             // every boundary loop is filled: the mesh becomes closed
  kAllButLargest,   // every loop but the longest is filled: the mesh becomes disk-like
};

// Each step is optional; they run in this order. The defaults are the lossless ones (no vertex
// moves except the collapse of a face that has no area anyway); hole filling adds surface, so it
// is asked for.
struct RepairOptions {
  // Vertices at exactly the same position, both on the boundary, become one (the survivor is the
  // lower index): the duplicates along UV seams of imported assets. Interior vertices that touch
  // are left alone: that is a surface touching itself (cow.off has one), not a seam.
  bool weld = true;
  // Faces with a repeated corner are removed; zero-area faces (validation's test: twice the area
  // at most 1e-12 times the longest edge squared) and needles (shortest edge under needle_ratio
  // times the longest) are removed by collapsing their shortest edge, or, for a cap (a corner on
  // the opposite edge), by flipping that edge, which keeps the surface exactly.
  bool collapse_degenerate = true;
  double needle_ratio = 1e-6;
  // A vertex whose faces form several fans becomes one vertex per fan (the copies map back to it).
  bool split_non_manifold = true;
  // Only the largest connected piece (most faces) is kept; the others are reported, not merged.
  bool largest_component = true;
  HoleFilling fill_holes = HoleFilling::kNone;
  // Filled patches are refined to the density around them and faired (CGAL's
  // triangulate_refine_and_fair_hole); off: the minimal triangulation of each hole only.
  bool fair = true;
  // Faces are made consistently oriented per piece, and closed pieces turned outward (positive
  // signed volume).
  bool orient = true;
  // Asked between the steps (each is linear or near it in the mesh's size); returning false cancels
  // (CancelledError).
  std::function<bool()> keep_going;

  bool any() const;
};

// "none" (nothing), "safe" (the defaults above), "fill-holes" (the defaults and kAll; the morph
// picks kAll or kAllButLargest itself). Throws std::invalid_argument.
RepairOptions parse_repair_level(const std::string& name);

// What each step did, counted.
struct RepairReport {
  std::size_t welded_vertices = 0;          // vertices merged into another at the same position
  std::size_t removed_repeated_faces = 0;   // faces with a repeated corner (after welding too), removed
  std::size_t collapsed_edges = 0;          // edge collapses of zero-area or needle faces
  std::size_t flipped_edges = 0;            // edge flips of zero-area caps
  std::size_t removed_degenerate_faces = 0;  // faces those collapses removed
  std::size_t degenerate_faces_left = 0;    // zero-area faces no collapse or flip could remove
  std::size_t split_vertices = 0;           // non-manifold vertices split
  std::size_t added_vertex_copies = 0;      // the vertices that split added
  std::size_t components = 0;               // pieces of the input (before keeping the largest)
  std::size_t pieces_left_out = 0;          // smaller pieces not in the output
  std::size_t vertices_left_out = 0;        // their vertices
  std::size_t faces_left_out = 0;
  std::size_t isolated_vertices = 0;        // vertices no face uses, dropped
  std::size_t holes = 0;                    // boundary loops before filling
  std::size_t holes_filled = 0;
  std::size_t fill_vertices = 0;            // vertices the fill added
  std::size_t fill_faces = 0;
  std::size_t unfaired_holes = 0;           // holes filled but whose fairing failed (triangulated only)
  std::size_t inconsistent_faces_flipped = 0;  // faces flipped to agree with their neighbours
  bool turned_outward = false;              // the closed mesh was inside out and was flipped whole
  bool orientation_impossible = false;      // a piece is not orientable (a Moebius strip)
  std::string fill_skipped;                 // why no hole was filled although asked (empty otherwise)
  // Plain sentences, one per step that changed something ("welded 24 duplicate vertices along
  // seams"); empty when the mesh came back unchanged.
  std::vector<std::string> notes;
};

nlohmann::json to_json(const RepairReport& report);

struct RepairedMesh {
  MatrixX3d V;
  MatrixX3i F;
  // #V(out): the input vertex each output vertex is (a welded or split vertex: its survivor's input
  // index, a vertex a collapse kept: itself), or -1 for a vertex a hole fill added.
  std::vector<int> input_vertex;
  // #V(in): the output vertex each input vertex became (welded and collapsed ones: the survivor's),
  // or -1 for a vertex that was left out (a smaller piece, an isolated vertex).
  std::vector<int> output_vertex;
  // #F(out): 1 for the faces that fill a hole.
  std::vector<char> filled;
  RepairReport report;
  // Whether V or F differ from the input at all.
  bool changed = false;
};

// Repairs a triangle mesh; never throws on bad geometry. A mesh with indices outside V or
// non-finite coordinates comes back unchanged (validation names those; they are not repairable).
// A mesh that needs nothing comes back identical (same vertices, faces and order), changed false.
// @param[in] V  #V by 3 vertex positions
// @param[in] F  #F by 3 triangle corner indices into V
RepairedMesh repair_mesh(const VerticesRef& V, const FacesRef& F, const RepairOptions& options = {});

}  // namespace meshmorph
