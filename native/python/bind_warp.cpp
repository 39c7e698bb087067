#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <tuple>

#include "bindings.h"
#include "meshmorph/warp/align_features.h"

namespace py = pybind11;

namespace meshmorph::python {

void bind_warp(py::module_& m) {
  m.def(
      "align_features",
      [](const VerticesRef& Ps, const FacesRef& Fs, const VerticesRef& Pt, const FacesRef& Ft, const std::string& domain,
         const std::vector<std::tuple<int, int, std::string>>& pairs, const std::string& basis, double support_radius,
         int steps, bool meet_at_midpoint) {
        if (domain != "sphere" && domain != "disk")
          throw std::invalid_argument("domain must be 'sphere' or 'disk', not '" + domain + "'");
        AlignOptions options;
        options.basis = parse_radial_basis(basis);
        options.support_radius = support_radius;
        options.steps = steps;
        options.meet_at_midpoint = meet_at_midpoint;
        std::vector<FeaturePair> feature_pairs;
        for (const auto& [s, t, name] : pairs) feature_pairs.push_back({s, t, name});
        AlignResult r;
        {
          py::gil_scoped_release release;
          r = align_features(Ps, Fs, Pt, Ft, domain == "sphere" ? WarpDomain::kSphere : WarpDomain::kDisk,
                             feature_pairs, options);
        }
        py::dict out;
        out["source"] = std::move(r.source);
        out["target"] = std::move(r.target);
        out["landmark_gap"] = r.landmark_gap;
        out["source_warp"] = to_python(to_json(r.source_report));
        out["target_warp"] = to_python(to_json(r.target_report));
        return out;
      },
      py::arg("Ps"), py::arg("Fs"), py::arg("Pt"), py::arg("Ft"), py::arg("domain"), py::arg("pairs"),
      py::arg("basis") = "ctps-c2a", py::arg("support_radius") = 2.0, py::arg("steps") = 15,
      py::arg("meet_at_midpoint") = true,
      "Warps two sphere (or disk) maps so that every feature pair meets, without folding either map.");
}

}  // namespace meshmorph::python
