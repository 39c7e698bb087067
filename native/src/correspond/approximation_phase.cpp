#include "correspond/approximation_phase.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <atomic>
#include <limits>
#include <tuple>

#include "correspond/collapse_edges.h"
#include "correspond/edge_flips.h"
#include "detail/cancel_check.h"
#include "detail/edge_key.h"
#include "detail/parallel_for.h"
#include "meshmorph/error.h"

namespace meshmorph::correspond {
namespace {

using Clock = std::chrono::steady_clock;

// Where a face of T is furthest from an input: an input vertex inside it (at barycentric `bary` of the
// face), or a crossing of an input edge with its edge (u, v), `mu` of the way from u.
struct WorstPoint {
  double error = 0;
  enum Kind { kNone, kInside, kOnEdge } kind = kNone;
  Vec3 bary = Vec3::Zero();
  int u = -1, v = -1;
  double mu = 0;
};

void keep_worse(WorstPoint& worst, const WorstPoint& candidate) {
  if (candidate.error > worst.error) worst = candidate;
}

// The bound of the faces marked dirty (see the header), with the point where it is reached, written into
// `worst`; +infinity where a walk gave up. `in_T` holds the face of T of every input vertex from the
// round before (-1: none yet); only those in dirty faces are located again, from there, and their
// distance to the lifted T at the same point of the domain goes into vertex_error.
std::size_t face_errors(const CommonMesh& T, const std::vector<Vec3>& E, const InputMap& input, const Lifting& lifted,
                        const std::vector<char>& dirty, std::vector<int>& in_T, std::vector<double>& vertex_error,
                        std::vector<WorstPoint>& worst, const KeepGoing& keep_going) {
  const std::size_t m = T.faces.size();
  worst.resize(m);
  for (std::size_t f = 0; f < m; ++f)
    if (dirty[f]) worst[f] = WorstPoint{};
  // The input's vertices inside T's faces.
  const PointLocator locator(rows_of(E), rows_of(T.faces), T.sphere ? WarpDomain::kSphere : WarpDomain::kDisk);
  const auto check = [&keep_going] { check_cancel(keep_going); };
  check();
  const std::size_t ni = static_cast<std::size_t>(input.S().rows());
  in_T.resize(ni, -1);
  vertex_error.resize(ni, 0.0);
  if (std::find(in_T.begin(), in_T.end(), -1) != in_T.end()) {  // points without a hint: they need the grid
    locator.build_grid();
    check();
  }
  std::vector<SurfacePoint> at(ni);
  // A vertex located for the first time walks from where the one before it was found (vertices in
  // a row are often neighbours; the grid's cells are crowded where a map squeezes much surface).
  for_blocks_until_cancelled(ni, keep_going, [&](std::size_t begin, std::size_t end, const std::function<void()>& poll) {
    int previous = -1;
    for (std::size_t j = begin; j < end; ++j) {
      if (((j - begin) & 63) == 0) poll();
      if (in_T[j] >= 0 && !dirty[static_cast<std::size_t>(in_T[j])]) continue;
      const Vec3 q = input.from_map(input.S().row(static_cast<Eigen::Index>(j)).transpose());
      at[j] = locator.locate(q, in_T[j] >= 0 ? in_T[j] : previous);
      previous = at[j].face;
    }
  });
  check();
  for (std::size_t j = 0; j < ni; ++j) {
    if (at[j].face < 0) continue;  // not moved
    in_T[j] = at[j].face;
    const Face& f = T.faces[at[j].face];
    const Vec3 value = at[j].bary[0] * lifted.x[f[0]] + at[j].bary[1] * lifted.x[f[1]] + at[j].bary[2] * lifted.x[f[2]];
    WorstPoint here;
    here.error = vertex_error[j] = (value - input.V().row(static_cast<Eigen::Index>(j)).transpose()).norm();
    here.kind = WorstPoint::kInside;
    here.bary = at[j].bary;
    keep_worse(worst[at[j].face], here);
  }
  // The input's edges crossing the edges of dirty faces, each edge once.
  std::vector<long long> keys;
  for (std::size_t f = 0; f < m; ++f)
    if (dirty[f])
      for (int k = 0; k < 3; ++k) keys.push_back(detail::edge_key(T.faces[f][k], T.faces[f][(k + 1) % 3]));
  check();
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  check();
  std::vector<WorstPoint> edge_worst(keys.size());
  std::atomic<std::size_t> sampled{0};
  for_each_until_cancelled(keys.size(), keep_going, [&](std::size_t e) {
    const int u = static_cast<int>(keys[e] >> 31), v = static_cast<int>(keys[e] & ((1LL << 31) - 1));
    const EdgeError worst = edge_error(T.sphere, E, input, lifted, u, v);
    if (worst.sampled) ++sampled;
    if (worst.error > 0) edge_worst[e] = {worst.error, WorstPoint::kOnEdge, Vec3::Zero(), u, v, worst.mu};
  });
  // An edge's error belongs to both faces beside it (the other one, if clean, measured it before).
  const auto worst_of = [&](int u, int v) -> const WorstPoint& {
    const auto it = std::lower_bound(keys.begin(), keys.end(), detail::edge_key(u, v));
    return edge_worst[static_cast<std::size_t>(it - keys.begin())];
  };
  for (std::size_t f = 0; f < m; ++f)
    if (dirty[f])
      for (int k = 0; k < 3; ++k) keep_worse(worst[f], worst_of(T.faces[f][k], T.faces[f][(k + 1) % 3]));
  return sampled;
}

// Whether a split of (u, v) at a (in T.a's domain) and b (in T.b's) puts the new vertex within
// 1e-8 of a corner of a face beside it, in either domain (both are of unit size). Where a map squeezes
// much surface into a sliver of its domain, caps there (faces with their corners nearly on one line)
// were split again and again next to their third corner, down to edges of 1e-11, whose faces have no
// area on the surfaces (the metamesh then failed its check).
bool split_next_to_a_corner(const CommonMesh& T, const EdgeFaces& edges, int u, int v, const Vec3& a, const Vec3& b) {
  constexpr double kNear = 1e-8;
  for (const auto& [E, p] : {std::pair<const std::vector<Vec3>*, Vec3>{&T.a, a}, {&T.b, b}})
    for (const int f : edges.of(u, v)) {
      if (f < 0) continue;
      for (const int w : T.faces[static_cast<std::size_t>(f)])
        if (((*E)[w] - p).norm() < kNear) return true;
    }
  return false;
}

bool midpoint_next_to_a_corner(const CommonMesh& T, const EdgeFaces& edges, int u, int v) {
  const std::array<int, 2> sides = edges.of(u, v);
  const bool rim_edge = !T.sphere && (sides[0] < 0 || sides[1] < 0);
  return split_next_to_a_corner(T, edges, u, v, domain_midpoint(T.sphere, rim_edge, T.a[u], T.a[v]),
                                domain_midpoint(T.sphere, rim_edge, T.b[u], T.b[v]));
}

// A point of the domain: the corners' combination, back onto the sphere (or, on the disk's rim, the circle).
Vec3 domain_point(bool onto_unit, const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& w) {
  Vec3 x = w[0] * p + w[1] * q + w[2] * r;
  if (onto_unit) x.normalize();
  return x;
}

// Splits T where face f is furthest from the input: at that input vertex (inside the face), or at that
// crossing (on its edge), in both embeddings at the same barycentric point, so the lifted face passes
// through the input there. A point close to an edge goes onto the edge (no sliver beside it), and
// points close to a corner are left to bisection. A split on an edge is made only where
// accept(u, v, a, b) holds too. Returns false where it made no split (and the exact test refused the
// new faces, or the point was at a corner).
struct AnySplit {
  bool operator()(int, int, const Vec3&, const Vec3&) const { return true; }
};

template <typename TouchEdge, typename Added, typename Accept = AnySplit>
bool insert_at_worst_point(CommonMesh& T, EdgeFaces& edges, int f, const WorstPoint& worst, const TouchEdge& touch_edge,
                           std::vector<char>& touched, const Added& added, const Accept& accept = {}) {
  constexpr double kNearEdge = 0.15, kNearCorner = 0.15, kBesideCrossing = 1e-4;
  const Face face = T.faces[f];
  int u = worst.u, v = worst.v;
  double mu = worst.mu;
  if (worst.kind == WorstPoint::kInside) {
    int smallest = 0;
    for (int k = 1; k < 3; ++k)
      if (worst.bary[k] < worst.bary[smallest]) smallest = k;
    if (worst.bary[smallest] >= kNearEdge) {
      const Vec3 a = domain_point(T.sphere, T.a[face[0]], T.a[face[1]], T.a[face[2]], worst.bary);
      const Vec3 b = domain_point(T.sphere, T.b[face[0]], T.b[face[1]], T.b[face[2]], worst.bary);
      if (!face_split_keeps_positive(T, f, a, b)) return false;
      touched[f] = 1;
      split_face_at(T, edges, f, a, b);
      added(face[0]);
      return true;
    }
    // Onto the edge across the smallest coordinate's corner.
    u = face[(smallest + 1) % 3];
    v = face[(smallest + 2) % 3];
    const double wu = worst.bary[(smallest + 1) % 3], wv = worst.bary[(smallest + 2) % 3];
    mu = wv / std::max(wu + wv, 1e-300);
  } else if (worst.kind == WorstPoint::kOnEdge) {
    // Just beside the crossing, not on it: a vertex of T on an input edge would start the walks of its
    // edges on that edge, where they cannot tell which face they begin in.
    mu += kBesideCrossing;
  } else {
    return false;
  }
  if (mu < kNearCorner || mu > 1 - kNearCorner) return false;
  const std::array<int, 2> sides = edges.of(u, v);
  if (sides[0] < 0 && sides[1] < 0) return false;  // no such edge (any more)
  const bool rim_edge = !T.sphere && (sides[0] < 0 || sides[1] < 0);
  const Vec3 w(1 - mu, mu, 0);
  const Vec3 a = domain_point(T.sphere || rim_edge, T.a[u], T.a[v], T.a[u], w);
  const Vec3 b = domain_point(T.sphere || rim_edge, T.b[u], T.b[v], T.b[u], w);
  if (!split_keeps_positive(T, edges, u, v, a, b) || split_next_to_a_corner(T, edges, u, v, a, b) || !accept(u, v, a, b))
    return false;
  touch_edge(u, v);
  split_edge_at(T, edges, u, v, a, b);
  added(u);
  return true;
}

// Marks the faces beside edge (u, v) that `touched` covers (faces made after it was sized are new).
void touch_faces_of(const EdgeFaces& edges, int u, int v, std::vector<char>& touched) {
  for (const int g : edges.of(u, v))
    if (g >= 0 && static_cast<std::size_t>(g) < touched.size()) touched[static_cast<std::size_t>(g)] = 1;
}

// Where `face`, lifted, is a cap (an angle over 150 degrees: its apex nearly on the opposite edge),
// the split that takes it apart: on that edge, at the apex's foot (kind kNone where it is no cap).
WorstPoint cap_split(const Face& face, const Lifting& l) {
  const double kCapAngle = 150 * M_PI / 180;
  WorstPoint split;
  for (int k = 0; k < 3; ++k) {
    const Vec3& apex = l.x[face[k]];
    const Vec3 &p = l.x[face[(k + 1) % 3]], &q = l.x[face[(k + 2) % 3]];
    const Vec3 a = p - apex, b = q - apex;
    const double na = a.norm(), nb = b.norm(), length2 = (q - p).squaredNorm();
    if (!(na > 0 && nb > 0 && length2 > 0) || std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0)) < kCapAngle)
      continue;
    split.kind = WorstPoint::kOnEdge;
    split.u = face[(k + 1) % 3];
    split.v = face[(k + 2) % 3];
    split.mu = (apex - p).dot(q - p) / length2;
    split.error = 1;
  }
  return split;
}

