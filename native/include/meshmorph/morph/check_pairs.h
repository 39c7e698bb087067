#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "meshmorph/types.h"
#include "meshmorph/warp/align_features.h"

namespace meshmorph {

// The pairs' one check, before any heavy work: at least one pair, indices in range, no vertex used
// twice on either side and, on disk-like meshes, rim features paired with rim features only.
// Pairs are numbered from 1 in messages ("pair 3"), as in the add-on's list, or named by their name.
// @throws InvalidPairsError naming the pair and the problem
void check_pairs(const std::vector<FeaturePair>& pairs, const FacesRef& Fs, Eigen::Index source_vertices,
                 const FacesRef& Ft, Eigen::Index target_vertices, bool disk);

// "'nose'" or "pair 3" (k counts from 0).
std::string pair_label(const std::vector<FeaturePair>& pairs, std::size_t k);

// Which vertices lie on the boundary of the mesh (edges without a twin running the other way).
std::vector<char> boundary_vertices(const FacesRef& F, Eigen::Index vertices);

}  // namespace meshmorph
