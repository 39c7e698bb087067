#include "correspond/approximation_phase.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <atomic>
#include <limits>

#include "detail/edge_key.h"
#include "detail/parallel_for.h"
#include "meshmorph/error.h"

namespace meshmorph::correspond {
namespace {

using Clock = std::chrono::steady_clock;

// The bound of the faces marked dirty (see the header), written into `error`; +infinity where a walk
// gave up. `in_T` holds the face of T of every input vertex from the round before (-1: none yet); only
// those in dirty faces are located again, from there.
std::size_t face_errors(const CommonMesh& T, const std::vector<Vec3>& E, const InputMap& input, const Lifting& lifted,
                        const std::vector<char>& dirty, std::vector<int>& in_T, std::vector<double>& error) {
  const std::size_t m = T.faces.size();
  error.resize(m, 0.0);
  for (std::size_t f = 0; f < m; ++f)
    if (dirty[f]) error[f] = 0.0;
  // The input's vertices inside T's faces.
  const PointLocator locator(rows_of(E), rows_of(T.faces), T.sphere ? WarpDomain::kSphere : WarpDomain::kDisk);
  const std::size_t ni = static_cast<std::size_t>(input.S().rows());
  in_T.resize(ni, -1);
  std::vector<SurfacePoint> at(ni);
  detail::parallel_blocks(ni, [&](std::size_t begin, std::size_t end) {
    for (std::size_t j = begin; j < end; ++j) {
      if (in_T[j] >= 0 && !dirty[static_cast<std::size_t>(in_T[j])]) continue;
      at[j] = locator.locate(input.from_map(input.S().row(static_cast<Eigen::Index>(j)).transpose()), in_T[j]);
    }
  });
  for (std::size_t j = 0; j < ni; ++j) {
    if (at[j].face < 0) continue;  // not moved
    in_T[j] = at[j].face;
    const Face& f = T.faces[at[j].face];
    const Vec3 value = at[j].bary[0] * lifted.x[f[0]] + at[j].bary[1] * lifted.x[f[1]] + at[j].bary[2] * lifted.x[f[2]];
    error[at[j].face] = std::max(error[at[j].face], (value - input.V().row(static_cast<Eigen::Index>(j)).transpose()).norm());
  }
  // The input's edges crossing the edges of dirty faces, each edge once.
  std::vector<long long> keys;
  for (std::size_t f = 0; f < m; ++f)
    if (dirty[f])
      for (int k = 0; k < 3; ++k) keys.push_back(detail::edge_key(T.faces[f][k], T.faces[f][(k + 1) % 3]));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<double> edge_error(keys.size(), 0.0);
  std::atomic<std::size_t> sampled{0};
  detail::parallel_blocks(keys.size(), [&](std::size_t begin, std::size_t end) {
    std::vector<InputMap::Crossing> crossings;
    for (std::size_t e = begin; e < end; ++e) {
      const int u = static_cast<int>(keys[e] >> 31), v = static_cast<int>(keys[e] & ((1LL << 31) - 1));
      if (!input.crossings(E[u], lifted.on[u].face, E[v], crossings)) {
        // The walk gave up (an edge running along the map's rim, or rounding at a corner): measure the
        // edge at 15 points instead, and count it (the report's sampled_edges).
        ++sampled;
        for (int k = 1; k < 16; ++k) {
          const double t = k / 16.0;
          Vec3 q = (1 - t) * E[u] + t * E[v];
          if (T.sphere) q.normalize();
          const Vec3 on_input = input.lift(input.locate(q, lifted.on[u].face));
          edge_error[e] = std::max(edge_error[e], (on_input - (lifted.x[u] + t * (lifted.x[v] - lifted.x[u]))).norm());
        }
        continue;
      }
      for (const auto& c : crossings)
        edge_error[e] = std::max(edge_error[e], (c.position - (lifted.x[u] + c.mu * (lifted.x[v] - lifted.x[u]))).norm());
    }
  });
  // An edge's error belongs to both faces beside it (the other one, if clean, measured it before).
  const auto error_of = [&](int u, int v) {
    const auto it = std::lower_bound(keys.begin(), keys.end(), detail::edge_key(u, v));
    return edge_error[static_cast<std::size_t>(it - keys.begin())];
  };
  for (std::size_t f = 0; f < m; ++f)
    if (dirty[f])
      for (int k = 0; k < 3; ++k) error[f] = std::max(error[f], error_of(T.faces[f][k], T.faces[f][(k + 1) % 3]));
  return sampled;
}

// Whether the lifted face faces against the target face under its centre in the domain.
bool faces_against(const CommonMesh& T, const std::vector<Vec3>& E, const InputMap& target,
                   const std::vector<SurfacePoint>& on_target, const std::vector<Vec3>& y, std::size_t f) {
  const Face& face = T.faces[f];
  const Vec3 n = (y[face[1]] - y[face[0]]).cross(y[face[2]] - y[face[0]]);
  Vec3 centre = (E[face[0]] + E[face[1]] + E[face[2]]) / 3.0;
  if (T.sphere) centre.normalize();
  const SurfacePoint p = target.locate(centre, on_target[face[0]].face);
  return n.dot(target.normal(p.face)) < 0;
}

}  // namespace

void lift(const CommonMesh& T, const std::vector<Vec3>& E, const InputMap& input, Lifting& l) {
  // Vertices already lifted keep their point; a new one starts its search at the face it was given.
  const std::size_t n = static_cast<std::size_t>(T.vertices()), known = l.x.size();
  l.on.resize(n);
  l.x.resize(n);
  detail::parallel_for(n - std::min(n, known), [&](std::size_t k) {
    const std::size_t i = known + k;
    l.on[i] = input.locate(E[i], l.on[i].face);
    l.x[i] = input.lift(l.on[i]);
  });
}

ApproximationReport refine_onto_both(CommonMesh& T, const InputMap& source, const InputMap& target,
                                     double source_tolerance, double target_tolerance, int max_vertices,
                                     Lifting& on_source, Lifting& on_target, const KeepGoing& keep_going) {
  const auto start = Clock::now();
  ApproximationReport report;
  constexpr int kMaxRounds = 80;
  std::vector<double> es, et;
  std::vector<char> against_s, against_t;
  std::vector<int> source_in_T, target_in_T;
  std::vector<Face> before;  // T's faces in the round before: a face that changed is measured again
  for (;;) {
    if (keep_going && !keep_going()) throw CancelledError("the morph was cancelled");
    lift(T, T.a, source, on_source);
    lift(T, T.b, target, on_target);
    std::vector<char> dirty(T.faces.size(), 1);
    for (std::size_t f = 0; f < before.size(); ++f) dirty[f] = before[f] != T.faces[f];
    report.sampled_edges += face_errors(T, T.a, source, on_source, dirty, source_in_T, es);
    report.sampled_edges += face_errors(T, T.b, target, on_target, dirty, target_in_T, et);
    against_s.resize(T.faces.size(), 0);
    against_t.resize(T.faces.size(), 0);
    detail::parallel_for(T.faces.size(), [&](std::size_t f) {
      if (!dirty[f]) return;
      against_s[f] = faces_against(T, T.a, source, on_source.on, on_source.x, f);
      against_t[f] = faces_against(T, T.b, target, on_target.on, on_target.x, f);
    });
    before = T.faces;
    std::vector<int> over;
    report.source_max_error = report.max_error_percent = 0;
    report.source_faces_facing_against = report.faces_facing_against = 0;
    for (std::size_t f = 0; f < T.faces.size(); ++f) {
      report.source_max_error = std::max(report.source_max_error, es[f]);
      report.max_error_percent = std::max(report.max_error_percent, et[f]);
      report.source_faces_facing_against += against_s[f];
      report.faces_facing_against += against_t[f];
      // Facing is reported, not refined on: where an input's own faces turn sharply (cow has 8 facing
      // against their neighbours), splitting would not end.
      if (es[f] > source_tolerance || et[f] > target_tolerance) over.push_back(static_cast<int>(f));
    }
    report.faces_over = over.size();
    if (over.empty() || report.rounds >= kMaxRounds) break;
    if (T.vertices() >= max_vertices) {
      report.capped = true;
      break;
    }
    ++report.rounds;
    // Each face over its tolerance has its longest edge in that side's domain split (both faces beside
    // it): longest-edge bisection in the domain keeps the shapes bounded and the faces shrinking, which
    // lengths on the surface do not where a map squeezes much surface into little domain.
    std::vector<std::pair<int, int>> split;
    for (const int f : over) {
      const std::vector<Vec3>& E = et[f] > target_tolerance ? T.b : T.a;
      const auto length = [&](int u, int v) { return (E[u] - E[v]).squaredNorm(); };
      const Face& face = T.faces[f];
      int longest = 0;
      for (int k = 1; k < 3; ++k)
        if (length(face[k], face[(k + 1) % 3]) > length(face[longest], face[(longest + 1) % 3])) longest = k;
      split.push_back(std::minmax(face[longest], face[(longest + 1) % 3]));
    }
    std::sort(split.begin(), split.end());
    split.erase(std::unique(split.begin(), split.end()), split.end());
    EdgeFaces edges(T.faces);
    for (const auto& [u, v] : split) {
      if (T.vertices() >= max_vertices) break;
      if (edges.of(u, v)[0] < 0 && edges.of(u, v)[1] < 0) continue;
      split_edge(T, edges, u, v);
      on_source.on.push_back({on_source.on[u].face, Vec3::Zero()});  // where its searches start
      on_target.on.push_back({on_target.on[u].face, Vec3::Zero()});
      ++report.edge_splits;
    }
  }
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return report;
}

}  // namespace meshmorph::correspond
