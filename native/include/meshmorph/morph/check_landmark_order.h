#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "meshmorph/types.h"
#include "meshmorph/warp/align_features.h"

namespace meshmorph {

// How the landmarks' cyclic order around one another compares on the two surfaces.
//
// Each surface is seen from its area centroid: a triple of landmarks turns one way or the other seen
// from there (the sign of det(a - o, b - o, c - o), outward by the faces' winding, as the maps are).
// For a star-shaped surface this is the turn on the sphere it projects onto, and a smooth non-rigid
// deformation keeps it unless the three pass through a plane with the centroid, so only triples
// clearly out of such a plane on BOTH surfaces are judged. A disk-like surface is seen along its area
// vector instead (the turn of the triangle projected onto the plane it faces, judged when it is not
// thin). The sphere or disk maps are not compared:
// two inputs' maps differ by large smooth distortions that turn many triples over.
// Something is reversed when some pair has more than reversed_share of its judged triples reversed.
// The set is refused only when that is explained: exchanging two pairs' targets (left and right) takes
// back at least half of the reversed triples (an exchange turns over every triple with both in it, so
// only pairs of pairs with 3 in 4 of their common triples reversed are tried, greedily, one exchange
// after another), or more than half of all judged triples are reversed (a mirror image). A consistent
// set in another pose can reverse one landmark's triples without any exchange explaining it (man ->
// bull, examples/pairs: 7 of 30, the best exchange leaves 5), and it passes. The pairs named are the
// exchanged ones; for a mirror image, the fewest that take part in the reversed triples and each one's
// swap partner.
struct LandmarkOrderOptions {
  double min_volume = 0.15;     // |det(a, b, c)| / (|a| |b| |c|) below this: too near a plane to judge
  double reversed_share = 0.5;  // a pair is reversed above this share of its judged triples
  std::size_t min_judged = 3;   // and only with at least this many
};

struct LandmarkOrderReport {
  std::size_t judged_triples = 0;    // (i; j, k) with clear directions on both surfaces
  std::size_t reversed_triples = 0;  // of those, turning the other way on the target
  double worst_share = 0;            // the largest reversed share of a pair with enough judged triples
  // When the set is inconsistent: the pairs (0-based, into the pairs given) to blame: the exchanged
  // ones, two by two, or for a mirror image the fewest that take part in the reversed triples (while each
  // has at least half of reversed_share of its own reversed), most involved first. Empty otherwise.
  std::vector<int> reversed_pairs;
};

// Compares the landmarks' order on the two surfaces; never throws for a consistent or inconsistent set.
// @param[in] pairs   checked feature pairs (indices in range, no vertex twice); fewer than 4 are never reversed
// @param[in] Vs, Fs  the source mesh, consistently oriented
// @param[in] Vt, Ft  the target mesh, consistently oriented
LandmarkOrderReport compare_landmark_order(const std::vector<FeaturePair>& pairs, const VerticesRef& Vs,
                                           const FacesRef& Fs, const VerticesRef& Vt, const FacesRef& Ft,
                                           WarpDomain domain, const LandmarkOrderOptions& options = {});

// compare_landmark_order, and a refusal when some pairs are reversed.
// @return the comparison, when no pair is reversed
// @throws InvalidPairsError naming the reversed pairs (numbered from 1, or by name) in one line
LandmarkOrderReport check_landmark_order(const std::vector<FeaturePair>& pairs, const VerticesRef& Vs,
                                         const FacesRef& Fs, const VerticesRef& Vt, const FacesRef& Ft,
                                         WarpDomain domain, const LandmarkOrderOptions& options = {});

}  // namespace meshmorph
