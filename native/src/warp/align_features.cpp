#include "meshmorph/warp/align_features.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include "detail/best_rotation.h"
#include "detail/boundary.h"
#include "detail/cancel_check.h"
#include "meshmorph/error.h"
#include "meshmorph/parameterize/sphere_validity.h"
#include "meshmorph/warp/mesh_quality.h"
#include "meshmorph/warp/rbf_interpolant.h"

namespace meshmorph {
namespace {

using Vec3 = Eigen::Vector3d;

// A point `t` of the way from a to b: along the great circle on the sphere, straight in the disk.
Vec3 along(WarpDomain domain, const Vec3& a, const Vec3& b, double t) {
  if (t >= 1.0) return b;  // exactly, so that paired vertices end on the same point
  if (domain == WarpDomain::kDisk) return a + t * (b - a);
  const double angle = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
  if (angle < 1e-15) return b;
  return (std::sin((1 - t) * angle) * a + std::sin(t * angle) * b) / std::sin(angle);
}

// Faces that are flipped or degenerate: on the sphere by det(p0, p1, p2), in the disk by the signed
// area in the plane.
std::vector<int> bad_faces(const MatrixX3d& P, const FacesRef& F, WarpDomain domain) {
  std::vector<int> bad;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Vec3 a = P.row(F(f, 0)), b = P.row(F(f, 1)), c = P.row(F(f, 2));
    const Vec3 e1 = b - a, e2 = c - a;
    const double l = std::max({e1.norm() * e2.norm(), e1.norm() * (c - b).norm(), e2.norm() * (c - b).norm()});
    const double det = domain == WarpDomain::kSphere ? e1.cross(e2).dot(a) : e1.x() * e2.y() - e1.y() * e2.x();
    if (!(det > 1e-12 * l)) bad.push_back(static_cast<int>(f));
  }
  return bad;
}

bool is_valid(const MatrixX3d& P, const FacesRef& F, WarpDomain domain) {
  if (!bad_faces(P, F, domain).empty()) return false;
  if (domain == WarpDomain::kSphere) return std::abs(check_sphere_embedding(P, F).total_signed_area - 4 * M_PI) < 1e-6;
  return true;
}

// Boundary vertices of a disk map are those on the unit circle; they stay on it.
std::vector<char> on_circle(const VerticesRef& P) {
  std::vector<char> out(static_cast<std::size_t>(P.rows()));
  for (Eigen::Index i = 0; i < P.rows(); ++i) out[i] = std::abs(P.row(i).norm() - 1.0) < 1e-9;
  return out;
}

void reproject(MatrixX3d& P, WarpDomain domain, const std::vector<char>& boundary) {
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    if (domain == WarpDomain::kSphere) {
      P.row(i).normalize();
    } else {
      P(i, 2) = 0.0;
      const double r = P.row(i).norm();
      if (boundary[i] || r > 1.0) P.row(i) /= r;  // boundary back onto the circle, interior inside it
    }
  }
}

std::string pair_name(const std::vector<std::string>& names, std::size_t k) {
  return k < names.size() && !names[k].empty() ? "'" + names[k] + "'" : "pair " + std::to_string(k);
}

}  // namespace

nlohmann::json to_json(const WarpReport& w) {
  return {{"steps", w.steps},          {"halvings", w.halvings}, {"fss_min", w.fss_min},
          {"fss_mean", w.fss_mean},    {"dis_percent", w.dis},   {"largest_travel", w.largest_travel},
          {"seconds", w.seconds}};
}

