#include "meshmorph/parameterize/sphere_map.h"

#include <chrono>
#include <cmath>

#include "detail/cancel_check.h"
#include "detail/openmesh_mesh.h"
#include "meshmorph/error.h"
#include "meshmorph/normalize/normalize.h"
#include "meshmorph/simplify/simplify.h"
#include "meshmorph/validate/validate_mesh.h"
#include "parameterize/curvature_flattening.h"
#include "parameterize/vertex_insertion.h"

namespace meshmorph {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// A regular tetrahedron on the sphere for a 4-vertex mesh, oriented like its faces.
MatrixX3d embed_tetrahedron(const FacesRef& F) {
  MatrixX3d S(4, 3);
  S << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  S /= std::sqrt(3.0);
  if (!check_sphere_embedding(S, F).valid()) S.row(0).swap(S.row(1));  // the mirror image is the other orientation
  return S;
}

MatrixX3d alexa_relaxation(const MatrixX3d& Vn, const FacesRef& F, std::size_t sweeps) {
  const Eigen::Index n = Vn.rows();
  std::vector<std::vector<int>> ring(static_cast<std::size_t>(n));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ring[F(f, k)].push_back(F(f, (k + 1) % 3));  // each neighbour once
  MatrixX3d S = Vn.rowwise().normalized();
  MatrixX3d next(n, 3);
  for (std::size_t sweep = 0; sweep < sweeps; ++sweep) {
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
      for (const int j : ring[i]) sum += S.row(j);
      next.row(i) = sum.normalized();
    }
    // Without re-centring the relaxation drifts to one point; Alexa anchors it the same way.
    next.rowwise() -= next.colwise().mean();
    S = next.rowwise().normalized();
  }
  return S;
}

// Simplifies an already simplified mesh further and folds the result into one log in the input's
// indices, as if the input had been simplified in one go.
SimplifyResult continue_simplification(const SimplifyResult& fine, const SimplifyOptions& options) {
  SimplifyResult coarser = simplify(fine.mesh.V, fine.mesh.F, options);
  SimplifyResult out;
  out.input_vertices = fine.input_vertices;
  out.reached_target = coarser.reached_target;
  out.mesh = std::move(coarser.mesh);
  auto original = [&](int v) { return v >= 0 ? fine.original_index[v] : -1; };
  out.collapses = fine.collapses;
  for (const EdgeCollapse& c : coarser.collapses)
    out.collapses.push_back({original(c.removed), original(c.kept), original(c.left), original(c.right)});
  for (const int v : coarser.original_index) out.original_index.push_back(original(v));
  return out;
}

}  // namespace

