#include "meshmorph/measure/fidelity_json.h"

namespace meshmorph {

nlohmann::json to_json(const Fidelity& f) {
  nlohmann::json histogram = nlohmann::json::array();
  for (std::size_t bin = 0; bin < kMinAngleBinEdges.size(); ++bin) {
    const double to = bin + 1 < kMinAngleBinEdges.size() ? kMinAngleBinEdges[bin + 1] : 60.0;
    histogram.push_back({{"from", kMinAngleBinEdges[bin]}, {"to", to}, {"faces", f.min_angle_histogram[bin]}});
  }
  return {{"hausdorff_percent", f.hausdorff_percent},
          {"mean_percent", f.mean_percent},
          {"metamesh_to_input_percent", f.metamesh_to_input_percent},
          {"input_to_metamesh_percent", f.input_to_metamesh_percent},
          {"metamesh_samples", f.metamesh_samples},
          {"input_samples", f.input_samples},
          {"facing_against", f.facing_against},
          {"degenerate_faces", f.degenerate_faces},
          {"area_ratio", f.area_ratio},
          {"min_angle_histogram", histogram},
          {"metamesh_faces", f.metamesh_faces}};
}

}  // namespace meshmorph
