#pragma once
// One bind_<stage>(m) per pipeline stage; module.cpp calls them in order.

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace meshmorph::python {

void bind_io(pybind11::module_& m);
void bind_validate(pybind11::module_& m);
void bind_repair(pybind11::module_& m);
void bind_normalize(pybind11::module_& m);
void bind_simplify(pybind11::module_& m);
void bind_parameterize(pybind11::module_& m);
void bind_warp(pybind11::module_& m);
void bind_metamesh(pybind11::module_& m);
void bind_morph(pybind11::module_& m);
void bind_interpolate(pybind11::module_& m);

// Library reports are JSON; Python sees the same fields as plain dicts and lists.
pybind11::object to_python(const nlohmann::json& value);

}  // namespace meshmorph::python
