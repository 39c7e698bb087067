#pragma once

#include <Eigen/Core>
#include <vector>

#include "meshmorph/metamesh/locate_points.h"
#include "meshmorph/types.h"

namespace meshmorph {

// Per-corner attributes (UVs, colours): row 3 f + j is corner j of face f, one column per component.
using CornerValues = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using CornerValuesRef = Eigen::Ref<const CornerValues>;

struct CornerTransfer {
  CornerValues values;              // 3 #M by k: the metamesh's corners, row 3 m + j for corner j of face m
  std::vector<int> reference_face;  // per metamesh face, the input face whose chart all its corners are in
  int charts = 0;                   // of the input: faces joined across edges where the values agree
  // metamesh faces with a corner over a seam from the reference face, so expressed by the affine
  // extension of a face on the reference face's side
  std::size_t straddling_faces = 0;
};

// Carries an input's per-corner attribute onto a metamesh that lies on it (morph()'s on_source or
// on_target). Two input faces continue each other across an edge whose two ends have the same values
// on both sides (within `tolerance`, per component); a UV seam or a colour edge is one where they
// differ. Each metamesh face gets a reference input face, the one its corners and centre lie closest
// to, and all three corners are expressed in that face's chart, walked locally (two steps across
// edges that are no seam, so a seam inside one UV island counts too): a corner on a face reached takes
// that face's interpolated value, any other the affine extension of the nearest face reached, unless
// its own face's value is as close to that as curvature could put it over its distance from the faces
// reached (and within half an input edge's span): curvature, not a seam. So a
// metamesh face across a seam keeps a triangle of one chart instead of one stretched across the atlas.
// @param[in] V, F   the input mesh (the faces given to morph())
// @param[in] A      3 #F by k values per input corner
// @param[in] M      #M by 3 metamesh faces
// @param[in] on     per metamesh vertex, its face of F and barycentric coordinates
// @throws Error when the sizes disagree or a point's face is out of range
CornerTransfer transfer_corners(const VerticesRef& V, const FacesRef& F, const CornerValuesRef& A, const FacesRef& M,
                                const std::vector<SurfacePoint>& on, double tolerance = 1e-6);

}  // namespace meshmorph
