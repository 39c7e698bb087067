#include "parameterize/vertex_insertion.h"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "detail/cancel_check.h"
#include "detail/triangle_angles.h"
#include "meshmorph/error.h"
#include "parameterize/spherical_triangle.h"

namespace meshmorph::detail {
namespace {

using Vec3 = Eigen::Vector3d;

Vec3 position(const OmMesh& mesh, int v) {
  const auto& p = mesh.point(OpenMesh::VertexHandle(v));
  return Vec3(p[0], p[1], p[2]);
}

using Ring = std::vector<std::array<int, 2>>;

// The faces around vertex v0 as (a, b), so that each face reads (v0, a, b) counter-clockwise: the
// outgoing halfedges' tips and the tips of the halfedges after them. Into `out`, whose memory is
// reused (this runs a dozen times per vertex split).
void ring_faces(const OmMesh& mesh, int v0, Ring& out) {
  out.clear();
  for (const auto h : mesh.voh_range(OpenMesh::VertexHandle(v0))) {
    if (mesh.is_boundary(h)) continue;
    const auto next = mesh.next_halfedge_handle(h);
    out.push_back({mesh.to_vertex_handle(h).idx(), mesh.to_vertex_handle(next).idx()});
  }
}

// Larger is better: the smallest sin(smallest angle) over the faces at c when every face is
// positively oriented; -infinity when one is not.
double quality(const Vec3& c, const std::vector<std::array<int, 2>>& ring, const std::vector<Vec3>& ring_points) {
  for (std::size_t k = 0; k < ring.size(); ++k)
    if (classify_spherical_triangle(c, ring_points[2 * k], ring_points[2 * k + 1]) != TriangleSign::kPositive)
      return -std::numeric_limits<double>::infinity();
  double worst = 1.0;
  for (std::size_t k = 0; k < ring.size(); ++k)
    worst = std::min(worst, detail::sin_smallest_angle(c, ring_points[2 * k], ring_points[2 * k + 1]));
  return worst;
}

// quality(c, ...) when it is above `bound`, else some value <= bound: the candidate search only asks
// whether a candidate beats the best so far, so a face whose angle is already too small ends the test
// before the orientation of the rest is checked (the same answers as quality, a fraction of the work).
double quality_above(const Vec3& c, const std::vector<std::array<int, 2>>& ring, const std::vector<Vec3>& ring_points,
                     double bound) {
  double worst = 1.0;
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const double s = detail::sin_smallest_angle(c, ring_points[2 * k], ring_points[2 * k + 1]);
    if (s <= bound) return s;
    worst = std::min(worst, s);
  }
  for (std::size_t k = 0; k < ring.size(); ++k)
    if (classify_spherical_triangle(c, ring_points[2 * k], ring_points[2 * k + 1]) != TriangleSign::kPositive)
      return -std::numeric_limits<double>::infinity();
  return worst;
}

// Inside the wedge of faces that moved from `kept` to the new vertex, along its angular bisector,
// ever closer to `kept`: for a small enough step every face at the new vertex is positive.
bool place_on_bisector(const Vec3& kept, int kept_index, const std::vector<std::array<int, 2>>& ring,
                       const std::vector<Vec3>& ring_points, Vec3& out) {
  std::map<int, int> successor;
  std::map<int, Vec3> where;
  for (std::size_t k = 0; k < ring.size(); ++k) {
    if (ring[k][0] == kept_index || ring[k][1] == kept_index) continue;
    successor[ring[k][0]] = ring[k][1];
    where[ring[k][0]] = ring_points[2 * k];
    where[ring[k][1]] = ring_points[2 * k + 1];
  }
  if (successor.empty()) return false;
  std::map<int, int> predecessor;
  for (const auto& [a, b] : successor) predecessor[b] = a;
  int start = successor.begin()->first;
  for (const auto& [a, b] : successor)
    if (!predecessor.count(a)) start = a;

  const Vec3 normal = kept.normalized();
  auto tangent = [&](const Vec3& p) { return (p - p.dot(normal) * normal).normalized(); };
  const Vec3 first = tangent(where[start]);
  double wedge = 0, reach = std::numeric_limits<double>::max();
  for (int a = start; successor.count(a); a = successor[a]) {
    const Vec3 u = tangent(where[a]), w = tangent(where[successor[a]]);
    wedge += std::atan2(u.cross(w).dot(normal), u.dot(w));
    reach = std::min(reach, (where[a] - kept).norm());
  }
  // Rodrigues' rotation of the first direction by half the wedge about the normal.
  const double half = 0.5 * wedge;
  const Vec3 direction = first * std::cos(half) + normal.cross(first) * std::sin(half);
  for (double t = 0.25; t > 1e-15; t *= 0.5) {
    const Vec3 c = (kept + t * reach * direction).normalized();
    if (quality(c, ring, ring_points) > -std::numeric_limits<double>::infinity()) {
      out = c;
      return true;
    }
  }
  return false;
}

// Moves a vertex toward the normalized mean of its neighbours, as far as its faces stay positive and
// its smallest angle does not get worse. Repeated around each split, this keeps re-inserted vertices
// from crowding the kept vertex, which would leave later splits no room.
void relax_vertex(OmMesh& mesh, int u, Ring& ring, std::vector<Vec3>& scratch) {
  ring_faces(mesh, u, ring);
  scratch.clear();
  Vec3 mean = Vec3::Zero();
  for (const auto& [a, b] : ring) {
    scratch.push_back(position(mesh, a));
    scratch.push_back(position(mesh, b));
    mean += scratch[scratch.size() - 2];
  }
  const Vec3 here = position(mesh, u);
  const Vec3 target = mean.normalized();
  const double current = quality(here, ring, scratch);
  for (const double step : {1.0, 0.5, 0.25}) {
    const Vec3 moved = (here + step * (target - here)).normalized();
    const double q = quality(moved, ring, scratch);
    if (q > -std::numeric_limits<double>::infinity() && q >= current) {  // valid, and no worse
      mesh.set_point(OpenMesh::VertexHandle(u), OmMesh::Point(moved.x(), moved.y(), moved.z()));
      return;
    }
  }
}

// The vertices within `rings` edges of u, u first.
std::vector<int> neighbourhood(const OmMesh& mesh, int u, int rings) {
  std::vector<int> near{u};
  std::vector<char> seen(mesh.n_vertices(), 0);
  seen[static_cast<std::size_t>(u)] = 1;
  std::size_t begin = 0;
  for (int r = 0; r < rings; ++r) {
    const std::size_t end = near.size();
    for (std::size_t i = begin; i < end; ++i)
      for (const auto w : mesh.vv_range(OpenMesh::VertexHandle(near[i])))
        if (!seen[static_cast<std::size_t>(w.idx())]) {
          seen[static_cast<std::size_t>(w.idx())] = 1;
          near.push_back(w.idx());
        }
    begin = end;
  }
  return near;
}

}  // namespace

