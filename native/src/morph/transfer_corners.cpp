#include "meshmorph/morph/transfer_corners.h"

#include <algorithm>
#include <limits>
#include <map>
#include <utility>

#include "detail/closest_point.h"
#include "detail/plane_barycentric.h"
#include "detail/union_find.h"
#include "meshmorph/error.h"

namespace meshmorph {
namespace {

using Vec3 = Eigen::Vector3d;

// Input faces joined across each edge whose two ends carry the same values on both sides.
// Also fills `across`: 3 f + j, the face across edge j of f where the values agree, else -1.
std::vector<int> charts_of(const FacesRef& F, const CornerValuesRef& A, double tolerance, int& count,
                           std::vector<int>& across) {
  const auto n = static_cast<std::size_t>(F.rows());
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>>
      edge_corners;  // edge -> (face, corner of its lower end)
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int j = 0; j < 3; ++j) {
      const int u = F(f, j), v = F(f, (j + 1) % 3);
      edge_corners[std::minmax(u, v)].push_back({static_cast<int>(f), j});
    }
  const auto corner_of = [&](int face, int vertex) {
    for (int j = 0; j < 3; ++j)
      if (F(face, j) == vertex) return 3 * face + j;
    return -1;
  };
  const auto same = [&](int a, int b) { return (A.row(a) - A.row(b)).cwiseAbs().maxCoeff() <= tolerance; };
  detail::UnionFind sets(n);
  across.assign(3 * n, -1);
  for (const auto& [edge, sides] : edge_corners)
    for (std::size_t i = 0; i < sides.size(); ++i)
      for (std::size_t k = i + 1; k < sides.size(); ++k) {
        const int f = sides[i].first, g = sides[k].first;
        if (same(corner_of(f, edge.first), corner_of(g, edge.first)) &&
            same(corner_of(f, edge.second), corner_of(g, edge.second))) {
          sets.unite(static_cast<std::size_t>(f), static_cast<std::size_t>(g));
          if (sides.size() == 2) {  // a manifold edge: the walk may cross it
            across[static_cast<std::size_t>(3 * f + sides[i].second)] = g;
            across[static_cast<std::size_t>(3 * g + sides[k].second)] = f;
          }
        }
      }
  std::vector<int> chart(n), label(n, -1);
  count = 0;
  for (std::size_t f = 0; f < n; ++f) {
    const std::size_t root = sets.find(f);
    if (label[root] < 0) label[root] = count++;
    chart[f] = label[root];
  }
  return chart;
}

class Transfer {
 public:
  Transfer(const VerticesRef& V, const FacesRef& F, const CornerValuesRef& A, std::vector<int> across)
      : V_(V), F_(F), A_(A), across_(std::move(across)), first_(static_cast<std::size_t>(V.rows()) + 1, 0) {
    // Faces around each vertex, in compressed rows.
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int j = 0; j < 3; ++j) ++first_[static_cast<std::size_t>(F(f, j)) + 1];
    for (std::size_t i = 1; i < first_.size(); ++i) first_[i] += first_[i - 1];
    around_.resize(first_.back());
    std::vector<int> next(first_.begin(), first_.end() - 1);
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int j = 0; j < 3; ++j)
        around_[static_cast<std::size_t>(next[static_cast<std::size_t>(F(f, j))]++)] = static_cast<int>(f);
  }

  Vec3 point(const SurfacePoint& p) const {
    return p.bary[0] * corner(p.face, 0) + p.bary[1] * corner(p.face, 1) + p.bary[2] * corner(p.face, 2);
  }

  // The faces around the corners of face g.
  template <class Visit>
  void near(int g, Visit visit) const {
    for (int j = 0; j < 3; ++j) {
      const auto v = static_cast<std::size_t>(F_(g, j));
      for (int k = first_[v]; k < first_[v + 1]; ++k) visit(around_[static_cast<std::size_t>(k)]);
    }
  }

  double distance(int f, const Vec3& p) const {
    return (detail::closest_on_triangle(p, corner(f, 0), corner(f, 1), corner(f, 2)) - p).norm();
  }

  // Face f's values at weights w (outside the face, when w has a negative entry, its affine extension).
  Eigen::RowVectorXd value(int f, const Vec3& w) const {
    return w[0] * A_.row(3 * f) + w[1] * A_.row(3 * f + 1) + w[2] * A_.row(3 * f + 2);
  }

  // The face, among those around the corners' faces, that the three points and their centre lie closest to.
  int reference(const SurfacePoint (&at)[3], const Vec3 (&p)[3]) const {
    if (at[0].face == at[1].face && at[1].face == at[2].face) return at[0].face;
    const Vec3 centre = (p[0] + p[1] + p[2]) / 3;
    int best = at[0].face;
    double least = std::numeric_limits<double>::infinity();
    for (const SurfacePoint& a : at)
      near(a.face, [&](int f) {
        const double score = distance(f, centre) + distance(f, p[0]) + distance(f, p[1]) + distance(f, p[2]);
        if (score < least) least = score, best = f;
      });
    return best;
  }

  // The faces that continue face r's values: reached from r across edges that are no seam, within
  // kSteps steps. The bound keeps the walk local: around the end of a seam the two sides are joined the
  // long way round (a vertex's fan less one face: 3 or more steps), which must not count as one chart.
  std::vector<int> continuing(int r) const {
    constexpr int kSteps = 2;
    std::vector<int> found = {r};
    for (std::size_t begin = 0, step = 0; step < kSteps; ++step) {
      const std::size_t end = found.size();
      for (std::size_t i = begin; i < end; ++i)
        for (int j = 0; j < 3; ++j) {
          const int g = across_[static_cast<std::size_t>(3 * found[i] + j)];
          if (g >= 0 && std::find(found.begin(), found.end(), g) == found.end()) found.push_back(g);
        }
      begin = end;
    }
    return found;
  }

  // Point p (on face `at`) in the values of face r's chart: its own face's where that continues r, else
  // the affine extension of the nearest face that does. A face the walk did not reach still gives its
  // own value when that lies close to the extension: no seam parts them, only curvature, whose error
  // grows with p's distance from the chart (about the values' rate per unit length times it). Close:
  // within twice that, and never more than half the walked faces' largest edge of values. A seam
  // jumps by an amount that does not shrink with the distance: Smart UV Project lays the two sides of
  // a cube's edge as mirrored islands a margin apart, so a point just over that edge is a small jump
  // away, yet a face spanning it would take in both islands and the gap.
  Eigen::RowVectorXd in_chart(const SurfacePoint& at, const Vec3& p, const std::vector<int>& chart,
                              bool& extended) const {
    extended = false;
    const Eigen::RowVectorXd own = value(at.face, at.bary);
    if (std::find(chart.begin(), chart.end(), at.face) != chart.end()) return own;
    int best = chart.front();
    double least = std::numeric_limits<double>::infinity(), scale = 0, rate = 0;
    for (int f : chart) {
      const double d = distance(f, p);
      if (d < least) least = d, best = f;
      for (int j = 0; j < 3; ++j) {
        const double span = (A_.row(3 * f + j) - A_.row(3 * f + (j + 1) % 3)).cwiseAbs().maxCoeff();
        scale = std::max(scale, span);
        rate = std::max(rate, span / std::max((corner(f, j) - corner(f, (j + 1) % 3)).norm(), 1e-300));
      }
    }
    const Eigen::RowVectorXd extension =
        value(best, detail::plane_barycentric(corner(best, 0), corner(best, 1), corner(best, 2), p));
    if ((own - extension).cwiseAbs().maxCoeff() <= std::min(0.5 * scale, 2 * rate * least)) return own;
    extended = true;
    return extension;
  }

 private:
  Vec3 corner(int f, int j) const { return V_.row(F_(f, j)).transpose(); }

  const VerticesRef& V_;
  const FacesRef& F_;
  const CornerValuesRef& A_;
  std::vector<int>
      across_;  // 3 f + j: the face across edge j (corner j to j + 1) of f where no seam parts them, else -1
  std::vector<int> first_, around_;
};

}  // namespace

