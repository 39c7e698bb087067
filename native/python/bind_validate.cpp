#include <pybind11/eigen.h>

#include "bindings.h"
#include "meshmorph/validate/report_json.h"

namespace py = pybind11;

namespace meshmorph::python {

void bind_validate(py::module_& m) {
  m.def(
      "validate_mesh",
      [](const VerticesRef& V, const FacesRef& F) {
        MeshReport report;
        {
          py::gil_scoped_release release;
          report = validate_mesh(V, F);
        }
        return to_python(to_json(report));
      },
      py::arg("V"), py::arg("F"), "Measures and classifies a mesh; returns the report of `meshmorph info --json`.");
}

}  // namespace meshmorph::python