InsertionStats insert_vertices_on_sphere(OmMesh& mesh, const std::vector<EdgeCollapse>& collapses, std::size_t count,
                                         const std::function<bool()>& keep_going) {
  const CancelCheck cancel(keep_going, "vertex insertion");
  InsertionStats stats;
  count = std::min(count, collapses.size());
  constexpr int kLevels = 8;  // three rounds of 1-to-4 subdivision: 8 steps along each edge
  constexpr int kBisectorRings = 6, kBisectorPasses = 10;  // relaxed after a placement on the bisector
  std::vector<Vec3> ring_points;
  Ring ring, scratch_ring;
  for (std::size_t step = 0; step < count; ++step) {
    if ((step & 63) == 0) cancel();
    const EdgeCollapse& c = collapses[collapses.size() - 1 - step];
    auto handle = [](int v) { return v >= 0 ? OpenMesh::VertexHandle(v) : OpenMesh::VertexHandle(); };
    mesh.vertex_split(handle(c.removed), handle(c.kept), handle(c.left), handle(c.right));

    ring_faces(mesh, c.removed, ring);
    ring_points.clear();
    for (const auto& [a, b] : ring) {
      ring_points.push_back(position(mesh, a));
      ring_points.push_back(position(mesh, b));
    }
    const Vec3 kept = position(mesh, c.kept);

    // The thesis's candidates: subdivision points of the faces that moved from `kept` to the new
    // vertex; the valid one with the largest smallest angle wins.
    constexpr double kInvalid = -std::numeric_limits<double>::infinity();
    double best_quality = kInvalid;
    Vec3 best = kept;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      if (ring[k][0] == c.kept || ring[k][1] == c.kept) continue;
      const Vec3& a = ring_points[2 * k];
      const Vec3& b = ring_points[2 * k + 1];
      for (int i = 0; i <= kLevels; ++i)
        for (int j = 0; i + j <= kLevels; ++j) {
          const int l = kLevels - i - j;
          if (i == kLevels || j == kLevels || l == kLevels) continue;  // the corners themselves
          const Vec3 candidate = (i * kept + j * a + l * b).normalized();
          const double q = quality_above(candidate, ring, ring_points, best_quality);
          if (q > best_quality) {
            best_quality = q;
            best = candidate;
          }
        }
    }
    if (best_quality > kInvalid) {
      ++stats.by_candidates;
    } else {
      MESHMORPH_REQUIRE(place_on_bisector(kept, c.kept, ring, ring_points, best), Error,
                        "no fold-free position for vertex ", c.removed, " next to vertex ", c.kept,
                        " on the sphere (vertex split ", step + 1, " of ", count, ")");
      ++stats.by_bisector;
    }
    mesh.set_point(OpenMesh::VertexHandle(c.removed), OmMesh::Point(best.x(), best.y(), best.z()));
    for (int pass = 0; pass < 2; ++pass)
      for (const int u : {c.removed, c.kept, c.left, c.right})
        if (u >= 0) relax_vertex(mesh, u, scratch_ring, ring_points);
    // A vertex placed on the bisector sits in a wedge too cramped for any candidate, and every later
    // split around it inherits the cramp. On the bench's 150,000-vertex armadillo 13 such placements (before
    // this) left a spot of needles (919 faces under 1 degree, the smallest 0.0005; the median is 26) where the
    // common triangulation piled up over itself: 834,242 self-intersecting pairs at t = 1. Relaxing
    // the wider neighbourhood right away makes room before those splits come: 290 faces under 1
    // degree, none under 0.4, and 17 pairs. (A relaxation of the needles at the end cannot: there
    // every move makes some angle worse; nor one toward the 3D angles here: 6,843 pairs.)
    if (best_quality == kInvalid) {
      const std::vector<int> near = neighbourhood(mesh, c.removed, kBisectorRings);
      for (int pass = 0; pass < kBisectorPasses; ++pass)
        for (const int u : near) relax_vertex(mesh, u, scratch_ring, ring_points);
    }
  }
  return stats;
}

