#include "meshmorph/metamesh/locate_points.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

#include "detail/box_grid.h"
#include "detail/cancel_check.h"
#include "detail/parallel_for.h"
#include "meshmorph/error.h"

namespace meshmorph {
namespace {

using Vec3 = Eigen::Vector3d;

// The faces in a uniform grid over [-1, 1]^3 (the sphere and the disk both fit; detail/box_grid.h),
// each listed where its bounds, widened by the sagitta of the sphere's cap over it, touch.
class FaceGrid {
 public:
  FaceGrid(const VerticesRef& S, const FacesRef& F, WarpDomain domain)
      : grid_({Vec3::Constant(-1.0), Vec3::Constant(1.0)}, std::max(2.0 * detail::mean_first_edge(S, F), 2.0 / 256),
              widened_boxes(S, F, domain), 16 * static_cast<std::size_t>(F.rows()) + (1u << 20)) {}

  // The faces listed in q's cell, or with reach 1 in the 27 cells around it, until visit returns false.
  template <typename Visit>
  void visit_near(const Vec3& q, int reach, Visit&& visit) const {
    const auto c = grid_.cell_of(q);
    grid_.visit_cells({c[0] - reach, c[1] - reach, c[2] - reach}, {c[0] + reach, c[1] + reach, c[2] + reach}, visit);
  }

 private:
  static std::vector<detail::Box> widened_boxes(const VerticesRef& S, const FacesRef& F, WarpDomain domain) {
    std::vector<detail::Box> boxes = detail::face_boxes(S, F);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      double longest = 0;
      for (int k = 0; k < 3; ++k) longest = std::max(longest, (S.row(F(f, k)) - S.row(F(f, (k + 1) % 3))).norm());
      const double pad = (domain == WarpDomain::kSphere ? 0.5 * longest * longest : 0.0) + 1e-9;
      detail::Box& box = boxes[static_cast<std::size_t>(f)];
      box.lo.array() -= pad;
      box.hi.array() += pad;
    }
    return boxes;
  }

  detail::BoxGrid grid_;
};

}  // namespace

// Built on the first point a walk cannot find (many users locate every point by a walk from a
// neighbour's face, and a locator rebuilt each round of a refinement then never needs it).
struct PointLocator::Grid {
  std::once_flag built;
  std::unique_ptr<FaceGrid> faces;
};

const PointLocator::Grid& PointLocator::built_grid() const {
  std::call_once(grid_->built, [this] { grid_->faces = std::make_unique<FaceGrid>(S_, F_, domain_); });
  return *grid_;
}

