#include "correspond/common_mesh.h"

#include <algorithm>
#include <cmath>

#include "detail/edge_key.h"
#include "detail/orientation.h"

namespace meshmorph::correspond {

EdgeFaces::EdgeFaces(const std::vector<Face>& faces) {
  std::size_t capacity = 16;
  while (capacity < 3 * faces.size() + 2) capacity *= 2;  // a closed mesh has 3/2 edges a face: at most half full
  slots_.resize(capacity);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) set(faces[f][k], faces[f][(k + 1) % 3], -1, static_cast<int>(f));
}

std::size_t EdgeFaces::home(long long key) const {
  // Fibonacci hashing: the edge keys of neighbouring vertices differ in few bits.
  return static_cast<std::size_t>((static_cast<unsigned long long>(key) * 0x9E3779B97F4A7C15ULL) >> 20) &
         (slots_.size() - 1);
}

std::size_t EdgeFaces::find(long long key) const {
  const std::size_t mask = slots_.size() - 1;
  std::size_t s = home(key);
  while (slots_[s].key != key && slots_[s].key != -1) s = (s + 1) & mask;
  return s;
}

std::array<int, 2> EdgeFaces::of(int u, int v) const {
  const Slot& slot = slots_[find(detail::edge_key(u, v))];
  return slot.key == -1 ? std::array<int, 2>{-1, -1} : slot.faces;
}

void EdgeFaces::grow() {
  std::vector<Slot> old(2 * slots_.size());
  old.swap(slots_);
  for (const Slot& slot : old)
    if (slot.key != -1) slots_[find(slot.key)] = slot;
}

void EdgeFaces::erase_at(std::size_t slot) {
  // Backward shift: the entries after it in its run move up where their probe would reach them.
  const std::size_t mask = slots_.size() - 1;
  std::size_t hole = slot;
  for (std::size_t next = (hole + 1) & mask; slots_[next].key != -1; next = (next + 1) & mask) {
    const std::size_t want = home(slots_[next].key);
    const bool stays = hole <= next ? (hole < want && want <= next) : (hole < want || want <= next);
    if (stays) continue;
    slots_[hole] = slots_[next];
    hole = next;
  }
  slots_[hole] = Slot{};
  --used_;
}

void EdgeFaces::set(int u, int v, int old_face, int new_face) {
  const long long key = detail::edge_key(u, v);
  std::size_t s = find(key);
  if (slots_[s].key == -1) {
    if (2 * (used_ + 1) > slots_.size()) {
      grow();
      s = find(key);
    }
    slots_[s].key = key;
    slots_[s].faces = {-1, -1};
    ++used_;
  }
  auto& pair = slots_[s].faces;
  if (pair[0] == old_face) pair[0] = new_face;
  else if (pair[1] == old_face) pair[1] = new_face;
  if (pair[0] == -1 && pair[1] == -1) erase_at(s);
}

Vec3 domain_midpoint(bool sphere, bool rim_edge, const Vec3& p, const Vec3& q) {
  Vec3 m = 0.5 * (p + q);
  if (sphere || rim_edge) m.normalize();
  return m;
}

int split_edge(CommonMesh& T, EdgeFaces& edges, int u, int v) {
  const std::array<int, 2> sides = edges.of(u, v);
  const bool rim_edge = !T.sphere && (sides[0] < 0 || sides[1] < 0);
  return split_edge_at(T, edges, u, v, domain_midpoint(T.sphere, rim_edge, T.a[u], T.a[v]),
                       domain_midpoint(T.sphere, rim_edge, T.b[u], T.b[v]));
}

bool midpoint_split_keeps_positive(const CommonMesh& T, const EdgeFaces& edges, int u, int v) {
  const std::array<int, 2> sides = edges.of(u, v);
  const bool rim_edge = !T.sphere && (sides[0] < 0 || sides[1] < 0);
  return split_keeps_positive(T, edges, u, v, domain_midpoint(T.sphere, rim_edge, T.a[u], T.a[v]),
                              domain_midpoint(T.sphere, rim_edge, T.b[u], T.b[v]));
}

bool split_keeps_positive(const CommonMesh& T, const EdgeFaces& edges, int u, int v, const Vec3& a, const Vec3& b) {
  const std::array<int, 2> sides = edges.of(u, v);
  for (const auto& [E, m] : {std::make_pair(&T.a, a), std::make_pair(&T.b, b)}) {
    const std::vector<Vec3>& P = *E;
    for (const int f : sides) {
      if (f < 0) continue;
      const Face& face = T.faces[f];
      int k = 0;
      while (face[k] == u || face[k] == v) ++k;  // the corner across the edge
      const int w = face[k], p = face[(k + 1) % 3], q = face[(k + 2) % 3];  // (w, p, q) counter-clockwise
      if (!detail::positive(T.sphere, P[w], P[p], m) || !detail::positive(T.sphere, P[w], m, P[q])) return false;
    }
  }
  return true;
}

bool face_split_keeps_positive(const CommonMesh& T, int f, const Vec3& a, const Vec3& b) {
  const Face& face = T.faces[f];
  for (const auto& [E, m] : {std::make_pair(&T.a, a), std::make_pair(&T.b, b)})
    for (int k = 0; k < 3; ++k)
      if (!detail::positive(T.sphere, (*E)[face[k]], (*E)[face[(k + 1) % 3]], m)) return false;
  return true;
}