void relax_on_sphere(OmMesh& mesh, const VerticesRef& V, int sweeps, const std::function<bool()>& keep_going) {
  const CancelCheck cancel(keep_going, "relaxation");
  std::vector<Vec3> ring_points;
  Ring ring;
  auto p = [&](int i) -> Vec3 { return V.row(i).transpose(); };
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    for (const auto vh : mesh.vertices()) {
      if ((vh.idx() & 255) == 0) cancel();
      if (mesh.is_isolated(vh)) continue;
      const int u = vh.idx();
      ring_faces(mesh, u, ring);
      ring_points.clear();
      Vec3 target = Vec3::Zero();
      for (const auto& [a, b] : ring) {
        ring_points.push_back(position(mesh, a));
        ring_points.push_back(position(mesh, b));
        const Vec3 ea = p(a) - p(u), eb = p(b) - p(u);
        const double half_tan = std::tan(0.5 * std::atan2(ea.cross(eb).norm(), ea.dot(eb)));
        target += half_tan / ea.norm() * ring_points[ring_points.size() - 2] +
                  half_tan / eb.norm() * ring_points.back();
      }
      target.normalize();
      const Vec3 here = position(mesh, u);
      const double floor = std::min(quality(here, ring, ring_points), 0.05);
      for (const double step : {1.0, 0.5, 0.25}) {
        const Vec3 moved = (here + step * (target - here)).normalized();
        if (quality(moved, ring, ring_points) >= floor) {
          mesh.set_point(vh, OmMesh::Point(moved.x(), moved.y(), moved.z()));
          break;
        }
      }
    }
  }
}

}  // namespace meshmorph::detail
