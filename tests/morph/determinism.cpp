// Determinism (issue 12): the same morph twice gives the same faces and bit-identical positions, on
// the default path (the thesis method), with the metamesh's parallel refinement.

#include <gtest/gtest.h>

#include <cstring>

#include "meshmorph/morph/morph.h"
#include "support/mesh_factory.h"

namespace meshmorph {
namespace {

template <typename Matrix>
bool same_bytes(const Matrix& a, const Matrix& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(typename Matrix::Scalar) * static_cast<std::size_t>(a.size())) == 0;
}

TEST(Determinism, TheSameMorphTwiceIsBitIdentical) {
  const TriangleMesh cow = test::load_real_mesh("cow"), tri = test::load_real_mesh("triceratops");
  const std::vector<FeaturePair> pairs{{0, 0, "a"}, {1000, 1000, "b"}, {2000, 2000, "c"}};
  MorphOptions options;
  options.method = MorphMethod::kThesis;
  const MorphResult first = morph(cow.V, cow.F, tri.V, tri.F, pairs, options);
  const MorphResult second = morph(cow.V, cow.F, tri.V, tri.F, pairs, options);
  EXPECT_TRUE(same_bytes(first.F, second.F));
  EXPECT_TRUE(same_bytes(first.source, second.source));
  EXPECT_TRUE(same_bytes(first.target, second.target));
  EXPECT_EQ(to_json(first.report)["metamesh"], to_json(second.report)["metamesh"]);
}

}  // namespace
}  // namespace meshmorph
