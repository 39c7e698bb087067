#include "meshmorph/correspond/common_triangulation.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include "correspond/approximation_phase.h"
#include "correspond/coarse_domain.h"
#include "correspond/landmark_phase.h"
#include "detail/best_rotation.h"
#include "meshmorph/error.h"
#include "meshmorph/morph/check_pairs.h"
#include "meshmorph/parameterize/sphere_validity.h"

namespace meshmorph {
namespace {

using correspond::CommonMesh;
using correspond::Landmark;
using correspond::Vec3;
using correspond::rows_of;
using Clock = std::chrono::steady_clock;

double diagonal(const VerticesRef& V) { return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(); }

// Fold-free: every face positive by the exact test and, on the sphere, covering it once.
bool certified(const CommonMesh& T, const std::vector<Vec3>& embedding, const MatrixX3i& F) {
  if (!correspond::all_positive(T, embedding)) return false;
  if (!T.sphere) return true;
  return std::abs(check_sphere_embedding(rows_of(embedding), F).total_signed_area - 4 * M_PI) < 1e-6;
}

// The source's own map as T, in T's domain: exact at t = 0 by construction. Empty when carrying it over
// would fold a face (the disk's ray stretch can turn a sliver of the map).
CommonMesh source_map_triangulation(const correspond::InputMap& source, bool sphere) {
  CommonMesh T;
  T.sphere = sphere;
  const MatrixX3i& F = source.F();
  for (Eigen::Index f = 0; f < F.rows(); ++f) T.faces.push_back({F(f, 0), F(f, 1), F(f, 2)});
  for (Eigen::Index i = 0; i < source.S().rows(); ++i) T.a.push_back(source.from_map(source.S().row(i).transpose()));
  T.rim.assign(T.a.size(), 0);
  if (!sphere) {
    correspond::EdgeFaces edges(T.faces);
    for (const correspond::Face& face : T.faces)
      for (int k = 0; k < 3; ++k)
        if (edges.of(face[k], face[(k + 1) % 3])[1] < 0) T.rim[face[k]] = T.rim[face[(k + 1) % 3]] = 1;
    for (int i = 0; i < T.vertices(); ++i)
      if (T.rim[i]) T.a[i].normalize();
  }
  T.b = T.a;
  if (!correspond::all_positive(T, T.a)) return {};
  return T;
}

// T with the source's landmarks as vertices; its target embedding the source's domain turned toward the
// target's landmarks (a rotation folds nothing).
// Where that rotation alone already puts every landmark on its partner (two copies of one mesh, a single
// pair), nothing is left for the landmark phase to move, and T is the source's map itself: its t = 0
// shape is then the source exactly, and two identical inputs give the identity. Otherwise T is the coarse
// domain triangulation (see coarse_domain.h for why not the map: the landmark pull stalls on it).
// Landmark positions are in T's domain: the maps' own points carried by from_map (the identity on the
// sphere; on the disk from the map's rim polygon to the unit circle).
CommonMesh initial_triangulation(const correspond::InputMap& source, const correspond::InputMap& target, bool sphere,
                                 const std::vector<FeaturePair>& pairs, std::vector<Landmark>& landmarks) {
  const MatrixX3d& Ps = source.S();
  const MatrixX3d& Pt = target.S();
  std::vector<Vec3> sources, goals;
  for (const FeaturePair& p : pairs) {
    sources.push_back(source.from_map(Ps.row(p.source).transpose()));
    goals.push_back(target.from_map(Pt.row(p.target).transpose()));
  }
  Eigen::MatrixX3d A(static_cast<Eigen::Index>(pairs.size()), 3), B(static_cast<Eigen::Index>(pairs.size()), 3);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    A.row(static_cast<Eigen::Index>(k)) = sources[k].transpose();
    B.row(static_cast<Eigen::Index>(k)) = goals[k].transpose();
  }
  const Eigen::Matrix3d R = detail::best_rotation(A, B, sphere);
  constexpr double kAligned = 1e-9;  // domain units: rounding of the rotation, not a distance to travel
  double gap = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) gap = std::max(gap, (R * sources[k] - goals[k]).norm());
  CommonMesh T;
  std::vector<int> vertices;
  if (gap <= kAligned) T = source_map_triangulation(source, sphere);
  if (!T.faces.empty()) {
    for (const FeaturePair& p : pairs) vertices.push_back(p.source);
  } else {
    T = correspond::coarse_domain(sphere);
    vertices = correspond::insert_points(T, sources);
  }
  for (int i = 0; i < T.vertices(); ++i) T.b[i] = sphere ? Vec3((R * T.a[i]).normalized()) : Vec3(R * T.a[i]);
  if (!sphere)
    for (int i = 0; i < T.vertices(); ++i)
      if (T.rim[i]) T.b[i].normalize();
  for (std::size_t k = 0; k < pairs.size(); ++k) landmarks.push_back({vertices[k], goals[k], false});
  return T;
}

}  // namespace

