#include "meshmorph/metamesh/pseudo_metamesh.h"

#include <algorithm>

#include "detail/closest_point.h"
#include "detail/parallel_for.h"
#include "meshmorph/metamesh/surface_distance.h"
#include "metamesh/refinement.h"
#include "metamesh/rim_polygon.h"
#include "metamesh/source_lookup.h"

namespace meshmorph {
namespace {

using Vec3 = Eigen::Vector3d;
using detail::MetameshRefinement;
using detail::RimPolygon;
using detail::SourceLookup;

MatrixX3d to_matrix(const std::vector<Vec3>& points) {
  MatrixX3d out(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return out;
}

// Where the two-sided Hausdorff distance samples the source: its vertices, then its face centroids,
// each on the domain (Q) and in 3D (P). The faces of the metamesh hold them while it is refined.
struct SourceSamples {
  MatrixX3d Q, P;
  Eigen::Index vertices = 0;  // rows below this are the source's vertices
};

SourceSamples source_samples(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Ss, WarpDomain domain,
                             const SourceLookup& lookup, bool with_centroids) {
  SourceSamples s;
  s.vertices = Vs.rows();
  const Eigen::Index n = Vs.rows() + (with_centroids ? Fs.rows() : 0);
  s.Q.resize(n, 3);
  s.P.resize(n, 3);
  s.P.topRows(Vs.rows()) = Vs;
  for (Eigen::Index v = 0; v < Vs.rows(); ++v) s.Q.row(v) = lookup.to_target_domain(Ss.row(v).transpose()).transpose();
  for (Eigen::Index f = 0; f < n - Vs.rows(); ++f) {
    Vec3 q = (Ss.row(Fs(f, 0)) + Ss.row(Fs(f, 1)) + Ss.row(Fs(f, 2))).transpose() / 3.0;
    if (domain == WarpDomain::kSphere) q.normalize();
    s.Q.row(Vs.rows() + f) = lookup.to_target_domain(q).transpose();
    s.P.row(Vs.rows() + f) = (Vs.row(Fs(f, 0)) + Vs.row(Fs(f, 1)) + Vs.row(Fs(f, 2))) / 3.0;
  }
  return s;
}

// On the disk, every rim vertex of the source becomes a rim vertex of the metamesh, so that at t = 0
// its rim runs through the source's rim corners (and at t = 1 along the target's rim edges).
void insert_source_rim(MetameshRefinement& mesh, const VerticesRef& St, const FacesRef& Ft, const VerticesRef& Ss,
                       const FacesRef& Fs, const SourceLookup& lookup) {
  const RimPolygon target_rim(St, Ft), source_rim(Ss, Fs);
  if (target_rim.empty()) return;
  std::vector<MetameshRefinement::RimPoint> points;
  for (const int v : source_rim.vertices()) {
    const Vec3 q = lookup.to_target_domain(Ss.row(v).transpose());
    const RimPolygon::Crossing c = target_rim.crossing(detail::angle_on_disk(q));
    points.push_back({c.from, c.to, c.s, q});
  }
  mesh.insert_on_rim(points);
}

// The thesis's rule (§VI.3): 1-to-4 splits until no face holds two source vertices, or the depth limit.
void split_until_one_vertex_each(MetameshRefinement& mesh, Eigen::Index source_vertices, int max_depth,
                                 PseudoMetamesh& out) {
  for (std::size_t f = 0; f < mesh.faces().size(); ++f) {
    if ((f & 1023) == 0) mesh.poll_cancel();
    const auto& face = mesh.faces()[f];
    if (!face.alive) continue;
    const auto held = std::count_if(face.points.begin(), face.points.end(), [&](int p) { return p < source_vertices; });
    if (held < 2) continue;
    if (face.depth() >= max_depth) {
      ++out.crowded_faces;
      continue;
    }
    out.max_depth = std::max(out.max_depth, face.depth() + 1);
    mesh.red_split(f);  // the children are appended and visited by this same loop
  }
}

// On the disk, a face with its three corners on the rim would lie flat along the source's rim at
// t = 0 (rim vertices go to the source's rim by angle, and three can land on one rim edge): its
// inner edge is bisected, so that each child has a corner inside.
void split_rim_ears(MetameshRefinement& mesh, PseudoMetamesh& out) {
  const std::size_t faces = mesh.faces().size();  // the children have an inner corner
  for (std::size_t f = 0; f < faces; ++f) {
    const auto& face = mesh.faces()[f];
    const auto& v = face.v;
    if (!face.alive || !mesh.on_boundary(v[0]) || !mesh.on_boundary(v[1]) || !mesh.on_boundary(v[2])) continue;
    int inner = -1;
    double longest = -1;
    for (int k = 0; k < 3; ++k) {
      const double length = (mesh.param()[v[(k + 1) % 3]] - mesh.param()[v[k]]).squaredNorm();
      if (!mesh.is_boundary_edge(v[k], v[(k + 1) % 3]) && length > longest) longest = length, inner = k;
    }
    if (inner < 0) continue;  // a disk made of one triangle
    out.max_depth = std::max(out.max_depth, (face.halvings + 2) / 2);
    mesh.bisect(f, inner);
  }
}

// Error-driven refinement, added to the thesis's construction, which leaves faces that cut across the
// source's detail: a source vertex inside a face is not a metamesh vertex, so at t = 0 the face
// passes under a peak or over a valley. A face is taken at t = 0 as the flat triangle through its
// corners' source positions and checked where the two-sided Hausdorff distance samples it:
// - a source sample it holds (vertex or face centroid) farther than the tolerance becomes a metamesh
//   vertex (1-to-3), unless it lies near an edge, where a 1-to-3 split would leave a sliver: then the
//   face is bisected and the sample checked again in its child;
// - a face whose centroid is farther than the tolerance from the source surface is bisected.
// Faces from index `first` on are checked, children included, down to the depth limit (a bisection
// counts half a 1-to-4 split).
class ErrorRefinement {
 public:
  ErrorRefinement(const VerticesRef& Vs, const FacesRef& Fs, const SourceSamples& samples,
                  const SourceLookup& on_source, double tolerance, int max_depth)
      : Vs_(Vs), Fs_(Fs), samples_(samples), on_source_(on_source), distance_to_source_(Vs, Fs), tolerance_(tolerance),
        max_depth_(max_depth) {}

  // Checks the faces from index `first` on, and their children, in rounds: the faces of a round are
  // checked in parallel (a check reads the mesh and changes nothing), then split one by one; their
  // children make the next round. A face's verdict depends on that face alone, so the rounds give the
  // splits that one pass in order would.
  void check_faces_from(std::size_t first, MetameshRefinement& mesh, PseudoMetamesh& out) {
    while (first < mesh.faces().size()) {
      const std::size_t end = mesh.faces().size();
      locate_new_vertices(mesh);
      std::vector<Verdict> verdicts(end - first);
      detail::parallel_for(verdicts.size(), [&](std::size_t i) {
        if ((i & 255) == 0) mesh.poll_cancel();
        verdicts[i] = check(first + i, mesh);
      });
      for (std::size_t i = 0; i < verdicts.size(); ++i) apply(first + i, verdicts[i], mesh, out);
      first = end;
    }
  }

  // Where each metamesh vertex lies on the source (VI.1), for those made since the last call.
  void locate_new_vertices(const MetameshRefinement& mesh) {
    const std::size_t known = on_source_point_.size(), n = mesh.param().size();
    on_source_point_.resize(n);
    position_.resize(n);
    // Vertices made one after the other are mostly close: each block walks from the one before.
    detail::parallel_blocks(n - known, [&](std::size_t begin, std::size_t end) {
      for (std::size_t v = known + begin; v < known + end; ++v) {
        if ((v & 255) == 0) mesh.poll_cancel();
        const int hint = v > known + begin ? on_source_point_[v - 1].face : -1;
        on_source_point_[v] = on_source_.locate(mesh.param()[v], mesh.on_boundary(static_cast<int>(v)), hint);
        position_[v] = on_source_.position(on_source_point_[v]);
      }
    });
  }
  std::vector<SurfacePoint> take_source_points() { return std::move(on_source_point_); }

 private:
  struct Verdict {
    enum Kind { kKeep, kInsert, kBisect, kCoarse } kind = kKeep;
    int sample = -1;  // for kInsert
  };

  Verdict check(std::size_t f, const MetameshRefinement& mesh) const {
    constexpr double kSliverBarycentric = 0.1, kFlatBarycentric = 1e-3;
    const auto& face = mesh.faces()[f];
    if (!face.alive) return {};
    const Vec3& a = position_[face.v[0]];
    const Vec3& b = position_[face.v[1]];
    const Vec3& c = position_[face.v[2]];
    const bool can_split = face.halvings < 2 * max_depth_;

    int far = -1;
    double farthest = tolerance_;
    for (const int p : face.points) {
      const Vec3 q = samples_.P.row(p).transpose();
      const double d = (detail::closest_on_triangle(q, a, b, c) - q).norm();
      // A source sample outside the target's rim polygon (the disk's two rims are different
      // polygons inscribed in the circle) is in no face; no split can reach it.
      if (d > farthest && (mesh.domain() == WarpDomain::kSphere || mesh.barycentric_of(f, p).minCoeff() >= 0))
        farthest = d, far = p;
    }
    if (far >= 0) {
      // At the depth limit a sample is still inserted, unless it would make a flat face.
      const double w = mesh.barycentric_of(f, far).minCoeff();
      if (w >= kSliverBarycentric || (!can_split && w >= kFlatBarycentric)) return {Verdict::kInsert, far};
      return {can_split ? Verdict::kBisect : Verdict::kCoarse};
    }
    if (centroid_is_far(face, a, b, c)) return {can_split ? Verdict::kBisect : Verdict::kCoarse};
    return {};
  }

  // Whether the centroid of the face at t = 0 is farther than the tolerance from the source surface.
  // The corners lie on the source, so the centroid is no farther from it than from the nearest
  // corner, nor than from the source faces the corners lie in: most faces need no search.
  bool centroid_is_far(const MetameshRefinement::Face& face, const Vec3& a, const Vec3& b, const Vec3& c) const {
    const Vec3 centre = (a + b + c) / 3.0;
    const double squared = tolerance_ * tolerance_;
    if (std::min({(centre - a).squaredNorm(), (centre - b).squaredNorm(), (centre - c).squaredNorm()}) <= squared)
      return false;
    for (const int v : face.v) {
      const int f = on_source_point_[static_cast<std::size_t>(v)].face;
      const Vec3 near = detail::closest_on_triangle(centre, Vs_.row(Fs_(f, 0)), Vs_.row(Fs_(f, 1)), Vs_.row(Fs_(f, 2)));
      if ((near - centre).squaredNorm() <= squared) return false;
    }
    return !distance_to_source_.within(centre, tolerance_);
  }

  void apply(std::size_t f, const Verdict& verdict, MetameshRefinement& mesh, PseudoMetamesh& out) const {
    switch (verdict.kind) {
      case Verdict::kInsert:
        mesh.insert_sample(f, verdict.sample);
        ++out.inserted_vertices;
        break;
      case Verdict::kBisect:
        bisect(f, mesh, out);
        break;
      case Verdict::kCoarse:
        ++out.coarse_faces;
        break;
      case Verdict::kKeep:
        break;
    }
  }

  // Halves the face's longest edge on the domain (Rivara's rule, under which faces shrink; halving
  // the edge longest at t = 0 instead can leave one edge unsplit forever where the map stretches).
  static void bisect(std::size_t f, MetameshRefinement& mesh, PseudoMetamesh& out) {
    const auto& v = mesh.faces()[f].v;
    const auto& P = mesh.param();
    const std::array<double, 3> length{(P[v[1]] - P[v[0]]).squaredNorm(), (P[v[2]] - P[v[1]]).squaredNorm(),
                                       (P[v[0]] - P[v[2]]).squaredNorm()};
    out.max_depth = std::max(out.max_depth, (mesh.faces()[f].halvings + 2) / 2);
    ++out.error_splits;
    mesh.bisect(f, static_cast<int>(std::max_element(length.begin(), length.end()) - length.begin()));
  }

  const VerticesRef& Vs_;
  const FacesRef& Fs_;
  const SourceSamples& samples_;
  const SourceLookup& on_source_;
  const SurfaceDistanceField distance_to_source_;
  double tolerance_;
  int max_depth_;
  std::vector<SurfacePoint> on_source_point_;  // of each metamesh vertex, filled as vertices appear
  std::vector<Vec3> position_;                 // the same at t = 0, in 3D
};

}  // namespace

// The error-driven refinement may go this many 1-to-4 levels below the thesis's depth limit: where
// the source's map is far denser than the target's, the limit leaves faces crowded with source
// vertices, and two more levels bring them within the tolerance (dino -> camel: 0.65 % -> 0.45 %).
constexpr int kErrorDepthAllowance = 2;

std::size_t metamesh_vertex_cap(const MetameshOptions& options, std::size_t ns, std::size_t nt) {
  return options.max_vertices > 0 ? options.max_vertices : 4 * (ns + nt) + 20000;
}

PseudoMetamesh build_pseudo_metamesh(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Ss,
                                     const VerticesRef& Vt, const FacesRef& Ft, const VerticesRef& St,
                                     WarpDomain domain, const MetameshOptions& options) {
  const detail::CancelCheck cancel(options.keep_going, "metamesh");
  const bool refine_by_error = options.max_error_percent > 0;
  const SourceLookup on_source(Vs, Fs, Ss, St, Ft, domain);
  // Without error-driven refinement only the source's vertices are held (the thesis's construction).
  const SourceSamples samples = source_samples(Vs, Fs, Ss, domain, on_source, refine_by_error);
  cancel();
  MetameshRefinement mesh(St, Vt, Ft, samples.Q, domain);
  mesh.set_limits(metamesh_vertex_cap(options, static_cast<std::size_t>(Vs.rows()), static_cast<std::size_t>(Vt.rows())),
                  &cancel);
  PseudoMetamesh out;
  if (domain == WarpDomain::kDisk) insert_source_rim(mesh, St, Ft, Ss, Fs, on_source);

  // Each sample into the target face that holds it.
  std::vector<std::size_t> live;  // the rim's fans replaced some of the target's faces
  for (std::size_t f = 0; f < mesh.faces().size(); ++f)
    if (mesh.faces()[f].alive) live.push_back(f);
  const std::vector<SurfacePoint> located = locate_points(to_matrix(mesh.param()), mesh.live_faces(), samples.Q, domain, options.keep_going);
  for (std::size_t p = 0; p < located.size(); ++p)
    mesh.faces()[live[static_cast<std::size_t>(located[p].face)]].points.push_back(static_cast<int>(p));
  split_until_one_vertex_each(mesh, samples.vertices, options.max_depth, out);
  if (domain == WarpDomain::kDisk) split_rim_ears(mesh, out);
  if (refine_by_error) {
    const double diagonal = (Vs.colwise().maxCoeff() - Vs.colwise().minCoeff()).norm();
    const int deepest = options.max_depth + kErrorDepthAllowance;
    ErrorRefinement refinement(Vs, Fs, samples, on_source, options.max_error_percent / 100.0 * diagonal, deepest);
    // The thesis's closure first; then closing the error splits' T-junctions makes new faces, which
    // are checked in turn, until closing adds none. Every round adds faces, which the vertex cap bounds.
    mesh.close_t_junctions();
    std::size_t checked = 0;
    for (;;) {
      refinement.check_faces_from(checked, mesh, out);
      checked = mesh.faces().size();
      mesh.close_t_junctions(true, 2 * deepest);
      if (mesh.faces().size() == checked) break;
    }
    refinement.locate_new_vertices(mesh);
    out.on_source = refinement.take_source_points();
  } else {
    mesh.close_t_junctions();
    // Every metamesh vertex onto the source through the source's map (VI.1).
    out.on_source.resize(mesh.param().size());
    detail::parallel_blocks(out.on_source.size(), [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        if ((i & 255) == 0) cancel();
        out.on_source[i] = on_source.locate(mesh.param()[i], mesh.on_boundary(static_cast<int>(i)),
                                            i > begin ? out.on_source[i - 1].face : -1);
      }
    });
  }

  out.F = mesh.live_faces();
  out.param = to_matrix(mesh.param());
  out.target = to_matrix(mesh.target());
  out.red_splits = mesh.red_splits();
  out.green_splits = mesh.green_splits();
  out.blue_splits = mesh.blue_splits();
  out.source = interpolate_positions(Vs, Fs, out.on_source);
  return out;
}

}  // namespace meshmorph
