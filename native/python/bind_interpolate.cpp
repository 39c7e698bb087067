#include <pybind11/eigen.h>
#include <pybind11/functional.h>

#include "bindings.h"
#include "meshmorph/error.h"
#include "meshmorph/interpolate/shape_interpolation.h"
#include "meshmorph/interpolate/signed_volume.h"
#include "progress.h"

namespace py = pybind11;

namespace meshmorph::python {

void bind_interpolate(py::module_& m) {
  py::enum_<PoissonSolver>(m, "PoissonSolver")
      .value("SIMPLICIAL_LDLT", PoissonSolver::kSimplicialLDLT)
      .value("CHOLMOD", PoissonSolver::kCholmod);

  py::class_<ArapInterpolator>(m, "ArapInterpolator",
                               "As-rigid-as-possible in-betweens of one mesh in two shapes: factorized once, "
                               "at(t) per frame.")
      .def(py::init([](const FacesRef& F, const VerticesRef& source, const VerticesRef& target,
                       const Eigen::Vector3d& rotation_hint, py::object progress, bool keep_blended_volume,
                       double rotation_smoothing) {
             PythonProgress relay(std::move(progress));
             ArapInterpolationOptions options;
             options.rotation_hint = rotation_hint;
             options.keep_blended_volume = keep_blended_volume;
             options.rotation_smoothing = rotation_smoothing;
             options.progress = relay.as_function<>();
             try {
               py::gil_scoped_release release;
               return std::make_unique<ArapInterpolator>(F, source, target, options);
             } catch (const CancelledError&) {
               relay.rethrow_if_raised();  // an exception from the callback wins over the plain cancel
               throw;
             }
           }),
           py::arg("F"), py::arg("source"), py::arg("target"),
           py::arg("rotation_hint") = ArapInterpolationOptions{}.rotation_hint, py::arg("progress") = py::none(),
           // Last, so that callers passing (F, source, target, hint, progress) by position keep working.
           py::arg("keep_blended_volume") = ArapInterpolationOptions{}.keep_blended_volume,
           py::arg("rotation_smoothing") = ArapInterpolationOptions{}.rotation_smoothing)
      .def("at", &ArapInterpolator::at, py::arg("t"), py::call_guard<py::gil_scoped_release>(),
           "#V by 3 positions at t (the inputs themselves at 0 and 1).")
      .def_property_readonly("solver", &ArapInterpolator::solver)
      .def_property_readonly("factorization_seconds", &ArapInterpolator::factorization_seconds)
      .def_property_readonly("degenerate_faces", &ArapInterpolator::degenerate_faces);

  m.def("signed_volume", &signed_volume, py::arg("V"), py::arg("F"), py::call_guard<py::gil_scoped_release>(),
        "Volume enclosed by a closed, consistently oriented mesh (positive when faces point outward).");
}

}  // namespace meshmorph::python
