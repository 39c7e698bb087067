# The GoogleTest suite of the C++ library: one source per public header under test, plus generated
# meshes in tests/support. Tests that use the real libcgal-demo meshes read them from
# MESHMORPH_DATA_DIR and fail (they do not skip) when the folder is missing.
add_executable(meshmorph_tests
  ${CMAKE_CURRENT_SOURCE_DIR}/support/mesh_factory.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/read_mesh.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/write_mesh.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/write_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/read_pairs.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/regressions.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/validate/validate_mesh.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/repair/repair_mesh.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/repair/morph_repaired.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/normalize/normalize.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/simplify/simplify.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/parameterize/disk_map.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/parameterize/sphere_map.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/parameterize/distortion.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/warp/laplacian_warp.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/warp/radial_basis.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/metamesh/locate_points.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/metamesh/pseudo_metamesh.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/metamesh/surface_distance.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/morph/morph_disk.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/morph/check_landmark_order.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/morph/transfer_corners.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/morph/coarse_meshes.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/morph/determinism.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/morph/morph_report.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/correspond/common_triangulation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/correspond/primitive_bed.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/measure/fidelity.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/measure/fidelity_json.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/measure/self_intersections.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/interpolate/shape_interpolation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/interpolate/signed_volume.cpp
)
target_include_directories(meshmorph_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshmorph_tests PRIVATE meshmorph_core GTest::gtest_main)
target_compile_options(meshmorph_tests PRIVATE -Wall -Wextra)
target_compile_definitions(meshmorph_tests PRIVATE MESHMORPH_DATA_DIR="${MESHMORPH_DATA_DIR}"
  MESHMORPH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data" MESHMORPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(meshmorph_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# Long tests, run by label ("ctest -L long"): cancelling a ~46,000-vertex morph at 20 moments.
add_executable(meshmorph_long_tests
  ${CMAKE_CURRENT_SOURCE_DIR}/support/mesh_factory.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/morph/cancel_morph.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/correspond/pull_from_the_other_side.cpp
)
target_include_directories(meshmorph_long_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshmorph_long_tests PRIVATE meshmorph_core GTest::gtest_main)
target_compile_options(meshmorph_long_tests PRIVATE -Wall -Wextra)
target_compile_definitions(meshmorph_long_tests PRIVATE MESHMORPH_DATA_DIR="${MESHMORPH_DATA_DIR}"
  MESHMORPH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data" MESHMORPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(meshmorph_long_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800 LABELS long)
