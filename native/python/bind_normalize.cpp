#include <pybind11/eigen.h>

#include "bindings.h"
#include "meshmorph/normalize/normalize.h"

namespace py = pybind11;

namespace meshmorph::python {

void bind_normalize(py::module_& m) {
  py::class_<Normalization>(m, "Normalization", "x -> scale * R^T (x - center): principal frame, unit sphere.")
      .def(py::init([](const Eigen::Vector3d& center, const Eigen::Matrix3d& rotation, double scale) {
             return Normalization{center, rotation, scale};
           }),
           py::arg("center"), py::arg("rotation"), py::arg("scale"))
      .def_readonly("center", &Normalization::center)
      .def_readonly("rotation", &Normalization::rotation)
      .def_readonly("scale", &Normalization::scale)
      .def("apply", &Normalization::apply, py::arg("V"), "Input coordinates -> normalized frame.")
      .def("invert", &Normalization::invert, py::arg("Vn"), "Normalized frame -> input coordinates.");
  m.def("compute_normalization", &compute_normalization, py::arg("V"),
        "PCA normalization of the vertices (proper rotation, deterministic axis signs).");
}

}  // namespace meshmorph::python
