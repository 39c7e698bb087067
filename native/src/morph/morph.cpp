#include "meshmorph/morph/morph.h"

#include <chrono>
#include <future>

#include "detail/linear_subdivision.h"
#include "detail/plane_barycentric.h"
#include "meshmorph/error.h"
#include "meshmorph/metamesh/surface_distance.h"
#include "meshmorph/morph/check_landmark_order.h"
#include "meshmorph/morph/check_pairs.h"
#include "meshmorph/parameterize/parameterize.h"
#include "meshmorph/validate/validate_mesh.h"
#include "repair_inputs.h"

namespace meshmorph {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// One input's intermediate meshes: the simplified mesh its sphere map started from, in the input's
// coordinates (collapses keep positions), and its map before and after alignment.
void keep_stages(const std::string& side, const VerticesRef& V, const FacesRef& F, const Parameterization& map,
                 const MatrixX3d* aligned, std::vector<MorphStage>& stages) {
  if (!map.simplified_index.empty()) {
    MorphStage simplified{side + "_simplified", {MatrixX3d(static_cast<Eigen::Index>(map.simplified_index.size()), 3),
                                                 map.simplified_faces},
                          map.simplified_index};
    for (std::size_t i = 0; i < map.simplified_index.size(); ++i)
      simplified.mesh.V.row(static_cast<Eigen::Index>(i)) = V.row(map.simplified_index[i]);
    stages.push_back(std::move(simplified));
  }
  stages.push_back({side + "_map", {map.P, MatrixX3i(F)}, {}});
  if (aligned) stages.push_back({side + "_aligned", {*aligned, MatrixX3i(F)}, {}});
}

// Surface points on a mesh subdivided `levels` times by subdivide_linear, carried to the faces it was
// made from: sub-face 4 f + k of face f has the corners below, as barycentric coordinates in f.
void to_unsubdivided(std::vector<SurfacePoint>& points, int levels) {
  static const double kCorners[4][3][3] = {{{1, 0, 0}, {.5, .5, 0}, {.5, 0, .5}},
                                           {{0, 1, 0}, {0, .5, .5}, {.5, .5, 0}},
                                           {{0, 0, 1}, {.5, 0, .5}, {0, .5, .5}},
                                           {{.5, .5, 0}, {0, .5, .5}, {.5, 0, .5}}};
  for (SurfacePoint& p : points)
    for (int level = 0; level < levels; ++level) {
      const int k = p.face % 4;
      Eigen::Vector3d parent = Eigen::Vector3d::Zero();
      for (int c = 0; c < 3; ++c)
        parent += p.bary[c] * Eigen::Vector3d(kCorners[k][c][0], kCorners[k][c][1], kCorners[k][c][2]);
      p.face /= 4;
      p.bary = parent;
    }
}

// Each point's closest point on the surface (V, F), as a face and barycentric coordinates in it.
std::vector<SurfacePoint> closest_points(const MatrixX3d& P, const VerticesRef& V, const FacesRef& F) {
  const SurfaceDistanceField field(V, F);
  std::vector<SurfacePoint> out(static_cast<std::size_t>(P.rows()));
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const ClosestPoint c = field.closest(P.row(i).transpose());
    const Eigen::Vector3d a = V.row(F(c.face, 0)), b = V.row(F(c.face, 1)), d = V.row(F(c.face, 2));
    out[static_cast<std::size_t>(i)] = {c.face, detail::plane_barycentric(a, b, d, c.point)};
  }
  return out;
}

}  // namespace

MorphMethod parse_morph_method(const std::string& name) {
  if (name == "common") return MorphMethod::kCommon;
  if (name == "thesis") return MorphMethod::kThesis;
  throw std::invalid_argument("unknown morph method '" + name + "' (common or thesis)");
}

const char* to_string(MorphMethod method) { return method == MorphMethod::kCommon ? "common" : "thesis"; }

MatrixX3d MorphResult::at(double t) const { return ((1.0 - t) * source + t * target).eval(); }

