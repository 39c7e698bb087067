#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshmorph/types.h"
#include "meshmorph/validate/validate_mesh.h"

namespace meshmorph {

enum class ParamMethod {
  kDefault,    // ELRP for disk-like meshes, curvature-driven for closed ones
  kElrp,
  kTutte,
  kMeanValue,
  kHarmonic,
  kCurvature,
  kAlexa,
};

// "elrp", "tutte", "mvc", "harmonic", "curvature", "alexa" or "default"; throws std::invalid_argument.
ParamMethod parse_param_method(const std::string& name);
const char* to_string(ParamMethod method);

struct Parameterization {
  MatrixX3d P;            // row i: input vertex i in the domain; (u, v, 0) for the disk, a unit vector for the sphere
  bool valid = false;     // no flipped or degenerate face (and, on the sphere, covering it once)
  nlohmann::json report;  // method, domain, counts, flips, distortion, seconds, route
  // The simplified mesh the sphere map started from (empty where the method does not simplify):
  // faces over its own vertices, and the input index of each of its vertices.
  MatrixX3i simplified_faces;
  std::vector<int> simplified_index;
};

// Parameterizes a sphere- or disk-like mesh with the chosen method and measures the result: the
// one call behind `meshmorph param` and the Python interface. Baselines that can fold (harmonic,
// alexa) return their folded maps with valid == false; the default methods never do.
// keep_going is polled in the sphere map's long loops (the disk map is one sparse solve); returning
// false cancels.
// @throws InvalidMeshError for unsupported meshes or a method of the other domain; CancelledError
Parameterization parameterize(const VerticesRef& V, const FacesRef& F, ParamMethod method = ParamMethod::kDefault,
                              const std::function<bool()>& keep_going = {});

// The same for a mesh the caller has validated already (morph does, once per input): `mesh` is its
// validate_mesh report, and the mesh is not checked again.
Parameterization parameterize(const VerticesRef& V, const FacesRef& F, const MeshReport& mesh, ParamMethod method,
                              const std::function<bool()>& keep_going = {});

}  // namespace meshmorph
