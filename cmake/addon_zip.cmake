# The add-on as one zip per platform, build/meshmorph-<version>-linux-x64.zip: a top folder meshmorph/
# holding __init__.py (bl_info, for Blender 3.x's "Install add-on") and blender_manifest.toml (for
# Blender 4.2+'s "Install from Disk", which accepts the manifest one folder down), the Python files
# and every compiled module in addon/meshmorph/ (Python 3.11 always; 3.13 when tools/trixie.sh built it).
# Remade on every build (it is cheap), after the module; part of `all`, so the package tests find it.
set(MESHMORPH_ADDON_ZIP "${PROJECT_BINARY_DIR}/meshmorph-${PROJECT_VERSION}-linux-x64.zip")
add_custom_target(meshmorph_addon_zip ALL
  COMMAND ${CMAKE_COMMAND}
          -DADDON_DIR=${PROJECT_SOURCE_DIR}/addon/meshmorph
          -DSTAGE_DIR=${PROJECT_BINARY_DIR}/addon_zip
          -DZIP=${MESHMORPH_ADDON_ZIP}
          -DVERSION=${PROJECT_VERSION}
          -DMODULE=$<TARGET_FILE:_meshmorph>
          -P ${CMAKE_CURRENT_LIST_DIR}/make_addon_zip.cmake
  BYPRODUCTS ${MESHMORPH_ADDON_ZIP}
  COMMENT "Packing ${MESHMORPH_ADDON_ZIP}"
  VERBATIM)
add_dependencies(meshmorph_addon_zip _meshmorph)
