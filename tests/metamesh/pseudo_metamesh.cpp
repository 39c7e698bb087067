// Tests of meshmorph/metamesh/pseudo_metamesh.h: the metamesh of two real aligned sphere maps is a
// valid closed genus-0 mesh in both shapes, reproduces the target's vertices exactly, holds at most one
// source vertex per face, and stays near N_source + N_target vertices.

#include "meshmorph/metamesh/pseudo_metamesh.h"

#include <gtest/gtest.h>

#include "meshmorph/parameterize/sphere_map.h"
#include "meshmorph/parameterize/sphere_validity.h"
#include "meshmorph/validate/validate_mesh.h"
#include "meshmorph/warp/align_features.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

TEST(PseudoMetamesh, CowToTriceratopsIsAValidMeshInBothShapes) {
  const TriangleMesh cow = test::load_real_mesh("cow"), tri = test::load_real_mesh("triceratops");
  const SphereMap cow_map = map_to_sphere(cow.V, cow.F), tri_map = map_to_sphere(tri.V, tri.F);
  const std::vector<FeaturePair> pairs = {{1156, 409, "snout"}, {2334, 2148, "tail"}, {2125, 1366, "foot"},
                                          {771, 1239, "foot"},  {2255, 1342, "foot"}, {901, 1263, "foot"},
                                          {1294, 1181, "horn"}};
  const AlignResult aligned = align_features(cow_map.S, cow.F, tri_map.S, tri.F, WarpDomain::kSphere, pairs);
  const PseudoMetamesh mm =
      build_pseudo_metamesh(cow.V, cow.F, aligned.source, tri.V, tri.F, aligned.target, WarpDomain::kSphere);

  for (const MatrixX3d* shape : {&mm.source, &mm.target}) {
    const MeshReport report = validate_mesh(*shape, mm.F);
    EXPECT_TRUE(report.manifold);
    EXPECT_TRUE(report.consistently_oriented);
    EXPECT_EQ(report.euler_characteristic, 2);
    EXPECT_EQ(report.degenerate_faces, 0u);
  }
  EXPECT_TRUE(check_sphere_embedding(mm.param, mm.F).valid());
  // The target's own vertices come first and keep their positions: at t = 1 the target is reproduced.
  EXPECT_EQ((mm.target.topRows(tri.V.rows()) - tri.V).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(mm.crowded_faces, 0u);
  EXPECT_LE(mm.param.rows(), cow.V.rows() + tri.V.rows());
  EXPECT_GT(mm.red_splits, 0u);
  // Each pair's source vertex sits, at t = 0, where the metamesh vertex of the target feature is.
  for (const FeaturePair& p : pairs) {
    const Eigen::RowVector3d at_source = mm.source.row(p.target);  // target vertices keep their index
    EXPECT_LT((at_source - cow.V.row(p.source)).norm(), 1e-9) << p.name;
  }
}

}  // namespace
}  // namespace meshmorph
