#include "correspond/landmark_phase.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <cstdio>
#include <cstdlib>

#include "correspond/approximation_phase.h"
#include "correspond/landmark_cage.h"
#include "correspond/symmetric_dirichlet.h"
#include "detail/orientation.h"
#include "meshmorph/error.h"
#include "meshmorph/warp/rbf_interpolant.h"

namespace meshmorph::correspond {
namespace {

using Clock = std::chrono::steady_clock;

double largest_gap(const CommonMesh& T, const std::vector<Landmark>& landmarks) {
  double gap = 0;
  for (const Landmark& l : landmarks)
    if (!l.fixed) gap = std::max(gap, (T.b[l.vertex] - l.goal).norm());
  return gap;
}

std::vector<std::vector<int>> faces_around(const CommonMesh& T) {
  std::vector<std::vector<int>> around(static_cast<std::size_t>(T.vertices()));
  for (std::size_t f = 0; f < T.faces.size(); ++f)
    for (const int v : T.faces[f]) around[v].push_back(static_cast<int>(f));
  return around;
}

// Whether a landmark is within a quarter of its shortest ring edge of its goal.
bool close_to_goal(const CommonMesh& T, const Landmark& l, const std::vector<int>& ring) {
  double shortest = std::numeric_limits<double>::infinity();
  for (const int f : ring)
    for (const int v : T.faces[f])
      if (v != l.vertex) shortest = std::min(shortest, (T.b[v] - T.b[l.vertex]).norm());
  return (T.b[l.vertex] - l.goal).norm() <= 0.25 * shortest;
}

// Puts a landmark exactly on its goal where it is already close and its faces stay positive there.
bool try_snap(CommonMesh& T, Landmark& l, const std::vector<int>& ring) {
  if (!close_to_goal(T, l, ring)) return false;
  const Vec3 before = T.b[l.vertex];
  T.b[l.vertex] = l.goal;
  for (const int f : ring) {
    const Face& face = T.faces[f];
    if (!detail::positive(T.sphere, T.b[face[0]], T.b[face[1]], T.b[face[2]])) {
      T.b[l.vertex] = before;
      return false;
    }
  }
  l.fixed = true;
  return true;
}

// A point t of the way from p to q: along the great circle on the sphere, along the circle for two
// rim points of the disk, straight inside it.
Vec3 along(const CommonMesh& T, bool rim, const Vec3& p, const Vec3& q, double t) {
  if (t >= 1) return q;
  if (!T.sphere && !rim) return p + t * (q - p);
  if (!T.sphere) {
    const double from = std::atan2(p.y(), p.x());
    double turn = std::atan2(q.y(), q.x()) - from;
    turn = std::remainder(turn, 2 * M_PI);
    return Vec3(std::cos(from + t * turn), std::sin(from + t * turn), 0);
  }
  const double angle = std::acos(std::clamp(p.dot(q), -1.0, 1.0));
  if (angle < 1e-15) return q;
  return (std::sin((1 - t) * angle) * p + std::sin(t * angle) * q) / std::sin(angle);
}

// Back into the domain: onto the sphere, or for the disk the rim onto the circle and the rest inside it.
Vec3 into_domain(const CommonMesh& T, int i, Vec3 p) {
  if (T.sphere) return p.normalized();
  p.z() = 0;
  if (T.rim[i] || p.norm() > 1) p.normalize();
  return p;
}

std::optional<LandmarkCage> landmark_cage(const CommonMesh& T, const std::vector<Landmark>& landmarks) {
  if (!T.sphere) return std::nullopt;
  std::vector<Vec3> now, goals;
  for (const Landmark& l : landmarks) now.push_back(T.b[l.vertex]), goals.push_back(l.goal);
  return LandmarkCage::build(now, goals);
}

// Where the great-circle arc p-q crosses the edge u-v of T in the b embedding: the fraction of the
// way along the chord from b[u] to b[v]; -1 where they do not cross (touching at an end is no crossing).
double arc_crossing(const Vec3& p, const Vec3& q, const Vec3& u, const Vec3& v) {
  const Vec3 n = p.cross(q), m = u.cross(v);
  const double su = n.dot(u), sv = n.dot(v), sp = m.dot(p), sq = m.dot(q);
  if (!((su > 0 && sv < 0) || (su < 0 && sv > 0)) || !((sp > 0 && sq < 0) || (sp < 0 && sq > 0))) return -1;
  if ((p + q).dot(u + v) <= 0) return -1;  // the two great circles meet on the far side
  return su / (su - sv);
}

// Makes every edge of the cage a chain of T's edges in the b embedding: each edge of T that the cage
// edge's arc crosses is split where it crosses (at the same fraction of its chord in a). Then no face
// of T straddles a crease of the cage's map, whose motion is linear on each face and so folds none.
// Splits that the exact test finds would leave a face not positive are skipped. Returns the splits.
int conform_to_cage(CommonMesh& T, const std::vector<Landmark>& landmarks, const LandmarkCage& cage) {
  std::set<std::pair<int, int>> cage_edges;
  for (const auto& t : cage.triangles())
    for (int k = 0; k < 3; ++k)
      cage_edges.insert(std::minmax(landmarks[t[k]].vertex, landmarks[t[(k + 1) % 3]].vertex));
  int splits = 0;
  for (const auto& [i, j] : cage_edges) {
    const Vec3 p = T.b[i], q = T.b[j];
    std::vector<std::pair<std::pair<int, int>, double>> crossed;
    {
      std::set<std::pair<int, int>> seen;
      for (const Face& f : T.faces)
        for (int k = 0; k < 3; ++k) {
          const auto e = std::minmax(f[k], f[(k + 1) % 3]);
          if (e.first == i || e.first == j || e.second == i || e.second == j || !seen.insert(e).second) continue;
          const double mu = arc_crossing(p, q, T.b[e.first], T.b[e.second]);
          if (mu > 0 && mu < 1) crossed.push_back({e, mu});
        }
    }
    EdgeFaces edges(T.faces);
    for (const auto& [e, mu] : crossed) {
      const auto [u, v] = e;
      const Vec3 a = (T.a[u] + mu * (T.a[v] - T.a[u])).normalized();
      const Vec3 b = (T.b[u] + mu * (T.b[v] - T.b[u])).normalized();
      if (!split_keeps_positive(T, edges, u, v, a, b)) continue;
      split_edge_at(T, edges, u, v, a, b);
      ++splits;
    }
  }
  return splits;
}

// Carries every landmark onto its goal at once by the cage's motion (see landmark_cage.h), where it
// folds no face of T, or none once T follows the cage's edges (conform_to_cage: the faces it folds
// straddle a crease of the map, which no amount of subdividing straightens). Returns whether it did.
bool carry_by_cage(CommonMesh& T, std::vector<Landmark>& landmarks, bool& conformed, PhaseReport& report) {
  const auto cage = landmark_cage(T, landmarks);
  if (!cage) return false;
  const auto moved = [&](const CommonMesh& mesh) {
    CommonMesh out = mesh;
    for (int i = 0; i < mesh.vertices(); ++i) out.b[i] = (*cage)(mesh.b[i]);
    for (std::size_t k = 0; k < landmarks.size(); ++k) out.b[landmarks[k].vertex] = landmarks[k].goal;
    return out;
  };
  CommonMesh candidate = moved(T);
  int splits = 0;
  if (!all_positive(candidate, candidate.b)) {
    if (conformed) return false;  // once per phase: the landmarks have moved since
    conformed = true;
    // On a copy: where the motion still folds, the increments go on from T as it was (the splits
    // along the arcs would only crowd them).
    CommonMesh refined = T;
    splits = conform_to_cage(refined, landmarks, *cage);
    candidate = moved(refined);
    if (!all_positive(candidate, candidate.b)) return false;
  }
  T = std::move(candidate);
  for (Landmark& l : landmarks) l.fixed = true;
  ++report.iterations;
  report.edge_splits += splits;
  report.carried_by_cage = true;
  return true;
}

// The smooth motion that takes the free landmarks to `goals`: the thesis's RBF field (CTPS C2a,
// support radius 2), fitted to the free landmarks and to the arrived ones (which stay).
std::vector<Vec3> proposed_motion(const CommonMesh& T, const std::vector<Landmark>& landmarks,
                                  const std::vector<Vec3>& goals) {
  const Eigen::Index n = static_cast<Eigen::Index>(landmarks.size());
  MatrixX3d C(n, 3), D(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    C.row(k) = T.b[landmarks[k].vertex].transpose();
    D.row(k) = (goals[k] - T.b[landmarks[k].vertex]).transpose();
  }
  MatrixX3d P(T.vertices(), 3);
  for (int i = 0; i < T.vertices(); ++i) P.row(i) = T.b[i].transpose();
  const MatrixX3d moved = P + fit_rbf(C, D, RadialBasis::kCtpsC2a, 2.0).evaluate(P);
  std::vector<Vec3> out(T.b.size());
  for (int i = 0; i < T.vertices(); ++i) out[i] = into_domain(T, i, moved.row(i).transpose());
  for (Eigen::Index k = 0; k < n; ++k) out[landmarks[k].vertex] = goals[k];
  return out;
}

// More freedom around a stalled landmark: every edge of the faces around it is split once.
int split_around(CommonMesh& T, int vertex) {
  std::set<std::pair<int, int>> edges;
  for (std::size_t f = 0; f < T.faces.size(); ++f) {
    const Face& face = T.faces[f];
    if (std::find(face.begin(), face.end(), vertex) == face.end()) continue;
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(face[k], face[(k + 1) % 3]));
  }
  EdgeFaces edge_faces(T.faces);
  for (const auto& [u, v] : edges) split_edge(T, edge_faces, u, v);
  return static_cast<int>(edges.size());
}

}  // namespace