double mean_edge_length(const InputMap& input) {
  const MatrixX3d& V = input.V();
  const MatrixX3i& F = input.F();
  double sum = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) sum += (V.row(F(f, k)) - V.row(F(f, (k + 1) % 3))).norm();
  return sum / static_cast<double>(std::max<Eigen::Index>(3 * F.rows(), 1));
}

double longest_lifted_edge(const Face& face, const Lifting& l) {
  double longest = 0;
  for (int k = 0; k < 3; ++k) longest = std::max(longest, (l.x[face[k]] - l.x[face[(k + 1) % 3]]).norm());
  return longest;
}

double surface_area(const InputMap& input) {
  double sum = 0;
  for (Eigen::Index f = 0; f < input.F().rows(); ++f) {
    const Vec3 a = input.V().row(input.F()(f, 0)), b = input.V().row(input.F()(f, 1)), c = input.V().row(input.F()(f, 2));
    sum += 0.5 * (b - a).cross(c - a).norm();
  }
  return sum;
}

// Each input vertex's share of the surface: a third of its faces' areas (they sum to the surface's).
std::vector<double> vertex_areas(const InputMap& input) {
  std::vector<double> area(static_cast<std::size_t>(input.V().rows()), 0.0);
  for (Eigen::Index f = 0; f < input.F().rows(); ++f) {
    const Vec3 a = input.V().row(input.F()(f, 0)), b = input.V().row(input.F()(f, 1)), c = input.V().row(input.F()(f, 2));
    const double third = (b - a).cross(c - a).norm() / 6.0;
    for (int k = 0; k < 3; ++k) area[static_cast<std::size_t>(input.F()(f, k))] += third;
  }
  return area;
}

