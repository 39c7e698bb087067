#include "correspond/edge_flips.h"

#include <algorithm>
#include <cmath>

#include "detail/edge_key.h"
#include "detail/parallel_for.h"
#include "detail/triangle_angles.h"

namespace meshmorph::correspond {
namespace {

// One side's largest distance between the lifted edge and its chord, at three points.
double side_deviation(bool sphere, const std::vector<Vec3>& E, const InputMap& input, const Lifting& lifted, int u,
                      int v) {
  double worst = 0;
  for (const double t : {0.25, 0.5, 0.75}) {
    Vec3 q = (1 - t) * E[u] + t * E[v];
    if (sphere) q.normalize();
    const Vec3 on_surface = input.lift(input.locate(q, lifted.on[u].face));
    worst = std::max(worst, (on_surface - ((1 - t) * lifted.x[u] + t * lifted.x[v])).norm());
  }
  return worst;
}

// The smallest corner angle of the triangles in the given embeddings (chords on the sphere).
double smallest_angle(const std::vector<const std::vector<Vec3>*>& embeddings, const std::vector<Face>& triangles) {
  double smallest = M_PI;
  for (const std::vector<Vec3>* E : embeddings)
    for (const Face& t : triangles)
      for (int k = 0; k < 3; ++k)
        smallest = std::min(smallest, detail::angle_at((*E)[t[k]], (*E)[t[(k + 1) % 3]], (*E)[t[(k + 2) % 3]]));
  return smallest;
}

struct Candidate {
  int u, v;
  double gain;  // the current diagonal's deviation minus the other's
};

}  // namespace

double edge_deviation(const CommonMesh& T, int u, int v, const InputMap& source, const InputMap& target,
                      const Lifting& on_source, const Lifting& on_target, double source_tolerance,
                      double target_tolerance) {
  return std::max(side_deviation(T.sphere, T.a, source, on_source, u, v) / source_tolerance,
                  side_deviation(T.sphere, T.b, target, on_target, u, v) / target_tolerance);
}

int flip_toward_surfaces(CommonMesh& T, const InputMap& source, const InputMap& target, const Lifting& on_source,
                         const Lifting& on_target, double source_tolerance, double target_tolerance,
                         EdgeFaces& edges, const std::vector<char>& near, const KeepGoing& keep_going) {
  constexpr double kWorthFlipping = 0.1, kBetterBy = 0.7, kSmallestAngle = 5 * M_PI / 180,
                   kSmallestSurfaceAngle = 1 * M_PI / 180;
  check_cancel(keep_going);
  std::vector<long long> keys;
  for (std::size_t f = 0; f < T.faces.size(); ++f)
    if (near.empty() || near[f])
      for (int k = 0; k < 3; ++k) keys.push_back(detail::edge_key(T.faces[f][k], T.faces[f][(k + 1) % 3]));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());

