cmake_minimum_required(VERSION 3.18)
project(meshmorph VERSION 0.1.0 LANGUAGES CXX)

# Release by default: OpenMesh's Decimater is about twice as slow with assertions on.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the static library is linked into the Python module

option(MESHMORPH_PYTHON "Build the pybind11 module into addon/meshmorph" ON)
option(MESHMORPH_TESTS "Build the GoogleTest suite" ON)
option(MESHMORPH_BENCH "Build the benchmarks in native/bench" ON)
option(MESHMORPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MESHMORPH_FUZZ "Build only the libFuzzer targets of native/fuzz (clang++; see tools/fuzz.sh)" OFF)

if(MESHMORPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Data folder with the real meshes (laid out by tools/setup.sh).
set(MESHMORPH_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/.cache/meshes" CACHE PATH "Folder with the libcgal-demo meshes")

add_subdirectory(native)

# The add-on zip for Blender 3.x and 4.2+ (target meshmorph_addon_zip, in all).
if(MESHMORPH_PYTHON)
  include(cmake/addon_zip.cmake)
endif()

if(MESHMORPH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
