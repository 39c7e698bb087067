// Zero-area and needle faces, removed with as little change as possible: a needle (two corners at or
// almost at one point) by collapsing its shortest edge into the lower-numbered end, which stays where
// it is; a cap (a corner on the opposite edge) by flipping that edge, which keeps the surface exactly,
// or, where the flip is impossible, by collapsing the corner into the nearer end of the edge. A
// collapse is only made when it keeps the mesh manifold (the link condition) and turns no face over.
#include <algorithm>
#include <deque>

#include "work_mesh.h"

namespace meshmorph::repair {
namespace {

using Vec3 = Eigen::Vector3d;

bool contains(const Face& t, int v) { return t[0] == v || t[1] == v || t[2] == v; }

class Collapser {
 public:
  Collapser(WorkMesh& mesh, double needle_ratio) : m_(mesh), ratio_(needle_ratio), dead_(mesh.F.size(), 0),
                                                   faces_of_(mesh.V.size()) {
    for (int f = 0; f < static_cast<int>(m_.F.size()); ++f)
      for (int v : m_.F[f]) faces_of_[v].push_back(f);
  }

  void run(RepairReport& report) {
    std::deque<int> work;
    for (int f = 0; f < static_cast<int>(m_.F.size()); ++f) work.push_back(f);
    // Each operation removes a face or makes two faces good; the bound only guards against a cycle.
    std::size_t budget = 4 * m_.F.size() + 16;
    while (!work.empty() && budget > 0) {
      const int f = work.front();
      work.pop_front();
      if (dead_[f]) continue;
      const Kind kind = classify(m_.F[f]);
      if (kind == Kind::kGood) continue;
      --budget;
      std::vector<int> touched;
      if (kind == Kind::kNeedle ? fix_needle(f, report, touched) : fix_cap(f, report, touched))
        for (int g : touched) work.push_back(g);
    }
    for (int f = 0; f < static_cast<int>(m_.F.size()); ++f)
      if (!dead_[f] && classify(m_.F[f]) != Kind::kGood) ++report.degenerate_faces_left;
    m_.remove_faces(dead_);
  }

 private:
  enum class Kind { kGood, kNeedle, kCap };

  Kind classify(const Face& t) const {
    const Vec3 &a = m_.V[t[0]], &b = m_.V[t[1]], &c = m_.V[t[2]];
    const double l0 = (b - a).norm(), l1 = (c - b).norm(), l2 = (a - c).norm();
    const double shortest = std::min({l0, l1, l2}), longest = std::max({l0, l1, l2});
    if (shortest <= ratio_ * longest) return Kind::kNeedle;
    return is_zero_area(a, b, c) ? Kind::kCap : Kind::kGood;
  }

  std::vector<int> live_faces(int v) {
    std::vector<int>& list = faces_of_[v];
    list.erase(std::remove_if(list.begin(), list.end(), [&](int f) { return dead_[f] || !contains(m_.F[f], v); }),
               list.end());
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    return list;
  }

