#pragma once
// Meshes the tests build themselves (every one small and exactly known), broken variants for the
// bad-input tests, and helpers for comparing connectivity and for files on disk.

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "meshmorph/types.h"
#include "meshmorph/warp/align_features.h"

namespace meshmorph::test {

// Unit icosphere: the icosahedron, `level` times 1-to-4 subdivided and projected onto the sphere.
// 10 * 4^level + 2 vertices, faces counter-clockwise seen from outside.
TriangleMesh icosphere(int level);

// An icosphere stretched to an ellipsoid with semi-axes (3, 2, 1) and bent so that it is symmetric
// along no axis: distinct principal variances and non-zero third moments, so that its principal
// frame (axes and signs) is well defined.
TriangleMesh bumpy_ellipsoid(int level);

// Torus of revolution around z: `major` segments around the axis, `minor` around the tube.
TriangleMesh uv_torus(int major = 24, int minor = 12, double R = 1.0, double r = 0.35);

// (n+1)^2 vertices on a grid over [-1, 1]^2, lifted to a gentle asymmetric bump; 2 n^2 triangles,
// counter-clockwise seen from +z. One boundary loop.
TriangleMesh disk_grid(int n);

// A planar annulus (radii 0.5 to 1) with `rings` bands of `segments` quads, triangulated: a sphere
// with two holes (genus 0, two boundary loops).
TriangleMesh annulus(int rings = 4, int segments = 24);

// Two disjoint icospheres of the given level, the second one shifted by 3 along x.
TriangleMesh two_icospheres(int level);

// An icosphere of the given level with one extra triangle (a fin, on a new vertex) on the edge of
// face 0 between its first two corners: that edge then has three faces.
TriangleMesh non_manifold_edge(int level = 1);

// An icosphere of the given level with face 0 reversed (its three edges are then walked the same
// way by both of their faces).
TriangleMesh flipped_face(int level = 1);

// An icosphere of the given level whose vertex 0 has `value` (NaN by default) as x coordinate.
TriangleMesh non_finite_vertex(int level = 1, double value = std::numeric_limits<double>::quiet_NaN());

// Two meshes concatenated (the faces of `b` shifted past the vertices of `a`).
TriangleMesh concatenate(const TriangleMesh& a, const TriangleMesh& b);

// Drops vertices that no face uses and renumbers the faces (order kept).
TriangleMesh compact(const VerticesRef& V, const FacesRef& F);

// Number of distinct vertices the faces refer to.
std::size_t used_vertex_count(const FacesRef& F);

// Each triangle rotated so its smallest index comes first (orientation kept), the list sorted: two
// face lists describe the same oriented connectivity exactly when their canonical sets are equal.
using Triangle = std::array<int, 3>;
std::vector<Triangle> canonical_faces(const FacesRef& F);

// A proper rotation (det +1) drawn from the seed, uniformly over SO(3).
Eigen::Matrix3d random_rotation(std::uint32_t seed);

// V -> scale * V * R^T + t, for a random rotation R, scale in [0.2, 5] and translation within
// [-10, 10]^3, all drawn from the seed.
MatrixX3d random_similarity(const VerticesRef& V, std::uint32_t seed);

// A fresh folder under the system temporary folder, removed with everything inside on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  // The path of `name` inside the folder (the file is not created).
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

void write_text(const std::string& path, const std::string& contents);
std::string read_text(const std::string& path);

// The folder of the real libcgal-demo meshes (MESHMORPH_DATA_DIR of the build).
std::string data_dir();
// data_dir()/name.off; throws std::runtime_error (so the test fails, never skips) with a hint to run
// tools/setup.sh when the folder or the file is missing.
std::string real_mesh_path(const std::string& name);
// read_mesh of real_mesh_path(name).
TriangleMesh load_real_mesh(const std::string& name);

// The demo's feature pairs, those of examples/cow_triceratops.json (cow.off -> triceratops.off).
std::vector<FeaturePair> cow_triceratops_pairs();

}  // namespace meshmorph::test
