#pragma once

#include <functional>
#include <string>
#include <vector>

#include "meshmorph/parameterize/sphere_validity.h"
#include "meshmorph/types.h"

namespace meshmorph {

enum class SphereMethod {
  kCurvature,  // curvature-driven flattening with vertex-split re-insertion (thesis §IV.3.2)
  kAlexa,      // Alexa's relaxation (IV.50), the thesis's baseline; it can fold
};

struct SphereMapOptions {
  SphereMethod method = SphereMethod::kCurvature;
  std::size_t coarse_vertices = 1000;   // simplification target before flattening (the thesis used 500-1000)
  double iterations_per_vertex = 5.0;   // flattening iterations per round, per coarse vertex
  int flattening_rounds = 20;           // rounds before the progressive route takes over
  std::size_t alexa_iterations = 300;   // relaxation sweeps of the baseline
  int relaxation_sweeps = 10;           // fold-free mean-value relaxation after the last split (AD: cow 0.53 -> 0.37, man 0.57 -> 0.40)
  bool allow_folds = false;             // return a folded map with its counts instead of throwing (baselines)
  std::function<bool()> keep_going;     // polled in every long loop; returning false cancels (CancelledError)
  bool validated = false;               // the caller found the mesh closed and supported: not checked again
};

struct SphereMap {
  MatrixX3d S;              // row i: input vertex i on the unit sphere
  SphereValidity validity;  // flips, degenerate faces and coverage of the result
  std::string route;        // which path produced it, in words
  std::size_t coarse_vertices = 0;
  // The simplified mesh the curvature method started from, before any further collapse to a
  // tetrahedron: its faces index its own vertices, and simplified_index[i] is the input index of its
  // vertex i (whose position is the input's: collapses keep positions). Empty for Alexa's method.
  MatrixX3i simplified_faces;
  std::vector<int> simplified_index;
  int flattening_rounds = 0;
  std::size_t inserted_by_candidates = 0;  // vertex splits placed by the thesis's candidate rule
  std::size_t inserted_by_bisector = 0;    // vertex splits placed by the fallback near the kept vertex
  double seconds_simplify = 0, seconds_flatten = 0, seconds_insert = 0;
};

// Maps a closed genus-0 mesh onto the unit sphere. The curvature method simplifies, flattens the
// coarse mesh until it is star-shaped and projects it, then re-inserts every removed vertex by a
// vertex split at a fold-free position. Where flattening never becomes star-shaped the coarse mesh
// is collapsed to a tetrahedron instead, which always embeds, and the splits start from there.
// @param[in] V  #V by 3 positions
// @param[in] F  #F by 3 triangles of a sphere-like mesh (validated here)
// @throws InvalidMeshError for other meshes; Error when no valid map is found (unless allow_folds)
SphereMap map_to_sphere(const VerticesRef& V, const FacesRef& F, const SphereMapOptions& options = {});

}  // namespace meshmorph
