// _meshmorph: the thin translation layer between numpy and the C++ library. Library errors become
// exceptions of this module's own classes with the library's messages.

#include <pybind11/pybind11.h>

#include "bindings.h"
#include "meshmorph/error.h"

namespace py = pybind11;

PYBIND11_MODULE(_meshmorph, m) {
  m.doc() = "meshmorph's native library (see the meshmorph.api module for the documented interface)";

  // Registered base first: pybind11 tries the most recently registered translator first, so the
  // derived classes must come after it.
  auto& error = py::register_exception<meshmorph::Error>(m, "Error", PyExc_RuntimeError);
  py::register_exception<meshmorph::IoError>(m, "MeshIOError", error.ptr());
  py::register_exception<meshmorph::InvalidMeshError>(m, "InvalidMeshError", error.ptr());
  py::register_exception<meshmorph::CancelledError>(m, "CancelledError", error.ptr());
  py::register_exception<meshmorph::InvalidPairsError>(m, "InvalidPairsError", error.ptr());

  meshmorph::python::bind_io(m);
  meshmorph::python::bind_validate(m);
  meshmorph::python::bind_repair(m);
  meshmorph::python::bind_normalize(m);
  meshmorph::python::bind_simplify(m);
  meshmorph::python::bind_parameterize(m);
  meshmorph::python::bind_warp(m);
  meshmorph::python::bind_metamesh(m);
  meshmorph::python::bind_morph(m);
  meshmorph::python::bind_interpolate(m);
}
