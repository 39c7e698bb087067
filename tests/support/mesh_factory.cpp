#include "support/mesh_factory.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <unistd.h>

#include "meshmorph/io/read_mesh.h"

namespace meshmorph::test {
namespace {

TriangleMesh from_lists(const std::vector<Eigen::Vector3d>& points, const std::vector<Triangle>& triangles) {
  TriangleMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) mesh.V.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  mesh.F.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) mesh.F(static_cast<Eigen::Index>(f), k) = triangles[f][k];
  return mesh;
}

}  // namespace

TriangleMesh icosphere(int level) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : points) p.normalize();
  std::vector<Triangle> triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                     {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                     {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                     {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> midpoint;
    auto middle = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto found = midpoint.find(key);
      if (found != midpoint.end()) return found->second;
      points.push_back((points[a] + points[b]).normalized());
      const int index = static_cast<int>(points.size()) - 1;
      midpoint.emplace(key, index);
      return index;
    };
    std::vector<Triangle> finer;
    finer.reserve(4 * triangles.size());
    for (const auto& [a, b, c] : triangles) {
      const int ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      finer.push_back({a, ab, ca});
      finer.push_back({b, bc, ab});
      finer.push_back({c, ca, bc});
      finer.push_back({ab, bc, ca});
    }
    triangles = std::move(finer);
  }
  return from_lists(points, triangles);
}

TriangleMesh bumpy_ellipsoid(int level) {
  TriangleMesh mesh = icosphere(level);
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    const double x = mesh.V(i, 0), y = mesh.V(i, 1), z = mesh.V(i, 2);
    // Stretch, then bend: each axis gets a quadratic term, so no axis is a mirror axis.
    mesh.V.row(i) << 3.0 * x + 0.4 * y * y, 2.0 * y + 0.3 * z * z + 0.2 * x, z + 0.25 * x * x;
  }
  return mesh;
}

TriangleMesh uv_torus(int major, int minor, double R, double r) {
  std::vector<Eigen::Vector3d> points;
  std::vector<Triangle> triangles;
  const double pi = std::acos(-1.0);
  for (int i = 0; i < major; ++i) {
    const double u = 2 * pi * i / major;
    for (int j = 0; j < minor; ++j) {
      const double v = 2 * pi * j / minor;
      points.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  }
  auto index = [&](int i, int j) { return (i % major) * minor + (j % minor); };
  for (int i = 0; i < major; ++i) {
    for (int j = 0; j < minor; ++j) {
      const int a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
      triangles.push_back({a, b, c});
      triangles.push_back({a, c, d});
    }
  }
  return from_lists(points, triangles);
}

TriangleMesh disk_grid(int n) {
  std::vector<Eigen::Vector3d> points;
  std::vector<Triangle> triangles;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = -1.0 + 2.0 * i / n, y = -1.0 + 2.0 * j / n;
      points.emplace_back(x, y, 0.3 * std::exp(-(x - 0.3) * (x - 0.3) - 2 * y * y) + 0.05 * x * y);
    }
  }
  auto index = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
      triangles.push_back({a, b, c});
      triangles.push_back({a, c, d});
    }
  }
  return from_lists(points, triangles);
}

TriangleMesh annulus(int rings, int segments) {
  std::vector<Eigen::Vector3d> points;
  std::vector<Triangle> triangles;
  const double pi = std::acos(-1.0);
  for (int k = 0; k <= rings; ++k) {
    const double radius = 0.5 + 0.5 * k / rings;
    for (int s = 0; s < segments; ++s) {
      const double angle = 2 * pi * s / segments;
      points.emplace_back(radius * std::cos(angle), radius * std::sin(angle), 0.0);
    }
  }
  auto index = [segments](int k, int s) { return k * segments + s % segments; };
  for (int k = 0; k < rings; ++k) {
    for (int s = 0; s < segments; ++s) {
      const int a = index(k, s), b = index(k, s + 1), c = index(k + 1, s + 1), d = index(k + 1, s);
      triangles.push_back({a, c, b});  // counter-clockwise seen from +z
      triangles.push_back({a, d, c});
    }
  }
  return from_lists(points, triangles);
}

TriangleMesh concatenate(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh out;
  out.V.resize(a.V.rows() + b.V.rows(), 3);
  out.V << a.V, b.V;
  out.F.resize(a.F.rows() + b.F.rows(), 3);
  out.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return out;
}

TriangleMesh two_icospheres(int level) {
  TriangleMesh second = icosphere(level);
  second.V.col(0).array() += 3.0;
  return concatenate(icosphere(level), second);
}