nlohmann::json to_json(const CommonTriangulationReport& r) {
  const auto phase = [](const CorrespondPhaseReport& p) {
    return nlohmann::json{{"iterations", p.iterations},        {"edge_splits", p.edge_splits},
                          {"weight_raises", p.weight_raises},  {"landmark_error", p.landmark_error},
                          {"distortion", p.energy},            {"carried_by_cage", p.carried_by_cage},
                          {"fold_free", {{"source_domain", p.fold_free_source}, {"target_domain", p.fold_free_target}}},
                          {"seconds", p.seconds}};
  };
  const ApproximationReport& a = r.approximation;
  return {{"landmarks", phase(r.landmarks)},
          {"distortion", phase(r.distortion)},
          {"approximation",
           {{"rounds", a.rounds},
            {"edge_splits", a.edge_splits},
            {"edge_flips", a.edge_flips},
            {"refused_splits", a.refused_splits},
            {"point_insertions", a.point_insertions},
            {"edge_collapses", a.edge_collapses},
            {"against_collapses", a.against_collapses},
            {"cap_splits", a.cap_splits},
            {"mean_rounds", a.mean_rounds},
            {"source_max_error_percent", a.source_max_error},
            {"target_max_error_percent", a.max_error_percent},
            {"faces_over", a.faces_over},
            {"source_faces_facing_against", a.source_faces_facing_against},
            {"target_faces_facing_against", a.faces_facing_against},
            {"capped", a.capped},
            {"sampled_edges", a.sampled_edges},
            {"seconds", a.seconds}}},
          {"vertex_cap", r.vertex_cap},
          {"started_on_target", r.started_on_target},
          {"fold_free", {{"source_domain", r.fold_free_source}, {"target_domain", r.fold_free_target}}},
          {"seconds", r.seconds}};
}

