# Included at the end of tests/CMakeLists.txt.
#
# 1. The package test (blender_tests/test_package_install.py) in Blender 3.4 gets the add-on zip's
#    path; the zip is part of `all` (cmake/addon_zip.cmake), so it is there when ctest runs.
# 2. Blender 4.3 from Debian trixie (a debootstrap folder made by tools/trixie.sh): every
#    blender_tests/test_*.py again as blender43_<name>, run inside that folder by tools/in_trixie.sh
#    (its own mount namespace per test, so ctest -j is safe), with the source tree seen there at
#    /meshmorph, the meshes at /meshmorph-data and the build folder at /meshmorph-build. On with
#    -DMESHMORPH_BLENDER43=ON or the environment variable MESHMORPH_BLENDER43=ON at configure time
#    (tools/test.sh sets it); it fails when the folder is not ready. Then the build also keeps the
#    module for trixie's Python 3.13 up to date (target meshmorph_module_trixie, in all), and the
#    zip holds it.
# 3. Every blender_tests/gui_*.py in Blender 4.3 with a window, as blender43_<name> (below).

if(TARGET meshmorph_addon_zip AND TEST blender_test_package_install)
  set_property(TEST blender_test_package_install APPEND PROPERTY ENVIRONMENT
    "MESHMORPH_ADDON_ZIP=${MESHMORPH_ADDON_ZIP}")
endif()

set(MESHMORPH_TRIXIE_ROOT "/var/cache/meshmorph/trixie" CACHE PATH
  "Debian trixie folder with Blender 4.3 (made by tools/trixie.sh)")
option(MESHMORPH_BLENDER43 "Run the Blender tests in Blender 4.3 too (Debian trixie folder of tools/trixie.sh)" OFF)
if(DEFINED ENV{MESHMORPH_BLENDER43})  # tools/test.sh sets it, which wins over an older cache entry
  set(MESHMORPH_BLENDER43 "$ENV{MESHMORPH_BLENDER43}" CACHE BOOL "" FORCE)
endif()
if(NOT MESHMORPH_BLENDER43 OR NOT MESHMORPH_PYTHON)
  return()
endif()
if(NOT EXISTS "${MESHMORPH_TRIXIE_ROOT}/.meshmorph-ready")
  message(FATAL_ERROR "MESHMORPH_BLENDER43 is on but ${MESHMORPH_TRIXIE_ROOT} is not ready: run tools/trixie.sh "
                      "(or set MESHMORPH_TRIXIE_ROOT)")
endif()

set(_in_trixie ${PROJECT_SOURCE_DIR}/tools/in_trixie.sh)
get_filename_component(_zip_name "${MESHMORPH_ADDON_ZIP}" NAME)

# The Python 3.13 module, rebuilt in the folder on every build (a no-op when nothing changed); the zip
# comes after it, so it holds both modules.
add_custom_target(meshmorph_module_trixie ALL
  COMMAND ${CMAKE_COMMAND} -E env MESHMORPH_TRIXIE_ROOT=${MESHMORPH_TRIXIE_ROOT}
          ${PROJECT_SOURCE_DIR}/tools/trixie.sh --module
  COMMENT "Building _meshmorph for Python 3.13 in ${MESHMORPH_TRIXIE_ROOT}"
  VERBATIM)
if(TARGET meshmorph_addon_zip)
  add_dependencies(meshmorph_addon_zip meshmorph_module_trixie)
endif()

file(GLOB _blender43_tests ${PROJECT_SOURCE_DIR}/blender_tests/test_*.py)
foreach(script ${_blender43_tests})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME blender43_${name}
    COMMAND ${_in_trixie}
            --bind ${MESHMORPH_DATA_DIR}:/meshmorph-data
            --bind ${PROJECT_BINARY_DIR}:/meshmorph-build
            blender -b --factory-startup --python-exit-code 1 --python /meshmorph/blender_tests/${name}.py)
  set_tests_properties(blender43_${name} PROPERTIES TIMEOUT 900 ENVIRONMENT
    "MESHMORPH_TRIXIE_ROOT=${MESHMORPH_TRIXIE_ROOT};MESHMORPH_DATA_DIR=/meshmorph-data;MESHMORPH_ADDON_DIR=/meshmorph/addon;MESHMORPH_ADDON_ZIP=/meshmorph-build/${_zip_name}")
endforeach()

# The GUI tests (blender_tests/gui_*.py) in Blender 4.3 with a window, as blender43_<name>: xvfb-run and
# Mesa's software GL in the folder, in a network namespace of its own (--own-network: the X server's
# abstract socket is then its own), with the environment and time-out of the 3.4 ones (CMakeLists.txt).
# Those that quit through Blender's own quit are judged by quit_status.py, which from Blender 4 wants 0.
# Screenshots go to artifacts/blender43/. (xvfb-run is the folder's, which tools/trixie.sh installs.)
file(GLOB _blender43_gui_tests ${PROJECT_SOURCE_DIR}/blender_tests/gui_*.py)
foreach(script ${_blender43_gui_tests})
  get_filename_component(name ${script} NAME_WE)
  set(judge)
  if(name IN_LIST gui_quitting_tests AND SYSTEM_PYTHON3)
    set(judge ${SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/blender_tests/quit_status.py ${name} --)
  endif()
  add_test(NAME blender43_${name}
    COMMAND ${judge} ${_in_trixie}
            --bind ${MESHMORPH_DATA_DIR}:/meshmorph-data
            --bind ${PROJECT_BINARY_DIR}:/meshmorph-build
            --own-network
            xvfb-run -a -s "-screen 0 1280x800x24"
            blender --factory-startup --python-exit-code 1 --python /meshmorph/blender_tests/${name}.py)
  set_tests_properties(blender43_${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
    "MESHMORPH_TRIXIE_ROOT=${MESHMORPH_TRIXIE_ROOT};MESHMORPH_DATA_DIR=/meshmorph-data;MESHMORPH_ADDON_DIR=/meshmorph/addon;MESHMORPH_ARTIFACT_DIR=/meshmorph-build/artifacts/blender43")
  # Never at once with the same test in 3.4 (ctest -j): gui_cancel's and gui_bake's time bounds assume one
  # large morph on the machine's cores; both cancel tests together missed them (library 0.48 s of 0.5 s, a
  # thread not yet gone).
  if(TEST blender_${name})
    set_tests_properties(blender_${name} blender43_${name} PROPERTIES RESOURCE_LOCK meshmorph_${name})
  endif()
endforeach()

# Blender 4.3's own check of the zip as an extension (manifest fields, layout).
if(TARGET meshmorph_addon_zip)
  add_test(NAME blender43_extension_validate
    COMMAND ${_in_trixie} --bind ${PROJECT_BINARY_DIR}:/meshmorph-build
            blender --command extension validate /meshmorph-build/${_zip_name})
  set_tests_properties(blender43_extension_validate PROPERTIES TIMEOUT 300
    ENVIRONMENT "MESHMORPH_TRIXIE_ROOT=${MESHMORPH_TRIXIE_ROOT}")
endif()