MatrixX3d warp_to_goals(const VerticesRef& P0, const FacesRef& F, WarpDomain domain, const std::vector<int>& controls,
                        const VerticesRef& goals, const std::vector<std::string>& names, const AlignOptions& options,
                        WarpReport& report) {
  const auto start_time = std::chrono::steady_clock::now();
  const std::size_t n = controls.size();
  const std::vector<char> boundary = domain == WarpDomain::kDisk ? on_circle(P0) : std::vector<char>();
  MatrixX3d P = P0;
  MatrixX3d start(static_cast<Eigen::Index>(n), 3);
  for (std::size_t k = 0; k < n; ++k) start.row(k) = P0.row(controls[k]);
  for (std::size_t k = 0; k < n; ++k)
    report.largest_travel = std::max(report.largest_travel, (goals.row(k) - start.row(k)).norm());

  // In the disk, a few boundary vertices hold still (as the thesis's test bed holds its boundary):
  // without them the field's translation part would push the rim out of the disk.
  std::vector<int> anchors;
  if (domain == WarpDomain::kDisk) {
    std::vector<std::pair<double, int>> rim;
    const std::set<int> moving(controls.begin(), controls.end());
    for (Eigen::Index i = 0; i < P0.rows(); ++i)
      if (boundary[i] && !moving.count(static_cast<int>(i))) rim.push_back({std::atan2(P0(i, 1), P0(i, 0)), static_cast<int>(i)});
    std::sort(rim.begin(), rim.end());
    constexpr std::size_t kAnchors = 48;
    for (std::size_t k = 0; k < std::min(kAnchors, rim.size()); ++k) anchors.push_back(rim[k * rim.size() / std::min(kAnchors, rim.size())].second);
  }
  const Eigen::Index m = static_cast<Eigen::Index>(n + anchors.size());

  double done = 0.0;  // fraction of the way from start to goals
  const double full_step = 1.0 / std::max(options.steps, 1);
  double step = full_step;
  int halvings_in_a_row = 0;
  MatrixX3d C(m, 3), D = MatrixX3d::Zero(m, 3), next_controls(static_cast<Eigen::Index>(n), 3);
  for (std::size_t k = 0; k < anchors.size(); ++k) C.row(static_cast<Eigen::Index>(n + k)) = P0.row(anchors[k]);
  // The pairs whose controls sit nearest the faces that fold in a rejected step: the ones to move.
  auto culprits = [&](const MatrixX3d& rejected) {
    std::set<std::size_t> near;
    for (const int f : bad_faces(rejected, F, domain)) {
      const Vec3 centre = (P.row(F(f, 0)) + P.row(F(f, 1)) + P.row(F(f, 2))).transpose() / 3.0;
      std::size_t nearest = 0;
      for (std::size_t k = 1; k < n; ++k)
        if ((C.row(k).transpose() - centre).norm() < (C.row(nearest).transpose() - centre).norm()) nearest = k;
      near.insert(nearest);
      if (near.size() >= 4) break;
    }
    std::string which;
    for (const std::size_t k : near) which += (which.empty() ? "" : ", ") + pair_name(names, k);
    return which;
  };
  const int max_attempts = 64 * std::max(options.steps, 1) + options.max_halvings;
  int attempts = 0;
  const detail::CancelCheck cancel(options.keep_going, "warp");
  while (done < 1.0 && n > 0) {
    cancel();
    const double t = done + step > 1.0 - 1e-12 ? 1.0 : done + step;
    for (std::size_t k = 0; k < n; ++k) {
      C.row(k) = P.row(controls[k]);
      next_controls.row(k) = along(domain, start.row(k).transpose(), goals.row(k).transpose(), t).transpose();
      D.row(k) = next_controls.row(k) - C.row(k);
    }
    MatrixX3d candidate = P + fit_rbf(C, D, options.basis, options.support_radius).evaluate(P);
    reproject(candidate, domain, boundary);
    for (std::size_t k = 0; k < n; ++k) candidate.row(controls[k]) = next_controls.row(k);  // exactly where asked
    if (is_valid(candidate, F, domain)) {
      P = std::move(candidate);
      done = t;
      ++report.steps;
      halvings_in_a_row = 0;
      step = std::min(full_step, 2 * step);  // after a halved step, try to grow back
      continue;
    }
    ++report.halvings;
    // Either no step is small enough, or only tiny steps pass and the budget runs out: both mean the
    // warp cannot bring these pairs together without folding.
    if (++halvings_in_a_row > options.max_halvings || ++attempts > max_attempts)
      throw InvalidPairsError("the feature pairs cannot be aligned without folding the map near " +
                              culprits(candidate) + " (" + std::to_string(static_cast<int>(100 * done)) +
                              "% of the way; is their order around each other different between the meshes, or are "
                              "they far apart on the maps? a larger support radius spreads the motion)");
    step *= 0.5;
  }

  const MeshQuality q = size_shape_quality(P0, P, F);
  report.fss_min = q.min;
  report.fss_mean = q.mean;
  double dis = 0;
  int moved = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double travel = (goals.row(k) - start.row(k)).norm();
    if (travel <= 0) continue;
    dis += (goals.row(k) - P.row(controls[k])).norm() / travel * 100.0;  // V.32
    ++moved;
  }
  report.dis = moved ? dis / moved : 0.0;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return P;
}