namespace {

// The landmark phase could not carry every landmark onto its partner, starting from this side.
struct LandmarksStalled {
  std::string message;
};

correspond::RefineOptions refine_options(const CommonTriangulationOptions& options,
                                         const std::vector<Landmark>& landmarks, int vertices) {
  correspond::RefineOptions r;
  r.insert_worst_points = options.insert_worst_points;
  r.flips = options.flips;
  r.flip_faces_against = options.flip_faces_against;
  r.collapse_against = options.collapse_faces_against;
  r.split_caps = options.split_caps_against;
  r.mean_share = options.mean_share;
  r.fixed.assign(static_cast<std::size_t>(vertices), 0);
  for (const Landmark& l : landmarks) r.fixed[static_cast<std::size_t>(l.vertex)] = 1;
  return r;
}

// build_common_triangulation with T started on the source's side; LandmarksStalled when its pull stalls.
CommonTriangulation build_one_way(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Ps,
                                  const VerticesRef& Vt, const FacesRef& Ft, const VerticesRef& Pt,
                                  WarpDomain domain, const std::vector<FeaturePair>& pairs,
                                  const CommonTriangulationOptions& options) {
  const auto start = Clock::now();
  const bool sphere = domain == WarpDomain::kSphere;
  CommonTriangulation result;
  CommonTriangulationReport& report = result.report;
  report.vertex_cap = options.max_vertices > 0 ? options.max_vertices
                                               : static_cast<int>(2 * (Vs.rows() + Vt.rows()) + 20000);
  std::vector<std::string> names;
  for (std::size_t k = 0; k < pairs.size(); ++k) names.push_back(pair_label(pairs, k));

  const correspond::InputMap source(Vs, Ps, Fs, sphere), target(Vt, Pt, Ft, sphere);
  std::vector<Landmark> landmarks;
  CommonMesh T = initial_triangulation(source, target, sphere, pairs, landmarks);
  const auto certify = [&T](CorrespondPhaseReport& phase) {
    const MatrixX3i F = rows_of(T.faces);
    phase.fold_free_source = certified(T, T.a, F);
    phase.fold_free_target = certified(T, T.b, F);
  };
  try {
    report.landmarks = correspond::pull_landmarks(T, landmarks, names, options.keep_going);
  } catch (const InvalidPairsError& e) {
    throw LandmarksStalled{e.what()};
  }
  certify(report.landmarks);
  report.distortion = correspond::relax_distortion(T, landmarks, source, target, options.keep_going);
  certify(report.distortion);

  correspond::Lifting on_source, on_target;
  std::vector<int> renumbered;
  const double source_unit = diagonal(Vs) / 100.0, target_unit = diagonal(Vt) / 100.0;
  report.approximation = correspond::refine_onto_both(
      T, source, target, options.tolerance_percent * source_unit, options.tolerance_percent * target_unit,
      report.vertex_cap, on_source, on_target, options.keep_going,
      refine_options(options, landmarks, T.vertices()), &renumbered);
  for (Landmark& l : landmarks) l.vertex = renumbered[static_cast<std::size_t>(l.vertex)];
  const auto check = [&options] { correspond::check_cancel(options.keep_going); };
  check();
  report.approximation.source_max_error /= source_unit;
  report.approximation.max_error_percent /= target_unit;

  result.F.resize(static_cast<Eigen::Index>(T.faces.size()), 3);
  for (std::size_t f = 0; f < T.faces.size(); ++f)
    result.F.row(static_cast<Eigen::Index>(f)) << T.faces[f][0], T.faces[f][1], T.faces[f][2];
  result.source = rows_of(on_source.x);
  result.target = rows_of(on_target.x);
  result.on_source = std::move(on_source.on);
  result.on_target = std::move(on_target.on);
  // The landmarks land exactly on the feature vertices at both ends.
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    result.source.row(landmarks[k].vertex) = Vs.row(pairs[k].source);
    result.target.row(landmarks[k].vertex) = Vt.row(pairs[k].target);
  }
  result.source_domain = rows_of(T.a);
  result.target_domain = rows_of(T.b);
  check();
  report.fold_free_source = certified(T, T.a, result.F);
  check();
  report.fold_free_target = certified(T, T.b, result.F);
  MESHMORPH_REQUIRE(report.fold_free_source && report.fold_free_target, Error,
                    "internal: the common triangulation folded in the ",
                    report.fold_free_source ? "target's" : "source's", " domain");
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

// Source and target exchanged in a result (or a report) made the other way round.
void exchange_sides(CorrespondPhaseReport& r) { std::swap(r.fold_free_source, r.fold_free_target); }

void exchange_sides(CommonTriangulation& t) {
  std::swap(t.source, t.target);
  std::swap(t.source_domain, t.target_domain);
  std::swap(t.on_source, t.on_target);
  CommonTriangulationReport& r = t.report;
  exchange_sides(r.landmarks);
  exchange_sides(r.distortion);
  std::swap(r.approximation.source_max_error, r.approximation.max_error_percent);
  std::swap(r.approximation.source_faces_facing_against, r.approximation.faces_facing_against);
  std::swap(r.fold_free_source, r.fold_free_target);
}

}  // namespace

CommonTriangulation build_common_triangulation(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Ps,
                                               const VerticesRef& Vt, const FacesRef& Ft, const VerticesRef& Pt,
                                               WarpDomain domain, const std::vector<FeaturePair>& pairs,
                                               const CommonTriangulationOptions& options) {
  std::string stalled;
  try {
    return build_one_way(Vs, Fs, Ps, Vt, Ft, Pt, domain, pairs, options);
  } catch (const LandmarksStalled& e) {
    stalled = e.message;
  }
  // The pull starts from one input's map, and where the two maps disagree most about nearby landmarks
  // it can stall from one side and not from the other (the ground-truth cow with 50 landmarks: 340
  // steps from the source's side, 3 s from the target's). So it is tried once more the other way round.
  std::vector<FeaturePair> exchanged = pairs;
  for (FeaturePair& p : exchanged) std::swap(p.source, p.target);
  try {
    CommonTriangulation result = build_one_way(Vt, Ft, Pt, Vs, Fs, Ps, domain, exchanged, options);
    exchange_sides(result);
    result.report.started_on_target = true;
    return result;
  } catch (const LandmarksStalled&) {
    MESHMORPH_REQUIRE(false, InvalidPairsError, stalled, ", and also starting from the target's side");
  }
  return {};
}

}  // namespace meshmorph
