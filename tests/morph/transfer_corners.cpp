// Tests of meshmorph/morph/transfer_corners.h: per-corner UVs carried onto a metamesh. On a cube
// whose six sides are six squares of an atlas, and a sphere with a longitude seam, every metamesh
// face's UV triangle must stay within one chart (the corners' own faces, taken naively, would smear
// faces across the atlas: counted, so the check is shown to bite); the input itself as metamesh must
// get its own corner values back, also where a vertex was located in a face of the other chart; and
// an identity morph must give each corner the UV of its position.

#include "meshmorph/morph/transfer_corners.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "meshmorph/error.h"
#include "meshmorph/morph/morph.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

// The cube [-1, 1]^3, each side an n x n grid of squares split into two triangles (vertices shared
// along the cube's edges), with per-corner UVs: side s is the square [s % 3, s % 3 + 1] x
// [s / 3, s / 3 + 1], scaled by 1/3 and 1/2, so every side is its own chart.
struct UvCube {
  MatrixX3d V;
  MatrixX3i F;
  CornerValues uv;
  std::vector<int> side;  // per face
};

UvCube uv_cube(int n = 1) {
  UvCube c;
  std::map<std::array<long, 3>, int> index;  // vertices by their grid coordinates, shared between sides
  std::vector<Eigen::RowVector3d> points;
  const auto vertex = [&](const Eigen::Vector3d& p) {
    const std::array<long, 3> key = {std::lround(p.x() * n), std::lround(p.y() * n), std::lround(p.z() * n)};
    const auto [it, added] = index.emplace(key, static_cast<int>(points.size()));
    if (added) points.push_back(p.transpose());
    return it->second;
  };
  // Each side: its origin corner and two edge directions, counter-clockwise seen from outside.
  const int sides[6][3][3] = {{{-1, -1, -1}, {0, 1, 0}, {1, 0, 0}}, {{-1, -1, 1}, {1, 0, 0}, {0, 1, 0}},
                              {{-1, -1, -1}, {1, 0, 0}, {0, 0, 1}}, {{-1, 1, -1}, {0, 0, 1}, {1, 0, 0}},
                              {{-1, -1, -1}, {0, 0, 1}, {0, 1, 0}}, {{1, -1, -1}, {0, 1, 0}, {0, 0, 1}}};
  std::vector<Eigen::RowVector3i> faces;
  std::vector<Eigen::RowVector2d> uvs;
  for (int s = 0; s < 6; ++s) {
    const Eigen::Vector3d o(sides[s][0][0], sides[s][0][1], sides[s][0][2]);
    const Eigen::Vector3d a(sides[s][1][0], sides[s][1][1], sides[s][1][2]),
        b(sides[s][2][0], sides[s][2][1], sides[s][2][2]);
    const auto corner = [&](int i, int j) {
      uvs.push_back({(s % 3 + double(i) / n) / 3.0, (s / 3 + double(j) / n) / 2.0});
      return vertex(o + 2.0 * (a * i + b * j) / n);
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        faces.push_back({corner(i, j), corner(i + 1, j), corner(i + 1, j + 1)});
        faces.push_back({corner(i, j), corner(i + 1, j + 1), corner(i, j + 1)});
        c.side.push_back(s);
        c.side.push_back(s);
      }
  }
  c.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) c.V.row(static_cast<Eigen::Index>(i)) = points[i];
  c.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) c.F.row(static_cast<Eigen::Index>(f)) = faces[f];
  c.uv.resize(static_cast<Eigen::Index>(uvs.size()), 2);
  for (std::size_t k = 0; k < uvs.size(); ++k) c.uv.row(static_cast<Eigen::Index>(k)) = uvs[k];
  return c;
}

