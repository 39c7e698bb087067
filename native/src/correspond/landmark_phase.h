#pragma once
// Phases 1 and 2 of the common triangulation: pull T's landmark vertices onto the target's landmark
// positions in the target's domain, then, with the landmarks held exactly, lower the distortion.

#include <functional>
#include <string>
#include <vector>

#include "correspond/barrier_newton.h"
#include "correspond/map_walk.h"
#include "meshmorph/correspond/common_triangulation.h"

namespace meshmorph::correspond {

using PhaseReport = CorrespondPhaseReport;

struct Landmark {
  int vertex = -1;     // in T
  Vec3 goal;           // its partner's position in the target's domain
  bool fixed = false;  // arrived: held exactly at its goal from then on
};

// Called inside the loops; returning false cancels (CancelledError).
using KeepGoing = std::function<bool()>;
// Throws CancelledError where keep_going is given and says stop: the one check of the correspondence's
// loops and steps (the per-element loops poll through detail::CancelCheck instead, see
// for_each_until_cancelled).
void check_cancel(const KeepGoing& keep_going);

// Phase 1. Moves T.b until every landmark is exactly at its goal: at once where the landmark cage's map
// (landmark_cage.h) folds no face of T, else in increments: each proposes a smooth
// motion of the whole embedding that carries the landmarks part of the way (the thesis's RBF field),
// and where that motion would fold, the embedding is pulled toward it under the symmetric Dirichlet
// barrier instead (the motion as a soft goal, relative to the embedding before the increment), so it
// bends around the fold. Edges around a landmark whose pull stalls are split. Never folds: every
// accepted step keeps all faces positive.
// @throws InvalidPairsError naming the pairs (by `names`) that did not arrive within the bounds
PhaseReport pull_landmarks(CommonMesh& T, std::vector<Landmark>& landmarks, const std::vector<std::string>& names,
                           const KeepGoing& keep_going);

// Phase 2. With the landmarks held, Newton on the distortion of the map between the two surfaces:
// each face of T lifted onto the source (T.a holds still) against the same face lifted onto the
// target through T.b (SurfaceTerm), beside the domains' own term, which keeps the barrier. Until it
// stops improving (bounded). The report's energy is the surfaces' term per unit area (4: isometric).
PhaseReport relax_distortion(CommonMesh& T, const std::vector<Landmark>& landmarks, const InputMap& source,
                             const InputMap& target, const KeepGoing& keep_going, int max_iterations = 40);

}  // namespace meshmorph::correspond
