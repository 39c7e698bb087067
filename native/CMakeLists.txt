# The fuzz build is the readers and their fuzz targets alone (native/fuzz).
if(MESHMORPH_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

# The C++ library: no Python, no Blender.
add_library(meshmorph_core STATIC
  src/detail/boundary.cpp
  src/detail/box_grid.cpp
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
  src/repair/work_mesh.cpp
  src/repair/weld_seams.cpp
  src/repair/collapse_degenerate.cpp
  src/repair/split_non_manifold.cpp
  src/repair/components.cpp
  src/repair/orient.cpp
  src/repair/repair_mesh.cpp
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
  src/correspond/symmetric_dirichlet.cpp
  src/correspond/common_mesh.cpp
  src/correspond/barrier_newton.cpp
  src/correspond/landmark_cage.cpp
  src/correspond/landmark_phase.cpp
  src/correspond/map_walk.cpp
  src/correspond/coarse_domain.cpp
  src/correspond/approximation_phase.cpp
  src/correspond/collapse_edges.cpp
  src/correspond/edge_flips.cpp
  src/correspond/common_triangulation.cpp
  src/morph/check_landmark_order.cpp
  src/morph/check_pairs.cpp
  src/morph/morph.cpp
  src/morph/morph_report.cpp
  src/morph/transfer_corners.cpp
  src/morph/repair_inputs.cpp
  src/warp/laplacian_warp.cpp
  src/measure/fidelity.cpp
  src/measure/fidelity_json.cpp
  src/interpolate/face_rotations.cpp
  src/interpolate/smooth_rotations.cpp
  src/interpolate/spd_solver.cpp
  src/interpolate/closed_pieces.cpp
  src/interpolate/shape_interpolation.cpp
  src/interpolate/signed_volume.cpp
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
# CHOLMOD (libsuitesparse-dev) as the shape interpolation's solver, for comparison only: measured against
# Eigen's SimplicialLDLT (native/bench/README.md) it factorizes 1.1-2.3x slower and solves a frame in about
# the same time on this project's meshes, and it would bring libcholmod, BLAS, LAPACK and libgfortran into
# the Python module that Blender loads; so SimplicialLDLT is the default and this is off.
option(MESHMORPH_CHOLMOD "Offer SuiteSparse's CHOLMOD to the shape interpolation (PoissonSolver::kCholmod)" OFF)
if(MESHMORPH_CHOLMOD)
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
  find_library(CHOLMOD_LIBRARY cholmod)
endif()
if(MESHMORPH_CHOLMOD AND CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY)
  target_include_directories(meshmorph_core SYSTEM PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(meshmorph_core PRIVATE ${CHOLMOD_LIBRARY})
  # On the one source that uses it, so that switching the option rebuilds one file.
  set_source_files_properties(src/interpolate/spd_solver.cpp PROPERTIES COMPILE_DEFINITIONS MESHMORPH_HAVE_CHOLMOD)
endif()

# The sources that use CGAL (self-intersections, the exact orientation test of detail/orientation.h, hole filling), on their own: CGAL::CGAL's usage requirements add
# -frounding-math, which the rest of the library should not be compiled with, and its headers are slow.
# The library takes only CGAL's link dependencies (gmp, mpfr).
find_package(CGAL 5.5 REQUIRED)
add_library(meshmorph_cgal OBJECT src/measure/self_intersections.cpp src/detail/orientation.cpp src/repair/fill_holes.cpp)
# Hole filling fairs its patches with a sparse solve: CGAL's Eigen support (Eigen_solver_traits).
set_source_files_properties(src/repair/fill_holes.cpp PROPERTIES COMPILE_DEFINITIONS CGAL_EIGEN3_ENABLED)
target_include_directories(meshmorph_cgal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(meshmorph_cgal PRIVATE CGAL::CGAL Eigen3::Eigen)
target_compile_options(meshmorph_cgal PRIVATE -Wall -Wextra)
target_sources(meshmorph_core PRIVATE $<TARGET_OBJECTS:meshmorph_cgal>)
target_link_libraries(meshmorph_core PRIVATE $<LINK_ONLY:CGAL::CGAL>)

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
