#include "meshmorph/validate/validate_mesh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "detail/union_find.h"
#include "meshmorph/error.h"

namespace meshmorph {
namespace {

std::string plural(std::size_t n, const char* one, const char* many) {
  return detail::concat(n, ' ', n == 1 ? one : many);
}

// One side of an undirected edge, as one face walks it.
struct HalfEdge {
  std::uint64_t key;  // min * #V + max
  int face;
  int from;
};

bool is_zero_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e0 = b - a, e1 = c - b, e2 = a - c;
  const double longest2 = std::max({e0.squaredNorm(), e1.squaredNorm(), e2.squaredNorm()});
  // |e0 x e2| is twice the area; relative to the longest edge this is collinearity up to rounding.
  return e0.cross(e2).norm() <= 1e-12 * longest2;
}

std::size_t count_duplicate_positions(const VerticesRef& V) {
  std::vector<int> order;
  order.reserve(V.rows());
  for (int i = 0; i < V.rows(); ++i)
    if (V.row(i).allFinite()) order.push_back(i);
  auto less = [&](int a, int b) {
    return std::lexicographical_compare(V.row(a).data(), V.row(a).data() + 3, V.row(b).data(), V.row(b).data() + 3);
  };
  std::sort(order.begin(), order.end(), less);
  std::size_t duplicates = 0;
  for (std::size_t k = 1; k < order.size(); ++k)
    if (V.row(order[k]) == V.row(order[k - 1])) ++duplicates;
  return duplicates;
}

void add_reasons(MeshReport& r) {
  // Coincident but unconnected vertices only make the surface touch itself, as real scans and models
  // often do (cow.off has one); connectivity decides the topology, so this is a warning.
  if (r.duplicate_vertices > 0)
    r.warnings.push_back(plural(r.duplicate_vertices, "vertex sits", "vertices sit") +
                         " exactly on another vertex; the surface touches itself there");
  auto& why = r.reasons;
  if (r.vertices == 0) why.push_back("the mesh has no vertices");
  if (r.faces == 0) why.push_back("the mesh has no faces");
  if (r.non_finite_coordinates > 0)
    why.push_back(plural(r.non_finite_coordinates, "vertex has", "vertices have") +
                  " a coordinate that is not finite (NaN or infinity)");
  if (r.invalid_indices > 0)
    why.push_back(plural(r.invalid_indices, "face refers", "faces refer") + " to vertices that do not exist");
  if (r.degenerate_faces > 0)
    why.push_back(plural(r.degenerate_faces, "face is", "faces are") +
                  " degenerate (a repeated corner or zero area)");
  if (r.isolated_vertices > 0)
    why.push_back(plural(r.isolated_vertices, "vertex is", "vertices are") + " isolated (used by no face)");
  if (r.non_manifold_edges > 0)
    why.push_back(plural(r.non_manifold_edges, "edge is", "edges are") +
                  " shared by more than two faces (non-manifold edges)");
  if (r.non_manifold_vertices > 0)
    why.push_back(plural(r.non_manifold_vertices, "vertex joins", "vertices join") +
                  " faces that do not form one fan (non-manifold vertices)");
  if (r.inconsistent_edges > 0)
    why.push_back(plural(r.inconsistent_edges, "edge joins", "edges join") +
                  " faces of opposite orientation (some faces are flipped)");
  if (r.components > 1)
    why.push_back(detail::concat("the mesh has ", r.components,
                                 " separate pieces (connected components); meshmorph needs one"));
  if (r.genus && *r.genus > 0)
    why.push_back(detail::concat("the surface has genus ", *r.genus, " (", plural(*r.genus, "handle", "handles"),
                                 ", like a torus); meshmorph needs genus 0"));
  if (r.boundary_loops > 1)
    why.push_back(detail::concat("the surface has ", r.boundary_loops,
                                 " boundary loops (holes); a disk-like mesh has exactly one, a closed mesh none"));
}

}  // namespace

const char* to_string(Topology topology) {
  switch (topology) {
    case Topology::kSphere:
      return "sphere";
    case Topology::kDisk:
      return "disk";
    case Topology::kUnsupported:
      break;
  }
  return "unsupported";
}

