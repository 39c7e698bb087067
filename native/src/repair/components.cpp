// The largest piece (most faces, the lower first face on a tie) is kept; the others are counted so
// the report can say what was left out. Pieces are joined through shared vertices, as validation
// counts them.
#include <algorithm>

#include "detail/union_find.h"
#include "work_mesh.h"

namespace meshmorph::repair {

void keep_largest_component(WorkMesh& mesh, bool drop_others, RepairReport& report) {
  detail::UnionFind pieces(mesh.V.size());
  for (const Face& t : mesh.F) {
    pieces.unite(t[0], t[1]);
    pieces.unite(t[0], t[2]);
  }
  std::vector<std::size_t> faces_in(mesh.V.size(), 0);
  for (const Face& t : mesh.F) ++faces_in[pieces.find(t[0])];
  std::size_t best = 0, count = 0;
  for (std::size_t root = 0; root < faces_in.size(); ++root) {
    if (!faces_in[root]) continue;
    ++count;
    if (faces_in[root] > faces_in[best]) best = root;
  }
  // On a tie the piece of the lowest-numbered face wins, whatever the roots' numbers.
  for (const Face& t : mesh.F) {
    const std::size_t root = pieces.find(t[0]);
    if (faces_in[root] == faces_in[best]) {
      best = root;
      break;
    }
  }
  report.components = count;
  if (count <= 1 || !drop_others) return;
  std::vector<char> drop(mesh.F.size(), 0), used_by_kept(mesh.V.size(), 0), used_by_other(mesh.V.size(), 0);
  for (std::size_t f = 0; f < mesh.F.size(); ++f) {
    drop[f] = pieces.find(mesh.F[f][0]) != best;
    for (int v : mesh.F[f]) (drop[f] ? used_by_other : used_by_kept)[v] = 1;
  }
  report.pieces_left_out = count - 1;
  report.faces_left_out = static_cast<std::size_t>(std::count(drop.begin(), drop.end(), 1));
  report.vertices_left_out = static_cast<std::size_t>(std::count(used_by_other.begin(), used_by_other.end(), 1));
  mesh.remove_faces(drop);
}

}  // namespace meshmorph::repair
