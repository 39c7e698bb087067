#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>


#include "bindings.h"
#include "progress.h"
#include "meshmorph/error.h"
#include "meshmorph/simplify/simplify.h"

namespace py = pybind11;

namespace meshmorph::python {
namespace {

using CollapseArray = Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor>;

CollapseArray to_array(const std::vector<EdgeCollapse>& collapses) {
  CollapseArray out(static_cast<Eigen::Index>(collapses.size()), 4);
  for (std::size_t k = 0; k < collapses.size(); ++k) {
    const auto& c = collapses[k];
    out.row(static_cast<Eigen::Index>(k)) << c.removed, c.kept, c.left, c.right;
  }
  return out;
}

}  // namespace

void bind_simplify(py::module_& m) {
  m.def(
      "simplify",
      [](const VerticesRef& V, const FacesRef& F, std::size_t target_vertices, const std::vector<int>& keep,
         double max_normal_deviation_degrees, py::object progress) {
        PythonProgress relay(std::move(progress));
        SimplifyOptions options;
        options.target_vertices = target_vertices;
        options.keep = keep;
        options.max_normal_deviation_degrees = max_normal_deviation_degrees;
        options.progress = relay.as_function();
        SimplifyResult result;
        try {
          py::gil_scoped_release release;
          result = simplify(V, F, options);
        } catch (const CancelledError&) {
          relay.rethrow_if_raised();  // an exception from the callback wins over the plain cancel
          throw;
        }
        py::dict out;
        out["vertices"] = std::move(result.mesh.V);
        out["faces"] = std::move(result.mesh.F);
        out["original_index"] = Eigen::VectorXi(Eigen::Map<const Eigen::VectorXi>(
            result.original_index.data(), static_cast<Eigen::Index>(result.original_index.size())));
        out["collapses"] = to_array(result.collapses);
        out["input_vertices"] = result.input_vertices;
        out["reached_target"] = result.reached_target;
        return out;
      },
      py::arg("V"), py::arg("F"), py::arg("target_vertices"), py::arg("keep") = std::vector<int>{},
      py::arg("max_normal_deviation_degrees") = 90.0, py::arg("progress") = py::none(),
      "Topology-preserving quadric simplification with every collapse recorded.");

  m.def(
      "replay_vertex_splits",
      [](const FacesRef& F, const std::vector<int>& original_index, const Eigen::Ref<const CollapseArray>& collapses,
         std::size_t input_vertices, long count) {
        SimplifyResult result;
        result.mesh.F = F;
        result.original_index = original_index;
        result.input_vertices = input_vertices;
        for (Eigen::Index k = 0; k < collapses.rows(); ++k)
          result.collapses.push_back({collapses(k, 0), collapses(k, 1), collapses(k, 2), collapses(k, 3)});
        for (const int i : original_index)
          MESHMORPH_REQUIRE(i >= 0 && static_cast<std::size_t>(i) < input_vertices, InvalidMeshError,
                            "original_index holds ", i, ", outside the ", input_vertices, " input vertices");
        for (const auto& c : result.collapses)
          MESHMORPH_REQUIRE(c.removed >= 0 && static_cast<std::size_t>(c.removed) < input_vertices && c.kept >= 0 &&
                                static_cast<std::size_t>(c.kept) < input_vertices,
                            InvalidMeshError, "a collapse refers to a vertex outside the input");
        py::gil_scoped_release release;
        return replay_vertex_splits(result, count < 0 ? static_cast<std::size_t>(-1) : static_cast<std::size_t>(count));
      },
      py::arg("F"), py::arg("original_index"), py::arg("collapses"), py::arg("input_vertices"), py::arg("count") = -1,
      "Undoes the newest `count` collapses (all by default); returns faces in input vertex indices.");
}

}  // namespace meshmorph::python
