# Skeletons, marker profiles and the solvers behind the PoseSolver interface (Eigen only here).
add_library(usolver_solver src/marker_profile.cpp src/cluster_solver.cpp)
add_library(usolver::solver ALIAS usolver_solver)
target_include_directories(usolver_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_solver
  PUBLIC usolver::transport
  PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_definitions(usolver_solver PRIVATE
  USOLVER_PROFILE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/profiles")