  std::vector<Candidate> candidates(keys.size(), Candidate{-1, -1, 0});
  for_each_until_cancelled(keys.size(), keep_going, [&](std::size_t e) {
    const int u = static_cast<int>(keys[e] >> 31), v = static_cast<int>(keys[e] & ((1LL << 31) - 1));
    EdgeQuad q{};
    if (!edge_quad(T, edges, u, v, q)) return;
    const double now = edge_deviation(T, u, v, source, target, on_source, on_target, source_tolerance, target_tolerance);
    if (now <= kWorthFlipping) return;
    // No flip makes slivers in a domain (later splits there would round to folds, and the maps
    // between the domains would stretch without bound), beyond those already there.
    // Nor does it make faces of no area on a surface (edges along one input edge make them).
    const std::vector<Face> old_faces = {T.faces[q.faces[0]], T.faces[q.faces[1]]};
    const std::vector<Face> new_faces = {{u, q.z, q.w}, {q.z, v, q.w}};
    if (smallest_angle({&T.a, &T.b}, new_faces) < std::min(kSmallestAngle, smallest_angle({&T.a, &T.b}, old_faces))) return;
    if (smallest_angle({&on_source.x, &on_target.x}, new_faces) <
        std::min(kSmallestSurfaceAngle, smallest_angle({&on_source.x, &on_target.x}, old_faces)))
      return;
    const double other =
        edge_deviation(T, q.w, q.z, source, target, on_source, on_target, source_tolerance, target_tolerance);
    if (!(other < kBetterBy * now)) return;
    // Nor does it turn a face against its input (a thin face can lie within the tolerance of the
    // surface and still be folded over on it). Asked last: it costs the most.
    const auto against = [&](const std::vector<Face>& faces) {
      int n = 0;
      for (const Face& f : faces)
        n += faces_against(T, T.a, source, on_source, f) + faces_against(T, T.b, target, on_target, f);
      return n;
    };
    if (against(new_faces) > against(old_faces)) return;
    candidates[e] = {u, v, now - other};
  });
  candidates.erase(std::remove_if(candidates.begin(), candidates.end(), [](const Candidate& c) { return c.u < 0; }),
                   candidates.end());
  // The largest gains first; ties by vertex indices, so the result does not depend on the threads.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return x.gain != y.gain ? x.gain > y.gain : std::make_pair(x.u, x.v) < std::make_pair(y.u, y.v);
  });
  std::vector<char> touched(T.faces.size(), 0);
  int flips = 0;
  for (const Candidate& c : candidates) {
    EdgeQuad q{};
    if (!edge_quad(T, edges, c.u, c.v, q) || touched[q.faces[0]] || touched[q.faces[1]]) continue;
    if (!flip_edge(T, edges, c.u, c.v)) continue;
    touched[q.faces[0]] = touched[q.faces[1]] = 1;
    ++flips;
  }
  return flips;
}

int flip_faces_against(CommonMesh& T, const ApproximatedSide& source, const ApproximatedSide& target,
                       double largest_error[2], std::size_t facing_against[2], const KeepGoing& keep_going) {
  constexpr int kSweeps = 3;
  constexpr double kSmallestAngle = 5 * M_PI / 180, kSmallestSurfaceAngle = 1 * M_PI / 180;
  const ApproximatedSide* sides[2] = {&source, &target};
  int flips = 0;
  // kSweeps sweeps of flips, each measuring first; the pass after the last only measures.
  for (int sweep = 0;; ++sweep) {
    check_cancel(keep_going);
    // Per face, the input vertices it holds and whether it faces against each input.
    const detail::IntLists held[2] = {held_by_faces(T.faces.size(), source.in_T),
                                      held_by_faces(T.faces.size(), target.in_T)};
    std::vector<char> against[2];
    for (int s = 0; s < 2; ++s) {
      against[s].assign(T.faces.size(), 0);
      for_each_until_cancelled(T.faces.size(), keep_going, [&](std::size_t f) {
        against[s][f] = faces_against(T, sides[s]->E, sides[s]->input, sides[s]->lifted, T.faces[f]);
      });
      facing_against[s] = static_cast<std::size_t>(std::count(against[s].begin(), against[s].end(), 1));
    }
    if (sweep == kSweeps) break;
    EdgeFaces edges(T.faces);
    std::vector<char> touched(T.faces.size(), 0);
    int flipped = 0;
    for (std::size_t f = 0; f < T.faces.size(); ++f) {
      if (!(against[0][f] || against[1][f]) || touched[f]) continue;
      if ((f & 255) == 0) check_cancel(keep_going);
      const Face face = T.faces[f];
      for (int k = 0; k < 3; ++k) {
        const int u = face[k], v = face[(k + 1) % 3];
        EdgeQuad q{};
        if (!edge_quad(T, edges, u, v, q) || touched[q.faces[0]] || touched[q.faces[1]]) continue;
        const std::vector<Face> old_faces = {T.faces[q.faces[0]], T.faces[q.faces[1]]};
        const std::vector<Face> new_faces = {{u, q.z, q.w}, {q.z, v, q.w}};
        int before = 0, after = 0;
        for (int s = 0; s < 2; ++s) {
          before += against[s][q.faces[0]] + against[s][q.faces[1]];
          for (const Face& g : new_faces) after += faces_against(T, sides[s]->E, sides[s]->input, sides[s]->lifted, g);
        }
        if (after >= before) continue;
        if (smallest_angle({&T.a, &T.b}, new_faces) < std::min(kSmallestAngle, smallest_angle({&T.a, &T.b}, old_faces)))
          continue;
        if (smallest_angle({&source.lifted.x, &target.lifted.x}, new_faces) <
            std::min(kSmallestSurfaceAngle, smallest_angle({&source.lifted.x, &target.lifted.x}, old_faces)))
          continue;
        double error[2];
        std::vector<int> inside[2], landed[2];
        bool within = true;
        for (int s = 0; s < 2 && within; ++s) {
          for (const int f : q.faces)
            inside[s].insert(inside[s].end(), held[s][static_cast<std::size_t>(f)].begin(),
                             held[s][static_cast<std::size_t>(f)].end());
          error[s] = patch_error(T.sphere, sides[s]->E, sides[s]->input, sides[s]->lifted, new_faces, inside[s],
                                 {{q.w, q.z}}, landed[s]);
          within = error[s] <= sides[s]->tolerance;
        }
        if (!within || !flip_edge(T, edges, u, v)) continue;
        // flip_edge keeps the faces' numbers: new_faces[0] is q.faces[0] now, new_faces[1] q.faces[1].
        for (int s = 0; s < 2; ++s) {
          for (std::size_t i = 0; i < inside[s].size(); ++i)
            sides[s]->in_T[static_cast<std::size_t>(inside[s][i])] = q.faces[landed[s][i]];
          largest_error[s] = std::max(largest_error[s], error[s]);
        }
        touched[q.faces[0]] = touched[q.faces[1]] = 1;
        ++flipped;
        break;
      }
    }
    flips += flipped;
    if (flipped == 0) break;
  }
  return flips;
}

