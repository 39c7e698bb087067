#include "meshmorph/parameterize/distortion.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "detail/triangle_angles.h"

namespace meshmorph {
namespace {

using detail::angle_at;

using Vec3 = Eigen::Vector3d;

double area(const Vec3& a, const Vec3& b, const Vec3& c) { return 0.5 * (b - a).cross(c - a).norm(); }

Vec3 lifted(const Eigen::Ref<const MatrixX2d>& uv, int i) { return Vec3(uv(i, 0), uv(i, 1), 0.0); }

// Per-face areas normalized by their total.
template <typename Point>
std::vector<double> area_shares(const FacesRef& F, Point point) {
  std::vector<double> share(static_cast<std::size_t>(F.rows()));
  double total = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    share[f] = area(point(F(f, 0)), point(F(f, 1)), point(F(f, 2)));
    total += share[f];
  }
  for (double& s : share) s /= total;
  return share;
}

}  // namespace

DiskDistortion disk_distortion(const VerticesRef& V, const FacesRef& F, const Eigen::Ref<const MatrixX2d>& uv) {
  auto p = [&](int i) -> Vec3 { return V.row(i).transpose(); };
  auto q = [&](int i) { return lifted(uv, i); };
  DiskDistortion d;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int i = F(f, k), j = F(f, (k + 1) % 3), l = F(f, (k + 2) % 3);
      const double mesh_angle = angle_at(p(i), p(j), p(l)), param_angle = angle_at(q(i), q(j), q(l));
      d.angle += std::pow((mesh_angle - param_angle) / param_angle, 2);
    }
  const auto mesh_share = area_shares(F, p), param_share = area_shares(F, q);
  for (std::size_t f = 0; f < mesh_share.size(); ++f) d.area += std::pow(mesh_share[f] - param_share[f], 2);

  // Edge length ratios per vertex: every directed edge i->j once, from the faces.
  const std::size_t n = static_cast<std::size_t>(V.rows());
  std::vector<double> mesh_sum(n, 0), param_sum(n, 0);
  std::vector<std::array<int, 2>> edges;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) edges.push_back({F(f, k), F(f, (k + 1) % 3)});
  // Boundary edges appear in one direction only; add the missing direction so each vertex sees all its edges.
  std::vector<std::array<int, 2>> reversed;
  {
    std::vector<std::array<int, 2>> sorted = edges;
    std::sort(sorted.begin(), sorted.end());
    for (const auto& e : edges)
      if (!std::binary_search(sorted.begin(), sorted.end(), std::array<int, 2>{e[1], e[0]}))
        reversed.push_back({e[1], e[0]});
  }
  edges.insert(edges.end(), reversed.begin(), reversed.end());
  for (const auto& [i, j] : edges) {
    mesh_sum[i] += (p(i) - p(j)).norm();
    param_sum[i] += (q(i) - q(j)).norm();
  }
  for (const auto& [i, j] : edges)
    d.length += std::pow((p(i) - p(j)).norm() / mesh_sum[i] - (q(i) - q(j)).norm() / param_sum[i], 2);
  return d;
}

SphereDistortion sphere_distortion(const VerticesRef& V, const FacesRef& F, const VerticesRef& S) {
  auto p = [&](int i) -> Vec3 { return V.row(i).transpose(); };
  auto s = [&](int i) -> Vec3 { return S.row(i).transpose(); };
  SphereDistortion d;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int i = F(f, k), j = F(f, (k + 1) % 3), l = F(f, (k + 2) % 3);
      d.angle += std::abs(angle_at(p(i), p(j), p(l)) - angle_at(s(i), s(j), s(l)));
    }
  d.angle /= 3.0 * static_cast<double>(F.rows());
  const auto mesh_share = area_shares(F, p), sphere_share = area_shares(F, s);
  for (std::size_t f = 0; f < mesh_share.size(); ++f) d.area += std::abs(mesh_share[f] - sphere_share[f]);
  return d;
}

}  // namespace meshmorph