CornerTransfer transfer_corners(const VerticesRef& V, const FacesRef& F, const CornerValuesRef& A, const FacesRef& M,
                                const std::vector<SurfacePoint>& on, double tolerance) {
  MESHMORPH_REQUIRE(A.rows() == 3 * F.rows(), Error, "corner values: ", A.rows(), " rows for ", F.rows(),
                    " faces; one row per face corner (3 per face) is needed");
  MESHMORPH_REQUIRE(F.rows() > 0, Error, "corner values: the input mesh has no faces");
  for (const SurfacePoint& p : on)
    MESHMORPH_REQUIRE(p.face >= 0 && p.face < F.rows(), Error, "corner values: a point lies on face ", p.face,
                      " of a mesh with ", F.rows(), " faces");
  if (M.size()) {
    MESHMORPH_REQUIRE(M.minCoeff() >= 0 && M.maxCoeff() < static_cast<int>(on.size()), Error,
                      "corner values: the metamesh's faces refer to vertices beyond its ", on.size(), " points");
    MESHMORPH_REQUIRE(F.minCoeff() >= 0 && F.maxCoeff() < V.rows(), Error,
                      "corner values: the input's faces refer to vertices beyond its ", V.rows());
  }
  CornerTransfer out;
  std::vector<int> across;
  charts_of(F, A, tolerance, out.charts, across);
  const Transfer transfer(V, F, A, std::move(across));
  out.values.resize(3 * M.rows(), A.cols());
  out.reference_face.resize(static_cast<std::size_t>(M.rows()));
  for (Eigen::Index m = 0; m < M.rows(); ++m) {
    const SurfacePoint at[3] = {on[static_cast<std::size_t>(M(m, 0))], on[static_cast<std::size_t>(M(m, 1))],
                                on[static_cast<std::size_t>(M(m, 2))]};
    const Vec3 p[3] = {transfer.point(at[0]), transfer.point(at[1]), transfer.point(at[2])};
    const int r = transfer.reference(at, p);
    out.reference_face[static_cast<std::size_t>(m)] = r;
    const std::vector<int> chart = transfer.continuing(r);
    bool straddles = false;
    for (int j = 0; j < 3; ++j) {
      bool extended = false;
      out.values.row(3 * m + j) = transfer.in_chart(at[j], p[j], chart, extended);
      straddles = straddles || extended;
    }
    out.straddling_faces += straddles;
  }
  return out;
}

}  // namespace meshmorph
