#include "meshmorph/measure/fidelity.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "detail/parallel_for.h"
#include "detail/triangle_angles.h"
#include "meshmorph/error.h"
#include "meshmorph/metamesh/surface_distance.h"

namespace meshmorph {
namespace {

using Vec3 = Eigen::Vector3d;

void require_mesh(const VerticesRef& V, const FacesRef& F, const char* which) {
  MESHMORPH_REQUIRE(F.rows() > 0, InvalidMeshError, "cannot measure fidelity: the ", which, " has no faces");
  MESHMORPH_REQUIRE(F.minCoeff() >= 0 && F.maxCoeff() < V.rows(), InvalidMeshError,
                    "cannot measure fidelity: a face of the ", which, " refers to a vertex it does not have (",
                    V.rows(), " vertices)");
}

Vec3 corner(const VerticesRef& V, const FacesRef& F, Eigen::Index f, int k) { return V.row(F(f, k)).transpose(); }

Vec3 doubled_area_vector(const VerticesRef& V, const FacesRef& F, Eigen::Index f) {
  const Vec3 a = corner(V, F, f, 0);
  return (corner(V, F, f, 1) - a).cross(corner(V, F, f, 2) - a);
}

// Zero area up to rounding, relative to the face's own size so that the test does not depend on units.
bool is_degenerate(const VerticesRef& V, const FacesRef& F, Eigen::Index f) {
  const Vec3 a = corner(V, F, f, 0), b = corner(V, F, f, 1), c = corner(V, F, f, 2);
  const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return (b - a).cross(c - a).norm() <= 1e-12 * longest;
}

// A uniform double in [0, 1) from the top 53 bits: std::uniform_real_distribution is not specified
// bit for bit, mt19937_64 is, so the samples are the same with every standard library.
double unit_random(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// All vertices, then `count` points uniform by area: a face drawn in proportion to its area, then a point
// uniform on it (the square root spreads the first coordinate so that density is even, not crowded at a).
MatrixX3d surface_samples(const VerticesRef& V, const FacesRef& F, std::size_t count, std::uint64_t seed) {
  std::vector<double> cumulative(static_cast<std::size_t>(F.rows()));
  double total = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    total += doubled_area_vector(V, F, f).norm();
    cumulative[static_cast<std::size_t>(f)] = total;
  }
  MatrixX3d S(V.rows() + static_cast<Eigen::Index>(count), 3);
  S.topRows(V.rows()) = V;
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < count; ++i) {
    const double pick = unit_random(rng) * total;
    const auto f = static_cast<Eigen::Index>(std::min<std::ptrdiff_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(), F.rows() - 1));
    const double r = std::sqrt(unit_random(rng)), s = unit_random(rng);
    const Vec3 p = (1 - r) * corner(V, F, f, 0) + r * (1 - s) * corner(V, F, f, 1) + r * s * corner(V, F, f, 2);
    S.row(V.rows() + static_cast<Eigen::Index>(i)) = p.transpose();
  }
  return S;
}

// Distances of every sample to the surface; each slot is written by one iteration, so the values do not
// depend on how the loop is split over threads.
std::vector<double> distances(const MatrixX3d& samples, const SurfaceDistanceField& surface) {
  std::vector<double> d(static_cast<std::size_t>(samples.rows()));
  detail::parallel_for(d.size(),
                       [&](std::size_t i) { d[i] = surface(samples.row(static_cast<Eigen::Index>(i)).transpose()); });
  return d;
}

std::size_t min_angle_bin(const VerticesRef& V, const FacesRef& F, Eigen::Index f) {
  const Vec3 a = corner(V, F, f, 0), b = corner(V, F, f, 1), c = corner(V, F, f, 2);
  const double smallest =
      std::min({detail::angle_at(a, b, c), detail::angle_at(b, c, a), detail::angle_at(c, a, b)}) * 180.0 / M_PI;
  std::size_t bin = 0;
  while (bin + 1 < kMinAngleBinEdges.size() && smallest >= kMinAngleBinEdges[bin + 1]) ++bin;
  return bin;
}

}  // namespace

Fidelity measure_fidelity(const VerticesRef& Vm, const FacesRef& Fm, const VerticesRef& Vin, const FacesRef& Fin,
                          const FidelityOptions& options) {
  require_mesh(Vm, Fm, "metamesh");
  require_mesh(Vin, Fin, "input");
  const double diagonal = (Vin.colwise().maxCoeff() - Vin.colwise().minCoeff()).norm();
  MESHMORPH_REQUIRE(diagonal > 0, InvalidMeshError,
                    "cannot measure fidelity: the input's bounding box is a single point, so there is no unit");

  Fidelity out;
  out.metamesh_faces = static_cast<std::size_t>(Fm.rows());
  const SurfaceDistanceField to_input(Vin, Fin), to_metamesh(Vm, Fm);

  // Two streams from one seed, so that the two surfaces do not draw the same sequence.
  const MatrixX3d on_metamesh = surface_samples(Vm, Fm, options.samples, options.seed);
  const MatrixX3d on_input = surface_samples(Vin, Fin, options.samples, options.seed ^ 0x9E3779B97F4A7C15ull);
  out.metamesh_samples = static_cast<std::size_t>(on_metamesh.rows());
  out.input_samples = static_cast<std::size_t>(on_input.rows());
  double sum = 0, largest = 0;
  for (const double d : distances(on_metamesh, to_input)) {
    largest = std::max(largest, d);
    sum += d;
  }
  out.metamesh_to_input_percent = 100.0 * largest / diagonal;
  largest = 0;
  for (const double d : distances(on_input, to_metamesh)) {
    largest = std::max(largest, d);
    sum += d;
  }
  out.input_to_metamesh_percent = 100.0 * largest / diagonal;
  out.hausdorff_percent = std::max(out.metamesh_to_input_percent, out.input_to_metamesh_percent);
  out.mean_percent = 100.0 * sum / static_cast<double>(out.metamesh_samples + out.input_samples) / diagonal;

  // 1 facing against, 0 facing along, 2 degenerate: one slot per face, counted in order afterwards.
  std::vector<unsigned char> facing(out.metamesh_faces);
  detail::parallel_for(facing.size(), [&](std::size_t i) {
    const auto f = static_cast<Eigen::Index>(i);
    if (is_degenerate(Vm, Fm, f)) {
      facing[i] = 2;
      return;
    }
    const Vec3 centroid = (corner(Vm, Fm, f, 0) + corner(Vm, Fm, f, 1) + corner(Vm, Fm, f, 2)) / 3.0;
    const int g = to_input.closest(centroid).face;
    facing[i] = doubled_area_vector(Vm, Fm, f).dot(doubled_area_vector(Vin, Fin, g)) < 0 ? 1 : 0;
  });
  out.facing_against = static_cast<std::size_t>(std::count(facing.begin(), facing.end(), 1));
  out.degenerate_faces = static_cast<std::size_t>(std::count(facing.begin(), facing.end(), 2));

  double area_m = 0, area_in = 0;
  for (Eigen::Index f = 0; f < Fm.rows(); ++f) {
    area_m += doubled_area_vector(Vm, Fm, f).norm();
    ++out.min_angle_histogram[min_angle_bin(Vm, Fm, f)];
  }
  for (Eigen::Index f = 0; f < Fin.rows(); ++f) area_in += doubled_area_vector(Vin, Fin, f).norm();
  out.area_ratio = area_in > 0 ? area_m / area_in : 0.0;
  return out;
}

}  // namespace meshmorph