int split_face_at(CommonMesh& T, EdgeFaces& edges, int f, const Vec3& a, const Vec3& b) {
  const int m = T.vertices();
  T.a.push_back(a);
  T.b.push_back(b);
  T.rim.push_back(0);
  const Face face = T.faces[f];
  const int g = static_cast<int>(T.faces.size()), h = g + 1;
  T.faces[f] = {face[0], face[1], m};
  T.faces.push_back({face[1], face[2], m});
  T.faces.push_back({face[2], face[0], m});
  edges.set(face[1], face[2], f, g);
  edges.set(face[2], face[0], f, h);
  edges.set(face[0], m, -1, f);
  edges.set(face[1], m, -1, f);
  edges.set(face[1], m, -1, g);
  edges.set(face[2], m, -1, g);
  edges.set(face[2], m, -1, h);
  edges.set(face[0], m, -1, h);
  return m;
}

std::array<int, 3> corners_around_edge(const Face& face, int u, int v) {
  int k = 0;
  while (!((face[k] == u && face[(k + 1) % 3] == v) || (face[k] == v && face[(k + 1) % 3] == u))) ++k;
  return {face[k], face[(k + 1) % 3], face[(k + 2) % 3]};
}

int split_edge_at(CommonMesh& T, EdgeFaces& edges, int u, int v, const Vec3& a_pos, const Vec3& b_pos) {
  const std::array<int, 2> sides = edges.of(u, v);
  const bool rim_edge = !T.sphere && (sides[0] < 0 || sides[1] < 0);
  const int m = T.vertices();
  T.a.push_back(a_pos);
  T.b.push_back(b_pos);
  T.rim.push_back(rim_edge);
  for (const int f : sides) {
    if (f < 0) continue;
    Face& face = T.faces[f];
    const auto [p, q, w] = corners_around_edge(face, u, v);
    const int g = static_cast<int>(T.faces.size());
    face = {p, m, w};
    T.faces.push_back({m, q, w});
    edges.set(p, q, f, -1);
    edges.set(p, m, -1, f);
    edges.set(m, w, -1, f);
    edges.set(m, q, -1, g);
    edges.set(m, w, -1, g);
    edges.set(q, w, f, g);
  }
  return m;
}

bool edge_quad(const CommonMesh& T, const EdgeFaces& edges, int u, int v, EdgeQuad& quad) {
  const std::array<int, 2> sides = edges.of(u, v);
  if (sides[0] < 0 || sides[1] < 0) return false;
  int found = 0;
  for (const int f : sides) {
    const Face& face = T.faces[f];
    for (int k = 0; k < 3; ++k) {
      if (face[k] == u && face[(k + 1) % 3] == v) {
        quad.faces[0] = f;
        quad.w = face[(k + 2) % 3];
        found |= 1;
      } else if (face[k] == v && face[(k + 1) % 3] == u) {
        quad.faces[1] = f;
        quad.z = face[(k + 2) % 3];
        found |= 2;
      }
    }
  }
  return found == 3 && quad.w != quad.z;
}

bool flip_edge(CommonMesh& T, EdgeFaces& edges, int u, int v) {
  EdgeQuad q{};
  if (!edge_quad(T, edges, u, v, q)) return false;
  const std::array<int, 2> existing = edges.of(q.w, q.z);
  if (existing[0] >= 0 || existing[1] >= 0) return false;
  // The quad u, z, v, w (counter-clockwise) cut along (w, z) instead: (u, z, w) and (z, v, w). Positive by
  // the exact test is not enough here: a corner at the rounded midpoint of the opposite edge (a split's
  // new vertex, when a later flip brings that edge back) is positive or not by rounding alone, and
  // such a face has no area on the surfaces.
  for (const std::vector<Vec3>* E : {&T.a, &T.b}) {
    const std::vector<Vec3>& P = *E;
    if (!detail::positive(T.sphere, P[u], P[q.z], P[q.w]) || !detail::positive(T.sphere, P[q.z], P[v], P[q.w]) ||
        detail::flat_up_to_rounding(T.sphere, P[u], P[q.z], P[q.w]) || detail::flat_up_to_rounding(T.sphere, P[q.z], P[v], P[q.w]))
      return false;
  }
  const int f0 = q.faces[0], f1 = q.faces[1];
  T.faces[f0] = {u, q.z, q.w};
  T.faces[f1] = {q.z, v, q.w};
  edges.set(u, v, f0, -1);
  edges.set(u, v, f1, -1);
  edges.set(v, q.w, f0, f1);  // (v, w) was f0's, now f1's
  edges.set(u, q.z, f1, f0);  // (u, z) was f1's, now f0's
  edges.set(q.w, q.z, -1, f0);
  edges.set(q.w, q.z, -1, f1);
  return true;
}

MatrixX3d rows_of(const std::vector<Vec3>& points) {
  MatrixX3d M(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) M.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return M;
}

MatrixX3i rows_of(const std::vector<Face>& faces) {
  MatrixX3i M(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    M.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  return M;
}

bool all_positive(const CommonMesh& T, const std::vector<Vec3>& P) {
  for (const Face& f : T.faces)
    if (!detail::positive(T.sphere, P[f[0]], P[f[1]], P[f[2]])) return false;
  return true;
}

}  // namespace meshmorph::correspond
