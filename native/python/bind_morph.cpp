#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <tuple>

#include "bindings.h"
#include "meshmorph/error.h"
#include "meshmorph/morph/morph.h"
#include "meshmorph/morph/transfer_corners.h"
#include "progress.h"

namespace py = pybind11;

namespace meshmorph::python {
namespace {

// Surface points as numpy arrays: {"face": (N,) int32, "bary": (N, 3) float64}.
py::dict points_to_python(const std::vector<SurfacePoint>& points) {
  py::array_t<int> face(static_cast<py::ssize_t>(points.size()));
  py::array_t<double> bary({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto f = face.mutable_unchecked<1>();
  auto b = bary.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    f(k) = points[i].face;
    for (py::ssize_t j = 0; j < 3; ++j) b(k, j) = points[i].bary[j];
  }
  py::dict out;
  out["face"] = std::move(face);
  out["bary"] = std::move(bary);
  return out;
}

std::vector<SurfacePoint> points_from_python(const Eigen::Ref<const Eigen::VectorXi>& face, const VerticesRef& bary) {
  if (face.size() != bary.rows()) throw std::invalid_argument("face and bary must have one row per point");
  std::vector<SurfacePoint> out(static_cast<std::size_t>(face.size()));
  for (Eigen::Index i = 0; i < face.size(); ++i) out[static_cast<std::size_t>(i)] = {face[i], bary.row(i).transpose()};
  return out;
}

}  // namespace

void bind_morph(py::module_& m) {
  m.def(
      "morph",
      [](const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Vt, const FacesRef& Ft,
         const std::vector<std::tuple<int, int, std::string>>& pairs, const std::string& basis, double support_radius,
         int steps, double max_error_percent, bool stages, py::object progress, const std::string& method,
         double tolerance_percent, const std::string& repair) {
        PythonProgress relay(std::move(progress));
        MorphOptions options;
        options.method = parse_morph_method(method);
        options.common.tolerance_percent = tolerance_percent;
        options.align.basis = parse_radial_basis(basis);
        options.align.support_radius = support_radius;
        options.align.steps = steps;
        options.metamesh.max_error_percent = max_error_percent;
        options.keep_stages = stages;
        options.repair = parse_repair_level(repair);
        options.progress = relay.as_function<std::string>();
        std::vector<FeaturePair> feature_pairs;
        for (const auto& [s, t, name] : pairs) feature_pairs.push_back({s, t, name});
        MorphResult result;
        try {
          py::gil_scoped_release release;
          result = morph(Vs, Fs, Vt, Ft, feature_pairs, options);
        } catch (const CancelledError&) {
          relay.rethrow_if_raised();  // an exception from the callback wins over the plain cancel
          throw;
        }
        py::dict out;
        out["faces"] = std::move(result.F);
        out["source"] = std::move(result.source);
        out["target"] = std::move(result.target);
        out["on_source"] = points_to_python(result.on_source);
        out["on_target"] = points_to_python(result.on_target);
        out["report"] = to_python(to_json(result.report));
        if (stages) {
          py::dict kept;
          for (MorphStage& stage : result.stages) {
            py::dict mesh;
            mesh["vertices"] = std::move(stage.mesh.V);
            mesh["faces"] = std::move(stage.mesh.F);
            if (!stage.index.empty()) mesh["original_index"] = py::array_t<int>(py::cast(stage.index));
            kept[py::str(stage.name)] = std::move(mesh);
          }
          out["stages"] = std::move(kept);
        }
        return out;
      },
      py::arg("Vs"), py::arg("Fs"), py::arg("Vt"), py::arg("Ft"), py::arg("pairs"), py::arg("basis") = "ctps-c2a",
      py::arg("support_radius") = 2.0, py::arg("steps") = 15,
      py::arg("max_error_percent") = MetameshOptions{}.max_error_percent, py::arg("stages") = false,
      py::arg("progress") = py::none(), py::arg("method") = to_string(MorphOptions{}.method),
      py::arg("tolerance_percent") = CommonTriangulationOptions{}.tolerance_percent, py::arg("repair") = "safe",
      "The whole morph: metamesh faces, positions at t = 0 and t = 1 (each input's coordinates), report.");

  m.def(
      "transfer_corners",
      [](const VerticesRef& V, const FacesRef& F, const CornerValuesRef& A, const FacesRef& M,
         const Eigen::Ref<const Eigen::VectorXi>& face, const VerticesRef& bary, double tolerance) {
        const std::vector<SurfacePoint> on = points_from_python(face, bary);
        CornerTransfer t;
        {
          py::gil_scoped_release release;
          t = transfer_corners(V, F, A, M, on, tolerance);
        }
        py::dict out;
        out["values"] = std::move(t.values);
        out["reference_face"] = py::array_t<int>(py::cast(t.reference_face));
        out["charts"] = t.charts;
        out["straddling_faces"] = t.straddling_faces;
        return out;
      },
      py::arg("V"), py::arg("F"), py::arg("A"), py::arg("M"), py::arg("face"), py::arg("bary"),
      py::arg("tolerance") = 1e-6,
      "Per-corner values of an input carried onto the metamesh faces M, one chart per metamesh face.");
}

}  // namespace meshmorph::python