MeshReport validate_mesh(const VerticesRef& V, const FacesRef& F) {
  MeshReport r;
  const std::size_t n = static_cast<std::size_t>(V.rows());
  r.vertices = n;
  r.faces = static_cast<std::size_t>(F.rows());

  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (!V.row(i).allFinite()) ++r.non_finite_coordinates;
  r.duplicate_vertices = count_duplicate_positions(V);

  // Faces that index real vertices take part in connectivity; those with distinct corners form edges.
  std::vector<char> used(n, 0);
  std::vector<int> proper_faces;
  proper_faces.reserve(F.rows());
  for (int f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    auto in_range = [n](int i) { return i >= 0 && static_cast<std::size_t>(i) < n; };
    if (!in_range(a) || !in_range(b) || !in_range(c)) {
      ++r.invalid_indices;
      continue;
    }
    used[a] = used[b] = used[c] = 1;
    if (a == b || b == c || c == a) {
      ++r.degenerate_faces;
      continue;
    }
    proper_faces.push_back(f);
    if (V.row(a).allFinite() && V.row(b).allFinite() && V.row(c).allFinite() &&
        is_zero_area(V.row(a).transpose(), V.row(b).transpose(), V.row(c).transpose()))
      ++r.degenerate_faces;
  }
  const std::size_t used_vertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
  r.isolated_vertices = n - used_vertices;

  // Components through shared vertices.
  detail::UnionFind pieces(n);
  for (int f = 0; f < F.rows(); ++f) {  // faces with a repeated corner still connect what they touch
    const bool in_range = (F.row(f).array() >= 0).all() && (F.row(f).array() < static_cast<int>(n)).all();
    if (in_range) {
      pieces.unite(F(f, 0), F(f, 1));
      pieces.unite(F(f, 0), F(f, 2));
    }
  }
  std::vector<char> is_root(n, 0);
  for (std::size_t v = 0; v < n; ++v)
    if (used[v]) is_root[pieces.find(v)] = 1;
  r.components = static_cast<std::size_t>(std::count(is_root.begin(), is_root.end(), 1));

  // Edges: sort the three sides of every proper face by their undirected key.
  std::vector<HalfEdge> sides;
  sides.reserve(3 * proper_faces.size());
  for (const int f : proper_faces) {
    for (int k = 0; k < 3; ++k) {
      const int from = F(f, k), to = F(f, (k + 1) % 3);
      const auto lo = static_cast<std::uint64_t>(std::min(from, to)), hi = static_cast<std::uint64_t>(std::max(from, to));
      sides.push_back({lo * n + hi, f, from});
    }
  }
  std::sort(sides.begin(), sides.end(), [](const HalfEdge& a, const HalfEdge& b) { return a.key < b.key; });

  // Corners (face, vertex) join across manifold edges; the corners of one vertex then fall into one
  // set per fan.
  auto corner_of = [&](int f, int v) {
    const int k = F(f, 0) == v ? 0 : (F(f, 1) == v ? 1 : 2);
    return static_cast<std::size_t>(3 * f + k);
  };
  detail::UnionFind fans(3 * static_cast<std::size_t>(F.rows()));
  detail::UnionFind loops(n);
  std::vector<char> on_boundary(n, 0);
  for (std::size_t begin = 0; begin < sides.size();) {
    std::size_t end = begin + 1;
    while (end < sides.size() && sides[end].key == sides[begin].key) ++end;
    ++r.edges;
    const std::size_t count = end - begin;
    const int a = static_cast<int>(sides[begin].key / n), b = static_cast<int>(sides[begin].key % n);
    if (count == 1) {
      loops.unite(a, b);
      on_boundary[a] = on_boundary[b] = 1;
    } else if (count == 2) {
      const HalfEdge& s = sides[begin];
      const HalfEdge& t = sides[begin + 1];
      if (s.from == t.from) ++r.inconsistent_edges;
      fans.unite(corner_of(s.face, a), corner_of(t.face, a));
      fans.unite(corner_of(s.face, b), corner_of(t.face, b));
    } else {
      ++r.non_manifold_edges;
    }
    begin = end;
  }

  std::vector<std::pair<int, std::size_t>> vertex_fan;
  vertex_fan.reserve(3 * proper_faces.size());
  for (const int f : proper_faces)
    for (int k = 0; k < 3; ++k) vertex_fan.emplace_back(F(f, k), fans.find(3 * static_cast<std::size_t>(f) + k));
  std::sort(vertex_fan.begin(), vertex_fan.end());
  vertex_fan.erase(std::unique(vertex_fan.begin(), vertex_fan.end()), vertex_fan.end());
  for (std::size_t k = 1; k < vertex_fan.size(); ++k)
    if (vertex_fan[k].first == vertex_fan[k - 1].first && (k < 2 || vertex_fan[k - 2].first != vertex_fan[k].first))
      ++r.non_manifold_vertices;  // counted once, at its second fan

  std::fill(is_root.begin(), is_root.end(), 0);
  for (std::size_t v = 0; v < n; ++v)
    if (on_boundary[v]) is_root[loops.find(v)] = 1;
  r.boundary_loops = static_cast<std::size_t>(std::count(is_root.begin(), is_root.end(), 1));

  r.euler_characteristic =
      static_cast<long>(used_vertices) - static_cast<long>(r.edges) + static_cast<long>(proper_faces.size());
  r.manifold = r.non_manifold_edges == 0 && r.non_manifold_vertices == 0 && r.faces > 0;
  r.consistently_oriented = r.inconsistent_edges == 0 && r.non_manifold_edges == 0 && r.faces > 0;
  if (r.manifold && r.invalid_indices == 0 && proper_faces.size() == r.faces) {
    const long twice_genus = 2 * static_cast<long>(r.components) - r.euler_characteristic -
                             static_cast<long>(r.boundary_loops);
    r.genus = static_cast<int>(twice_genus / 2);
  }

  add_reasons(r);
  if (r.reasons.empty()) r.topology = r.boundary_loops == 0 ? Topology::kSphere : Topology::kDisk;
  return r;
}

void require_supported(const MeshReport& report, const std::string& what) {
  if (report.topology != Topology::kUnsupported) return;
  std::string message = what.empty() ? "" : what + ": ";
  message += "unsupported mesh: ";
  for (std::size_t k = 0; k < report.reasons.size(); ++k) message += (k ? "; " : "") + report.reasons[k];
  throw InvalidMeshError(message);
}

}  // namespace meshmorph