SphereMap map_to_sphere(const VerticesRef& V, const FacesRef& F, const SphereMapOptions& options) {
  const detail::CancelCheck cancel(options.keep_going, "sphere map");
  if (!options.validated) {
    const MeshReport report = validate_mesh(V, F);
    cancel();
    require_supported(report);
    MESHMORPH_REQUIRE(report.topology == Topology::kSphere, InvalidMeshError,
                      "a sphere map needs a closed genus-0 mesh; this mesh has ", report.boundary_loops,
                      " boundary loops");
  }
  const MatrixX3d Vn = compute_normalization(V).apply(V);
  cancel();
  SphereMap map;

  if (options.method == SphereMethod::kAlexa) {
    const auto start = Clock::now();
    map.S = alexa_relaxation(Vn, F, options.alexa_iterations);
    map.seconds_flatten = since(start);
    map.route = "Alexa relaxation at full resolution";
  } else {
    auto start = Clock::now();
    SimplifyOptions coarse;
    if (options.keep_going) coarse.progress = [&](double) { return options.keep_going(); };
    coarse.target_vertices = std::max<std::size_t>(options.coarse_vertices, 4);
    coarse.validated = true;  // checked above or by the caller (the normalization keeps what was checked)
    SimplifyResult simplified = simplify(Vn, F, coarse);
    map.seconds_simplify = since(start);
    map.simplified_faces = simplified.mesh.F;
    map.simplified_index = simplified.original_index;

    start = Clock::now();
    detail::FlatteningOptions flattening;
    flattening.iterations_per_vertex = options.iterations_per_vertex;
    flattening.max_rounds = options.flattening_rounds;
    flattening.keep_going = options.keep_going;
    detail::FlatteningResult flat = flatten_to_sphere(simplified.mesh.V, simplified.mesh.F, flattening);
    map.flattening_rounds = flat.rounds;
    map.seconds_flatten = since(start);
    if (flat.star_shaped) {
      map.route = "curvature flattening of " + std::to_string(simplified.mesh.V.rows()) + " vertices, star-shaped after " +
                  std::to_string(flat.rounds) + " round(s), then vertex splits";
    } else {
      // The progressive route: a tetrahedron always embeds, and every split keeps an embedding.
      start = Clock::now();
      coarse.target_vertices = 4;
      coarse.max_normal_deviation_degrees = 180.0;  // only topology limits the collapses here
      // Going on from the simplified mesh saves a pass over the input, but on flat, finely subdivided
      // regions the first pass can leave a zero-area face, which simplify refuses: then from the input.
      simplified = validate_mesh(simplified.mesh.V, simplified.mesh.F).topology == Topology::kSphere
                       ? continue_simplification(simplified, coarse)
                       : simplify(Vn, F, coarse);
      map.seconds_simplify += since(start);
      MESHMORPH_REQUIRE(simplified.mesh.V.rows() == 4, Error, "no valid spherical map: flattening was not star-shaped "
                        "and the mesh could not be collapsed to a tetrahedron (stopped at ",
                        simplified.mesh.V.rows(), " vertices)");
      flat.S = embed_tetrahedron(simplified.mesh.F);
      map.route = "progressive from a tetrahedron (flattening was not star-shaped after " +
                  std::to_string(flat.rounds) + " rounds), then vertex splits";
    }
    map.coarse_vertices = static_cast<std::size_t>(simplified.mesh.V.rows());

    start = Clock::now();
    detail::OmMesh mesh;
    for (Eigen::Index i = 0; i < V.rows(); ++i) mesh.add_vertex(detail::OmMesh::Point(0, 0, 0));
    for (std::size_t i = 0; i < simplified.original_index.size(); ++i) {
      const auto& s = flat.S.row(static_cast<Eigen::Index>(i));
      mesh.set_point(OpenMesh::VertexHandle(simplified.original_index[i]), detail::OmMesh::Point(s(0), s(1), s(2)));
    }
    auto original = [&](int coarse_vertex) { return OpenMesh::VertexHandle(simplified.original_index[coarse_vertex]); };
    for (Eigen::Index f = 0; f < simplified.mesh.F.rows(); ++f)
      mesh.add_face(original(simplified.mesh.F(f, 0)), original(simplified.mesh.F(f, 1)),
                    original(simplified.mesh.F(f, 2)));
    cancel();
    const detail::InsertionStats stats =
        detail::insert_vertices_on_sphere(mesh, simplified.collapses, simplified.collapses.size(), options.keep_going);
    detail::relax_on_sphere(mesh, Vn, options.relaxation_sweeps, options.keep_going);
    map.inserted_by_candidates = stats.by_candidates;
    map.inserted_by_bisector = stats.by_bisector;
    map.S.resize(V.rows(), 3);
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      const auto& p = mesh.point(OpenMesh::VertexHandle(static_cast<int>(i)));
      map.S.row(i) << p[0], p[1], p[2];
    }
    map.seconds_insert = since(start);
  }

  map.validity = check_sphere_embedding(map.S, F);
  MESHMORPH_REQUIRE(options.allow_folds || map.validity.valid(), Error, "no valid spherical map: ",
                    map.validity.flipped_faces, " flipped and ", map.validity.degenerate_faces,
                    " degenerate faces, total signed area ", map.validity.total_signed_area, " (4 pi expected); route: ",
                    map.route);
  return map;
}

}  // namespace meshmorph