void check_cancel(const KeepGoing& keep_going) {
  if (keep_going && !keep_going()) throw CancelledError("the morph was cancelled");
}

PhaseReport pull_landmarks(CommonMesh& T, std::vector<Landmark>& landmarks, const std::vector<std::string>& names,
                           const KeepGoing& keep_going) {
  const auto start = Clock::now();
  PhaseReport report;
  // Bounds: increments, Newton steps within one, and remeshing rounds.
  constexpr int kMaxIncrements = 400, kStepsPerIncrement = 6, kMaxRemeshing = 12;
  constexpr double kLargestIncrement = 0.25;  // in the domain's units (chord lengths)
  double increment = kLargestIncrement;
  int remeshing = 0, increments = 0;
  bool conformed = false;  // T made to follow the cage's edges (once)
  // The faces around each vertex; T's faces change only by split_around below (carry_by_cage ends the
  // phase when it changes them).
  auto around = faces_around(T);
  while (increments++ < kMaxIncrements) {
    check_cancel(keep_going);
    // Landmarks are held only once all of them are close: one held early can stand in the way of
    // another (its goal beyond the held one's edge), which no later step could undo.
    if (std::all_of(landmarks.begin(), landmarks.end(), [&](const Landmark& l) { return l.fixed || close_to_goal(T, l, around[l.vertex]); }))
      for (Landmark& l : landmarks)
        if (!l.fixed) try_snap(T, l, around[l.vertex]);
    if (std::all_of(landmarks.begin(), landmarks.end(), [](const Landmark& l) { return l.fixed; })) break;
    const double gap = largest_gap(T, landmarks);
    if (carry_by_cage(T, landmarks, conformed, report)) break;
    // This increment's goals: every free landmark the same fraction of its remaining way.
    const double fraction = std::min(1.0, increment / gap);
    std::vector<Vec3> goals;
    for (const Landmark& l : landmarks)
      goals.push_back(l.fixed ? l.goal : along(T, !T.sphere && T.rim[l.vertex], T.b[l.vertex], l.goal, fraction));
    const std::vector<Vec3> proposal = proposed_motion(T, landmarks, goals);
    CommonMesh candidate = T;
    candidate.b = proposal;
    if (all_positive(candidate, candidate.b)) {  // the smooth motion folds nothing: take it as it is
      T.b = proposal;
      ++report.iterations;
      increment = std::min(kLargestIncrement, 2 * increment);
      continue;
    }
    // Follow the motion as far as the barrier lets every face stay positive.
    std::vector<char> held(T.b.size(), 0);
    for (const Landmark& l : landmarks) held[l.vertex] = l.fixed;
    const BarrierNewton solver(T, T.b, held);
    std::vector<Pull> pulls;
    const double weight = 1.0;  // per vertex; see the header: a mismatch d costs about d^2 in either term
    for (int i = 0; i < T.vertices(); ++i)
      if (!held[i]) pulls.push_back({i, proposal[i], weight});
    for (std::size_t k = 0; k < landmarks.size(); ++k)
      if (!landmarks[k].fixed) pulls.push_back({landmarks[k].vertex, goals[k], 1e3 * weight});
    for (int s = 0; s < kStepsPerIncrement; ++s) {
      const NewtonStep step = solver.step(T, pulls);
      ++report.iterations;
      if (step.step == 0 || step.energy_before - step.energy_after < 1e-6 * step.energy_before) break;
    }
    const double next_gap = largest_gap(T, landmarks);
    if (next_gap < gap - 0.25 * std::min(increment, gap)) continue;  // fair progress
    {
      // The last stretch, where the smooth motion and the barrier disagree: the free landmarks alone
      // pulled to their partners (over less than their rings' size, a point pull bends nothing far).
      const BarrierNewton alone(T, T.b, held);
      std::vector<Pull> last;
      for (const Landmark& l : landmarks)
        if (!l.fixed) last.push_back({l.vertex, l.goal, 1e3});
      for (int s = 0; s < kStepsPerIncrement; ++s) {
        const NewtonStep step = alone.step(T, last);
        ++report.iterations;
        if (step.step == 0) break;
      }
      if (largest_gap(T, landmarks) < 0.75 * next_gap) continue;
    }
    increment *= 0.5;
    ++report.weight_raises;
    if (increment > 1e-3 * kLargestIncrement) continue;
    // The motion cannot carry the landmarks further with these triangles: give them more.
    if (remeshing++ >= kMaxRemeshing) break;
    for (const Landmark& l : landmarks)
      if (!l.fixed) report.edge_splits += split_around(T, l.vertex);
    around = faces_around(T);
    increment = kLargestIncrement;
  }
  std::string late;
  for (std::size_t k = 0; k < landmarks.size(); ++k)
    if (!landmarks[k].fixed) late += (late.empty() ? "" : ", ") + names[k];
  MESHMORPH_REQUIRE(late.empty(), InvalidPairsError, "the feature pairs ", late,
                    " could not be brought together without folding the map (", report.iterations,
                    " steps, ", report.edge_splits, " edge splits)");
  for (const Landmark& l : landmarks) report.landmark_error = std::max(report.landmark_error, (T.b[l.vertex] - l.goal).norm());
  const BarrierNewton measure(T, T.a, std::vector<char>(T.b.size(), 0));
  report.energy = measure.energy(T, T.b, {}) / measure.reference_area();
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return report;
}

