# libFuzzer targets (MESHMORPH_FUZZ=ON, clang++ only; build them in their own folder, see
# tools/fuzz.sh). Only the readers and validation are compiled, with the fuzzer's coverage and
# ASan + UBSan, so that this build stays small.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "MESHMORPH_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

set(_sanitize -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
add_library(meshmorph_fuzz_io STATIC
  ../src/io/read_mesh.cpp
  ../src/io/read_off.cpp
  ../src/io/mesh_format.cpp
  ../src/io/tokens.cpp
  ../src/io/read_obj.cpp
  ../src/io/read_ply.cpp
  ../src/io/read_stl.cpp
  ../src/io/read_pairs.cpp
  ../src/validate/validate_mesh.cpp
)
target_include_directories(meshmorph_fuzz_io PUBLIC ../include ../src)
target_link_libraries(meshmorph_fuzz_io PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(meshmorph_fuzz_io PRIVATE ${_sanitize} -fsanitize=fuzzer-no-link)

function(meshmorph_fuzz_target name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE meshmorph_fuzz_io)
  target_compile_options(${name} PRIVATE ${_sanitize} -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_compile_definitions(${name} PRIVATE ${ARGN})
endfunction()

# Shapes as in fuzz_read_mesh.cpp: 0 as is, 1 PLY binary body, 2 STL ASCII, 3 STL binary.
meshmorph_fuzz_target(fuzz_off fuzz_read_mesh.cpp MESHMORPH_FUZZ_FORMAT="off" MESHMORPH_FUZZ_SHAPE=0)
meshmorph_fuzz_target(fuzz_obj fuzz_read_mesh.cpp MESHMORPH_FUZZ_FORMAT="obj" MESHMORPH_FUZZ_SHAPE=0)
meshmorph_fuzz_target(fuzz_ply_ascii fuzz_read_mesh.cpp MESHMORPH_FUZZ_FORMAT="ply" MESHMORPH_FUZZ_SHAPE=0)
meshmorph_fuzz_target(fuzz_ply_binary fuzz_read_mesh.cpp MESHMORPH_FUZZ_FORMAT="ply" MESHMORPH_FUZZ_SHAPE=1)
meshmorph_fuzz_target(fuzz_stl_ascii fuzz_read_mesh.cpp MESHMORPH_FUZZ_FORMAT="stl" MESHMORPH_FUZZ_SHAPE=2)
meshmorph_fuzz_target(fuzz_stl_binary fuzz_read_mesh.cpp MESHMORPH_FUZZ_FORMAT="stl" MESHMORPH_FUZZ_SHAPE=3)
meshmorph_fuzz_target(fuzz_pairs fuzz_read_pairs.cpp)
meshmorph_fuzz_target(fuzz_validate_mesh fuzz_validate_mesh.cpp)
