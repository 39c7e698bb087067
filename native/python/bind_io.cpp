#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "meshmorph/io/read_mesh.h"
#include "meshmorph/io/write_mesh.h"

namespace py = pybind11;

namespace meshmorph::python {

void bind_io(py::module_& m) {
  m.def(
      "read_mesh",
      [](const std::string& path) {
        ReadMeshResult r;
        {
          py::gil_scoped_release release;
          r = read_mesh(path);
        }
        return py::make_tuple(std::move(r.mesh.V), std::move(r.mesh.F), r.notes);
      },
      py::arg("path"), "Reads OFF/OBJ/PLY/STL; returns (V float64 #Vx3, F int32 #Fx3, notes).");
  m.def("write_mesh", &write_mesh, py::arg("path"), py::arg("V"), py::arg("F"),
        py::call_guard<py::gil_scoped_release>(), "Writes a triangle mesh; the format follows the extension.");
}

}  // namespace meshmorph::python