// A metamesh face whose UV triangle leaves the square of its reference face's side by more than
// `margin` (in units of one square) is smeared across the atlas.
std::size_t faces_off_chart(const UvCube& c, const CornerValues& values, const std::vector<int>& reference,
                            double margin) {
  std::size_t off = 0;
  for (std::size_t m = 0; m < reference.size(); ++m) {
    const int s = c.side[static_cast<std::size_t>(reference[m])];
    bool inside = true;
    for (int j = 0; j < 3; ++j) {
      const double u = values(static_cast<Eigen::Index>(3 * m + j), 0) * 3 - s % 3,
                   v = values(static_cast<Eigen::Index>(3 * m + j), 1) * 2 - s / 3;
      inside = inside && u > -margin && u < 1 + margin && v > -margin && v < 1 + margin;
    }
    off += !inside;
  }
  return off;
}

// Each corner in its own face, no chart handling: what a naive transfer would give.
CornerValues naive(const FacesRef& F, const CornerValues& A, const FacesRef& M, const std::vector<SurfacePoint>& on) {
  (void)F;
  CornerValues out(3 * M.rows(), A.cols());
  for (Eigen::Index m = 0; m < M.rows(); ++m)
    for (int j = 0; j < 3; ++j) {
      const SurfacePoint& p = on[static_cast<std::size_t>(M(m, j))];
      out.row(3 * m + j) =
          p.bary[0] * A.row(3 * p.face) + p.bary[1] * A.row(3 * p.face + 1) + p.bary[2] * A.row(3 * p.face + 2);
    }
  return out;
}

TEST(TransferCorners, InputAsItsOwnMetameshGetsItsCornersBackAcrossSeams) {
  const UvCube c = uv_cube();
  // Every vertex located in the last face around it: often a face of another side (another chart).
  std::vector<SurfacePoint> on(static_cast<std::size_t>(c.V.rows()));
  for (Eigen::Index f = 0; f < c.F.rows(); ++f)
    for (int j = 0; j < 3; ++j)
      on[static_cast<std::size_t>(c.F(f, j))] = {static_cast<int>(f), Eigen::Vector3d::Unit(j)};
  const CornerTransfer t = transfer_corners(c.V, c.F, c.uv, c.F, on);
  EXPECT_EQ(t.charts, 6);
  EXPECT_EQ(c.V.rows(), 8);
  EXPECT_GT(t.straddling_faces, 0u);  // the locations do cross the seams
  EXPECT_LT((t.values - c.uv).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((naive(c.F, c.uv, c.F, on) - c.uv).cwiseAbs().maxCoeff(), 0.3);  // the naive copy is wrong there
}

TEST(TransferCorners, CubeToSphereMorphKeepsEveryFaceInOneChart) {
  const UvCube c = uv_cube(10);  // 602 vertices: the thesis method's lookups are made for meshes, not 8 corners
  const TriangleMesh sphere = test::icosphere(3);
  const std::vector<FeaturePair> pairs = {{0, 0, "a"}, {static_cast<int>(c.V.rows()) - 1, 3, "b"}};
  for (MorphMethod method : {MorphMethod::kThesis, MorphMethod::kCommon}) {
    MorphOptions options;
    options.method = method;
    const MorphResult r = morph(c.V, c.F, sphere.V, sphere.F, pairs, options);
    ASSERT_EQ(r.on_source.size(), static_cast<std::size_t>(r.source.rows()));
    ASSERT_EQ(r.on_target.size(), static_cast<std::size_t>(r.target.rows()));
    // The located points are the metamesh's positions at each end.
    EXPECT_LT((interpolate_positions(c.V, c.F, r.on_source) - r.source).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((interpolate_positions(sphere.V, sphere.F, r.on_target) - r.target).cwiseAbs().maxCoeff(), 1e-6);

    const CornerTransfer t = transfer_corners(c.V, c.F, c.uv, r.F, r.on_source);
    const CornerValues smeared = naive(c.F, c.uv, r.F, r.on_source);
    std::vector<int> own(r.F.rows());  // the naive transfer's corner 0 face as its reference
    for (Eigen::Index m = 0; m < r.F.rows(); ++m)
      own[static_cast<std::size_t>(m)] = r.on_source[static_cast<std::size_t>(r.F(m, 0))].face;
    // The margin: a corner over a seam extends its chart by at most one metamesh edge, far below a square.
    const double margin = 0.25;
    const std::size_t off = faces_off_chart(c, t.values, t.reference_face, margin);
    const std::size_t naive_off = faces_off_chart(c, smeared, own, margin);
    std::printf("%s: %td faces, %zu with a corner over a seam; off their chart by > %.2f square: %zu (naive: %zu)\n",
                to_string(method), r.F.rows(), t.straddling_faces, margin, off, naive_off);
    EXPECT_GT(t.straddling_faces, 0u);
    EXPECT_EQ(off, 0u);
    EXPECT_GT(naive_off, 0u);
  }
}

// lat-long UVs of a unit sphere: u the longitude / 2 pi in [0, 1), v the colatitude / pi; a face over
// the seam (u jumping by more than 1/2) gets its small u's raised by 1, so each face is one chart's.
CornerValues latlong(const MatrixX3d& V, const MatrixX3i& F) {
  CornerValues uv(3 * F.rows(), 2);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    double u[3];
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d p = V.row(F(f, j)).normalized();
      u[j] = std::atan2(p.y(), p.x()) / (2 * M_PI);
      if (u[j] < 0) u[j] += 1;
      uv(3 * f + j, 1) = std::acos(std::clamp(p.z(), -1.0, 1.0)) / M_PI;
    }
    const double top = *std::max_element(u, u + 3);
    for (int j = 0; j < 3; ++j) uv(3 * f + j, 0) = top - u[j] > 0.5 ? u[j] + 1 : u[j];
  }
  return uv;
}