MorphResult morph(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Vt, const FacesRef& Ft,
                  const std::vector<FeaturePair>& pairs, const MorphOptions& options) {
  if (options.repair.any()) {  // input preparation: repaired inputs are morphed with the repairs off
    if (options.progress && !options.progress(0.0, "repair")) throw CancelledError("the morph was cancelled");
    RepairOptions repair = options.repair;
    if (options.progress) repair.keep_going = [&options] { return options.progress(0.0, "repair"); };
    const RepairedInputs repaired = repair_inputs(Vs, Fs, Vt, Ft, pairs, repair);
    if (repaired.changed) {
      MorphOptions unrepaired = options;
      unrepaired.repair = parse_repair_level("none");
      MorphResult result = morph_repaired(repaired, Vs.rows(), Fs.rows(), Vt.rows(), Ft.rows(),
                                          [&](const RepairedInputs& in) {
        return morph(in.source.V, in.source.F, in.target.V, in.target.F, in.pairs, unrepaired);
      });
      // The locations are on the repaired meshes' faces (and faces may have been dropped since): found
      // again on the faces given, so that they index what the caller has.
      result.on_source = closest_points(result.source, Vs, Fs);
      result.on_target = closest_points(result.target, Vt, Ft);
      return result;
    }
  }
  const auto start = Clock::now();
  auto report_progress = [&](double fraction, const std::string& stage) {
    if (options.progress && !options.progress(fraction, stage)) throw CancelledError("the morph was cancelled");
  };
  // Each stage polls `progress` from inside its long loops through its options' keep_going.
  auto keep_going_at = [&](double fraction, const char* stage) -> std::function<bool()> {
    if (!options.progress) return {};
    return [&options, fraction, stage] { return options.progress(fraction, stage); };
  };
  MorphResult result;
  MorphReport& r = result.report;

  report_progress(0.0, "validate");
  auto t = Clock::now();
  const MeshReport source_mesh = validate_mesh(Vs, Fs);
  report_progress(0.05, "validate");
  const MeshReport target_mesh = validate_mesh(Vt, Ft);
  require_supported(source_mesh, "source");
  require_supported(target_mesh, "target");
  MESHMORPH_REQUIRE(source_mesh.topology == target_mesh.topology, InvalidMeshError,
                    "the source is ", to_string(source_mesh.topology), "-like but the target is ",
                    to_string(target_mesh.topology), "-like; both must be closed or both disk-like");
  const WarpDomain domain = source_mesh.topology == Topology::kSphere ? WarpDomain::kSphere : WarpDomain::kDisk;
  r.domain = source_mesh.topology;
  r.source_input = {Vs.rows(), Fs.rows()};
  r.target_input = {Vt.rows(), Ft.rows()};
  check_pairs(pairs, Fs, Vs.rows(), Ft, Vt.rows(), domain == WarpDomain::kDisk);
  r.seconds["validate"] = since(t);

  // A mesh of a few large faces (a cube, a tetrahedron) is first subdivided in 3D, which keeps its
  // surface and its vertex indices exactly. The common method lifts through the maps by central
  // projection, which needs every map face within a hemisphere; the thesis method's warp folds such
  // faces, and its metamesh, refined against a map of a few faces that each span a quarter of the
  // sphere, grew without end (a cube into a UV sphere passed 2 million vertices).
  constexpr Eigen::Index kFewestVertices = 500;
  if (Vs.rows() < kFewestVertices || Vt.rows() < kFewestVertices) {
    const auto finer = [&](const VerticesRef& V, const FacesRef& F, int& levels) {
      TriangleMesh m{V, F};
      for (levels = 0; m.V.rows() < kFewestVertices; ++levels) m = detail::subdivide_linear(m.V, m.F);
      return m;
    };
    int source_levels = 0, target_levels = 0;
    const TriangleMesh s = finer(Vs, Fs, source_levels), tt = finer(Vt, Ft, target_levels);
    MorphResult finer_result = morph(s.V, s.F, tt.V, tt.F, pairs, options);
    finer_result.report.subdivided = {source_levels, target_levels};
    finer_result.report.source_input = r.source_input;
    finer_result.report.target_input = r.target_input;
    to_unsubdivided(finer_result.on_source, source_levels);
    to_unsubdivided(finer_result.on_target, target_levels);
    return finer_result;
  }

  if (options.method == MorphMethod::kCommon) {
    // The common method carries any consistent set; a set whose landmarks are in another order on the
    // target (left and right swapped) is refused here, before the heavy work. The thesis path refuses
    // in its warp.
    t = Clock::now();
    r.landmark_order = check_landmark_order(pairs, Vs, Fs, Vt, Ft, domain);
    r.seconds["landmark_order"] = since(t);
  }

  report_progress(0.1, "parameterize");
  t = Clock::now();
  // The two maps are independent: the target's is made on a second thread meanwhile.
  const std::function<bool()> keep_parameterizing = keep_going_at(0.1, "parameterize");
  auto target_job = std::async(std::launch::async,
                               [&] { return parameterize(Vt, Ft, target_mesh, ParamMethod::kDefault, keep_parameterizing); });
  Parameterization source_map;
  try {
    source_map = parameterize(Vs, Fs, source_mesh, ParamMethod::kDefault, keep_parameterizing);
  } catch (...) {
    target_job.wait();  // the job reads Vt and Ft, which the caller may free once this throws
    throw;
  }
  const Parameterization target_map = target_job.get();
  r.seconds["parameterize"] = since(t);
  r.source_map = source_map.report;
  r.target_map = target_map.report;
  MESHMORPH_REQUIRE(source_map.valid && target_map.valid, Error, "a parameterization folded");

  r.method = options.method;
  r.pairs = pairs.size();
  MatrixX3d source_shape, target_shape;
  if (options.method == MorphMethod::kCommon) {
    report_progress(0.7, "correspond");
    t = Clock::now();
    CommonTriangulationOptions common = options.common;
    common.keep_going = [&] { return !options.progress || options.progress(0.8, "correspond"); };
    CommonTriangulation T =
        build_common_triangulation(Vs, Fs, source_map.P, Vt, Ft, target_map.P, domain, pairs, common);
    r.seconds["correspond"] = since(t);
    r.correspondence = T.report;
    r.landmark_gap = T.report.landmarks.landmark_error;
    r.metamesh = {T.source.rows(), T.F.rows()};
    r.tolerance_percent = options.common.tolerance_percent;
    if (options.keep_stages) {
      keep_stages("source", Vs, Fs, source_map, nullptr, result.stages);
      keep_stages("target", Vt, Ft, target_map, nullptr, result.stages);
      result.stages.push_back({"common_source_domain", {T.source_domain, T.F}, {}});
      result.stages.push_back({"common_target_domain", {T.target_domain, T.F}, {}});
    }
    // The embeddings are certified fold-free; the lifted shapes are checked too, so that a failure of
    // the method (it still has one on some disk pairs: faces lifted to one rim point) is an error,
    // not a broken mesh.
    for (const MatrixX3d* shape : {&T.source, &T.target}) {
      report_progress(0.9, "correspond");  // each check takes a few tenths of a second at 150,000 vertices
      const MeshReport lifted = validate_mesh(*shape, T.F);
      MESHMORPH_REQUIRE(lifted.topology == source_mesh.topology, InvalidMeshError, "the common method's metamesh is not a valid ",
                        to_string(source_mesh.topology), "-like mesh at t = ", shape == &T.source ? 0 : 1, " (",
                        lifted.reasons.empty() ? "" : lifted.reasons.front(),
                        "); the thesis method (--method thesis) may morph these inputs");
    }
    result.F = std::move(T.F);
    result.on_source = std::move(T.on_source);
    result.on_target = std::move(T.on_target);
    source_shape = std::move(T.source);
    target_shape = std::move(T.target);
  } else {
    report_progress(0.7, "align");
    t = Clock::now();
    AlignOptions align = options.align;
    align.keep_going = keep_going_at(0.7, "align");
    const AlignResult aligned = align_features(source_map.P, Fs, target_map.P, Ft, domain, pairs, align);
    r.seconds["align"] = since(t);
    if (options.keep_stages) {
      keep_stages("source", Vs, Fs, source_map, &aligned.source, result.stages);
      keep_stages("target", Vt, Ft, target_map, &aligned.target, result.stages);
    }
    r.landmark_gap = aligned.landmark_gap;
    r.source_warp = aligned.source_report;
    r.target_warp = aligned.target_report;

    report_progress(0.85, "metamesh");
    t = Clock::now();
    MetameshOptions metamesh = options.metamesh;
    metamesh.keep_going = keep_going_at(0.85, "metamesh");
    PseudoMetamesh mm = build_pseudo_metamesh(Vs, Fs, aligned.source, Vt, Ft, aligned.target, domain, metamesh);
    r.seconds["metamesh"] = since(t);
    r.metamesh = {mm.param.rows(), mm.F.rows()};
    r.thesis_metamesh = ThesisMetameshReport{mm.max_depth,     mm.crowded_faces, mm.inserted_vertices,
                                             mm.error_splits,  mm.coarse_faces,  mm.red_splits,
                                             mm.green_splits,  mm.blue_splits,   options.metamesh.max_error_percent};
    result.F = std::move(mm.F);
    result.on_source = std::move(mm.on_source);
    result.on_target = closest_points(mm.target, Vt, Ft);
    source_shape = std::move(mm.source);
    target_shape = std::move(mm.target);
  }
  report_progress(0.95, "measure");
  t = Clock::now();
  // How closely the metamesh takes each shape: two-sided Hausdorff, % of each input's diagonal. The
  // two are independent; the source's is measured on a second thread (its future waits for it, also
  // when the target's throws), so that their grids are built at the same time.
  const std::function<bool()> keep_measuring = keep_going_at(0.95, "measure");
  auto source_error = std::async(std::launch::async,
                                 [&] { return hausdorff_percent(source_shape, result.F, Vs, Fs, keep_measuring); });
  const double target_error = hausdorff_percent(target_shape, result.F, Vt, Ft, keep_measuring);
  r.source_hausdorff_percent = source_error.get();
  r.target_hausdorff_percent = target_error;
  r.seconds["measure"] = since(t);
  result.source = std::move(source_shape);
  result.target = std::move(target_shape);
  r.seconds["total"] = since(start);
  report_progress(1.0, "done");
  return result;
}

}  // namespace meshmorph
