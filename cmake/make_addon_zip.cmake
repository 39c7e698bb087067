# cmake -DADDON_DIR=... -DSTAGE_DIR=... -DZIP=... -DVERSION=x.y.z -DMODULE=... -P make_addon_zip.cmake
# Packs ADDON_DIR as meshmorph/ into ZIP, after checking that bl_info, the manifest and VERSION agree.
foreach(var ADDON_DIR STAGE_DIR ZIP VERSION MODULE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "make_addon_zip: ${var} is not set")
  endif()
endforeach()

file(READ "${ADDON_DIR}/__init__.py" init_py)
if(NOT init_py MATCHES "\"version\"[ \t]*:[ \t]*\\(([0-9]+)[ \t]*,[ \t]*([0-9]+)[ \t]*,[ \t]*([0-9]+)[ \t]*\\)")
  message(FATAL_ERROR "make_addon_zip: no bl_info \"version\": (x, y, z) in ${ADDON_DIR}/__init__.py")
endif()
set(bl_info_version "${CMAKE_MATCH_1}.${CMAKE_MATCH_2}.${CMAKE_MATCH_3}")
file(STRINGS "${ADDON_DIR}/blender_manifest.toml" manifest_version REGEX "^version[ \t]*=")
string(REGEX REPLACE "^version[ \t]*=[ \t]*\"([^\"]*)\".*" "\\1" manifest_version "${manifest_version}")
if(NOT bl_info_version STREQUAL VERSION OR NOT manifest_version STREQUAL VERSION)
  message(FATAL_ERROR "make_addon_zip: versions differ: project ${VERSION}, bl_info ${bl_info_version}, "
                      "blender_manifest.toml ${manifest_version}")
endif()
if(NOT EXISTS "${MODULE}")
  message(FATAL_ERROR "make_addon_zip: the compiled module ${MODULE} is missing")
endif()

# Everything in the add-on folder but Python's caches.
file(GLOB_RECURSE files RELATIVE "${ADDON_DIR}" "${ADDON_DIR}/*")
list(FILTER files EXCLUDE REGEX "(^|/)__pycache__/|\\.pyc$")
file(REMOVE_RECURSE "${STAGE_DIR}")
foreach(f ${files})
  get_filename_component(sub "${f}" DIRECTORY)
  file(COPY "${ADDON_DIR}/${f}" DESTINATION "${STAGE_DIR}/meshmorph/${sub}")
endforeach()

# Into a side file first, so that a failed pack never leaves a half zip under the real name.
file(REMOVE "${ZIP}.part")
execute_process(COMMAND "${CMAKE_COMMAND}" -E tar cf "${ZIP}.part" --format=zip meshmorph
                WORKING_DIRECTORY "${STAGE_DIR}" RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "make_addon_zip: packing failed (${result})")
endif()
file(RENAME "${ZIP}.part" "${ZIP}")
list(FILTER files INCLUDE REGEX "^_meshmorph\\.")
list(JOIN files ", " modules)
message(STATUS "meshmorph add-on ${VERSION}: ${ZIP} (modules: ${modules})")
