#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "meshmorph/error.h"
#include "meshmorph/parameterize/disk_map.h"

namespace py = pybind11;

namespace meshmorph::python {
namespace {

DiskWeights disk_weights(const std::string& name) {
  if (name == "elrp") return DiskWeights::kElrp;
  if (name == "tutte") return DiskWeights::kTutte;
  if (name == "mvc") return DiskWeights::kMeanValue;
  if (name == "harmonic") return DiskWeights::kHarmonic;
  throw std::invalid_argument("unknown disk map method '" + name + "' (elrp, tutte, mvc, harmonic)");
}

}  // namespace

void bind_parameterize(py::module_& m) {
  m.def(
      "map_to_disk",
      [](const VerticesRef& V, const FacesRef& F, const std::string& method) {
        const DiskWeights weights = disk_weights(method);
        DiskMap map;
        {
          py::gil_scoped_release release;
          map = map_to_disk(V, F, weights);
        }
        py::dict out;
        out["uv"] = std::move(map.uv);
        out["boundary"] = map.boundary;
        out["flipped_faces"] = map.flipped_faces;
        out["degenerate_faces"] = map.degenerate_faces;
        return out;
      },
      py::arg("V"), py::arg("F"), py::arg("method") = "elrp",
      "Convex-combination map of a disk-like mesh onto the unit disk (elrp, tutte, mvc, harmonic).");
}

}  // namespace meshmorph::python
