#pragma once

#include <nlohmann/json.hpp>

#include "meshmorph/measure/fidelity.h"

namespace meshmorph {

// The figures as one JSON object with the field names of Fidelity; min_angle_histogram is an array
// of {"from", "to", "faces"} objects in degrees.
nlohmann::json to_json(const Fidelity& fidelity);

}  // namespace meshmorph