AlignResult align_features(const VerticesRef& Ps, const FacesRef& Fs, const VerticesRef& Pt, const FacesRef& Ft,
                           WarpDomain domain, const std::vector<FeaturePair>& pairs, const AlignOptions& options) {
  MESHMORPH_REQUIRE(!pairs.empty(), InvalidPairsError, "no feature pairs given");
  // On the disk the rim stays on the circle: a rim feature can only meet a rim feature.
  const std::vector<char> source_rim = domain == WarpDomain::kDisk ? detail::boundary_vertices(Fs, Ps.rows()) : std::vector<char>();
  const std::vector<char> target_rim = domain == WarpDomain::kDisk ? detail::boundary_vertices(Ft, Pt.rows()) : std::vector<char>();
  std::vector<std::string> names;
  std::map<int, std::size_t> seen_source, seen_target;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const FeaturePair& p = pairs[k];
    names.push_back(p.name);
    const std::string who = pair_name(names, k);
    MESHMORPH_REQUIRE(p.source >= 0 && p.source < Ps.rows(), InvalidPairsError, who, ": source vertex ", p.source,
                      " does not exist (the source has ", Ps.rows(), " vertices)");
    MESHMORPH_REQUIRE(p.target >= 0 && p.target < Pt.rows(), InvalidPairsError, who, ": target vertex ", p.target,
                      " does not exist (the target has ", Pt.rows(), " vertices)");
    const auto s = seen_source.emplace(p.source, k), t = seen_target.emplace(p.target, k);
    MESHMORPH_REQUIRE(s.second, InvalidPairsError, pair_name(names, s.first->second), " and ", who,
                      " use the same source vertex ", p.source);
    MESHMORPH_REQUIRE(t.second, InvalidPairsError, pair_name(names, t.first->second), " and ", who,
                      " use the same target vertex ", p.target);
    if (domain == WarpDomain::kDisk) {
      const bool s_rim = source_rim[static_cast<std::size_t>(p.source)], t_rim = target_rim[static_cast<std::size_t>(p.target)];
      MESHMORPH_REQUIRE(s_rim == t_rim, InvalidPairsError, who, ": source vertex ", p.source, " is ",
                        s_rim ? "on the boundary" : "inside", " but target vertex ", p.target, " is ",
                        t_rim ? "on the boundary" : "inside", "; on disk-like meshes boundary features pair with "
                        "boundary features");
    }
  }

  const std::size_t n = pairs.size();
  // Turn the source map as a whole toward the target's features first.
  MatrixX3d A(static_cast<Eigen::Index>(n), 3), B(static_cast<Eigen::Index>(n), 3);
  for (std::size_t k = 0; k < n; ++k) {
    A.row(k) = Ps.row(pairs[k].source);
    B.row(k) = Pt.row(pairs[k].target);
  }
  const MatrixX3d turned = Ps * detail::best_rotation(A, B, domain == WarpDomain::kSphere).transpose();
  MatrixX3d goals(static_cast<Eigen::Index>(n), 3);
  std::vector<int> source_controls, target_controls;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 a = turned.row(pairs[k].source), b = Pt.row(pairs[k].target);
    source_controls.push_back(pairs[k].source);
    target_controls.push_back(pairs[k].target);
    Vec3 goal = options.meet_at_midpoint ? Vec3(0.5 * (a + b)) : b;
    if (domain == WarpDomain::kSphere) {
      MESHMORPH_REQUIRE(goal.norm() > 1e-9, InvalidPairsError, pair_name(names, k),
                        ": the two vertices are antipodal on the sphere maps, so they have no midpoint");
      goal.normalize();
    }
    goals.row(k) = goal.transpose();
  }

  AlignResult result;
  result.source = warp_to_goals(turned, Fs, domain, source_controls, goals, names, options, result.source_report);
  result.target = options.meet_at_midpoint
                      ? warp_to_goals(Pt, Ft, domain, target_controls, goals, names, options, result.target_report)
                      : MatrixX3d(Pt);
  for (std::size_t k = 0; k < n; ++k)
    result.landmark_gap =
        std::max(result.landmark_gap, (result.source.row(pairs[k].source) - result.target.row(pairs[k].target)).norm());
  return result;
}

}  // namespace meshmorph
