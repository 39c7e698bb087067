#include "metamesh/refinement.h"

#include <algorithm>

#include "detail/boundary.h"
#include "meshmorph/error.h"
#include "meshmorph/metamesh/locate_points.h"

namespace meshmorph::detail {

using Vec3 = Eigen::Vector3d;

MetameshRefinement::MetameshRefinement(const VerticesRef& St, const VerticesRef& Vt, const FacesRef& Ft,
                                       const VerticesRef& Q, WarpDomain domain)
    : domain_(domain), Q_(Q) {
  for (Eigen::Index i = 0; i < St.rows(); ++i) {
    param_.push_back(St.row(i).transpose());
    target_.push_back(Vt.row(i).transpose());
  }
  for (Eigen::Index f = 0; f < Ft.rows(); ++f) faces_.push_back({{Ft(f, 0), Ft(f, 1), Ft(f, 2)}, 0, {}, true});
  // The rim.
  on_boundary_.assign(param_.size(), 0);
  for (const auto& [a, b] : boundary_edges(Ft, St.rows())) {
    boundary_edges_.insert(edge_key(a, b));
    on_boundary_[a] = on_boundary_[b] = 1;
  }
}

Vec3 MetameshRefinement::barycentric_of(std::size_t f, int p) const {
  const auto& v = faces_[f].v;
  return barycentric(param_[v[0]], param_[v[1]], param_[v[2]], Q_.row(p).transpose(), domain_);
}

template <typename Children>
void MetameshRefinement::replace(std::size_t f, const Children& children, int halvings, int (*guess)(const Vec3&)) {
  std::vector<std::vector<int>> held(children.size());
  const auto& parent = faces_[f].v;
  for (const int p : faces_[f].points) {
    const Vec3 q = Q_.row(p).transpose();
    if (guess) {  // the likely child first: one test instead of one per child, when it holds q
      const int k = guess(barycentric(param_[parent[0]], param_[parent[1]], param_[parent[2]], q, domain_));
      const auto& t = children[static_cast<std::size_t>(k)];
      if (barycentric(param_[t[0]], param_[t[1]], param_[t[2]], q, domain_).minCoeff() >= 0) {
        held[static_cast<std::size_t>(k)].push_back(p);
        continue;
      }
    }
    std::size_t best = 0;
    double best_min = -1e300;
    for (std::size_t k = 0; k < children.size(); ++k) {
      const auto& t = children[k];
      const double m = barycentric(param_[t[0]], param_[t[1]], param_[t[2]], q, domain_).minCoeff();
      if (m > best_min) best_min = m, best = k;
    }
    held[best].push_back(p);
  }
  faces_[f].alive = false;
  faces_[f].points.clear();
  for (std::size_t k = 0; k < children.size(); ++k) faces_.push_back({children[k], halvings, std::move(held[k]), true});
}

std::vector<int> MetameshRefinement::insert_on_rim(const std::vector<RimPoint>& points) {
  // The face of each rim edge, with the edge's direction in it.
  std::unordered_map<long long, std::size_t> face_of;
  for (std::size_t f = 0; f < faces_.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (boundary_edges_.count(edge_key(faces_[f].v[k], faces_[f].v[(k + 1) % 3]))) face_of[edge_key(faces_[f].v[k], faces_[f].v[(k + 1) % 3])] = f;
  std::unordered_map<long long, std::vector<std::size_t>> on_edge;  // indices into points
  for (std::size_t i = 0; i < points.size(); ++i) on_edge[edge_key(points[i].from, points[i].to)].push_back(i);

  std::vector<int> made(points.size(), -1);
  for (auto& [edge, indices] : on_edge) {
    const auto found = face_of.find(edge);
    if (found == face_of.end()) continue;
    std::size_t f = found->second;
    // An ear has two rim edges; once one is fanned, the other is in the fan's last face.
    auto has_edge = [&](const Face& face) {
      for (int k = 0; k < 3; ++k)
        if (edge_key(face.v[k], face.v[(k + 1) % 3]) == edge) return true;
      return false;
    };
    for (std::size_t g = faces_.size(); !faces_[f].alive && g-- > 0;)
      if (faces_[g].alive && has_edge(faces_[g])) f = g;
    const auto v = faces_[f].v;
    int k = 0;
    while (edge_key(v[k], v[(k + 1) % 3]) != edge) ++k;
    const int a = v[k], b = v[(k + 1) % 3], c = v[(k + 2) % 3];
    // Fractions from a towards b, in order along the edge.
    std::vector<std::pair<double, std::size_t>> along;
    for (const std::size_t i : indices) along.push_back({points[i].from == a ? points[i].s : 1.0 - points[i].s, i});
    std::sort(along.begin(), along.end());
    std::vector<int> chain{a};
    for (const auto& [s, i] : along) {
      if (s <= 1e-9 || s >= 1 - 1e-9) continue;  // on a corner already
      const int m = next_vertex();
      param_.push_back(points[i].q);
      target_.push_back((1 - s) * target_[a] + s * target_[b]);
      on_boundary_.push_back(1);
      made[i] = m;
      chain.push_back(m);
    }
    chain.push_back(b);
    boundary_edges_.erase(edge);
    std::vector<std::array<int, 3>> fan;
    for (std::size_t j = 0; j + 1 < chain.size(); ++j) {
      boundary_edges_.insert(edge_key(chain[j], chain[j + 1]));
      fan.push_back({chain[j], chain[j + 1], c});
    }
    if (fan.size() > 1) replace(f, fan, faces_[f].halvings);
  }
  return made;
}

void MetameshRefinement::red_split(std::size_t f) {
  const auto [a, b, c] = faces_[f].v;
  const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
  const std::array<std::array<int, 3>, 4> children{{{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}}};
  // In the plane the child holding a point follows from its barycentric coordinates in the parent
  // (a corner child where one is at least 1/2, else the middle); on the sphere nearly always.
  auto child_of = [](const Vec3& w) { return w[0] >= 0.5 ? 0 : w[1] >= 0.5 ? 1 : w[2] >= 0.5 ? 2 : 3; };
  replace(f, children, faces_[f].halvings + 2, +child_of);
  ++red_;
}

int MetameshRefinement::insert_sample(std::size_t f, int p) {
  const auto [a, b, c] = faces_[f].v;
  const Vec3 w = barycentric_of(f, p);
  auto& points = faces_[f].points;
  points.erase(std::remove(points.begin(), points.end(), p), points.end());
  const int v = next_vertex();
  param_.push_back(Q_.row(p).transpose());
  target_.push_back(w[0] * target_[a] + w[1] * target_[b] + w[2] * target_[c]);
  on_boundary_.push_back(0);
  const std::array<std::array<int, 3>, 3> children{{{a, b, v}, {b, c, v}, {c, a, v}}};
  replace(f, children, faces_[f].halvings);
  return v;
}

void MetameshRefinement::green_split(std::size_t f, int edge) {
  bisect(f, edge);  // the same halving, counted as a closure
  ++green_;
}

void MetameshRefinement::bisect(std::size_t f, int edge) {
  const auto v = faces_[f].v;
  const int a = v[edge], b = v[(edge + 1) % 3], c = v[(edge + 2) % 3];
  const int m = midpoint(a, b);
  const std::array<std::array<int, 3>, 2> children{{{a, m, c}, {m, b, c}}};
  replace(f, children, faces_[f].halvings + 1);
}

void MetameshRefinement::blue_split(std::size_t f, int unsplit_edge) {
  // Corners in order c, a, b with edge (c, a) unsplit and both (a, b) and (b, c) split.
  const auto v = faces_[f].v;
  const int c = v[unsplit_edge], a = v[(unsplit_edge + 1) % 3], b = v[(unsplit_edge + 2) % 3];
  const int ab = midpoint(a, b), bc = midpoint(b, c);
  std::array<std::array<int, 3>, 3> children{{{ab, b, bc}, {a, ab, bc}, {a, bc, c}}};
  if ((param_[ab] - param_[c]).squaredNorm() < (param_[a] - param_[bc]).squaredNorm())
    children = {{{ab, b, bc}, {a, ab, c}, {ab, bc, c}}};
  replace(f, children, faces_[f].halvings + 1);  // each child has at most half the area
  ++blue_;
}

void MetameshRefinement::close_t_junctions(bool longest_edge, int max_halvings) {
  // Children are visited too: a half edge can be split again where a neighbour was refined deeper.
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    if ((f & 1023) == 0) poll_cancel();
    if (!faces_[f].alive) continue;
    const auto v = faces_[f].v;
    auto count_split = [&](int& split, int& split_edge, int& unsplit_edge) {
      split = 0;
      for (int k = 0; k < 3; ++k) {
        if (has_midpoint(v[k], v[(k + 1) % 3]))
          ++split, split_edge = k;
        else
          unsplit_edge = k;
      }
    };
    int split = 0, split_edge = -1, unsplit_edge = -1;
    count_split(split, split_edge, unsplit_edge);
    if (longest_edge && split > 0 && split < 3 && faces_[f].halvings < max_halvings) {
      int longest = 0;
      for (int k = 1; k < 3; ++k)
        if ((param_[v[(k + 1) % 3]] - param_[v[k]]).squaredNorm() >
            (param_[v[(longest + 1) % 3]] - param_[v[longest]]).squaredNorm())
          longest = k;
      if (!has_midpoint(v[longest], v[(longest + 1) % 3])) {
        midpoint(v[longest], v[(longest + 1) % 3]);
        count_split(split, split_edge, unsplit_edge);
      }
    }
    if (split == 3)
      red_split(f);
    else if (split == 2)
      blue_split(f, unsplit_edge);
    else if (split == 1)
      green_split(f, split_edge);
  }
}

MatrixX3i MetameshRefinement::live_faces() const {
  std::vector<int> corners;
  for (const auto& face : faces_)
    if (face.alive) corners.insert(corners.end(), face.v.begin(), face.v.end());
  return Eigen::Map<const MatrixX3i>(corners.data(), static_cast<Eigen::Index>(corners.size() / 3), 3);
}

int MetameshRefinement::next_vertex() {
  MESHMORPH_REQUIRE(param_.size() < vertex_cap_, Error, "metamesh: the refinement needs more than ", vertex_cap_,
                    " vertices (its cap); the inputs differ too much in detail where the pairs meet: try a larger "
                    "--max-error (max_error_percent), or 0 to turn the refinement off");
  return static_cast<int>(param_.size());
}

// The edge's midpoint, made once: on the domain the middle of the edge (pushed onto the sphere), on
// the target the middle of its 3D edge, which lies on the target's surface (VI.17).
int MetameshRefinement::midpoint(int a, int b) {
  const long long key = edge_key(a, b);
  if (const auto found = midpoint_.find(key); found != midpoint_.end()) return found->second;
  const auto [it, added] = midpoint_.emplace(key, next_vertex());
  if (added) {
    Vec3 p = 0.5 * (param_[a] + param_[b]);
    if (domain_ == WarpDomain::kSphere) p.normalize();
    param_.push_back(p);
    target_.push_back(0.5 * (target_[a] + target_[b]));
    const bool rim = boundary_edges_.count(edge_key(a, b)) > 0;
    on_boundary_.push_back(rim ? 1 : 0);
    if (rim) {
      boundary_edges_.insert(edge_key(a, it->second));
      boundary_edges_.insert(edge_key(it->second, b));
    }
  }
  return it->second;
}

}  // namespace meshmorph::detail