TEST(TransferCorners, IdentityMorphOfASeamedSphereReproducesItsUvs) {
  const TriangleMesh s = test::icosphere(3);
  const CornerValues uv = latlong(s.V, s.F);
  const std::vector<FeaturePair> pairs = {{0, 0, "a"}, {5, 5, "b"}, {17, 17, "c"}};
  const MorphResult r = morph(s.V, s.F, s.V, s.F, pairs);
  for (const std::vector<SurfacePoint>* on : {&r.on_source, &r.on_target}) {
    const MatrixX3d& P = on == &r.on_source ? r.source : r.target;
    const CornerTransfer t = transfer_corners(s.V, s.F, uv, r.F, *on);
    double worst = 0, widest = 0;
    for (Eigen::Index m = 0; m < r.F.rows(); ++m) {
      double lo = 2, hi = -1;
      bool polar = false;  // near the poles longitude means little: such faces are skipped
      for (int j = 0; j < 3; ++j) polar = polar || std::abs(P.row(r.F(m, j)).normalized().z()) > 0.9;
      if (polar) continue;
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d p = P.row(r.F(m, j)).normalized();
        double u = std::atan2(p.y(), p.x()) / (2 * M_PI);
        const double got = t.values(3 * m + j, 0);
        u += std::round(got - u);  // the chart may hold it one turn up
        worst = std::max(worst, std::abs(got - u));
        lo = std::min(lo, got), hi = std::max(hi, got);
      }
      widest = std::max(widest, hi - lo);
    }
    std::printf(
        "identity morph, %s: %td faces, %zu with a corner over the seam; worst u error %.4f, widest u span %.4f\n",
        on == &r.on_source ? "source" : "target", r.F.rows(), t.straddling_faces, worst, widest);
    EXPECT_LT(worst, 0.02);             // flat faces of a level-3 icosphere interpolate longitude to about this
    EXPECT_LT(widest, 0.1);             // a face across the seam would span almost 1
    EXPECT_GT(t.straddling_faces, 0u);  // and some do lie across it
  }
}

// The square [-1, 1] x [0, 1] in the plane z = 0 as a 2n x n grid, cut along x = 0 into two UV
// islands the way Smart UV Project lays the sides of a cube's edge: the left one as it is, the right
// one mirrored in u and v and stacked above it with a `gap`, so the cut's two images lie on one line,
// end to end, and a point of the cut near y = 1 is only a small jump from its twin.
struct MirroredIslands {
  MatrixX3d V;
  MatrixX3i F;
  CornerValues uv;
};

