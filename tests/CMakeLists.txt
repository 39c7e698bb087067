# Every test runs through ctest: the GoogleTest suite, pytest on the Python module, and the tests
# inside a real Blender.
find_package(GTest REQUIRED)
include(GoogleTest)

# C++ unit and integration tests (one file per header under test).
include(${CMAKE_CURRENT_SOURCE_DIR}/cpp_tests.cmake)

find_program(SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(MESHMORPH_PYTHON AND SYSTEM_PYTHON3)
  add_test(NAME pytest
    COMMAND ${SYSTEM_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(pytest PROPERTIES ENVIRONMENT
    "MESHMORPH_DATA_DIR=${MESHMORPH_DATA_DIR};MESHMORPH_CLI=$<TARGET_FILE:meshmorph>;PYTHONPATH=${PROJECT_SOURCE_DIR}/addon")
endif()

find_program(BLENDER blender)
if(MESHMORPH_PYTHON AND BLENDER)
  file(GLOB blender_tests ${PROJECT_SOURCE_DIR}/blender_tests/test_*.py)
  foreach(script ${blender_tests})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME blender_${name}
      COMMAND ${BLENDER} -b --factory-startup --python-exit-code 1 --python ${script})
    set_tests_properties(blender_${name} PROPERTIES ENVIRONMENT
      "MESHMORPH_DATA_DIR=${MESHMORPH_DATA_DIR};MESHMORPH_ADDON_DIR=${PROJECT_SOURCE_DIR}/addon")
  endforeach()
endif()

# Tests of the add-on's user interface: Blender with a window, under a virtual X server. Each script
# drives the window from a timer and quits Blender itself; those that quit through Blender's own quit
# (gui_quitting_tests) have their exit judged by quit_status.py (Blender 3.x exits with its break flag).
find_program(XVFB_RUN xvfb-run)
set(gui_quitting_tests gui_cancel)
if(MESHMORPH_PYTHON AND BLENDER AND XVFB_RUN)
  file(GLOB gui_tests ${PROJECT_SOURCE_DIR}/blender_tests/gui_*.py)
  foreach(script ${gui_tests})
    get_filename_component(name ${script} NAME_WE)
    set(judge)
    if(name IN_LIST gui_quitting_tests AND SYSTEM_PYTHON3)
      set(judge ${SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/blender_tests/quit_status.py ${name} --)
    endif()
    add_test(NAME blender_${name}
      COMMAND ${judge} ${XVFB_RUN} -a -s "-screen 0 1280x800x24"
              ${BLENDER} --factory-startup --python-exit-code 1 --python ${script})
    set_tests_properties(blender_${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
      "MESHMORPH_DATA_DIR=${MESHMORPH_DATA_DIR};MESHMORPH_ADDON_DIR=${PROJECT_SOURCE_DIR}/addon;MESHMORPH_ARTIFACT_DIR=${PROJECT_BINARY_DIR}/artifacts")
  endforeach()
endif()

# The same Blender tests in Blender 4.3 (Debian trixie in a debootstrap folder); see blender43.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/blender43.cmake OPTIONAL)