int flip_degenerate_faces(CommonMesh& T, EdgeFaces& edges, const Lifting& on_source, const Lifting& on_target) {
  // Flat by the library's rule for a zero-area face (validate_mesh), with a margin: twice the area
  // below 1e-9 of the longest edge squared.
  constexpr double kFlat = 1e-9;
  const auto flat_on = [&](const std::vector<Vec3>& x, const Face& f) {
    const Vec3 e0 = x[f[1]] - x[f[0]], e1 = x[f[2]] - x[f[1]], e2 = x[f[0]] - x[f[2]];
    const double longest = std::max({e0.squaredNorm(), e1.squaredNorm(), e2.squaredNorm()});
    return e0.cross(e2).norm() <= kFlat * longest;
  };
  const auto flat = [&](const Face& f) { return flat_on(on_source.x, f) || flat_on(on_target.x, f); };
  int flips = 0;
  for (std::size_t f = 0; f < T.faces.size(); ++f) {
    if (!flat(T.faces[f])) continue;
    // Its edges longest first, by the larger of the two surfaces' lengths.
    const Face face = T.faces[f];
    std::array<std::pair<double, int>, 3> order;
    for (int k = 0; k < 3; ++k) {
      const int u = face[k], v = face[(k + 1) % 3];
      order[k] = {-std::max((on_source.x[u] - on_source.x[v]).norm(), (on_target.x[u] - on_target.x[v]).norm()), k};
    }
    std::sort(order.begin(), order.end());
    for (const auto& [length, k] : order) {
      const int u = face[k], v = face[(k + 1) % 3];
      EdgeQuad q{};
      if (!edge_quad(T, edges, u, v, q)) continue;
      if (flat({u, q.z, q.w}) || flat({q.z, v, q.w})) continue;
      if (flip_edge(T, edges, u, v)) {
        ++flips;
        break;
      }
    }
  }
  return flips;
}

}  // namespace meshmorph::correspond