MirroredIslands mirrored_islands(int n, double gap) {
  MirroredIslands m;
  const int columns = 2 * n + 1;
  m.V.resize(columns * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i < columns; ++i) m.V.row(j * columns + i) << -1.0 + double(i) / n, double(j) / n, 0.0;
  m.F.resize(4 * n * n, 3);
  m.uv.resize(3 * m.F.rows(), 2);
  Eigen::Index f = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < 2 * n; ++i) {
      const int a = j * columns + i, b = a + 1, c = a + columns + 1, d = a + columns;
      for (const std::array<int, 3>& face : {std::array<int, 3>{a, b, c}, std::array<int, 3>{a, c, d}}) {
        m.F.row(f) << face[0], face[1], face[2];
        for (int k = 0; k < 3; ++k) {
          const double x = m.V(face[k], 0), y = m.V(face[k], 1);
          if (i < n)
            m.uv.row(3 * f + k) << x, y;
          else
            m.uv.row(3 * f + k) << -x, 2 + gap - y;
        }
        ++f;
      }
    }
  return m;
}

// The face of the planar grid that holds (x, y), with its barycentric coordinates.
SurfacePoint on_grid(const MirroredIslands& m, double x, double y) {
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector2d a = m.V.row(m.F(f, 0)).head<2>(), b = m.V.row(m.F(f, 1)).head<2>(),
                          c = m.V.row(m.F(f, 2)).head<2>();
    const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    const Eigen::Vector2d p(x, y);
    const double wb = ((p - a).x() * (c - a).y() - (p - a).y() * (c - a).x()) / area,
                 wc = ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x()) / area;
    if (wb >= 0 && wc >= 0 && wb + wc <= 1) return {static_cast<int>(f), Eigen::Vector3d(1 - wb - wc, wb, wc)};
  }
  return {};
}

TEST(TransferCorners, AFaceJustOverAMirroredSeamStaysInOneIsland) {
  // The cut's twin points near y = 1 are 2 (1 - y) + gap apart in v: under half a grid edge (0.05)
  // for y > 0.98, so only the distance from the reference face's chart tells it is a seam.
  const MirroredIslands m = mirrored_islands(10, 0.008);
  // One small metamesh face, mostly left of the cut, one corner a hair over it.
  const std::vector<SurfacePoint> on = {on_grid(m, -0.006, 0.984), on_grid(m, 1e-5, 0.992), on_grid(m, -0.006, 0.992)};
  for (const SurfacePoint& p : on) ASSERT_GE(p.face, 0);
  const MatrixX3i M = (MatrixX3i(1, 3) << 0, 1, 2).finished();
  const CornerTransfer t = transfer_corners(m.V, m.F, m.uv, M, on);
  EXPECT_EQ(t.charts, 2);
  // In the left island the face's UVs are its positions: UV edges as long as its 3D edges.
  double uv_edge = 0, edge = 0;
  for (int j = 0; j < 3; ++j) {
    uv_edge = std::max(uv_edge, (t.values.row(j) - t.values.row((j + 1) % 3)).norm());
    edge = std::max(edge, (interpolate_positions(m.V, m.F, {on[j]}) - interpolate_positions(m.V, m.F, {on[(j + 1) % 3]}))
                              .norm());
  }
  const double naive_edge = (naive(m.F, m.uv, M, on).row(1) - naive(m.F, m.uv, M, on).row(2)).norm();
  std::printf("mirrored islands: UV edge %.4f per 3D edge %.4f (the corner over the cut in its own island: %.4f)\n",
              uv_edge, edge, naive_edge);
  EXPECT_EQ(t.straddling_faces, 1u);
  EXPECT_LT(uv_edge, 1.01 * edge);
  EXPECT_GT(naive_edge, 2 * edge);  // the corner's own island is where the check bites
}

TEST(TransferCorners, WrongSizesAreOneClearError) {
  const UvCube c = uv_cube();
  std::vector<SurfacePoint> on(8, SurfacePoint{0, Eigen::Vector3d(1, 0, 0)});
  EXPECT_THROW(transfer_corners(c.V, c.F, c.uv.topRows(30), c.F, on), Error);
  on[3].face = 99;
  EXPECT_THROW(transfer_corners(c.V, c.F, c.uv, c.F, on), Error);
}

}  // namespace
}  // namespace meshmorph
