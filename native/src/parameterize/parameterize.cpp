#include "meshmorph/parameterize/parameterize.h"

#include <chrono>
#include <stdexcept>

#include "meshmorph/error.h"
#include "meshmorph/parameterize/disk_map.h"
#include "meshmorph/parameterize/distortion.h"
#include "meshmorph/parameterize/sphere_map.h"
#include "meshmorph/validate/validate_mesh.h"

namespace meshmorph {
namespace {

bool is_disk_method(ParamMethod m) {
  return m == ParamMethod::kElrp || m == ParamMethod::kTutte || m == ParamMethod::kMeanValue ||
         m == ParamMethod::kHarmonic;
}

DiskWeights disk_weights(ParamMethod m) {
  switch (m) {
    case ParamMethod::kTutte:
      return DiskWeights::kTutte;
    case ParamMethod::kMeanValue:
      return DiskWeights::kMeanValue;
    case ParamMethod::kHarmonic:
      return DiskWeights::kHarmonic;
    default:
      return DiskWeights::kElrp;
  }
}

}  // namespace

ParamMethod parse_param_method(const std::string& name) {
  for (const ParamMethod m : {ParamMethod::kDefault, ParamMethod::kElrp, ParamMethod::kTutte, ParamMethod::kMeanValue,
                              ParamMethod::kHarmonic, ParamMethod::kCurvature, ParamMethod::kAlexa})
    if (name == to_string(m)) return m;
  throw std::invalid_argument("unknown parameterization method '" + name +
                              "' (elrp, tutte, mvc, harmonic, curvature, alexa)");
}

const char* to_string(ParamMethod method) {
  switch (method) {
    case ParamMethod::kDefault:
      return "default";
    case ParamMethod::kElrp:
      return "elrp";
    case ParamMethod::kTutte:
      return "tutte";
    case ParamMethod::kMeanValue:
      return "mvc";
    case ParamMethod::kHarmonic:
      return "harmonic";
    case ParamMethod::kCurvature:
      return "curvature";
    case ParamMethod::kAlexa:
      return "alexa";
  }
  return "default";
}

nlohmann::json to_json(const ParameterizationReport& r) {
  nlohmann::json j = {{"method", to_string(r.method)},
                      {"domain", r.disk ? "disk" : "sphere"},
                      {"vertices", r.vertices},
                      {"faces", r.faces},
                      {"flipped_faces", r.flipped_faces},
                      {"degenerate_faces", r.degenerate_faces},
                      {"valid", r.valid},
                      {"seconds", r.seconds}};
  if (r.disk) {
    j["boundary_vertices"] = r.boundary_vertices;
    j["distortion"] = {{"D_A", r.disk_distortion.angle}, {"D_S", r.disk_distortion.area},
                       {"D_L_squared", r.disk_distortion.length}};
  } else {
    j["total_signed_area"] = r.total_signed_area;
    j["distortion"] = {{"AD", r.sphere_distortion.angle}, {"SD", r.sphere_distortion.area}};
    j["route"] = r.route;
    j["coarse_vertices"] = r.coarse_vertices;
    j["inserted_by_candidates"] = r.inserted_by_candidates;
    j["inserted_by_bisector"] = r.inserted_by_bisector;
    j["seconds_by_step"] = {{"simplify", r.seconds_simplify}, {"flatten", r.seconds_flatten}, {"insert", r.seconds_insert}};
  }
  return j;
}

Parameterization parameterize(const VerticesRef& V, const FacesRef& F, ParamMethod method,
                              const std::function<bool()>& keep_going) {
  return parameterize(V, F, validate_mesh(V, F), method, keep_going);
}

Parameterization parameterize(const VerticesRef& V, const FacesRef& F, const MeshReport& mesh, ParamMethod method,
                              const std::function<bool()>& keep_going) {
  const auto start = std::chrono::steady_clock::now();
  require_supported(mesh);
  const bool disk = mesh.topology == Topology::kDisk;
  if (method == ParamMethod::kDefault) method = disk ? ParamMethod::kElrp : ParamMethod::kCurvature;
  MESHMORPH_REQUIRE(disk == is_disk_method(method), InvalidMeshError, "method ", to_string(method), " maps ",
                    is_disk_method(method) ? "disk-like meshes onto the disk" : "closed meshes onto the sphere",
                    ", but this mesh is ", disk ? "disk-like" : "closed");

  Parameterization out;
  ParameterizationReport& r = out.report;
  r.method = method;
  r.disk = disk;
  r.vertices = V.rows();
  r.faces = F.rows();
  if (disk) {
    const DiskMap map = map_to_disk(V, F, disk_weights(method));
    out.P = MatrixX3d::Zero(V.rows(), 3);
    out.P.leftCols(2) = map.uv;
    r.disk_distortion = disk_distortion(V, F, map.uv);
    r.flipped_faces = map.flipped_faces;
    r.degenerate_faces = map.degenerate_faces;
    r.boundary_vertices = map.boundary.size();
    out.valid = map.flipped_faces == 0 && map.degenerate_faces == 0;
  } else {
    SphereMapOptions options;
    options.method = method == ParamMethod::kAlexa ? SphereMethod::kAlexa : SphereMethod::kCurvature;
    options.allow_folds = method == ParamMethod::kAlexa;
    options.keep_going = keep_going;
    options.validated = true;
    SphereMap map = map_to_sphere(V, F, options);
    r.sphere_distortion = sphere_distortion(V, F, map.S);
    r.flipped_faces = map.validity.flipped_faces;
    r.degenerate_faces = map.validity.degenerate_faces;
    r.total_signed_area = map.validity.total_signed_area;
    r.route = map.route;
    r.coarse_vertices = map.coarse_vertices;
    r.inserted_by_candidates = map.inserted_by_candidates;
    r.inserted_by_bisector = map.inserted_by_bisector;
    r.seconds_simplify = map.seconds_simplify;
    r.seconds_flatten = map.seconds_flatten;
    r.seconds_insert = map.seconds_insert;
    out.valid = map.validity.valid();
    out.P = std::move(map.S);
    out.simplified_faces = std::move(map.simplified_faces);
    out.simplified_index = std::move(map.simplified_index);
  }
  r.valid = out.valid;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace meshmorph
