# libusolver.so: the C ABI of include/usolver.h. Only usolver_get_api is exported; everything
# linked in (engine, solvers, wire) stays hidden behind the version script.
add_library(usolver_capi SHARED src/c_api_entry.cpp src/c_api.cpp)
# The entry point runs on any x86-64 CPU, to refuse one that lacks the build's instructions.
set_source_files_properties(src/c_api_entry.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64")
add_library(usolver::capi ALIAS usolver_capi)
set_target_properties(usolver_capi PROPERTIES
  OUTPUT_NAME usolver
  VERSION ${PROJECT_VERSION} SOVERSION 1
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(usolver_capi PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(usolver_capi PROPERTIES EXPORT_NAME plugin)  # find_package(usolver): usolver::plugin
target_link_libraries(usolver_capi PRIVATE usolver::engine)
add_dependencies(usolver_capi usolver_window)  # window models run in it, loaded on demand
target_link_options(usolver_capi PRIVATE
  "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/usolver.map" "LINKER:--no-undefined")
set_property(TARGET usolver_capi APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/usolver.map)
# Installed by cmake/install.cmake.
