#include "correspond/coarse_domain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "detail/orientation.h"

namespace meshmorph::correspond {
namespace {

CommonMesh icosphere() {
  CommonMesh C;
  const double t = (1 + std::sqrt(5.0)) / 2;
  const double base[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (const auto& p : base) C.a.push_back(Vec3(p[0], p[1], p[2]).normalized());
  C.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < 3; ++level) {
    std::map<std::pair<int, int>, int> middle;
    const auto mid = [&](int u, int v) {
      const auto key = std::minmax(u, v);
      const auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      C.a.push_back((C.a[u] + C.a[v]).normalized());
      return middle[key] = static_cast<int>(C.a.size()) - 1;
    };
    std::vector<Face> finer;
    for (const Face& f : C.faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      finer.insert(finer.end(), {{f[0], ab, ca}, {f[1], bc, ab}, {f[2], ca, bc}, {ab, bc, ca}});
    }
    C.faces = std::move(finer);
  }
  C.rim.assign(C.a.size(), 0);
  return C;
}

CommonMesh disk_rings() {
  constexpr int kRings = 10;
  CommonMesh C;
  C.sphere = false;
  C.a.push_back(Vec3::Zero());
  std::vector<int> first{0}, count{1};
  for (int k = 1; k <= kRings; ++k) {
    first.push_back(static_cast<int>(C.a.size()));
    count.push_back(6 * k);
    for (int j = 0; j < 6 * k; ++j) {
      const double angle = 2 * M_PI * j / (6 * k);
      C.a.push_back(Vec3(std::cos(angle), std::sin(angle), 0) * (static_cast<double>(k) / kRings));
    }
  }
  // Between ring k - 1 and ring k: walk both by angle, always advancing the one whose next point
  // comes first, so each triangle joins neighbours of both rings (counter-clockwise).
  for (int k = 1; k <= kRings; ++k) {
    const int n_in = count[k - 1], n_out = count[k];
    int i = 0, o = 0;
    while (i < n_in || o < n_out) {
      const double next_in = (i + 1.0) / n_in, next_out = (o + 1.0) / n_out;
      const int in_now = first[k - 1] + i % n_in, out_now = first[k] + o % n_out;
      if (o < n_out && (next_out <= next_in || i >= n_in || n_in == 1)) {
        C.faces.push_back({in_now, out_now, first[k] + (o + 1) % n_out});
        ++o;
      } else {
        C.faces.push_back({in_now, out_now, first[k - 1] + (i + 1) % n_in});
        ++i;
      }
      if (n_in == 1 && o >= n_out) break;
    }
  }
  C.rim.assign(C.a.size(), 0);
  for (int j = 0; j < count[kRings]; ++j) C.rim[first[kRings] + j] = 1;
  return C;
}

bool ring_positive(const CommonMesh& C, const std::vector<int>& ring) {
  for (const int f : ring)
    if (!detail::positive(C.sphere, C.a[C.faces[f][0]], C.a[C.faces[f][1]], C.a[C.faces[f][2]])) return false;
  return true;
}

double angle_at(const Vec3& p, const Vec3& q, const Vec3& r) {
  return std::acos(std::clamp((q - p).normalized().dot((r - p).normalized()), -1.0, 1.0));
}

// Edge flips toward the Delaunay triangulation of C's a-embedding (before b is set), so that points
// inserted by splitting a face leave no sliver: a sliver's map gets a Jacobian far from its
// neighbours', a sharp crease that a fine triangle of T straddling it cannot follow.
void make_delaunay(CommonMesh& C) {
  for (int sweep = 0; sweep < 32; ++sweep) {
    bool flipped = false;
    EdgeFaces edges(C.faces);
    for (std::size_t f = 0; f < C.faces.size(); ++f) {
      for (int k = 0; k < 3; ++k) {
        const int u = C.faces[f][k], v = C.faces[f][(k + 1) % 3], w = C.faces[f][(k + 2) % 3];
        const auto sides = edges.of(u, v);
        const int g = sides[0] == static_cast<int>(f) ? sides[1] : sides[0];
        if (g < 0) continue;
        int x = -1;
        for (const int c : C.faces[g])
          if (c != u && c != v) x = c;
        if (x < 0 || x == w) continue;
        if (angle_at(C.a[w], C.a[u], C.a[v]) + angle_at(C.a[x], C.a[v], C.a[u]) <= M_PI + 1e-9) continue;
        // The flipped pair (w, u, x) and (w, x, v) must both be positive.
        if (!detail::positive(C.sphere, C.a[w], C.a[u], C.a[x]) || !detail::positive(C.sphere, C.a[w], C.a[x], C.a[v]))
          continue;
        if (edges.of(w, x)[0] >= 0 || edges.of(w, x)[1] >= 0) continue;  // already an edge elsewhere
        C.faces[f] = {w, u, x};
        C.faces[g] = {w, x, v};
        edges = EdgeFaces(C.faces);
        flipped = true;
        break;
      }
    }
    if (!flipped) return;
  }
}

}  // namespace

CommonMesh coarse_domain(bool sphere) {
  CommonMesh C = sphere ? icosphere() : disk_rings();
  C.b = C.a;
  return C;
}

std::vector<int> insert_points(CommonMesh& C, const std::vector<Vec3>& points) {
  std::vector<int> vertices;
  std::vector<char> taken(C.a.size(), 0);
  for (const Vec3& p : points) {
    const bool on_rim = !C.sphere && std::abs(p.norm() - 1.0) < 1e-9;
    // The nearest free vertex of the same kind (rim or not), moved onto p where that is harmless.
    int nearest = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int v = 0; v < C.vertices(); ++v)
      if (!taken[v] && (C.sphere || static_cast<bool>(C.rim[v]) == on_rim) && (C.a[v] - p).norm() < best) {
        best = (C.a[v] - p).norm();
        nearest = v;
      }
    std::vector<int> ring;
    double shortest = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < C.faces.size(); ++f)
      for (int k = 0; k < 3; ++k)
        if (C.faces[f][k] == nearest) {
          ring.push_back(static_cast<int>(f));
          shortest = std::min({shortest, (C.a[C.faces[f][(k + 1) % 3]] - C.a[nearest]).norm(),
                               (C.a[C.faces[f][(k + 2) % 3]] - C.a[nearest]).norm()});
        }
    if (nearest >= 0 && best < 0.4 * shortest) {
      const Vec3 before = C.a[nearest];
      C.a[nearest] = p;
      if (ring_positive(C, ring)) {
        C.b[nearest] = p;
        taken[nearest] = 1;
        vertices.push_back(nearest);
        continue;
      }
      C.a[nearest] = before;
    }
    // Otherwise p becomes a new vertex: in the face that holds it, or on the edge it lies on.
    EdgeFaces edges(C.faces);
    int inserted = -1;
    for (std::size_t f = 0; f < C.faces.size() && inserted < 0; ++f) {
      const Face& face = C.faces[f];
      int zero = -1, negative = 0;
      for (int k = 0; k < 3; ++k) {
        const Vec3 &u = C.a[face[k]], &v = C.a[face[(k + 1) % 3]];
        if (detail::positive(C.sphere, u, v, p)) continue;
        if (detail::positive(C.sphere, v, u, p)) ++negative;
        else zero = k;
      }
      const bool beyond_rim_edge = on_rim && negative == 1;
      if (negative > 0 && !beyond_rim_edge) continue;
      if (C.sphere && p.dot(C.a[face[0]] + C.a[face[1]] + C.a[face[2]]) <= 0) continue;  // the far side
      if (beyond_rim_edge) {
        // A rim point lies outside the rim chord that spans it: split that rim edge at it.
        for (int k = 0; k < 3; ++k) {
          const int u = face[k], v = face[(k + 1) % 3];
          if (!C.rim[u] || !C.rim[v] || detail::positive(C.sphere, C.a[u], C.a[v], p)) continue;
          const auto sides = edges.of(u, v);
          if (sides[0] >= 0 && sides[1] >= 0) continue;
          inserted = split_edge_at(C, edges, u, v, p, p);
        }
      } else if (zero >= 0) {
        inserted = split_edge_at(C, edges, face[zero], face[(zero + 1) % 3], p, p);
      } else {
        inserted = split_face_at(C, edges, static_cast<int>(f), p, p);
      }
    }
    if (inserted < 0) inserted = nearest;  // cannot happen for a point of the domain; keep going
    taken.resize(C.a.size(), 0);
    taken[inserted] = 1;
    vertices.push_back(inserted);
  }
  make_delaunay(C);
  C.b = C.a;
  return vertices;
}

DomainMap::DomainMap(const CommonMesh& C)
    : C_(C), locator_(rows_of(C.a), rows_of(C.faces), C.sphere ? WarpDomain::kSphere : WarpDomain::kDisk) {}

Vec3 DomainMap::operator()(const Vec3& p, int& hint) const {
  const SurfacePoint s = locator_.locate(p, hint < 0 ? 0 : hint);
  hint = s.face;
  const Face& f = C_.faces[s.face];
  Vec3 q = s.bary[0] * C_.b[f[0]] + s.bary[1] * C_.b[f[1]] + s.bary[2] * C_.b[f[2]];
  if (C_.sphere) q.normalize();
  return q;
}

}  // namespace meshmorph::correspond
