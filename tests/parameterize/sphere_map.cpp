// Tests of meshmorph/parameterize/sphere_map.h and sphere_validity.h: every map of a real closed mesh
// is an embedding, checked by sign and coverage; the validity check itself catches folds.

#include "meshmorph/parameterize/sphere_map.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include "meshmorph/error.h"
#include "meshmorph/parameterize/sphere_validity.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

TEST(SphereValidity, IcosphereIsAnEmbeddingAndAFlipIsCaught) {
  const TriangleMesh ico = test::icosphere(2);
  const SphereValidity ok = check_sphere_embedding(ico.V, ico.F);
  EXPECT_TRUE(ok.valid());
  EXPECT_NEAR(ok.total_signed_area, 4 * M_PI, 1e-9);
  MatrixX3d moved = ico.V;
  moved.row(0) = -moved.row(0);  // drags one vertex across the sphere: its faces turn over
  const SphereValidity bad = check_sphere_embedding(moved, ico.F);
  EXPECT_FALSE(bad.valid());
  EXPECT_GT(bad.flipped_faces, 0u);
  MatrixX3i reversed = ico.F;
  reversed.col(1).swap(reversed.col(2));
  EXPECT_EQ(check_sphere_embedding(ico.V, reversed).flipped_faces, static_cast<std::size_t>(ico.F.rows()));
}

void expect_embedding(const TriangleMesh& mesh, const SphereMap& map, const std::string& name) {
  ASSERT_EQ(map.S.rows(), mesh.V.rows()) << name;
  for (Eigen::Index i = 0; i < map.S.rows(); ++i) ASSERT_NEAR(map.S.row(i).norm(), 1.0, 1e-12) << name;
  std::size_t not_positive = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = map.S.row(mesh.F(f, 0)), b = map.S.row(mesh.F(f, 1)), c = map.S.row(mesh.F(f, 2));
    if (!(a.cross(b).dot(c) > 0)) ++not_positive;
  }
  EXPECT_EQ(not_positive, 0u) << name;
  EXPECT_TRUE(map.validity.valid()) << name << ": " << map.route;
  EXPECT_FALSE(map.route.empty());
}

TEST(SphereMap, RealClosedMeshesMapWithoutFolds) {
  for (const char* name : {"cow", "triceratops", "hand", "cactus", "blobby"}) {
    const TriangleMesh mesh = test::load_real_mesh(name);
    const SphereMap map = map_to_sphere(mesh.V, mesh.F);
    expect_embedding(mesh, map, name);
    EXPECT_EQ(map.inserted_by_candidates + map.inserted_by_bisector,
              static_cast<std::size_t>(mesh.V.rows()) - map.coarse_vertices)
        << name;
  }
}

TEST(SphereMap, BothRoutesGiveEmbeddings) {
  const TriangleMesh mesh = test::load_real_mesh("homer");
  SphereMapOptions flatten;
  const SphereMap flattened = map_to_sphere(mesh.V, mesh.F, flatten);
  expect_embedding(mesh, flattened, "homer flattened");
  SphereMapOptions progressive;
  progressive.flattening_rounds = 0;  // forces the route from a tetrahedron
  const SphereMap from_tetrahedron = map_to_sphere(mesh.V, mesh.F, progressive);
  expect_embedding(mesh, from_tetrahedron, "homer progressive");
  EXPECT_EQ(from_tetrahedron.coarse_vertices, 4u);
  EXPECT_NE(from_tetrahedron.route.find("tetrahedron"), std::string::npos);
}

TEST(SphereMap, SmallMeshesAndTetrahedra) {
  const TriangleMesh ico = test::icosphere(1);
  expect_embedding(ico, map_to_sphere(ico.V, ico.F), "icosphere");
  const TriangleMesh bumpy = test::bumpy_ellipsoid(3);
  SphereMapOptions options;
  options.coarse_vertices = 20;
  expect_embedding(bumpy, map_to_sphere(bumpy.V, bumpy.F, options), "bumpy ellipsoid");
}

TEST(SphereMap, AlexaFoldsAreReportedNotHidden) {
  const TriangleMesh mesh = test::load_real_mesh("dino");
  SphereMapOptions alexa;
  alexa.method = SphereMethod::kAlexa;
  alexa.allow_folds = true;
  const SphereMap map = map_to_sphere(mesh.V, mesh.F, alexa);
  const SphereValidity recount = check_sphere_embedding(map.S, mesh.F);
  EXPECT_EQ(map.validity.flipped_faces, recount.flipped_faces);
  if (!map.validity.valid()) {
    alexa.allow_folds = false;
    EXPECT_THROW(map_to_sphere(mesh.V, mesh.F, alexa), Error);
  }
}

TEST(SphereMap, RejectsOtherTopologies) {
  const TriangleMesh torus = test::uv_torus();
  EXPECT_THROW(map_to_sphere(torus.V, torus.F), InvalidMeshError);
  const TriangleMesh grid = test::disk_grid(4);
  EXPECT_THROW(map_to_sphere(grid.V, grid.F), InvalidMeshError);
}

}  // namespace
}  // namespace meshmorph
