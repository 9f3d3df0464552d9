# usolver::engine_api: the Engine interface (push frames, take poses) that the pipeline drives and
# both engines implement; headers only.
add_library(usolver_engine_api INTERFACE)
add_library(usolver::engine_api ALIAS usolver_engine_api)
target_include_directories(usolver_engine_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_engine_api INTERFACE usolver::wire)

# usolver::engine, SolveEngine: label mapping, per-subject window rings, the solve thread, output
# profiles, online actor calibration.
add_library(usolver_engine src/marker_mapper.cpp src/window_ring.cpp src/online_calibration.cpp src/rigid_output.cpp src/solve_engine.cpp)
add_library(usolver::engine ALIAS usolver_engine)
target_link_libraries(usolver_engine
  PUBLIC usolver::engine_api usolver::solver usolver::fit usolver::core
  PRIVATE usolver::concurrentqueue spdlog::spdlog)
