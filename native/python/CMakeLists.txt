# The Python module, built for Debian's /usr/bin/python3 (the Python that Debian's Blender runs) and
# placed into addon/meshmorph/ so that the add-on and plain python3 find it beside the package.
set(PYBIND11_FINDPYTHON ON)
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(pybind11 2.6 CONFIG REQUIRED)

pybind11_add_module(_meshmorph NO_EXTRAS  # no LTO: its serial-compilation note is noise, the gain nil
  module.cpp
  bind_json.cpp
  bind_io.cpp
  bind_validate.cpp
  bind_repair.cpp
  bind_normalize.cpp
  bind_simplify.cpp
  bind_parameterize.cpp
  bind_warp.cpp
  bind_metamesh.cpp
  bind_morph.cpp
  bind_interpolate.cpp
)
target_link_libraries(_meshmorph PRIVATE meshmorph_core)
target_compile_options(_meshmorph PRIVATE -Wall -Wextra)
set_target_properties(_meshmorph PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_SOURCE_DIR}/addon/meshmorph
  LIBRARY_OUTPUT_DIRECTORY_RELEASE ${PROJECT_SOURCE_DIR}/addon/meshmorph
  LIBRARY_OUTPUT_DIRECTORY_DEBUG ${PROJECT_SOURCE_DIR}/addon/meshmorph)
