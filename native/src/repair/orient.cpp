// Orientation: each piece's faces made to agree with their neighbours (a breadth-first walk across the
// edges of two faces; the larger of the two groups keeps its orientation), then every closed piece
// turned outward by the sign of its volume.
#include <algorithm>
#include <map>

#include "detail/edge_key.h"
#include "work_mesh.h"

namespace meshmorph::repair {
namespace {

bool walks(const Face& t, int a, int b) {
  for (int k = 0; k < 3; ++k)
    if (t[k] == a && t[(k + 1) % 3] == b) return true;
  return false;
}

void flip(Face& t) { std::swap(t[1], t[2]); }

std::map<long long, std::vector<int>> faces_by_edge(const WorkMesh& mesh) {
  std::map<long long, std::vector<int>> out;
  for (int f = 0; f < static_cast<int>(mesh.F.size()); ++f)
    for (int k = 0; k < 3; ++k) out[detail::edge_key(mesh.F[f][k], mesh.F[f][(k + 1) % 3])].push_back(f);
  return out;
}

// The pieces of the mesh through edges of two faces: piece[f], and their count.
int pieces_through_edges(const WorkMesh& mesh, const std::map<long long, std::vector<int>>& by_edge,
                         std::vector<int>& piece, std::vector<char>* flipped) {
  const int n = static_cast<int>(mesh.F.size());
  piece.assign(n, -1);
  int count = 0;
  std::vector<int> stack;
  for (int seed = 0; seed < n; ++seed) {
    if (piece[seed] >= 0) continue;
    piece[seed] = count;
    stack.push_back(seed);
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int a = mesh.F[f][k], b = mesh.F[f][(k + 1) % 3];
        const auto& list = by_edge.at(detail::edge_key(a, b));
        if (list.size() != 2) continue;
        const int g = list[0] == f ? list[1] : list[0];
        if (piece[g] >= 0) continue;
        piece[g] = count;
        // f (as it will be) walks a -> b; g agrees when it walks b -> a.
        if (flipped) (*flipped)[g] = walks(mesh.F[g], a, b) != static_cast<bool>((*flipped)[f]);
        stack.push_back(g);
      }
    }
    ++count;
  }
  return count;
}

}  // namespace

void orient_consistently(WorkMesh& mesh, RepairReport& report) {
  const auto by_edge = faces_by_edge(mesh);
  std::vector<int> piece;
  std::vector<char> flipped(mesh.F.size(), 0);
  const int pieces = pieces_through_edges(mesh, by_edge, piece, &flipped);
  std::vector<std::size_t> size(pieces, 0), flips(pieces, 0);
  for (std::size_t f = 0; f < mesh.F.size(); ++f) ++size[piece[f]], flips[piece[f]] += flipped[f];
  std::vector<Face> oriented = mesh.F;
  for (std::size_t f = 0; f < mesh.F.size(); ++f) {
    const bool invert = 2 * flips[piece[f]] > size[piece[f]];  // the majority keeps its orientation
    if (static_cast<bool>(flipped[f]) != invert) flip(oriented[f]);
  }
  // A non-orientable piece (a Moebius strip) shows as an edge both faces still walk the same way.
  for (const auto& [key, list] : by_edge) {
    if (list.size() != 2) continue;
    const Face &s = oriented[list[0]], &t = oriented[list[1]];
    for (int k = 0; k < 3; ++k)
      if (walks(t, s[k], s[(k + 1) % 3]) && detail::edge_key(s[k], s[(k + 1) % 3]) == key) {
        report.orientation_impossible = true;
        return;  // leave the mesh as it was; validation names the edges
      }
  }
  std::size_t changed = 0;
  for (std::size_t f = 0; f < mesh.F.size(); ++f) changed += oriented[f] != mesh.F[f];
  report.inconsistent_faces_flipped += changed;
  mesh.F = std::move(oriented);
}

void orient_outward(WorkMesh& mesh, RepairReport& report) {
  const auto by_edge = faces_by_edge(mesh);
  std::vector<int> piece;
  const int pieces = pieces_through_edges(mesh, by_edge, piece, nullptr);
  std::vector<char> closed(pieces, 1);
  std::vector<double> volume(pieces, 0.0);
  for (std::size_t f = 0; f < mesh.F.size(); ++f) {
    const Face& t = mesh.F[f];
    for (int k = 0; k < 3; ++k)
      if (by_edge.at(detail::edge_key(t[k], t[(k + 1) % 3])).size() != 2) closed[piece[f]] = 0;
    // Six times the signed volume of the tetrahedron from the origin; the sum does not depend on the
    // origin for a closed surface, and a point near the mesh keeps the rounding small.
    volume[piece[f]] += mesh.V[t[0]].dot(mesh.V[t[1]].cross(mesh.V[t[2]]));
  }
  for (std::size_t f = 0; f < mesh.F.size(); ++f)
    if (closed[piece[f]] && volume[piece[f]] < 0) {
      flip(mesh.F[f]);
      report.turned_outward = true;
    }
}

}  // namespace meshmorph::repair
