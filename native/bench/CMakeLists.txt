# What both benchmarks share (command line, timing, header lines, midpoint subdivision).
add_library(meshmorph_bench_support STATIC bench_support.cpp)
target_link_libraries(meshmorph_bench_support PUBLIC meshmorph_core)
target_compile_options(meshmorph_bench_support PRIVATE -Wall -Wextra)
target_compile_definitions(meshmorph_bench_support PUBLIC
  MESHMORPH_DATA_DIR="${MESHMORPH_DATA_DIR}"
  MESHMORPH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

# meshmorph_bench_simplify: load, validate and simplify on the largest real meshes and on a ~100k-vertex
# subdivided one, against a plain OpenMesh Decimater with the same modules (see README.md).
add_executable(meshmorph_bench_simplify bench_simplify.cpp)
# The baseline is built on the library's own OmMesh type, which lives in a private header.
target_include_directories(meshmorph_bench_simplify PRIVATE ${PROJECT_SOURCE_DIR}/native/src)
target_link_libraries(meshmorph_bench_simplify PRIVATE meshmorph_bench_support meshmorph_core OpenMeshCore OpenMeshTools)
# -Wno-maybe-uninitialized: as for the library, OpenMesh's PropertyT::push_back() trips GCC 12.
target_compile_options(meshmorph_bench_simplify PRIVATE -Wall -Wextra -Wno-maybe-uninitialized)
get_target_property(_om_bench_includes OpenMeshCore INTERFACE_INCLUDE_DIRECTORIES)
if(_om_bench_includes)
  target_include_directories(meshmorph_bench_simplify SYSTEM PRIVATE ${_om_bench_includes})
endif()
target_compile_definitions(meshmorph_bench_simplify PRIVATE _USE_MATH_DEFINES)

# meshmorph_bench_param: the planar methods on the disk meshes (Table IV.2 form), curvature against
# Alexa on the sphere meshes (Table IV.5 form), and the speed targets against a Cholesky floor
# (see README.md). Public headers only.
add_executable(meshmorph_bench_param bench_param.cpp)
target_link_libraries(meshmorph_bench_param PRIVATE meshmorph_bench_support meshmorph_core)
target_compile_options(meshmorph_bench_param PRIVATE -Wall -Wextra)
target_compile_definitions(meshmorph_bench_param PRIVATE _USE_MATH_DEFINES)

# meshmorph_bench_warp: the thesis's 2D and 3D test beds (Tables V.2 and V.3 form) for three RBFs and the
# three Laplacian variants, and feature alignment on real sphere maps against the 1 s target (see
# README.md). Public headers only.
add_executable(meshmorph_bench_warp bench_warp.cpp)
target_link_libraries(meshmorph_bench_warp PRIVATE meshmorph_bench_support meshmorph_core)
target_compile_options(meshmorph_bench_warp PRIVATE -Wall -Wextra)
target_compile_definitions(meshmorph_bench_warp PRIVATE _USE_MATH_DEFINES)

# meshmorph_bench_morph: the end-to-end morph on real pairs (Table VI.1 form) and the speed and memory
# targets of issue 5, each morph in a child process, against a Cholesky floor (see README.md). Public
# headers only.
add_executable(meshmorph_bench_morph bench_morph.cpp)
target_link_libraries(meshmorph_bench_morph PRIVATE meshmorph_bench_support meshmorph_core)
target_compile_options(meshmorph_bench_morph PRIVATE -Wall -Wextra)
target_compile_definitions(meshmorph_bench_morph PRIVATE MESHMORPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# meshmorph_measure_morph METAMESH.obj INPUT.off: measure_fidelity and the self-intersections of both meshes,
# for a morph's output against its input (see README.md). Public headers only.
add_executable(meshmorph_measure_morph measure_morph.cpp)
target_link_libraries(meshmorph_measure_morph PRIVATE meshmorph_bench_support meshmorph_core)
target_compile_options(meshmorph_measure_morph PRIVATE -Wall -Wextra)
# meshmorph_bench_interpolate: linear against as-rigid-as-possible in-betweens on real morphs (volumes),
# and the frame rate after one factorization with CHOLMOD and with SimplicialLDLT (see README.md).
# Public headers only.
add_executable(meshmorph_bench_interpolate bench_interpolate.cpp)
target_link_libraries(meshmorph_bench_interpolate PRIVATE meshmorph_bench_support meshmorph_core)
target_compile_options(meshmorph_bench_interpolate PRIVATE -Wall -Wextra)
target_compile_definitions(meshmorph_bench_interpolate PRIVATE MESHMORPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# meshmorph_bench_ground_truth: a real mesh against its own decimated, subdivided and deformed copy, where
# the correspondence is known: the map error of the common method and of the thesis with 10, 25 and 50
# random landmarks (see README.md). Public headers only.
add_executable(meshmorph_bench_ground_truth bench_ground_truth.cpp)
target_link_libraries(meshmorph_bench_ground_truth PRIVATE meshmorph_bench_support meshmorph_core)
target_compile_options(meshmorph_bench_ground_truth PRIVATE -Wall -Wextra)
target_compile_definitions(meshmorph_bench_ground_truth PRIVATE _USE_MATH_DEFINES)
