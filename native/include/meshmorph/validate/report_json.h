#pragma once

#include <nlohmann/json.hpp>

#include "meshmorph/validate/validate_mesh.h"

namespace meshmorph {

// The report as one JSON object, with the field names of `meshmorph info --json`; genus is null where
// it is not defined (non-manifold input).
nlohmann::json to_json(const MeshReport& report);

}  // namespace meshmorph