  std::vector<int> neighbours(int v) {
    std::vector<int> out;
    for (int f : live_faces(v))
      for (int u : m_.F[f])
        if (u != v) out.push_back(u);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  std::vector<int> faces_with_edge(int a, int b) {
    std::vector<int> out;
    for (int f : live_faces(a))
      if (contains(m_.F[f], b)) out.push_back(f);
    return out;
  }

  bool on_boundary(int v) {
    for (int u : neighbours(v))
      if (faces_with_edge(v, u).size() == 1) return true;
    return false;
  }

  static Vec3 normal(const Vec3& a, const Vec3& b, const Vec3& c) { return (b - a).cross(c - a); }

  // Collapses u into w (w keeps its position); false, with nothing changed, when that would break the
  // manifold or turn a face over.
  bool collapse(int u, int w, RepairReport& report, std::vector<int>& touched) {
    const std::vector<int> shared = faces_with_edge(u, w);
    if (shared.empty() || shared.size() > 2) return false;
    std::vector<int> opposite;
    for (int f : shared)
      for (int v : m_.F[f])
        if (v != u && v != w) opposite.push_back(v);
    std::sort(opposite.begin(), opposite.end());
    const std::vector<int> nu = neighbours(u), nw = neighbours(w);
    std::vector<int> common;
    std::set_intersection(nu.begin(), nu.end(), nw.begin(), nw.end(), std::back_inserter(common));
    if (common != opposite) return false;  // the link condition
    if (shared.size() == 2 && on_boundary(u) && on_boundary(w)) return false;  // would pinch the boundary
    for (int f : live_faces(u)) {
      if (contains(m_.F[f], w)) continue;
      Face after = m_.F[f];
      for (int& v : after) v = v == u ? w : v;
      const Vec3 before_n = normal(m_.V[m_.F[f][0]], m_.V[m_.F[f][1]], m_.V[m_.F[f][2]]);
      const Vec3 after_n = normal(m_.V[after[0]], m_.V[after[1]], m_.V[after[2]]);
      if (is_zero_area(m_.V[after[0]], m_.V[after[1]], m_.V[after[2]]) || before_n.dot(after_n) < 0) return false;
    }
    for (int f : live_faces(u)) {
      if (contains(m_.F[f], w)) {
        dead_[f] = 1;
        ++report.removed_degenerate_faces;
        continue;
      }
      for (int& v : m_.F[f]) v = v == u ? w : v;
      faces_of_[w].push_back(f);
    }
    faces_of_[u].clear();
    m_.merged_into[u] = w;
    ++report.collapsed_edges;
    touched = live_faces(w);
    return true;
  }

  bool fix_needle(int f, RepairReport& report, std::vector<int>& touched) {
    const Face t = m_.F[f];
    int best = 0;
    for (int k = 1; k < 3; ++k)
      if ((m_.V[t[(k + 1) % 3]] - m_.V[t[k]]).squaredNorm() < (m_.V[t[(best + 1) % 3]] - m_.V[t[best]]).squaredNorm())
        best = k;
    const int a = t[best], b = t[(best + 1) % 3];
    return collapse(std::max(a, b), std::min(a, b), report, touched) ||
           collapse(std::min(a, b), std::max(a, b), report, touched);
  }

  bool fix_cap(int f, RepairReport& report, std::vector<int>& touched) {
    Face t = m_.F[f];
    int longest = 0;
    for (int k = 1; k < 3; ++k)
      if ((m_.V[t[(k + 1) % 3]] - m_.V[t[k]]).squaredNorm() >
          (m_.V[t[(longest + 1) % 3]] - m_.V[t[longest]]).squaredNorm())
        longest = k;
    const int a = t[longest], b = t[(longest + 1) % 3], c = t[(longest + 2) % 3];
    if (flip(f, a, b, c, report, touched)) return true;
    const bool a_nearer = (m_.V[c] - m_.V[a]).squaredNorm() <= (m_.V[c] - m_.V[b]).squaredNorm();
    return collapse(c, a_nearer ? a : b, report, touched) || collapse(c, a_nearer ? b : a, report, touched);
  }

  // Face f walks a -> b -> c; its neighbour across ab walks b -> a -> d. They become (c, a, d) and
  // (b, c, d), which cover the same surface when c lies on ab.
  bool flip(int f, int a, int b, int c, RepairReport& report, std::vector<int>& touched) {
    const std::vector<int> across = faces_with_edge(a, b);
    if (across.size() != 2) return false;
    const int g = across[0] == f ? across[1] : across[0];
    const Face& u = m_.F[g];
    int d = -1;
    for (int k = 0; k < 3; ++k)
      if (u[k] == b && u[(k + 1) % 3] == a) d = u[(k + 2) % 3];
    if (d < 0 || d == c || !faces_with_edge(c, d).empty()) return false;
    if (is_zero_area(m_.V[c], m_.V[a], m_.V[d]) || is_zero_area(m_.V[b], m_.V[c], m_.V[d])) return false;
    m_.F[f] = {c, a, d};
    m_.F[g] = {b, c, d};
    faces_of_[c].push_back(g);
    faces_of_[d].push_back(f);
    ++report.flipped_edges;
    touched = {f, g};
    return true;
  }

  WorkMesh& m_;
  double ratio_;
  std::vector<char> dead_;
  std::vector<std::vector<int>> faces_of_;
};

}  // namespace

void collapse_degenerate_faces(WorkMesh& mesh, double needle_ratio, RepairReport& report) {
  report.removed_repeated_faces += remove_repeated_corner_faces(mesh);
  Collapser(mesh, needle_ratio).run(report);
}

}  // namespace meshmorph::repair
