#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <stdexcept>

#include "bindings.h"
#include "meshmorph/metamesh/pseudo_metamesh.h"

namespace py = pybind11;

namespace meshmorph::python {

void bind_metamesh(py::module_& m) {
  m.def(
      "build_pseudo_metamesh",
      [](const VerticesRef& Vs, const FacesRef& Fs, const VerticesRef& Ss, const VerticesRef& Vt, const FacesRef& Ft,
         const VerticesRef& St, const std::string& domain, int max_depth, double max_error_percent) {
        if (domain != "sphere" && domain != "disk")
          throw std::invalid_argument("domain must be 'sphere' or 'disk', not '" + domain + "'");
        MetameshOptions options;
        options.max_depth = max_depth;
        options.max_error_percent = max_error_percent;
        PseudoMetamesh mm;
        {
          py::gil_scoped_release release;
          mm = build_pseudo_metamesh(Vs, Fs, Ss, Vt, Ft, St,
                                     domain == "sphere" ? WarpDomain::kSphere : WarpDomain::kDisk, options);
        }
        py::dict out;
        out["faces"] = std::move(mm.F);
        out["param"] = std::move(mm.param);
        out["source"] = std::move(mm.source);
        out["target"] = std::move(mm.target);
        out["max_depth"] = mm.max_depth;
        out["crowded_faces"] = mm.crowded_faces;
        out["inserted_vertices"] = mm.inserted_vertices;
        out["error_splits"] = mm.error_splits;
        out["coarse_faces"] = mm.coarse_faces;
        out["red_splits"] = mm.red_splits;
        out["green_splits"] = mm.green_splits;
        return out;
      },
      py::arg("Vs"), py::arg("Fs"), py::arg("Ss"), py::arg("Vt"), py::arg("Ft"), py::arg("St"),
      py::arg("domain") = "sphere", py::arg("max_depth") = MetameshOptions{}.max_depth,
      py::arg("max_error_percent") = MetameshOptions{}.max_error_percent,
      "The pseudo-metamesh of two aligned maps: faces, domain positions, source and target positions.");
}

}  // namespace meshmorph::python
