// Tests of meshmorph/metamesh/pseudo_metamesh.h: the metamesh of two real aligned sphere maps is a
// valid closed genus-0 mesh in both shapes, reproduces the target's vertices exactly, holds at most one
// source vertex per face, stays near N_source + N_target vertices, and its error-driven refinement
// brings the shape at t = 0 within the tolerance of the source.

#include "meshmorph/metamesh/pseudo_metamesh.h"

#include <gtest/gtest.h>

#include "meshmorph/metamesh/surface_distance.h"
#include "meshmorph/parameterize/sphere_map.h"
#include "meshmorph/parameterize/sphere_validity.h"
#include "meshmorph/validate/validate_mesh.h"
#include "meshmorph/warp/align_features.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

const std::vector<FeaturePair> kCowTriceratopsPairs = {{1156, 409, "snout"}, {2334, 2148, "tail"},
                                                      {2125, 1366, "foot"},  {771, 1239, "foot"},
                                                      {2255, 1342, "foot"},  {901, 1263, "foot"},
                                                      {1294, 1181, "horn"}};

// cow and triceratops with their sphere maps aligned on the pairs above, made once for all tests.
struct AlignedCowTriceratops {
  TriangleMesh cow = test::load_real_mesh("cow"), tri = test::load_real_mesh("triceratops");
  AlignResult aligned;
  AlignedCowTriceratops() {
    const SphereMap cow_map = map_to_sphere(cow.V, cow.F), tri_map = map_to_sphere(tri.V, tri.F);
    aligned = align_features(cow_map.S, cow.F, tri_map.S, tri.F, WarpDomain::kSphere, kCowTriceratopsPairs);
  }
  PseudoMetamesh metamesh(const MetameshOptions& options = {}) const {
    return build_pseudo_metamesh(cow.V, cow.F, aligned.source, tri.V, tri.F, aligned.target, WarpDomain::kSphere,
                                 options);
  }
};

const AlignedCowTriceratops& cow_triceratops() {
  static const AlignedCowTriceratops maps;
  return maps;
}

void expect_valid_sphere_in_both_shapes(const PseudoMetamesh& mm) {
  for (const MatrixX3d* shape : {&mm.source, &mm.target}) {
    const MeshReport report = validate_mesh(*shape, mm.F);
    EXPECT_TRUE(report.manifold);
    EXPECT_TRUE(report.consistently_oriented);
    EXPECT_EQ(report.euler_characteristic, 2);
    EXPECT_EQ(report.degenerate_faces, 0u);
  }
  EXPECT_TRUE(check_sphere_embedding(mm.param, mm.F).valid());
}

TEST(PseudoMetamesh, CowToTriceratopsIsAValidMeshInBothShapes) {
  const auto& [cow, tri, aligned] = cow_triceratops();
  const auto& pairs = kCowTriceratopsPairs;
  const PseudoMetamesh mm = cow_triceratops().metamesh();

  (void)aligned;
  expect_valid_sphere_in_both_shapes(mm);
  // The target's own vertices come first and keep their positions: at t = 1 the target is reproduced.
  EXPECT_EQ((mm.target.topRows(tri.V.rows()) - tri.V).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(mm.crowded_faces, 0u);
  // About as many vertices as both inputs (the thesis, Table VI.1: "in most of the cases" no more; the
  // maps since 2026-12-17 give 5,809 of their 5,736).
  EXPECT_LE(mm.param.rows(), 1.05 * static_cast<double>(cow.V.rows() + tri.V.rows()));
  EXPECT_GT(mm.red_splits, 0u);
  // Each pair's source vertex sits, at t = 0, where the metamesh vertex of the target feature is.
  for (const FeaturePair& p : pairs) {
    const Eigen::RowVector3d at_source = mm.source.row(p.target);  // target vertices keep their index
    EXPECT_LT((at_source - cow.V.row(p.source)).norm(), 1e-9) << p.name;
  }
}

// The thesis's construction alone leaves cow about 1 % away at t = 0 (faces cut across the source's
// detail); the refinement brings every sampled point within the tolerance, and t = 1 stays exact.
TEST(PseudoMetamesh, ErrorDrivenRefinementBringsTheSourceWithinTheTolerance) {
  const auto& maps = cow_triceratops();
  MetameshOptions thesis;
  thesis.max_error_percent = 0;
  const PseudoMetamesh plain = maps.metamesh(thesis);
  EXPECT_EQ(plain.inserted_vertices + plain.error_splits, 0u);
  EXPECT_GT(hausdorff_percent(plain.source, plain.F, maps.cow.V, maps.cow.F), 0.5);

  for (const double tolerance : {0.45, 0.25}) {
    MetameshOptions options;
    options.max_error_percent = tolerance;
    const PseudoMetamesh mm = maps.metamesh(options);
    SCOPED_TRACE(tolerance);
    expect_valid_sphere_in_both_shapes(mm);
    EXPECT_GT(mm.error_splits, 0u);
    EXPECT_GT(mm.inserted_vertices, 0u);
    EXPECT_EQ(mm.coarse_faces, 0u);
    EXPECT_LE(hausdorff_percent(mm.source, mm.F, maps.cow.V, maps.cow.F), tolerance + 1e-9);
    EXPECT_LT(hausdorff_percent(mm.target, mm.F, maps.tri.V, maps.tri.F), 1e-6);
    EXPECT_GT(mm.param.rows(), plain.param.rows());
  }
  // At the default tolerance the count stays near the thesis's bound (5,728 of 5,736 when written).
  const PseudoMetamesh by_default = maps.metamesh();
  EXPECT_LE(by_default.param.rows(), (maps.cow.V.rows() + maps.tri.V.rows()) * 21 / 20);
}

}  // namespace
}  // namespace meshmorph