TriangleMesh non_manifold_edge(int level) {
  TriangleMesh sphere = icosphere(level);
  const int a = sphere.F(0, 0), b = sphere.F(0, 1);
  TriangleMesh out;
  out.V.resize(sphere.V.rows() + 1, 3);
  out.V << sphere.V, 1.5 * (sphere.V.row(a) + sphere.V.row(b)) / 2.0;
  out.F.resize(sphere.F.rows() + 1, 3);
  out.F << sphere.F, Eigen::RowVector3i(a, b, static_cast<int>(sphere.V.rows()));
  return out;
}

TriangleMesh flipped_face(int level) {
  TriangleMesh mesh = icosphere(level);
  std::swap(mesh.F(0, 1), mesh.F(0, 2));
  return mesh;
}

TriangleMesh non_finite_vertex(int level, double value) {
  TriangleMesh mesh = icosphere(level);
  mesh.V(0, 0) = value;
  return mesh;
}

TriangleMesh compact(const VerticesRef& V, const FacesRef& F) {
  std::vector<int> new_index(static_cast<std::size_t>(V.rows()), -1);
  std::vector<int> order;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) new_index.at(static_cast<std::size_t>(F(f, k))) = 0;
  for (std::size_t i = 0; i < new_index.size(); ++i)
    if (new_index[i] == 0) {
      new_index[i] = static_cast<int>(order.size());
      order.push_back(static_cast<int>(i));
    }
  TriangleMesh out;
  out.V.resize(static_cast<Eigen::Index>(order.size()), 3);
  for (std::size_t i = 0; i < order.size(); ++i) out.V.row(static_cast<Eigen::Index>(i)) = V.row(order[i]);
  out.F.resize(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) out.F(f, k) = new_index[static_cast<std::size_t>(F(f, k))];
  return out;
}

std::size_t used_vertex_count(const FacesRef& F) {
  std::vector<int> corners(F.data(), F.data() + F.size());
  std::sort(corners.begin(), corners.end());
  return static_cast<std::size_t>(std::unique(corners.begin(), corners.end()) - corners.begin());
}

std::vector<Triangle> canonical_faces(const FacesRef& F) {
  std::vector<Triangle> faces;
  faces.reserve(static_cast<std::size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    Triangle t = {F(f, 0), F(f, 1), F(f, 2)};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    faces.push_back(t);
  }
  std::sort(faces.begin(), faces.end());
  return faces;
}

Eigen::Matrix3d random_rotation(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized().toRotationMatrix();
}

MatrixX3d random_similarity(const VerticesRef& V, std::uint32_t seed) {
  const Eigen::Matrix3d R = random_rotation(seed);
  std::mt19937 rng(seed + 1);
  const double scale = std::exp(std::uniform_real_distribution<double>(std::log(0.2), std::log(5.0))(rng));
  std::uniform_real_distribution<double> shift(-10.0, 10.0);
  const Eigen::RowVector3d t(shift(rng), shift(rng), shift(rng));
  return ((scale * V * R.transpose()).rowwise() + t).eval();
}

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  const auto base = std::filesystem::temp_directory_path();
  for (;;) {
    path_ = base / ("meshmorph_tests_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    if (std::filesystem::create_directory(path_)) break;
  }
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

void write_text(const std::string& path, const std::string& contents) {
  std::ofstream out(path, std::ios::binary);
  out << contents;
  if (!out) throw std::runtime_error("cannot write the test file " + path);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read the test file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string data_dir() { return MESHMORPH_DATA_DIR; }

std::string real_mesh_path(const std::string& name) {
  const std::filesystem::path folder(data_dir());
  if (!std::filesystem::is_directory(folder))
    throw std::runtime_error("the real test meshes are missing: no folder " + folder.string() +
                             " (run tools/setup.sh to lay them out)");
  const auto path = folder / (name + ".off");
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error("the real test mesh " + path.string() + " is missing (run tools/setup.sh)");
  return path.string();
}

TriangleMesh load_real_mesh(const std::string& name) { return read_mesh(real_mesh_path(name)).mesh; }

std::vector<FeaturePair> cow_triceratops_pairs() {
  return {{1156, 409, "snout"},           {2334, 2148, "tail"},          {2125, 1366, "front right foot"},
          {771, 1239, "front left foot"}, {2255, 1342, "hind right foot"}, {901, 1263, "hind left foot"},
          {1294, 1181, "horn"}};
}

}  // namespace meshmorph::test