namespace {

// The surfaces' term alone per unit area of the source: each face of T.b lifted onto the target (scaled)
// against its reference lifted onto the source; 4 where the map between the surfaces is a rotation.
double surface_distortion(const CommonMesh& T, const SurfaceTerm& term, double source_area) {
  Lifting on_target;
  lift(T, T.b, *term.target, on_target);
  double sum = 0;
  for (std::size_t f = 0; f < T.faces.size(); ++f) {
    if (!(term.references[f].area > 0)) continue;
    const Face& face = T.faces[f];
    sum += symmetric_dirichlet(term.references[f], term.scale * on_target.x[face[0]], term.scale * on_target.x[face[1]],
                               term.scale * on_target.x[face[2]]);
  }
  return sum / std::max(source_area, 1e-300);
}

}  // namespace

PhaseReport relax_distortion(CommonMesh& T, const std::vector<Landmark>& landmarks, const InputMap& source,
                             const InputMap& target, const KeepGoing& keep_going, int max_iterations) {
  const auto start = Clock::now();
  PhaseReport report;
  std::vector<char> held(T.b.size(), 0);
  for (const Landmark& l : landmarks) held[l.vertex] = 1;
  Lifting on_source, on_target;
  lift(T, T.a, source, on_source);
  lift(T, T.b, target, on_target);
  SurfaceTerm term;
  term.target = &target;
  double source_area = 0;
  for (const Face& f : T.faces) {
    // A face lifted onto no area of the source has no shape to keep: the domain term alone holds it.
    const std::vector<Vec3>& x = on_source.x;
    const bool flat = !((x[f[1]] - x[f[0]]).cross(x[f[2]] - x[f[0]]).norm() > 0);
    term.references.push_back(flat ? ReferenceTriangle{} : make_reference(x[f[0]], x[f[1]], x[f[2]]));
    source_area += term.references.back().area;
  }
  // The target's surface scaled to the source's area: the energy then judges the map's shape, not the
  // two surfaces' sizes.
  term.scale = std::sqrt(source_area / std::max(lifted_area(T.faces, on_target), 1e-300));
  const BarrierNewton domains(T, T.a, held);
  const double domain_area = domains.reference_area();
  // Rigid between the domains (one pair, or identical inputs: T.b a turned copy of T.a): nothing to
  // relax, and a Newton step on a T as large as an input's map (the factorization alone takes seconds
  // at 150,000 vertices) would change nothing.
  constexpr double kRigid = 4 * (1 + 1e-9);
  if (domains.energy(T, T.b, {}) > kRigid * domain_area && source_area > 0) {
    // Per unit area, the surfaces' term and half the domains': the domains' term keeps its barrier
    // (a face flat in a domain is infinite there) and holds T's faces where the surfaces alone would
    // stretch them far across a map's squeezed parts (on the 11 example sets, a weight of 0.3–0.7
    // gave about half the faces facing against of the domain's term alone; 0.1 and 1 gave more).
    constexpr double kDomainWeight = 0.5;
    term.weight = domain_area / source_area;
    term.domain_weight = kDomainWeight;
    const BarrierNewton solver(T, T.a, held, &term);
    while (report.iterations < max_iterations) {
      check_cancel(keep_going);
      const NewtonStep step = solver.step(T, {});
      ++report.iterations;
      if (step.step == 0 || step.energy_before - step.energy_after < 1e-4 * step.energy_before) break;
    }
  }
  for (const Landmark& l : landmarks) report.landmark_error = std::max(report.landmark_error, (T.b[l.vertex] - l.goal).norm());
  report.energy = surface_distortion(T, term, source_area);
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return report;
}

}  // namespace meshmorph::correspond
