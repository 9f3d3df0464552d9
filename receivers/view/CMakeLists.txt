# usolver-view's page in build/share/usolver/view (where usolver-view finds it, built or installed):
# index.html and view.js from here, three.js's module and OrbitControls from the npm registry,
# pinned by package-lock.json and installed at build (npm ci into build/view-npm, which also holds
# playwright-core for the page's test). Nothing is fetched at run time.
find_program(NPM_EXECUTABLE npm)
set(VIEW_OUT ${CMAKE_BINARY_DIR}/share/usolver/view)
set(VIEW_NPM ${CMAKE_BINARY_DIR}/view-npm)
if(NOT NPM_EXECUTABLE)
  message(WARNING "npm not found: usolver-view's page (three.js from npm) is not built; scripts/setup.sh installs npm")
  return()
endif()
set(THREE ${VIEW_NPM}/node_modules/three)
add_custom_command(
  OUTPUT ${THREE}/build/three.module.js
  COMMAND ${CMAKE_COMMAND} -E make_directory ${VIEW_NPM}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${VIEW_NPM}/
  COMMAND ${NPM_EXECUTABLE} ci --prefix ${VIEW_NPM} --no-audit --no-fund --loglevel=error
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "Installing three.js and playwright-core from the npm registry (package-lock.json)")
add_custom_command(
  OUTPUT ${VIEW_OUT}/index.html ${VIEW_OUT}/view.js ${VIEW_OUT}/three.module.js ${VIEW_OUT}/addons/controls/OrbitControls.js
  COMMAND ${CMAKE_COMMAND} -E make_directory ${VIEW_OUT}/addons/controls
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/index.html ${CMAKE_CURRENT_SOURCE_DIR}/view.js ${VIEW_OUT}/
  COMMAND ${CMAKE_COMMAND} -E copy ${THREE}/build/three.module.js ${VIEW_OUT}/
  COMMAND ${CMAKE_COMMAND} -E copy ${THREE}/examples/jsm/controls/OrbitControls.js ${VIEW_OUT}/addons/controls/
  COMMAND ${CMAKE_COMMAND} -E copy ${THREE}/LICENSE ${VIEW_OUT}/three.LICENSE
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/index.html ${CMAKE_CURRENT_SOURCE_DIR}/view.js ${THREE}/build/three.module.js
  COMMENT "usolver-view's page (build/share/usolver/view)")
add_custom_target(usolver_view_page ALL DEPENDS ${VIEW_OUT}/index.html)
install(DIRECTORY ${VIEW_OUT} DESTINATION share/usolver)
