#include "meshmorph/simplify/simplify.h"

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <OpenMesh/Tools/Decimater/Observer.hh>

#include <algorithm>

#include "detail/openmesh_mesh.h"
#include "meshmorph/error.h"
#include "meshmorph/validate/validate_mesh.h"
#include "simplify/collapse_recorder.h"

namespace meshmorph {
namespace {

using Decimater = OpenMesh::Decimater::DecimaterT<detail::OmMesh>;

// Relays the Decimater's progress to the caller's callback; a false answer stops decimation.
class ProgressObserver : public OpenMesh::Decimater::Observer {
 public:
  ProgressObserver(std::size_t interval, std::size_t total, const std::function<bool(double)>& progress)
      : Observer(interval), total_(total), progress_(progress) {}
  void notify(std::size_t step) override {
    if (!progress_(total_ ? static_cast<double>(step) / static_cast<double>(total_) : 1.0)) cancelled_ = true;
  }
  bool abort() const override { return cancelled_; }
  bool cancelled() const { return cancelled_; }

 private:
  std::size_t total_;
  const std::function<bool(double)>& progress_;
  bool cancelled_ = false;
};

}  // namespace

SimplifyResult simplify(const VerticesRef& V, const FacesRef& F, const SimplifyOptions& options) {
  // Between the steps before decimation (each takes a few tenths of a second at 150,000 vertices and
  // polls nothing), the caller is asked too.
  const auto between_steps = [&options] {
    if (options.progress && !options.progress(0.0)) throw CancelledError("simplification was cancelled");
  };
  if (!options.validated) require_supported(validate_mesh(V, F));
  between_steps();
  for (const int k : options.keep)
    MESHMORPH_REQUIRE(k >= 0 && k < V.rows(), InvalidMeshError, "vertex ", k, " to keep does not exist (the mesh has ",
                      V.rows(), " vertices)");

  detail::OmMesh mesh = detail::to_openmesh(V, F);
  mesh.update_face_normals();
  between_steps();
  for (const int k : options.keep) mesh.status(OpenMesh::VertexHandle(k)).set_locked(true);

  SimplifyResult result;
  result.input_vertices = static_cast<std::size_t>(V.rows());
  const std::size_t target = std::max<std::size_t>(options.target_vertices, 4);
  if (target < result.input_vertices) result.collapses.reserve(result.input_vertices - target);

  Decimater decimater(mesh);
  OpenMesh::Decimater::ModQuadricT<detail::OmMesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<detail::OmMesh>::Handle normal_flipping;
  detail::ModCollapseRecorderT<detail::OmMesh>::Handle recorder;
  decimater.add(quadric);
  decimater.add(normal_flipping);
  decimater.add(recorder);
  decimater.module(quadric).unset_max_err();
  decimater.module(normal_flipping).set_max_normal_deviation(options.max_normal_deviation_degrees);
  decimater.module(recorder).set_sink(&result.collapses);
  // The caller's callback, asked from two places (the observer after collapses, the cancel check
  // between them): once it has said stop it is not asked again.
  bool told_to_stop = false;
  const std::function<bool(double)> ask = [&](double fraction) {
    if (!told_to_stop && !options.progress(fraction)) told_to_stop = true;
    return !told_to_stop;
  };
  const std::function<bool()> keep_going = [&] {
    const double done = static_cast<double>(result.collapses.size());
    return !options.progress ||
           ask(std::min(1.0, done / std::max(1.0, static_cast<double>(result.input_vertices -
                                                                      std::min(target, result.input_vertices)))));
  };
  const detail::CancelCheck cancel(keep_going, "simplification");
  if (options.progress) decimater.module(recorder).set_cancel(&cancel);

  std::unique_ptr<ProgressObserver> observer;
  if (options.progress && target < result.input_vertices) {
    const std::size_t total = result.input_vertices - target;
    observer = std::make_unique<ProgressObserver>(std::max<std::size_t>(total / 100, 1), total, ask);
    decimater.set_observer(observer.get());
  }
  MESHMORPH_REQUIRE(decimater.initialize(), Error, "OpenMesh's Decimater could not be initialized");
  between_steps();
  if (target < result.input_vertices) decimater.decimate_to(target);
  if ((observer && observer->cancelled()) || decimater.module(recorder).stopped())
    throw CancelledError("simplification was cancelled");

  result.mesh = detail::from_openmesh(mesh, &result.original_index);
  result.reached_target = static_cast<std::size_t>(result.mesh.V.rows()) <= target || result.input_vertices <= target;
  return result;
}

MatrixX3i replay_vertex_splits(const SimplifyResult& result, std::size_t count) {
  count = std::min(count, result.collapses.size());
  detail::OmMesh mesh;
  for (std::size_t i = 0; i < result.input_vertices; ++i) mesh.add_vertex(detail::OmMesh::Point(0, 0, 0));
  const auto& F = result.mesh.F;
  auto handle = [&](int coarse) { return OpenMesh::VertexHandle(result.original_index[coarse]); };
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const auto face = mesh.add_face(handle(F(f, 0)), handle(F(f, 1)), handle(F(f, 2)));
    MESHMORPH_REQUIRE(face.is_valid(), Error, "the simplified mesh cannot be rebuilt for vertex splits");
  }
  auto valid_or_none = [](int v) { return v >= 0 ? OpenMesh::VertexHandle(v) : OpenMesh::VertexHandle(); };
  const auto& log = result.collapses;
  for (std::size_t k = 0; k < count; ++k) {
    const EdgeCollapse& c = log[log.size() - 1 - k];
    mesh.vertex_split(OpenMesh::VertexHandle(c.removed), OpenMesh::VertexHandle(c.kept), valid_or_none(c.left),
                      valid_or_none(c.right));
  }
  MatrixX3i out(static_cast<Eigen::Index>(mesh.n_faces()), 3);
  Eigen::Index row = 0;
  for (const auto f : mesh.faces()) {
    int k = 0;
    for (const auto v : f.vertices()) out(row, k++) = v.idx();
    ++row;
  }
  return out;
}

}  // namespace meshmorph