PointLocator::PointLocator(const VerticesRef& S, const FacesRef& F, WarpDomain domain)
    : S_(S), F_(F), domain_(domain) {
  MESHMORPH_REQUIRE(F.rows() > 0, InvalidMeshError, "cannot locate points on a mesh without faces");
  grid_ = std::make_unique<Grid>();
  // Neighbours across edges: the two directed copies of an edge meet in the bucket of their smaller
  // vertex (a counting sort by it: linear, where sorting all edge keys cost a tenth of a morph whose
  // refinement builds a locator of T every round), and there by their larger one.
  const Eigen::Index n = F_.maxCoeff() + 1;
  std::vector<int> start(static_cast<std::size_t>(n) + 1, 0);
  for (Eigen::Index f = 0; f < F_.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++start[static_cast<std::size_t>(std::min(F_(f, k), F_(f, (k + 1) % 3))) + 1];
  for (std::size_t v = 0; v < static_cast<std::size_t>(n); ++v) start[v + 1] += start[v];
  std::vector<int> bucket(static_cast<std::size_t>(3 * F_.rows()));  // 3 * f + k, by smaller vertex
  std::vector<int> larger(bucket.size());                              // and its larger one
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (Eigen::Index f = 0; f < F_.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int slot = fill[static_cast<std::size_t>(std::min(F_(f, k), F_(f, (k + 1) % 3)))]++;
      bucket[static_cast<std::size_t>(slot)] = static_cast<int>(3 * f + k);
      larger[static_cast<std::size_t>(slot)] = std::max(F_(f, k), F_(f, (k + 1) % 3));
    }
  across_.assign(bucket.size(), -1);
  for (std::size_t v = 0; v < static_cast<std::size_t>(n); ++v)
    for (int i = start[v]; i < start[v + 1]; ++i)
      for (int j = i + 1; j < start[v + 1]; ++j) {
        if (larger[static_cast<std::size_t>(i)] != larger[static_cast<std::size_t>(j)]) continue;
        const int a = bucket[static_cast<std::size_t>(i)], b = bucket[static_cast<std::size_t>(j)];
        across_[static_cast<std::size_t>(a)] = b / 3;
        across_[static_cast<std::size_t>(b)] = a / 3;
      }
}

// Visibility walk: from face `from`, across the edge that q lies beyond (the corner opposite it has
// the most negative coordinate), until a face holds q. Where it stops short (at the rim, on the far
// side of the sphere, where ray coordinates mislead, or after many faces) the face it passed that q
// lies least outside is the answer, as the grid's would be, when q lies within kClose of it: a point
// at a vertex (T has vertices at input vertices) lies outside every face around it by rounding
// (2e-11) and sent the walk round that vertex, then to a grid built for it alone (cow -> triceratops
// built 11 grids of T so, man -> armadillo 22; now none and 3). Otherwise the grid answers.
bool PointLocator::walk(const Vec3& q, int from, SurfacePoint& found) const {
  constexpr int kMaxSteps = 64;
  // A point on a shared edge is taken by either face; within kClose of a face passed, by that face.
  constexpr double kOnEdge = -1e-12, kClose = -1e-9;
  SurfacePoint closest;
  double least_outside = -std::numeric_limits<double>::infinity();
  const auto closest_if_close = [&] {
    if (least_outside < kClose) return false;
    found = closest;
    return true;
  };
  int f = from;
  for (int step = 0; step < kMaxSteps && f >= 0; ++step) {
    const Vec3 a = S_.row(F_(f, 0)), b = S_.row(F_(f, 1)), c = S_.row(F_(f, 2));
    if (domain_ == WarpDomain::kSphere && (a + b + c).dot(q) <= 0) return closest_if_close();
    const Vec3 w = barycentric(a, b, c, q, domain_);
    int k = 0;
    const double least = w.minCoeff(&k);
    if (least >= kOnEdge) {
      found = {f, w.cwiseMax(0.0) / w.cwiseMax(0.0).sum()};
      return true;
    }
    if (least > least_outside) {
      least_outside = least;
      closest = {f, w.cwiseMax(0.0) / w.cwiseMax(0.0).sum()};
    }
    f = across_[static_cast<std::size_t>(3 * f + (k + 1) % 3)];  // the edge opposite corner k
  }
  return closest_if_close();
}

SurfacePoint PointLocator::locate(const Vec3& q, int hint) const {
  SurfacePoint found;
  if (hint >= 0 && hint < F_.rows() && walk(q, hint, found)) return found;
  return locate(q);
}

PointLocator::~PointLocator() = default;
PointLocator::PointLocator(PointLocator&&) noexcept = default;
PointLocator& PointLocator::operator=(PointLocator&&) noexcept = default;

SurfacePoint PointLocator::locate(const Vec3& q) const {
  double best = -std::numeric_limits<double>::infinity();
  SurfacePoint found;
  bool either_side = false;
  auto consider = [&](int f) {
    const Vec3 a = S_.row(F_(f, 0)), b = S_.row(F_(f, 1)), c = S_.row(F_(f, 2));
    // On the sphere the face must lie on q's side of the centre (the ray, not the line).
    if (domain_ == WarpDomain::kSphere && !either_side && (a + b + c).dot(q) <= 0) return;
    const Vec3 w = barycentric(a, b, c, q, domain_);
    if (w.minCoeff() > best) {
      best = w.minCoeff();
      found = {f, w};
    }
  };
  auto until_inside = [&](int f) {
    consider(f);
    return best < 0;
  };
  const FaceGrid& faces = *built_grid().faces;
  faces.visit_near(q, 0, until_inside);
  if (best < 0) faces.visit_near(q, 1, until_inside);  // rounding on a cell's edge
  // Last resort, for points outside the disk or the map's reach: every face (rare by construction).
  for (Eigen::Index f = 0; f < F_.rows() && best < -1e-9; ++f) consider(static_cast<int>(f));
  // A map of a few faces each larger than a hemisphere's reach, or a point that is not finite: never
  // leave the point without a face.
  either_side = true;
  for (Eigen::Index f = 0; f < F_.rows() && found.face < 0; ++f) consider(static_cast<int>(f));
  if (found.face < 0) found = {0, Vec3::Constant(1.0 / 3)};
  found.bary = found.bary.cwiseMax(0.0);
  found.bary /= found.bary.sum();
  return found;
}

// On the sphere the signed volumes det(q, b, c), det(q, c, a), det(q, a, b), normalized, are the
// barycentric coordinates of the ray's meeting point with the triangle's plane.
Vec3 barycentric(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& q, WarpDomain domain) {
  Vec3 w;
  if (domain == WarpDomain::kSphere) {
    w << q.dot(b.cross(c)), q.dot(c.cross(a)), q.dot(a.cross(b));
  } else {
    auto cross2 = [](const Vec3& u, const Vec3& v) { return u.x() * v.y() - u.y() * v.x(); };
    w << cross2(b - q, c - q), cross2(c - q, a - q), cross2(a - q, b - q);
  }
  const double sum = w.sum();
  return sum != 0 ? Vec3(w / sum) : Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3);
}

std::vector<SurfacePoint> locate_points(const VerticesRef& S, const FacesRef& F, const VerticesRef& Q,
                                        WarpDomain domain, const std::function<bool()>& keep_going) {
  const detail::CancelCheck cancel(keep_going, "metamesh");
  const PointLocator locator(S, F, domain);
  cancel();
  locator.build_grid();  // here, between polls, rather than inside a block while the others wait for it
  cancel();
  std::vector<SurfacePoint> out(static_cast<std::size_t>(Q.rows()));
  // Each block walks from the face of the point before: points in a row are often neighbours.
  detail::parallel_blocks(out.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      if ((i & 255) == 0) cancel();
      out[i] = locator.locate(Q.row(static_cast<Eigen::Index>(i)).transpose(), i > begin ? out[i - 1].face : -1);
    }
  });
  return out;
}

MatrixX3d interpolate_positions(const VerticesRef& V, const FacesRef& F, const std::vector<SurfacePoint>& points) {
  MatrixX3d out(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const SurfacePoint& p = points[i];
    out.row(static_cast<Eigen::Index>(i)) =
        p.bary[0] * V.row(F(p.face, 0)) + p.bary[1] * V.row(F(p.face, 1)) + p.bary[2] * V.row(F(p.face, 2));
  }
  return out;
}

}  // namespace meshmorph