// The faces of T whose splits bring the shape's mean distance from its input to `mean_target`: the
// mean is estimated from the input's vertices (each one's distance to the lifted T over it, weighted by
// its area), and the faces holding the most of that sum are taken, largest first, until they hold
// 1.5 times the excess (a split takes away about three quarters of a face's part). Each face taken
// is added to `chosen` with its share of the target (to compare with the other side).
void faces_for_the_mean(std::size_t faces, const std::vector<int>& in_T, const std::vector<double>& vertex_error,
                        const std::vector<double>& vertex_area, double mean_target, std::vector<double>& chosen) {
  std::vector<double> part(faces, 0.0);
  double sum = 0, area = 0;
  for (std::size_t j = 0; j < in_T.size(); ++j) {
    area += vertex_area[j];
    if (in_T[j] < 0) continue;
    part[static_cast<std::size_t>(in_T[j])] += vertex_area[j] * vertex_error[j];
    sum += vertex_area[j] * vertex_error[j];
  }
  const double allowed = mean_target * area;
  if (!(sum > allowed)) return;
  std::vector<int> order(faces);
  for (std::size_t f = 0; f < faces; ++f) order[f] = static_cast<int>(f);
  std::sort(order.begin(), order.end(), [&part](int x, int y) { return part[x] > part[y]; });
  double taken = 0;
  for (const int f : order) {
    if (taken >= 1.5 * (sum - allowed) || part[f] <= 0) break;
    taken += part[f];
    chosen[f] = std::max(chosen[f], part[f] / allowed);
  }
}

// Per vertex of T: whether it is a corner of a face marked in `against`.
std::vector<char> corners_of(const CommonMesh& T, const std::vector<char>& against) {
  std::vector<char> corner(static_cast<std::size_t>(T.vertices()), 0);
  for (std::size_t f = 0; f < T.faces.size(); ++f)
    if (against[f])
      for (const int v : T.faces[f]) corner[static_cast<std::size_t>(v)] = 1;
  return corner;
}

}  // namespace

double lifted_area(const std::vector<Face>& faces, const Lifting& l) {
  double sum = 0;
  for (const Face& f : faces) sum += 0.5 * (l.x[f[1]] - l.x[f[0]]).cross(l.x[f[2]] - l.x[f[0]]).norm();
  return sum;
}

EdgeError edge_error(bool sphere, const std::vector<Vec3>& E, const InputMap& input, const Lifting& lifted, int u,
                     int v) {
  EdgeError worst;
  const auto consider = [&](double error, double mu) {
    if (error > worst.error) {
      worst.error = error;
      worst.mu = mu;
    }
  };
  std::vector<InputMap::Crossing> crossings;
  if (!input.crossings(E[u], lifted.on[u].face, E[v], crossings)) {
    // The walk gave up (an edge running along the map's rim, or rounding at a corner): measure the
    // edge at 15 points instead, and count it (the report's sampled_edges).
    worst.sampled = true;
    for (int k = 1; k < 16; ++k) {
      const double t = k / 16.0;
      Vec3 q = (1 - t) * E[u] + t * E[v];
      if (sphere) q.normalize();
      const Vec3 on_input = input.lift(input.locate(q, lifted.on[u].face));
      consider((on_input - (lifted.x[u] + t * (lifted.x[v] - lifted.x[u]))).norm(), t);
    }
    return worst;
  }
  for (const auto& c : crossings) consider((c.position - (lifted.x[u] + c.mu * (lifted.x[v] - lifted.x[u]))).norm(), c.mu);
  return worst;
}

