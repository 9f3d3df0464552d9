# The live pipeline and the usolver-live daemon.
add_library(usolver_plugin src/marker_mapper.cpp src/window_ring.cpp src/pipeline.cpp)
add_library(usolver::plugin ALIAS usolver_plugin)
target_include_directories(usolver_plugin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_plugin
  PUBLIC usolver::solver usolver::transport
  PRIVATE usolver::concurrentqueue)

add_executable(usolver-live src/live_main.cpp)
target_link_libraries(usolver-live PRIVATE usolver::plugin usolver::solver CLI11::CLI11)
