# The fuzz build is the readers and their fuzz targets alone (native/fuzz).
if(MESHMORPH_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

# The C++ library: no Python, no Blender.
add_library(meshmorph_core STATIC
  src/detail/openmesh_mesh.cpp
  src/io/read_mesh.cpp
  src/io/write_mesh.cpp
  src/io/read_off.cpp
  src/io/mesh_format.cpp
  src/io/tokens.cpp
  src/io/read_obj.cpp
  src/io/read_ply.cpp
  src/io/read_stl.cpp
  src/io/read_pairs.cpp
  src/io/write_file.cpp
  src/validate/validate_mesh.cpp
  src/validate/report_json.cpp
  src/normalize/normalize.cpp
  src/simplify/simplify.cpp
  src/parameterize/disk_map.cpp
  src/parameterize/sphere_validity.cpp
  src/parameterize/curvature_flattening.cpp
  src/parameterize/vertex_insertion.cpp
  src/parameterize/sphere_map.cpp
  src/parameterize/distortion.cpp
  src/parameterize/parameterize.cpp
  src/warp/radial_basis.cpp
  src/warp/rbf_interpolant.cpp
  src/warp/mesh_quality.cpp
  src/warp/align_features.cpp
  src/metamesh/locate_points.cpp
  src/metamesh/refinement.cpp
  src/metamesh/rim_polygon.cpp
  src/metamesh/source_lookup.cpp
  src/metamesh/pseudo_metamesh.cpp
  src/metamesh/surface_distance.cpp
  src/morph/morph.cpp
  src/warp/laplacian_warp.cpp
)
target_include_directories(meshmorph_core
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(Threads REQUIRED)  # the morph maps both meshes at once
target_link_libraries(meshmorph_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE OpenMeshCore OpenMeshTools)
# -Wno-maybe-uninitialized: OpenMesh's PropertyT::push_back() appends a default-constructed VectorT,
# whose coordinates are left uninitialized on purpose; GCC 12 flags it, after inlining, in every
# source that adds a vertex, and a pragma cannot reach that location.
target_compile_options(meshmorph_core PRIVATE -Wall -Wextra -Wno-maybe-uninitialized)
# OpenMesh's headers are not warning-clean under -Wextra; they are third-party, so treat them as system.
get_target_property(_om_includes OpenMeshCore INTERFACE_INCLUDE_DIRECTORIES)
if(_om_includes)
  target_include_directories(meshmorph_core SYSTEM PRIVATE ${_om_includes})
endif()
target_compile_definitions(meshmorph_core PRIVATE _USE_MATH_DEFINES)

# The command-line program.
add_executable(meshmorph
  cli/main.cpp
  cli/arguments.cpp
  cli/command_info.cpp
  cli/command_simplify.cpp
  cli/command_param.cpp
  cli/command_morph.cpp
)
target_include_directories(meshmorph PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(meshmorph PRIVATE meshmorph_core)
target_compile_options(meshmorph PRIVATE -Wall -Wextra)

if(MESHMORPH_PYTHON)
  add_subdirectory(python)
endif()

if(MESHMORPH_BENCH)
  add_subdirectory(bench)
endif()
