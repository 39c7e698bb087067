#pragma once
// How faithfully a metamesh takes the shape of an input: distances sampled densely over both surfaces,
// faces turned against the input, area and triangle quality. The morph's own Hausdorff figure samples
// only vertices and face centroids, which misses errors inside large faces.

#include <array>
#include <cstddef>
#include <cstdint>

#include "meshmorph/types.h"

namespace meshmorph {

struct FidelityOptions {
  // Area-uniform random points on EACH surface, on top of all its vertices.
  std::size_t samples = 50000;
  // The same inputs and seed give bit-identical figures, whatever the number of threads.
  std::uint64_t seed = 1;
};

// Lower edges of the smallest-angle bins in degrees: [0,1), [1,5), [5,10), [10,20), [20,30), [30,60].
constexpr std::array<double, 6> kMinAngleBinEdges = {0, 1, 5, 10, 20, 30};

// Every distance is in percent of the input's bounding-box diagonal.
struct Fidelity {
  // max(metamesh_to_input_percent, input_to_metamesh_percent): the sampled two-sided Hausdorff distance.
  double hausdorff_percent = 0;
  // Mean distance over all samples of both directions.
  double mean_percent = 0;
  // Largest distance from a metamesh sample to the input surface, and the other way round.
  double metamesh_to_input_percent = 0;
  double input_to_metamesh_percent = 0;
  // Samples taken on each surface (its vertices plus the random points).
  std::size_t metamesh_samples = 0;
  std::size_t input_samples = 0;
  // Metamesh faces whose normal points against the input's: dot(face normal, normal of the input face
  // closest to the face's centroid) < 0. Degenerate faces (no normal) are not judged.
  std::size_t facing_against = 0;
  // Metamesh faces whose area is zero or within rounding of it (|cross| <= 1e-12 * longest edge^2).
  std::size_t degenerate_faces = 0;
  // Metamesh total area / input total area.
  double area_ratio = 0;
  // Metamesh faces per smallest-angle bin (see kMinAngleBinEdges); degenerate faces fall in the first.
  std::array<std::size_t, 6> min_angle_histogram{};
  std::size_t metamesh_faces = 0;
};

// Measures the metamesh (Vm, Fm) against the input (Vin, Fin): closest points come from a uniform grid
// over each surface's faces (SurfaceDistanceField), the queries run on the machine's cores.
// @param[in] Vm, Fm    #Vm by 3 positions and #Fm by 3 triangles of the metamesh, at the input's end
// @param[in] Vin, Fin  the input shape; its bounding-box diagonal is the unit of every distance
// @throws InvalidMeshError when either mesh has no faces, an index is out of range, or the input's
//         bounding box is a point
Fidelity measure_fidelity(const VerticesRef& Vm, const FacesRef& Fm, const VerticesRef& Vin, const FacesRef& Fin,
                          const FidelityOptions& options = {});

}  // namespace meshmorph
