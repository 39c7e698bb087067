#include "meshmorph/metamesh/pseudo_metamesh.h"

#include <array>
#include <unordered_map>

namespace meshmorph {
namespace {

using Vec3 = Eigen::Vector3d;

// The metamesh while it is refined: vertex lists, faces with their depth and the source vertices
// they hold, and the midpoint of every split edge.
class Refinement {
 public:
  Refinement(const VerticesRef& St, const VerticesRef& Vt, const FacesRef& Ft, WarpDomain domain) : domain_(domain) {
    for (Eigen::Index i = 0; i < St.rows(); ++i) {
      param_.push_back(St.row(i).transpose());
      target_.push_back(Vt.row(i).transpose());
    }
    for (Eigen::Index f = 0; f < Ft.rows(); ++f) faces_.push_back({{Ft(f, 0), Ft(f, 1), Ft(f, 2)}, 0, {}, true});
  }

  struct Face {
    std::array<int, 3> v;
    int depth;
    std::vector<int> points;  // source vertices inside
    bool alive;
  };

  std::vector<Face>& faces() { return faces_; }
  std::size_t red = 0, green = 0;

  bool has_midpoint(int a, int b) const { return midpoint_.count(key(a, b)) > 0; }

  // 1-to-4: the corners keep their faces' orientation; the source points go to the child holding them.
  void red_split(std::size_t f, const VerticesRef& Ss) {
    const auto [a, b, c] = faces_[f].v;
    const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    const int depth = faces_[f].depth + 1;
    const std::array<std::array<int, 3>, 4> children{{{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}}};
    std::vector<std::vector<int>> held(4);
    for (const int p : faces_[f].points) {
      const Vec3 q = Ss.row(p).transpose();
      int best = 0;
      double best_min = -1e300;
      for (int k = 0; k < 4; ++k) {
        const auto& t = children[k];
        const double m = barycentric(param_[t[0]], param_[t[1]], param_[t[2]], q, domain_).minCoeff();
        if (m > best_min) best_min = m, best = k;
      }
      held[best].push_back(p);
    }
    faces_[f].alive = false;
    for (int k = 0; k < 4; ++k) faces_.push_back({children[k], depth, std::move(held[k]), true});
    ++red;
  }

  // Closes a T-junction: the face with one split edge becomes two.
  void green_split(std::size_t f, int edge) {
    const auto v = faces_[f].v;
    const int a = v[edge], b = v[(edge + 1) % 3], c = v[(edge + 2) % 3];
    const int m = midpoint(a, b);
    faces_[f].alive = false;
    faces_.push_back({{a, m, c}, faces_[f].depth, {}, true});
    faces_.push_back({{m, b, c}, faces_[f].depth, {}, true});
    ++green;
  }

  const std::vector<Vec3>& param() const { return param_; }
  const std::vector<Vec3>& target() const { return target_; }

 private:
  static long long key(int a, int b) {
    return static_cast<long long>(std::min(a, b)) * (1LL << 31) + std::max(a, b);
  }
  // The edge's midpoint, made once: on the domain the middle of the edge (pushed onto the sphere), on
  // the target the middle of its 3D edge, which lies on the target's surface (VI.17).
  int midpoint(int a, int b) {
    const auto [it, added] = midpoint_.emplace(key(a, b), static_cast<int>(param_.size()));
    if (added) {
      Vec3 p = 0.5 * (param_[a] + param_[b]);
      if (domain_ == WarpDomain::kSphere) p.normalize();
      param_.push_back(p);
      target_.push_back(0.5 * (target_[a] + target_[b]));
    }
    return it->second;
  }

  WarpDomain domain_;
  std::vector<Vec3> param_, target_;
  std::vector<Face> faces_;
  std::unordered_map<long long, int> midpoint_;
};

MatrixX3d to_matrix(const std::vector<Vec3>& points) {
  MatrixX3d out(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return out;
}

}  // namespace

PseudoMetamesh build_pseudo_metamesh(const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Ss,
                                     const VerticesRef& Vt, const FacesRef& Ft, const VerticesRef& St,
                                     WarpDomain domain, const MetameshOptions& options) {
  Refinement mesh(St, Vt, Ft, domain);
  PseudoMetamesh out;

  // Each source vertex into the target face that holds it.
  const std::vector<SurfacePoint> located = locate_points(St, Ft, Ss, domain);
  for (std::size_t p = 0; p < located.size(); ++p) mesh.faces()[located[p].face].points.push_back(static_cast<int>(p));

  // 1-to-4 splits until no face holds two source vertices (or the depth limit).
  for (std::size_t f = 0; f < mesh.faces().size(); ++f) {
    auto& face = mesh.faces()[f];
    if (!face.alive || face.points.size() < 2) continue;
    if (face.depth >= options.max_depth) {
      ++out.crowded_faces;
      continue;
    }
    out.max_depth = std::max(out.max_depth, face.depth + 1);
    mesh.red_split(f, Ss);  // the children are appended and visited by this same loop
  }

  // Close the T-junctions: a face with two or three split edges is split 1-to-4 as well (which can
  // split edges of its neighbours), then each face with one split edge is halved.
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t f = 0; f < mesh.faces().size(); ++f) {
      if (!mesh.faces()[f].alive) continue;
      const auto v = mesh.faces()[f].v;
      int split = 0, which = -1;
      for (int k = 0; k < 3; ++k)
        if (mesh.has_midpoint(v[k], v[(k + 1) % 3])) ++split, which = k;
      if (split >= 2) {
        mesh.red_split(f, Ss);
        changed = true;
      } else if (split == 1) {
        mesh.green_split(f, which);
        changed = true;
      }
    }
  }

  std::vector<int> corners;
  for (const auto& face : mesh.faces())
    if (face.alive) corners.insert(corners.end(), face.v.begin(), face.v.end());
  out.F = Eigen::Map<const MatrixX3i>(corners.data(), static_cast<Eigen::Index>(corners.size() / 3), 3);
  out.param = to_matrix(mesh.param());
  out.target = to_matrix(mesh.target());
  out.red_splits = mesh.red;
  out.green_splits = mesh.green;
  // Every metamesh vertex onto the source through the source's map (VI.1).
  out.on_source = locate_points(Ss, Fs, out.param, domain);
  out.source = interpolate_positions(Vs, Fs, out.on_source);
  return out;
}

}  // namespace meshmorph
