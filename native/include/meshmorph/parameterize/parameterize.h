#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshmorph/parameterize/distortion.h"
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

// What a parameterization measured. The disk's fields and the sphere's are filled by their domain.
struct ParameterizationReport {
  ParamMethod method = ParamMethod::kDefault;  // the method that ran (never kDefault once it has)
  bool disk = false;                           // the domain: the unit disk, or the unit sphere
  Eigen::Index vertices = 0, faces = 0;
  std::size_t flipped_faces = 0, degenerate_faces = 0;
  bool valid = false;
  double seconds = 0;
  // The disk:
  std::size_t boundary_vertices = 0;
  DiskDistortion disk_distortion;
  // The sphere (sphere_map.h):
  double total_signed_area = 0;
  SphereDistortion sphere_distortion;
  std::string route;
  std::size_t coarse_vertices = 0, inserted_by_candidates = 0, inserted_by_bisector = 0;
  double seconds_simplify = 0, seconds_flatten = 0, seconds_insert = 0;
};

// The report as `meshmorph param --report` and the Python dicts give it: method, domain, vertices, faces,
// flipped_faces, degenerate_faces, valid, seconds and the domain's own (disk: boundary_vertices,
// distortion {D_A, D_S, D_L_squared}; sphere: total_signed_area, distortion {AD, SD}, route,
// coarse_vertices, inserted_by_candidates, inserted_by_bisector, seconds_by_step).
nlohmann::json to_json(const ParameterizationReport& report);

struct Parameterization {
  MatrixX3d P;            // row i: input vertex i in the domain; (u, v, 0) for the disk, a unit vector for the sphere
  bool valid = false;     // no flipped or degenerate face (and, on the sphere, covering it once)
  ParameterizationReport report;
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
