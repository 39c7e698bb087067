// Orientation: each piece's faces made to agree with their neighbours (a walk across the edges of two
// faces; the larger of the two groups keeps its orientation), then every closed piece turned outward
// by the sign of its volume.
#include <algorithm>

#include "work_mesh.h"

namespace meshmorph::repair {
namespace {

void flip(Face& t) { std::swap(t[1], t[2]); }

// Whether the two faces of a side walk its edge in opposite directions (as consistent faces do).
bool agree(const std::vector<Face>& F, int side, int other) {
  const Face &s = F[side / 3], &t = F[other / 3];
  return s[side % 3] == t[(other % 3 + 1) % 3];
}

// The pieces of the mesh through edges of two faces: piece[f], and their count. With `flipped`, also
// which faces to flip so that each agrees with the one the walk came from.
int pieces_through_edges(const std::vector<Face>& F, const std::vector<int>& opposite, std::vector<int>& piece,
                         std::vector<char>* flipped) {
  const int n = static_cast<int>(F.size());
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
        const int other = opposite[3 * f + k];
        if (other < 0) continue;
        const int g = other / 3;
        if (piece[g] >= 0) continue;
        piece[g] = count;
        // g must agree with f as f will be: flip g when they disagree now and f stays, or agree and f flips.
        if (flipped) (*flipped)[g] = agree(F, 3 * f + k, other) == static_cast<bool>((*flipped)[f]);
        stack.push_back(g);
      }
    }
    ++count;
  }
  return count;
}

}  // namespace

void orient_consistently(WorkMesh& mesh, RepairReport& report) {
  const std::vector<int> opposite = opposite_sides(mesh);
  std::vector<int> piece;
  std::vector<char> flipped(mesh.F.size(), 0);
  const int pieces = pieces_through_edges(mesh.F, opposite, piece, &flipped);
  std::vector<std::size_t> size(pieces, 0), flips(pieces, 0);
  for (std::size_t f = 0; f < mesh.F.size(); ++f) ++size[piece[f]], flips[piece[f]] += flipped[f];
  std::vector<Face> oriented = mesh.F;
  std::vector<char> turned(mesh.F.size(), 0);
  std::size_t changed = 0;
  for (std::size_t f = 0; f < mesh.F.size(); ++f) {
    const bool invert = 2 * flips[piece[f]] > size[piece[f]];  // the majority keeps its orientation
    if (static_cast<bool>(flipped[f]) != invert) flip(oriented[f]), turned[f] = 1, ++changed;
  }
  auto flipped_now = [&](std::size_t side) { return turned[side / 3]; };
  // A non-orientable piece (a Moebius strip) shows as an edge whose faces still disagree. (Sides are
  // numbered on the faces as they were; a flipped face walks its edges the other way.)
  for (std::size_t side = 0; side < opposite.size(); ++side)
    if (opposite[side] >= 0 &&
        agree(mesh.F, static_cast<int>(side), opposite[side]) != (flipped_now(side) == flipped_now(opposite[side]))) {
      report.orientation_impossible = true;
      return;  // leave the mesh as it was; validation names the edges
    }
  report.inconsistent_faces_flipped += changed;
  mesh.F = std::move(oriented);
}

void orient_outward(WorkMesh& mesh, RepairReport& report) {
  const std::vector<int> opposite = opposite_sides(mesh);
  std::vector<int> piece;
  const int pieces = pieces_through_edges(mesh.F, opposite, piece, nullptr);
  std::vector<char> closed(pieces, 1);
  std::vector<double> volume(pieces, 0.0);
  for (std::size_t f = 0; f < mesh.F.size(); ++f) {
    const Face& t = mesh.F[f];
    for (int k = 0; k < 3; ++k)
      if (opposite[3 * f + k] < 0) closed[piece[f]] = 0;
    // Six times the signed volume of the tetrahedron from the origin; for a closed surface the sum does
    // not depend on the origin.
    volume[piece[f]] += mesh.V[t[0]].dot(mesh.V[t[1]].cross(mesh.V[t[2]]));
  }
  for (std::size_t f = 0; f < mesh.F.size(); ++f)
    if (closed[piece[f]] && volume[piece[f]] < 0) {
      flip(mesh.F[f]);
      report.turned_outward = true;
    }
}

}  // namespace meshmorph::repair