double patch_error(bool sphere, const std::vector<Vec3>& E, const InputMap& input, const Lifting& lifted,
                   const std::vector<Face>& faces, const std::vector<int>& inside,
                   const std::vector<std::pair<int, int>>& new_edges, std::vector<int>& landed) {
  const WarpDomain domain = sphere ? WarpDomain::kSphere : WarpDomain::kDisk;
  constexpr double kInside = -1e-9;
  double worst = 0;
  landed.assign(inside.size(), -1);
  for (std::size_t i = 0; i < inside.size(); ++i) {
    const int j = inside[i];
    const Vec3 q = input.from_map(input.S().row(j).transpose());
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const Face& F = faces[f];
      if (sphere && !(q.dot(E[F[0]] + E[F[1]] + E[F[2]]) > 0)) continue;
      const Vec3 w = barycentric(E[F[0]], E[F[1]], E[F[2]], q, domain);
      if (w.minCoeff() < kInside) continue;
      landed[i] = static_cast<int>(f);
      const Vec3 value = w[0] * lifted.x[F[0]] + w[1] * lifted.x[F[1]] + w[2] * lifted.x[F[2]];
      worst = std::max(worst, (value - input.V().row(j).transpose()).norm());
      break;
    }
    if (landed[i] < 0) return std::numeric_limits<double>::infinity();
  }
  for (const auto& [u, v] : new_edges) worst = std::max(worst, edge_error(sphere, E, input, lifted, u, v).error);
  return worst;
}

bool faces_against(const CommonMesh& T, const std::vector<Vec3>& E, const InputMap& input, const Lifting& lifted,
                   const Face& face) {
  const std::vector<Vec3>& y = lifted.x;
  const Vec3 n = (y[face[1]] - y[face[0]]).cross(y[face[2]] - y[face[0]]);
  Vec3 centre = (E[face[0]] + E[face[1]] + E[face[2]]) / 3.0;
  if (T.sphere) centre.normalize();
  const SurfacePoint p = input.locate(centre, lifted.on[face[0]].face);
  if (n.dot(input.normal(p.face)) < 0) return true;
  // And against the input face closest to its centroid, where that is another (how the fidelity measure
  // judges it): a face over a thin part's tip can lie nearer the far side than the side it maps to. That
  // face lies no farther than the surface point under the centre, so only the cells that close are
  // searched, and only faces turned against it are measured unless one is that close.
  const Vec3 centroid = (y[face[0]] + y[face[1]] + y[face[2]]) / 3.0;
  const SurfaceDistanceField::Facing against{n, true}, along{n, false};
  const ClosestPoint turned = input.surface().closest_within(centroid, (centroid - input.lift(p)).norm(), &against);
  return turned.face >= 0 && input.surface().closest_within(centroid, turned.distance, &along).face < 0;
}

detail::IntLists held_by_faces(std::size_t faces, const std::vector<int>& in_T) {
  return detail::IntLists(faces, [&](const auto& emit) {
    for (std::size_t j = 0; j < in_T.size(); ++j)
      if (in_T[j] >= 0) emit(static_cast<std::size_t>(in_T[j]), static_cast<int>(j));
  });
}

void for_blocks_until_cancelled(std::size_t n, const KeepGoing& keep_going, const Block& block) {
  const detail::CancelCheck cancel(keep_going, "correspondence");
  const std::function<void()> poll = [&cancel] { cancel(); };
  // A block that throws leaves the other to end at its own next poll (parallel_blocks waits for it).
  detail::parallel_blocks(n, [&](std::size_t begin, std::size_t end) { block(begin, end, poll); });
}

void for_each_until_cancelled(std::size_t n, const KeepGoing& keep_going, const std::function<void(std::size_t)>& body) {
  for_blocks_until_cancelled(n, keep_going, [&](std::size_t begin, std::size_t end, const std::function<void()>& poll) {
    for (std::size_t i = begin; i < end; ++i) {
      if (((i - begin) & 63) == 0) poll();
      body(i);
    }
  });
}

void lift(const CommonMesh& T, const std::vector<Vec3>& E, const InputMap& input, Lifting& l, const KeepGoing& keep_going) {
  // Vertices already lifted keep their point; a new one starts its search at the face it was given.
  const std::size_t n = static_cast<std::size_t>(T.vertices()), known = l.x.size();
  l.on.resize(n);
  l.x.resize(n);
  // Without a face to start from, a vertex's search starts where the one before it was found.
  for_blocks_until_cancelled(n - std::min(n, known), keep_going,
                             [&](std::size_t begin, std::size_t end, const std::function<void()>& poll) {
    int previous = -1;
    for (std::size_t k = begin; k < end; ++k) {
      if (((k - begin) & 63) == 0) poll();
      const std::size_t i = known + k;
      l.on[i] = input.locate(E[i], l.on[i].face >= 0 ? l.on[i].face : previous);
      l.x[i] = input.lift(l.on[i]);
      previous = l.on[i].face;
    }
  });
}

