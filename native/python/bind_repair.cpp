#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <stdexcept>

#include "bindings.h"
#include "meshmorph/repair/repair_mesh.h"

namespace py = pybind11;

namespace meshmorph::python {

void bind_repair(py::module_& m) {
  m.def(
      "repair_mesh",
      [](const VerticesRef& V, const FacesRef& F, const std::string& level, const std::string& holes) {
        RepairOptions options = parse_repair_level(level);
        if (options.fill_holes != HoleFilling::kNone) {
          if (holes == "all-but-largest") options.fill_holes = HoleFilling::kAllButLargest;
          else if (holes != "all") throw std::invalid_argument("holes must be 'all' or 'all-but-largest', not '" + holes + "'");
        }
        RepairedMesh out;
        {
          py::gil_scoped_release release;
          out = repair_mesh(V, F, options);
        }
        py::dict result;
        result["vertices"] = std::move(out.V);
        result["faces"] = std::move(out.F);
        result["input_vertex"] = py::array_t<int>(py::cast(out.input_vertex));
        result["output_vertex"] = py::array_t<int>(py::cast(out.output_vertex));
        result["filled"] = py::array_t<bool>(py::cast(std::vector<bool>(out.filled.begin(), out.filled.end())));
        result["changed"] = out.changed;
        result["report"] = to_python(to_json(out.report));
        return result;
      },
      py::arg("V"), py::arg("F"), py::arg("level") = "safe", py::arg("holes") = "all",
      "Repairs a mesh (level none, safe or fill-holes; holes all or all-but-largest): dict of vertices, "
      "faces, input_vertex, output_vertex, filled, changed, report (with notes).");
}

}  // namespace meshmorph::python
