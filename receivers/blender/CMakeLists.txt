# The Blender add-on as a zip Blender installs (Edit > Preferences > Add-ons > Install):
# build/usolver-blender.zip holds usolver_blender/ with the Python receiver (usolver/) beside it.
set(ADDON_STAGE ${CMAKE_BINARY_DIR}/blender-addon)
set(ADDON_ZIP ${CMAKE_BINARY_DIR}/usolver-blender.zip)
add_custom_command(
  OUTPUT ${ADDON_ZIP}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${ADDON_STAGE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ADDON_STAGE}/usolver_blender
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/usolver_blender/__init__.py ${ADDON_STAGE}/usolver_blender/
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_BINARY_DIR}/python/usolver ${ADDON_STAGE}/usolver_blender/usolver
  COMMAND ${CMAKE_COMMAND} -E chdir ${ADDON_STAGE} ${CMAKE_COMMAND} -E tar cf ${ADDON_ZIP} --format=zip usolver_blender
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/usolver_blender/__init__.py usolver_python
  COMMENT "Packing the Blender add-on (build/usolver-blender.zip)")
add_custom_target(usolver_blender_addon ALL DEPENDS ${ADDON_ZIP})
# Installed: the zip, and record.py beside the unpacked add-on it imports.
install(FILES ${ADDON_ZIP} record.py DESTINATION share/usolver/blender)
install(DIRECTORY ${ADDON_STAGE}/usolver_blender DESTINATION share/usolver/blender PATTERN __pycache__ EXCLUDE)