ApproximationReport refine_onto_both(CommonMesh& T, const InputMap& source, const InputMap& target,
                                     double source_tolerance, double target_tolerance, int max_vertices,
                                     Lifting& on_source, Lifting& on_target, const KeepGoing& keep_going,
                                     const RefineOptions& options, std::vector<int>* vertex_map) {
  const auto start = Clock::now();
  std::vector<int> renumbered(static_cast<std::size_t>(T.vertices()));
  for (std::size_t i = 0; i < renumbered.size(); ++i) renumbered[i] = static_cast<int>(i);
  ApproximationReport report;
  // Rounds: each splits every face over its tolerance once, so faces shrink geometrically; the vertex
  // cap bounds the total.
  constexpr int kMaxRounds = 200;
  // Splits at the worst points first; the faces still over after these rounds are where an input's map
  // squeezes much surface into a sliver of its domain, and the worst point would only creep toward it
  // round by round: bisection resolves them.
  constexpr int kInsertionRounds = 16;
  // Faces within the tolerance but facing against an input are split for this many rounds, down to
  // this fraction of the input's mean edge: a face of T much smaller than the input's faces that faces
  // against it lies over one of the input's own sharp turns, which no split of T straightens.
  // Rounds with none over the tolerance but some facing against are few: their number halves each round
  // at first, then a tail of a few faces each would cost a whole round apiece.
  constexpr int kFacingRounds = 48, kFacingOnlyRounds = 8;
  constexpr double kSmallestFacing = 0.5;
  int facing_only_rounds = 0;
  // Their bisections add at most 5 % of both inputs' vertices: they can make more faces facing
  // against than they mend (on two 150,000-vertex meshes, 17 faces facing against became 34,000 over 30
  // rounds, and T 530,000 vertices).
  const int facing_budget = static_cast<int>(0.05 * static_cast<double>(source.V().rows() + target.V().rows()));
  int facing_bisections = 0;
  const double source_edge = mean_edge_length(source), target_edge = mean_edge_length(target);
  std::vector<WorstPoint> ws, wt;
  std::vector<char> against_s, against_t;
  std::vector<int> source_in_T, target_in_T;
  std::vector<double> source_vertex_error, target_vertex_error;
  const std::vector<double> source_vertex_area = vertex_areas(source), target_vertex_area = vertex_areas(target);
  // Refining toward the mean ends a little under both inputs' vertex count together (issue 11's size
  // bound; the faces facing against may be split after it), and after this many rounds.
  const int mean_vertex_cap =
      std::min<int>(max_vertices, static_cast<int>(0.95 * static_cast<double>(source.V().rows() + target.V().rows())));
  constexpr int kMeanRounds = 16;
  std::vector<Face> before;  // T's faces in the round before: a face that changed is measured again
  int collapse_rounds = 0;
  // Sweeps of one collapse pass: each tries only the vertices the one before changed or held back.
  constexpr int kCollapseSweeps = 12;
  constexpr double kExact = 1e-9, kKeptArea = 0.995;
  constexpr int kAgainstSweeps = 16;
  // Any neighbour, and new faces down to 0.3 of the usual shape rule: the faces taken apart are slivers
  // themselves (on the 11 example sets, faces against 681 with the usual rule, 453 with this, 433 with
  // 0.1, and no more faces under 1 or 5 degrees).
  const CollapseReach kAgainstReach{std::numeric_limits<std::size_t>::max(), 0.3};
  // The area the collapses may still take from each shape: down to kKeptArea of its input's (the
  // inputs' areas measured once).
  const double source_area = surface_area(source), target_area = surface_area(target);
  const auto area_budget = [&] {
    return AreaBudget{std::max(0.0, lifted_area(T.faces, on_source) - kKeptArea * source_area),
                      std::max(0.0, lifted_area(T.faces, on_target) - kKeptArea * target_area)};
  };
  std::vector<char> fixed = options.fixed;
  bool converged = false;  // the loop ended with T measured and every face within both tolerances
  // Asked between the steps of a round too: at 150,000 vertices each step takes up to a few tenths of
  // a second, a round more than a second.
  const auto check = [&keep_going] { check_cancel(keep_going); };
  // The faces marked dirty measured again on both sides: their bound and worst points, where the
  // input vertices in them lie now (in_T), and whether they face against each input.
  const auto measure = [&](const std::vector<char>& dirty) {
    report.sampled_edges += face_errors(T, T.a, source, on_source, dirty, source_in_T, source_vertex_error, ws, keep_going);
    check();
    report.sampled_edges += face_errors(T, T.b, target, on_target, dirty, target_in_T, target_vertex_error, wt, keep_going);
    check();
    against_s.resize(T.faces.size(), 0);
    against_t.resize(T.faces.size(), 0);
    for_each_until_cancelled(T.faces.size(), keep_going, [&](std::size_t f) {
      if (!dirty[f]) return;
      against_s[f] = faces_against(T, T.a, source, on_source, T.faces[f]);
      against_t[f] = faces_against(T, T.b, target, on_target, T.faces[f]);
    });
  };
  // The report's bound raised to the marked faces' errors (faces changed at the end).
  const auto raise_bound = [&](const std::vector<char>& changed) {
    for (std::size_t f = 0; f < T.faces.size(); ++f)
      if (changed[f]) {
        report.source_max_error = std::max(report.source_max_error, ws[f].error);
        report.max_error_percent = std::max(report.max_error_percent, wt[f].error);
      }
  };
  for (;;) {
    check();
    lift(T, T.a, source, on_source, keep_going);
    lift(T, T.b, target, on_target, keep_going);
    check();
    // T's edges, kept by the flips and the splits of this round (the collapses renumber T: a round
    // that collapses starts the next one).
    EdgeFaces edges(T.faces);
    if (options.flips) {
      std::vector<char> changed(T.faces.size(), 1);
      for (std::size_t f = 0; f < before.size(); ++f) changed[f] = before[f] != T.faces[f];
      report.edge_flips += flip_toward_surfaces(T, source, target, on_source, on_target, source_tolerance,
                                                target_tolerance, edges, changed, keep_going);
    }
    check();
    report.edge_flips += flip_degenerate_faces(T, edges, on_source, on_target);
    check();
    std::vector<char> dirty(T.faces.size(), 1);
    for (std::size_t f = 0; f < before.size(); ++f) dirty[f] = before[f] != T.faces[f];
    measure(dirty);
    before = T.faces;
    check();
    // Faces over, worst first (by the larger of their two errors in units of the tolerance).
    std::vector<std::pair<double, int>> over;
    std::vector<int> facing;  // within the tolerance but facing against an input
    std::vector<char> target_side(T.faces.size(), 0);  // the side whose worst point a split follows
    report.source_max_error = report.max_error_percent = 0;
    report.source_faces_facing_against = report.faces_facing_against = 0;
    for (std::size_t f = 0; f < T.faces.size(); ++f) {
      report.source_max_error = std::max(report.source_max_error, ws[f].error);
      report.max_error_percent = std::max(report.max_error_percent, wt[f].error);
      report.source_faces_facing_against += against_s[f];
      report.faces_facing_against += against_t[f];
      const double rs = ws[f].error / source_tolerance, rt = wt[f].error / target_tolerance;
      if (std::max(rs, rt) > 1) {
        over.emplace_back(-std::max(rs, rt), static_cast<int>(f));
        target_side[f] = rt >= rs;
        continue;
      }
      // A face within the tolerance that faces against its input lies folded over on the surface: it
      // holds input structure (a face of T inside one input face lifts flat onto it, the same way
      // round), and a split there takes it apart: at its worst point in those rounds, by bisection after,
      // within the bounds above (where an input's own faces turn sharply, cow has 8 facing against their
      // neighbours, bisection alone would not end).
      if (report.rounds < kFacingRounds && facing_only_rounds < kFacingOnlyRounds && facing_bisections < facing_budget &&
          (against_s[f] || against_t[f])) {
        const bool on_target_side = against_t[f] && (!against_s[f] || wt[f].error / target_tolerance >= ws[f].error / source_tolerance);
        if (longest_lifted_edge(T.faces[f], on_target_side ? on_target : on_source) >
            kSmallestFacing * (on_target_side ? target_edge : source_edge)) {
          facing.push_back(static_cast<int>(f));
          target_side[f] = on_target_side;
        }
      }
    }
    report.faces_over = over.size();
    if (over.empty() && !facing.empty()) ++facing_only_rounds;
    // A T that is both inputs exactly (identical inputs, exact pairs) stays so: a collapse would only
    // bring its shapes from exact to within the tolerance.
    const bool exact = report.source_max_error <= kExact * source_tolerance && report.max_error_percent <= kExact * target_tolerance;
    if (over.empty() && facing.empty() && !exact && collapse_rounds < options.collapse_passes &&
        report.rounds < kMaxRounds) {
      ++collapse_rounds;
      int collapsed = 0;
      std::vector<char> changed, candidates;
      // The shapes keep at least kKeptArea of their inputs' area (issue 11 asks for 1 %; the rounds after
      // the collapses move it a little either way).
      // Where they are short of it already, collapses may not make that worse.
      AreaBudget budget = area_budget();
      for (int sweep = 0; sweep < kCollapseSweeps; ++sweep) {
        const Collapses c = collapse_edges(T, {T.a, source, on_source, source_in_T, source_tolerance},
                                           {T.b, target, on_target, target_in_T, target_tolerance}, fixed,
                                           candidates, budget, keep_going);
        candidates = c.next_candidates;
        if (c.count == 0) break;
        collapsed += c.count;
        // Per-face state follows the faces to their new numbers; the faces that changed are measured again.
        const auto follow = [&c](auto& per_face) {
          std::remove_reference_t<decltype(per_face)> moved(c.changed.size());
          for (std::size_t f = 0; f < c.face_map.size() && f < per_face.size(); ++f)
            if (c.face_map[f] >= 0) moved[static_cast<std::size_t>(c.face_map[f])] = per_face[f];
          per_face.swap(moved);
        };
        follow(ws);
        follow(wt);
        // A worst point on an edge names its ends: they take their new numbers too.
        for (auto* worst : {&ws, &wt})
          for (WorstPoint& w : *worst)
            if (w.kind == WorstPoint::kOnEdge) {
              w.u = c.vertex_map[static_cast<std::size_t>(w.u)];
              w.v = c.vertex_map[static_cast<std::size_t>(w.v)];
              if (w.u < 0 || w.v < 0) w = WorstPoint{};
            }
        follow(against_s);
        follow(against_t);
        follow(changed);
        for (std::size_t f = 0; f < c.changed.size(); ++f) changed[f] = changed[f] || c.changed[f];
        for (int& v : renumbered) v = v >= 0 ? c.vertex_map[static_cast<std::size_t>(v)] : -1;
      }
      report.edge_collapses += collapsed;
      if (collapsed > 0) {
        before = T.faces;
        for (std::size_t f = 0; f < before.size(); ++f)
          if (changed[f]) before[f] = Face{-1, -1, -1};
        ++report.rounds;
        continue;
      }
      collapse_rounds = options.collapse_passes;  // nothing went: another pass on the same T would not either
    }
    converged = over.empty() && facing.empty();
    // Within the tolerance everywhere and done collapsing: the faces that hold most of the distance
    // between the shapes and their inputs on average are split, for the mean (options.mean_share).
    std::vector<double> mean_s(T.faces.size(), 0.0), mean_t(T.faces.size(), 0.0);
    if (converged && !exact && options.mean_share > 0 && collapse_rounds >= options.collapse_passes &&
        report.mean_rounds < kMeanRounds && T.vertices() < mean_vertex_cap && report.rounds < kMaxRounds) {
      faces_for_the_mean(T.faces.size(), source_in_T, source_vertex_error, source_vertex_area,
                         options.mean_share * source_tolerance, mean_s);
      faces_for_the_mean(T.faces.size(), target_in_T, target_vertex_error, target_vertex_area,
                         options.mean_share * target_tolerance, mean_t);
    }
    const std::size_t over_the_tolerance = over.size();
    for (std::size_t f = 0; f < T.faces.size(); ++f)
      if (mean_s[f] > 0 || mean_t[f] > 0) {
        over.emplace_back(-std::max(mean_s[f], mean_t[f]), static_cast<int>(f));
        target_side[f] = mean_t[f] >= mean_s[f];
      }
    const bool for_the_mean = over.size() > over_the_tolerance;
    if (for_the_mean) ++report.mean_rounds;
    if ((converged && !for_the_mean) || report.rounds >= kMaxRounds) break;
    if (T.vertices() >= max_vertices) {
      report.capped = true;
      break;
    }
    ++report.rounds;
    std::sort(over.begin(), over.end());
    const bool any_over = !over.empty();
    for (const int f : facing) over.emplace_back(0.0, f);  // after every face over the tolerance
    check();
    std::vector<char> touched(T.faces.size(), 0);
    const int vertices_before = T.vertices();
    const auto added = [&](int u) {  // the new vertex's lifting searches start where u's did
      on_source.on.push_back({on_source.on[u].face, Vec3::Zero()});
      on_target.on.push_back({on_target.on[u].face, Vec3::Zero()});
    };
    const auto touch_edge = [&](int u, int v) { touch_faces_of(edges, u, v, touched); };  // new faces are not in `over`
    std::size_t done = 0;
    for (const auto& [ratio, f] : over) {
      if (T.vertices() >= (for_the_mean ? mean_vertex_cap : max_vertices)) break;
      if (++done % 1024 == 0) check();
      if (touched[f]) continue;  // changed by a split before in this round: measured again next round
      const bool on_target_side = target_side[f];
      const std::vector<Vec3>& E = on_target_side ? T.b : T.a;
      const Face face = T.faces[f];
      if (options.insert_worst_points && (report.rounds <= kInsertionRounds || for_the_mean) &&
          insert_at_worst_point(T, edges, f, on_target_side ? wt[f] : ws[f], touch_edge, touched, added)) {
        ++report.point_insertions;
        continue;
      }
      // Otherwise longest-edge bisection in the domain of the side over: it keeps the shapes bounded and
      // the faces shrinking, which lengths on the surface do not where a map squeezes much surface into
      // little domain.
      const auto length = [&](int u, int v) { return (E[u] - E[v]).squaredNorm(); };
      int longest = 0;
      for (int k = 1; k < 3; ++k)
        if (length(face[k], face[(k + 1) % 3]) > length(face[longest], face[(longest + 1) % 3])) longest = k;
      const int u = face[longest], v = face[(longest + 1) % 3];
      if (!midpoint_split_keeps_positive(T, edges, u, v) || midpoint_next_to_a_corner(T, edges, u, v)) {
        // A sliver (its corners nearly on one line in the domain, where rounding puts the midpoint on
        // the far side, or only near it): flipping its longest edge removes it, where both embeddings allow.
        ++report.refused_splits;
        touch_edge(u, v);
        if (flip_edge(T, edges, u, v)) ++report.edge_flips;
        continue;
      }
      touch_edge(u, v);
      split_edge(T, edges, u, v);
      added(u);
      ++report.edge_splits;
      facing_bisections += ratio == 0.0;
    }
    // A round that added no vertex would repeat itself (flips alone): the faces still over are reported.
    // Where only faces facing against are left (their budget spent), the rounds go on without them, to
    // the collapses.
    if (T.vertices() == vertices_before) {
      if (any_over || facing_only_rounds >= kFacingOnlyRounds) break;
      facing_only_rounds = kFacingOnlyRounds;
    }
  }
  // Faces facing against an input, most of them caps (three corners nearly on a line on that surface,
  // the normal all rounding), lose a corner where a collapse into any of its neighbours keeps what the
  // collapses keep, the shape rule relaxed (kAgainstReach); the faces that changed are measured again
  // for the report's bound.
  const auto collapse_against = [&] {
    std::vector<char> changed(T.faces.size(), 0);
    // against_s and against_t as the last round (or split) measured them, carried to the faces' new
    // numbers after each sweep, and measured again on the faces that changed.
    for (int sweep = 0; sweep < kAgainstSweeps; ++sweep) {
      check();
      std::vector<char> against(T.faces.size(), 0);
      for (std::size_t f = 0; f < T.faces.size(); ++f) against[f] = against_s[f] || against_t[f];
      const std::vector<char> corners = corners_of(T, against);
      if (std::find(corners.begin(), corners.end(), 1) == corners.end()) break;
      AreaBudget budget = area_budget();
      const Collapses c = collapse_edges(T, {T.a, source, on_source, source_in_T, source_tolerance},
                                         {T.b, target, on_target, target_in_T, target_tolerance}, fixed, corners,
                                         budget, keep_going, kAgainstReach);
      if (c.count == 0) break;
      report.edge_collapses += c.count;
      report.against_collapses += c.count;
      for (int& v : renumbered) v = v >= 0 ? c.vertex_map[static_cast<std::size_t>(v)] : -1;
      std::vector<char> moved(c.changed), still_s(c.changed.size(), 0), still_t(c.changed.size(), 0);
      for (std::size_t f = 0; f < c.face_map.size(); ++f)
        if (c.face_map[f] >= 0) {
          const auto g = static_cast<std::size_t>(c.face_map[f]);
          moved[g] |= changed[f];
          still_s[g] = against_s[f];
          still_t[g] = against_t[f];
        }
      changed.swap(moved);
      for_each_until_cancelled(T.faces.size(), keep_going, [&](std::size_t f) {
        if (!c.changed[f]) return;
        still_s[f] = faces_against(T, T.a, source, on_source, T.faces[f]);
        still_t[f] = faces_against(T, T.b, target, on_target, T.faces[f]);
      });
      against_s.swap(still_s);
      against_t.swap(still_t);
    }
    if (std::find(changed.begin(), changed.end(), 1) == changed.end()) return;
    report.sampled_edges += face_errors(T, T.a, source, on_source, changed, source_in_T, source_vertex_error, ws, keep_going);
    report.sampled_edges += face_errors(T, T.b, target, on_target, changed, target_in_T, target_vertex_error, wt, keep_going);
    raise_bound(changed);
  };
  // Caps facing against an input (one angle over 150 degrees on that surface; on camel -> dino 42 of
  // the 93 faces against after the collapses) are split on their long edge at the apex's foot, where
  // both embeddings allow, within the vertex bound; the two faces beside the apex are then slivers the
  // collapses of faces facing against can take away. The split faces are measured again (bound, in_T,
  // facing). Returns whether it split any.
  const int cap_vertex_bound = std::min<int>(max_vertices, static_cast<int>(source.V().rows() + target.V().rows()));
  const auto split_caps = [&] {
    EdgeFaces edges(T.faces);
    const std::size_t m = T.faces.size();
    std::vector<char> touched(m, 0);
    // Each new vertex is lifted at once: the test of the next split appends its own after it.
    const auto lift_last = [&](int u) {
      for (auto [l, input, E] : {std::tuple<Lifting*, const InputMap*, const std::vector<Vec3>*>{&on_source, &source, &T.a},
                                 {&on_target, &target, &T.b}}) {
        l->on.push_back(input->locate(E->back(), l->on[static_cast<std::size_t>(u)].face));
        l->x.push_back(input->lift(l->on.back()));
      }
    };
    const auto touch_edge = [&](int u, int v) { touch_faces_of(edges, u, v, touched); };
    // A split is made where both shapes stay within their tolerances: the new vertex, lifted for the
    // test, and its four faces (two on the rim) over the input vertices the two faces held and the
    // crossings of its edges (patch_error).
    const detail::IntLists held_s = held_by_faces(m, source_in_T), held_t = held_by_faces(m, target_in_T);
    const auto within_tolerance = [&](int u, int v, const Vec3& a, const Vec3& b) {
      const int x = T.vertices();
      std::vector<Face> faces;
      std::vector<std::pair<int, int>> new_edges = {{x, u}, {x, v}};
      std::vector<int> inside_s, inside_t;
      for (const int g : edges.of(u, v)) {
        if (g < 0) continue;
        // A face made or changed by a split before in this pass: what it holds is not known yet.
        if (static_cast<std::size_t>(g) >= m || touched[static_cast<std::size_t>(g)]) return false;
        const auto [p, q, w] = corners_around_edge(T.faces[static_cast<std::size_t>(g)], u, v);
        faces.push_back({p, x, w});
        faces.push_back({x, q, w});
        new_edges.emplace_back(x, w);
        inside_s.insert(inside_s.end(), held_s[static_cast<std::size_t>(g)].begin(), held_s[static_cast<std::size_t>(g)].end());
        inside_t.insert(inside_t.end(), held_t[static_cast<std::size_t>(g)].begin(), held_t[static_cast<std::size_t>(g)].end());
      }
      // The vertex for the test only: appended, measured, taken away.
      T.a.push_back(a);
      T.b.push_back(b);
      lift_last(u);
      std::vector<int> landed;
      const bool within =
          patch_error(T.sphere, T.a, source, on_source, faces, inside_s, new_edges, landed) <= source_tolerance &&
          patch_error(T.sphere, T.b, target, on_target, faces, inside_t, new_edges, landed) <= target_tolerance;
      for (Lifting* l : {&on_source, &on_target}) {
        l->on.pop_back();
        l->x.pop_back();
      }
      T.a.pop_back();
      T.b.pop_back();
      return within;
    };
    int made = 0;
    for (std::size_t f = 0; f < m && T.vertices() < cap_vertex_bound; ++f) {
      if (!(against_s[f] || against_t[f]) || touched[f]) continue;
      const WorstPoint cap = cap_split(T.faces[f], against_s[f] ? on_source : on_target);
      if (cap.kind != WorstPoint::kNone &&
          insert_at_worst_point(T, edges, static_cast<int>(f), cap, touch_edge, touched, lift_last, within_tolerance))
        ++made;
    }
    if (made == 0) return false;
    report.cap_splits += made;
    check();
    std::vector<char> dirty(T.faces.size(), 1);  // the new faces, and those split
    std::copy(touched.begin(), touched.end(), dirty.begin());
    measure(dirty);
    raise_bound(dirty);
    return true;
  };
  // Splits of caps and collapses of faces facing against, in turn: on the 11 example sets faces
  // against 360 -> 309 with one round of each, 287 with two, 279 with three.
  constexpr int kCapRounds = 3;
  for (int round = 0; converged && round < (options.split_caps ? kCapRounds : 1); ++round) {
    const bool split = options.split_caps && split_caps();
    if (round > 0 && !split) break;
    if (options.collapse_against) collapse_against();
  }
  if (converged && options.flip_faces_against) {
    double largest[2] = {report.source_max_error, report.max_error_percent};
    std::size_t against[2] = {0, 0};
    report.edge_flips += flip_faces_against(T, {T.a, source, on_source, source_in_T, source_tolerance},
                                            {T.b, target, on_target, target_in_T, target_tolerance}, largest,
                                            against, keep_going);
    report.source_max_error = largest[0];
    report.max_error_percent = largest[1];
    report.source_faces_facing_against = against[0];
    report.faces_facing_against = against[1];
  }
  if (vertex_map) *vertex_map = std::move(renumbered);
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return report;
}

}  // namespace meshmorph::correspond
