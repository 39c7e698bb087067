#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "meshmorph/error.h"
#include "meshmorph/parameterize/disk_map.h"
#include "meshmorph/parameterize/parameterize.h"
#include "meshmorph/parameterize/sphere_map.h"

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
      "parameterize",
      [](const VerticesRef& V, const FacesRef& F, const std::string& method) {
        const ParamMethod chosen = parse_param_method(method);
        Parameterization result;
        {
          py::gil_scoped_release release;
          result = parameterize(V, F, chosen);
        }
        return py::make_tuple(std::move(result.P), to_python(to_json(result.report)));
      },
      py::arg("V"), py::arg("F"), py::arg("method") = "default",
      "Maps onto the disk or sphere and measures the map; returns (P #Vx3, report dict).");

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

  m.def(
      "map_to_sphere",
      [](const VerticesRef& V, const FacesRef& F, const std::string& method, std::size_t coarse_vertices,
         bool allow_folds, int relaxation_sweeps) {
        SphereMapOptions options;
        options.relaxation_sweeps = relaxation_sweeps;
        if (method == "curvature")
          options.method = SphereMethod::kCurvature;
        else if (method == "alexa")
          options.method = SphereMethod::kAlexa;
        else
          throw std::invalid_argument("unknown sphere map method '" + method + "' (curvature, alexa)");
        options.coarse_vertices = coarse_vertices;
        options.allow_folds = allow_folds;
        SphereMap map;
        {
          py::gil_scoped_release release;
          map = map_to_sphere(V, F, options);
        }
        py::dict out;
        out["S"] = std::move(map.S);
        out["flipped_faces"] = map.validity.flipped_faces;
        out["degenerate_faces"] = map.validity.degenerate_faces;
        out["total_signed_area"] = map.validity.total_signed_area;
        out["valid"] = map.validity.valid();
        out["route"] = map.route;
        out["coarse_vertices"] = map.coarse_vertices;
        out["flattening_rounds"] = map.flattening_rounds;
        out["inserted_by_candidates"] = map.inserted_by_candidates;
        out["inserted_by_bisector"] = map.inserted_by_bisector;
        out["seconds"] = py::dict(py::arg("simplify") = map.seconds_simplify, py::arg("flatten") = map.seconds_flatten,
                                  py::arg("insert") = map.seconds_insert);
        return out;
      },
      py::arg("V"), py::arg("F"), py::arg("method") = "curvature", py::arg("coarse_vertices") = 1000,
      py::arg("allow_folds") = false, py::arg("relaxation_sweeps") = 10, "Map of a closed genus-0 mesh onto the unit sphere (curvature, alexa).");
}

}  // namespace meshmorph::python
