# The solving engine, the plugin's C ABI (libusolver.so), the live pipeline and usolver-live.

# SolveEngine: label mapping, per-subject window rings, the solve thread, output profiles.
add_library(usolver_engine src/marker_mapper.cpp src/window_ring.cpp src/solve_engine.cpp)
add_library(usolver::engine ALIAS usolver_engine)
target_include_directories(usolver_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_engine
  PUBLIC usolver::solver usolver::transport
  PRIVATE usolver::concurrentqueue)

# libusolver.so: the C ABI of include/usolver.h. Only usolver_get_api is exported; everything
# linked in (engine, solvers, transport) stays hidden behind the version script.
add_library(usolver_capi SHARED src/c_api_entry.cpp src/c_api.cpp)
# The entry point runs on any x86-64 CPU, to refuse one that lacks the build's instructions.
set_source_files_properties(src/c_api_entry.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64")
add_library(usolver::capi ALIAS usolver_capi)
set_target_properties(usolver_capi PROPERTIES
  OUTPUT_NAME usolver
  VERSION ${PROJECT_VERSION} SOVERSION 1
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(usolver_capi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_capi PRIVATE usolver::engine)
target_link_options(usolver_capi PRIVATE
  "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/usolver.map" "LINKER:--no-undefined")
set_property(TARGET usolver_capi APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/usolver.map)

# The live pipeline (ZeroMQ in and out around an Engine) and the engine behind the C ABI.
add_library(usolver_plugin src/pipeline.cpp src/plugin_engine.cpp)
add_library(usolver::plugin ALIAS usolver_plugin)
target_include_directories(usolver_plugin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_plugin PUBLIC usolver::transport PRIVATE usolver::capi)

add_executable(usolver-live src/live_main.cpp)
target_link_libraries(usolver-live PRIVATE usolver::plugin CLI11::CLI11 nlohmann_json::nlohmann_json)

# `cmake --install build --prefix P`: P/lib/libusolver.so and P/include/usolver.h for hosts.
include(GNUInstallDirs)
install(TARGETS usolver_capi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES include/usolver.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
