#include "correspond/collapse_edges.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <atomic>
#include <iterator>

#include "detail/int_lists.h"
#include "detail/orientation.h"
#include "detail/triangle_angles.h"

namespace meshmorph::correspond {
namespace {

// The sine of a face's smallest angle on one lifted surface.
double smallest_sine(const std::vector<Vec3>& x, const Face& f) { return detail::sin_smallest_angle(x[f[0]], x[f[1]], x[f[2]]); }

double quality(const std::vector<Face>& faces, const Lifting& s, const Lifting& t) {
  double q = 1;
  for (const Face& f : faces) q = std::min({q, smallest_sine(s.x, f), smallest_sine(t.x, f)});
  return q;
}

const double kSliverSine = std::sin(5 * M_PI / 180);

struct Collapse {
  int v = -1, u = -1;
  double loss_s = 0, loss_t = 0;  // lifted area lost on each surface (negative: gained)
  std::vector<int> landed_s, landed_t;  // per input vertex of v's star: the index in v's kept faces
};

}  // namespace

Collapses collapse_edges(CommonMesh& T, const ApproximatedSide& source, const ApproximatedSide& target,
                         std::vector<char>& fixed, const std::vector<char>& candidates, AreaBudget& area_budget,
                         const KeepGoing& keep_going, const CollapseReach& reach) {
  Collapses result;
  const int n = T.vertices();
  const std::size_t m = T.faces.size();
  fixed.resize(static_cast<std::size_t>(n), 0);  // vertices made since it was set are not fixed
  // Per vertex its faces (its star) and its neighbours, sorted; per face the input vertices it holds.
  const detail::IntLists stars(static_cast<std::size_t>(n), [&](const auto& emit) {
    for (std::size_t f = 0; f < m; ++f)
      for (int k = 0; k < 3; ++k) emit(static_cast<std::size_t>(T.faces[f][k]), static_cast<int>(f));
  });
  detail::IntLists rings(static_cast<std::size_t>(n), [&](const auto& emit) {
    for (std::size_t f = 0; f < m; ++f)
      for (int k = 0; k < 3; ++k) emit(static_cast<std::size_t>(T.faces[f][k]), T.faces[f][(k + 1) % 3]);
  });
  for (std::size_t v = 0; v < rings.size(); ++v) std::sort(rings.begin_of(v), rings.end_of(v));
  const detail::IntLists held_s = held_by_faces(m, source.in_T), held_t = held_by_faces(m, target.in_T);
  const auto inside_of = [](const detail::IntLists::Range& faces, const detail::IntLists& held) {
    std::vector<int> inside;
    for (const int f : faces) inside.insert(inside.end(), held[f].begin(), held[f].end());
    return inside;
  };
  const auto movable = [&](int v) { return !fixed[v] && (T.sphere || !T.rim[v]); };

  // Each face of T against how many inputs (-1: not measured yet), measured once however many stars
  // it is in; faces_against is most of a sweep's time.
  std::vector<std::atomic<signed char>> against_now(m);
  for (auto& a : against_now) a.store(-1, std::memory_order_relaxed);
  const auto against_of = [&](int f) {
    signed char a = against_now[static_cast<std::size_t>(f)].load(std::memory_order_relaxed);
    if (a < 0) {
      const Face& face = T.faces[static_cast<std::size_t>(f)];
      a = static_cast<signed char>(faces_against(T, T.a, source.input, source.lifted, face) +
                                   faces_against(T, T.b, target.input, target.lifted, face));
      against_now[static_cast<std::size_t>(f)].store(a, std::memory_order_relaxed);
    }
    return static_cast<int>(a);
  };
  std::vector<Collapse> found(static_cast<std::size_t>(n));
  for_each_until_cancelled(static_cast<std::size_t>(n), keep_going, [&](std::size_t vi) {
    const int v = static_cast<int>(vi);
    if (!movable(v) || (!candidates.empty() && !candidates[vi])) return;
    const detail::IntLists::Range ring = rings[vi];
    // Neighbours nearest first, by the longer of the edge's two lifts in units of the tolerance.
    std::vector<std::pair<double, int>> order;
    for (const int u : ring)
      order.emplace_back(std::max((source.lifted.x[u] - source.lifted.x[v]).norm() / source.tolerance,
                                  (target.lifted.x[u] - target.lifted.x[v]).norm() / target.tolerance),
                         u);
    std::sort(order.begin(), order.end());
    std::vector<Face> old_faces;
    for (const int f : stars[vi]) old_faces.push_back(T.faces[f]);
    const double old_quality = quality(old_faces, source.lifted, target.lifted);
    const auto against = [&](const std::vector<Face>& faces) {
      int count = 0;
      for (const Face& f : faces)
        count += faces_against(T, T.a, source.input, source.lifted, f) + faces_against(T, T.b, target.input, target.lifted, f);
      return count;
    };
    int old_against = -1;
    const std::vector<int> inside_s = inside_of(stars[vi], held_s), inside_t = inside_of(stars[vi], held_t);
    for (std::size_t k = 0; k < std::min(order.size(), reach.neighbours); ++k) {
      const int u = order[k].second;
      // The link condition: u and v share exactly the two neighbours across their edge.
      const detail::IntLists::Range ring_u = rings[static_cast<std::size_t>(u)];
      std::vector<int> common;
      std::set_intersection(ring.begin(), ring.end(), ring_u.begin(), ring_u.end(), std::back_inserter(common));
      if (common.size() != 2) continue;
      std::vector<Face> faces;
      for (Face f : old_faces) {
        if (f[0] == u || f[1] == u || f[2] == u) continue;
        for (int& c : f)
          if (c == v) c = u;
        faces.push_back(f);
      }
      if (faces.size() + 2 != old_faces.size()) continue;
      bool positive = true;
      for (const Face& f : faces)
        positive = positive && detail::positive(T.sphere, T.a[f[0]], T.a[f[1]], T.a[f[2]]) &&
                   detail::positive(T.sphere, T.b[f[0]], T.b[f[1]], T.b[f[2]]);
      if (!positive) continue;
      if (quality(faces, source.lifted, target.lifted) < reach.shape_share * std::min(old_quality, kSliverSine)) continue;
      std::vector<std::pair<int, int>> new_edges;
      for (const int x : ring)
        if (x != u && !std::binary_search(ring_u.begin(), ring_u.end(), x)) new_edges.emplace_back(u, x);
      Collapse c{v, u, lifted_area(old_faces, source.lifted) - lifted_area(faces, source.lifted),
                 lifted_area(old_faces, target.lifted) - lifted_area(faces, target.lifted), {}, {}};
      if (patch_error(T.sphere, T.a, source.input, source.lifted, faces, inside_s, new_edges, c.landed_s) >
          source.tolerance)
        continue;
      if (patch_error(T.sphere, T.b, target.input, target.lifted, faces, inside_t, new_edges, c.landed_t) >
          target.tolerance)
        continue;
      // Asked last: on cow it costs three times the error bound a try and refuses a twelfth as many.
      if (old_against < 0) {
        old_against = 0;
        for (const int f : stars[vi]) old_against += against_of(f);
      }
      if (against(faces) > old_against) continue;
      found[vi] = std::move(c);
      return;
    }
  });

  // Applied where nothing they were judged on changed before them in this sweep, those that flatten the
  // surfaces least first, while the area budget lasts.
  std::vector<const Collapse*> order;
  for (const Collapse& c : found)
    if (c.v >= 0) order.push_back(&c);
  // By the larger of the two losses, each relative to its surface's lifted area: collapses that gain
  // area (in hollows) come first and pay for some of those that lose it.
  const double area_s = lifted_area(T.faces, source.lifted), area_t = lifted_area(T.faces, target.lifted);
  const auto cost = [&](const Collapse* c) { return std::max(c->loss_s / area_s, c->loss_t / area_t); };
  std::stable_sort(order.begin(), order.end(), [&](const Collapse* x, const Collapse* y) { return cost(x) < cost(y); });
  std::vector<char> touched(static_cast<std::size_t>(n), 0), removed_face(m, 0), changed_face(m, 0);
  std::vector<char> gone(static_cast<std::size_t>(n), 0), blocked(static_cast<std::size_t>(n), 0);
  for (const Collapse* pc : order) {
    const Collapse& c = *pc;
    if (c.loss_s > area_budget.source || c.loss_t > area_budget.target) {
      blocked[static_cast<std::size_t>(c.v)] = 1;  // the next sweep may have the area for it
      continue;
    }
    // A collapse changes the faces and rings of v's star only; what this one was judged on (v's faces,
    // v's and u's rings) is as it was while neither v nor u was in the star of one made before.
    if (touched[static_cast<std::size_t>(c.v)] || touched[static_cast<std::size_t>(c.u)]) {
      blocked[static_cast<std::size_t>(c.v)] = 1;
      continue;
    }
    for (const int f : stars[static_cast<std::size_t>(c.v)])
      for (const int x : T.faces[f]) touched[static_cast<std::size_t>(x)] = 1;
    std::vector<int> kept;  // v's faces that stay, now with u, in the order patch_error saw them
    for (const int f : stars[static_cast<std::size_t>(c.v)]) {
      Face& F = T.faces[f];
      if (F[0] == c.u || F[1] == c.u || F[2] == c.u) {
        removed_face[f] = 1;
        continue;
      }
      for (int& x : F)
        if (x == c.v) x = c.u;
      changed_face[f] = 1;
      kept.push_back(f);
    }
    const auto regroup = [&](const ApproximatedSide& side, const detail::IntLists& held,
                             const std::vector<int>& landed) {
      const std::vector<int> inside = inside_of(stars[static_cast<std::size_t>(c.v)], held);
      for (std::size_t i = 0; i < inside.size(); ++i)
        side.in_T[static_cast<std::size_t>(inside[i])] = kept[static_cast<std::size_t>(landed[i])];
    };
    regroup(source, held_s, c.landed_s);
    regroup(target, held_t, c.landed_t);
    gone[static_cast<std::size_t>(c.v)] = 1;
    area_budget.source -= c.loss_s;
    area_budget.target -= c.loss_t;
    ++result.count;
  }
  if (result.count == 0) return result;

  // Renumbered without the vertices and faces that went.
  result.vertex_map.assign(static_cast<std::size_t>(n), -1);
  int next = 0;
  for (int v = 0; v < n; ++v)
    if (!gone[v]) {
      result.vertex_map[v] = next;
      result.next_candidates.push_back(touched[v] || blocked[v]);
      T.a[next] = T.a[v];
      T.b[next] = T.b[v];
      if (!T.rim.empty()) T.rim[next] = T.rim[v];
      source.lifted.on[next] = source.lifted.on[v];
      source.lifted.x[next] = source.lifted.x[v];
      target.lifted.on[next] = target.lifted.on[v];
      target.lifted.x[next] = target.lifted.x[v];
      fixed[next] = fixed[v];
      ++next;
    }
  for (auto* list : {&T.a, &T.b, &source.lifted.x, &target.lifted.x}) list->resize(static_cast<std::size_t>(next));
  if (!T.rim.empty()) T.rim.resize(static_cast<std::size_t>(next));
  source.lifted.on.resize(static_cast<std::size_t>(next));
  target.lifted.on.resize(static_cast<std::size_t>(next));
  fixed.resize(static_cast<std::size_t>(next));
  result.face_map.assign(m, -1);
  std::size_t faces = 0;
  for (std::size_t f = 0; f < m; ++f) {
    if (removed_face[f]) continue;
    result.face_map[f] = static_cast<int>(faces);
    Face F = T.faces[f];
    for (int& x : F) x = result.vertex_map[static_cast<std::size_t>(x)];
    T.faces[faces] = F;
    result.changed.push_back(changed_face[f]);
    ++faces;
  }
  T.faces.resize(faces);
  for (const ApproximatedSide* side : {&source, &target})
    for (int& f : side->in_T)
      if (f >= 0) f = result.face_map[static_cast<std::size_t>(f)];
  return result;
}

}  // namespace meshmorph::correspond
